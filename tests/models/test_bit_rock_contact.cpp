// [models] A bit-rock contact in the contract's system (engines/model/model_system.hpp): seed chapter 4's model,
// sdof_torsional + harmonic_cutting + coulomb, against the law evaluated directly - the rates the split gives (cutting
// torque plus a friction contact of scale W r_b) equal J q'' = TOB(g - q', t) - C q' - K q (eqs 4.7, 4.8, 4.22) in
// slip and use the stick torque a at q' = g - and what make_system refuses.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

#include "engines/model/model_system.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;
namespace mc = drillsim::model_mc;

struct Chapter4 {
  std::shared_ptr<drillsim::ElementModel> model =
      make_plugin<drillsim::ElementModel>("sdof_torsional", {{"inertia", 137.689},
                                                             {"stiffness", 1349.2},
                                                             {"rayleigh_alpha", 0.1},
                                                             {"rayleigh_beta", 0.1},
                                                             {"weight_on_bit", 2.0e5},
                                                             {"top_speed_rpm", 75.127647}});
  std::shared_ptr<drillsim::FrictionLaw> friction = make_plugin<drillsim::FrictionLaw>(
      "coulomb", {{"static_coefficient", 0.3}, {"kinetic_coefficient", 0.21}, {"stick_tolerance", 0.0590051}});
  std::shared_ptr<drillsim::BitRockLaw> law =
      make_plugin<drillsim::BitRockLaw>("harmonic_cutting", {{"mean_torque", 1.0e4},
                                                             {"harmonic_amplitude", 2500.0},
                                                             {"cutters", std::int64_t{3}},
                                                             {"bit_radius", 0.22},
                                                             {"harmonic_frequency", std::string("revolution_rate")}});
};

}  // namespace

TEST_CASE("bit-rock contact: the split system's rates are the chapter-4 equation with the law's torque", "[models]") {
  Chapter4 c;
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*c.model, c.friction.get(), system, c.law.get()));
  REQUIRE(system.contacts.size() == 1);
  const drillsim::ContactPoint& contact = system.contacts.front();
  CHECK(contact.lever_arm == Approx(0.22).epsilon(1e-14));  // r_b from the capacity W r_b mu1
  const double g = contact.ground_speed, J = system.mass(0, 0), C = system.damping(0, 0), K = system.stiffness(0, 0);
  const double top_speed = c.model->operating_point().top_speed;
  // Speeds on both sides of the ground speed and exactly on it, at two instants.
  const std::vector<double> q = {15.0, 16.0, 17.0, 18.0, 19.0}, v = {0.0, 3.0, g - 0.01, g + 0.5, g};
  std::vector<double> a(q.size());
  mc::Workspace work;
  for (double t : {0.0, 0.83}) {
    REQUIRE(mc::rates(system, q.size(), t, q.data(), v.data(), nullptr, a.data(), work));
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double relative = g - v[i], weight = 2.0e5;
      const std::uint8_t sticking = v[i] == g ? 1 : 0;
      double torque = 0.0;
      drillsim::BitRockRequest request;
      request.count = 1;
      request.time = t;
      request.top_speed = top_speed;
      request.angular_velocity = &relative;
      request.sticking = &sticking;
      request.friction = c.friction.get();
      request.applied_weight_on_bit = &weight;
      request.torque_on_bit = &torque;
      REQUIRE(c.law->evaluate(request));
      // In stick the law gives a alone (eq 4.7); the friction is then the reaction the stick rule computes.
      if (sticking != 0) CHECK(torque == 1.0e4);
      CHECK(a[i] == Approx((torque - C * v[i] - K * q[i]) / J).epsilon(1e-12));
    }
  }
  // The cutting torque's slip value is a + b sin(omega_1 t), omega_1 = 3 cutters x the revolution rate.
  const double omega_1 = 3.0 * top_speed / (2.0 * 3.141592653589793);
  CHECK(mc::cutting_torque(system, contact, 0.83, false) == Approx(1.0e4 + 2500.0 * std::sin(omega_1 * 0.83)));
  CHECK(mc::cutting_torque(system, contact, 0.83, true) == 1.0e4);
}

TEST_CASE("bit-rock contact: what make_system refuses", "[models]") {
  Chapter4 c;
  mc::ModelSystem system;
  const drillsim::Status without_law = mc::make_system(*c.model, c.friction.get(), system);
  CHECK_FALSE(without_law);
  CHECK_THAT(without_law.message(), Catch::Matchers::Contains("use monte_carlo"));
  const drillsim::Status without_friction = mc::make_system(*c.model, nullptr, system, c.law.get());
  CHECK_FALSE(without_friction);
  CHECK_THAT(without_friction.message(), Catch::Matchers::Contains("no [friction] law"));
  // A depth-of-cut law (drag_bit, seed ch. 5) is not a cutting torque plus the friction law's friction.
  auto drag = make_plugin<drillsim::BitRockLaw>("drag_bit", {});
  const drillsim::Status drag_bit = mc::make_system(*c.model, c.friction.get(), system, drag.get());
  CHECK_FALSE(drag_bit);
}
