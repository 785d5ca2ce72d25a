// [pi] Options::reflect_unheld: where the stick line cannot hold the bit (x >= release_position, seed eq 4.21), a
// path reaching the line slips through and the reversed friction (eq 4.8) pushes it back at once, so the line is a
// reflecting boundary there. The engine reflects the kernel's part above the line about it (method of images):
// for a driftless speed the end speed is then exactly the reflected Brownian motion's, |N(0, G tau)| below the line
// (the line itself, not the band's lower edge, at which the Monte Carlo solver's sample would not reverse).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "pi/pi_test_support.hpp"

namespace {

using namespace drillsim::test::pi;

engine::StepReport one_step_from_line(bool reflect, double release, engine::Options::Kernel kernel,
                                      engine::Gaussian* moments = nullptr) {
  const double G = 0.04, tau = 0.5;
  const ConstantAcceleration system(0.0, G);
  const engine::Grid grid(engine::GridSpec{-0.3, 0.3, 40, -0.8, 0.0, 64, 4});
  engine::StickLine line;
  line.velocity = 0.0;
  line.entry_velocity =
      -0.025;  // a band (two cells) below the line: where the line cannot hold, it is slip up to the line
  line.release_position = release;
  engine::Options options;
  options.truncation = 8.0;  // far tails kept, so the images' moments are the exact ones to quadrature error
  options.moment_matched = false;
  options.reflect_unheld = reflect;
  options.kernel = kernel;
  engine::PathIntegrator pi(system, grid, line, options);
  pi.start_point(0.0, 0.0, 0.0);
  const engine::StepReport report = pi.step(tau);
  if (moments != nullptr) *moments = pi.density_moments();
  return report;
}

}  // namespace

TEST_CASE("reflection where the line cannot hold: the speed is the reflected Brownian motion", "[pi]") {
  const double G = 0.04, tau = 0.5, s2 = G * tau;
  engine::Gaussian m;
  const engine::StepReport r = one_step_from_line(true, -1.0, engine::Options::Kernel::windowed, &m);
  CHECK(r.line_mass + r.stick_mass < 1e-15);  // nothing dragged onto the line
  CHECK(std::abs(r.total - 1.0) < 1e-13);     // conserved
  // Half-normal below the line: mean -sqrt(2 G tau / pi), variance G tau (1 - 2 / pi).
  CHECK(m.mean_v == Approx(-std::sqrt(2.0 * s2 / std::numbers::pi)).epsilon(1e-4));
  CHECK(m.var_v == Approx(s2 * (1.0 - 2.0 / std::numbers::pi)).epsilon(1e-3));
  // Without the reflection the kernel's part above the band's edge is dragged onto the line (the seed's Fig 4.5
  // drag) and re-released.
  const engine::StepReport dragged = one_step_from_line(false, -1.0, engine::Options::Kernel::windowed);
  CHECK(dragged.line_mass == Approx(normal_cdf(0.025 / std::sqrt(s2))).epsilon(1e-6));
}

TEST_CASE("reflection: the windowed and all-pairs kernels agree; a line that holds is unchanged", "[pi]") {
  engine::Gaussian windowed, all;
  const engine::StepReport a = one_step_from_line(true, -1.0, engine::Options::Kernel::windowed, &windowed);
  const engine::StepReport b = one_step_from_line(true, -1.0, engine::Options::Kernel::all_pairs, &all);
  CHECK(a.density_mass == Approx(b.density_mass).epsilon(1e-12));
  CHECK(windowed.mean_v == Approx(all.mean_v).epsilon(1e-12));
  CHECK(windowed.var_v == Approx(all.var_v).epsilon(1e-12));
  // Release beyond the grid: the line holds everywhere, so the option must not change a bit.
  const engine::StepReport held_on = one_step_from_line(true, 1.0, engine::Options::Kernel::windowed);
  const engine::StepReport held_off = one_step_from_line(false, 1.0, engine::Options::Kernel::windowed);
  CHECK(held_on.stick_mass == held_off.stick_mass);
  CHECK(held_on.density_mass == held_off.density_mass);
}

namespace {

// The Monte Carlo solver's reflection with the pause (block_simulation reflect_at_zero, docs/path-integration.md
// 2.2) for a driftless speed from s0 above u = 0 over one step of variance s2: the free end s ~ N(s0, s2), the
// bridge's minimum m from P(m < y) = exp(-2 (s0 - y)(s - y) / s2) by one uniform, the push L = max(0, -m) and the
// end max(0, s + L - kappa L). Its expectation by a midpoint rule over (s, U), independently of the images.
struct PausedEnd {
  double on_line = 0.0;  // P(end = 0): clipped onto the line
  double mean = 0.0;     // E[end]
  double second = 0.0;   // E[end^2]
};

// With a constant drift the free end is N(s0 + m, s2) (m the drift's share of the mean end) and the bridge's
// minimum keeps its law (the drift's likelihood ratio depends on the ends only).
PausedEnd paused_reflection(double s0, double s2, double kappa, double m = 0.0) {
  const double sigma = std::sqrt(s2);
  const int ns = 3000, nu = 1500;
  const double lo = s0 + m - 9.0 * sigma, hi = s0 + m + 9.0 * sigma, ds = (hi - lo) / ns;
  PausedEnd r;
  double weight_sum = 0.0;
  for (int i = 0; i < ns; ++i) {
    const double s = lo + (i + 0.5) * ds;
    const double w = std::exp(-0.5 * (s - s0 - m) * (s - s0 - m) / s2) * ds / std::sqrt(2.0 * std::numbers::pi * s2);
    weight_sum += w;
    for (int j = 0; j < nu; ++j) {
      const double u = (j + 0.5) / nu;
      const double minimum = 0.5 * (s0 + s - std::sqrt((s - s0) * (s - s0) - 2.0 * s2 * std::log(u)));
      const double push = std::max(0.0, -minimum);
      const double end = minimum < 0.0 ? std::max(0.0, s + push - kappa * push) : s;
      if (end == 0.0) r.on_line += w / nu;
      r.mean += w * end / nu;
      r.second += w * end * end / nu;
    }
  }
  r.on_line /= weight_sum;
  r.mean /= weight_sum;
  r.second /= weight_sum;
  return r;
}

engine::StepReport one_paused_step(double s0, double kappa, engine::Options::Kernel kernel, engine::Gaussian& m) {
  const double G = 0.04, tau = 0.5;
  const ConstantAcceleration system(0.0, G);
  const engine::Grid grid(engine::GridSpec{-0.3, 0.3, 40, -0.8, 0.0, 64, 4});
  engine::StickLine line;
  line.velocity = 0.0;
  line.entry_velocity = -0.025;
  line.release_position = -1.0;  // the line cannot hold anywhere: it reflects
  engine::Options options;
  options.truncation = 8.0;
  options.moment_matched = false;
  options.reflect_unheld = true;
  options.kernel = kernel;
  if (kappa == kappa) options.reflection_pause = [kappa](double, double) { return kappa; };
  engine::PathIntegrator pi(system, grid, line, options);
  pi.start_point(0.0, -s0, 0.0);
  const engine::StepReport report = pi.step(tau);
  m = pi.density_moments();
  return report;
}

}  // namespace

TEST_CASE("reflection pause: one step equals the Monte Carlo's reflection with the pause (eqs 4.8, 4.21)", "[pi]") {
  const double s2 = 0.04 * 0.5, kappa = 0.3;
  for (const double s0 : {0.0, 0.1}) {
    const PausedEnd expected = paused_reflection(s0, s2, kappa);
    for (const auto kernel : {engine::Options::Kernel::windowed, engine::Options::Kernel::all_pairs}) {
      engine::Gaussian m;
      const engine::StepReport r = one_paused_step(s0, kappa, kernel, m);
      INFO("s0 = " << s0 << ", all pairs: " << (kernel == engine::Options::Kernel::all_pairs));
      CHECK(std::abs(r.total - 1.0) < 1e-13);  // conserved
      // Clipped onto the line (released there: it cannot hold): kappa / (1 + kappa) of the touched paths.
      CHECK(r.line_mass == Approx(expected.on_line).epsilon(2e-3));
      // The slip density's moments of the speed along the slip direction s = -v (the line's own mass has s = 0).
      const double mean_s = -m.mean_v * r.density_mass, second_s = (m.var_v + m.mean_v * m.mean_v) * r.density_mass;
      CHECK(mean_s == Approx(expected.mean).epsilon(2e-4));
      CHECK(second_s == Approx(expected.second).epsilon(1e-3));
    }
  }
  // Without the pause (the pure reflection, kappa -> 0) nothing reaches the line and the mean end is larger by
  // about kappa E[L]: the test above would fail.
  engine::Gaussian m;
  const PausedEnd expected = paused_reflection(0.1, s2, kappa);
  const engine::StepReport pure =
      one_paused_step(0.1, std::numeric_limits<double>::quiet_NaN(), engine::Options::Kernel::windowed, m);
  CHECK(pure.line_mass < 1e-15);
  CHECK(-m.mean_v * pure.density_mass > expected.mean * 1.02);
}

namespace {

// One step of a speed with the constant drift a (m = -a tau along the slip direction s = -v) from s0 below a line
// that cannot hold anywhere, on a grid deep enough for the drifted kernel.
engine::StepReport one_drifted_step(double s0, double a, double kappa, bool drift_aware, engine::Options::Kernel kernel,
                                    engine::Gaussian& m) {
  const double G = 0.04, tau = 0.5;
  const ConstantAcceleration system(a, G);
  const engine::Grid grid(engine::GridSpec{-0.7, 0.5, 48, -1.6, 0.0, 128, 4});
  engine::StickLine line;
  line.velocity = 0.0;
  line.entry_velocity = -0.025;
  line.release_position = -1.0;
  engine::Options options;
  options.truncation = 8.0;
  options.moment_matched = false;
  options.reflect_unheld = true;
  options.reflection_drift = drift_aware;
  options.kernel = kernel;
  if (kappa > 0.0) options.reflection_pause = [kappa](double, double) { return kappa; };
  engine::PathIntegrator pi(system, grid, line, options);
  pi.start_point(0.0, -s0, 0.0);
  const engine::StepReport report = pi.step(tau);
  m = pi.density_moments();
  CHECK(pi.reflection_fallbacks() == 0);
  return report;
}

}  // namespace

TEST_CASE("reflection with drift: one step equals the Monte Carlo's reflection of the drifted speed (eq 4.22)",
          "[pi]") {
  // The exact reflected transition with the drift and the pause (docs/path-integration.md 6.4) against the Monte
  // Carlo solver's map integrated by the midpoint rule: the drift away from the line (a < 0) and towards it, from
  // the line and from below it, with and without the pause.
  const double s2 = 0.04 * 0.5, tau = 0.5;
  struct Case {
    double s0, a, kappa;
  };
  for (const Case c : {Case{0.0, -0.4, 0.3}, Case{0.0, -0.4, 0.0}, Case{0.1, -0.2, 0.2}, Case{0.05, 0.2, 0.3}}) {
    const PausedEnd expected = paused_reflection(c.s0, s2, c.kappa, -c.a * tau);
    for (const auto kernel : {engine::Options::Kernel::windowed, engine::Options::Kernel::all_pairs}) {
      engine::Gaussian m;
      const engine::StepReport r = one_drifted_step(c.s0, c.a, c.kappa, true, kernel, m);
      INFO("s0 = " << c.s0 << ", a = " << c.a << ", kappa = " << c.kappa
                   << ", all pairs: " << (kernel == engine::Options::Kernel::all_pairs));
      CHECK(std::abs(r.total - 1.0) < 1e-13);
      CHECK(r.outflow < 1e-12);
      CHECK(r.line_mass == Approx(expected.on_line).margin(2e-4));
      const double mean_s = -m.mean_v * r.density_mass, second_s = (m.var_v + m.mean_v * m.mean_v) * r.density_mass;
      CHECK(mean_s == Approx(expected.mean).epsilon(2e-4));
      CHECK(second_s == Approx(expected.second).epsilon(1e-3));
    }
    // The mirror image about the line (the drift term dropped) misses the mean by more than the tolerance.
    engine::Gaussian image;
    const engine::StepReport r = one_drifted_step(c.s0, c.a, c.kappa, false, engine::Options::Kernel::windowed, image);
    INFO("mirror image: s0 = " << c.s0 << ", a = " << c.a << ", kappa = " << c.kappa);
    CHECK(std::abs(-image.mean_v * r.density_mass - expected.mean) > 1e-3 * expected.mean);
  }
}
