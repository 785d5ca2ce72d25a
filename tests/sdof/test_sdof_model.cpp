// [sdof] The single-DOF torsional model: Table 4.2 from geometry (eqs 4.2-4.6), the text's damping and
// dimensionless groups (section 4.6, shared notes), the weight on bit of eq 4.9, and its bad-parameter errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <string>

#include "plugins/elements/sdof_torsional/drillstring_geometry.hpp"
#include "sdof_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;
using Catch::Matchers::Contains;
using drillsim::test::make_plugin;

double derived(const drillsim::ElementModel& model, const std::string& name) {
  for (const auto& [key, value] : model.derived_quantities())
    if (key == name) return value;
  FAIL("model does not report " << name);
  return 0.0;
}

}  // namespace

TEST_CASE("Table 4.2: K and J of the seven pipe/collar groups from geometry, to the printed digits", "[sdof]") {
  struct Group {
    double pipe_od, pipe_id, collar_od, collar_id, stiffness, inertia;
  };
  const Group groups[] = {
      {0.1010, 0.0848, 0.1207, 0.0508, 456.08, 44.75},  {0.1143, 0.1005, 0.1524, 0.0572, 603.98, 71.87},
      {0.1270, 0.1120, 0.1651, 0.0572, 903.42, 104.58}, {0.1270, 0.1016, 0.1651, 0.0572, 1342.71, 137.86},
      {0.1270, 0.095, 0.1651, 0.0572, 1558.10, 154.31}, {0.1397, 0.095, 0.1842, 0.0714, 2606.43, 253.38},
      {0.1397, 0.095, 0.2286, 0.0762, 2637.55, 333.34}};
  int index = 0;
  for (const Group& g : groups) {
    ++index;
    auto model = make_plugin<drillsim::ElementModel>("sdof_torsional", {{"pipe_outer_diameter", g.pipe_od},
                                                                        {"pipe_inner_diameter", g.pipe_id},
                                                                        {"collar_outer_diameter", g.collar_od},
                                                                        {"collar_inner_diameter", g.collar_id}});
    INFO("group " << index);
    // Printed to 0.01: the value must round to it (|error| <= 0.005). Group 5's J = 154.30496 is printed
    // 154.31, a double rounding (154.305 -> 154.31) in the seed: allowed 0.0051 there (docs/stick-slip.md).
    const double inertia_tolerance = index == 5 ? 0.0051 : 0.005;
    CHECK(std::abs(derived(*model, "K_N_m_per_rad") - g.stiffness) <= 0.005);
    CHECK(std::abs(derived(*model, "J_kg_m2") - g.inertia) <= inertia_tolerance);
  }
}

TEST_CASE("base case: C = 148.69, c = 0.345, f1 = 2.7367, f2 = 2.2695, f0 = 0.2949, omega_1 = 1.2", "[sdof]") {
  const Components base = base_case();
  const auto& s = *base.system;
  CHECK(derived(*base.model, "C_N_m_s_per_rad") == Approx(148.69).margin(0.005));  // alpha = beta = 0.1
  CHECK(s.c == Approx(0.345).margin(0.0005));
  CHECK(s.f1 == Approx(2.7367).margin(0.00005));
  // The text prints f2 = 2.2695; (1e4 + 2e5 x 0.22 x 0.21) / (2 pi 1349.2) = 2.269598 (truncated, not rounded).
  CHECK(s.f2 == Approx(2.2696).margin(0.00005));
  CHECK(std::abs(s.f2 - 2.2695) < 0.0001);
  CHECK(s.f0 == Approx(0.2949).margin(0.00005));
  CHECK(s.stick_speed == Approx(0.4).epsilon(1e-12));
  CHECK(s.omega_1 == Approx(1.2).epsilon(1e-12));
  CHECK(s.c / 2.0 == Approx(0.1725).margin(0.0001));  // xi, eq 4.36
  CHECK(s.tolerance == Approx(0.003).epsilon(1e-12));
  CHECK(s.leave_position(s.f_s) == Approx(s.f1 - s.c * 0.4).epsilon(1e-14));  // eq 4.23
  // omega~ = 0.4 is (RPM / 60) / omega_n: 75.13 RPM (shared notes).
  CHECK(derived(*base.model, "omega_tilde") == Approx(0.4).epsilon(1e-12));
  CHECK(rpm_for(0.4, text_omega_n()) == Approx(75.128).margin(0.001));
}

TEST_CASE("weight on bit from hook load, buoyancy and section weights (eq 4.9)", "[sdof]") {
  auto model = make_plugin<drillsim::ElementModel>("sdof_torsional");
  const double g = 9.80665, pi = 3.141592653589793;
  const double pipe = 7850 * g * pi / 4 * (0.127 * 0.127 - 0.1016 * 0.1016) * 850;
  const double collar = 7850 * g * pi / 4 * (0.1651 * 0.1651 - 0.0572 * 0.0572) * 66;
  CHECK(derived(*model, "weight_on_bit_N") == Approx(std::abs(129e3 - 0.83 * (pipe + collar))).epsilon(1e-12));
  // About the text's 2e5 N (198.1 kN).
  CHECK(derived(*model, "weight_on_bit_N") == Approx(198.1e3).margin(100.0));
  // Geometry of Table 4.1: J = 137.86, K = 1342.71 (Table 4.2, group 4; shared notes).
  CHECK(derived(*model, "J_kg_m2") == Approx(137.86).margin(0.005));
  CHECK(derived(*model, "K_N_m_per_rad") == Approx(1342.71).margin(0.005));
  auto given = make_plugin<drillsim::ElementModel>("sdof_torsional", {{"weight_on_bit", 1.0e5}});
  CHECK(derived(*given, "weight_on_bit_N") == 1.0e5);
}

TEST_CASE("sdof_torsional bad parameters name their keys", "[sdof]") {
  CHECK_THROWS_WITH(make_plugin<drillsim::ElementModel>("sdof_torsional", {{"inertia", 100.0}}),
                    Contains("'inertia'") && Contains("'stiffness'"));
  CHECK_THROWS_WITH(make_plugin<drillsim::ElementModel>("sdof_torsional", {{"pipe_inner_diameter", 0.2}}),
                    Contains("'pipe_inner_diameter' = 0.2") && Contains("'pipe_outer_diameter'"));
  CHECK_THROWS_WITH(make_plugin<drillsim::ElementModel>("sdof_torsional", {{"top_speed_rpm", 0.0}}),
                    Contains("'top_speed_rpm' = 0"));
  CHECK_THROWS_WITH(make_plugin<drillsim::ElementModel>("sdof_torsional", {{"buoyancy_factor", 1.2}}),
                    Contains("'buoyancy_factor' = 1.2"));
}
