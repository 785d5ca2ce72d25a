#include "drillstring.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace drillsim::well {
namespace {

constexpr double pi = 3.14159265358979323846;

[[noreturn]] void fail(const std::string& key, const std::string& rule, double value) {
  std::ostringstream out;
  out.precision(12);
  out << key << " = " << value << ": " << rule;
  throw std::invalid_argument(out.str());
}

bool given(double v) { return !std::isnan(v); }

}  // namespace

double StringSection::second_moment_of_area() const noexcept {
  const double od2 = outer_diameter * outer_diameter, id2 = inner_diameter * inner_diameter;
  return pi / 64.0 * (od2 * od2 - id2 * id2);
}

Drillstring::Drillstring(const std::vector<StringSectionSpec>& specs, const Fluids& fluids, double well_depth,
                         double bit_depth)
    : fluids_(fluids) {
  if (specs.empty()) throw std::invalid_argument("string: no sections given (list them from the bit up)");
  if (!(fluids.steel_density > 0.0))
    fail("steel_density", "the rule is 0 < steel_density (kg/m^3)", fluids.steel_density);
  if (!(fluids.mud_density >= 0.0 && fluids.mud_density < fluids.steel_density)) {
    std::ostringstream rule;
    rule << "the rule is 0 <= mud_density < steel_density (" << fluids.steel_density << " kg/m^3)";
    fail("mud_density", rule.str(), fluids.mud_density);
  }
  buoyancy_factor_ = 1.0 - fluids.mud_density / fluids.steel_density;         // seed 6.4.1, beta_i
  const double steel_weight_density = fluids.steel_density * fluids.gravity;  // N/m^3

  double given_length = 0.0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const StringSectionSpec& s = specs[i];
    StringSection out;
    out.label = s.label;
    out.component = s.component;
    if (!(s.outer_diameter > 0.0) || !std::isfinite(s.outer_diameter))
      fail(s.label + ".outer_diameter", "the rule is 0 < outer_diameter (m)", s.outer_diameter);
    out.outer_diameter = s.outer_diameter;
    const double full_area = pi / 4.0 * s.outer_diameter * s.outer_diameter;
    if (given(s.inner_diameter)) {
      if (!(s.inner_diameter >= 0.0 && s.inner_diameter < s.outer_diameter)) {
        std::ostringstream rule;
        rule << "the rule is 0 <= inner_diameter < outer_diameter (" << s.outer_diameter << " m)";
        fail(s.label + ".inner_diameter", rule.str(), s.inner_diameter);
      }
      out.inner_diameter = s.inner_diameter;
    }
    if (given(s.unit_weight)) {
      if (!(s.unit_weight > 0.0) || !std::isfinite(s.unit_weight))
        fail(s.label + ".unit_weight", "the rule is 0 < unit_weight (N/m, in air)", s.unit_weight);
      const double steel_area = s.unit_weight / steel_weight_density;
      if (!(steel_area < full_area)) {
        std::ostringstream rule;
        rule << "heavier than a solid steel bar of the outer diameter (" << full_area * steel_weight_density << " N/m)";
        fail(s.label + ".unit_weight", rule.str(), s.unit_weight);
      }
      out.unit_weight = s.unit_weight;
      // Stiffness needs a wall: derive the ID from the steel area when it is not given.
      if (!given(s.inner_diameter))
        out.inner_diameter = std::sqrt(s.outer_diameter * s.outer_diameter - 4.0 * steel_area / pi);
    } else if (given(s.inner_diameter)) {
      out.unit_weight =
          steel_weight_density * pi / 4.0 * (s.outer_diameter * s.outer_diameter - s.inner_diameter * s.inner_diameter);
    } else {
      throw std::invalid_argument(s.label + ": give inner_diameter (m) or unit_weight (N/m), or both");
    }
    out.buoyed_unit_weight = out.unit_weight * buoyancy_factor_;
    if (given(s.length)) {
      if (!(s.length > 0.0) || !std::isfinite(s.length))
        fail(s.label + ".length", "the rule is 0 < length (m)", s.length);
      out.length = s.length;
      given_length += s.length;
    } else if (i + 1 != specs.size()) {
      throw std::invalid_argument(s.label +
                                  ".length: required (only the top section may omit its length, to fill up "
                                  "to the surface)");
    }
    sections_.push_back(out);
  }

  const bool fill_to_surface = !given(specs.back().length);
  if (given(bit_depth) && !(bit_depth > 0.0 && std::isfinite(bit_depth)))
    fail("bit_depth", "the rule is 0 < bit_depth (m)", bit_depth);
  if (fill_to_surface) {
    bit_depth_ = given(bit_depth) ? bit_depth : well_depth;
    const double top_length = bit_depth_ - given_length;
    if (!(top_length > 0.0)) {
      std::ostringstream rule;
      rule << "the sections below the top one are " << given_length << " m long, which leaves " << top_length
           << " m for the top section to reach the surface from the bit at " << bit_depth_ << " m";
      fail(specs.back().label + ".length (omitted)", rule.str(), top_length);
    }
    sections_.back().length = top_length;
  } else {
    bit_depth_ = given_length;
    if (given(bit_depth) && std::fabs(bit_depth - given_length) > 1e-9 * given_length) {
      std::ostringstream rule;
      rule << "differs from the string length " << given_length
           << " m (omit the top section's length to let it fill up to the surface, or omit bit_depth)";
      fail("bit_depth", rule.str(), bit_depth);
    }
  }
  if (bit_depth_ > well_depth * (1.0 + 1e-12)) {
    std::ostringstream rule;
    rule << "the string is longer than the well: the bit would be at " << bit_depth_
         << " m, the well's measured depth is " << well_depth << " m";
    fail(fill_to_surface ? std::string("bit_depth") : std::string("string (total length)"), rule.str(), bit_depth_);
  }
  double md = bit_depth_;
  for (StringSection& s : sections_) {
    s.bottom_md = md;
    md -= s.length;
    s.top_md = md;
  }
  sections_.back().top_md = 0.0;  // exact, whatever the rounding of the sum
}

std::size_t Drillstring::section_at(double md) const noexcept {
  for (std::size_t i = 0; i + 1 < sections_.size(); ++i)
    if (md >= sections_[i].top_md) return i;
  return sections_.size() - 1;
}

}  // namespace drillsim::well
