// A ModelSystem (engines/model/model_system.hpp) stepped by a structural time integrator (drillsim/
// time_integrator.hpp: central_difference, newmark), a block of samples at a time: monte_carlo's [integrator] path.
//
// The integrator steps the linear part M q'' + C q' + K q = b (its plan factorises once); every per-sample force
// enters through the interface DOFs as g, at the force instant the plan states (t_k for the central difference,
// t_{k+1} for Newmark):
//     g = -f(q, q', t) + e xi
// with q and q' the displacement and velocity at the force instant, which depend on g linearly through the plan's
// gains (ForceInstantDisplacement, velocity_gain()). For a linear model the only interface DOF is the excitation
// DOF and g = e xi is explicit. With a nonlinear force every DOF is an interface DOF and g is the fixed point of
// g = -f(q_free + G_q g, q'_free + G_v g) + e xi, iterated per sample to 1e-13 relative: the step stays the
// integrator's own implicit (Newmark) or explicit (central difference, G_q = 0) rule. The iteration contracts when
// |G_q df/dq + G_v df/dq'| < 1, i.e. when dt resolves the stiffest tangent of f; a sample whose iteration does not
// converge stops the run with a message (reduce dt), nothing is clamped.
//
// A friction contact (contact_model = "slip_only": white noise on its DOF) is a set-valued force solved exactly
// within each iteration, given the other forces: with u0 the contact's sliding speed at the force instant without
// its friction, h = G_v,cc > 0 and S = F_N r (eq 4.21's capacity per unit coefficient),
//   |u0| <= h S mu(0+):  u = 0 and g_c = -u0 / h (the static friction holds the DOF at the ground speed),
//   else:                u = sgn(u0) w, w > 0 the root of w = |u0| - h S mu(w)  (Newton, per sample),
// the implicit (backward) rule for -S mu(|u|) sgn(u), whose slip branch has a root when h S |mu'| < 1.
//
// With contact_model = "stick_slip" (a StructuralStick given to start()) each contact carries the held-stick state of
// engines/model/contact_events.hpp (stick_slip::ContactBlock: the seed's rule, eqs 3.6, 3.7, 4.10, 4.21-4.23), and
// the tests run at the step, inside the same fixed point, on the integrator's own quantities (time_integrator.hpp):
//   the lock speed l (the speed a held DOF keeps over the step: the mean speed for the central difference, the end
//     velocity for Newmark) is the sliding speed the slip -> stick test reads (the band |l - ground| <= e);
//   the holding torque r is the interface force that makes the step's free acceleration zero, less the other forces
//     on the DOF (its nonlinear force, its random excitation: like eq 4.22, white noise is no bounded torque and
//     the static friction takes it up): the torque static friction must balance (eq 3.6);
//   stick:  while |r| <= s = F_N r mu_s (eq 4.21) the friction is the constraint force that holds l at the ground
//           speed (the stick phase as a constraint on the contact DOF, no odd-even oscillation); once |r| > s
//           (eq 4.23) the DOF leaves in the direction of r with the kinetic friction at 0+ over the step (eq 4.8);
//   slip:   the kinetic friction -d S mu(|u|) along the contact's slip direction d (eq 3.7's sgn(u) T1), implicit
//           in |u| like the rule above but with no static branch (which would hold a slipping DOF whenever |r + xi|
//           <= s, the noise in a hold test: issue 14) and free to carry u past zero; if l would fall into the band
//           and r is within s the step holds instead (enter stick), else the contact passes the band (disarmed until
//           |l| > e again) or reverses, the friction then solved again along -d in the same step.
// Random friction coefficients per sample (StickBlock's set_sample_friction, [static_friction] / [kinetic_friction]):
// each sample's capacity, its leaving friction and its slip law are its own, as on the stochastic path.
// A per-sample torque on a lumped free DOF (a controller's motor torque, held over the step) adds to that DOF's
// interface force. The integrator's hold() is told which contact DOFs were held (Newmark zeroes their acceleration).
//
// Not run here (refused by structural_refusal, for `check`): first-order models (no second-order integrator
// applies), and a [controller] drive without contact_model = "stick_slip". A DOF at a prescribed speed Omega is
// eliminated: the integrator steps the free DOFs, loaded by -K_fd Omega t - C_fd Omega at the force instant (from
// rest, q_d = Omega t).
#pragma once

#include <cstddef>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <memory>
#include <string>
#include <vector>

#include "engines/model/contact_events.hpp"
#include "engines/model/model_system.hpp"

namespace drillsim::model_mc {

/// Why `integrator` cannot step this system ("" when it can), with what would serve; `stick_events`: with
/// contact_model = "stick_slip" (which a [controller] needs).
[[nodiscard]] std::string structural_refusal(const ModelSystem& system, const std::string& integrator,
                                             bool stick_events);

struct StructuralPlan {
  std::shared_ptr<const IntegrationPlan> plan = {};
  std::vector<std::size_t> free = {};             // the integrator's DOF k is the model's DOF free[k]
  std::vector<std::ptrdiff_t> reduced = {};       // the model's DOF i is the integrator's reduced[i] (-1: driven)
  std::vector<double> load = {}, load_rate = {};  // the free DOFs' load at t: load + t load_rate (N or N m)
  std::vector<std::size_t> interfaces = {};       // the integrator's DOFs whose per-sample force the solver sets
  std::size_t excitation_slot = 0;                // index of the excitation DOF in `interfaces`
  bool iterate = false;                           // a nonlinear force or a contact: the fixed point of g each step
  double force_floor = 0.0;                       // N (or N m): absolute tolerance of the fixed point
};

/// Assembles the StructuralSystem of `system` and plans `integrator` at dt (a step above its stability limit is
/// refused with a message naming `dt_key`). `force_scale` sets the fixed point's absolute tolerance (1e-13 of it):
/// the random force's standard deviation at dt.
Status plan_structural(const ModelSystem& system, const TimeIntegrator& integrator, double dt,
                       const std::string& dt_key, double force_scale, StructuralPlan& out);

/// contact_model = "stick_slip" on the structural path: the rule, the block's contact states (start_stick() of
/// contact_events.hpp has set them from the initial state) and the per-sample drive torque, all owned by the caller.
struct StructuralStick {
  const StickRule* rule = nullptr;
  StickBlock* block = nullptr;
  DriveTorque drive = {};
};

/// A block of samples, at rest at t = 0 unless an initial state is given.
class StructuralBlock {
 public:
  /// `displacement` / `velocity`: the model's DOFs at t = 0, n x samples (null: at rest; a driven DOF keeps its
  /// prescribed motion, q_d = Omega t). `stick`: the held-stick state (null: contact_model = "slip_only").
  Status start(const ModelSystem& system, const StructuralPlan& plan, std::size_t samples,
               const StructuralStick* stick = nullptr, const double* displacement = nullptr,
               const double* velocity = nullptr);
  /// Step k from t_k = time: `xi` holds the samples' random force values at the excitation DOF over the step.
  Status step(double time, const double* xi);
  /// The model's DOF `dof` at the force instant of the last completed step (IntegratorBlock::displacement /
  /// velocity; a driven DOF: Omega t and Omega).
  void displacement(std::size_t dof, double* out) const noexcept;
  void velocity(std::size_t dof, double* out) const noexcept;

 private:
  Status solve_forces(double time, const double* xi);
  [[nodiscard]] double driven_speed(std::size_t dof) const noexcept;
  /// g at each contact DOF given the other interface forces (the implicit friction rule above).
  Status solve_contacts(double time);
  /// The friction at contact k (slot c) of the samples in select_, from target_ (the sliding speed without it) and
  /// direction_ (the sign of the speed it opposes): set-valued at u = 0 (the slip-only rule above), or the kinetic
  /// friction along direction_ (stick events, in slip).
  Status slip_friction(std::size_t k, std::size_t c, double time, bool set_valued);
  /// contact_model = "stick_slip": the held-stick rule above at contact k (slot c), given its slip-only friction;
  /// commit_events() logs the decisions of the converged iterate.
  enum class Decision : std::uint8_t;
  Status stick_contact(std::size_t k, std::size_t c, double time);
  Status commit_events(double time);

  const ModelSystem* system_ = nullptr;
  const StructuralPlan* plan_ = nullptr;
  std::unique_ptr<IntegratorBlock> block_ = {};
  const ForceInstantDisplacement* instant_ = nullptr;
  std::size_t count_ = 0;
  double instant_time_ = 0.0;      // s: the force instant of the last completed step
  std::vector<double> load_ = {};  // the free DOFs' load at the current force instant
  std::vector<double> forces_ = {}, next_ = {}, free_q_ = {}, free_v_ = {}, q_ = {}, v_ = {}, f_ = {};
  std::vector<double> slip_ = {}, target_ = {}, mu_ = {}, slope_ = {}, zero_ = {}, direction_ = {},
                      lock_ = {};  // per sample: the contact solve
  std::vector<std::uint8_t> converged_ = {}, slipping_ = {}, select_ = {};
  std::vector<double> friction_ = {};  // per sample: the contact's friction force of the current iterate
  // contact_model = "stick_slip": per contact x sample, the decision of the last iterate and what it logs.
  StructuralStick stick_ = {};
  const double* xi_ = nullptr;  // the step's random force (the holding torque leaves it out)
  std::vector<std::uint8_t> mode_ = {}, held_ = {};
  std::vector<std::int8_t> leave_direction_ = {};
  std::vector<double> fraction_ = {}, holding_ = {}, lock_end_ = {}, lock_previous_ = {}, position_ = {};
  std::vector<double> shifted_static_ = {};  // per sample: mu_s - shift (empty: the law's own coefficients)
};

}  // namespace drillsim::model_mc
