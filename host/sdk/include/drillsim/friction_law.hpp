// Plugin kind: friction law, mu as a function of the sliding speed (seed eqs 3.6-3.8, 4.8, 5.11).
#pragma once

#include <cstddef>

#include "drillsim/plugin.hpp"

namespace drillsim {

/// A block of contact points (samples or nodes). Speeds are magnitudes (>= 0); the caller applies the
/// direction. `static_coefficient` may be null (use the law's own) or hold one value per point, so a
/// random static coefficient per sample reaches laws whose kinetic branch depends on it.
struct FrictionRequest {
  std::size_t count = 0;
  const double* sliding_speed = nullptr;       // m/s or rad/s, as the model defines it
  const double* static_coefficient = nullptr;  // 1, optional
  double* coefficient = nullptr;               // 1, out: kinetic coefficient
  double* derivative = nullptr;                // per unit speed, out, optional: d coefficient / d speed
};

class FrictionLaw : public Plugin {
 public:
  static constexpr PluginKind kind = PluginKind::friction_law;
  ~FrictionLaw() override;

  /// Coefficient that must be overcome to leave stick (mu_s, mu1).
  [[nodiscard]] virtual double static_coefficient() const noexcept = 0;
  /// Stick tolerance e: a relative speed below it counts as stick (seed eqs 4.10, 4.11).
  [[nodiscard]] virtual double stick_tolerance() const noexcept = 0;
  /// Kinetic coefficient (and optionally its slope) in slip.
  virtual void kinetic(const FrictionRequest& request) const noexcept = 0;
};

}  // namespace drillsim
