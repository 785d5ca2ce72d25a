// What the path-integration engine integrates: a second-order scalar system with additive white noise on
// the velocity equation,
//     x' = v,    v' = a(x, v, t) + sqrt(G) xi(t),    E[xi(t) xi(t + s)] = delta(s),
// optionally bounded by a stick line v = v_s (seed eqs 4.21, 4.22). The engine knows nothing about
// drillstrings: the solver plugin adapts its model, friction and bit-rock laws to this interface.
#pragma once

#include <cstddef>
#include <limits>

namespace drillsim::path_integration {

/// One block of states at one time (structure of arrays), so a law behind the system is called once per
/// block. `d_dx` and `d_dv` (the drift's Jacobian) are null when the caller does not need them.
struct DriftBlock {
  std::size_t count = 0;
  double time = 0.0;
  const double* x = nullptr;
  const double* v = nullptr;
  double* acceleration = nullptr;
  double* d_dx = nullptr;
  double* d_dv = nullptr;
};

enum class Linearity {
  unknown,    // the engine samples the drift over the slip region and decides
  linear,     // a = k_x x + k_v v + f(t) with constant k_x, k_v (checked by sampling; a mismatch throws)
  nonlinear,  // short-time Gaussian with the drift linearised along each mean path
};

class System {
 public:
  System() = default;
  System(const System&) = delete;
  System& operator=(const System&) = delete;
  virtual ~System() = default;

  /// Drift a(x, v, t) and, when asked, its partial derivatives. May throw std::runtime_error.
  virtual void drift(const DriftBlock& block) const = 0;
  /// G = 2 pi S0 (seed eq 4.35): the variance of the velocity increment per unit time.
  [[nodiscard]] virtual double noise_intensity() const = 0;
  [[nodiscard]] virtual Linearity linearity() const { return Linearity::unknown; }
};

/// The stick line (seed eqs 4.10, 4.21, Fig 4.5). Slip is v < entry_velocity; probability that a transition
/// carries to v >= entry_velocity is dragged parallel to v onto the line v = velocity (seed Fig 4.5; with
/// entry_velocity = velocity - e the band of eq 4.10, where the bit enters stick before its speed quite reaches
/// the ground's). Mass on the line at x >= release_position leaves stick at once (the torque already exceeds
/// static friction, eq 4.21) and slips on from (x, velocity); mass at smaller x is stuck: it moves with the
/// line, x' = velocity, and is released when it reaches release_position (eq 4.23).
struct StickLine {
  double velocity = 0.0;
  double entry_velocity = std::numeric_limits<double>::quiet_NaN();  // NaN: the line itself
  double release_position = std::numeric_limits<double>::infinity();

  [[nodiscard]] double entry() const noexcept { return entry_velocity == entry_velocity ? entry_velocity : velocity; }
};

}  // namespace drillsim::path_integration
