// Buckling check: critical loads against the cited closed forms, their limits, and the buckled ranges.
#include <catch2/catch.hpp>
#include <cmath>

#include "drag/drag_test_support.hpp"
#include "engines/well/buckling.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::buckling;
using drillsim::test::drag::deg;

// Seed drill pipe in a 12 1/4 in hole.
BucklingElement pipe(double inclination, double curvature = 0.0) {
  BucklingElement e;
  e.md_lower = 1000.0;
  e.md_upper = 970.0;
  e.inclination = inclination;
  e.build_curvature = curvature;
  e.buoyed_unit_weight = 358.4;
  e.bending_stiffness = 207e9 * well::pi / 64 * (std::pow(0.127, 4) - std::pow(0.095, 4));
  e.radial_clearance = 0.5 * (0.31115 - 0.127);
  return e;
}

TEST_CASE("vertical hole: Lubinski and Wu-Juvkam-Wold", "[drag]") {
  const BucklingElement e = pipe(0.0);
  const double scale = std::cbrt(e.bending_stiffness * e.buoyed_unit_weight * e.buoyed_unit_weight);
  const CriticalLoads c = critical_loads(e);
  CHECK(c.sinusoidal == Approx(2.55 * scale).epsilon(1e-14));
  CHECK(c.helical == Approx(5.55 * scale).epsilon(1e-14));
}

TEST_CASE("inclined hole: Dawson-Paslay and Chen-Lin-Cheatham", "[drag]") {
  for (double a : {30.0, 60.0, 90.0}) {
    const BucklingElement e = pipe(a * deg);
    const double dp =
        2.0 * std::sqrt(e.bending_stiffness * e.buoyed_unit_weight * std::sin(a * deg) / e.radial_clearance);
    const CriticalLoads c = critical_loads(e);
    CHECK(c.sinusoidal == Approx(dp).epsilon(1e-14));
    CHECK(c.helical == Approx(std::sqrt(2.0) * dp).epsilon(1e-14));
  }
  // Towards vertical the inclined formula vanishes and Lubinski's self-weight load takes over.
  const CriticalLoads near_vertical = critical_loads(pipe(1e-6));
  CHECK(near_vertical.sinusoidal == Approx(critical_loads(pipe(0.0)).sinusoidal).epsilon(1e-14));
}

TEST_CASE("curved hole: solves F^2 = c EI (w sin a +- F kappa) / r, tends to Dawson-Paslay", "[drag]") {
  const double a = 45 * deg;
  const double kappa = 3 * deg / 30.0;  // the seed's 3 deg/30 m
  const BucklingElement straight = pipe(a), build = pipe(a, kappa), drop = pipe(a, -kappa);
  const double fb = critical_loads(build).sinusoidal, fd = critical_loads(drop).sinusoidal;
  const double q = straight.buoyed_unit_weight * std::sin(a), ei = straight.bending_stiffness,
               r = straight.radial_clearance;
  CHECK(fb * fb == Approx(4 * ei * (q + fb * kappa) / r).epsilon(1e-12));
  CHECK(fd * fd == Approx(4 * ei * (q - fd * kappa) / r).epsilon(1e-12));
  const double fh = critical_loads(build).helical;
  CHECK(fh * fh == Approx(8 * ei * (q + fh * kappa) / r).epsilon(1e-12));
  // A build stabilises, a drop destabilises.
  CHECK(fb > critical_loads(straight).sinusoidal);
  CHECK(fd < critical_loads(straight).sinusoidal);
  // kappa -> 0: Dawson-Paslay.
  CHECK(critical_loads(pipe(a, 1e-9)).sinusoidal == Approx(critical_loads(straight).sinusoidal).epsilon(1e-6));
}

TEST_CASE("buckled ranges end where the linear force crosses the critical load", "[drag]") {
  // Two elements of one pipe at 60 deg, force -F_s * 1.5 at the bit rising linearly to +F_s at the top.
  std::vector<BucklingElement> el{pipe(60 * deg), pipe(60 * deg)};
  el[0].md_lower = 1000;
  el[0].md_upper = 950;
  el[1].md_lower = 950;
  el[1].md_upper = 900;
  const double fs = critical_loads(el[0]).sinusoidal, fh = critical_loads(el[0]).helical;
  const double force[3] = {-1.5 * fs, -0.25 * fs, fs};
  const BucklingReport rep = check_buckling(el, force);
  // -F(s) > F_s for s < 0.5 / 1.25 in element 0: from 1000 m up to 1000 - 20 = 980 m.
  REQUIRE(rep.sinusoidal_ranges.size() == 1);
  CHECK(rep.sinusoidal_ranges[0].md_bottom == Approx(1000.0).epsilon(1e-14));
  CHECK(rep.sinusoidal_ranges[0].md_top == Approx(980.0).epsilon(1e-13));
  CHECK(rep.sinusoidal_length == Approx(20.0).epsilon(1e-12));
  CHECK(1.5 * fs > fh);  // and 1.5 F_s exceeds the helical load sqrt(2) F_s near the bit
  REQUIRE(rep.helical_ranges.size() == 1);
  const double s = (1.5 * fs - fh) / (1.25 * fs);
  CHECK(rep.helical_ranges[0].md_top == Approx(1000.0 - 50.0 * s).epsilon(1e-13));
  CHECK(rep.mode[0] == BucklingMode::helical);
  CHECK(rep.mode[1] == BucklingMode::none);
}

TEST_CASE("a buckled range continues across element boundaries", "[drag]") {
  std::vector<BucklingElement> el{pipe(90 * deg), pipe(90 * deg), pipe(90 * deg)};
  for (int i = 0; i < 3; ++i) {
    el[i].md_lower = 1000.0 - 30.0 * i;
    el[i].md_upper = 970.0 - 30.0 * i;
  }
  const double fs = critical_loads(el[0]).sinusoidal;
  const double force[4] = {-1.2 * fs, -1.2 * fs, -1.2 * fs, -1.2 * fs};
  const BucklingReport rep = check_buckling(el, force);
  REQUIRE(rep.sinusoidal_ranges.size() == 1);
  CHECK(rep.sinusoidal_ranges[0].md_top == 910.0);
  CHECK(rep.sinusoidal_ranges[0].md_bottom == 1000.0);
  CHECK(rep.helical_ranges.empty());
}

}  // namespace
