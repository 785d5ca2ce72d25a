#include "sdof_slip.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace drillsim::path_integration {

SdofSlip::SdofSlip(const sdof::SdofSystem& system, double noise_intensity, double noise_mean)
    : system_(&system), noise_intensity_(noise_intensity), noise_mean_(noise_mean) {}

void SdofSlip::drift(const DriftBlock& block) const {
  const std::size_t n = block.count;
  if (n == 0) return;
  const sdof::SdofSystem& s = *system_;
  // Scratch per call: the engine calls drift from several threads at once.
  sdof::TorqueScratch scratch;
  std::vector<double> speed(n), torque(n);
  const std::vector<std::uint8_t> slipping(n, 0);
  // u = omega~ - v. Slip is u > 0; a state past the stick line (u < 0) is dragged onto the line by the path
  // integration, so the drift only meets one inside an RK4 step, where the forward-slip law is continued at
  // u = 0+ rather than switched to back rotation (whose reversed friction would be a jump of 2 f_k).
  for (std::size_t i = 0; i < n; ++i) speed[i] = std::max(s.stick_speed - block.v[i], 0.0);
  auto evaluate = [&](const std::vector<double>& u, std::vector<double>& out) {
    const Status status = s.torque({n, block.time, u.data(), slipping.data(), nullptr, out.data(), nullptr}, scratch);
    if (!status) throw std::runtime_error("path integration: the bit-rock law failed in slip: " + status.message());
  };
  evaluate(speed, torque);
  for (std::size_t i = 0; i < n; ++i)
    block.acceleration[i] = torque[i] - s.c * block.v[i] - block.x[i] + noise_mean_;  // eq 4.22
  if (block.d_dx != nullptr)
    for (std::size_t i = 0; i < n; ++i) block.d_dx[i] = -1.0;
  if (block.d_dv == nullptr) return;
  // d torque / du by a forward difference (it must not cross u = 0, where the friction's sign is defined);
  // exact for Coulomb friction, O(h) = 1e-7 relative for a smooth law.
  std::vector<double> shifted(n), torque_shifted(n), step(n);
  for (std::size_t i = 0; i < n; ++i) {
    step[i] = 1e-7 * std::max(1.0, std::abs(speed[i]));
    shifted[i] = speed[i] + step[i];
  }
  evaluate(shifted, torque_shifted);
  for (std::size_t i = 0; i < n; ++i) {
    const double slope = (torque_shifted[i] - torque[i]) / (shifted[i] - speed[i]);
    block.d_dv[i] = -slope - s.c;  // du/dv = -1
  }
}

double SdofSlip::reflection_pause(double x, double time) const {
  const sdof::SdofSystem& s = *system_;
  sdof::TorqueScratch scratch;
  // Just off the line on either side, as the Monte Carlo solver's reflect_at_zero evaluates them: the friction's
  // sign is that of u (eq 4.8).
  constexpr double just_off_line = 1e-12;
  const double speed[2] = {just_off_line, -just_off_line};
  const std::uint8_t slipping[2] = {0, 0};
  double torque[2] = {0.0, 0.0};
  const Status status = s.torque({2, time, speed, slipping, nullptr, torque, nullptr}, scratch);
  if (!status) throw std::runtime_error("path integration: the bit-rock law failed at the line: " + status.message());
  // s' = -v' = -(torque - c omega~ - x + mean noise) (eq 4.22) on either side.
  const double mu = -(torque[0] - s.c * s.stick_speed - x + noise_mean_);
  const double b = -(torque[1] - s.c * s.stick_speed - x + noise_mean_);
  return b > 0.0 ? mu / b : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace drillsim::path_integration
