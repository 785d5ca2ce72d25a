// Monte Carlo sample paths of the nonlinear axial-torsional string (seed eq 5.14) by the Newmark scheme of eqs
// 5.33, 5.34 with the true bit-rock forces (section 5.5: "deterministic Newmark integration" of each sample):
//   E0 (v' - v) = -dt [C v + K (q + dt/2 v)] + dt F0 + dt/2 (F_bit(n) + F_bit(n+1)) + dt w e_a - (C + dt/2 K) b P
//   q' = q + dt/2 (v + v') + b P,        b = M^-1 e_a sqrt(2 pi S0) dt sqrt(dt) / sqrt(12)
// with w the excitation's value over the step (white noise: sqrt(2 pi S0 / dt) N, so dt w = sqrt(dt) B N) and
// P the independent within-step term of eq 5.34 (drawn only for white noise). The bit forces at n+1 are implicit:
// since E0^-1 is fixed, the end-of-step bit state (d', omega') solves a two-unknown system
//   d'     = d*     - dt^2/4 (G_aa WOB' + G_at TOB'),  G = E0^-1 restricted to the bit's DOFs
//   omega' = omega* - dt/2   (G_ta WOB' + G_tt TOB')
// by Newton's method with a backtracking line search, one law call per Newton iteration for a block of samples.
// No back-rotation (section 5.4): where the solution would need omega' < 0 the bit sticks, omega' = 0, and TOB' is
// the reaction that holds it (below the slip torque at omega = +0, so the bit stays until the string's torque
// exceeds the cutting torque plus the static friction).
//
// A controlled top (BitSystem::controlled, docs/control.md 9a): each step the controller reads what the rig
// measures at the start of the step (the last completed instant): the top speed Omega + v_top and the surface
// torque T_s = (K q + C v - F0)_top, the string's torque on the drive (its top node's share of the rigid-rotation
// drag included, so that T_s = T_m in steady rotation), and the delayed bit speed if it asks for it. It sets the
// motor torque T_m, held through the step (zero-order hold): its impulse dt T_m enters the right side of eq 5.33
// before E0 is solved, so the predictor, and through it the implicit bit solve, sees this step's T_m exactly.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <drillsim/random_block.hpp>
#include <drillsim/sdk.hpp>
#include <utility>
#include <vector>

#include "bit_system.hpp"
#include "newmark_step.hpp"

namespace drillsim::at {

struct SamplerSettings {
  std::size_t steps = 0;
  std::vector<std::size_t> record_steps;  // ascending; step 0 is the initial state
  const RandomInput* excitation = nullptr;
  std::size_t noise_dof = 0;
  NoiseIntensity noise;  // white: adds the within-step term of eq 5.34
  std::uint64_t seed = 0, noise_stream = 0, bridge_stream = 0;
  std::size_t block = 32;  // samples advanced together
  std::size_t max_newton_iterations = 60;
  std::size_t analysis_start_step = 0;     // the window (analysis_start_step, steps] of the per-sample summary
  const Controller* controller = nullptr;  // required with a controlled top (BitSystem::controlled)
  std::size_t bit_speed_delay_steps = 0;   // the downhole measurement's delay / dt (controller->uses_bit_speed())
  // The instruction-set copy of the step's kernels (sampler_kernels.hpp); the results do not depend on it. A
  // level this CPU lacks is refused by the constructor.
  SimdLevel simd_level = active_simd_level();
};

/// Per-sample values after the records (SamplerSummary::size of them).
enum SamplerSummary : std::size_t {
  stuck_steps = 0,        // steps in the window that end with the bit stuck (omega = 0)
  saturated_steps,        // steps the drive's torque or power limit acted (NaN without a controlled top)
  top_speed_error_max,    // rad/s: max |Omega_t - Omega_set| in the window (NaN without a controlled top)
  surface_torque_change,  // N m: max |T_s - T_s(0)| over the run (NaN without a controlled top)
  angular_momentum_end,   // N m s: 1_t' M (Omega 1_t + v) at the end, string and drive (NaN without one)
  summary_size,
};

class NewmarkSampler {
 public:
  NewmarkSampler(const BitSystem& system, const NewmarkStep& step, const StaticState& initial,
                 SamplerSettings settings);

  /// Per sample: the depth of cut at every record step, then the bit speed (rad/s) at every record step, then the
  /// SamplerSummary.
  [[nodiscard]] std::size_t values_per_sample() const noexcept {
    return 2 * settings_.record_steps.size() + summary_size;
  }
  /// Thread-safe: all scratch is local. Samples are independent: the values depend only on (seed, sample).
  Status run(std::uint64_t first_sample, std::size_t count, double* out) const;

 private:
  Status run_block(std::uint64_t first_sample, std::size_t count, double* out) const;

  const BitSystem& system_;
  const NewmarkStep& step_;
  const StaticState& initial_;
  SamplerSettings settings_;
  std::vector<double> g_axial_, g_torsional_;  // E0^-1 e_a, E0^-1 e_t
  std::vector<double> bridge_, bridge_force_;  // b and (C + dt/2 K) b
  double a_aa_ = 0, a_at_ = 0, b_ta_ = 0, b_tt_ = 0;
  bool coupled_ = false;
  // A controlled top: the nonzero entries (column, value) of the top's rows of K and C, and 1_t' M (torsional DOFs).
  std::vector<std::pair<std::size_t, double>> top_stiffness_, top_damping_;
  std::vector<double> torsional_momentum_;
  std::vector<unsigned char> torsional_;  // 1: a rotation DOF
};

}  // namespace drillsim::at
