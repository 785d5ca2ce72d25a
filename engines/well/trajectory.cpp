#include "trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace drillsim::well {

Trajectory::Trajectory(std::vector<Station> stations, std::string source)
    : stations_(std::move(stations)), source_(std::move(source)) {
  auto fail = [&](std::size_t k, const std::string& why) {
    std::ostringstream out;
    out.precision(12);
    out << source_ << ": station " << k << " (measured depth " << stations_[k].measured_depth << " m): " << why;
    throw std::invalid_argument(out.str());
  };
  if (stations_.size() < 2) throw std::invalid_argument(source_ + ": a trajectory needs at least two stations");
  if (stations_[0].measured_depth != 0.0) fail(0, "the first station must be at measured depth 0");
  for (std::size_t k = 0; k < stations_.size(); ++k) {
    const Station& s = stations_[k];
    if (!std::isfinite(s.measured_depth) || !std::isfinite(s.inclination) || !std::isfinite(s.azimuth))
      fail(k, "values must be finite");
    if (s.inclination < 0.0 || s.inclination > pi) fail(k, "inclination outside [0, 180] deg");
    if (k > 0 && !(s.measured_depth > stations_[k - 1].measured_depth)) fail(k, "measured depth does not increase");
  }
  tangent_.reserve(stations_.size());
  for (const Station& s : stations_) tangent_.push_back(tangent(s.inclination, s.azimuth));
  position_.assign(stations_.size(), Vector3{0.0, 0.0, 0.0});
  dogleg_.assign(stations_.size() - 1, 0.0);
  for (std::size_t k = 0; k + 1 < stations_.size(); ++k) {
    dogleg_[k] = dogleg(tangent_[k], tangent_[k + 1]);
    if (dogleg_[k] > pi - 1e-6) fail(k + 1, "the direction reverses (dogleg of 180 deg) over one interval");
    const Vector3 d =
        arc_displacement(tangent_[k], tangent_[k + 1], stations_[k + 1].measured_depth - stations_[k].measured_depth);
    for (int i = 0; i < 3; ++i) position_[k + 1][i] = position_[k][i] + d[i];
  }
}

std::size_t Trajectory::segment_of(double md) const noexcept {
  // First station deeper than md, then step back: the segment above a station depth, the last one at TD.
  auto it = std::upper_bound(stations_.begin(), stations_.end(), md,
                             [](double value, const Station& s) { return value < s.measured_depth; });
  std::size_t k = static_cast<std::size_t>(it - stations_.begin());
  k = k == 0 ? 0 : k - 1;
  if (k > 0 && md == stations_[k].measured_depth) --k;
  return std::min(k, segment_count() - 1);
}

PathPoint Trajectory::at(double md, std::size_t k) const noexcept {
  const double top = stations_[k].measured_depth, bottom = stations_[k + 1].measured_depth;
  md = std::clamp(md, top, bottom);
  const double length = bottom - top;
  const double s = (md - top) / length;
  PathPoint p;
  p.measured_depth = md;
  p.tangent = s == 1.0 ? tangent_[k + 1] : arc_tangent(tangent_[k], tangent_[k + 1], dogleg_[k], s);
  // The part of the arc from station k to md is itself a minimum-curvature arc, so this is exact.
  const Vector3 d = arc_displacement(tangent_[k], p.tangent, md - top);
  p.north = position_[k][0] + d[0];
  p.east = position_[k][1] + d[1];
  p.true_vertical_depth = position_[k][2] + d[2];
  return p;
}

PathPoint Trajectory::at(double md) const noexcept { return at(md, segment_of(md)); }

}  // namespace drillsim::well
