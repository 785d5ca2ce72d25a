// Drillstring sections, buoyancy, bit depth and the element split (issue 3, item 2).
#include <catch2/catch.hpp>
#include <cmath>

#include "drag/drag_test_support.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::drag;
using Catch::Matchers::Contains;

const double pi = well::pi;

TEST_CASE("unit weights and buoyancy of the seed's string", "[drag]") {
  const well::Drillstring s(seed_string_specs(), seed_fluids(), 1700.0, unset);
  CHECK(s.buoyancy_factor() == Approx(1.0 - 1300.0 / 7850.0).epsilon(1e-15));
  REQUIRE(s.sections().size() == 2);
  const double steel = 7850.0 * 9.80665;
  CHECK(s.sections()[0].unit_weight == Approx(steel * pi / 4 * (0.2286 * 0.2286 - 0.0762 * 0.0762)).epsilon(1e-14));
  CHECK(s.sections()[1].unit_weight == Approx(steel * pi / 4 * (0.127 * 0.127 - 0.095 * 0.095)).epsilon(1e-14));
  CHECK(s.sections()[1].buoyed_unit_weight == Approx(s.sections()[1].unit_weight * s.buoyancy_factor()).epsilon(1e-15));
  CHECK(s.sections()[1].length == 1500.0);  // the drill pipe fills up to the surface (seed 6.5.1: 1500 m)
  CHECK(s.sections()[0].bottom_md == 1700.0);
  CHECK(s.sections()[0].top_md == 1500.0);
  CHECK(s.bit_depth() == 1700.0);
  CHECK(s.sections()[0].second_moment_of_area() ==
        Approx(pi / 64 * (std::pow(0.2286, 4) - std::pow(0.0762, 4))).epsilon(1e-14));
}

TEST_CASE("a unit weight without ID gives the tube's wall; with ID it sets the weight", "[drag]") {
  const double steel = 7850.0 * 9.80665;
  const double w = steel * pi / 4 * (0.127 * 0.127 - 0.095 * 0.095);
  const well::Drillstring a({{"s0", "dp", 0.127, unset, w, 1000.0}}, seed_fluids(), 1700.0, unset);
  CHECK(a.sections()[0].inner_diameter == Approx(0.095).epsilon(1e-13));
  const well::Drillstring b({{"s0", "dp", 0.127, 0.095, 1.2 * w, 1000.0}}, seed_fluids(), 1700.0, unset);
  CHECK(b.sections()[0].unit_weight == 1.2 * w);  // tool joints included in the given unit weight
}

TEST_CASE("a string shorter than the well hangs off bottom; bit_depth sets where", "[drag]") {
  const well::Drillstring fixed({{"s0", "dc", 0.2, 0.07, unset, 100.0}, {"s1", "dp", 0.127, 0.095, unset, 900.0}},
                                seed_fluids(), 1700.0, unset);
  CHECK(fixed.bit_depth() == 1000.0);
  const well::Drillstring filled(seed_string_specs(), seed_fluids(), 1700.0, 1200.0);
  CHECK(filled.bit_depth() == 1200.0);
  CHECK(filled.sections()[1].length == 1000.0);
  // The elements stop at the bit.
  const Case c(s_well_stations(), seed_string_specs(), 30.0, false, seed_fluids(), 1200.0);
  CHECK(c.elements.md_lower[0] == 1200.0);
  CHECK(c.elements.md_upper.back() == 0.0);
}

TEST_CASE("bad string input names the key and the value", "[drag]") {
  auto make = [](std::vector<well::StringSectionSpec> s, double well = 1700.0, double bit = unset,
                 well::Fluids f = seed_fluids()) { return well::Drillstring(s, f, well, bit); };
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dc", 0.0, 0.07, unset, 100.0}}),
                    Contains("solver.string[0].outer_diameter = 0") && Contains("0 < outer_diameter"));
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dc", -0.2, 0.07, unset, 100.0}}),
                    Contains("solver.string[0].outer_diameter = -0.2"));
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dc", 0.2, 0.2, unset, 100.0}}),
                    Contains("solver.string[0].inner_diameter = 0.2") && Contains("inner_diameter < outer_diameter"));
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dc", 0.2, 0.25, unset, 100.0}}),
                    Contains("solver.string[0].inner_diameter = 0.25"));
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dc", 0.2, 0.07, unset, 0.0}}),
                    Contains("solver.string[0].length = 0") && Contains("0 < length"));
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dc", 0.2, 0.07, unset, -10.0}}),
                    Contains("solver.string[0].length = -10"));
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dc", 0.2, unset, unset, 10.0}}),
                    Contains("solver.string[0]: give inner_diameter (m) or unit_weight"));
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dc", 0.2, unset, 1e6, 10.0}}),
                    Contains("solver.string[0].unit_weight = 1000000") && Contains("solid steel bar"));
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dc", 0.2, unset, -5.0, 10.0}}),
                    Contains("solver.string[0].unit_weight = -5"));
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dp", 0.127, 0.095, unset, unset},
                          {"solver.string[1]", "dp", 0.127, 0.095, unset, 5.0}}),
                    Contains("solver.string[0].length: required"));
  // Longer than the well: by lengths, and by a bit depth below TD.
  CHECK_THROWS_WITH(make({{"solver.string[0]", "dc", 0.2, 0.07, unset, 1000.0},
                          {"solver.string[1]", "dp", 0.127, 0.095, unset, 800.0}}),
                    Contains("string (total length) = 1800") && Contains("longer than the well") && Contains("1700"));
  CHECK_THROWS_WITH(make(seed_string_specs(), 1700.0, 1800.0),
                    Contains("bit_depth = 1800") && Contains("longer than the well"));
  CHECK_THROWS_WITH(make(seed_string_specs(), 1700.0, 150.0),
                    Contains("solver.string[1].length (omitted)") && Contains("leaves -50 m"));
  CHECK_THROWS_WITH(make(seed_string_specs(), 1700.0, unset, well::Fluids{7850.0, 8000.0, 9.81}),
                    Contains("mud_density = 8000") && Contains("mud_density < steel_density"));
}

TEST_CASE("the seed's discretisation: 33 elements, 30 m in the curves, one per straight section", "[drag]") {
  const Case c = seed_s_well();
  REQUIRE(c.elements.count == 33);  // seed 6.5.2
  int curved = 0;
  for (std::size_t e = 0; e < c.elements.count; ++e) {
    if (c.elements.kind[e] == well::ElementKind::curved) {
      ++curved;
      CHECK(c.elements.length[e] == Approx(30.0).epsilon(1e-13));
      CHECK(c.elements.dogleg[e] == Approx(3.0 * deg).epsilon(1e-12));
    }
  }
  CHECK(curved == 30);
  // Element 0 is section E (the drill collar, vertical), the last one section A (vertical).
  CHECK(c.elements.kind.front() == well::ElementKind::vertical);
  CHECK(c.elements.length.front() == 200.0);
  CHECK(c.elements.string_section.front() == 0);
  CHECK(c.elements.kind.back() == well::ElementKind::vertical);
  CHECK(c.elements.kind[16] == well::ElementKind::hold);  // section C
  CHECK(c.elements.length[16] == 300.0);
  // Straight sections split with split_straight: 1700 / 30 -> ceil per interval.
  const Case split = seed_s_well(30.0, true);
  CHECK(split.elements.count == 30 + 10 + 10 + 7);
}

TEST_CASE("elements split at string-section boundaries, also inside a curve", "[drag]") {
  // 250 m of collar: its top at 1450 m lies 50 m above the end of the drop (1500 m).
  const Case c(s_well_stations(),
               {{"s0", "dc", 0.2286, 0.0762, unset, 250.0}, {"s1", "dp", 0.127, 0.095, unset, unset}}, 30.0, false);
  bool node_at_boundary = false;
  for (std::size_t e = 0; e < c.elements.count; ++e) {
    if (c.elements.md_upper[e] == 1450.0) node_at_boundary = true;
    // Every element lies in one section.
    const auto& s = c.string->sections()[c.elements.string_section[e]];
    CHECK(c.elements.md_upper[e] >= s.top_md - 1e-9);
    CHECK(c.elements.md_lower[e] <= s.bottom_md + 1e-9);
    if (c.elements.kind[e] == well::ElementKind::curved) CHECK(c.elements.length[e] <= 30.0 + 1e-9);
  }
  CHECK(node_at_boundary);
}

TEST_CASE("a vertical element end takes the azimuth of its other end", "[drag]") {
  // Kick-off from vertical towards 120 deg, read from a survey whose vertical station says azimuth 0.
  const std::vector<well::Station> st{{0, 0, 0}, {300, 0, 0}, {600, 15 * deg, 120 * deg}};
  const Case c(st, {{"s0", "dp", 0.127, 0.095, unset, unset}}, 30.0, false);
  for (std::size_t e = 0; e < c.elements.count; ++e)
    if (c.elements.kind[e] == well::ElementKind::curved) {
      CHECK(c.elements.azimuth_lower[e] == Approx(120 * deg).epsilon(1e-12));
      CHECK(c.elements.azimuth_upper[e] == Approx(120 * deg).epsilon(1e-12));
    }
}

}  // namespace
