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
// Not run here (refused by structural_refusal, for `check`): first-order models (no second-order integrator
// applies), a [controller] drive, and contact_model = "stick_slip" (monte_carlo refuses it): their handling is the
// stochastic schemes' path today. A DOF at a prescribed speed Omega is eliminated: the integrator steps the free
// DOFs, loaded by -K_fd Omega t - C_fd Omega at the force instant (from rest, q_d = Omega t).
#pragma once

#include <cstddef>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <memory>
#include <string>
#include <vector>

#include "engines/model/model_system.hpp"

namespace drillsim::model_mc {

/// Why `integrator` cannot step this system ("" when it can), with what would serve.
[[nodiscard]] std::string structural_refusal(const ModelSystem& system, const std::string& integrator);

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

/// A block of samples, at rest at t = 0 (every DOF: structural_refusal excludes driven ones).
class StructuralBlock {
 public:
  Status start(const ModelSystem& system, const StructuralPlan& plan, std::size_t samples);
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

  const ModelSystem* system_ = nullptr;
  const StructuralPlan* plan_ = nullptr;
  std::unique_ptr<IntegratorBlock> block_ = {};
  const ForceInstantDisplacement* instant_ = nullptr;
  std::size_t count_ = 0;
  double instant_time_ = 0.0;      // s: the force instant of the last completed step
  std::vector<double> load_ = {};  // the free DOFs' load at the current force instant
  std::vector<double> forces_ = {}, next_ = {}, free_q_ = {}, free_v_ = {}, q_ = {}, v_ = {}, f_ = {};
  std::vector<double> slip_ = {}, target_ = {}, mu_ = {}, slope_ = {}, zero_ = {};  // per sample: the contact solve
  std::vector<std::uint8_t> converged_ = {}, slipping_ = {};
};

}  // namespace drillsim::model_mc
