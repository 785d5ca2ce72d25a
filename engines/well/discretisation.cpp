#include "discretisation.hpp"

#include <algorithm>
#include <cmath>
#include <drillsim/plugin.hpp>
#include <sstream>
#include <stdexcept>

namespace drillsim::well {
namespace {
// Angles below this count as zero (1e-9 rad over a 30 m element is a 3e-8 m offset).
constexpr double angle_tolerance = 1e-9;
}  // namespace

ElementKind classify(double inclination_lower, double inclination_upper, double dogleg_angle) noexcept {
  if (dogleg_angle > angle_tolerance) return ElementKind::curved;
  if (std::max(inclination_lower, inclination_upper) > angle_tolerance) return ElementKind::hold;
  return ElementKind::vertical;
}

const char* to_string(ElementKind kind) noexcept {
  switch (kind) {
    case ElementKind::vertical: return "vertical";
    case ElementKind::hold: return "hold";
    case ElementKind::curved: return "curved";
  }
  return "unknown";
}

namespace {
// 1e6 elements of a 10 km well are 1 cm each: far below any soft-string model's validity, and 1e6 x samples
// doubles already fill the memory of a large Monte Carlo run.
constexpr double max_elements_per_interval = 1e6;
}  // namespace

Elements discretise(const Trajectory& trajectory, const Drillstring& string, double element_length, bool split_straight,
                    const std::vector<double>& extra_breaks) {
  if (!(element_length > 0.0) || !std::isfinite(element_length)) {
    std::ostringstream out;
    out << "element_length = " << element_length << ": the rule is 0 < element_length (m)";
    throw std::invalid_argument(out.str());
  }
  const double bit = string.bit_depth();
  // Break points from the surface down: stations above the bit and string-section boundaries.
  std::vector<double> breaks{0.0};
  for (const Station& s : trajectory.stations())
    if (s.measured_depth > 0.0 && s.measured_depth < bit) breaks.push_back(s.measured_depth);
  for (const StringSection& s : string.sections())
    if (s.top_md > 0.0 && s.top_md < bit) breaks.push_back(s.top_md);
  for (double md : extra_breaks)
    if (md > 0.0 && md < bit) breaks.push_back(md);
  breaks.push_back(bit);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end(),
                           [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, b); }),
               breaks.end());

  // Nodes from the surface down, each interval on one segment.
  struct Interval {
    double top, bottom;
    std::size_t segment;
  };
  std::vector<Interval> intervals;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double top = breaks[i], bottom = breaks[i + 1];
    const std::size_t segment = trajectory.segment_of(0.5 * (top + bottom));
    const PathPoint a = trajectory.at(top, segment), b = trajectory.at(bottom, segment);
    const bool curved = dogleg(a.tangent, b.tangent) > angle_tolerance;
    std::size_t n = 1;
    if (curved || split_straight) {
      // A count from a ratio of lengths: a typo such as 1e-300 m must not wrap into a few elements.
      const double pieces = std::max(1.0, std::ceil((bottom - top) / element_length - 1e-9));
      if (!(pieces <= max_elements_per_interval)) {
        std::ostringstream out;
        out << "element_length = " << element_length << " m cuts the interval " << top << "-" << bottom << " m into "
            << pieces << " elements (rule: at most " << max_elements_per_interval << " per interval; check the unit)";
        throw drillsim::ParameterError("element_length", out.str());
      }
      n = static_cast<std::size_t>(pieces);
    }
    for (std::size_t j = 0; j < n; ++j) {
      const double t = j == 0 ? top : top + (bottom - top) * static_cast<double>(j) / static_cast<double>(n);
      const double u = j + 1 == n ? bottom : top + (bottom - top) * static_cast<double>(j + 1) / static_cast<double>(n);
      intervals.push_back({t, u, segment});
    }
  }

  Elements e;
  e.count = intervals.size();
  auto resize = [&](auto&... v) { (v.resize(e.count), ...); };
  resize(e.length, e.md_lower, e.md_upper, e.tvd_lower, e.tvd_upper, e.inclination_lower, e.inclination_upper,
         e.azimuth_lower, e.azimuth_upper, e.dogleg, e.kind, e.string_section, e.buoyed_unit_weight, e.outer_diameter,
         e.inner_diameter);
  for (std::size_t k = 0; k < e.count; ++k) {
    const Interval& in = intervals[e.count - 1 - k];  // element 0 at the bit
    const PathPoint upper = trajectory.at(in.top, in.segment), lower = trajectory.at(in.bottom, in.segment);
    e.md_upper[k] = in.top;
    e.md_lower[k] = in.bottom;
    e.length[k] = in.bottom - in.top;
    e.tvd_upper[k] = upper.true_vertical_depth;
    e.tvd_lower[k] = lower.true_vertical_depth;
    e.inclination_upper[k] = inclination_of(upper.tangent);
    e.inclination_lower[k] = inclination_of(lower.tangent);
    // A vertical end has no azimuth; giving it the other end's keeps Johancsik's lateral term
    // (F dphi sin alpha) from seeing a spurious azimuth jump where the well leaves or reaches the vertical.
    const double station_azimuth = trajectory.stations()[in.segment + 1].azimuth;
    const double az_up = azimuth_of(upper.tangent, azimuth_of(lower.tangent, station_azimuth));
    e.azimuth_upper[k] = az_up;
    e.azimuth_lower[k] = azimuth_of(lower.tangent, az_up);
    e.dogleg[k] = dogleg(upper.tangent, lower.tangent);
    e.kind[k] = classify(e.inclination_lower[k], e.inclination_upper[k], e.dogleg[k]);
    const std::size_t section = string.section_at(0.5 * (in.top + in.bottom));
    const StringSection& s = string.sections()[section];
    e.string_section[k] = section;
    e.buoyed_unit_weight[k] = s.buoyed_unit_weight;
    e.outer_diameter[k] = s.outer_diameter;
    e.inner_diameter[k] = s.inner_diameter;
  }
  return e;
}

}  // namespace drillsim::well
