// Planned well paths from sections: vertical, hold, build, drop and turn (seed 6.5.1 builds its S-well this
// way: vertical, build 3 deg/30 m to 45 deg, hold, drop 3 deg/30 m to vertical, vertical).
//
// Each section ends in one station and is one minimum-curvature arc, so the stations describe the planned
// path exactly:
//   vertical: `length`; the hole must be vertical at its top.
//   hold:     `length` at the current inclination and azimuth.
//   build:    inclination rises to `to_inclination` at constant azimuth (from vertical, towards `azimuth`).
//   drop:     inclination falls to `to_inclination` at constant azimuth.
//   turn:     a circular arc (constant dogleg severity, fixed plane) from the current direction to
//             (`to_inclination`, default the current one, and `to_azimuth`), the short way round, across
//             north if that is shorter (359 -> 1 deg turns 2 deg of azimuth).
// Curved sections take the dogleg severity as `rate` (deg per 30 m) or as `radius` (m), one of them.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "trajectory.hpp"

namespace drillsim::well {

enum class SectionType { vertical, hold, build, drop, turn };

/// One planned section, in the units of the config (degrees, deg/30 m). NaN = not given.
struct SectionSpec {
  std::string label;  // for messages, e.g. "solver.well[2]"
  SectionType type = SectionType::hold;
  double length = std::numeric_limits<double>::quiet_NaN();          // m
  double rate = std::numeric_limits<double>::quiet_NaN();            // deg / 30 m
  double radius = std::numeric_limits<double>::quiet_NaN();          // m
  double to_inclination = std::numeric_limits<double>::quiet_NaN();  // deg
  double to_azimuth = std::numeric_limits<double>::quiet_NaN();      // deg
  double azimuth = std::numeric_limits<double>::quiet_NaN();         // deg, build direction from vertical
};

SectionType section_type_from(const std::string& name);  // "vertical", "hold", "build", "drop", "turn"
const char* to_string(SectionType type) noexcept;

/// Stations at the surface and at the end of every section. Throws std::invalid_argument naming
/// "<label>.<key>", the rule and the value found.
std::vector<Station> build_sections(const std::vector<SectionSpec>& sections);

/// The seed's S-shaped well (6.5.1) with its dimensions as parameters: vertical `top_vertical_length`,
/// build at `build_rate` to `hold_inclination`, hold `hold_length`, drop at `drop_rate` to vertical, vertical
/// `bottom_vertical_length`, all in the plane of `azimuth`. Lengths m, angles deg, rates deg/30 m.
std::vector<SectionSpec> s_well_sections(double top_vertical_length, double build_rate, double hold_inclination,
                                         double hold_length, double drop_rate, double bottom_vertical_length,
                                         double azimuth);

}  // namespace drillsim::well
