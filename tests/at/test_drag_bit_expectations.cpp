// The drag bit (eqs 5.7-5.13) and its statistical linearisation (eqs 5.22-5.31, Appendix B) against numerical
// quadrature; E(u) against the exponential law's closed form; the Gauss-Hermite rule and the SDK's fallback.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/gauss_hermite.hpp>
#include <functional>

#include "at/at_test_support.hpp"
#include "plugins/bit_rock/drag_bit/drag_bit_law.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::at;
using drillsim::test::make_plugin;

/// E[g(X)], X ~ N(mean, std^2), by composite 12-point Gauss-Legendre over [mean - 14 std, mean + 14 std] cut at
/// the kinks 0 and d*: each piece is smooth, so the error is at rounding level. Independent of the closed forms.
double gaussian_integral(const std::function<double(double)>& g, double mean, double std) {
  static const auto rule = [] {
    const int n = 12;
    Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n), off(n - 1);
    for (int k = 1; k < n; ++k) off(k - 1) = k / std::sqrt(4.0 * k * k - 1.0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e;
    e.computeFromTridiagonal(diagonal, off, Eigen::ComputeEigenvectors);
    std::vector<std::pair<double, double>> r;
    for (int i = 0; i < n; ++i)
      r.emplace_back(e.eigenvalues()(i), 2.0 * e.eigenvectors()(0, i) * e.eigenvectors()(0, i));
    return r;
  }();
  const double low = mean - 14.0 * std, high = mean + 14.0 * std;
  std::vector<double> cuts{low, high};
  for (double k : {0.0, critical_depth})
    if (k > low && k < high) cuts.push_back(k);
  std::sort(cuts.begin(), cuts.end());
  double total = 0.0;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    const int panels = 200;
    const double h = (cuts[p + 1] - cuts[p]) / panels;
    for (int k = 0; k < panels; ++k) {
      const double centre = cuts[p] + (k + 0.5) * h;
      for (const auto& [x, w] : rule) {
        const double d = centre + 0.5 * h * x, z = (d - mean) / std;
        total += 0.5 * h * w * g(d) * std::exp(-0.5 * z * z) / (std * std::sqrt(2.0 * pi));
      }
    }
  }
  return total;
}

double wear_flat(double d) { return d <= 0.0 ? 0.0 : d < critical_depth ? k1 * d : saturated_wear_flat_force; }
double wear_flat_slope(double d) { return d > 0.0 && d < critical_depth ? k1 : 0.0; }
double step(double d) { return d > 0.0 ? 1.0 : 0.0; }

TEST_CASE("drag bit law: the three components of eqs 5.9, 5.12, 5.13 and bit bounce", "[at]") {
  const drillsim::at::DragBitLaw law{drillsim::at::DragBitParameters{}};
  CHECK(law.critical_depth() == Approx(1.32e-3).epsilon(1e-14));  // 0.22 x 45e6 x 0.005 / 37.5e6
  for (double d : {-1e-3, 0.0, 0.4e-3, 1.3199e-3, 1.32e-3, 2.5e-3}) {
    CAPTURE(d);
    const auto p = law.at(d);
    CHECK(p.friction_weight == Approx(wear_flat(d)).margin(1e-9));
    CHECK(p.cutting_weight == Approx(d > 0 ? k3 * d : 0.0).margin(1e-9));
    CHECK(p.cutting_torque == Approx(d > 0 ? k4 * d : 0.0).margin(1e-9));
  }
  CHECK(law.at(critical_depth * (1 - 1e-12)).friction_weight == Approx(law.at(critical_depth).friction_weight));
  CHECK(law.depth_for_weight(160e3) == Approx(hand_depth_of_cut(160e3)).epsilon(1e-14));
  CHECK(law.depth_for_weight(192e3) == Approx(hand_depth_of_cut(192e3)).epsilon(1e-14));

  // Through the plugin: WOB = W_f + W_c, TOB = r R_b u W_f / 2 + T_c with u from the exponential law.
  const auto plugin = make_plugin<BitRockLaw>("drag_bit");
  const auto friction = seed_friction();
  const double depth[] = {-2e-4, 0.7e-3, 2e-3}, speed[] = {5.0, 0.5, 0.0};
  double wob[3], tob[3], capacity[3];
  BitRockRequest r;
  r.count = 3;
  r.depth_of_cut = depth;
  r.angular_velocity = speed;
  r.friction = dynamic_cast<FrictionLaw*>(friction.get());
  r.weight_on_bit = wob;
  r.torque_on_bit = tob;
  r.static_torque_capacity = capacity;
  REQUIRE(plugin->evaluate(r));
  for (int i = 0; i < 3; ++i) {
    const double u = 0.21 + 0.09 * std::exp(-speed[i]);
    CHECK(wob[i] == Approx(wear_flat(depth[i]) + k3 * std::max(depth[i], 0.0)).margin(1e-9));
    CHECK(tob[i] == Approx(0.143 * u * wear_flat(depth[i]) + k4 * std::max(depth[i], 0.0)).margin(1e-9));
    CHECK(capacity[i] == Approx(0.143 * 0.30 * wear_flat(depth[i])).margin(1e-9));
  }
  CHECK(wob[0] == 0.0);  // bounce: contact lost
  CHECK(tob[0] == 0.0);
}

TEST_CASE("closed forms of eqs 5.22-5.31 equal numerical quadrature on both sides of 0 and d*", "[at]") {
  const drillsim::at::DragBitLaw law{drillsim::at::DragBitParameters{}};
  const double ds = critical_depth;
  for (double mean : {-1.5 * ds, -0.2 * ds, 0.0, 0.05 * ds, 0.5 * ds, 0.97 * ds, ds, 1.4 * ds, 3.0 * ds})
    for (double std : {0.003 * ds, 0.04 * ds, 0.3 * ds, 1.0 * ds, 4.0 * ds}) {
      CAPTURE(mean / ds, std / ds);
      const auto e = law.linearise(mean, std);
      // Eqs 5.21 (E of the slope) and 5.20 (offset = E[f] - k mu), each against its own quadrature.
      const double k1e = gaussian_integral(wear_flat_slope, mean, std);
      const double f1 = gaussian_integral(wear_flat, mean, std) - k1e * mean;
      const double p_contact = gaussian_integral(step, mean, std);
      const double ramp = gaussian_integral([](double d) { return std::max(d, 0.0); }, mean, std);
      // Tolerances: 1e-10 of the nominal stiffness, and of the nominal force k std.
      CHECK(e.k1 == Approx(k1e).margin(1e-10 * k1));
      CHECK(e.f1 == Approx(f1).margin(1e-10 * (k1 * std + saturated_wear_flat_force)));
      CHECK(e.k3 == Approx(k3 * p_contact).margin(1e-10 * k3));
      CHECK(e.f3 == Approx(k3 * (ramp - p_contact * mean)).margin(1e-10 * k3 * (std + std::abs(mean))));
      CHECK(e.k4 == Approx(k4 * p_contact).margin(1e-10 * k4));
      CHECK(e.f4 == Approx(k4 * (ramp - p_contact * mean)).margin(1e-10 * k4 * (std + std::abs(mean))));
      // Eq 5.19 (Stein): E[(d - mu) f] / sigma^2 gives the same slope for a Gaussian.
      const double stein =
          gaussian_integral([&](double d) { return (d - mean) * wear_flat(d); }, mean, std) / (std * std);
      CHECK(stein == Approx(k1e).margin(1e-9 * k1));
    }
  // sigma -> 0 tends to the deterministic slope; sigma = 0 is exactly it.
  CHECK(law.linearise(0.5 * ds, 1e-9 * ds).k1 == Approx(k1).epsilon(1e-12));
  CHECK(law.linearise(2.0 * ds, 0.0).k1 == 0.0);
  CHECK(law.linearise(2.0 * ds, 0.0).f1 == Approx(saturated_wear_flat_force));
}

TEST_CASE("expectation(): E(u) by Gauss-Hermite against the exponential law's closed form", "[at]") {
  const auto plugin = make_plugin<BitRockLaw>("drag_bit");
  const auto friction = seed_friction();
  auto* law = dynamic_cast<FrictionLaw*>(friction.get());
  // E[exp(-g |w|)], w ~ N(m, s^2) = e^{g^2 s^2 / 2} [e^{-g m} Phi(m/s - g s) + e^{g m} Phi(-m/s - g s)].
  auto mean_u = [](double m, double s) {
    auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
    return 0.21 + 0.09 * std::exp(0.5 * s * s) * (std::exp(-m) * Phi(m / s - s) + std::exp(m) * Phi(-m / s - s));
  };
  const double m = 0.8e-3, s = 0.05e-3;
  const auto d = drillsim::at::DragBitLaw{drillsim::at::DragBitParameters{}}.linearise(m, s);
  for (const auto& [wm, ws, tolerance] : std::vector<std::tuple<double, double, double>>{
           {10.0, 0.1, 1e-13}, {2.0, 0.5, 1e-13}, {0.3, 1.0, 1e-13}, {-0.5, 0.2, 1e-13}}) {
    CAPTURE(wm, ws);
    BitRockExpectation e;
    REQUIRE(plugin->expectation({m, s, wm, ws}, law, e));
    CHECK(e.friction_coefficient == Approx(mean_u(wm, ws)).epsilon(tolerance));
    CHECK(e.weight_on_bit == Approx(d.f1 + d.k1 * m + d.f3 + d.k3 * m).epsilon(1e-14));
    CHECK(e.weight_on_bit_slope == Approx(d.k1 + d.k3).epsilon(1e-14));
    // Eqs 5.24, 5.25 with E(u): k2e = r R_b E(u) k1e / 2.
    CHECK(e.torque_on_bit_slope == Approx(0.143 * e.friction_coefficient * d.k1 + d.k4).epsilon(1e-14));
    CHECK(e.torque_on_bit ==
          Approx(0.143 * e.friction_coefficient * (d.f1 + d.k1 * m) + d.f4 + d.k4 * m).epsilon(1e-14));
    CHECK(e.contact_stiffness_ratio == Approx(d.k1 / k1).epsilon(1e-14));
    CHECK(e.cutting_stiffness_ratio == Approx(d.k3 / k3).epsilon(1e-14));
    // E[dTOB/d omega] = r R_b E[W_f] dE(u)/dm / 2, with dE(u)/dm of the closed form above (its two density
    // terms cancel): 0.09 e^{s^2/2} [e^{m} Phi(-m/s - s) - e^{-m} Phi(m/s - s)].
    const auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
    const double mean_u_slope =
        0.09 * std::exp(0.5 * ws * ws) * (std::exp(wm) * Phi(-wm / ws - ws) - std::exp(-wm) * Phi(wm / ws - ws));
    CHECK(e.torque_on_bit_speed_slope == Approx(0.143 * mean_u_slope * (d.f1 + d.k1 * m)).epsilon(1e-11));
  }
}

TEST_CASE("Gauss-Hermite rule: exact Gaussian moments, and the fallback for a law without closed forms", "[at]") {
  const auto rule = quadrature::gauss_hermite(10);
  double moments[12] = {};
  for (std::size_t i = 0; i < 10; ++i)
    for (int k = 0; k < 12; ++k) moments[k] += rule.weights[i] * std::pow(rule.nodes[i], k);
  const double exact[12] = {1, 0, 1, 0, 3, 0, 15, 0, 105, 0, 945, 0};  // (k-1)!! for even k
  for (int k = 0; k < 12; ++k) CHECK(moments[k] == Approx(exact[k]).margin(1e-11 * exact[k] + 1e-13));
  CHECK_THROWS(quadrature::gauss_hermite(0));

  // A smooth law with no expectation(): WOB = a d + b d^3, TOB = c d^2 + e omega^3. Order 3 integrates its
  // expectations exactly: E[WOB] = a mu + b (mu^3 + 3 mu s^2), E[dWOB/dd] = a + 3 b (mu^2 + s^2), and by Stein's
  // lemma E[dTOB/d omega] = 3 e (m^2 + s_w^2).
  struct Cubic final : BitRockLaw {
    Status evaluate(const BitRockRequest& r) const noexcept override {
      for (std::size_t i = 0; i < r.count; ++i) {
        const double d = r.depth_of_cut[i], w = r.angular_velocity[i];
        r.weight_on_bit[i] = 2.0 * d + 5.0 * d * d * d;
        r.torque_on_bit[i] = 7.0 * d * d + 3.0 * w * w * w;
        if (r.weight_on_bit_slope) r.weight_on_bit_slope[i] = 2.0 + 15.0 * d * d;
        if (r.torque_on_bit_slope) r.torque_on_bit_slope[i] = 14.0 * d;
        if (r.torque_on_bit_speed_slope) r.torque_on_bit_speed_slope[i] = 9.0 * w * w;
      }
      return Status::ok();
    }
  } cubic;
  const double mu = 0.3, s = 0.7;
  BitRockExpectation e;
  bool closed = true;
  REQUIRE(quadrature::bit_rock_expectation(cubic, {mu, s, 1.0, 0.2}, nullptr, e, 3, &closed));
  CHECK_FALSE(closed);
  CHECK(e.weight_on_bit == Approx(2.0 * mu + 5.0 * (mu * mu * mu + 3 * mu * s * s)).epsilon(1e-13));
  CHECK(e.weight_on_bit_slope == Approx(2.0 + 15.0 * (mu * mu + s * s)).epsilon(1e-13));
  CHECK(e.torque_on_bit == Approx(7.0 * (mu * mu + s * s) + 3.0 * (1.0 + 3.0 * 0.2 * 0.2)).epsilon(1e-13));
  CHECK(e.torque_on_bit_slope == Approx(14.0 * mu).epsilon(1e-13));
  CHECK(e.torque_on_bit_speed_slope == Approx(9.0 * (1.0 + 0.2 * 0.2)).epsilon(1e-13));
  CHECK(std::isnan(e.contact_stiffness_ratio));
  REQUIRE(quadrature::bit_rock_expectation(cubic, {mu, 0.0, 1.0, 0.0}, nullptr, e, 3, &closed));
  CHECK(e.weight_on_bit_slope == Approx(2.0 + 15.0 * mu * mu).epsilon(1e-14));  // sigma = 0: the law's slope
  CHECK(e.torque_on_bit_speed_slope == Approx(9.0).epsilon(1e-14));

  // The fallback on the drag bit (kinked): error vs the closed forms at the default order 48.
  const auto plugin = make_plugin<BitRockLaw>("drag_bit");
  const auto friction = seed_friction();
  auto* law = dynamic_cast<FrictionLaw*>(friction.get());
  double worst = 0.0;
  for (double m : {0.05e-3, 1.17e-3, 1.82e-3})
    for (double sd : {0.05e-3, 0.2e-3}) {
      BitRockExpectation exact, approx;
      REQUIRE(plugin->expectation({m, sd, 10.0, 0.1}, law, exact));
      REQUIRE(quadrature::expectation_by_quadrature(*plugin, {m, sd, 10.0, 0.1}, law, approx, 48));
      worst = std::max({worst, std::abs(approx.weight_on_bit - exact.weight_on_bit) / exact.weight_on_bit,
                        std::abs(approx.weight_on_bit_slope - exact.weight_on_bit_slope) / (k1 + k3),
                        std::abs(approx.torque_on_bit_slope - exact.torque_on_bit_slope) / (0.143 * 0.3 * k1 + k4)});
    }
  // Measured 0.87 %: the kinks at 0 and d* limit Gauss-Hermite's convergence (docs/axial-torsional.md).
  CHECK(worst < 1e-2);
}

}  // namespace
