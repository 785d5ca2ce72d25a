// Splits the string in the well into soft-string elements, listed from the bit up (element 0 at the bit).
//
// Element ends are placed at every survey station and every string-section boundary, so each element lies on
// one minimum-curvature arc and in one string section. Curved intervals are cut into equal elements no longer
// than `element_length`; straight intervals are one element each unless `split_straight` (the seed, 6.5.2:
// 30 m elements in the curves, one element per straight section; in a straight element the soft-string
// balance is exact, so this only matters for random inputs drawn per element and for plot resolution).
#pragma once

#include <cstddef>
#include <vector>

#include "drillstring.hpp"
#include "trajectory.hpp"

namespace drillsim::well {

enum class ElementKind { vertical = 0, hold = 1, curved = 2 };

/// Structure of arrays, one entry per element, element 0 at the bit.
struct Elements {
  std::size_t count = 0;
  std::vector<double> length;                                // m
  std::vector<double> md_lower, md_upper;                    // m (lower = bit side, deeper)
  std::vector<double> tvd_lower, tvd_upper;                  // m
  std::vector<double> inclination_lower, inclination_upper;  // rad
  std::vector<double> azimuth_lower, azimuth_upper;          // rad; at a vertical end, the other end's azimuth
  std::vector<double> dogleg;                                // rad
  std::vector<ElementKind> kind;
  std::vector<std::size_t> string_section;             // index into Drillstring::sections()
  std::vector<double> buoyed_unit_weight;              // N/m
  std::vector<double> outer_diameter, inner_diameter;  // m
};

/// Throws std::invalid_argument naming `element_length` if it is not positive and finite.
/// `extra_breaks` are further measured depths that must be element ends (e.g. a casing shoe, where the
/// friction changes); those outside (0, bit depth) are ignored.
Elements discretise(const Trajectory& trajectory, const Drillstring& string, double element_length, bool split_straight,
                    const std::vector<double>& extra_breaks = {});

/// Curved: a dogleg over the element; hold: straight and inclined; vertical: straight at inclination 0.
ElementKind classify(double inclination_lower, double inclination_upper, double dogleg) noexcept;
const char* to_string(ElementKind kind) noexcept;

}  // namespace drillsim::well
