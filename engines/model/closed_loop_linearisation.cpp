#include "closed_loop_linearisation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "contact_events.hpp"

namespace drillsim::model_mc {
namespace {

/// exp(X) by scaling and squaring with a Taylor series of 24 terms after scaling to ||X|| <= 1/2 (error below
/// 1e-16 relative: 0.5^25 / 25!); the loop matrices here are at most a few dozen wide.
Eigen::MatrixXd exponential(const Eigen::MatrixXd& x) {
  const double norm = x.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  while (norm / std::ldexp(1.0, squarings) > 0.5) ++squarings;
  const Eigen::MatrixXd scaled = x / std::ldexp(1.0, squarings);
  Eigen::MatrixXd term = Eigen::MatrixXd::Identity(x.rows(), x.cols()), sum = term;
  for (int k = 1; k <= 24; ++k) {
    term = term * scaled / static_cast<double>(k);
    sum += term;
  }
  for (int k = 0; k < squarings; ++k) sum = sum * sum;
  return sum;
}

}  // namespace

Status steady_drive_torque(const ModelSystem& s, double speed, double& torque) {
  const auto n = static_cast<Eigen::Index>(s.dofs);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  const double scale = std::max(1.0, s.stiffness.cwiseAbs().maxCoeff());
  if (!((s.stiffness * ones).cwiseAbs().maxCoeff() <= 1e-9 * scale))
    return Status::invalid(
        "the linear check needs a string free to rotate as a whole (K 1 = 0): this model's "
        "stiffness holds its rigid rotation");
  torque = ones.dot(s.damping * ones * speed - s.load);
  for (const ContactPoint& c : s.contacts) {
    const double u = speed - c.ground_speed, mu = kinetic_at(*s.friction, u);
    torque += c.normal_force * c.lever_arm * mu * (u > 0.0 ? 1.0 : (u < 0.0 ? -1.0 : 0.0));
  }
  return Status::ok();
}

Status linearise_closed_loop(const ModelSystem& s, const LinearCheckSetup& setup, LinearCheck& out) {
  try {
    out = LinearCheck{};
    if (s.first_order) return Status::invalid("the linear check is for second-order (torsional) models");
    const auto nf = static_cast<Eigen::Index>(s.free_dofs.size());
    auto free_index = [&](std::size_t dof) -> Eigen::Index {
      for (Eigen::Index i = 0; i < nf; ++i)
        if (s.free_dofs[static_cast<std::size_t>(i)] == dof) return i;
      return -1;
    };
    Eigen::MatrixXd M(nf, nf), C(nf, nf), K(nf, nf);
    for (Eigen::Index i = 0; i < nf; ++i)
      for (Eigen::Index j = 0; j < nf; ++j) {
        const auto a = static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(i)]);
        const auto b = static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(j)]);
        M(i, j) = s.mass(a, b), C(i, j) = s.damping(a, b), K(i, j) = s.stiffness(a, b);
      }
    // The friction law's slope at the operating sliding speed: a damper F_N r mu'(u0) on each contact DOF.
    for (std::size_t k = 0; k < s.contacts.size(); ++k) {
      const ContactPoint& c = s.contacts[k];
      double slope = std::numeric_limits<double>::quiet_NaN();
      kinetic_at(*s.friction, setup.speed - c.ground_speed, nullptr, &slope);
      if (!std::isfinite(slope))
        return Status::invalid("the [friction] law gives no finite slope d mu / du at the operating speed");
      if (k == setup.bit_contact) out.friction_slope = slope;
      const Eigen::Index i = free_index(c.dof);
      if (i >= 0) C(i, i) += c.normal_force * c.lever_arm * slope;
    }
    DRILLSIM_TRY(steady_drive_torque(s, setup.speed, out.held_torque));
    const Eigen::MatrixXd Minv = M.inverse();
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * nf, 2 * nf);
    A.topRightCorner(nf, nf).setIdentity();
    A.bottomLeftCorner(nf, nf) = -Minv * K;
    A.bottomRightCorner(nf, nf) = -Minv * C;

    Eigen::VectorXcd s_values;
    if (setup.controller == nullptr) {
      s_values = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
    } else {
      Controller& controller = *setup.controller;
      const Eigen::Index top = free_index(setup.top);
      if (top < 0) return Status::invalid("the controlled top DOF is driven at a prescribed speed");
      // The controller's step map by central differences: samples 0 (steady), then +-h for each state entry, the
      // top speed, the surface torque and (a controller that reads the bit) the delayed bit speed.
      const bool reads_bit = controller.uses_bit_speed();
      const std::size_t measured = reads_bit ? 3 : 2;
      const std::size_t nc = controller.state_size(), inputs = nc + measured, samples = 1 + 2 * inputs;
      std::vector<double> held(samples, out.held_torque), state(nc * samples), speed(samples, setup.speed),
          torque(samples, out.held_torque), motor(samples, 0.0), bit_speed(samples, setup.speed);
      std::vector<std::uint64_t> saturated(samples, 0);
      DRILLSIM_TRY(controller.initialise(samples, held.data(), state.data()));
      std::vector<double> steps(inputs);
      for (std::size_t j = 0; j < inputs; ++j) {
        const double base = j < nc ? state[j * samples] : (j == nc + 1 ? out.held_torque : setup.speed);
        steps[j] = 1e-6 * std::max(1.0, std::abs(base));
        for (int side = 0; side < 2; ++side) {
          const std::size_t sample = 1 + 2 * j + static_cast<std::size_t>(side);
          const double h = side == 0 ? steps[j] : -steps[j];
          if (j < nc)
            state[j * samples + sample] += h;
          else if (j == nc)
            speed[sample] += h;
          else if (j == nc + 1)
            torque[sample] += h;
          else
            bit_speed[sample] += h;
        }
      }
      ControllerBlock block;
      block.samples = samples;
      block.time = 0.0;
      block.dt = setup.dt;
      block.top_speed = speed.data();
      block.surface_torque = torque.data();
      if (reads_bit) block.bit_speed = bit_speed.data();
      block.state = state.data();
      block.motor_torque = motor.data();
      block.saturation_steps = saturated.data();
      DRILLSIM_TRY(controller.control(block));
      if (std::any_of(saturated.begin(), saturated.end(), [](std::uint64_t n) { return n > 0; })) {
        out.saturated = true;
        return Status::ok();
      }
      // x_c' = Ac x_c + Bc y, T_m = Cc x_c + Dc y with y = (top speed, surface torque[, delayed bit speed]).
      const auto ncx = static_cast<Eigen::Index>(nc);
      const auto ny = static_cast<Eigen::Index>(measured);
      Eigen::MatrixXd Ac(ncx, ncx), Bc(ncx, ny), Cc(1, ncx), Dc(1, ny);
      for (std::size_t j = 0; j < inputs; ++j) {
        const std::size_t plus = 1 + 2 * j, minus = plus + 1;
        const double width = 2.0 * steps[j];
        for (std::size_t i = 0; i < nc; ++i) {
          const double d = (state[i * samples + plus] - state[i * samples + minus]) / width;
          if (j < nc)
            Ac(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = d;
          else
            Bc(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j - nc)) = d;
        }
        const double dm = (motor[plus] - motor[minus]) / width;
        if (j < nc)
          Cc(0, static_cast<Eigen::Index>(j)) = dm;
        else
          Dc(0, static_cast<Eigen::Index>(j - nc)) = dm;
      }
      // The plant over one step with the motor torque held (zero-order hold): [Phi Gamma] = exp([[A B], [0 0]] dt).
      Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(2 * nf + 1, 2 * nf + 1);
      augmented.topLeftCorner(2 * nf, 2 * nf) = A * setup.dt;
      augmented.block(nf, 2 * nf, nf, 1) = Minv.col(top) * setup.dt;
      const Eigen::MatrixXd map = exponential(augmented);
      const Eigen::MatrixXd Phi = map.topLeftCorner(2 * nf, 2 * nf);
      const Eigen::MatrixXd Gamma = map.block(0, 2 * nf, 2 * nf, 1);
      // The loop's state X = (dq, dq', x_c, d_1..d_n): the plant, the controller, the bit-speed delay slots.
      const auto delay = static_cast<Eigen::Index>(reads_bit ? setup.bit_speed_delay_steps : 0);
      const Eigen::Index size = 2 * nf + ncx + delay;
      Eigen::Index bit = -1;
      if (reads_bit) {
        if (s.contacts.size() <= setup.bit_contact)
          return Status::invalid("a controller that reads the bit speed needs the model's bit contact");
        bit = free_index(s.contacts[setup.bit_contact].dof);
        if (bit < 0) return Status::invalid("the bit DOF a bit-speed controller reads is not free");
      }
      // Measurements as functions of X: y1 = dq'_top, y2 = (K dq + C dq')_top (the string's torque at the top,
      // without friction), y3 = the bit speed as the controller reads it (d_n, or dq'_bit without delay).
      Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(ny, size);
      Y(0, nf + top) = 1.0;
      for (Eigen::Index j = 0; j < nf; ++j) {
        const auto b = static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(j)]);
        const auto t = static_cast<Eigen::Index>(setup.top);
        Y(1, j) = s.stiffness(t, b);
        Y(1, nf + j) = s.damping(t, b);
      }
      if (reads_bit) Y(2, delay > 0 ? 2 * nf + ncx + delay - 1 : nf + bit) = 1.0;
      Eigen::MatrixXd loop = Eigen::MatrixXd::Zero(size, size);
      loop.topLeftCorner(2 * nf, 2 * nf) = Phi;
      loop.block(2 * nf, 2 * nf, ncx, ncx) = Ac;
      // T_m = Cc x_c + Dc y acts on the plant through Gamma; the controller's state moves by Bc y.
      Eigen::MatrixXd torque_row = Dc * Y;
      torque_row.block(0, 2 * nf, 1, ncx) += Cc;
      loop.topRows(2 * nf) += Gamma * torque_row;
      loop.block(2 * nf, 0, ncx, size) += Bc * Y;
      // The delay line shifts by one slot a step: d_1' = dq'_bit (measured this step), d_j' = d_(j-1).
      for (Eigen::Index j = 0; j < delay; ++j) {
        const Eigen::Index row = 2 * nf + ncx + j;
        if (j == 0)
          loop(row, nf + bit) = 1.0;
        else
          loop(row, row - 1) = 1.0;
      }
      const Eigen::VectorXcd z = Eigen::EigenSolver<Eigen::MatrixXd>(loop).eigenvalues();
      s_values.resize(z.size());
      // z = 0 (a delay slot or filter nothing feeds back): infinitely damped, no mode; marked as s = 0 to be left out.
      for (Eigen::Index i = 0; i < z.size(); ++i)
        s_values(i) = std::abs(z(i)) > 1e-300 ? std::log(z(i)) / setup.dt : std::complex<double>(0.0, 0.0);
    }
    // The modes: one of each complex pair, the rigid rotation (s = 0 to rounding) left out. With a controller
    // s = log(z) / dt carries the central differences' rounding, |z - 1| ~ 1e-10: a mode with |z - 1| below 1e-7
    // (a period above 6e7 steps) is that rotation, or a controller state nothing feeds back (a filter held at h = 0).
    double largest = 0.0;
    for (Eigen::Index i = 0; i < s_values.size(); ++i) largest = std::max(largest, std::abs(s_values(i)));
    const double rigid = std::max(1e-9 * std::max(1.0, largest), setup.controller != nullptr ? 1e-7 / setup.dt : 0.0);
    for (Eigen::Index i = 0; i < s_values.size(); ++i) {
      const std::complex<double> e = s_values(i);
      if (std::abs(e) <= rigid || e.imag() < 0.0) continue;
      LinearMode mode;
      mode.eigenvalue = e;
      mode.frequency = std::abs(e);
      mode.damping_ratio = -e.real() / mode.frequency;
      out.modes.push_back(mode);
    }
    std::sort(out.modes.begin(), out.modes.end(),
              [](const LinearMode& a, const LinearMode& b) { return a.frequency < b.frequency; });
    for (const LinearMode& mode : out.modes)
      out.least_damping_ratio = std::isnan(out.least_damping_ratio)
                                    ? mode.damping_ratio
                                    : std::min(out.least_damping_ratio, mode.damping_ratio);
    return Status::ok();
  } catch (const std::exception& error) {
    return Status::failure(std::string("linear check: ") + error.what());
  }
}

std::vector<double> damping_sign_changes(const std::vector<double>& speeds, const std::vector<double>& damping) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < speeds.size(); ++i) {
    const double a = damping[i - 1], b = damping[i];
    if (!std::isfinite(a) || !std::isfinite(b) || (a < 0.0) == (b < 0.0)) continue;
    crossings.push_back(speeds[i - 1] + (speeds[i] - speeds[i - 1]) * a / (a - b));
  }
  return crossings;
}

}  // namespace drillsim::model_mc
