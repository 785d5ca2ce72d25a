#include "model_system.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace drillsim::model_mc {

namespace {

using Block = Eigen::Map<Eigen::MatrixXd>;
using ConstBlock = Eigen::Map<const Eigen::MatrixXd>;

/// The linear part's state matrix over the free DOFs: [[0, I], [-M^-1 K, -M^-1 C]] or -M^-1 C (first order).
Eigen::MatrixXd free_state_matrix(const ModelSystem& s) {
  const auto nf = static_cast<Eigen::Index>(s.free_dofs.size());
  Eigen::MatrixXd C(nf, nf), K(nf, nf);
  for (Eigen::Index i = 0; i < nf; ++i)
    for (Eigen::Index j = 0; j < nf; ++j) {
      C(i, j) = s.damping(static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(i)]),
                          static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(j)]));
      K(i, j) = s.stiffness(static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(i)]),
                            static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(j)]));
    }
  if (s.first_order) return -s.free_mass_inverse * C;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * nf, 2 * nf);
  A.topRightCorner(nf, nf).setIdentity();
  A.bottomLeftCorner(nf, nf) = -s.free_mass_inverse * K;
  A.bottomRightCorner(nf, nf) = -s.free_mass_inverse * C;
  return A;
}

/// One sample of the bit-rock law at the law's relative speed `speed` (ground - q', the seed's omega_0 - omega_b).
Status evaluate_bit(const BitRockLaw& law, const FrictionLaw& friction, double weight, double top_speed, double time,
                    double speed, bool sticking, double& torque, double* capacity) noexcept {
  const std::uint8_t stick = sticking ? 1 : 0;
  BitRockRequest request;
  request.count = 1;
  request.time = time;
  request.top_speed = top_speed;
  request.angular_velocity = &speed;
  request.sticking = &stick;
  request.friction = &friction;
  request.applied_weight_on_bit = &weight;
  request.torque_on_bit = &torque;
  request.static_torque_capacity = capacity;
  return law.evaluate(request);
}

double friction_coefficient(const FrictionLaw& friction, double speed) {
  double magnitude = std::abs(speed), mu = 0.0;
  FrictionRequest request;
  request.count = 1;
  request.sliding_speed = &magnitude;
  request.coefficient = &mu;
  friction.kinetic(request);
  return mu;
}

/// A bit-rock contact as a friction contact plus a cutting torque (model_system.hpp): r_b from the law's static
/// capacity W r_b mu_s (eq 4.8), then the form TOB(u, t) - W r_b mu(|u|) sgn(u) = T_cut(t) checked at three instants
/// and seven speeds of both signs to 1e-9 relative; a law with another form (a depth-of-cut law) is refused.
Status bit_rock_as_friction(const BitRockLaw& law, const FrictionLaw& friction, const ElementModel& model,
                            ContactPoint& contact, ModelSystem& out) {
  const std::string where = "[bit_rock] at DOF " + std::to_string(contact.dof) + ": ";
  const double weight = contact.normal_force, mu_s = friction.static_coefficient();
  if (!(weight > 0.0)) return Status::invalid(where + "the model gives the contact no positive weight on bit");
  if (!(mu_s > 0.0)) return Status::invalid(where + "the [friction] law has no positive static coefficient");
  const double point_speed = model.operating_point().top_speed;
  out.bit_top_speed = std::isfinite(point_speed) ? point_speed : std::abs(contact.ground_speed);
  const double e = friction.stick_tolerance();
  out.bit_reference_speed = 100.0 * (e > 0.0 ? e : 1e-3);
  out.bit_reference_coefficient = friction_coefficient(friction, out.bit_reference_speed);
  double stick_torque = 0.0, capacity = 0.0;
  DRILLSIM_TRY(evaluate_bit(law, friction, weight, out.bit_top_speed, 0.0, 0.0, true, stick_torque, &capacity));
  if (!(capacity > 0.0) || !std::isfinite(capacity))
    return Status::invalid(where + "the law gives no positive static torque capacity (W r_b mu_s, eq 4.8)");
  contact.lever_arm = capacity / (weight * mu_s);  // r_b
  const double arm = weight * contact.lever_arm;
  const double reference = e > 0.0 ? e : 1e-3;
  for (double time : {0.0, 0.7, 2.9}) {
    double torque = 0.0;
    DRILLSIM_TRY(
        evaluate_bit(law, friction, weight, out.bit_top_speed, time, out.bit_reference_speed, false, torque, nullptr));
    const double cutting = torque - arm * out.bit_reference_coefficient;
    for (double speed : {0.5, -0.5, 3.0, -3.0, 1e3, -1e3, -100.0}) {
      const double u = speed * reference;
      DRILLSIM_TRY(evaluate_bit(law, friction, weight, out.bit_top_speed, time, u, false, torque, nullptr));
      const double predicted = cutting + std::copysign(arm * friction_coefficient(friction, u), u);
      if (!(std::abs(torque - predicted) <= 1e-9 * std::max({1.0, std::abs(torque), arm})))
        return Status::invalid(where + "the law's torque at t = " + std::to_string(time) + " s, bit speed " +
                               std::to_string(u) + " rad/s is " + std::to_string(torque) +
                               " N m, not a cutting torque plus the [friction] law's W r_b mu sgn (" +
                               std::to_string(predicted) +
                               " N m, eqs 4.7-4.8): this law runs with the chapter solvers only");
    }
  }
  return Status::ok();
}

}  // namespace

double cutting_torque(const ModelSystem& s, const ContactPoint& c, double time, bool sticking) noexcept {
  if (c.law != ContactPoint::Law::bit_rock || s.bit_rock == nullptr) return 0.0;
  if (s.harmonic_in_stick) sticking = false;  // eq 3.9: T0 = a + b sin(N omega t) in stick too
  double torque = 0.0;
  const double speed = sticking ? 0.0 : s.bit_reference_speed;
  const Status status =
      evaluate_bit(*s.bit_rock, *s.friction, c.normal_force, s.bit_top_speed, time, speed, sticking, torque, nullptr);
  if (!status) return std::numeric_limits<double>::quiet_NaN();
  return sticking ? torque : torque - c.normal_force * c.lever_arm * s.bit_reference_coefficient;
}

Status require_no_controller(const ModelSystem& system, const std::string& solver) {
  if (system.controlled_dofs.empty()) return Status::ok();
  return Status::invalid("[model] has its top driven by a controller (top_drive = \"controller\"), which " + solver +
                         " does not run: use monte_carlo with a [controller], or top_drive = \"speed\" / \"torque\"");
}

Status make_system(const ElementModel& model, const FrictionLaw* friction, ModelSystem& out,
                   const BitRockLaw* bit_rock) {
  out = ModelSystem{};
  out.model = &model;
  out.friction = friction;
  out.bit_rock = bit_rock;
  out.dofs = model.dof_count();
  out.first_order = model.order() == ModelOrder::first;
  out.nonlinear = model.has_nonlinear_force();
  const auto n = static_cast<Eigen::Index>(out.dofs);
  if (n == 0) return Status::invalid("[model] has no DOFs");
  out.mass.setZero(n, n), out.damping.setZero(n, n), out.stiffness.setZero(n, n);
  out.load.setZero(n);
  DRILLSIM_TRY(model.assemble(out.mass.data(), out.damping.data(), out.stiffness.data()));
  DRILLSIM_TRY(model.static_load(out.load.data()));
  if (out.first_order && out.stiffness.cwiseAbs().maxCoeff() != 0.0)
    return Status::invalid("[model] is a first-order model with a non-zero K (rule: its state is a rate: K = 0)");
  std::vector<bool> driven(out.dofs, false);
  for (const BoundaryDrive& drive : model.drives()) {
    if (drive.dof >= out.dofs) return Status::invalid("[model] declares a drive on DOF " + std::to_string(drive.dof));
    if (drive.kind == BoundaryDrive::Kind::applied_force) {
      out.load(static_cast<Eigen::Index>(drive.dof)) += drive.value;
      continue;
    }
    if (drive.kind == BoundaryDrive::Kind::controller_torque) {
      out.controlled_dofs.push_back(drive.dof);
      continue;
    }
    if (out.first_order)
      return Status::invalid("[model] is first order with a prescribed speed (rule: a driven rate is no state)");
    driven[drive.dof] = true;
    out.driven_dofs.push_back(drive.dof);
    out.driven_speed.push_back(drive.value);
  }
  for (std::size_t i = 0; i < out.dofs; ++i)
    if (!driven[i]) out.free_dofs.push_back(i);
  if (out.free_dofs.empty()) return Status::invalid("[model] has every DOF driven at a prescribed speed");
  const auto nf = static_cast<Eigen::Index>(out.free_dofs.size());
  Eigen::MatrixXd free_mass(nf, nf);
  for (Eigen::Index i = 0; i < nf; ++i)
    for (Eigen::Index j = 0; j < nf; ++j)
      free_mass(i, j) = out.mass(static_cast<Eigen::Index>(out.free_dofs[static_cast<std::size_t>(i)]),
                                 static_cast<Eigen::Index>(out.free_dofs[static_cast<std::size_t>(j)]));
  Eigen::LLT<Eigen::MatrixXd> factor(free_mass);
  if (factor.info() != Eigen::Success) return Status::invalid("[model] M is not positive definite");
  out.free_mass_inverse = factor.solve(Eigen::MatrixXd::Identity(nf, nf));
  for (ContactPoint contact : model.contacts()) {
    if (contact.dof >= out.dofs)
      return Status::invalid("[model] declares a contact on DOF " + std::to_string(contact.dof));
    const bool bit = contact.law == ContactPoint::Law::bit_rock;
    if (bit && bit_rock == nullptr)
      return Status::invalid("[model] has a bit-rock contact at DOF " + std::to_string(contact.dof) + " (slot [" +
                             contact.slot +
                             "]), which this solver does not run: use monte_carlo (with [bit_rock] and [friction]) or "
                             "the chapter solvers (stick_slip_monte_carlo, path_integration, torsional_monte_carlo, "
                             "statistical_linearisation)");
    if (driven[contact.dof]) return Status::invalid("[model] has a contact on a DOF driven at a prescribed speed");
    if (friction == nullptr)
      return Status::invalid("[model] has a " + std::string(bit ? "bit-rock" : "friction") + " contact at DOF " +
                             std::to_string(contact.dof) + " (slot [" + contact.slot +
                             "]) but the config has no [friction] law");
    if (bit) DRILLSIM_TRY(bit_rock_as_friction(*bit_rock, *friction, model, contact, out));
    out.contacts.push_back(contact);
  }
  const std::ptrdiff_t excitation = model.dof(dof_roles::excitation);
  out.excitation_dof = excitation >= 0 ? static_cast<std::size_t>(excitation) : 0;
  if (excitation >= 0 && driven[out.excitation_dof])
    return Status::invalid("[model] has its excitation on a DOF driven at a prescribed speed");
  return Status::ok();
}

const char* to_string(Scheme scheme) noexcept { return scheme == Scheme::heun ? "heun" : "euler_maruyama"; }

std::string method(Scheme scheme, bool first_order) {
  if (scheme == Scheme::heun) return "stochastic Heun (predictor-corrector, additive noise: weak order 2)";
  return first_order ? "Euler-Maruyama (weak order 1)"
                     : "semi-implicit Euler-Maruyama (velocity first, then displacement: weak order 1)";
}

double step_map_radius(const ModelSystem& system, Scheme scheme, double dt) {
  const Eigen::MatrixXd A = free_state_matrix(system);
  const Eigen::Index m = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  Eigen::MatrixXd map;
  if (scheme == Scheme::heun) {
    map = I + dt * A + 0.5 * dt * dt * A * A;
  } else if (system.first_order) {
    map = I + dt * A;
  } else {
    // v' = v + dt (Aq q + Av v), q' = q + dt v'.
    const Eigen::Index nf = m / 2;
    const Eigen::MatrixXd Aq = A.bottomLeftCorner(nf, nf), Av = A.bottomRightCorner(nf, nf);
    const Eigen::MatrixXd In = Eigen::MatrixXd::Identity(nf, nf);
    map.resize(m, m);
    map.topLeftCorner(nf, nf) = In + dt * dt * Aq;
    map.topRightCorner(nf, nf) = dt * (In + dt * Av);
    map.bottomLeftCorner(nf, nf) = dt * Aq;
    map.bottomRightCorner(nf, nf) = In + dt * Av;
  }
  return map.eigenvalues().cwiseAbs().maxCoeff();
}

double largest_stable_step(const ModelSystem& system, Scheme scheme, double dt) {
  constexpr double limit = 1.0 + 1e-12;
  double low = 0.0, high = dt;
  while (step_map_radius(system, scheme, high) <= limit) {
    low = high;
    high *= 2.0;
    if (high > 1e6 * dt) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (low + high);
    (step_map_radius(system, scheme, mid) <= limit ? low : high) = mid;
  }
  return low;
}

Status rates(const ModelSystem& s, std::size_t samples, double time, const double* q, const double* v, const double* xi,
             double* a, Workspace& w) noexcept {
  try {
    const auto B = static_cast<Eigen::Index>(samples), n = static_cast<Eigen::Index>(s.dofs);
    w.rhs.resize(s.dofs * samples);
    Block rhs(w.rhs.data(), B, n);
    const ConstBlock V(v, B, n);
    rhs.noalias() = -V * s.damping.transpose();
    if (!s.first_order) rhs.noalias() -= ConstBlock(q, B, n) * s.stiffness.transpose();
    rhs.rowwise() += s.load.transpose();
    if (s.nonlinear) {
      w.force.resize(s.dofs * samples);
      ForceBlock block;
      block.samples = samples;
      block.time = time;
      block.displacement = s.first_order ? nullptr : q;
      block.velocity = v;
      block.force = w.force.data();
      DRILLSIM_TRY(s.model->nonlinear_force(block));
      rhs -= ConstBlock(w.force.data(), B, n);
    }
    if (!s.contacts.empty()) {
      w.speed.resize(samples);
      w.coefficient.resize(samples);
      for (const ContactPoint& c : s.contacts) {
        const double* u = v + c.dof * samples;
        for (std::size_t k = 0; k < samples; ++k) w.speed[k] = std::abs(u[k] - c.ground_speed);
        FrictionRequest request;
        request.count = samples;
        request.sliding_speed = w.speed.data();
        request.coefficient = w.coefficient.data();
        s.friction->kinetic(request);
        const double scale = c.normal_force * c.lever_arm;
        double* r = w.rhs.data() + c.dof * samples;
        for (std::size_t k = 0; k < samples; ++k) {
          const double relative = u[k] - c.ground_speed;
          const double sign = relative > 0.0 ? 1.0 : (relative < 0.0 ? -1.0 : 0.0);
          r[k] -= scale * w.coefficient[k] * sign;
        }
        if (c.law == ContactPoint::Law::bit_rock) {
          // The cutting torque (eq 4.7): its stick value on a DOF held at the ground speed, its slip value otherwise.
          const double held = cutting_torque(s, c, time, true), slipping = cutting_torque(s, c, time, false);
          if (!std::isfinite(held) || !std::isfinite(slipping))
            return Status::failure("monte_carlo rates: the [bit_rock] law failed at t = " + std::to_string(time));
          for (std::size_t k = 0; k < samples; ++k) r[k] += u[k] == c.ground_speed ? held : slipping;
        }
      }
    }
    if (xi != nullptr) {
      double* r = w.rhs.data() + s.excitation_dof * samples;
      for (std::size_t k = 0; k < samples; ++k) r[k] += xi[k];
    }
    Block out(a, B, n);
    if (s.driven_dofs.empty()) {
      out.noalias() = rhs * s.free_mass_inverse.transpose();
    } else {
      const auto nf = static_cast<Eigen::Index>(s.free_dofs.size());
      Eigen::MatrixXd free_rhs(B, nf);
      for (Eigen::Index j = 0; j < nf; ++j)
        free_rhs.col(j) = rhs.col(static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(j)]));
      const Eigen::MatrixXd free_rates = free_rhs * s.free_mass_inverse.transpose();
      for (Eigen::Index j = 0; j < nf; ++j)
        out.col(static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(j)])) = free_rates.col(j);
      for (std::size_t d : s.driven_dofs) out.col(static_cast<Eigen::Index>(d)).setZero();  // constant speed
    }
    return Status::ok();
  } catch (const std::exception& error) {
    return Status::failure(std::string("monte_carlo rates: ") + error.what());
  }
}

namespace {

/// The model's rates with the step's random force, for a StochasticStepper.
class ModelRates final : public StochasticRates {
 public:
  ModelRates(const ModelSystem& system, std::size_t samples, const double* xi, Workspace& work)
      : system_(system), samples_(samples), xi_(xi), work_(work) {}
  Status rates(int, double time, const double* q, const double* v, double* a) noexcept override {
    return model_mc::rates(system_, samples_, time, q, v, xi_, a, work_);
  }

 private:
  const ModelSystem& system_;
  std::size_t samples_;
  const double* xi_;
  Workspace& work_;
};

class BuiltinStepper final : public StochasticStepper {
 public:
  explicit BuiltinStepper(Scheme scheme) : scheme_(scheme) {}
  Status step(StochasticRates& rates, const StochasticStep& step) const noexcept override {
    return scheme_ == Scheme::heun ? stochastic_heun_step(rates, step) : euler_maruyama_step(rates, step);
  }

 private:
  Scheme scheme_;
};

}  // namespace

const StochasticStepper& builtin_stepper(Scheme scheme) noexcept {
  static const BuiltinStepper heun(Scheme::heun), euler_maruyama(Scheme::euler_maruyama);
  return scheme == Scheme::heun ? static_cast<const StochasticStepper&>(heun) : euler_maruyama;
}

StochasticStep stochastic_step(const ModelSystem& s, std::size_t samples, double time, double dt, double* q, double* v,
                               Workspace& w) {
  const std::size_t values = s.dofs * samples;
  w.a0.resize(values);
  w.a1.resize(values);
  w.v1.resize(values);
  if (!s.first_order) w.q1.resize(values);
  StochasticStep out;
  out.values = values;
  out.time = time;
  out.dt = dt;
  out.displacement = s.first_order ? nullptr : q;
  out.velocity = v;
  out.rate = w.a0.data();
  out.predicted_rate = w.a1.data();
  out.predicted_displacement = s.first_order ? nullptr : w.q1.data();
  out.predicted_velocity = w.v1.data();
  return out;
}

Status step(const ModelSystem& s, const StochasticStepper& stepper, std::size_t samples, double time, double dt,
            double* q, double* v, const double* xi, Workspace& w) noexcept {
  try {
    ModelRates rates(s, samples, xi, w);
    return stepper.step(rates, stochastic_step(s, samples, time, dt, q, v, w));
  } catch (const std::exception& error) {
    return Status::failure(std::string("monte_carlo step: ") + error.what());
  }
}

double white_noise_density(const RandomInput& input, double dt) {
  constexpr double two_pi = 6.283185307179586476925286766559;
  const double v = input.variance(dt), half = input.variance(0.5 * dt);
  const bool white = input.is_process() && input.state_size() == 0 && std::isfinite(v) &&
                     std::abs(0.5 * half - v) <= 1e-12 * std::abs(v);
  return white ? v * dt / two_pi : std::numeric_limits<double>::quiet_NaN();
}

std::string coordinate_unit(const ElementModel& model, std::size_t dof) {
  const auto infos = model.dofs();
  std::string unit = dof < infos.size() ? infos[dof].unit : "";
  if (model.order() == ModelOrder::first && unit.size() > 2 && unit.compare(unit.size() - 2, 2, "/s") == 0)
    unit.resize(unit.size() - 2);
  return unit.empty() ? "1" : unit;
}

void start_at_rest(const ModelSystem& s, std::size_t samples, double* q, double* v) noexcept {
  const std::size_t values = s.dofs * samples;
  if (q != nullptr) std::fill(q, q + values, 0.0);
  std::fill(v, v + values, 0.0);
  for (std::size_t k = 0; k < s.driven_dofs.size(); ++k)
    std::fill(v + s.driven_dofs[k] * samples, v + (s.driven_dofs[k] + 1) * samples, s.driven_speed[k]);
}

}  // namespace drillsim::model_mc
