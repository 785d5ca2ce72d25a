#include "buckling.hpp"

#include <algorithm>
#include <cmath>

namespace drillsim::buckling {
namespace {

/// Root of F^2 = c EI (q0 + sign F kappa) / r with q0 = w sin(alpha); sign +1 build, -1 drop.
double curved_hole_load(double c, double ei, double r, double q0, double kappa) noexcept {
  if (kappa == 0.0) return std::sqrt(c * ei * q0 / r);
  const double k = std::fabs(kappa);
  const double scale = c * ei * k / (2.0 * r);
  const double root = std::sqrt(1.0 + 4.0 * r * q0 / (c * ei * k * k));
  return kappa > 0.0 ? scale * (root + 1.0) : scale * (root - 1.0);
}

void add_range(std::vector<BuckledRange>& ranges, double top, double bottom, BucklingMode mode) {
  if (!(bottom > top)) return;
  // Elements run from the bit up, so a range continuing upwards touches the previous one's top.
  if (!ranges.empty() && std::fabs(ranges.back().md_top - bottom) <= 1e-9 * std::max(1.0, bottom)) {
    ranges.back().md_top = top;
    return;
  }
  ranges.push_back({top, bottom, mode});
}

/// Part of [0, 1] (s = 0 at the lower node) where -(f0 + (f1 - f0) s) > limit.
bool compressed_part(double f0, double f1, double limit, double& s_low, double& s_high) {
  const double c0 = -f0 - limit, c1 = -f1 - limit;  // > 0 where buckled
  if (c0 <= 0.0 && c1 <= 0.0) return false;
  if (c0 > 0.0 && c1 > 0.0) {
    s_low = 0.0;
    s_high = 1.0;
    return true;
  }
  const double s = c0 / (c0 - c1);
  if (c0 > 0.0) {
    s_low = 0.0;
    s_high = s;
  } else {
    s_low = s;
    s_high = 1.0;
  }
  return s_high > s_low;
}

}  // namespace

CriticalLoads critical_loads(const BucklingElement& e) noexcept {
  const double ei = e.bending_stiffness, w = e.buoyed_unit_weight, r = e.radial_clearance;
  const double vertical_scale = std::cbrt(ei * w * w);
  CriticalLoads loads{2.55 * vertical_scale, 5.55 * vertical_scale};  // Lubinski; Wu and Juvkam-Wold
  const double q0 = w * std::fabs(std::sin(e.inclination));
  if (q0 > 0.0 && r > 0.0) {
    loads.sinusoidal = std::max(loads.sinusoidal, curved_hole_load(4.0, ei, r, q0, e.build_curvature));
    loads.helical = std::max(loads.helical, curved_hole_load(8.0, ei, r, q0, e.build_curvature));
  }
  return loads;
}

BucklingReport check_buckling(const std::vector<BucklingElement>& elements, const double* force) {
  BucklingReport report;
  report.critical.resize(elements.size());
  report.mode.assign(elements.size(), BucklingMode::none);
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const BucklingElement& e = elements[i];
    const CriticalLoads loads = critical_loads(e);
    report.critical[i] = loads;
    const double f0 = force[i], f1 = force[i + 1];
    const double length = e.md_lower - e.md_upper;
    double lo = 0.0, hi = 0.0;
    if (compressed_part(f0, f1, loads.sinusoidal, lo, hi)) {
      report.mode[i] = BucklingMode::sinusoidal;
      add_range(report.sinusoidal_ranges, e.md_lower - hi * length, e.md_lower - lo * length, BucklingMode::sinusoidal);
      report.sinusoidal_length += (hi - lo) * length;
    }
    if (compressed_part(f0, f1, loads.helical, lo, hi)) {
      report.mode[i] = BucklingMode::helical;
      add_range(report.helical_ranges, e.md_lower - hi * length, e.md_lower - lo * length, BucklingMode::helical);
      report.helical_length += (hi - lo) * length;
    }
  }
  return report;
}

}  // namespace drillsim::buckling
