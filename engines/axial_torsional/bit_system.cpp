#include "bit_system.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <string>

namespace drillsim::at {

namespace {

constexpr double two_pi = 6.283185307179586476925286766559;

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

}  // namespace

Status make_bit_system(const ElementModel& model, const BitRockLaw& law, const FrictionLaw* friction, BitSystem& out) {
  out.model = &model;
  out.law = &law;
  out.friction = friction;
  out.dofs = model.dof_count();
  out.half_bandwidth = model.half_bandwidth();
  const auto n = static_cast<Eigen::Index>(out.dofs);
  out.mass.resize(n, n), out.damping.resize(n, n), out.stiffness.resize(n, n);
  out.load.resize(n);
  DRILLSIM_TRY(model.assemble(out.mass.data(), out.damping.data(), out.stiffness.data()));
  DRILLSIM_TRY(model.static_load(out.load.data()));
  const std::ptrdiff_t axial = model.dof("bit_axial"), torsional = model.dof("bit_torsional");
  if (axial < 0 || torsional < 0)
    return Status::invalid("[model] this model has no 'bit_axial' and 'bit_torsional' DOFs (use axial_torsional_bar)");
  out.bit_axial = static_cast<std::size_t>(axial);
  out.bit_torsional = static_cast<std::size_t>(torsional);
  // A model without a rotary speed leaves it 0 (laws with a harmonic term then have none), as before ABI 4.
  const double top_speed = model.operating_point().top_speed;
  out.top_speed = std::isfinite(top_speed) ? top_speed : 0.0;
  out.controlled = false;
  for (const BoundaryDrive& drive : model.drives()) {
    if (drive.kind != BoundaryDrive::Kind::controller_torque)
      return Status::invalid(
          "[model] declares a drive other than a controller torque, which the chapter-5 solvers "
          "do not support");
    if (out.controlled || drive.dof >= out.dofs || drive.dof == out.bit_axial || drive.dof == out.bit_torsional)
      return Status::invalid(
          "[model] declares a controlled top the chapter-5 solvers cannot use (rule: one "
          "controller torque on a torsional DOF that is not the bit's)");
    out.controlled = true;
    out.top = drive.dof;
  }
  return Status::ok();
}

NoiseIntensity noise_intensity(const RandomInput& input, double dt) {
  NoiseIntensity out;
  out.mean = input.mean(dt);
  const double v = input.variance(dt), v_half = input.variance(0.5 * dt);
  out.white = input.is_process() && input.state_size() == 0 && std::isfinite(v) &&
              std::abs(0.5 * v_half - v) <= 1e-12 * std::abs(v);
  out.spectral_density = out.white ? v * dt / two_pi : 0.0;
  return out;
}

Status bit_forces(const BitSystem& system, double depth_of_cut, double bit_speed, BitForces& out) {
  BitRockRequest r;
  r.count = 1;
  r.top_speed = system.top_speed;
  r.depth_of_cut = &depth_of_cut;
  r.angular_velocity = &bit_speed;
  r.friction = system.friction;
  r.weight_on_bit = &out.weight_on_bit;
  r.torque_on_bit = &out.torque_on_bit;
  r.weight_on_bit_slope = &out.weight_slope;
  r.torque_on_bit_slope = &out.torque_slope;
  r.torque_on_bit_speed_slope = &out.torque_speed_slope;
  return system.law->evaluate(r);
}

Status solve_static_state(const BitSystem& system, const StaticOptions& options, StaticState& out) {
  const auto n = static_cast<Eigen::Index>(system.dofs);
  const auto a = static_cast<Eigen::Index>(system.bit_axial), t = static_cast<Eigen::Index>(system.bit_torsional);
  const double scale = std::max(system.load.cwiseAbs().maxCoeff(), 1.0);
  const auto top = static_cast<Eigen::Index>(system.top);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  BitForces f;
  // Eq 5.45 with the bit forces of eq A2: r(q) = K q - F0 + WOB e_a + TOB e_t.
  auto residual = [&](const Eigen::VectorXd& x, BitForces& forces, Eigen::VectorXd& r) -> Status {
    DRILLSIM_TRY(bit_forces(system, x(a), system.top_speed, forces));
    r = system.stiffness * x - system.load;
    r(a) += forces.weight_on_bit;
    r(t) += forces.torque_on_bit;
    if (system.controlled) r(top) = x(top);  // pinned: the drive's torque takes the row's residual
    return Status::ok();
  };
  Eigen::VectorXd r(n), trial_r(n);
  DRILLSIM_TRY(residual(q, f, r));
  double norm = r.cwiseAbs().maxCoeff() / scale;
  std::size_t iteration = 0;
  for (; iteration < options.max_iterations && !(norm <= options.tolerance); ++iteration) {
    Eigen::MatrixXd J = system.stiffness;
    J(a, a) += f.weight_slope;
    J(t, a) += f.torque_slope;
    if (system.controlled) {
      J.row(top).setZero();
      J(top, top) = 1.0;
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(J);
    if (!lu.isInvertible())
      return Status::error(StatusCode::not_converged,
                           "static state (eq 5.45): the tangent stiffness is singular at depth of cut " + number(q(a)) +
                               " m (WOB slope " + number(f.weight_slope) +
                               " N/m): the bit-rock law gives no axial stiffness there, so the string has no "
                               "equilibrium position; check the hook load and the law's parameters");
    const Eigen::VectorXd step = lu.solve(-r);
    double lambda = 1.0, trial_norm = 0.0;
    Eigen::VectorXd trial;
    BitForces trial_f;
    for (int halving = 0; halving < 40; ++halving, lambda *= 0.5) {
      trial = q + lambda * step;
      DRILLSIM_TRY(residual(trial, trial_f, trial_r));
      trial_norm = trial_r.cwiseAbs().maxCoeff() / scale;
      if (trial_norm <= (1.0 - 1e-4 * lambda) * norm) break;
    }
    if (!(trial_norm < norm))
      return Status::error(StatusCode::not_converged,
                           "static state (eq 5.45): the line search found no decrease of the residual after " +
                               std::to_string(iteration) + " Newton iterations (residual " + number(norm) +
                               " of the load, [solver] static_tolerance = " + number(options.tolerance) + ")");
    q = trial, r = trial_r, f = trial_f, norm = trial_norm;
  }
  if (!(norm <= options.tolerance))
    return Status::error(StatusCode::not_converged,
                         "static state (eq 5.45) did not converge in [solver] static_max_iterations = " +
                             std::to_string(options.max_iterations) + " Newton iterations: residual " + number(norm) +
                             " of the load, above [solver] static_tolerance = " + number(options.tolerance));
  out.displacement = q;
  out.bit = f;
  out.depth_of_cut = q(a);
  out.iterations = iteration;
  out.residual = norm;
  out.drive_torque =
      system.controlled ? (system.stiffness.row(top).dot(q) - system.load(top)) : 0.0;  // eq 5.45's top row
  return Status::ok();
}

}  // namespace drillsim::at
