// The soft-string model against closed forms and hand calculations (issue 3, items 3 and verification).
#include <catch2/catch.hpp>
#include <cmath>

#include "drag/drag_test_support.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::drag;

std::shared_ptr<DragModel> model(const std::string& weight_term = "arc_tvd", const std::string& tension = "lower_end") {
  return drillsim::test::make_plugin<DragModel>("soft_string",
                                                {{"weight_term", weight_term}, {"normal_force_tension", tension}});
}

/// Buoyed weight of the string over true vertical depth, with TVDs from the trajectory at the section ends.
double buoyed_weight_over_tvd(const Case& c) {
  double total = 0.0;
  for (const auto& s : c.string->sections())
    total += s.buoyed_unit_weight *
             (c.trajectory->at(s.bottom_md).true_vertical_depth - c.trajectory->at(s.top_md).true_vertical_depth);
  return total;
}

/// Build, a turn across north while building, hold, drop and turn (no hold between the build and the turn).
std::vector<well::Station> build_turn_well() {
  std::vector<well::SectionSpec> s(6);
  s[0] = {"w0", well::SectionType::vertical, 250.0};
  s[1] = {"w1", well::SectionType::build, unset, 2.5, unset, 30.0, unset, 350.0};
  s[2] = {"w2", well::SectionType::turn, unset, 3.0, unset, 55.0, 20.0};
  s[3] = {"w3", well::SectionType::hold, 150.0};
  s[4] = {"w4", well::SectionType::turn, unset, unset, 800.0, 25.0, 300.0};
  s[5] = {"w5", well::SectionType::hold, 300.0};
  return well::build_sections(s);
}

TEST_CASE("vertical well: the hook load is the buoyed weight exactly, for any friction", "[drag]") {
  const auto m = model();
  const Case c({{0, 0, 0}, {1500, 0, 0}}, seed_string_specs(), 30.0, true);
  const double weight =
      c.string->sections()[0].buoyed_unit_weight * 200 + c.string->sections()[1].buoyed_unit_weight * 1300;
  for (double mu : {0.0, 0.22, 0.5, 1.0}) {
    for (DragOperation op : {DragOperation::hoisting, DragOperation::lowering, DragOperation::rotating_off_bottom}) {
      const Profile p = profile(*m, c, load_of(op), mu);
      CHECK(p.surface() == Approx(weight).epsilon(1e-14));
      CHECK(p.surface_torque() == 0.0);
    }
  }
  // On bottom: the bit takes the WOB out of the hook load and the torque arrives unchanged.
  DragLoadCase drilling = load_of(DragOperation::rotating_on_bottom);
  drilling.weight_on_bit = 80e3;
  drilling.torque_on_bit = 4e3;
  const Profile p = profile(*m, c, drilling, 0.3);
  CHECK(p.force.front() == -80e3);
  CHECK(p.surface() == Approx(weight - 80e3).epsilon(1e-14));
  CHECK(p.surface_torque() == Approx(4e3).epsilon(1e-15));
}

TEST_CASE("straight inclined well: w L BF (cos a +- mu sin a) and torque mu w L BF sin a r", "[drag]") {
  const auto m = model();
  const std::vector<well::StringSectionSpec> pipe{{"s0", "dp", 0.127, 0.095, unset, unset}};
  for (double a : {10.0, 45.0, 80.0, 90.0}) {
    const Case c({{0, a * deg, 30 * deg}, {1000, a * deg, 30 * deg}}, pipe, 30.0, true);
    const double wl = c.string->sections()[0].buoyed_unit_weight * 1000;  // BF w L
    const double ca = std::cos(a * deg), sa = std::sin(a * deg), mu = 0.3, r = 0.127 / 2;
    CHECK(profile(*m, c, load_of(DragOperation::hoisting), mu).surface() == Approx(wl * (ca + mu * sa)).epsilon(1e-13));
    CHECK(profile(*m, c, load_of(DragOperation::lowering), mu).surface() == Approx(wl * (ca - mu * sa)).epsilon(1e-13));
    const Profile rot = profile(*m, c, load_of(DragOperation::rotating_off_bottom), mu);
    CHECK(rot.surface() == Approx(wl * ca).margin(1e-9 * wl));
    CHECK(rot.surface_torque() == Approx(mu * wl * sa * r).epsilon(1e-13));
    // Normal force per length is w sin a everywhere.
    for (double n : rot.normal) CHECK(n == Approx(wl / 1000 * sa).epsilon(1e-13));
  }
}

TEST_CASE("zero friction: the hook load is BF x weight over TVD for any trajectory", "[drag]") {
  const auto m = model();
  for (const auto& stations : {s_well_stations(), build_turn_well()}) {
    for (double length : {100.0, 30.0, 1.0}) {
      const Case c(stations, seed_string_specs(), length, false);
      const double expected = buoyed_weight_over_tvd(c);
      for (DragOperation op : {DragOperation::hoisting, DragOperation::lowering, DragOperation::rotating_off_bottom})
        CHECK(profile(*m, c, load_of(op), 0.0).surface() == Approx(expected).epsilon(1e-12));
    }
  }
  // For the S-well the TVD is analytic: 300 + 2 R sin 45 + 300 cos 45 + 200 (collar in the bottom 200 m).
  const Case c = seed_s_well();
  const double radius = 30.0 / (3.0 * deg);
  const double tvd = 300 + 2 * radius * std::sin(45 * deg) + 300 * std::cos(45 * deg) + 200;
  const auto& s = c.string->sections();
  CHECK(profile(*m, c, load_of(DragOperation::hoisting), 0.0).surface() ==
        Approx(s[0].buoyed_unit_weight * 200 + s[1].buoyed_unit_weight * (tvd - 200)).epsilon(1e-13));
}

TEST_CASE("one build and one drop element against a hand calculation (sign of eq 6.3)", "[drag]") {
  // A vertical element below puts F0 = 100 kN at the lower end of a 30 m, 3 deg element at 45 deg mean
  // inclination, w = 300 N/m, mu = 0.2.
  const double f0 = 100e3, w = 300.0, l = 30.0, mu = 0.2;
  auto run = [&](bool build) {
    const double length[2] = {100.0, l};
    const double lower[2] = {0.0, (build ? 46.5 : 43.5) * deg}, upper[2] = {0.0, (build ? 43.5 : 46.5) * deg};
    const double azimuth[2] = {0.0, 0.0}, weight[2] = {f0 / 100.0, w}, od[2] = {0.127, 0.127};
    DragGeometry g{2, length, lower, upper, azimuth, azimuth, weight, od};
    double friction[2] = {mu, mu}, tension[3], normal[2];
    DragRequest r;
    r.geometry = &g;
    r.sample_count = 1;
    r.friction = friction;
    r.tension = tension;
    r.normal_force_per_length = normal;
    REQUIRE(model()->evaluate(r).is_ok());
    REQUIRE(tension[1] == Approx(f0).epsilon(1e-15));
    return std::pair<double, double>{tension[2], normal[1] * l};
  };
  // Build: the tension lifts the pipe off the low side: N = |F0 dalpha - w l sin 45| = |5236.0 - 6364.0|.
  // The weight term is the arc's TVD change, R (sin 46.5 - sin 43.5) with R = l / dalpha.
  const double dalpha = 3 * deg, arc_tvd = l / dalpha * (std::sin(46.5 * deg) - std::sin(43.5 * deg));
  const double n_build = std::fabs(f0 * dalpha - w * l * std::sin(45 * deg));
  const double n_drop = f0 * dalpha + w * l * std::sin(45 * deg);
  CHECK(n_build == Approx(1127.97).epsilon(1e-5));
  CHECK(n_drop == Approx(11599.95).epsilon(1e-6));
  const auto [build_force, build_normal] = run(true);
  const auto [drop_force, drop_normal] = run(false);
  CHECK(build_normal == Approx(n_build).epsilon(1e-12));
  CHECK(drop_normal == Approx(n_drop).epsilon(1e-12));
  CHECK(build_force == Approx(f0 + w * arc_tvd + mu * n_build).epsilon(1e-14));  // 106588.8 N
  CHECK(drop_force == Approx(f0 + w * arc_tvd + mu * n_drop).epsilon(1e-14));    // 108683.2 N
}

/// The seed's equations written out per section kind (eqs 6.1-6.3, weight term l cos(abar)), with the sign of
/// eq 6.3's weight term either as the shared notes state it or flipped (the known public-code error).
std::vector<double> seed_equations(const Case& c, double mu, bool flipped) {
  const auto& el = c.elements;
  std::vector<double> f(el.count + 1, 0.0);
  for (std::size_t i = 0; i < el.count; ++i) {
    const double lower = el.inclination_lower[i], upper = el.inclination_upper[i];
    const double w = el.buoyed_unit_weight[i], l = el.length[i];
    if (el.kind[i] != well::ElementKind::curved) {
      f[i + 1] = f[i] + w * l * (std::cos(lower) + mu * std::sin(lower));  // eq 6.1
      continue;
    }
    const double mean = 0.5 * (lower + upper);
    const bool build = lower > upper;  // inclination grows with depth
    const double sign = (build ? -1.0 : 1.0) * (flipped ? -1.0 : 1.0);
    const double normal = std::fabs(f[i] * std::fabs(lower - upper) + sign * w * l * std::sin(mean));  // eq 6.3
    f[i + 1] = f[i] + w * l * std::cos(mean) + mu * normal;                                            // eq 6.2
  }
  return f;
}

TEST_CASE("mid-build and mid-drop tensions of the S-well follow eq 6.3 with the notes' sign", "[drag]") {
  const Case c = seed_s_well();
  const Profile p = profile(*model("average_inclination"), c, load_of(DragOperation::hoisting), 0.22);
  const std::vector<double> right = seed_equations(c, 0.22, false), wrong = seed_equations(c, 0.22, true);
  for (std::size_t i = 0; i < right.size(); ++i) CHECK(p.force[i] == Approx(right[i]).epsilon(1e-13));
  // Node at mid-drop (MD 1275: 7.5 drop elements above the collar) and mid-build (MD 525).
  auto node_at = [&](double md) {
    for (std::size_t i = 0; i < c.elements.count; ++i)
      if (std::fabs(c.elements.md_lower[i] - md) < 1e-6) return i;
    return std::size_t{0};
  };
  const std::size_t mid_drop = node_at(1260.0), mid_build = node_at(510.0);
  REQUIRE(mid_drop > 0);
  REQUIRE(mid_build > 0);
  // The flipped sign is off by about 1 % at mid-well, far beyond the 1e-13 the model meets.
  CHECK(std::fabs(wrong[mid_drop] - right[mid_drop]) / right[mid_drop] > 0.005);
  CHECK(std::fabs(wrong[mid_build] - right[mid_build]) / right[mid_build] > 0.005);
}

TEST_CASE("the 3-D normal force has both components: a horizontal turn", "[drag]") {
  // Horizontal 2 deg turn over 30 m below a vertical element carrying F0: N = sqrt((F0 dphi)^2 + (w l)^2).
  const double f0 = 50e3, w = 250.0, l = 30.0, dphi = 2 * deg;
  const double length[2] = {100.0, l}, inclination[2] = {0.0, 90 * deg}, inc0[2] = {0.0, 90 * deg};
  const double az_lower[2] = {0.0, 359 * deg}, az_upper[2] = {0.0, 1 * deg}, weight[2] = {f0 / 100.0, w},
               od[2] = {0.127, 0.127};
  DragGeometry g{2, length, inclination, inc0, az_lower, az_upper, weight, od};
  double friction[2] = {0.25, 0.25}, tension[3], normal[2];
  DragRequest r;
  r.geometry = &g;
  r.sample_count = 1;
  r.friction = friction;
  r.tension = tension;
  r.normal_force_per_length = normal;
  REQUIRE(model()->evaluate(r).is_ok());
  const double n = std::hypot(f0 * dphi, w * l);  // 359 -> 1 deg across north: dphi = 2 deg
  CHECK(normal[1] * l == Approx(n).epsilon(1e-12));
  CHECK(tension[2] == Approx(f0 + 0.25 * n).epsilon(1e-13));
}

TEST_CASE("discretisation: 30 m vs 100 curve elements is the seed's 0.2 %; both schemes converge", "[drag]") {
  const auto explicit_model = model(), mean_model = model("arc_tvd", "element_mean");
  auto hook = [&](const DragModel& m, double length) {
    return profile(m, seed_s_well(length), load_of(DragOperation::hoisting), 0.22).surface();
  };
  // Seed 6.5.2 / Fig 6.5: 100 elements in the curves (9 m) raise the surface drag by 0.2 % over 30 (30 m).
  const double h30 = hook(*explicit_model, 30.0), h9 = hook(*explicit_model, 9.0);
  const double increase = (h9 - h30) / h30;
  CHECK(increase > 0.0015);
  CHECK(increase < 0.0025);  // 0.215 %: "0.2 %" to the seed's one digit
  // The element-mean force is second order, the seed's lower-end force first order; same limit.
  const double limit = hook(*mean_model, 1.0);
  const double e3 = limit - hook(*explicit_model, 3.0), e1 = limit - hook(*explicit_model, 1.0);
  CHECK(e3 / e1 == Approx(3.0).epsilon(0.02));
  const double m9 = hook(*mean_model, 9.0) - limit, m3 = hook(*mean_model, 3.0) - limit;
  CHECK(m9 / m3 == Approx(9.0).epsilon(0.15));
  CHECK(std::fabs(hook(*explicit_model, 0.1) - limit) < 1.1 * e1 / 10.0);
  // Splitting straight sections changes nothing deterministic: their balance is exact.
  CHECK(profile(*explicit_model, seed_s_well(30.0, true), load_of(DragOperation::hoisting), 0.22).surface() ==
        Approx(h30).epsilon(1e-13));
}

TEST_CASE("reaming splits the friction by the velocity ratio", "[drag]") {
  const auto m = model();
  const std::vector<well::StringSectionSpec> pipe{{"s0", "dp", 0.127, 0.095, unset, unset}};
  const Case hold({{0, 60 * deg, 0}, {800, 60 * deg, 0}}, pipe, 30.0, true);
  const double mu = 0.3, r = 0.127 / 2;
  const double static_load = profile(*m, hold, load_of(DragOperation::rotating_off_bottom), 0.0).surface();
  const double friction = mu * hold.string->sections()[0].buoyed_unit_weight * 800 * std::sin(60 * deg);  // mu N L
  for (double v : {0.1, 0.5, 2.0}) {
    DragLoadCase out = load_of(DragOperation::ream_out), in = load_of(DragOperation::ream_in);
    out.axial_speed = in.axial_speed = v;
    out.rotary_speed = in.rotary_speed = 12.0;
    const double speed = std::hypot(v, 12.0 * r);
    const Profile po = profile(*m, hold, out, mu), pi = profile(*m, hold, in, mu);
    CHECK(po.surface() - static_load == Approx(friction * v / speed).epsilon(1e-12));
    CHECK(static_load - pi.surface() == Approx(friction * v / speed).epsilon(1e-12));
    CHECK(po.surface_torque() == Approx(friction * r * 12.0 * r / speed).epsilon(1e-12));
    // The friction force keeps its magnitude mu N, only its direction turns.
    CHECK(std::hypot(po.surface() - static_load, po.surface_torque() / r) == Approx(friction).epsilon(1e-12));
  }
  // Limits: no rotation is hoisting, no axial speed is rotating.
  DragLoadCase axial = load_of(DragOperation::ream_out), spin = load_of(DragOperation::ream_out);
  axial.axial_speed = 1.0;
  spin.rotary_speed = 5.0;
  const Case s = seed_s_well();
  CHECK(profile(*m, s, axial, mu).surface() ==
        Approx(profile(*m, s, load_of(DragOperation::hoisting), mu).surface()).epsilon(1e-14));
  CHECK(profile(*m, s, spin, mu).surface_torque() ==
        Approx(profile(*m, s, load_of(DragOperation::rotating_off_bottom), mu).surface_torque()).epsilon(1e-14));
  DragLoadCase neither = load_of(DragOperation::ream_in);
  const std::size_t n = s.elements.count;
  std::vector<double> f(n, 0.2), t(n + 1);
  DragRequest req;
  req.geometry = &s.geometry;
  req.load = neither;
  req.sample_count = 1;
  req.friction = f.data();
  req.tension = t.data();
  const Status st = m->evaluate(req);
  CHECK_FALSE(st.is_ok());
  CHECK_THAT(st.message(), Catch::Matchers::Contains("axial_speed") && Catch::Matchers::Contains("not both 0"));
}

TEST_CASE("contact 0 everywhere gives the static load, contact 1 the deterministic one", "[drag]") {
  const auto m = model();
  const Case c = seed_s_well();
  const std::vector<double> none(c.elements.count, 0.0), all(c.elements.count, 1.0);
  const double deterministic = profile(*m, c, load_of(DragOperation::hoisting), 0.22).surface();
  CHECK(profile(*m, c, load_of(DragOperation::hoisting), 0.22, &all).surface() == deterministic);
  CHECK(profile(*m, c, load_of(DragOperation::hoisting), 0.22, &none).surface() ==
        Approx(profile(*m, c, load_of(DragOperation::hoisting), 0.0).surface()).epsilon(1e-15));
}

TEST_CASE("a block of samples gives the same profiles as one sample at a time", "[drag]") {
  const auto m = model();
  const Case c(build_turn_well(), seed_string_specs(), 30.0, false);
  const std::size_t n = c.elements.count, samples = 13;  // one full tile of 8 and a remainder of 5
  std::vector<double> mu(samples * n), gamma(samples * n), t(samples * (n + 1)), q(samples * (n + 1));
  for (std::size_t i = 0; i < mu.size(); ++i) {
    mu[i] = 0.1 + 0.01 * static_cast<double>(i % 17);
    gamma[i] = (i % 3) ? 1.0 : 0.0;
  }
  DragRequest r;
  r.geometry = &c.geometry;
  r.load = load_of(DragOperation::ream_in);
  r.load.axial_speed = 0.2;
  r.load.rotary_speed = 3.0;
  r.sample_count = samples;
  r.friction = mu.data();
  r.contact = gamma.data();
  r.tension = t.data();
  r.torque = q.data();
  REQUIRE(m->evaluate(r).is_ok());
  for (std::size_t s = 0; s < samples; ++s) {
    std::vector<double> t1(n + 1), q1(n + 1);
    DragRequest one = r;
    one.sample_count = 1;
    one.friction = mu.data() + s * n;
    one.contact = gamma.data() + s * n;
    one.tension = t1.data();
    one.torque = q1.data();
    REQUIRE(m->evaluate(one).is_ok());
    for (std::size_t k = 0; k <= n; ++k) {
      CHECK(t[s * (n + 1) + k] == t1[k]);
      CHECK(q[s * (n + 1) + k] == q1[k]);
    }
  }
}

}  // namespace
