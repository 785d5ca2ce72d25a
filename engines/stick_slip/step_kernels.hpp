// The sample-inner kernels of a block's central-difference step (block_simulation.cpp, eqs 4.21, 4.22, 4.39):
// the prediction of every sample to the step's end, and the common case of the close: every sample that stays in
// its stage without an event inside the step is committed branch-free (stick and slip as masks); the rest are
// flagged for the scalar pass (transitions, reflections, bridge draws), which redoes them from their unchanged
// state. One copy per instruction-set level, picked by active_simd_level() (drillsim/random_block.hpp, forced by
// DRILLSIM_ISA); every copy does the same IEEE operations in the same order, so the bits do not depend on it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace drillsim::sdof {

/// The arrays and constants of one step of a block (structure of arrays over `count` samples; dimensionless).
struct StepBlock {
  std::size_t count = 0;
  const std::uint8_t* sticking = nullptr;  // 1: stuck at the step's start
  const std::uint8_t* armed = nullptr;     // 1: armed slipping sample (eq 4.10)
  const std::int8_t* direction = nullptr;  // slip direction, +1 or -1
  double* x_end = nullptr;                 // predicted end position (written by predict_all)
  double* v_half = nullptr;                // slip: the half-step speed v_n + dt/2 a_n (predict_all)
  double* speed = nullptr;                 // slip: predicted relative speed along the direction in rad/s
                                           // (u * speed_scale: SdofSystem::law_torque's input), stick 0
  double* torque = nullptr;                // at the step's end: slip RHS of eq 4.22, stick f_a; in N m from
                                           // law_torque, close_common scales it to f in place
  double* capacity_end = nullptr;          // static capacity at the step's end, N m in, f out (as torque)
  const double* noise_start = nullptr;     // node noise W_n
  const double* noise_end = nullptr;       // node noise W_n+1
  double* x = nullptr;                     // in/out: the node state, advanced for the committed samples only
  double* v = nullptr;
  double* a = nullptr;
  double* required = nullptr;
  double* capacity = nullptr;
  std::uint8_t* flags = nullptr;  // out: 1 for the samples left to the scalar pass
  double c = 0.0, stick_speed = 0.0, step = 0.0, half_step = 0.0, damping_divisor = 0.0, tolerance = 0.0;
  double speed_scale = 0.0;     // SdofSystem::speed_scale, rad/s per unit of u
  double torque_inverse = 0.0;  // 1 / SdofSystem::torque_scale, as SdofSystem::torque scales
  bool bridge = false;          // stick-line crossings inside a step (NoiseSource::bridge)
  double variance = 0.0;        // G dt of the bridge test
  double bridge_cutoff = 0.0;   // BlockSimulation's 40 G dt (1 + 1e-12)
};

/// Writes x_end, v_half and speed: both stages' values, then a select (block_simulation.hpp: the slip torque is
/// taken at the speed predicted by v_n + dt a_n).
void predict_all(const StepBlock& step) noexcept;

/// Scales torque and capacity_end to f for every sample (in place), commits the samples that need no event
/// handling and flags the others; returns the number flagged.
[[nodiscard]] std::size_t close_common(const StepBlock& step) noexcept;

}  // namespace drillsim::sdof
