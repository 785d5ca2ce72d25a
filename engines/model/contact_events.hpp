// Stick-slip events at the friction contacts of a ModelSystem (engines/model/model_system.hpp), for drives that
// hold a stick phase over finite time (a prescribed top speed, a motor torque, a controller).
//
// The rule is the seed's (eqs 3.6, 3.7, 4.10, 4.11, 4.21-4.23) through the shared state machine of
// drillsim/stick_slip.hpp (ContactBlock), not a copy of it:
//   slip -> stick  when the sliding speed u = q'_c - ground falls to the law's tolerance e after it exceeded e,
//                  and the torque that would hold the DOF, r, is within the static capacity s = F_N r_lever mu_s;
//                  the DOF then moves with the ground (u = 0 exactly, its rate equation replaced by a_c = 0);
//   stick -> slip  when |r| exceeds s; the DOF leaves in the direction of r with the kinetic friction at u = 0+.
// In stick the friction is the reaction -r; r is the DOF's net force without friction and without the random
// excitation: like the seed's eq 4.22 (W(t) in slip only), a white-noise value per step is not a bounded torque,
// and the static friction takes it up. The holding torque r = M_cc a_c needs M's row c to have no entry outside
// the diagonal (a lumped contact DOF: the two-inertia pendulum, the single-DOF models); make_stick_rule refuses
// any other model.
//
// Accuracy: transitions are detected at the ends of steps and located inside the step linearly (in the sliding speed
// u for an entry, in the holding torque r for a leave: O(dt^2) in the instant), and the state is moved to the located
// transition (step_with_stick), so no O(dt) switching error is left per transition: an entry at fraction f of the
// step puts the contact DOF at its Hermite position at f plus the ground's motion over the rest of the step (in stick,
// eq 4.21); a leave located at fraction f of the step before the one it is detected in adds the slip of the lag
// (1 - f) dt at the rate at u = 0+ (eq 4.8) and the held noise of that step (eq 4.22) to the step's end. The other
// DOFs of a multi-DOF model keep the stepper's end (they feel the switch through K and C only: O(dt^2)).
#pragma once

#include <cstddef>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <drillsim/stick_slip.hpp>
#include <string>
#include <vector>

#include "engines/model/model_system.hpp"

namespace drillsim::model_mc {

/// Per contact of the system: what the stick rule needs.
struct StickRule {
  std::vector<double> capacity;    // s = F_N r mu_s, N m (or N)
  std::vector<double> mass;        // M_cc of the contact DOF
  std::vector<double> slip_start;  // F_N r mu_k(0+): the friction as the DOF leaves stick
  double tolerance = 0.0;          // e of the friction law
  // Stick-line crossings inside a step (set_stick_line_crossings; empty: off): per contact the diffusion G of its
  // sliding speed, rad^2/s^3 (m^2/s^3 on a translation; 0: no white noise on that DOF), and the draws' stream.
  std::vector<double> crossing_diffusion;
  std::uint64_t crossing_seed = 0, crossing_stream = 0;
};

/// Refuses (invalid Status) a system without a friction law, two contacts on one DOF, or a contact DOF whose row
/// of M has an off-diagonal entry.
Status make_stick_rule(const ModelSystem& system, StickRule& rule);

/// Turns on the stick-line crossings inside a step (docs/path-integration.md section 2.1) for a white noise of
/// spectral density S0 (N^2 m^2 s on a rotation) at the model's excitation DOF: an armed slipping contact whose
/// sliding speed stays beyond the band at both ends of a step, at distances d0 and d1 from it, touched it in between
/// with the Brownian-bridge probability exp(-2 d0 d1 / (G dt)), drawn from one uniform of (seed, stream, sample,
/// step). It also turns on the reflection at u = 0 of an unarmed slipping contact that cannot hold (section 2.2,
/// eqs 4.8, 4.21): the bridge minimum from the second uniform of that key, the end s1 + L - mu L / b. Returns how many
/// contacts have G > 0 (none: S0 = 0, or the noise acts on another DOF).
std::size_t set_stick_line_crossings(const ModelSystem& system, double spectral_density, std::uint64_t seed,
                                     std::uint64_t stream, StickRule& rule);

/// Stick state of a block of samples, one ContactBlock per contact.
struct StickBlock {
  std::vector<stick_slip::ContactBlock> contacts;
  // Per-sample friction coefficients (set_sample_friction); empty: the law's own for every sample.
  std::vector<double> static_coefficient, kinetic_shift;  // samples each
  std::vector<double> capacity, slip_start;               // contacts x samples, as StickRule's per sample
  std::vector<double> nominal_mu, sample_mu, shifted_static, magnitude;  // scratch of the friction correction
  std::vector<double> required;  // contacts x samples: r at the last step's start (for locating a leave)
  std::vector<double> scratch_v, scratch_a, scratch_q, old_v, old_q;
  std::vector<std::uint8_t> leaving;  // contacts x samples
  // contacts x samples, set with `leaving`: the part of the previous step after the located leave, s (the lag the
  // leave detected at this step's start carries), and the slip rate at 0+ without the noise, rad/s^2 (or m/s^2).
  std::vector<double> leave_lag, leave_rate;
  std::vector<double> previous_xi;              // samples: the previous step's held noise (0 before the first)
  std::uint64_t first_sample = 0;               // the global index of the block's sample 0: the crossing draws' key
  std::vector<std::uint64_t> crossing_entries;  // contacts x samples: entries into stick by the crossing draw alone
  std::vector<std::uint8_t> bridged;            // contacts x samples, scratch: this step's band candidate is a crossing
};

/// Builds the block's state from (q, v) of `samples` samples: a contact at u = 0 starts in stick. `log_capacity`
/// transitions are reserved per sample (the log grows beyond it).
void start_stick(const ModelSystem& system, const StickRule& rule, std::size_t samples, const double* v,
                 std::size_t log_capacity, StickBlock& block);

/// Law coefficients per sample (random static and kinetic friction): sample i's law is the [friction] law with
/// static coefficient mu_s[i] (the seed's random mu1, eq 4.23) and kinetic coefficient mu_k[i] = mu_k + shift[i]
/// (mu2 of eq 4.8, or the exponential law's mu_c of eq 3.8, made random). For a law whose kinetic branch is
/// mu_k + (mu_s - mu_k) phi(|u|) (affine_kinetic_branch) that law is the law evaluated with the request's static
/// coefficient mu_s[i] - shift[i], plus shift[i]: exact for coulomb (phi = 0) and exponential (phi = exp(-gamma |u|)).
/// Null arrays: the law's own coefficient for that one. Sets the per-sample capacity F_N r mu_s[i] (eq 4.21) and
/// the friction as the DOF leaves stick, F_N r mu_i(0+).
void set_sample_friction(const ModelSystem& system, std::size_t samples, const double* static_coefficient,
                         const double* kinetic_shift, StickBlock& block);

/// The law's kinetic coefficient at sliding speed |u|, with the request's static coefficient `static_coefficient`
/// (null: the law's own), and its slope d mu / du in `slope` when not null.
double kinetic_at(const FrictionLaw& law, double u, const double* static_coefficient = nullptr,
                  double* slope = nullptr);

/// The law's kinetic coefficient mu_k: its kinetic branch far from stick (at a sliding speed of 1e9 tolerances).
[[nodiscard]] double law_kinetic_coefficient(const FrictionLaw& law);

/// Whether the law's kinetic branch has the form mu_k + (mu_s - mu_k) phi(|u|), tested at |u| = 0, e, 10 e, 100 e
/// and far from stick to 1e-12, and with `own_kinetic` whether its mu_k is independent of the request's static
/// coefficient (a kinetic coefficient a random one can replace): the laws for which set_sample_friction gives the
/// law with the sample's coefficients. Empty string when it has; else why not.
[[nodiscard]] std::string affine_kinetic_branch(const FrictionLaw& law, bool own_kinetic);

/// The slip phases of one sample's transition log inside a window: a slip phase runs from leaving stick to the next
/// entry into stick (the seed's first-passage time of Fig 4.13 is the first of them). A phase cut by either end of
/// the window (in slip at its start, or still slipping at its end) has no duration there: it is counted in `cut`,
/// never in the durations.
struct SlipPhases {
  std::size_t complete = 0, cut = 0;
  double mean = 0.0;   // s, over the complete phases (NaN without one)
  double first = 0.0;  // s, the first complete phase (NaN without one)
};

/// `times` / `kinds`: the log's `n` entries inside the window, in time order; `sticking_at_start`: the contact's
/// state at the window's start.
[[nodiscard]] SlipPhases slip_phases(const double* times, const std::int8_t* kinds, std::size_t n,
                                     bool sticking_at_start) noexcept;

/// A per-sample torque (or force) on one DOF, held over the step (a digital drive's zero-order hold): the motor
/// torque of a controller at the top. The DOF's row of M must be diagonal (check_lumped).
struct DriveTorque {
  std::size_t dof = 0;
  const double* values = nullptr;  // samples; null: none
};

/// Refuses (invalid Status naming `what`) a DOF coupled to another through M.
Status check_lumped(const ModelSystem& system, std::size_t dof, const std::string& what);

/// One step of `stepper` from t to t + dt with the stick rule: as step() of model_system.hpp for slipping
/// contacts; a sticking contact DOF keeps u = 0 while |r| <= s (imposed on the rates between the stepper's stages).
/// `step` is the step's index, the key of the stick-line crossing draws (rule.crossing_diffusion).
Status step_with_stick(const ModelSystem& system, const StickRule& rule, const StochasticStepper& stepper,
                       std::size_t samples, double time, double dt, double* q, double* v, const double* xi,
                       const DriveTorque& drive, StickBlock& block, Workspace& work, std::uint64_t step = 0) noexcept;

}  // namespace drillsim::model_mc
