// Path integration of a ModelSystem (drillsim/element_model.hpp, engines/model/model_system.hpp) under white noise
// at its one DOF: the adapters that turn the contract's M, C, K, nonlinear force f and friction contacts into the
// drift of the path-integration engines, and the stationary runs the `stationary_path_integration` solver makes.
//   first order, one DOF:   w' = (b + mean_xi - c w - f(w) - F_N r mu(|u|) sgn u) / M + sqrt(G) xi,  G = 2 pi S0 / M^2
//                           -> engines/path_integration/first_order.hpp (direct stationary solve)
//   second order, one DOF:  x' = v, v' = (b + mean_xi - c v - k x - f(x, v) - contacts) / m + sqrt(G) xi
//                           -> engines/path_integration/path_integrator.hpp, stepped from a Gaussian start to a
//                              stationary state (no stick line: white noise on the DOF leaves no stick phase)
// (G: E[dB^2] = 2 pi S0 dt for the force, docs/benchmarks.md; seed eq 4.35.)
// The transient runs (the `model_path_integration` solver) march either state from a deterministic or Gaussian start
// and report the moments at marked steps; a first-order model's friction contact is a stick point that holds
// probability (engines/path_integration/first_order_transient.hpp), by the rule monte_carlo's contact_model =
// "stick_slip" applies (engines/model/contact_events.hpp: capacity F_N r mu_s, tolerance e, the random force taken
// up by the static friction in stick).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engines/model/model_system.hpp"
#include "engines/path_integration/first_order.hpp"
#include "engines/path_integration/grid.hpp"
#include "engines/path_integration/kernel_resolution.hpp"
#include "engines/path_integration/path_integrator.hpp"
#include "engines/path_integration/release_window.hpp"

namespace drillsim::model_mc {

/// The slots of the path-integration solvers over the contract (stationary_path_integration,
/// model_path_integration): the model, white noise at its excitation DOF, the friction law of its contact.
std::vector<Slot> path_integration_slots(const std::string& model_doc);
/// Their common keys: dt (the white noise's S0), tau, the rate axis and the optional displacement axis.
Schema path_integration_grid_keys();

/// Refuses (invalid, saying why) a system the adapters cannot represent: more than one DOF, a prescribed speed.
Status check_path_integrable(const ModelSystem& system);

struct FirstOrderRun {
  path_integration::ScalarStationary result = {};
};
/// The friction equation's kind: grid spec in w (its break point at the contact's ground speed), step tau.
Status path_integrate_first_order(const ModelSystem& system, double S0, double noise_mean,
                                  const path_integration::ScalarGridSpec& grid, double tau, FirstOrderRun& out);

struct SecondOrderRun {
  double mean_x = 0.0, second_moment_x = 0.0, negative_x = 0.0;  // E[x], E[x^2], P(x < 0) of the density
  double mean_v = 0.0, second_moment_v = 0.0, negative_v = 0.0;
  double last_change = 0.0;                               // relative change of E[x^2] over the last step
  double outflow = 0.0;                                   // probability that left the grid, cumulative
  double sigma_x_per_node = 0.0, sigma_v_per_node = 0.0;  // the kernel's resolution at the last step
  std::size_t steps = 0;
};
/// Steps the 2-D path integration `steps` times by tau from the Gaussian N(start_mean, start_covariance)
/// (x, v), e.g. the Gaussian closure's, which is near the stationary state.
Status path_integrate_second_order(const ModelSystem& system, double S0, double noise_mean,
                                   const path_integration::GridSpec& grid, double tau, std::size_t steps,
                                   const double start_mean[2], const double start_covariance[3], SecondOrderRun& out);

/// The moments of the transient density at one marked instant. For a first-order model the rate is w and x is
/// unused (NaN); stick_mass is the probability held on the stick point (0 without a contact).
struct TransientSnapshot {
  double time = 0.0;
  double mean_x = NAN, second_moment_x = NAN;
  double mean_v = 0.0, second_moment_v = 0.0;
  double stick_mass = 0.0;
  double outflow = 0.0;            // probability that left the grid, cumulative
  std::string outflow_bound = {};  // the 2-D grid's bound most of it left through (x_min, x_max, v_min, v_max)
  double sigma_per_node = NAN;     // the kernel's resolution at the last step (first order; 2-D: x, linear only)
  // Reflected columns where the drift-aware kernel did not hold and the mirror image was used (cumulative; 2-D with
  // StickLineOptions::reflection_drift).
  std::size_t reflection_fallbacks = 0;
  double release_window_outflow = 0.0;  // probability the release window lost (StickLineOptions::release)
  // With StickLineOptions::phase_maps, the engine's maps in its own units (x, v) (path_integrator.hpp): the slipping
  // density {v_cells, x_cells} per unit x per unit v, the line's probability per unit x, the x marginal of all
  // (line included) per unit x and the v marginal of the slipping part per unit v; empty otherwise.
  std::vector<double> density = {}, stick_line = {}, marginal_x = {}, marginal_v = {};
};

/// The start: independent Gaussians (sd 0: deterministic) in x and v (first order: v is the rate, x unused).
struct TransientStart {
  double mean_x = 0.0, sd_x = 0.0, mean_v = 0.0, sd_v = 0.0;
  // s: the drift's time at the start (a time-dependent bit-rock torque: the harmonic's phase, eq 4.7); the snapshots'
  // times stay relative to it. Only the kind of one_dof_line uses it.
  double time = 0.0;
  // A Gaussian static friction coefficient mu_s ~ N(static_friction_mean, static_friction_sd^2) (the solver's
  // [static_friction] input; sd 0: the [friction] law's own mu_s): a point start stuck on the stick line then leaves
  // it at each mu_s's own twist at capacity, a Gaussian along the line (random_leave), all of it at the instant the
  // mean leaves (seed eq 4.23, Fig 4.4; as the chapter-4 path_integration's [random.static_friction]). Only the kind
  // of one_dof_line; the slip drift keeps the law's kinetic branch, which must not depend on mu_s.
  double static_friction_mean = NAN, static_friction_sd = 0.0;
};

/// The lumped stick-slip pendulum's kind (two_inertia_pendulum with top_drive = "speed"): two DOFs, one driven at
/// a prescribed speed Omega, the other free with the friction contact, coupled only by a relative spring
/// (K_ff + K_fd = 0, K_ff > 0) and damping, with no off-diagonal M entry in the free row and no nonlinear force.
/// In the twist theta = q_d - q_f and v = Omega - q_f' its state is 2-D and autonomous:
///   theta' = v,  v' = -(b_f + mean_xi - C_ff q_f' - C_fd Omega + K_ff theta - F_N r mu(|u|) sgn u) / M_ff + noise,
/// u = q_f' - g, the chapter-4 form (eqs 4.21, 4.22) with the stick line v = Omega - g entered at Omega - g - e
/// (eq 4.10), along which stuck probability moves at theta' = Omega - g until the holding torque
/// r = b_f - C_ff g - C_fd Omega + K_ff theta reaches the capacity F_N r mu_s (release at theta_r, eq 4.23).
struct RelativeFrame {
  std::size_t free = 0, driven = 0;
  double omega = 0.0;             // the driven DOF's speed
  double release_position = 0.0;  // theta_r
};
/// Whether `system` is of that kind (the reason in the Status when not).
Status relative_frame(const ModelSystem& system, RelativeFrame& frame);

/// A one-DOF second-order model with one contact (a friction contact, or a bit-rock contact of make_system's
/// cutting-plus-friction form: sdof_torsional, seed eqs 4.21-4.23): (x, v) = (q, q') with the stick line v = g (the
/// ground speed, g > 0), entered from forward slip v < g at g - e (eq 4.10), along which stuck probability moves at
/// x' = g until the holding torque r = b + T_stick - C g - K x falls to -F_N r mu_s (release at x_r, eq 4.23):
///   x' = v,  v' = (b + mean_xi - C v - K x + T_cut(t) + F_N r mu(g - v)) / M + noise  (forward slip, eq 4.22),
/// the friction continued at u = 0+ above the line, as RelativeFrame's.
struct OneDofLine {
  double ground = 0.0;            // g, the line's speed
  double release_position = 0.0;  // x_r
};
/// Whether `system` is of that kind (the reason in the Status when not).
Status one_dof_line(const ModelSystem& system, OneDofLine& line);

/// The leave point of one_dof_line's kind for a static coefficient mu_s ~ N(mu_mean, mu_sd^2): x_r is linear in mu_s,
/// x_r = (F_N r mu_s + b + T_stick - C g) / K (eq 4.23: the seed's x0 = f_a + f_s - c omega~, f_s = W r_b mu1 / 2 pi
/// K), so it is Gaussian with mean x_r(mu_mean) and sd F_N r mu_sd / K.
struct LeaveSpread {
  double mean = 0.0, sd = 0.0;
};
Status random_leave(const ModelSystem& system, double mu_mean, double mu_sd, LeaveSpread& leave);

/// Refuses (invalid, saying why and what would serve) a system the transient runs cannot represent: those of
/// check_path_integrable (but the kinds of relative_frame and one_dof_line), more than one contact.
Status check_transient_path_integrable(const ModelSystem& system);

/// The first-order model's rate from `start` (mean_v, sd_v), stepped by tau; a snapshot after every step count in
/// `output_steps` (ascending; 0 is the start).
Status path_integrate_first_order_transient(const ModelSystem& system, double S0, double noise_mean,
                                            const path_integration::ScalarGridSpec& grid, double tau,
                                            const TransientStart& start, const std::vector<std::uint64_t>& output_steps,
                                            std::vector<TransientSnapshot>& out);

/// How the 2-D march treats its stick line (the kinds of relative_frame and one_dof_line; ignored without one).
struct StickLineOptions {
  /// Paths that touch the line inside a step and come back (Options::bridge_crossings, docs/path-integration.md
  /// 2.1): the Brownian-bridge share exp(-2 d0 d1 / (G tau)) of each transition joins the line.
  bool crossings = false;
  /// Where the line cannot hold (eq 4.21): the drift-aware reflected kernel with the reversed friction's pause
  /// (Options::reflection_drift and reflection_pause, docs/path-integration.md 6.2, 6.4) instead of the mirror image.
  bool reflection_drift = false;
  /// The step from the leave of a start stuck on the line (it must be a step instant) on a fine window grid in
  /// release.substeps sub-steps, as the chapter-4 solver's first marked interval (engines/path_integration/
  /// release_window.hpp, docs/path-integration.md 6.5); substeps 0: that step like any other.
  path_integration::ReleaseWindowSpec release = {};
  /// Main steps (tau) the release window spans: the chapter solver's window spans its marked interval, which is
  /// `substeps` of its steps (docs/path-integration.md 6.5); no output instant may fall inside it.
  std::size_t release_steps = 1;
  /// Take the density maps at each instant (TransientSnapshot::density and the marginals): the chapter-4 phase maps.
  bool phase_maps = false;
};

/// What the 2-D march did, step by step: the chapter-4 path_integration's diagnostics (docs/path-integration.md 4, 9),
/// in the march's units (x, v; SI), for path_integrate_second_order_transient's optional output.
struct MarchDiagnostics {
  double noise_intensity = NAN;                          // G of the march's v, (rate unit)^2 / s
  std::vector<path_integration::StepReport> steps = {};  // the balance after each main step (not the window's)
  std::vector<double> step_outflow = {};                 // each main step's own outflow (steps' order)
  bool window = false;                                   // the release window was taken
  path_integration::GridSpec window_grid = {};           // its grid
  double pause_at_leave = NAN;  // kappa = mu / b at the leave point and instant (reflection_drift, a stuck start)
};

/// The release window of a march (StickLineOptions::release) as `check` needs it: the leave's step, the window
/// grid and its sub-step kernel against the window's x nodes (the rule of docs/path-integration.md 8.1).
struct ReleaseWindowPlan {
  std::uint64_t leave_step = 0;
  path_integration::GridSpec grid = {};
  path_integration::KernelResolution resolution = {};
};
/// Marches the start to its leave and one step on (the engine's trial) to find the window; refused (invalid, why)
/// for a model without a 2-D stick line, a start not stuck on it, or a leave that is not a step instant.
Status release_window_plan(const ModelSystem& system, double S0, double noise_mean,
                           const path_integration::GridSpec& grid, double tau, const TransientStart& start,
                           const StickLineOptions& stick_line, ReleaseWindowPlan& plan);

/// The second-order model's (x, v) by the 2-D engine (path_integrator.hpp) from `start`, without a stick line (with
/// one for the kind of one_dof_line: a point start on the line, mean_v = g, starts stuck there); or,
/// for the kind of relative_frame, (theta, v) from rest (stuck at theta = 0, as monte_carlo's initial_state =
/// "rest") with the stick line, `grid` in (theta, v = Omega - q_f'), `start` unused; the snapshots then hold theta
/// as x and the free DOF's speed q_f' as the rate.
Status path_integrate_second_order_transient(
    const ModelSystem& system, double S0, double noise_mean, const path_integration::GridSpec& grid, double tau,
    const TransientStart& start, const std::vector<std::uint64_t>& output_steps, std::vector<TransientSnapshot>& out,
    const StickLineOptions& stick_line = {},
    const path_integration::ParallelFor& parallel = path_integration::serial_for(),
    MarchDiagnostics* diagnostics = nullptr);

}  // namespace drillsim::model_mc
