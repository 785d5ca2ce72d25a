// The common case of a block's step close, as one sample-inner loop (block_simulation.cpp): every sample that
// stays in its stage without an event inside the step is committed branch-free; the rest are flagged for the
// scalar pass (transitions, reflections, bridge draws), which redoes them from their unchanged state.
#pragma once

#include <cstddef>
#include <cstdint>

namespace drillsim::sdof {

/// The arrays and constants of one close (structure of arrays over `count` samples; dimensionless).
struct StepClose {
  std::size_t count = 0;
  const std::uint8_t* sticking = nullptr;  // 1: stuck at the step's start
  const std::uint8_t* armed = nullptr;     // 1: armed slipping sample (eq 4.10)
  const std::int8_t* direction = nullptr;  // slip direction, +1 or -1
  const double* x_end = nullptr;           // predicted end position
  const double* v_half = nullptr;          // slip: the half-step speed v_n + dt/2 a_n
  const double* torque = nullptr;          // at the step's end: slip RHS of eq 4.22, stick f_a
  const double* capacity_end = nullptr;    // static capacity at the step's end
  const double* noise_start = nullptr;     // node noise W_n
  const double* noise_end = nullptr;       // node noise W_n+1
  double* x = nullptr;                     // in/out: the node state, advanced for the committed samples only
  double* v = nullptr;
  double* a = nullptr;
  double* required = nullptr;
  double* capacity = nullptr;
  std::uint8_t* flags = nullptr;  // out: 1 for the samples left to the scalar pass
  double c = 0.0, stick_speed = 0.0, half_step = 0.0, damping_divisor = 0.0, tolerance = 0.0;
  bool bridge = false;         // stick-line crossings inside a step (NoiseSource::bridge)
  double variance = 0.0;       // G dt of the bridge test
  double bridge_cutoff = 0.0;  // BlockSimulation's 40 G dt (1 + 1e-12)
};

/// The arrays and constants of one prediction: every sample to the step's end in its current stage.
struct StepPredict {
  std::size_t count = 0;
  const std::uint8_t* sticking = nullptr;
  const std::int8_t* direction = nullptr;
  const double* x = nullptr;  // node state at the step's start (a stuck sample's a is NaN)
  const double* v = nullptr;
  const double* a = nullptr;
  double* v_half = nullptr;  // out: v + dt/2 a
  double* x_end = nullptr;   // out: slip x + dt v_half, stick x + omega~ dt (eq 4.21)
  double* speed = nullptr;   // out: slip the predicted relative speed along the direction, stick 0
  double stick_speed = 0.0, step = 0.0;
};

/// Both stages' values, then a select (block_simulation.hpp: the torque is taken at v_n + dt a_n).
void predict_all(const StepPredict& step) noexcept;

/// Commits the samples that need no event handling and flags the others; returns the number flagged. The
/// copy of the instruction set active_simd_level() names runs (drillsim/random_block.hpp): every copy does the
/// same IEEE operations in the same order, so the bits do not depend on the level.
[[nodiscard]] std::size_t close_common(const StepClose& step) noexcept;

}  // namespace drillsim::sdof
