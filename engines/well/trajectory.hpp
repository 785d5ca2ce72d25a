// A well trajectory: survey stations joined by minimum-curvature arcs (each interval is the circular arc
// tangent to both station directions), with positions and directions at any measured depth.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "direction.hpp"

namespace drillsim::well {

/// One station. The azimuth of a vertical station is undefined; the builders store the azimuth the well
/// leaves it in, so a written survey reads back to the same path.
struct Station {
  double measured_depth = 0.0;  // m
  double inclination = 0.0;     // rad, from the downward vertical, in [0, pi]
  double azimuth = 0.0;         // rad, clockwise from north, in [0, 2 pi)
};

/// Direction and position at one measured depth.
struct PathPoint {
  double measured_depth = 0.0;  // m
  Vector3 tangent{0.0, 0.0, 1.0};
  double north = 0.0, east = 0.0, true_vertical_depth = 0.0;  // m
};

class Trajectory {
 public:
  /// Stations from the surface down: the first at measured depth 0, depths strictly increasing,
  /// inclinations in [0, pi], everything finite. Throws std::invalid_argument naming `source` and the
  /// offending station otherwise (the survey reader checks rows itself first, with file and line).
  Trajectory(std::vector<Station> stations, std::string source);

  [[nodiscard]] const std::vector<Station>& stations() const noexcept { return stations_; }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  [[nodiscard]] double total_depth() const noexcept { return stations_.back().measured_depth; }
  [[nodiscard]] std::size_t segment_count() const noexcept { return stations_.size() - 1; }
  /// Dogleg of segment k (between stations k and k + 1), rad.
  [[nodiscard]] double segment_dogleg(std::size_t k) const noexcept { return dogleg_[k]; }

  /// The point at measured depth md in [0, total_depth()] (clamped), on segment `segment`'s arc.
  [[nodiscard]] PathPoint at(double md, std::size_t segment) const noexcept;
  /// Same, finding the segment (the upper one at a station).
  [[nodiscard]] PathPoint at(double md) const noexcept;
  /// Segment holding md: k with md_k <= md <= md_{k+1}.
  [[nodiscard]] std::size_t segment_of(double md) const noexcept;

 private:
  std::vector<Station> stations_;
  std::string source_;
  std::vector<Vector3> tangent_;
  std::vector<Vector3> position_;  // north, east, tvd of each station
  std::vector<double> dogleg_;
};

}  // namespace drillsim::well
