#include "model_path_integration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engines/model/contact_events.hpp"
#include "engines/path_integration/first_order_transient.hpp"
#include "engines/path_integration/path_integrator.hpp"
#include "engines/path_integration/release_window.hpp"
#include "engines/path_integration/stuck_start.hpp"
#include "engines/path_integration/system.hpp"

namespace drillsim::model_mc {

namespace {

constexpr double two_pi = 6.283185307179586476925286766559;

/// The one-DOF model's acceleration (second order) or rate (first order) without the noise, and its slopes:
/// a = (b - c v - k x - f(x, v) - sum F_N r mu(|u|) sgn u) / m, da/dx = -(k + df/dx) / m,
/// da/dv = -(c + df/dv + sum F_N r mu'(|u|)) / m (the slope away from u = 0).
class OneDofDrift {
 public:
  OneDofDrift(const ModelSystem& s, double noise_mean)
      : s_(s), m_(s.mass(0, 0)), c_(s.damping(0, 0)), k_(s.stiffness(0, 0)), b_(s.load(0) + noise_mean) {}

  void operator()(std::size_t count, const double* x, const double* v, double* a, double* dx, double* dv) const {
    f_.assign(count, 0.0);
    jq_.assign(count, 0.0);
    jv_.assign(count, 0.0);
    if (s_.nonlinear) {
      ForceBlock block;
      block.samples = count;
      block.displacement = s_.first_order ? nullptr : x;
      block.velocity = v;
      block.force = f_.data();
      block.displacement_jacobian = s_.first_order ? nullptr : jq_.data();
      block.velocity_jacobian = jv_.data();
      const Status status = s_.model->nonlinear_force(block);
      if (!status) throw std::runtime_error("the model's nonlinear force: " + status.message());
    }
    for (std::size_t k = 0; k < count; ++k) {
      a[k] = b_ - c_ * v[k] - (x != nullptr ? k_ * x[k] : 0.0) - f_[k];
      if (dx != nullptr) dx[k] = -(k_ + jq_[k]);
      if (dv != nullptr) dv[k] = -(c_ + jv_[k]);
    }
    for (const ContactPoint& contact : s_.contacts) {
      speed_.resize(count);
      mu_.resize(count);
      slope_.resize(count);
      for (std::size_t k = 0; k < count; ++k) speed_[k] = std::abs(v[k] - contact.ground_speed);
      FrictionRequest request;
      request.count = count;
      request.sliding_speed = speed_.data();
      request.coefficient = mu_.data();
      request.derivative = slope_.data();
      s_.friction->kinetic(request);
      const double scale = contact.normal_force * contact.lever_arm;
      for (std::size_t k = 0; k < count; ++k) {
        const double u = v[k] - contact.ground_speed;
        a[k] -= scale * mu_[k] * (u > 0.0 ? 1.0 : (u < 0.0 ? -1.0 : 0.0));
        if (dv != nullptr) dv[k] -= scale * slope_[k];
      }
    }
    for (std::size_t k = 0; k < count; ++k) {
      a[k] /= m_;
      if (dx != nullptr) dx[k] /= m_;
      if (dv != nullptr) dv[k] /= m_;
    }
  }

  [[nodiscard]] double mass() const noexcept { return m_; }

 private:
  const ModelSystem& s_;
  double m_, c_, k_, b_;
  mutable std::vector<double> f_, jq_, jv_, speed_, mu_, slope_;
};

class FirstOrderSystem final : public path_integration::ScalarSystem {
 public:
  FirstOrderSystem(const ModelSystem& s, double S0, double noise_mean)
      : drift_(s, noise_mean), G_(two_pi * S0 / (drift_.mass() * drift_.mass())) {}
  void drift(const path_integration::ScalarDriftBlock& b) const override {
    drift_(b.count, nullptr, b.w, b.drift, nullptr, b.slope);
  }
  double noise_intensity() const override { return G_; }

 private:
  OneDofDrift drift_;
  double G_;
};

class SecondOrderSystem final : public path_integration::System {
 public:
  SecondOrderSystem(const ModelSystem& s, double S0, double noise_mean)
      : drift_(s, noise_mean),
        G_(two_pi * S0 / (drift_.mass() * drift_.mass())),
        linear_(!s.nonlinear && s.contacts.empty()) {}
  void drift(const path_integration::DriftBlock& b) const override {
    drift_(b.count, b.x, b.v, b.acceleration, b.d_dx, b.d_dv);
  }
  double noise_intensity() const override { return G_; }
  path_integration::Linearity linearity() const override {
    return linear_ ? path_integration::Linearity::linear : path_integration::Linearity::nonlinear;
  }

 private:
  OneDofDrift drift_;
  double G_;
  bool linear_;
};

}  // namespace

std::vector<Slot> path_integration_slots(const std::string& model_doc) {
  return {{"model", PluginKind::element_model, true, false, model_doc},
          {"excitation", PluginKind::random_input, true, false, "white noise at the model's 'excitation' DOF",
           RandomNature::process},
          {"friction", PluginKind::friction_law, false, false,
           "the law of the model's friction contact (required when the model has one)"}};
}

Schema path_integration_grid_keys() {
  return {
      real("dt", "s", "step at which the white-noise input is read to find its density S0").above(0.0),
      real("tau", "s", "path-integration step (the short-time Gaussian's time)").above(0.0),
      real("rate_min", "m/s or rad/s", "low end of the grid's rate axis"),
      real("rate_max", "m/s or rad/s", "high end of the grid's rate axis"),
      integer("rate_cells", "cells of the rate axis").at_least(2),
      real("x_min", "m or rad", "low end of the displacement axis (second-order models only)")
          .optional_without_default(),
      real("x_max", "m or rad", "high end of the displacement axis (second-order models only)")
          .optional_without_default(),
      integer("x_cells", "cells of the displacement axis (second-order models only)")
          .at_least(2)
          .optional_without_default(),
  };
}

Status check_path_integrable(const ModelSystem& s) {
  if (s.dofs != 1)
    return Status::invalid("[model] has " + std::to_string(s.dofs) +
                           " DOFs: path integration runs a one-dimensional first-order state or one DOF of second "
                           "order (a 2-D state)");
  if (!s.driven_dofs.empty()) return Status::invalid("[model] drives its DOF at a prescribed speed: nothing random");
  return Status::ok();
}

Status path_integrate_first_order(const ModelSystem& s, double S0, double noise_mean,
                                  const path_integration::ScalarGridSpec& grid, double tau, FirstOrderRun& out) {
  DRILLSIM_TRY(check_path_integrable(s));
  if (!s.first_order) return Status::invalid("[model] is of second order: its state is (x, v), not a rate");
  try {
    const FirstOrderSystem system(s, S0, noise_mean);
    out.result = path_integration::stationary_first_order(system, grid, tau);
    return Status::ok();
  } catch (const std::invalid_argument& error) {
    return Status::invalid(error.what());
  } catch (const std::exception& error) {
    return Status::failure(std::string("path integration: ") + error.what());
  }
}

Status path_integrate_second_order(const ModelSystem& s, double S0, double noise_mean,
                                   const path_integration::GridSpec& spec, double tau, std::size_t steps,
                                   const double start_mean[2], const double start_covariance[3], SecondOrderRun& out) {
  DRILLSIM_TRY(check_path_integrable(s));
  if (s.first_order) return Status::invalid("[model] is of first order: its state is one rate, not (x, v)");
  try {
    const SecondOrderSystem system(s, S0, noise_mean);
    const path_integration::Grid grid(spec);
    path_integration::PathIntegrator integrator(system, grid, std::nullopt);
    // The start: the Gaussian N(start_mean, start_covariance) at the nodes.
    const double vx = start_covariance[0], cxv = start_covariance[1], vv = start_covariance[2];
    const double det = vx * vv - cxv * cxv;
    if (!(vx > 0.0 && det > 0.0)) return Status::invalid("the start covariance is not positive definite");
    std::vector<double> start(grid.node_count());
    for (std::size_t a = 0; a < grid.x_nodes(); ++a)
      for (std::size_t b = 0; b < grid.v_nodes(); ++b) {
        const double dx = grid.x()[a] - start_mean[0], dv = grid.v()[b] - start_mean[1];
        start[grid.index(a, b)] = std::exp(-0.5 * (vv * dx * dx - 2.0 * cxv * dx * dv + vx * dv * dv) / det);
      }
    integrator.start_density(start, 0.0);
    double previous = 0.0;
    path_integration::StepReport report;
    for (std::size_t k = 0; k < steps; ++k) {
      report = integrator.step(tau);
      const path_integration::Gaussian g = integrator.density_moments();
      const double second = g.var_x + g.mean_x * g.mean_x;
      out.last_change = k == 0 ? 0.0 : std::abs(second / previous - 1.0);
      previous = second;
    }
    const double last_change = out.last_change;
    out = SecondOrderRun{};
    out.last_change = last_change;
    const std::vector<double>& p = integrator.density();
    double mass = 0.0;
    for (std::size_t a = 0; a < grid.x_nodes(); ++a)
      for (std::size_t b = 0; b < grid.v_nodes(); ++b) {
        const double w = grid.wx()[a] * grid.wv()[b] * p[grid.index(a, b)];
        const double x = grid.x()[a], v = grid.v()[b];
        mass += w;
        out.mean_x += w * x, out.second_moment_x += w * x * x, out.negative_x += x < 0.0 ? w : 0.0;
        out.mean_v += w * v, out.second_moment_v += w * v * v, out.negative_v += v < 0.0 ? w : 0.0;
      }
    for (double* value :
         {&out.mean_x, &out.second_moment_x, &out.negative_x, &out.mean_v, &out.second_moment_v, &out.negative_v})
      *value /= mass;
    out.outflow = integrator.outflow();
    out.sigma_x_per_node = report.sigma_x_per_node;
    out.sigma_v_per_node = report.sigma_v_per_node;
    out.steps = steps;
    return Status::ok();
  } catch (const std::invalid_argument& error) {
    return Status::invalid(error.what());
  } catch (const std::exception& error) {
    return Status::failure(std::string("path integration: ") + error.what());
  }
}

namespace {

/// The law's kinetic coefficient and its slope at each sliding speed (magnitudes), for a stick line's drift.
void kinetic_with_slope(const FrictionLaw& law, const std::vector<double>& speed, std::vector<double>& mu,
                        std::vector<double>& slope) {
  mu.resize(speed.size());
  slope.resize(speed.size());
  FrictionRequest request;
  request.count = speed.size();
  request.sliding_speed = speed.data();
  request.coefficient = mu.data();
  request.derivative = slope.data();
  law.kinetic(request);
}

/// mu / b of Options::reflection_pause from the slip distance's drifts just off the line (mu away from it, b > 0
/// back towards it); NaN where the reversed friction does not push a path back (b <= 0: the pure reflection).
double pause_ratio(double mu, double b) { return b > 0.0 ? mu / b : std::numeric_limits<double>::quiet_NaN(); }

/// The drift of relative_frame's (theta, v) (see the header), the friction continued at u = 0+ above the stick line
/// (the engine drags or reflects what crosses it, so the drift only meets u < 0 inside an RK4 step: the chapter's
/// SdofSlip does the same).
class RelativeSystem final : public path_integration::System {
 public:
  RelativeSystem(const ModelSystem& s, const RelativeFrame& f, double S0, double noise_mean)
      : s_(s),
        f_(static_cast<Eigen::Index>(f.free)),
        m_(s.mass(f_, f_)),
        c_(s.damping(f_, f_)),
        k_(s.stiffness(f_, f_)),
        constant_(s.load(f_) + noise_mean - s.damping(f_, static_cast<Eigen::Index>(f.driven)) * f.omega),
        omega_(f.omega),
        G_(two_pi * S0 / (m_ * m_)) {}
  void drift(const path_integration::DriftBlock& b) const override {
    const ContactPoint& contact = s_.contacts.front();
    std::vector<double> speed(b.count), mu, slope;
    for (std::size_t i = 0; i < b.count; ++i) speed[i] = std::max(omega_ - b.v[i] - contact.ground_speed, 0.0);
    kinetic_with_slope(*s_.friction, speed, mu, slope);
    const double scale = contact.normal_force * contact.lever_arm;
    for (std::size_t i = 0; i < b.count; ++i) {
      const double rate = omega_ - b.v[i];  // q_f'
      b.acceleration[i] = -(constant_ - c_ * rate + k_ * b.x[i] - scale * mu[i]) / m_;
      if (b.d_dx != nullptr) b.d_dx[i] = -k_ / m_;
      if (b.d_dv != nullptr) b.d_dv[i] = -(c_ + scale * slope[i]) / m_;
    }
  }
  double noise_intensity() const override { return G_; }
  path_integration::Linearity linearity() const override { return path_integration::Linearity::nonlinear; }
  /// kappa = mu / b for Options::reflection_pause (as the chapter's SdofSlip): the drifts of the slip distance
  /// s = v_line - v = u just off the line, forward friction at u = 0+ (mu) and reversed at u = 0- (b, eq 4.8).
  [[nodiscard]] double reflection_pause(double x, double /*time*/) const {
    const ContactPoint& contact = s_.contacts.front();
    const double friction = contact.normal_force * contact.lever_arm * kinetic_at(*s_.friction, 0.0);
    const double rate = contact.ground_speed;  // q_f' on the line
    const double without_friction = -(constant_ - c_ * rate + k_ * x) / m_;
    return pause_ratio(-(without_friction + friction / m_), -(without_friction - friction / m_));
  }

 private:
  const ModelSystem& s_;
  Eigen::Index f_;
  double m_, c_, k_, constant_, omega_, G_;
};

}  // namespace

namespace {

/// The drift of one_dof_line's (x, v) (see the header): forward slip v < g, the friction continued at u = 0+ above
/// the line (the engine drags or reflects what crosses it), the cutting torque's slip value (eq 4.7).
class OneDofStickSystem final : public path_integration::System {
 public:
  OneDofStickSystem(const ModelSystem& s, double S0, double noise_mean)
      : s_(s),
        m_(s.mass(0, 0)),
        c_(s.damping(0, 0)),
        k_(s.stiffness(0, 0)),
        constant_(s.load(0) + noise_mean),
        G_(two_pi * S0 / (m_ * m_)) {}
  void drift(const path_integration::DriftBlock& b) const override {
    const ContactPoint& contact = s_.contacts.front();
    std::vector<double> speed(b.count), mu, slope;
    for (std::size_t i = 0; i < b.count; ++i) speed[i] = std::max(contact.ground_speed - b.v[i], 0.0);
    kinetic_with_slope(*s_.friction, speed, mu, slope);
    const double scale = contact.normal_force * contact.lever_arm;
    const double cutting = cutting_torque(s_, contact, b.time, false);  // 0 for a friction contact
    if (!std::isfinite(cutting)) throw std::runtime_error("the [bit_rock] law failed at t = " + std::to_string(b.time));
    for (std::size_t i = 0; i < b.count; ++i) {
      b.acceleration[i] = (constant_ + cutting - c_ * b.v[i] - k_ * b.x[i] + scale * mu[i]) / m_;
      if (b.d_dx != nullptr) b.d_dx[i] = -k_ / m_;
      if (b.d_dv != nullptr) b.d_dv[i] = -(c_ + scale * slope[i]) / m_;
    }
  }
  double noise_intensity() const override { return G_; }
  path_integration::Linearity linearity() const override { return path_integration::Linearity::nonlinear; }
  /// kappa = mu / b for Options::reflection_pause: the drifts of the slip distance s = g - v = u just off the
  /// line, forward friction at u = 0+ (mu) and reversed at u = 0- (b, eq 4.8), the cutting torque's slip value.
  [[nodiscard]] double reflection_pause(double x, double time) const {
    const ContactPoint& contact = s_.contacts.front();
    const double friction = contact.normal_force * contact.lever_arm * kinetic_at(*s_.friction, 0.0);
    const double cutting = cutting_torque(s_, contact, time, false);
    if (!std::isfinite(cutting)) throw std::runtime_error("the [bit_rock] law failed at t = " + std::to_string(time));
    const double without_friction = (constant_ + cutting - c_ * contact.ground_speed - k_ * x) / m_;
    return pause_ratio(-(without_friction + friction / m_), -(without_friction - friction / m_));
  }

 private:
  const ModelSystem& s_;
  double m_, c_, k_, constant_, G_;
};

}  // namespace

Status one_dof_line(const ModelSystem& s, OneDofLine& line) {
  if (!(s.dofs == 1 && !s.first_order && s.driven_dofs.empty() && s.contacts.size() == 1))
    return Status::invalid("[model] is not one free DOF of second order with one contact");
  if (s.nonlinear) return Status::invalid("[model] has a nonlinear force beside its contact");
  const ContactPoint& contact = s.contacts.front();
  line.ground = contact.ground_speed;
  if (!(line.ground > 0.0))
    return Status::invalid(
        "[model]'s contact has no positive ground speed (the stick line v = g > 0 is entered from "
        "forward slip below it)");
  const double k = s.stiffness(0, 0);
  if (!(k > 0.0))
    return Status::invalid(
        "[model] has no positive stiffness (the stuck probability is released at a "
        "position where the spring exceeds the capacity)");
  StickRule rule;
  DRILLSIM_TRY(make_stick_rule(s, rule));
  // The torque held in stick is time-independent (harmonic_cutting: a), so the release point is one x_r.
  const double held = cutting_torque(s, contact, 0.0, true);
  for (double t : {0.37, 1.9, 7.3})
    if (!(std::abs(cutting_torque(s, contact, t, true) - held) <= 1e-12 * std::max(1.0, std::abs(held))))
      return Status::invalid("[bit_rock]'s torque in stick depends on time: the stick line's release point moves");
  // r = b + T_stick - C g - K x reaches -F_N r mu_s (eq 4.23: the seed's x0 = f_a + f_s - c omega~).
  line.release_position = (rule.capacity.front() + s.load(0) + held - s.damping(0, 0) * line.ground) / k;
  return Status::ok();
}

Status random_leave(const ModelSystem& s, double mu_mean, double mu_sd, LeaveSpread& leave) {
  OneDofLine line;
  DRILLSIM_TRY(one_dof_line(s, line));
  if (!std::isfinite(mu_mean) || !(mu_sd >= 0.0) || !std::isfinite(mu_sd))
    return Status::invalid("the static friction coefficient's mean and sd must be finite, sd >= 0");
  const ContactPoint& contact = s.contacts.front();
  const double per_coefficient = contact.normal_force * contact.lever_arm / s.stiffness(0, 0);  // dx_r / dmu_s
  leave.mean = line.release_position + (mu_mean - s.friction->static_coefficient()) * per_coefficient;
  leave.sd = per_coefficient * mu_sd;
  return Status::ok();
}

Status relative_frame(const ModelSystem& s, RelativeFrame& frame) {
  if (!(s.dofs == 2 && s.driven_dofs.size() == 1 && s.free_dofs.size() == 1))
    return Status::invalid("[model] is not two DOFs of which one is driven at a prescribed speed");
  frame.driven = s.driven_dofs.front(), frame.free = s.free_dofs.front(), frame.omega = s.driven_speed.front();
  const auto f = static_cast<Eigen::Index>(frame.free), d = static_cast<Eigen::Index>(frame.driven);
  if (s.contacts.size() != 1 || s.contacts.front().dof != frame.free)
    return Status::invalid("[model]'s free DOF has no friction contact (or more than one)");
  if (s.nonlinear) return Status::invalid("[model] has a nonlinear force, which sees the absolute angles");
  if (s.excitation_dof != frame.free) return Status::invalid("[model]'s excitation is not on its free DOF");
  const double kf = s.stiffness(f, f);
  if (!(kf > 0.0) || std::abs(kf + s.stiffness(f, d)) > 1e-12 * kf)
    return Status::invalid("[model]'s spring is not relative between the two DOFs (K_ff + K_fd != 0)");
  if (s.mass(f, d) != 0.0) return Status::invalid("[model]'s free DOF is coupled through M");
  if (!(frame.omega - s.contacts.front().ground_speed > 0.0))
    return Status::invalid("[model]'s prescribed speed is not above the contact's ground speed");
  StickRule rule;
  DRILLSIM_TRY(make_stick_rule(s, rule));
  const double g = s.contacts.front().ground_speed;
  // r = b_f - C_ff g - C_fd Omega + K_ff theta reaches the capacity (eq 4.21).
  frame.release_position =
      (rule.capacity.front() - s.load(f) + s.damping(f, f) * g + s.damping(f, d) * frame.omega) / kf;
  return Status::ok();
}

Status check_transient_path_integrable(const ModelSystem& s) {
  if (s.dofs == 2 && s.driven_dofs.size() == 1) {
    RelativeFrame frame;
    const Status fits = relative_frame(s, frame);
    if (!fits)
      return Status::invalid(
          fits.message() +
          ": path integration serves two DOFs only as the lumped stick-slip pendulum (a top at a prescribed speed, a "
          "relative spring, the friction contact on the other DOF); monte_carlo serves this model");
    return Status::ok();
  }
  DRILLSIM_TRY(check_path_integrable(s));
  if (s.contacts.size() > 1)
    return Status::invalid("[model] has " + std::to_string(s.contacts.size()) +
                           " friction contacts on its one DOF: the path integration holds one stick state");
  if (!s.first_order && !s.contacts.empty()) {
    OneDofLine line;
    const Status fits = one_dof_line(s, line);
    if (!fits)
      return Status::invalid(fits.message() +
                             ": the general transient path integration serves a one-DOF second-order model with a "
                             "contact as a stick line in (x, v) (sdof_torsional); `monte_carlo` with contact_model = "
                             "\"stick_slip\" serves any model");
  }
  return Status::ok();
}

namespace {

/// Status from the engines' exceptions: a rule they refuse (invalid_argument) or a failure.
template <class Body>
Status guarded(Body&& body) {
  try {
    body();
    return Status::ok();
  } catch (const std::invalid_argument& error) {
    return Status::invalid(error.what());
  } catch (const std::exception& error) {
    return Status::failure(std::string("path integration: ") + error.what());
  }
}

Status check_output_steps(const std::vector<std::uint64_t>& steps) {
  if (steps.empty()) return Status::invalid("no output instant");
  for (std::size_t k = 1; k < steps.size(); ++k)
    if (steps[k] <= steps[k - 1]) return Status::invalid("the output instants are not ascending");
  return Status::ok();
}

}  // namespace

Status path_integrate_first_order_transient(const ModelSystem& s, double S0, double noise_mean,
                                            const path_integration::ScalarGridSpec& grid, double tau,
                                            const TransientStart& start, const std::vector<std::uint64_t>& output_steps,
                                            std::vector<TransientSnapshot>& out) {
  DRILLSIM_TRY(check_transient_path_integrable(s));
  if (!s.first_order) return Status::invalid("[model] is of second order: its state is (x, v), not a rate");
  DRILLSIM_TRY(check_output_steps(output_steps));
  std::optional<path_integration::StickPoint> stick;
  if (!s.contacts.empty()) {
    // The stick rule monte_carlo's contact_model = "stick_slip" applies (contact_events.hpp): capacity F_N r mu_s
    // (eq 4.21), the law's tolerance e (eq 4.10), and the force the contact must hold at u = 0, r = M a without the
    // friction and without the random force (the static friction takes up the noise, as W(t) in eq 4.22).
    StickRule rule;
    DRILLSIM_TRY(make_stick_rule(s, rule));
    ModelSystem bare = s;
    bare.contacts.clear();
    const OneDofDrift holding(bare, 0.0);
    const double ground = s.contacts.front().ground_speed;
    double a = 0.0;
    holding(1, nullptr, &ground, &a, nullptr, nullptr);
    const double r = holding.mass() * a;
    path_integration::StickPoint point;
    point.velocity = ground;
    point.tolerance = rule.tolerance;
    point.holds = stick_slip::holds(r, rule.capacity.front());
    point.release_direction = r >= 0.0 ? 1 : -1;
    stick = point;
  }
  out.clear();
  return guarded([&] {
    const FirstOrderSystem system(s, S0, noise_mean);
    path_integration::ScalarTransient march(system, grid, stick);
    march.start_gaussian(start.mean_v, start.sd_v);
    std::uint64_t done = 0;
    for (std::uint64_t target : output_steps) {
      path_integration::ScalarTransientReport r = march.report();
      for (; done < target; ++done) r = march.step(tau);
      TransientSnapshot snap;
      snap.time = static_cast<double>(done) * tau;
      snap.mean_v = r.mean;
      snap.second_moment_v = r.second_moment;
      snap.stick_mass = r.stick_mass;
      snap.outflow = r.outflow;
      snap.sigma_per_node = done > 0 ? r.sigma_per_node : NAN;
      out.push_back(snap);
    }
  });
}

namespace {

/// The drift's linear slopes a_x = K / M, a_v = C / M of the kernel-resolution rule (kernel_resolution.hpp).
struct LinearSlopes {
  double a_x = 0.0, a_v = 0.0;
};

/// The start's leave from the stick line, for the release window: the step it happens at and where.
struct Leave {
  bool stuck_start = false;  // the start is stuck on the line (else there is no leave to resolve)
  double time = 0.0;         // s after the start: (release position - start x) / line speed, 0 if already beyond
  double x = 0.0;            // where it leaves: the release position (or the start, if beyond it)
  // The leave points' range: x for a point; +-truncation sd about the mean for a random mu_s (random_leave).
  double low = 0.0, high = 0.0;
};

/// The step count of the leave, refused (invalid) when it is not a step instant (within 1e-9 of a step): the
/// window replaces exactly one step of the main march.
Status leave_step(const Leave& leave, double tau, std::uint64_t& step) {
  if (!leave.stuck_start)
    return Status::invalid(
        "the release window resolves the interval from the leave of a start stuck on the stick line (a point start "
        "at the line's speed, initial_rate = the ground speed, initial_rate_sd = 0); this start is not stuck");
  const double steps = leave.time / tau;
  if (!(std::abs(steps - std::round(steps)) <= 1e-9 * std::max(1.0, steps)))
    return Status::invalid("the start's leave from stick at " + std::to_string(leave.time) +
                           " s after the start is not a step instant (steps of tau = " + std::to_string(tau) +
                           " s): put the release position a whole number of steps along the line from the start");
  step = static_cast<std::uint64_t>(std::llround(steps));
  return Status::ok();
}

/// Steps a started 2-D march to each output step and takes its moments there: x as is, the rate as
/// rate_offset + rate_sign v (the pendulum's q_f' = Omega - v; a one-DOF model's v), the stick line's probability,
/// the outflow and the bound most of it left through. With release.substeps > 0 the step from the leave (at
/// step `leave`) is taken on the release window (engines/path_integration/release_window.hpp).
void march_to_outputs(path_integration::PathIntegrator& march, const path_integration::System& system,
                      const path_integration::Options& options, const path_integration::ParallelFor& parallel,
                      const StickLineOptions& stick_line, const Leave& leave, const LinearSlopes& slopes, double tau,
                      const std::vector<std::uint64_t>& steps, double rate_offset, double rate_sign,
                      std::vector<TransientSnapshot>& out, MarchDiagnostics* diagnostics) {
  if (diagnostics != nullptr) {
    *diagnostics = MarchDiagnostics{};
    diagnostics->noise_intensity = system.noise_intensity();
    if (options.reflection_pause && leave.stuck_start)
      diagnostics->pause_at_leave = options.reflection_pause(leave.x, march.time() + leave.time);
  }
  std::uint64_t done = 0, leave_at = 0;
  const path_integration::ReleaseWindowSpec& release = stick_line.release;
  if (release.substeps > 0) {
    const Status on_step = leave_step(leave, tau, leave_at);
    if (!on_step) throw std::invalid_argument(on_step.message());
  }
  path_integration::StepReport report;
  path_integration::ReleaseWindowReport window_report;
  const double window_interval = static_cast<double>(stick_line.release_steps) * tau;
  for (std::uint64_t target : steps) {
    if (release.substeps > 0 && target > leave_at && target < leave_at + stick_line.release_steps)
      throw std::invalid_argument("output_times: output step " + std::to_string(target) +
                                  " falls inside the release window (steps " + std::to_string(leave_at) + " to " +
                                  std::to_string(leave_at + stick_line.release_steps) + ")");
    for (; done < target; ++done) {
      if (release.substeps > 0 && done == leave_at) {
        const path_integration::GridSpec spec =
            path_integration::release_window_grid(march, 0, window_interval, leave.low, leave.high, release);
        const path_integration::KernelResolution r = path_integration::release_window_resolution(
            spec, system.noise_intensity(), window_interval, release.substeps, slopes.a_x, slopes.a_v);
        if (r.ratio < path_integration::refuse_ratio)
          throw std::invalid_argument(
              "release_x_cells: " +
              path_integration::describe(r, "release sub-step (tau / release_substeps)", "release_x_cells"));
        const path_integration::Grid window(spec);
        if (diagnostics != nullptr) diagnostics->window = true, diagnostics->window_grid = spec;
        window_report = path_integration::step_on_release_window(march, system, window, options, parallel,
                                                                 release.substeps, window_interval);
        done += stick_line.release_steps - 1;  // the loop counts the last of the window's main steps
        if (window_report.outflow > path_integration::release_window_max_outflow)
          throw std::invalid_argument("release_x_cells: the release window lost " +
                                      std::to_string(window_report.outflow) + " of the probability (rule: at most " +
                                      std::to_string(path_integration::release_window_max_outflow) +
                                      "): widen it with more release_v_cells or fewer release_substeps");
        report = march.balance();
        report.sigma_x_per_node = NAN;
      } else {
        const double outflow_before = march.outflow();
        report = march.step(tau);
        if (diagnostics != nullptr) {
          diagnostics->steps.push_back(report);
          diagnostics->step_outflow.push_back(report.outflow - outflow_before);
        }
      }
    }
    const path_integration::Gaussian g = march.total_moments();
    TransientSnapshot snap;
    snap.time = static_cast<double>(done) * tau;
    snap.mean_x = g.mean_x;
    snap.second_moment_x = g.var_x + g.mean_x * g.mean_x;
    snap.mean_v = rate_offset + rate_sign * g.mean_v;
    snap.second_moment_v = g.var_v + snap.mean_v * snap.mean_v;
    snap.stick_mass = march.line_total();
    snap.outflow = march.outflow();
    std::size_t side = 0;
    for (std::size_t b = 1; b < path_integration::bound_count; ++b)
      if (march.outflow(static_cast<path_integration::Bound>(b)) >
          march.outflow(static_cast<path_integration::Bound>(side)))
        side = b;
    snap.outflow_bound = snap.outflow > 0.0 ? path_integration::bound_names[side] : "";
    snap.sigma_per_node = done > 0 ? report.sigma_x_per_node : NAN;  // NaN for a nonlinear kernel
    snap.reflection_fallbacks = march.reflection_fallbacks() + window_report.reflection_fallbacks;
    snap.release_window_outflow = window_report.outflow;
    if (stick_line.phase_maps) {
      snap.density = march.density_map();
      snap.stick_line = march.line_marginal();
      snap.marginal_x = march.x_marginal();
      snap.marginal_v = march.v_marginal();
    }
    out.push_back(std::move(snap));
  }
}

/// The starting field of a random static friction (TransientStart::static_friction_sd > 0) for a point start stuck
/// on one_dof_line's line: the leave points' Gaussian (random_leave) as stuck masses at the grid's x nodes, each
/// `lead` = mean leave - start x behind its own leave point (engines/path_integration/stuck_start.hpp).
struct RandomLeave {
  std::vector<path_integration::StuckMass> stuck;
  double mean = 0.0, low = 0.0, high = 0.0, lead = 0.0;
};
/// nullopt for a deterministic mu_s; throws std::invalid_argument for a field the grid cannot hold (the chapter-4
/// solver's rules: +-truncation sd inside [x_min, x_max], sd at least the x node spacing) or a start ahead of the
/// mean leave point.
std::optional<RandomLeave> random_leave_start(const ModelSystem& s, const path_integration::Grid& grid,
                                              const TransientStart& start, double truncation) {
  if (!(start.static_friction_sd > 0.0)) return std::nullopt;
  LeaveSpread spread;
  const Status leaves = random_leave(s, start.static_friction_mean, start.static_friction_sd, spread);
  if (!leaves) throw std::invalid_argument(leaves.message());
  RandomLeave field;
  field.mean = spread.mean;
  field.low = spread.mean - truncation * spread.sd;
  field.high = spread.mean + truncation * spread.sd;
  field.lead = spread.mean - start.mean_x;
  const path_integration::GridSpec& spec = grid.spec();
  if (field.low < spec.x_min || field.high > spec.x_max)
    throw std::invalid_argument("the leave points of the random static friction, " + std::to_string(spread.mean) +
                                " +- " + std::to_string(truncation) + " x " + std::to_string(spread.sd) +
                                ", leave the grid's x range [x_min, x_max] = [" + std::to_string(spec.x_min) + ", " +
                                std::to_string(spec.x_max) + "]: widen it");
  const double spacing = grid.dx() / static_cast<double>(grid.order());
  if (spread.sd < spacing)
    throw std::invalid_argument("the leave points' sd " + std::to_string(spread.sd) +
                                " (from the static friction's sd " + std::to_string(start.static_friction_sd) +
                                ") is below the x node spacing " + std::to_string(spacing) +
                                ": raise x_cells, or make mu_s deterministic");
  if (!(field.lead >= 0.0))
    throw std::invalid_argument("initial_displacement " + std::to_string(start.mean_x) +
                                " lies beyond the mean leave point " + std::to_string(spread.mean) +
                                " of the random static friction: start behind it on the line");
  field.stuck = path_integration::gaussian_stuck_start(grid, spread.mean, spread.sd, truncation, field.lead);
  return field;
}

/// The stick line's crossings and reflection as the caller asks. Without the drift-aware kernel: the mirror image
/// (its pause is a property of that kernel only). `system` outlives the march (it owns the pause's state).
template <class LineSystem>
void set_stick_line_options(const StickLineOptions& stick_line, const LineSystem& system,
                            path_integration::Options& options) {
  options.bridge_crossings = stick_line.crossings;
  options.reflection_drift = stick_line.reflection_drift;
  if (stick_line.reflection_drift)
    options.reflection_pause = [&system](double x, double time) { return system.reflection_pause(x, time); };
}

/// The march of the kinds with a stick line (relative_frame, one_dof_line), started, handed to
/// body(march, system, options, leave, slopes, rate_offset, rate_sign); `handled` false for a model of neither kind.
template <class Body>
Status with_stick_line_march(const ModelSystem& s, double S0, double noise_mean, const path_integration::GridSpec& spec,
                             const TransientStart& start, const StickLineOptions& stick_line,
                             const path_integration::ParallelFor& parallel, bool& handled, Body&& body) {
  handled = false;
  RelativeFrame frame;
  if (s.dofs == 2 && relative_frame(s, frame)) {
    handled = true;
    return guarded([&] {
      const RelativeSystem system(s, frame, S0, noise_mean);
      const path_integration::Grid grid(spec);
      const ContactPoint& contact = s.contacts.front();
      StickRule rule;
      if (!make_stick_rule(s, rule)) throw std::invalid_argument("the stick rule");
      path_integration::StickLine line;
      line.velocity = frame.omega - contact.ground_speed;    // q_f' = g
      line.entry_velocity = line.velocity - rule.tolerance;  // eq 4.10: stick is entered at |u| = e
      line.release_position = frame.release_position;        // eq 4.23
      path_integration::Options options;
      // Where the contact cannot hold (eq 4.21) a path that reaches the line slips through and the reversed friction
      // (eq 4.8) pushes it back at once, as monte_carlo integrates it: reflected, as the chapter-4 solver does.
      options.reflect_unheld = true;
      set_stick_line_options(stick_line, system, options);
      path_integration::PathIntegrator march(system, grid, line, options, parallel);
      // From rest (monte_carlo's initial_state = "rest"): q = 0, q_f' = 0, stuck at theta = 0 when g = 0 and the
      // contact holds there; otherwise a point on the line that slips at the first step.
      Leave leave;
      if (contact.ground_speed == 0.0 && frame.release_position > 0.0) {
        march.start_stuck({{0.0, 1.0}}, 0.0);
        leave = {true, frame.release_position / line.velocity, frame.release_position, frame.release_position,
                 frame.release_position};
      } else {
        march.start_point(0.0, frame.omega, 0.0);
      }
      const auto f = static_cast<Eigen::Index>(frame.free);
      const LinearSlopes slopes{s.stiffness(f, f) / s.mass(f, f), s.damping(f, f) / s.mass(f, f)};
      body(march, system, options, leave, slopes, frame.omega, -1.0);  // q_f' = Omega - v
    });
  }
  OneDofLine stick;
  if (!s.contacts.empty() && one_dof_line(s, stick)) {
    handled = true;
    return guarded([&] {
      const OneDofStickSystem system(s, S0, noise_mean);
      const path_integration::Grid grid(spec);
      StickRule rule;
      if (!make_stick_rule(s, rule)) throw std::invalid_argument("the stick rule");
      path_integration::StickLine line;
      line.velocity = stick.ground;
      line.entry_velocity = stick.ground - rule.tolerance;  // eq 4.10: stick is entered at |u| = e
      line.release_position = stick.release_position;       // eq 4.23
      path_integration::Options options;
      options.reflect_unheld = true;  // as RelativeFrame's and the chapter-4 solver's (eq 4.21 fails: reflected)
      set_stick_line_options(stick_line, system, options);
      const bool on_line = start.sd_x == 0.0 && std::abs(start.mean_v - stick.ground) <= 1e-9 * stick.ground;
      const std::optional<RandomLeave> spread =
          on_line ? random_leave_start(s, grid, start, options.truncation) : std::nullopt;
      // Probability dragged back onto the line near the leave slips on (it left stick there, eq 4.21 no longer
      // holds): the lowest threshold in the starting field keeps a random mu_s's samples from re-sticking (as the
      // chapter-4 solver's line).
      if (spread) line.release_position = spread->low;
      path_integration::PathIntegrator march(system, grid, line, options, parallel);
      Leave leave;
      if (spread) {
        march.start_stuck(spread->stuck, start.time);
        leave = {true, spread->lead / stick.ground, spread->mean, spread->low, spread->high};
      } else if (start.sd_x > 0.0) {
        std::vector<double> density(grid.node_count());
        for (std::size_t a = 0; a < grid.x_nodes(); ++a)
          for (std::size_t b = 0; b < grid.v_nodes(); ++b) {
            const double zx = (grid.x()[a] - start.mean_x) / start.sd_x;
            const double zv = (grid.v()[b] - start.mean_v) / start.sd_v;
            density[grid.index(a, b)] = std::exp(-0.5 * (zx * zx + zv * zv));
          }
        march.start_density(density, start.time);
      } else if (std::abs(start.mean_v - stick.ground) <= 1e-9 * stick.ground) {
        march.start_stuck({{start.mean_x, 1.0}}, start.time);  // on the line: stuck, released at x_r
        const double ahead = std::max(stick.release_position - start.mean_x, 0.0);
        const double at = std::max(stick.release_position, start.mean_x);
        leave = {true, ahead / stick.ground, at, at, at};
      } else {
        march.start_point(start.mean_x, start.mean_v, start.time);
      }
      const LinearSlopes slopes{s.stiffness(0, 0) / s.mass(0, 0), s.damping(0, 0) / s.mass(0, 0)};
      body(march, system, options, leave, slopes, 0.0, 1.0);
    });
  }
  return Status::ok();
}

}  // namespace

Status release_window_plan(const ModelSystem& s, double S0, double noise_mean, const path_integration::GridSpec& spec,
                           double tau, const TransientStart& start, const StickLineOptions& stick_line,
                           ReleaseWindowPlan& plan) {
  DRILLSIM_TRY(check_transient_path_integrable(s));
  if ((start.sd_x > 0.0) != (start.sd_v > 0.0))
    return Status::invalid("the start is a point (both sd 0) or a 2-D Gaussian (both sd > 0), not a line");
  if (stick_line.release.substeps == 0) return Status::invalid("release_substeps is 0: no release window");
  Status on_step = Status::ok();
  bool handled = false;
  const Status built = with_stick_line_march(
      s, S0, noise_mean, spec, start, stick_line, path_integration::serial_for(), handled,
      [&](path_integration::PathIntegrator& march, const path_integration::System& system,
          const path_integration::Options&, const Leave& leave, const LinearSlopes& slopes, double, double) {
        on_step = leave_step(leave, tau, plan.leave_step);
        if (!on_step) return;
        // The march to the leave holds only stuck mass; the grid needs one full window interval from it (the
        // engine's trial), taken from the march stepped to the leave by tau as the run steps it.
        const double interval = static_cast<double>(stick_line.release_steps) * tau;
        for (std::uint64_t k = 0; k < plan.leave_step; ++k) march.step(tau);
        plan.grid =
            path_integration::release_window_grid(march, 0, interval, leave.low, leave.high, stick_line.release);
        plan.resolution = path_integration::release_window_resolution(
            plan.grid, system.noise_intensity(), interval, stick_line.release.substeps, slopes.a_x, slopes.a_v);
      });
  DRILLSIM_TRY(built);
  if (!handled)
    return Status::invalid("the model has no stick line in a 2-D state: there is no leave from stick to resolve");
  return on_step;
}

Status path_integrate_second_order_transient(
    const ModelSystem& s, double S0, double noise_mean, const path_integration::GridSpec& spec, double tau,
    const TransientStart& start, const std::vector<std::uint64_t>& output_steps, std::vector<TransientSnapshot>& out,
    const StickLineOptions& stick_line, const path_integration::ParallelFor& parallel, MarchDiagnostics* diagnostics) {
  DRILLSIM_TRY(check_transient_path_integrable(s));
  if (s.first_order) return Status::invalid("[model] is of first order: its state is one rate, not (x, v)");
  DRILLSIM_TRY(check_output_steps(output_steps));
  const bool pendulum = s.dofs == 2;
  if (!pendulum && (start.sd_x > 0.0) != (start.sd_v > 0.0))
    return Status::invalid("the start is a point (both sd 0) or a 2-D Gaussian (both sd > 0), not a line");
  out.clear();
  bool handled = false;
  const Status lined =
      with_stick_line_march(s, S0, noise_mean, spec, start, stick_line, parallel, handled,
                            [&](path_integration::PathIntegrator& march, const path_integration::System& system,
                                const path_integration::Options& options, const Leave& leave,
                                const LinearSlopes& slopes, double rate_offset, double rate_sign) {
                              march_to_outputs(march, system, options, parallel, stick_line, leave, slopes, tau,
                                               output_steps, rate_offset, rate_sign, out, diagnostics);
                            });
  if (handled) return lined;
  if (stick_line.release.substeps > 0)
    return Status::invalid("the model has no stick line in a 2-D state: there is no leave from stick to resolve");
  return guarded([&] {
    const SecondOrderSystem system(s, S0, noise_mean);
    const path_integration::Grid grid(spec);
    path_integration::PathIntegrator march(system, grid, std::nullopt, {}, parallel);
    if (start.sd_x > 0.0) {
      std::vector<double> density(grid.node_count());
      for (std::size_t a = 0; a < grid.x_nodes(); ++a)
        for (std::size_t b = 0; b < grid.v_nodes(); ++b) {
          const double zx = (grid.x()[a] - start.mean_x) / start.sd_x, zv = (grid.v()[b] - start.mean_v) / start.sd_v;
          density[grid.index(a, b)] = std::exp(-0.5 * (zx * zx + zv * zv));
        }
      march.start_density(density, 0.0);
    } else {
      march.start_point(start.mean_x, start.mean_v, 0.0);
    }
    march_to_outputs(march, system, {}, parallel, {}, {}, {}, tau, output_steps, 0.0, 1.0, out, diagnostics);
  });
}

}  // namespace drillsim::model_mc
