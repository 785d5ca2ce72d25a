// One block of Monte Carlo samples of the torsional FEM string with stick-slip at the bit (seed 3.4-3.5),
// integrated by the planned TimeIntegrator, with the stick/slip state machine of drillsim/stick_slip.hpp (the
// component the single-DOF model uses).
//
// Each step, at the integrator's force instant tau (t_i for the central difference, t_{i+1} for Newmark):
//   slip   T = cutting(tau) + sgn(u) W r_b mu(|u|) + xi(tau)   (eqs 3.5, 3.7-3.9), with u the relative speed at
//          tau. u depends on T through the step (u = u_free - h T), so T is solved implicitly: the law is
//          linearised about the speed predicted with the previous step's torque (one Newton step; exact for
//          Coulomb friction, O((h dT)^2) for the exponential law).
//   stick  the bit is held to the rock (relative lock speed 0, eq 3.7's |u| <= e stage): T is the torque that
//          holds it, and r = T - a the friction that must be transmitted (eq 3.6: r <= W r_b mu1).
// Transitions (leave when |r| exceeds W r_b mu1, enter when |u| falls to e after exceeding it, if the contact
// can hold, reversal when u crosses zero) are located between the force instants by the shared component and
// logged; the switch itself acts from the step in which it is detected. The noise xi acts in slip only: in
// stick the friction is a reaction, and a white noise added to it would make the leave instant depend on dt
// (docs/torsional-fem.md).
//
// A controlled top (torsional_bar top_drive = "controller", docs/control.md): the top node is a free DOF with the
// drive inertia, the integrator's interface 1. Each step the [controller] reads what the rig measures at the last
// completed force instant (top speed, surface torque T_s = (K (theta - Omega t 1) + C (theta' - Omega 1))_top, the
// string's torque on the drive relative to the rigid rotation at the set speed, and the delayed bit speed) and
// sets the motor torque T_m held through the step (a digital drive's zero-order hold, one step of sampling lag).
// The bit's free speeds are corrected by the interface gains d u_bit / d T_m before the bit torque is solved, so
// the bit sees this step's T_m exactly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <vector>

#include "string_setup.hpp"

namespace drillsim::torsional {

enum class InitialState {
  rest,         // string at rest in the real frame, top (a controlled one too) starting at full speed, bit stuck
  steady_slip,  // static twist under the slip torque at u = Omega, rotating rigidly, bit slipping
};

struct RunOptions {
  std::size_t steps = 0;          // N: force instants t_j = j dt, j = 0..N (duration N dt)
  std::size_t output_stride = 1;  // output every stride instants
  std::size_t output_first = 0;   // first output instant index (a multiple of the stride)
  std::size_t output_count = 0;
  InitialState initial = InitialState::rest;
  std::size_t log_capacity = 256;  // transitions reserved per sample; the log grows beyond it
  double analysis_start = 0.0;     // s: window [analysis_start, N dt] of the stick fraction and cycle statistics
  // The representative points (seed 3.6.2, Fig 3.7): the leave nearest `leave_reference` among the leaves in the
  // analysis window that start a main slip, one lasting at least `minimum_slip` (a negative value:
  // representative_fraction times the longest slip of the sample's own analysis window), and the entry that ends that
  // slip. Short slips inside a stick stage (the harmonic cutting torque lifting the required friction to the capacity
  // for a moment) are not representative points.
  double leave_reference = 0.0;  // s
  double minimum_slip = -1.0;    // s
  double representative_fraction = 0.5;
  // The noise xi acts in slip only (default): in stick the friction is a reaction, and a white noise in the hold
  // condition makes the leave instant depend on dt (its sampled values grow as dt^-1/2, eq 3.17). With this
  // flag it also enters the hold condition, |held - cutting - xi| <= W r_b mu1 (a reading of eq 3.9).
  bool noise_in_stick = false;
  const StudyContext* context = nullptr;  // for Ctrl-C, may be null
};

/// Indices of the per-sample summary after the three histories.
enum SummaryIndex : std::size_t {
  leave_near = 0,    // s: the representative leave-stick instant (NaN: none)
  enter_near,        // s: the entry that ends its slip
  stick_time,        // s: time in stick in the analysis window
  stick_fraction,    // 1: stick_time / window length
  stick_ratio,       // 1: stick time / time over the complete cycles in the window (eq 4.40's R), NaN if none
  leaves,            // leave-stick transitions in the window
  entries,           // enter-stick transitions in the window
  slip_duration,     // s: enter_near - leave_near
  stick_duration,    // s: from enter_near to the next main leave (short slips inside it included)
  period,            // s: from leave_near to the next main leave
  longest_slip,      // s: the longest slip that starts and ends in the analysis window
  main_slips,        // main slips (see RunOptions) starting in the analysis window: the stick-slip cycles
  lost_transitions,  // transitions beyond the log capacity (not stored)
  // A controlled top (StringSetup::controlled; NaN otherwise):
  saturated_steps,        // steps the drive's torque or power limit acted
  top_speed_error_max,    // rad/s: max |Omega_t - Omega_set| in the analysis window
  surface_torque_change,  // N m: max |T_s - T_s(0)| over the run
  angular_momentum_end,   // N m s: 1' M q' at the end (string and drive)
  summary_size,
};

/// Per sample: bit angle (seed frame, rad), bit speed (seed frame, rad/s) and stick flag at each output time,
/// then the summary.
[[nodiscard]] inline std::size_t values_per_sample(const RunOptions& options) {
  return 3 * options.output_count + summary_size;
}

/// One logged stick/slip transition.
struct TransitionRecord {
  double time = 0.0;   // s
  double angle = 0.0;  // rad, bit angle (seed frame) at the transition
  bool leave = false;  // leave stick (true) or enter stick
};

/// Runs samples [first_sample, first_sample + count) and writes values_per_sample() doubles per sample to `out`.
/// Without `with_noise` the bit torque input contributes only its mean (the deterministic reference). With `log`,
/// the transitions of the block's first sample are copied into it.
Status run_block(const StringSetup& setup, const RunOptions& options, std::uint64_t first_sample, std::size_t count,
                 bool with_noise, double* out, std::vector<TransitionRecord>* log = nullptr) noexcept;

}  // namespace drillsim::torsional
