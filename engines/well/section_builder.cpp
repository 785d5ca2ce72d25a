#include "section_builder.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace drillsim::well {
namespace {

[[noreturn]] void fail(const SectionSpec& s, const std::string& key, const std::string& rule, double value) {
  std::ostringstream out;
  out.precision(12);
  out << s.label << "." << key << " = " << value << ": " << rule;
  throw std::invalid_argument(out.str());
}

[[noreturn]] void fail(const SectionSpec& s, const std::string& message) {
  throw std::invalid_argument(s.label + " (" + to_string(s.type) + "): " + message);
}

bool given(double v) { return !std::isnan(v); }

/// Dogleg severity in rad/m from exactly one of `rate` (deg/30 m) or `radius` (m).
double curvature_of(const SectionSpec& s) {
  if (given(s.rate) == given(s.radius)) fail(s, "give exactly one of 'rate' (deg/30 m) or 'radius' (m)");
  if (given(s.rate)) {
    if (!(s.rate > 0.0) || !std::isfinite(s.rate)) fail(s, "rate", "the rule is 0 < rate (deg/30 m)", s.rate);
    return s.rate * degree / 30.0;
  }
  if (!(s.radius > 0.0) || !std::isfinite(s.radius)) fail(s, "radius", "the rule is 0 < radius (m)", s.radius);
  return 1.0 / s.radius;
}

/// Arc length for an inclination change of `change_deg`; in degrees and deg/30 m when a rate is given so that
/// round numbers stay exact (45 deg at 3 deg/30 m is exactly 450 m).
double arc_length(const SectionSpec& s, double change_deg) {
  if (given(s.rate)) return change_deg / s.rate * 30.0;
  return change_deg * degree * s.radius;
}

void forbid(const SectionSpec& s, double value, const char* key) {
  if (given(value))
    fail(s, key, std::string("'") + key + "' does not apply to a " + to_string(s.type) + " section", value);
}

}  // namespace

SectionType section_type_from(const std::string& name) {
  if (name == "vertical") return SectionType::vertical;
  if (name == "hold") return SectionType::hold;
  if (name == "build") return SectionType::build;
  if (name == "drop") return SectionType::drop;
  if (name == "turn") return SectionType::turn;
  throw std::invalid_argument("section type '" + name + "' is not one of: vertical, hold, build, drop, turn");
}

const char* to_string(SectionType type) noexcept {
  switch (type) {
    case SectionType::vertical: return "vertical";
    case SectionType::hold: return "hold";
    case SectionType::build: return "build";
    case SectionType::drop: return "drop";
    case SectionType::turn: return "turn";
  }
  return "unknown";
}

std::vector<Station> build_sections(const std::vector<SectionSpec>& sections) {
  if (sections.empty()) throw std::invalid_argument("well: no sections given");
  // Current direction kept in degrees as well, so that builds and drops to round angles stay exact.
  double md = 0.0, inclination_deg = 0.0, azimuth_deg = 0.0;
  std::vector<Station> stations{{0.0, 0.0, 0.0}};
  auto push = [&] { stations.push_back({md, inclination_deg * degree, azimuth_deg * degree}); };
  for (const SectionSpec& s : sections) {
    const bool vertical_now = inclination_deg == 0.0;
    switch (s.type) {
      case SectionType::vertical:
      case SectionType::hold: {
        forbid(s, s.rate, "rate");
        forbid(s, s.radius, "radius");
        forbid(s, s.to_inclination, "to_inclination");
        forbid(s, s.to_azimuth, "to_azimuth");
        forbid(s, s.azimuth, "azimuth");
        if (!(s.length > 0.0) || !std::isfinite(s.length)) fail(s, "length", "the rule is 0 < length (m)", s.length);
        if (s.type == SectionType::vertical && !vertical_now) {
          std::ostringstream out;
          out << "the hole is at inclination " << inclination_deg
              << " deg at the top of this section, a vertical section needs 0 (drop to vertical first)";
          fail(s, out.str());
        }
        md += s.length;
        push();
        break;
      }
      case SectionType::build:
      case SectionType::drop: {
        forbid(s, s.length, "length");
        forbid(s, s.to_azimuth, "to_azimuth");
        curvature_of(s);
        if (!given(s.to_inclination)) fail(s, "'to_inclination' (deg) is required");
        if (!(s.to_inclination >= 0.0 && s.to_inclination <= 180.0))
          fail(s, "to_inclination", "the rule is 0 <= to_inclination <= 180 (deg)", s.to_inclination);
        const bool build = s.type == SectionType::build;
        if (build ? !(s.to_inclination > inclination_deg) : !(s.to_inclination < inclination_deg)) {
          std::ostringstream out;
          out << "the rule is to_inclination " << (build ? ">" : "<") << " the inclination at the top of the section ("
              << inclination_deg << " deg)";
          fail(s, "to_inclination", out.str(), s.to_inclination);
        }
        if (given(s.azimuth)) {
          if (!std::isfinite(s.azimuth)) fail(s, "azimuth", "the rule is a finite angle (deg)", s.azimuth);
          if (!vertical_now)
            fail(s, "azimuth", "'azimuth' sets the direction of a build from vertical only; use a turn section",
                 s.azimuth);
          azimuth_deg = std::fmod(std::fmod(s.azimuth, 360.0) + 360.0, 360.0);
          stations.back().azimuth = azimuth_deg * degree;  // the direction the well leaves the vertical in
        }
        md += arc_length(s, std::fabs(s.to_inclination - inclination_deg));
        inclination_deg = s.to_inclination;
        push();
        break;
      }
      case SectionType::turn: {
        forbid(s, s.length, "length");
        forbid(s, s.azimuth, "azimuth");
        const double curvature = curvature_of(s);
        if (!given(s.to_azimuth)) fail(s, "'to_azimuth' (deg) is required");
        if (!std::isfinite(s.to_azimuth)) fail(s, "to_azimuth", "the rule is a finite angle (deg)", s.to_azimuth);
        const double target_inclination = given(s.to_inclination) ? s.to_inclination : inclination_deg;
        if (!(target_inclination >= 0.0 && target_inclination <= 180.0))
          fail(s, "to_inclination", "the rule is 0 <= to_inclination <= 180 (deg)", target_inclination);
        const double target_azimuth = std::fmod(std::fmod(s.to_azimuth, 360.0) + 360.0, 360.0);
        const double beta = dogleg(tangent(inclination_deg * degree, azimuth_deg * degree),
                                   tangent(target_inclination * degree, target_azimuth * degree));
        if (beta < 1e-12) fail(s, "the target direction equals the direction at the top of the section");
        if (beta > pi - 1e-6) fail(s, "the target direction is opposite to the current one (dogleg 180 deg)");
        md += beta / curvature;
        inclination_deg = target_inclination;
        azimuth_deg = target_azimuth;
        push();
        break;
      }
    }
  }
  return stations;
}

std::vector<SectionSpec> s_well_sections(double top_vertical_length, double build_rate, double hold_inclination,
                                         double hold_length, double drop_rate, double bottom_vertical_length,
                                         double azimuth) {
  // Straight parts of zero length are left out, so sweeps may run a length down to 0.
  std::vector<SectionSpec> s;
  s.reserve(5);  // references below stay valid
  auto add = [&](const char* label, SectionType type) -> SectionSpec& {
    s.emplace_back();
    s.back().label = label;
    s.back().type = type;
    return s.back();
  };
  if (top_vertical_length != 0.0) add("s_well (A, vertical)", SectionType::vertical).length = top_vertical_length;
  SectionSpec& build = add("s_well (B, build)", SectionType::build);
  build.rate = build_rate;
  build.to_inclination = hold_inclination;
  build.azimuth = azimuth;
  if (hold_length != 0.0) add("s_well (C, hold)", SectionType::hold).length = hold_length;
  SectionSpec& drop = add("s_well (D, drop)", SectionType::drop);
  drop.rate = drop_rate;
  drop.to_inclination = 0.0;
  if (bottom_vertical_length != 0.0) add("s_well (E, vertical)", SectionType::vertical).length = bottom_vertical_length;
  return s;
}

}  // namespace drillsim::well
