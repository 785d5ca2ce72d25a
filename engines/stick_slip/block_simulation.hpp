// Central-difference integration of a block of single-DOF stick-slip samples (seed eqs 4.21, 4.22, 4.39) with
// stick/slip transitions located inside the step (drillsim/stick_slip.hpp).
//
// Slip is integrated in the kick-drift-kick form of the central-difference scheme (x_{n+1} - 2 x_n + x_{n-1} =
// dt^2 a_n with the damping averaged over the step, v_n = (v_{n-1/2} + v_{n+1/2}) / 2):
//   v_{n+1/2} = v_n + dt/2 a_n,   x_{n+1} = x_n + dt v_{n+1/2},
//   v_{n+1}   = (v_{n+1/2} + dt/2 (F_{n+1} - x_{n+1} + W_{n+1})) / (1 + c dt/2),
//   a_{n+1}   = F_{n+1} - c v_{n+1} - x_{n+1} + W_{n+1},
// with the noise W_n = sqrt(2 pi S0 / dt) U_n at the nodes (eq 4.39) and the bit torque F (eq 4.22's RHS) at
// the speed predicted by v_n + dt a_n (exact for Coulomb friction, O(dt^2) for a speed-dependent law).
// Stable for omega_n dt < 2 (dt~ < 2).
//
// Transitions are looked for on the smooth part of each step and then across the node's noise impulse
// dt/2 W_{n+1}, which acts at t_{n+1} itself (a crossing caused by the impulse happens at the node: locating it
// inside the step would only chase the same impulse again). A step whose values show a transition is redone
// for that sample alone: integrate to the located instant, switch stage, finish the step from there (at most
// `max_events_per_step` times; beyond that the step is completed without further transitions and counted in
// event_limit_hits()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <drillsim/stick_slip.hpp>
#include <vector>

#include "sdof_system.hpp"

namespace drillsim::sdof {

/// Noise on the kinetic friction in slip (a random process), or none.
struct NoiseSource {
  const RandomInput* process = nullptr;
  std::uint64_t seed = 0, stream = 0;
  double draw_step = 0.0;  // dt passed to draw(): dimensionless for unit "1", seconds for unit "N m"
  double scale = 1.0;      // multiplies a drawn value into a dimensionless force
  /// Stick-line crossings inside a step (docs/path-integration.md section 2.1): with a white noise of intensity
  /// `intensity` (G = 2 pi S0, dimensionless), an armed slipping sample whose speed along its slip direction
  /// stays above e at both ends of a step, at distances d0 and d1 from the band, touched it in between with the
  /// Brownian-bridge probability exp(-2 d0 d1 / (G dt)); it is drawn from one uniform of `bridge_stream` at
  /// (sample, step), and a crossing enters stick at the step's end where the rock can hold the bit (eq 4.21).
  bool bridge = false;
  std::uint64_t bridge_stream = 0;
  double intensity = 0.0;
};

class BlockSimulation {
 public:
  static constexpr int max_events_per_step = 8;

  /// Samples [first_sample, first_sample + count). `static_coefficients` (count values, or null for the law's
  /// own) must outlive the simulation. dt and t_start are dimensionless.
  BlockSimulation(const SdofSystem& system, const NoiseSource& noise, std::uint64_t first_sample, std::size_t count,
                  const double* static_coefficients, double dt, double t_start, std::size_t log_capacity);

  /// Initial states, before initialise().
  void start_in_stick(std::size_t i, double x);
  void start_in_slip(std::size_t i, double x, double v, int direction, bool armed);
  /// Draws the noise of node 0 and evaluates the torques at t_start.
  [[nodiscard]] Status initialise();
  /// Advances every sample by `steps` steps.
  [[nodiscard]] Status advance(std::uint64_t steps);

  [[nodiscard]] std::size_t size() const noexcept { return x_.size(); }
  [[nodiscard]] double time() const noexcept { return t_start_ + static_cast<double>(step_) * dt_; }
  [[nodiscard]] std::uint64_t step() const noexcept { return step_; }
  [[nodiscard]] double dt() const noexcept { return dt_; }
  [[nodiscard]] double x(std::size_t i) const noexcept { return x_[i]; }
  [[nodiscard]] double v(std::size_t i) const noexcept { return v_[i]; }
  /// v of every sample (count entries), for a block-wide observer.
  [[nodiscard]] const double* velocities() const noexcept { return v_.data(); }
  [[nodiscard]] bool sticking(std::size_t i) const noexcept { return contact_.sticking(i); }
  [[nodiscard]] const stick_slip::ContactBlock& contact() const noexcept { return contact_; }
  [[nodiscard]] std::uint64_t event_limit_hits() const noexcept { return event_limit_hits_; }
  /// Entries into stick found by the bridge test alone (no sign change at the step's ends).
  [[nodiscard]] std::uint64_t bridge_entries() const noexcept { return bridge_entries_; }
  /// Steps in which a path reached u = 0 where the rock cannot hold and was reflected (reflect_at_zero).
  [[nodiscard]] std::uint64_t reflections() const noexcept { return reflections_; }

 private:
  /// Node noise of every slipping sample (of all samples for a process with state, whose steps must all be
  /// drawn in order); a stuck sample gets its values on demand from noise_one() if it leaves.
  [[nodiscard]] Status draw_noise(std::uint64_t step, bool all);
  [[nodiscard]] Status noise_one(std::size_t i, std::uint64_t step, double& value);
  [[nodiscard]] Status resolve(std::size_t i, double t0, double noise_start, double noise_end);
  /// The close of a sample that step_kernels.hpp's common case left: its events at the step's end, or
  /// `unresolved` when a transition inside the step needs resolve().
  [[nodiscard]] Status close_one(std::size_t i, double t0, double t1, bool& unresolved);
  /// The bridge test of a slipping sample whose step ends, without a located event, at speed v_end.
  [[nodiscard]] bool bridge_crossed(std::size_t i, double v_end) const noexcept;
  /// The reversal at u = 0 of an unarmed slipping sample where the rock cannot hold the bit (eqs 4.8, 4.21), over
  /// a (sub-)step of length `span` that ends at t_end, x_end: from the path point v_start (after node t0's impulse)
  /// to the free end's node value v_free, whose path point is v_free + closing_impulse (eq 4.39). Sets `applied` and
  /// the end speed v_out if the path reached u = 0 in the step (Skorokhod reflection of the bridge plus the pause of
  /// the finite reversed friction; docs/ path-integration.md section 2.2) or did not (v_out = v_free: the bridge
  /// decides); leaves them alone far from the line or where the rock can hold.
  enum class PathEntry : std::uint8_t { entered, stays_in_slip, cannot_hold };
  /// The band test of an armed slipping sample on the path points after the node impulses at t0 and t1 (eq
  /// 4.39), with the Brownian bridge between them: enters stick inside the step where the rock holds (eqs 4.10,
  /// 4.21), or stays in slip, or reports that the rock cannot hold (the caller's band logic decides).
  [[nodiscard]] Status enter_on_path(std::size_t i, double t0, double noise_start, double v_end, double noise_end,
                                     PathEntry& outcome);
  /// Ends a slip step at (x_end, v_end): the torque at the new speed, the node's acceleration, arming.
  /// `closing_impulse` is the part of the node's impulse after t_end: v_end + it is the path point (eq 4.39).
  [[nodiscard]] Status commit_slip(std::size_t i, double t_end, double x_end, double v_end, double node_noise,
                                   double closing_impulse);
  [[nodiscard]] Status reflect_at_zero(std::size_t i, double t_end, double span, double v_start, double v_free,
                                       double closing_impulse, double x_end, bool& applied, double& v_out);
  [[nodiscard]] Status torque_one(std::size_t i, double time, double speed, bool stuck, double& torque,
                                  double* capacity);
  [[nodiscard]] double speed_along(std::size_t i, double u) const noexcept {
    return std::copysign(std::abs(u), static_cast<double>(contact_.direction(i)));
  }

  const SdofSystem& system_;
  NoiseSource noise_;
  std::uint64_t first_sample_;
  const double* static_;
  double dt_, t_start_;
  std::uint64_t step_ = 0;
  stick_slip::ContactBlock contact_;
  // State: position, velocity, opening acceleration (slip, incl. node noise), required friction and capacity
  // (stick) at the current node.
  std::vector<double> x_, v_, a_, required_, capacity_;
  // Per-step work arrays.
  std::vector<double> x_end_, v_half_, speed_, torque_, capacity_end_, noise_values_, noise_previous_, noise_state_;
  std::vector<std::uint8_t> flags_;
  TorqueScratch scratch_;
  std::uint64_t event_limit_hits_ = 0, bridge_entries_ = 0, reflections_ = 0;
  double bridge_cutoff_ = 0.0;  // 2 d0 d1 above it: the bridge exponent exceeds 40 (bridge_crossed)
};

}  // namespace drillsim::sdof
