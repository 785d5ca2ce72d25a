// The pieces both chapter-5 solvers (statistical linearisation + stochastic Newmark, and nonlinear Newmark Monte
// Carlo) assemble from their components: the structure (M, C, K, constant load, the bit's DOFs, the top speed),
// the bit-rock and friction laws, the white noise, and the static initial state of eq 5.45.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <drillsim/sdk.hpp>
#include <string>

namespace drillsim::at {

struct BitSystem {
  const ElementModel* model = nullptr;
  const BitRockLaw* law = nullptr;
  const FrictionLaw* friction = nullptr;
  std::size_t dofs = 0, half_bandwidth = 0;
  std::size_t bit_axial = 0, bit_torsional = 0;  // DOF indices
  double top_speed = 0.0;                        // rad/s: bit speed = top_speed + relative torsional velocity
  // A controlled top (axial_torsional_bar top_drive = "controller", docs/control.md 9a): DOF `top` is the top's
  // rotation relative to the rigid rotation at the set speed top_speed, loaded by the controller's motor torque.
  bool controlled = false;
  std::size_t top = 0;
  Eigen::MatrixXd mass, damping, stiffness;
  Eigen::VectorXd load;  // constant generalised force (everything but WOB, TOB and the noise)
};

/// Reads the model's matrices, constant load, the 'bit_axial' and 'bit_torsional' DOFs and the top speed
/// (its derived quantity rotary_speed_rad_per_s; 0 if the model reports none, i.e. a model in the real frame).
Status make_bit_system(const ElementModel& model, const BitRockLaw& law, const FrictionLaw* friction, BitSystem& out);

/// White noise read from a random input: S0 = variance(dt) dt / 2 pi and its mean. `white` is false for an input
/// that is not a memoryless process with variance proportional to 1/dt (then S0 is meaningless).
struct NoiseIntensity {
  double spectral_density = 0.0, mean = 0.0;
  bool white = false;
};
NoiseIntensity noise_intensity(const RandomInput& input, double dt);

/// The bit's forces at one state: WOB, TOB and their slopes (one law call).
struct BitForces {
  double weight_on_bit = 0.0, torque_on_bit = 0.0;
  double weight_slope = 0.0, torque_slope = 0.0, torque_speed_slope = 0.0;
};
Status bit_forces(const BitSystem& system, double depth_of_cut, double bit_speed, BitForces& out);

/// Eq 5.45: K q0 = F(q0) with the bit turning at the top speed (the axial and relative torsional velocities
/// are zero), by Newton's method with a backtracking line search on the residual norm. A controlled top is pinned
/// at 0 (the drive holds it; the torsional string is otherwise free and K singular) and its row's residual is the
/// motor torque StaticState::drive_torque.
struct StaticOptions {
  double tolerance = 1e-10;  // on max |residual| / max |load|
  std::size_t max_iterations = 50;
};
struct StaticState {
  Eigen::VectorXd displacement;
  BitForces bit;
  double depth_of_cut = 0.0;
  std::size_t iterations = 0;
  double residual = 0.0;  // relative, as the tolerance
  // A controlled top is held at the set speed in the static state (its rotation pinned at 0): the motor torque
  // that holds it there, (K q0 - F0)_top, N m (0 without a controlled top).
  double drive_torque = 0.0;
};
/// Fails with StatusCode::not_converged and a message naming [solver] static_tolerance / static_max_iterations
/// when Newton does not reach the tolerance, or when the tangent is singular (e.g. no contact stiffness).
Status solve_static_state(const BitSystem& system, const StaticOptions& options, StaticState& out);

}  // namespace drillsim::at
