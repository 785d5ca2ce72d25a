// The unit table (host/sdk/include/drillsim/units.hpp): every conversion both ways, against the exact
// definitions of the units.
#include <catch2/catch.hpp>
#include <drillsim/units.hpp>
#include <stdexcept>

using namespace drillsim;

TEST_CASE("units: exact definitions, both ways, every unit in the table", "[post][units]") {
  // 1 ft = 0.3048 m, 1 in = 0.0254 m, 1 lbf = 0.45359237 kg x 9.80665 m/s^2 (exact by definition).
  const double lbf = 0.45359237 * 9.80665;
  CHECK(units::to_si(1.0, "ft", "m") == 0.3048);
  CHECK(units::to_si(1.0, "in", "m") == 0.0254);
  CHECK(units::to_si(1.0, "lbf", "N") == Approx(4.4482216152605).epsilon(1e-15));
  CHECK(units::to_si(1.0, "klbf", "N") == Approx(1e3 * lbf).epsilon(1e-15));
  CHECK(units::to_si(1.0, "ft lbf", "N m") == Approx(1.3558179483314004).epsilon(1e-15));
  CHECK(units::to_si(1.0, "kft-lbf", "N m") == Approx(1355.8179483314004).epsilon(1e-15));
  CHECK(units::to_si(1.0, "klbf", "kN") == Approx(lbf).epsilon(1e-15));
  // 1 ppg = 1 lb per US gallon (231 in^3) = 119.826427... kg/m^3; water 8.345 ppg ~ 1000 kg/m^3.
  CHECK(units::to_si(1.0, "ppg", "kg/m^3") == Approx(119.82642731689663).epsilon(1e-14));
  CHECK(units::to_si(1.0, "psi", "Pa") == Approx(6894.757293168361).epsilon(1e-14));
  // 1 deg/100 ft = 30 / 30.48 deg/30 m.
  CHECK(units::to_si(1.0, "deg/100 ft", "deg/30m") == Approx(30.0 / 30.48).epsilon(1e-15));
  // 1 rpm = 2 pi / 60 rad/s; 1 ft/min = 0.3048 / 60 m/s; 1 rad = 180 / pi deg.
  CHECK(units::to_si(1.0, "rpm", "rad/s") == Approx(0.10471975511965977).epsilon(1e-15));
  CHECK(units::to_si(60.0, "rev/min", "rad/s") == Approx(6.283185307179586).epsilon(1e-15));
  CHECK(units::to_si(1.0, "ft/min", "m/s") == Approx(0.00508).epsilon(1e-15));
  CHECK(units::to_si(1.0, "rad", "deg") == Approx(57.29577951308232).epsilon(1e-15));
  CHECK(units::to_si(207.0, "GPa", "Pa") == 207e9);
  // A target that is itself a unit of the table (a schema in rev/min) takes any unit of its quantity.
  CHECK(units::to_si(6.283185307179586, "rad/s", "rev/min") == Approx(60.0).epsilon(1e-15));
  CHECK(units::from_si(60.0, "rpm", "rev/min") == Approx(60.0).epsilon(1e-15));
  for (const units::Unit& u : units::table()) {
    INFO(u.name << " of " << u.si);
    const double x = 1234.5678;
    CHECK(units::from_si(units::to_si(x, u.name, u.si), u.name, u.si) == Approx(x).epsilon(1e-15));
    CHECK(units::to_si(units::from_si(x, u.name, u.si), u.name, u.si) == Approx(x).epsilon(1e-15));
  }
}

TEST_CASE("units: display units of the field system, headers, wrong quantities", "[post][units]") {
  CHECK(units::display_unit("m", "field") == "ft");
  CHECK(units::display_unit("kN", "field") == "klbf");
  CHECK(units::display_unit("kN m", "field") == "kft lbf");
  CHECK(units::display_unit("N m", "field") == "ft lbf");
  CHECK(units::display_unit("kg/m^3", "field") == "ppg");
  CHECK(units::display_unit("deg/30m", "field") == "deg/100ft");
  CHECK(units::display_unit("1", "field") == "1");
  CHECK(units::display_unit("m", "si") == "m");
  // Every field display unit converts back to its SI unit.
  for (const char* si : {"m", "N", "N m", "kN", "kN m", "kg/m^3", "Pa", "N/m", "deg/30m"})
    CHECK(units::to_si(1.0, units::display_unit(si, "field"), si) > 0.0);
  CHECK_THROWS_AS(units::display_unit("m", "imperial"), std::invalid_argument);
  CHECK(units::parse_header("md [ft]").name == "md");
  CHECK(units::parse_header("md [ft]").unit == "ft");
  CHECK(units::parse_header(" hook load (klbf) ").unit == "klbf");
  CHECK(units::parse_header("operation").unit.empty());
  CHECK_THROWS_WITH(units::to_si(1.0, "klbf", "m"), Catch::Contains("'klbf' is a unit of N, not of m"));
  CHECK_THROWS_WITH(units::to_si(1.0, "furlong", "m"), Catch::Contains("unknown unit 'furlong'"));
  CHECK(units::find("ft.lbf") == units::find("ft lbf"));
  CHECK(units::find("nothing") == nullptr);
  CHECK(units::display_unit("rad/s", "field") == "rpm");
  CHECK(units::display_unit("m/s", "field") == "ft/min");
  units::Quantity q;
  REQUIRE(units::parse_quantity(" 3000 ft ", q));
  CHECK(q.value == 3000.0);
  CHECK(q.unit == "ft");
  REQUIRE(units::parse_quantity("1.5e3kft lbf", q));
  CHECK(q.value == 1500.0);
  CHECK(q.unit == "kft lbf");
  CHECK_FALSE(units::parse_quantity("3000", q));     // no unit
  CHECK_FALSE(units::parse_quantity("ft 3000", q));  // no leading number
  CHECK_FALSE(units::parse_quantity("inf ft", q));
  CHECK_FALSE(units::parse_quantity("", q));
}
