// Any ElementModel under the model contract (SDK ABI 4) as a system of ODEs a block of samples is stepped through:
//   second order:  M q'' = b + d - C q' - K q - f(q, q', t) + g(q') + e xi(t)
//   first order:   M w'  = b + d - C w         - f(w, t)     + g(w)  + e xi(t)
// b the static load, d the applied drives, f the model's nonlinear force, g the friction contacts
// (-F_N r mu(|u|) sgn(u), u = q' - ground speed), e xi the random force at the excitation DOF. A DOF driven at
// a prescribed speed keeps q' = Omega (its equation is dropped; the others see it through M, C, K).
//
// The contacts are evaluated as the law's slip force with sgn(0) = 0 and no stick state: these schemes are for
// systems with white noise in the equation of the contact DOF, where the diffusion leaves u = 0 at once and the
// stationary (Fokker-Planck) density has no atom at u = 0 (docs/benchmarks.md). A stick phase held over finite
// time (a deterministic or coloured drive) is the chapter solvers' event handling (drillsim/stick_slip.hpp).
//
// Samples are batched in structure-of-arrays layout, DOF i of sample s at [i * samples + s] (the contract's).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <string>
#include <vector>

namespace drillsim::model_mc {

struct ModelSystem {
  const ElementModel* model = nullptr;
  const FrictionLaw* friction = nullptr;
  const BitRockLaw* bit_rock = nullptr;  // the law of the bit-rock contacts (null: the model has none)
  std::size_t dofs = 0;
  bool first_order = false;
  bool nonlinear = false;
  Eigen::MatrixXd mass, damping, stiffness;
  Eigen::VectorXd load;                      // b + applied drives
  std::vector<std::size_t> free_dofs;        // DOFs not driven at a prescribed speed
  std::vector<std::size_t> driven_dofs;      // DOFs at a prescribed speed
  std::vector<double> driven_speed;          // their speeds
  std::vector<std::size_t> controlled_dofs;  // DOFs whose torque a [controller] sets each step (free DOFs)
  Eigen::MatrixXd free_mass_inverse;         // (M restricted to the free DOFs)^-1
  // Friction contacts, and bit-rock contacts as their friction part (law = bit_rock, normal_force W, lever_arm r_b).
  std::vector<ContactPoint> contacts;
  std::size_t excitation_dof = 0;
  // Bit-rock contacts: the law's rotary speed (its harmonic's frequency), and the sliding speed at which cutting_torque
  // evaluates the slip branch with the [friction] law's coefficient there (the friction part it takes off).
  double bit_top_speed = 0.0;              // rad/s
  double bit_reference_speed = 0.0;        // rad/s
  double bit_reference_coefficient = 0.0;  // mu(bit_reference_speed)
  // Bit-rock contacts: the cutting torque in stick is the slip one, a + b sin(omega_1 t) (seed chapter 3, eq 3.9: T0
  // in both stages, monte_carlo's stick_cutting_torque = "harmonic"), not the law's stick value a (eq 4.7).
  bool harmonic_in_stick = false;
};

/// Assembles the system; refuses (invalid Status) what these schemes cannot run: a bit-rock contact without a
/// `bit_rock` law (the solvers that do not pass one), or whose law is not of the cutting-plus-friction form above, a
/// friction contact without a [friction] law, a first-order model with a non-zero K or a prescribed speed.
Status make_system(const ElementModel& model, const FrictionLaw* friction, ModelSystem& out,
                   const BitRockLaw* bit_rock = nullptr);

/// The cutting torque of a bit-rock contact at time t (N m, on its DOF, positive along the ground's rotation): the
/// law's torque without its friction part, in stick (eq 4.7: a; with system.harmonic_in_stick the slip value, eq 3.9)
/// or in slip (a + b sin(omega_1 t)). 0 for a friction contact. NaN if the law fails.
[[nodiscard]] double cutting_torque(const ModelSystem& system, const ContactPoint& contact, double time,
                                    bool sticking) noexcept;

/// Refuses (invalid Status naming `solver`) a model whose top drive waits for a [controller]: only monte_carlo
/// runs one, and without it the top would run free.
Status require_no_controller(const ModelSystem& system, const std::string& solver);

enum class Scheme { euler_maruyama, heun };
[[nodiscard]] const char* to_string(Scheme scheme) noexcept;
/// One line naming the scheme and its order, for run.json / summary.json.
[[nodiscard]] std::string method(Scheme scheme, bool first_order);

/// Spectral radius of the scheme's one-step map of the linear part (free DOFs) at step dt; above 1 the linear
/// part alone grows, so the step is refused. largest_stable_step() bisects for the limit (inf if none below 1e6 dt).
[[nodiscard]] double step_map_radius(const ModelSystem& system, Scheme scheme, double dt);
[[nodiscard]] double largest_stable_step(const ModelSystem& system, Scheme scheme, double dt);

/// Per-block scratch space (one per kernel call).
struct Workspace {
  std::vector<double> rhs, force, speed, coefficient;
  std::vector<double> q1, v1, a0, a1;
};

/// Rates for a block of B samples: a = q'' (second order) or w' (first order), n x B SoA. `q` is null for a
/// first-order model; `xi` holds the B random force values at the excitation DOF (null for none).
Status rates(const ModelSystem& system, std::size_t samples, double time, const double* q, const double* v,
             const double* xi, double* a, Workspace& work) noexcept;

/// The built-in stepper of a scheme (drillsim::euler_maruyama_step / stochastic_heun_step of the integrator SDK, the
/// same functions the euler_maruyama and stochastic_heun plugins step with): monte_carlo's default without an
/// [integrator] table. Immutable, shared.
[[nodiscard]] const StochasticStepper& builtin_stepper(Scheme scheme) noexcept;

/// Advances (q, v) of B samples from t to t + dt with `stepper` (a plugin's StochasticStepper, or builtin_stepper())
/// over the model's rates; xi is the random force held over the step (the white-noise value sqrt(2 pi S0 / dt) U
/// carries the increment of the Wiener process over the step: xi dt).
Status step(const ModelSystem& system, const StochasticStepper& stepper, std::size_t samples, double time, double dt,
            double* q, double* v, const double* xi, Workspace& work) noexcept;

/// Sizes the workspace's scratch for a step of `samples` samples and returns the step's description (state in place).
StochasticStep stochastic_step(const ModelSystem& system, std::size_t samples, double time, double dt, double* q,
                               double* v, Workspace& work);

/// S0 of an input whose sampled variance scales as 1 / dt with no state (white noise: variance(dt / 2) is twice
/// variance(dt)), S0 = variance(dt) dt / (2 pi); NaN for any other input.
[[nodiscard]] double white_noise_density(const RandomInput& input, double dt);

/// The unit of a DOF's coordinate as a key suffix: "m" -> "m"; for a first-order model, whose DOF unit is its
/// rate's, "rad/s" -> "rad"; "" -> "1".
[[nodiscard]] std::string coordinate_unit(const ElementModel& model, std::size_t dof);

/// The initial state at rest with the driven DOFs at their speeds (q = 0), n x B each.
void start_at_rest(const ModelSystem& system, std::size_t samples, double* q, double* v) noexcept;

}  // namespace drillsim::model_mc
