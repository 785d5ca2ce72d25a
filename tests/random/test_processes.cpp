// Time (or depth) structure of the processes: lag-k autocorrelations of Ornstein-Uhlenbeck and Kanai-Tajimi
// against their exact values, white noise uncorrelated between steps, and the Kanai-Tajimi discrete map
// checked entry by entry against closed forms and quadrature.
//
// Autocorrelations are estimated across independent sample paths (pairs (x_j, x_{j+k}) of one path, one pair
// per path), so the pairs are independent and the Pearson estimate has standard error (1 - rho^2) / sqrt(n)
// for these Gaussian processes; the bound is 4 of those, never looser than the 4 / sqrt(n) of the brief.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <sstream>

#include "plugins/random/kanai_tajimi/filter_discretisation.hpp"
#include "random/random_test_support.hpp"

namespace rt = drillsim::test::random;
using drillsim::random_inputs::Matrix2;

namespace {

constexpr std::size_t path_count = 20000;

void check_correlation(const std::string& label, const std::vector<double>& x, const std::vector<double>& y,
                       double exact) {
  const double r = rt::correlation(x, y);
  const double error = (1.0 - exact * exact) / std::sqrt(static_cast<double>(x.size()));
  std::ostringstream line;
  line << label << ": r = " << r << " (exact " << exact << ", " << (r - exact) / error << " SE)";
  rt::report(line.str());
  INFO(line.str());
  CHECK(std::abs(r - exact) <= 4.0 * error);
}

/// exp(A h) of x'' + 2 zeta w x' + w^2 x = 0 in closed form, for every damping regime.
Matrix2 closed_form_transition(double w, double zeta, double h) {
  double c, s;  // cos(w_d h) and sin(w_d h) / w_d, continued to the critically and over-damped cases
  if (zeta < 1.0) {
    const double wd = w * std::sqrt(1.0 - zeta * zeta);
    c = std::cos(wd * h);
    s = std::sin(wd * h) / wd;
  } else if (zeta > 1.0) {
    const double k = w * std::sqrt(zeta * zeta - 1.0);
    c = std::cosh(k * h);
    s = std::sinh(k * h) / k;
  } else {
    c = 1.0;
    s = h;
  }
  const double e = std::exp(-zeta * w * h);
  return {e * (c + zeta * w * s), e * s, -e * w * w * s, e * (c - zeta * w * s)};
}

/// Exact autocorrelation of the Kanai-Tajimi output y = -(w^2 x + 2 zeta w x') over a lag tau:
/// c^T exp(A tau) P c / c^T P c with the stationary (Lyapunov) P = diag(pi S0 / (2 zeta w^3), pi S0 / (2 zeta w)).
double kanai_tajimi_autocorrelation(double w, double zeta, double tau) {
  const double pxx = 1.0 / (2.0 * zeta * w * w * w), pvv = 1.0 / (2.0 * zeta * w);  // per unit pi S0
  const double cx = w * w, cv = 2.0 * zeta * w;
  const Matrix2 f = closed_form_transition(w, zeta, tau);
  // c^T F P c = c_x (F_xx P_xx c_x + F_xv P_vv c_v) + c_v (F_vx P_xx c_x + F_vv P_vv c_v)
  const double lagged = cx * (f.xx * pxx * cx + f.xv * pvv * cv) + cv * (f.vx * pxx * cx + f.vv * pvv * cv);
  return lagged / (cx * cx * pxx + cv * cv * pvv);
}

}  // namespace

TEST_CASE("ornstein_uhlenbeck: lag-k autocorrelation exp(-k dt / tau)", "[random]") {
  const double tau = 2.0, dt = 0.6;
  auto ou = rt::make("ornstein_uhlenbeck", {{"mean", 0.3}, {"std", 0.05}, {"correlation_time", tau}});
  const auto paths = rt::draw_paths(*ou, 21, 9, path_count, 16, {dt});
  for (int k = 1; k <= 5; ++k) {
    check_correlation("ornstein_uhlenbeck lag " + std::to_string(k) + " from step 0", paths[0], paths[k],
                      std::exp(-k * dt / tau));
    check_correlation("ornstein_uhlenbeck lag " + std::to_string(k) + " from step 10", paths[10], paths[10 + k],
                      std::exp(-k * dt / tau));
  }
}

TEST_CASE("ornstein_uhlenbeck: variable steps along measured depth and the short-correlation limit", "[random]") {
  // Elements of 9, 30 and 12 m with a 60 m correlation length: exp(-51 / 60) between the first and last.
  auto field = rt::make("ornstein_uhlenbeck", {{"mean", 0.25}, {"std", 0.04}, {"correlation_time", 60.0}});
  const auto along = rt::draw_paths(*field, 22, 9, path_count, 4, {30.0, 9.0, 30.0, 12.0});
  check_correlation("ornstein_uhlenbeck elements 0-3 (51 m of 60 m)", along[0], along[3], std::exp(-51.0 / 60.0));
  check_correlation("ornstein_uhlenbeck elements 1-2 (30 m of 60 m)", along[1], along[2], std::exp(-30.0 / 60.0));

  // tau -> 0: neighbouring values independent.
  auto rough = rt::make("ornstein_uhlenbeck", {{"mean", 0.25}, {"std", 0.04}, {"correlation_time", 0.01}});
  const auto independent = rt::draw_paths(*rough, 23, 9, path_count, 3, {30.0});
  check_correlation("ornstein_uhlenbeck tau << dt lag 1", independent[1], independent[2], 0.0);
}

TEST_CASE("white_noise: values at different steps are uncorrelated", "[random]") {
  auto noise = rt::make("white_noise", {{"S0", 15.0}});
  const auto paths = rt::draw_paths(*noise, 24, 9, path_count, 3, {2e-4});
  check_correlation("white_noise lag 1 across paths", paths[1], paths[2], 0.0);
  // Along one long path too (the usual lag-1 estimate of a single record).
  const auto single = rt::draw_paths(*noise, 25, 9, 1, path_count + 1, {2e-4});
  std::vector<double> now(path_count), next(path_count);
  for (std::size_t k = 0; k < path_count; ++k) {
    now[k] = single[k][0];
    next[k] = single[k + 1][0];
  }
  check_correlation("white_noise lag 1 along one path", now, next, 0.0);
}

TEST_CASE("white_noise: neighbouring samples are independent, whatever range a draw covers", "[random]") {
  // Four neighbouring samples share one Philox call and two Box-Muller pairs (standard_normals_across_samples):
  // lanes 0 and 1 (and 2 and 3) share a radius. Their values and their squares must still be uncorrelated.
  auto noise = rt::make("white_noise", {{"S0", 15.0}});
  const std::size_t n = 4 * path_count;
  const auto values = rt::draw_values(*noise, n, 2e-4, 5);
  for (std::size_t lane = 0; lane < 3; ++lane) {
    std::vector<double> a, b, a2, b2;
    for (std::size_t g = 0; g < path_count; ++g) {
      a.push_back(values[4 * g + lane]);
      b.push_back(values[4 * g + lane + 1]);
      a2.push_back(a.back() * a.back());
      b2.push_back(b.back() * b.back());
    }
    check_correlation("white_noise lanes " + std::to_string(lane) + "," + std::to_string(lane + 1), a, b, 0.0);
    check_correlation("white_noise squares, lanes " + std::to_string(lane) + "," + std::to_string(lane + 1), a2, b2,
                      0.0);
  }
  // A draw of samples [13, 13 + 7) gives the values of the whole range's draw, bit for bit.
  std::vector<double> part(7);
  drillsim::RandomRequest request{20240611, 7, 13, part.size(), 5, 2e-4, nullptr, part.data()};
  REQUIRE(noise->draw(request));
  for (std::size_t i = 0; i < part.size(); ++i) CHECK(part[i] == values[13 + i]);
}

TEST_CASE("kanai_tajimi: stationary variance and lag-1..5 autocorrelation", "[random]") {
  struct Case {
    double omega, zeta, dt;
  };
  for (const Case c : {Case{15.6, 0.6, 0.02}, Case{15.6, 1.5, 0.02}, Case{30.0, 0.1, 0.01}}) {
    auto kt = rt::make("kanai_tajimi", {{"S0", 2.0}, {"omega_g", c.omega}, {"zeta_g", c.zeta}});
    const double variance = rt::pi * 2.0 * c.omega * (1.0 + 4.0 * c.zeta * c.zeta) / (2.0 * c.zeta);
    REQUIRE(kt->variance(c.dt) == Approx(variance).epsilon(1e-14));
    const auto paths = rt::draw_paths(*kt, 26, 9, path_count, 16, {c.dt});
    std::ostringstream label;
    label << "kanai_tajimi w=" << c.omega << " zeta=" << c.zeta << " dt=" << c.dt;
    for (int step : {1, 15}) {
      const rt::SampleStatistics s = rt::statistics(paths[step]);
      std::ostringstream line;
      line << label.str() << " step " << step << ": variance " << s.variance << " (exact " << variance << ", "
           << (s.variance - variance) / s.variance_error() << " SE)";
      rt::report(line.str());
      INFO(line.str());
      CHECK(std::abs(s.variance - variance) <= 4.0 * s.variance_error());
    }
    for (int k = 1; k <= 5; ++k)
      check_correlation(label.str() + " lag " + std::to_string(k), paths[10], paths[10 + k],
                        kanai_tajimi_autocorrelation(c.omega, c.zeta, k * c.dt));
  }
}

TEST_CASE("kanai_tajimi: variable steps use the exact map of each step", "[random]") {
  auto kt = rt::make("kanai_tajimi", {{"S0", 1.0}, {"omega_g", 15.6}, {"zeta_g", 0.6}});
  const auto paths = rt::draw_paths(*kt, 27, 9, path_count, 4, {0.01, 0.01, 0.03, 0.005});
  check_correlation("kanai_tajimi steps 0-3 over 0.045 s", paths[0], paths[3],
                    kanai_tajimi_autocorrelation(15.6, 0.6, 0.045));
}

TEST_CASE("kanai_tajimi filter map: Phi and Q against closed forms and quadrature", "[random]") {
  const double omega = 15.6, intensity = 2.0 * rt::pi * 0.7;
  double worst_phi = 0.0, worst_q = 0.0, worst_stationary = 0.0, worst_factor = 0.0;
  for (double zeta : {0.05, 0.6, 1.0, 1.5, 4.0}) {
    const Matrix2 p = drillsim::random_inputs::filter_stationary_covariance(omega, zeta, intensity);
    REQUIRE(p.xx == Approx(rt::pi * 0.7 / (2.0 * zeta * omega * omega * omega)).epsilon(1e-15));
    REQUIRE(p.vv == Approx(rt::pi * 0.7 / (2.0 * zeta * omega)).epsilon(1e-15));
    for (double theta : {1e-6, 1e-3, 0.3, 3.0, 30.0}) {
      const double h = theta / omega;
      const auto step = drillsim::random_inputs::discretise_filter(omega, zeta, intensity, h);
      const Matrix2 exact = closed_form_transition(omega, zeta, h);
      // Balanced coordinates (w x, v) put every entry of Phi on the same scale.
      const double scale =
          std::max({std::abs(exact.xx), std::abs(exact.xv * omega), std::abs(exact.vx / omega), std::abs(exact.vv)});
      worst_phi = std::max({worst_phi, std::abs(step.transition.xx - exact.xx) / scale,
                            std::abs(step.transition.xv - exact.xv) * omega / scale,
                            std::abs(step.transition.vx - exact.vx) / omega / scale,
                            std::abs(step.transition.vv - exact.vv) / scale});

      // Q = G int_0^h f(t) f(t)^T dt with f = exp(A t) e_v = (Phi_xv(t), Phi_vv(t)), by Simpson's rule; the
      // fine grid resolves the fast over-damped mode exp(-(zeta + sqrt(zeta^2 - 1)) theta) of zeta = 4.
      const int intervals = 80000;
      double qxx = 0.0, qxv = 0.0, qvv = 0.0;
      for (int i = 0; i <= intervals; ++i) {
        const Matrix2 f = closed_form_transition(omega, zeta, h * i / intervals);
        const double w = (i == 0 || i == intervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
        qxx += w * f.xv * f.xv;
        qxv += w * f.xv * f.vv;
        qvv += w * f.vv * f.vv;
      }
      const double factor = intensity * h / (3.0 * intervals);
      qxx *= factor;
      qxv *= factor;
      qvv *= factor;
      const Matrix2& q = step.covariance;
      const double sx = std::sqrt(qxx), sv = std::sqrt(qvv);
      worst_q = std::max({worst_q, std::abs(q.xx - qxx) / qxx, std::abs(q.xv - qxv) / (sx * sv),
                          std::abs(q.vx - qxv) / (sx * sv), std::abs(q.vv - qvv) / qvv});

      // Stationarity: P = Phi P Phi^T + Q, relative to the stationary standard deviations.
      const Matrix2& f = step.transition;
      const Matrix2 spread = f * p * drillsim::random_inputs::transpose(f);
      const double px = std::sqrt(p.xx), pv = std::sqrt(p.vv);
      worst_stationary = std::max({worst_stationary, std::abs(spread.xx + q.xx - p.xx) / p.xx,
                                   std::abs(spread.xv + q.xv) / (px * pv), std::abs(spread.vv + q.vv - p.vv) / p.vv});

      // The Cholesky factor reproduces Q.
      const Matrix2& l = step.covariance_factor;
      worst_factor =
          std::max({worst_factor, std::abs(l.xx * l.xx - q.xx) / q.xx, std::abs(l.vx * l.xx - q.xv) / (sx * sv),
                    std::abs(l.vx * l.vx + l.vv * l.vv - q.vv) / q.vv});
    }
  }
  std::ostringstream line;
  line << "kanai_tajimi filter map: worst relative error Phi " << worst_phi << ", Q " << worst_q << ", stationarity "
       << worst_stationary << ", Cholesky " << worst_factor;
  rt::report(line.str());
  INFO(line.str());
  CHECK(worst_phi < 1e-11);
  CHECK(worst_q < 1e-10);
  CHECK(worst_stationary < 1e-11);
  CHECK(worst_factor < 1e-12);
}

TEST_CASE("kanai_tajimi: the documented spectrum integrates to the variance", "[random]") {
  // Var y = int S(w) dw over the real line, with w = omega_g tan(t) mapping (0, inf) onto (0, pi/2).
  const double s0 = 0.8;
  for (double zeta : {0.1, 0.6, 2.0}) {
    const double omega = 15.6;
    auto kt = rt::make("kanai_tajimi", {{"S0", s0}, {"omega_g", omega}, {"zeta_g", zeta}});
    auto spectrum = [&](double w) {
      const double a = 4.0 * zeta * zeta * omega * omega * w * w;
      return s0 * (std::pow(omega, 4) + a) / ((omega * omega - w * w) * (omega * omega - w * w) + a);
    };
    const int intervals = 200000;
    const double h = 0.5 * rt::pi / intervals;
    double integral = 0.0;
    for (int i = 0; i <= intervals; ++i) {
      const double t = i * h;
      const double c = std::cos(t);
      // Integrand S(w) dw/dt = S(omega tan t) omega / cos^2 t, finite at t = pi/2 (S ~ 4 zeta^2 omega^2 S0 / w^2).
      const double value =
          i == intervals ? 4.0 * zeta * zeta * omega * s0 : spectrum(omega * std::tan(t)) * omega / (c * c);
      integral += ((i == 0 || i == intervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0)) * value;
    }
    integral *= 2.0 * h / 3.0;  // two-sided: twice the half line
    INFO("zeta " << zeta);
    CHECK(kt->variance(0.01) == Approx(integral).epsilon(1e-9));
  }
}
