// The slip stage of the single-DOF stick-slip model (seed eq 4.22, docs/stick-slip.md section 3) as a
// path-integration system: the drift comes from the same SdofSystem the Monte Carlo solver integrates, so both
// solvers use one set of equations and any plugin bit-rock or friction law.
//
//   x' = v,   v' = torque(u, t) - c v - x + W(t),   u = max(omega~ - v, 0)  (relative speed, > 0 in slip),
//
// with W white noise of intensity G (E[W W] = G delta, G = 2 pi S0, eq 4.35) plus its constant mean.
#pragma once

#include "engines/path_integration/system.hpp"
#include "engines/stick_slip/sdof_system.hpp"

namespace drillsim::path_integration {

class SdofSlip final : public System {
 public:
  /// `noise_intensity` G and `noise_mean` are dimensionless (already scaled by the caller).
  SdofSlip(const sdof::SdofSystem& system, double noise_intensity, double noise_mean);

  /// Throws std::runtime_error if the bit-rock law refuses an evaluation. Thread-safe.
  void drift(const DriftBlock& block) const override;
  [[nodiscard]] double noise_intensity() const override { return noise_intensity_; }
  /// kappa = mu / b at (x, the stick speed, time) for Options::reflection_pause: mu the drift of the slip speed
  /// s = omega~ - v at s = 0+ (forward friction), b at s = 0- (reversed friction, eq 4.8). NaN where b <= 0 (the
  /// reversed friction does not push the path back). Throws std::runtime_error if the bit-rock law fails.
  [[nodiscard]] double reflection_pause(double x, double time) const;

 private:
  const sdof::SdofSystem* system_;
  double noise_intensity_, noise_mean_;
};

}  // namespace drillsim::path_integration
