// The drillstring: ordered sections from the bit up (drill collars, heavy-weight pipe, drill pipe), each a
// uniform tube, hanging from the surface with the bit at measured depth `bit_depth`.
//
// Weight: a section's unit weight in air is given directly (`unit_weight`, N/m, tool joints included) or
// follows from the tube, rho_steel g pi (OD^2 - ID^2) / 4. Buoyancy (same mud inside and outside):
// beta = 1 - rho_mud / rho_steel (seed 6.4.1, the buoyancy factor beta_i of eqs 6.1-6.2), applied to the
// steel's weight; the buoyed weight gives the effective tension, which decides buckling.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace drillsim::well {

/// One section as configured (NaN = not given).
struct StringSectionSpec {
  std::string label;                                                 // for messages, e.g. "solver.string[1]"
  std::string component;                                             // free text, e.g. "drill_collar"
  double outer_diameter = std::numeric_limits<double>::quiet_NaN();  // m
  double inner_diameter = std::numeric_limits<double>::quiet_NaN();  // m
  double unit_weight = std::numeric_limits<double>::quiet_NaN();     // N/m in air
  double length = std::numeric_limits<double>::quiet_NaN();          // m; only the top section may omit it
};

struct StringSection {
  std::string label, component;
  double outer_diameter = 0.0, inner_diameter = 0.0;            // m (ID derived from the weight when not given)
  double length = 0.0;                                          // m
  double unit_weight = 0.0;                                     // N/m in air
  double buoyed_unit_weight = 0.0;                              // N/m in mud
  double bottom_md = 0.0, top_md = 0.0;                         // m, measured depth of the section's ends
  [[nodiscard]] double second_moment_of_area() const noexcept;  // m^4, pi (OD^4 - ID^4) / 64
};

struct Fluids {
  double steel_density = 7850.0;  // kg/m^3
  double mud_density = 0.0;       // kg/m^3
  double gravity = 9.80665;       // m/s^2
};

class Drillstring {
 public:
  /// Resolves the sections against the well: if the top section omits its length it fills up to the surface
  /// from the bit at `bit_depth` (NaN: the well's total depth); otherwise the bit is at the sum of the
  /// lengths. Throws std::invalid_argument naming the key (e.g. "solver.string[2].inner_diameter") and the
  /// value found for: a non-positive OD or length, ID >= OD, neither ID nor unit weight, a weight heavier
  /// than a solid bar, mud denser than steel, and a string longer than the well.
  Drillstring(const std::vector<StringSectionSpec>& specs, const Fluids& fluids, double well_depth, double bit_depth);

  [[nodiscard]] const std::vector<StringSection>& sections() const noexcept { return sections_; }
  [[nodiscard]] double bit_depth() const noexcept { return bit_depth_; }
  [[nodiscard]] double buoyancy_factor() const noexcept { return buoyancy_factor_; }
  [[nodiscard]] const Fluids& fluids() const noexcept { return fluids_; }
  /// Index of the section at measured depth md (the lower one at a boundary).
  [[nodiscard]] std::size_t section_at(double md) const noexcept;

 private:
  std::vector<StringSection> sections_;  // from the bit up
  Fluids fluids_;
  double bit_depth_ = 0.0;
  double buoyancy_factor_ = 1.0;
};

}  // namespace drillsim::well
