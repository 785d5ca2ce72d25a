// [sdof] Friction laws (coulomb, exponential) and the bit-rock law harmonic_cutting: values against the seed's
// equations written out here, and their bad-parameter errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

#include "support/plugin_fixture.hpp"

namespace {

using Catch::Matchers::Contains;
using drillsim::test::make_plugin;

constexpr double two_pi = 6.283185307179586476925286766559;

std::vector<double> kinetic(const drillsim::FrictionLaw& law, const std::vector<double>& speeds,
                            const std::vector<double>* mu1 = nullptr, std::vector<double>* slope = nullptr) {
  std::vector<double> mu(speeds.size());
  if (slope != nullptr) slope->assign(speeds.size(), 0.0);
  law.kinetic({speeds.size(), speeds.data(), mu1 ? mu1->data() : nullptr, mu.data(),
               slope != nullptr ? slope->data() : nullptr});
  return mu;
}

}  // namespace

TEST_CASE("coulomb: mu1 to leave stick, constant mu2 in slip (eq 4.8)", "[sdof]") {
  auto law = make_plugin<drillsim::FrictionLaw>(
      "coulomb", {{"static_coefficient", 0.3}, {"kinetic_coefficient", 0.21}, {"stick_tolerance", 0.05}});
  CHECK(law->static_coefficient() == 0.3);
  CHECK(law->stick_tolerance() == 0.05);
  std::vector<double> slope;
  const auto mu = kinetic(*law, {0.0, 1e-3, 1.0, 100.0}, nullptr, &slope);
  for (std::size_t i = 0; i < mu.size(); ++i) {
    CHECK(mu[i] == 0.21);
    CHECK(slope[i] == 0.0);
  }
}

TEST_CASE("coulomb and exponential refuse a kinetic above the static coefficient and a zero tolerance", "[sdof]") {
  CHECK_THROWS_WITH(
      make_plugin<drillsim::FrictionLaw>("coulomb", {{"static_coefficient", 0.2}, {"kinetic_coefficient", 0.25}}),
      Contains("'kinetic_coefficient' = 0.25") && Contains("'static_coefficient' = 0.2"));
  CHECK_THROWS_WITH(make_plugin<drillsim::FrictionLaw>("coulomb", {{"stick_tolerance", 0.0}}),
                    Contains("'stick_tolerance' = 0") && Contains("0 < stick_tolerance"));
  CHECK_THROWS_WITH(make_plugin<drillsim::FrictionLaw>("exponential", {{"stick_tolerance", -1.0}}),
                    Contains("'stick_tolerance' = -1"));
  CHECK_THROWS_WITH(
      make_plugin<drillsim::FrictionLaw>("exponential", {{"static_coefficient", 0.2}, {"coulomb_coefficient", 0.3}}),
      Contains("'coulomb_coefficient' = 0.3") && Contains("'static_coefficient' = 0.2"));
  CHECK_THROWS_WITH(make_plugin<drillsim::FrictionLaw>("exponential", {{"decay", -0.5}}), Contains("'decay' = -0.5"));
}

TEST_CASE("exponential: mu_c + (mu_s - mu_c) exp(-gamma |v|) (eqs 3.8, 5.11) and its slope", "[sdof]") {
  const double mu_s = 0.3, mu_c = 0.21, gamma = 2.0;
  auto law = make_plugin<drillsim::FrictionLaw>(
      "exponential", {{"static_coefficient", mu_s}, {"coulomb_coefficient", mu_c}, {"decay", gamma}});
  const std::vector<double> speeds{0.0, 0.5, 1.0 / gamma, 3.0, 50.0};
  std::vector<double> slope;
  const auto mu = kinetic(*law, speeds, nullptr, &slope);
  CHECK(mu[0] == Approx(mu_s).epsilon(1e-15));                                  // continuous with static at v = 0
  CHECK(mu[2] == Approx(mu_c + (mu_s - mu_c) / std::exp(1.0)).epsilon(1e-14));  // one decay length
  CHECK(mu[4] == Approx(mu_c).epsilon(1e-12));                                  // Coulomb limit
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    CHECK(mu[i] == Approx(mu_c + (mu_s - mu_c) * std::exp(-gamma * speeds[i])).epsilon(1e-14));
    // Central difference of the law itself (h = 1e-6: error ~ gamma^3 h^2 (mu_s - mu_c) ~ 1e-12).
    const double h = 1e-6, v = speeds[i] + 1e-3;
    const auto around = kinetic(*law, {v - h, v + h});
    std::vector<double> slope_at;
    kinetic(*law, {v}, nullptr, &slope_at);
    CHECK(slope_at[0] == Approx((around[1] - around[0]) / (2 * h)).epsilon(1e-7).margin(1e-12));
  }
  // A per-point static coefficient (random mu1) moves the whole curve's start.
  const std::vector<double> mu1{0.35, 0.25};
  const auto shifted = kinetic(*law, {0.0, 1.0}, &mu1);
  CHECK(shifted[0] == Approx(0.35));
  CHECK(shifted[1] == Approx(mu_c + (0.25 - mu_c) * std::exp(-gamma)).epsilon(1e-14));
  // Speeds are magnitudes: the sign of the speed does not matter.
  CHECK(kinetic(*law, {-0.5})[0] == Approx(mu[1]).epsilon(1e-15));
}

TEST_CASE("harmonic_cutting: a + b sin(N omega t) in slip, a in stick, W r_b mu friction (eqs 4.7, 4.8)", "[sdof]") {
  const double a = 1.0e4, b = 2500.0, r_b = 0.22, W = 2.0e5, omega = 7.0;
  auto friction =
      make_plugin<drillsim::FrictionLaw>("coulomb", {{"static_coefficient", 0.3}, {"kinetic_coefficient", 0.21}});
  for (const std::string convention : {"rotary_speed", "revolution_rate"}) {
    auto law = make_plugin<drillsim::BitRockLaw>("harmonic_cutting", {{"mean_torque", a},
                                                                      {"harmonic_amplitude", b},
                                                                      {"cutters", std::int64_t{3}},
                                                                      {"bit_radius", r_b},
                                                                      {"harmonic_frequency", convention}});
    const double Omega = convention == "rotary_speed" ? 3.0 * omega : 3.0 * omega / two_pi;
    drillsim::HarmonicTorque harmonic;
    REQUIRE(law->harmonic_torque(omega, harmonic));
    CHECK(harmonic.mean == a);
    CHECK(harmonic.amplitude == b);
    CHECK(harmonic.angular_frequency == Approx(Omega).epsilon(1e-15));

    const std::vector<double> speed{2.0, -2.0, 0.0, -0.0, 1.0};
    const std::vector<std::uint8_t> sticking{0, 0, 0, 0, 1};
    const std::vector<double> weight(5, W), mu1{0.3, 0.3, 0.3, 0.3, 0.32};
    std::vector<double> torque(5), capacity(5), slope(5, 1.0), wob(5);
    drillsim::BitRockRequest request;
    request.count = 5;
    request.time = 0.4;
    request.top_speed = omega;
    request.angular_velocity = speed.data();
    request.sticking = sticking.data();
    request.friction = friction.get();
    request.static_coefficient = mu1.data();
    request.applied_weight_on_bit = weight.data();
    request.torque_on_bit = torque.data();
    request.torque_on_bit_speed_slope = slope.data();
    request.static_torque_capacity = capacity.data();
    request.weight_on_bit = wob.data();
    REQUIRE(law->evaluate(request));
    const double cutting = a + b * std::sin(Omega * 0.4), friction_torque = W * r_b * 0.21;
    CHECK(torque[0] == Approx(cutting + friction_torque).epsilon(1e-15));
    CHECK(torque[1] == Approx(cutting - friction_torque).epsilon(1e-15));  // sgn(u), eq 4.8
    CHECK(torque[2] == Approx(cutting + friction_torque).epsilon(1e-15));
    CHECK(torque[3] == Approx(cutting - friction_torque).epsilon(1e-15));  // -0.0: about to slip backwards
    CHECK(torque[4] == a);                                                 // stick: a alone (eq 4.7)
    CHECK(capacity[4] == Approx(W * r_b * 0.32).epsilon(1e-15));           // per-sample mu1
    CHECK(capacity[0] == Approx(W * r_b * 0.3).epsilon(1e-15));
    CHECK(slope[0] == 0.0);
    CHECK(wob[2] == W);
  }
}

TEST_CASE("harmonic_cutting needs the weight on bit and a friction law", "[sdof]") {
  auto law = make_plugin<drillsim::BitRockLaw>("harmonic_cutting");
  auto friction = make_plugin<drillsim::FrictionLaw>("coulomb");
  const double speed = 1.0;
  double torque = 0.0;
  drillsim::BitRockRequest request;
  request.count = 1;
  request.angular_velocity = &speed;
  request.friction = friction.get();
  request.torque_on_bit = &torque;
  const drillsim::Status status = law->evaluate(request);
  CHECK_FALSE(status);
  CHECK_THAT(status.message(), Contains("applied_weight_on_bit"));
  CHECK_THROWS_WITH(make_plugin<drillsim::BitRockLaw>("harmonic_cutting", {{"bit_radius", 0.0}}),
                    Contains("'bit_radius' = 0"));
  CHECK_THROWS_WITH(make_plugin<drillsim::BitRockLaw>("harmonic_cutting", {{"cutters", std::int64_t{0}}}),
                    Contains("'cutters' = 0"));
}
