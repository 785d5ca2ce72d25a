// One stick-rule step of the rigid rotor J w' = T0 - F_N r mu sgn w + xi with a Coulomb contact (F_N r = 1 N m,
// mu_s = 0.6, mu_k = 0.5) and a white noise of diffusion G = 2 pi S0 / J^2 at the rotor, for the stick-line tests
// (test_stick_line_crossings.cpp, test_stick_reflection.cpp): the per-sample end speeds and stick states.
#pragma once

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <drillsim/random.hpp>
#include <drillsim/sdk.hpp>
#include <vector>

#include "engines/model/contact_events.hpp"
#include "engines/model/model_system.hpp"
#include "support/plugin_fixture.hpp"

namespace drillsim::test {

struct RigidRotorStep {
  double inertia = 2.0, applied_torque = 0.1, tolerance = 0.01, diffusion = 0.25, dt = 0.01, start_speed = 0.0;
  bool crossings = false;
  model_mc::Scheme scheme = model_mc::Scheme::heun;
  std::uint64_t seed = 20261225, noise_stream = 3, crossing_stream = 4;
};

struct RigidRotorRun {
  std::vector<double> speed;        // samples: w at the step's end
  std::vector<std::uint8_t> stuck;  // samples
  std::uint64_t bridge_entries = 0;
};

/// One step of `samples` samples from w0 = p.start_speed (0: stuck), in blocks of `block` samples.
inline RigidRotorRun rigid_rotor_step(const RigidRotorStep& p, std::size_t samples, std::size_t block) {
  constexpr double pi = 3.141592653589793238462643383279502884;
  auto friction = make_plugin<FrictionLaw>(
      "coulomb", {{"static_coefficient", 0.6}, {"kinetic_coefficient", 0.5}, {"stick_tolerance", p.tolerance}});
  auto rotor = make_plugin<ElementModel>(
      "rigid_rotor",
      {{"inertia", p.inertia}, {"damping", 0.0}, {"applied_torque", p.applied_torque}, {"normal_force", 1.0}});
  model_mc::ModelSystem system;
  REQUIRE(model_mc::make_system(*rotor, friction.get(), system));
  model_mc::StickRule rule;
  REQUIRE(model_mc::make_stick_rule(system, rule));
  const double S0 = p.diffusion * p.inertia * p.inertia / (2.0 * pi);
  if (p.crossings) REQUIRE(model_mc::set_stick_line_crossings(system, S0, p.seed, p.crossing_stream, rule) == 1);
  REQUIRE((p.crossings ? rule.crossing_diffusion.at(0) : p.diffusion) == Approx(p.diffusion).epsilon(1e-14));
  const double amplitude = std::sqrt(2.0 * pi * S0 / p.dt);  // xi = sqrt(2 pi S0 / dt) U
  RigidRotorRun out;
  for (std::size_t first = 0; first < samples; first += block) {
    const std::size_t count = std::min(block, samples - first);
    std::vector<double> v(count, p.start_speed), xi(count);
    model_mc::StickBlock sticks;
    model_mc::start_stick(system, rule, count, v.data(), 4, sticks);
    sticks.first_sample = first;
    standard_normals_across_samples({p.seed, p.noise_stream, first, 0}, count, xi.data());
    for (double& value : xi) value *= amplitude;
    model_mc::Workspace work;
    REQUIRE(model_mc::step_with_stick(system, rule, model_mc::builtin_stepper(p.scheme), count, 0.0, p.dt, nullptr,
                                      v.data(), xi.data(), {}, sticks, work, 0));
    for (std::size_t i = 0; i < count; ++i) {
      out.stuck.push_back(sticks.contacts[0].sticking(i) ? 1 : 0);
      out.bridge_entries += sticks.crossing_entries[i];
    }
    out.speed.insert(out.speed.end(), v.begin(), v.end());
  }
  return out;
}

}  // namespace drillsim::test
