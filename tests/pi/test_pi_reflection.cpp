// [pi] Options::reflect_unheld: where the stick line cannot hold the bit (x >= release_position, seed eq 4.21), a
// path reaching the line slips through and the reversed friction (eq 4.8) pushes it back at once, so the line is a
// reflecting boundary there. The engine reflects the kernel's part above the line about it (method of images):
// for a driftless speed the end speed is then exactly the reflected Brownian motion's, |N(0, G tau)| below the line
// (the line itself, not the band's lower edge, at which the Monte Carlo solver's sample would not reverse).
#include <catch2/catch.hpp>
#include <cmath>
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
