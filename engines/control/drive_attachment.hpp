// What every solver with a [controller] computes the same way when it wires a controller to a model's top drive:
// the ControllerSetup from the string with the top clamped (docs/control.md section 9) and the downhole
// measurement's delay as a whole number of steps. torsional_monte_carlo (the ch3 FEM) and
// axial_torsional_monte_carlo (the ch5 FEM) call both.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <drillsim/counts.hpp>
#include <drillsim/sdk.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace drillsim::control {

/// The controller's view of a string: J_t = M(top, top) (the drive plus the top element's share), and the string
/// below the top clamped there, over the rotation DOFs `below` (the top excluded; `bit` among them): its inertia
/// 1' M_rr 1, its first mode (lowest eigenvalue of K_rr, M_rr), its static stiffness 1 / (K_rr^-1)_bit,bit and
/// its impedance sqrt(k J). NaN where the string has none (no DOF below, or a singular clamped string).
inline ControllerSetup clamped_string_setup(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& stiffness,
                                            Eigen::Index top, const std::vector<Eigen::Index>& below, Eigen::Index bit,
                                            double set_speed, double dt) {
  ControllerSetup out;
  out.set_speed = set_speed;
  out.dt = dt;
  out.drive_inertia = mass(top, top);
  const auto m = static_cast<Eigen::Index>(below.size());
  if (m == 0) return out;
  Eigen::MatrixXd M(m, m), K(m, m);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      M(i, j) = mass(below[static_cast<std::size_t>(i)], below[static_cast<std::size_t>(j)]);
      K(i, j) = stiffness(below[static_cast<std::size_t>(i)], below[static_cast<std::size_t>(j)]);
    }
  out.string_inertia = M.sum();  // 1' M_rr 1
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> clamped(K, M, Eigen::EigenvaluesOnly);
  if (clamped.info() != Eigen::Success || !(clamped.eigenvalues()(0) > 0.0)) return out;
  out.first_mode_frequency = std::sqrt(clamped.eigenvalues()(0));
  const auto position = std::find(below.begin(), below.end(), bit);
  if (position == below.end()) return out;
  const auto b = static_cast<Eigen::Index>(position - below.begin());
  const Eigen::VectorXd unit = Eigen::VectorXd::Unit(m, b);
  out.string_stiffness = 1.0 / K.ldlt().solve(unit)(b);                       // 1 / (K_rr^-1)_bit,bit
  out.pipe_impedance = std::sqrt(out.string_stiffness * out.string_inertia);  // I_p sqrt(G rho) for a uniform pipe
  return out;
}

/// The delay of a controller's downhole bit-speed measurement in steps of `dt` (0 if it reads none). A whole number
/// of steps within 1e-9 relative, refused otherwise (std::invalid_argument naming controller.measurement_delay;
/// never rounded: the delay sets the phase lag the controller is tuned against).
inline std::size_t measurement_delay_steps(const Controller& controller, double dt) {
  if (!controller.uses_bit_speed()) return 0;
  const double delay = controller.downhole_delay();
  if (!(delay >= 0.0) || !std::isfinite(delay))
    throw std::invalid_argument("[controller] measurement_delay = " + std::to_string(delay) +
                                " s (rule: a finite delay >= 0)");
  if (delay == 0.0) return 0;
  return static_cast<std::size_t>(
      whole_count(delay, dt, "controller.measurement_delay", "'measurement_delay' / 'solver.dt'"));
}

}  // namespace drillsim::control
