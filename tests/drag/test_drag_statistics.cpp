// Random strategies (seed 6.4.2) through the random-input plugins and the soft_string plugin, with
// bounds from the sample size (issue 3, verification).
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/statistics.hpp>
#include <numeric>

#include "drag/drag_test_support.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::drag;
using drillsim::test::make_plugin;

constexpr std::size_t samples = 20000;  // seed 6.5.2
const std::uint64_t friction_stream = stream_id("random.friction"), contact_stream = stream_id("random.contact");

std::vector<double> gaussian_friction(const Case& c, double mean, double sigma, std::size_t n = samples) {
  return per_element_draws(*block_gaussian(mean, sigma), friction_stream, n, c.elements);
}

/// gamma = [u <= p(kind)], u ~ U(0, 1) per element (seed eq 6.8 in other words); p: curved, hold 1, vertical 0.
std::vector<double> contact_draws(const Case& c, double p_curved, std::size_t n = samples) {
  const auto u = make_plugin<RandomInput>("uniform", {{"lower", 0.0}, {"upper", 1.0}});
  std::vector<double> gamma = per_element_draws(*u, contact_stream, n, c.elements);
  const std::size_t e_count = c.elements.count;
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t e = 0; e < e_count; ++e) {
      const auto kind = c.elements.kind[e];
      const double p = kind == well::ElementKind::curved ? p_curved : kind == well::ElementKind::hold ? 1.0 : 0.0;
      gamma[s * e_count + e] = gamma[s * e_count + e] <= p ? 1.0 : 0.0;
    }
  return gamma;
}

TEST_CASE("strategy 1: mean = deterministic, near-Gaussian, std matches the delta method", "[drag]") {
  const auto model = make_plugin<DragModel>("soft_string");
  const Case c = seed_s_well();
  const auto hook = surface_hook_loads(*model, c, samples, gaussian_friction(c, 0.22, 0.02));
  const stats::Moments m = stats::moments(hook.data(), hook.size());
  const double deterministic = profile(*model, c, load_of(DragOperation::hoisting), 0.22).surface();
  // Seed 6.6: "with its mean the same as the deterministic case".
  CHECK(std::fabs(m.mean - deterministic) < 4.0 * m.mean_stderr);
  // Seed Fig 6.7b: skewness ~ 0 and kurtosis ~ 3, within the normal-theory sampling bounds.
  CHECK(std::fabs(m.skewness) < 4.0 * m.skewness_stderr);
  CHECK(std::fabs(m.kurtosis - 3.0) < 4.0 * m.kurtosis_stderr);
  // Second method: first-order propagation sigma_F = sigma sqrt(sum (dF/dmu_i)^2), by finite differences.
  const std::size_t n = c.elements.count;
  std::vector<double> mu(n, 0.22);
  double sum_squares = 0.0;
  for (std::size_t e = 0; e < n; ++e) {
    std::vector<double> plus = mu;
    plus[e] += 1e-6;
    const double g = (surface_hook_loads(*model, c, 1, plus)[0] - deterministic) / 1e-6;
    sum_squares += g * g;
  }
  const double delta_std = 0.02 * std::sqrt(sum_squares);
  CHECK(std::fabs(m.std - delta_std) < 4.0 * m.std_stderr);
}

TEST_CASE("strategy 1: the std of the surface drag is linear in sigma (seed Fig 6.9)", "[drag]") {
  const auto model = make_plugin<DragModel>("soft_string");
  const Case c = seed_s_well();
  const std::vector<double> sigma{0.01, 0.02, 0.03, 0.04};
  std::vector<double> std_dev, mean;
  for (double s : sigma) {
    const auto hook = surface_hook_loads(*model, c, 5000, gaussian_friction(c, 0.22, s, 5000));
    const stats::Moments m = stats::moments(hook.data(), hook.size());
    std_dev.push_back(m.std);
    mean.push_back(m.mean);
    CHECK(std::fabs(m.mean - mean.front()) < 4.0 * m.mean_stderr);  // "mean values are the same"
  }
  // Least-squares line and its R^2.
  const double xm = std::accumulate(sigma.begin(), sigma.end(), 0.0) / 4,
               ym = std::accumulate(std_dev.begin(), std_dev.end(), 0.0) / 4;
  double sxy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < 4; ++i) {
    sxy += (sigma[i] - xm) * (std_dev[i] - ym);
    sxx += (sigma[i] - xm) * (sigma[i] - xm);
    syy += (std_dev[i] - ym) * (std_dev[i] - ym);
  }
  const double r2 = sxy * sxy / (sxx * syy);
  CHECK(r2 > 0.999);
  // Through the origin: the intercept is small against the std at sigma = 0.01.
  CHECK(std::fabs(ym - sxy / sxx * xm) < 0.05 * std_dev.front());
}

TEST_CASE("strategy 2: skewness positive at p = 0.2, negative at p = 0.8 (seed Figs 6.13, 6.16)", "[drag]") {
  const auto model = make_plugin<DragModel>("soft_string");
  const Case c = seed_s_well();
  const std::vector<double> friction(samples * c.elements.count, 0.22);
  const double deterministic = profile(*model, c, load_of(DragOperation::hoisting), 0.22).surface();
  const double static_load = profile(*model, c, load_of(DragOperation::hoisting), 0.0).surface();
  double previous_mean = static_load;
  for (double p : {0.2, 0.5, 0.8}) {
    const auto gamma = contact_draws(c, p);
    const auto hook = surface_hook_loads(*model, c, samples, friction, &gamma);
    const stats::Moments m = stats::moments(hook.data(), hook.size());
    INFO("p = " << p << ": mean " << m.mean << ", skewness " << m.skewness << " +- " << m.skewness_stderr);
    // Seed Fig 6.12: between the static and the deterministic drag, moving right as p grows.
    CHECK(m.mean > previous_mean + 10.0 * m.mean_stderr);
    CHECK(m.mean < deterministic);
    CHECK(m.maximum <= deterministic);
    CHECK(m.minimum >= static_load);
    previous_mean = m.mean;
    if (p == 0.2) CHECK(m.skewness > 4.0 * m.skewness_stderr);   // measured 0.33
    if (p == 0.8) CHECK(m.skewness < -4.0 * m.skewness_stderr);  // measured -0.21
  }
}

TEST_CASE("correlated friction field: tends to strategy 1 as the correlation length goes to 0", "[drag]") {
  const auto model = make_plugin<DragModel>("soft_string");
  const Case c = seed_s_well(30.0, true);
  const std::size_t n = 4000;
  // The field draws its innovations with the scalar generator: its twin is the gaussian law with the same one.
  const auto scalar_gaussian = make_plugin<RandomInput>("gaussian", {{"mean", 0.22}, {"std", 0.02}});
  const auto iid =
      surface_hook_loads(*model, c, n, per_element_draws(*scalar_gaussian, friction_stream, n, c.elements));
  auto field = [&](double length) {
    const auto ou =
        make_plugin<RandomInput>("ornstein_uhlenbeck", {{"mean", 0.22}, {"std", 0.02}, {"correlation_time", length}});
    return surface_hook_loads(*model, c, n, per_element_draws(*ou, friction_stream, n, c.elements));
  };
  // Same keys: at a correlation length far below the element length every sample equals its i.i.d. twin.
  const auto short_field = field(1e-3);
  for (std::size_t s = 0; s < n; ++s) CHECK(short_field[s] == Approx(iid[s]).epsilon(1e-12));
  // Longer correlation: the std grows towards the fully correlated sigma |sum dF/dmu_i|.
  double previous = stats::moments(iid.data(), n).std;
  for (double length : {30.0, 300.0, 3000.0}) {
    const auto h = field(length);
    const stats::Moments m = stats::moments(h.data(), n);
    CHECK(m.std > previous);
    previous = m.std;
  }
  const auto one_variable = field(1e9);
  const stats::Moments m = stats::moments(one_variable.data(), n);
  const std::size_t e_count = c.elements.count;
  std::vector<double> mu(e_count, 0.22), plus(e_count, 0.22 + 1e-6);
  const double slope = (surface_hook_loads(*model, c, 1, plus)[0] - surface_hook_loads(*model, c, 1, mu)[0]) / 1e-6;
  CHECK(std::fabs(m.std - 0.02 * slope) < 4.0 * m.std_stderr + 0.002 * m.std);  // linearisation error ~0.1 %
}

}  // namespace
