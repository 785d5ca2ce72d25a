// [sdof] The central-difference stick-slip integrator against an independent RK4 integration with events
// located by bisection; the deterministic reference cycle; and the trends of R with rotary speed and WOB
// (Figs 4.17, 4.19).
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "engines/stick_slip/block_simulation.hpp"
#include "engines/stick_slip/reference_cycle.hpp"
#include "sdof_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;
using drillsim::sdof::BlockSimulation;
using drillsim::sdof::NoiseSource;

constexpr double forcing_period = 2.0 * 3.14159265358979323846 / 1.2;

struct Logged {
  std::vector<double> times, positions;
  std::vector<bool> entering;
};

Logged integrate(const drillsim::sdof::SdofSystem& s, double dt, double t_end) {
  BlockSimulation run(s, NoiseSource{}, 0, 1, nullptr, dt, 0.0, 64);
  run.start_in_slip(0, s.leave_position(s.f_s), s.stick_speed, 1, false);
  REQUIRE(run.initialise());
  REQUIRE(run.advance(static_cast<std::uint64_t>(std::ceil(t_end / dt))));
  Logged out;
  const auto& contact = run.contact();
  for (std::size_t k = 0; k < contact.logged(0); ++k) {
    out.times.push_back(contact.log_times(0)[k]);
    out.positions.push_back(contact.log_positions(0)[k]);
    out.entering.push_back(contact.log_kinds(0)[k] < 0);
  }
  CHECK(run.event_limit_hits() == 0);
  return out;
}

struct Errors {
  double time = 0.0, position = 0.0;
};

Errors worst_errors(const Logged& cd, const std::vector<Event>& rk) {
  REQUIRE(cd.times.size() >= 8);
  REQUIRE(rk.size() >= cd.times.size());
  Errors worst;
  for (std::size_t k = 0; k < cd.times.size(); ++k) {
    REQUIRE(cd.entering[k] == rk[k].entering);
    worst.time = std::max(worst.time, std::abs(cd.times[k] - rk[k].time));
    worst.position = std::max(worst.position, std::abs(cd.positions[k] - rk[k].x));
  }
  return worst;
}

drillsim::sdof::ReferenceCycle cycle_of(const Components& c, double dt = 0.01) {
  drillsim::sdof::CycleSearch search;
  search.dt = dt;
  return drillsim::sdof::find_reference_cycle(*c.system, search);
}

}  // namespace

TEST_CASE("stick-slip transitions equal an RK4 integration with event location, to O(dt^2)", "[sdof]") {
  const Components base = base_case();
  const auto& s = *base.system;
  const double t_end = 5.0 * forcing_period;  // five cycles, eleven transitions, from the text's leave point
  // RK4 at h = 1e-3 is ~1e-12 accurate here: the exact transitions.
  const std::vector<Event> rk = reference_for(s).run(0.0, t_end + 2.0, 1e-3);
  REQUIRE(rk.size() >= 10);
  CHECK(rk[0].entering);
  CHECK_FALSE(rk[1].entering);

  const double steps[] = {0.02, 0.01, 0.005};
  Errors e[3];
  for (int k = 0; k < 3; ++k) e[k] = worst_errors(integrate(s, steps[k], t_end), rk);
  INFO("worst transition-time errors at dt = 0.02, 0.01, 0.005: " << e[0].time << ", " << e[1].time << ", "
                                                                  << e[2].time);
  // Second order: error / dt^2 is the same constant (0.076 in this case) at every step, so halving dt divides
  // the error by 4. Leaves are exact given the entry (stick is x' = omega~); entries are located by the cubic
  // through both ends' speeds and accelerations, so the integrator's O(dt^2) is all that is left.
  for (int k = 0; k < 2; ++k) {
    CHECK(e[k].time / e[k + 1].time == Approx(4.0).margin(0.2));
    CHECK(e[k].position / e[k + 1].position == Approx(4.0).margin(0.4));
  }
  CHECK(e[1].time / (0.01 * 0.01) < 0.1);
}

TEST_CASE("deterministic base cycle: locked to the harmonic period, R = 0.275", "[sdof]") {
  const Components base = base_case();
  const auto& s = *base.system;
  const auto cycle = cycle_of(base);
  REQUIRE(cycle.has_stick);  // stick exists at 75 RPM
  CHECK(cycle.multiplicity == 1);
  CHECK(cycle.period == Approx(forcing_period).epsilon(1e-6));
  // The RK4 reference, run long enough to lock: slip 3.796053, stick 1.439935 (docs/stick-slip.md).
  const std::vector<Event> rk = reference_for(s).run(0.0, 60.0 * forcing_period, 1e-3);
  const std::size_t last = rk.size() - 1;
  const std::size_t leave = rk[last].entering ? last - 1 : last;  // last leave
  const double rk_slip = rk[leave - 1].time - rk[leave - 2].time, rk_stick = rk[leave].time - rk[leave - 1].time;
  CHECK(rk_slip == Approx(3.796053).margin(1e-6));
  CHECK(rk_stick == Approx(1.439935).margin(1e-6));
  CHECK(cycle.slip_duration == Approx(rk_slip).margin(1e-4));  // O(dt^2) at dt = 0.01
  CHECK(cycle.stick_duration == Approx(rk_stick).margin(1e-4));
  CHECK(cycle.entry_x == Approx(rk[leave - 1].x).margin(1e-4));
  CHECK(cycle.leave_x == Approx(s.f1 - s.c * s.stick_speed).epsilon(1e-12));  // eq 4.23
  CHECK(cycle.stick_ratio == Approx(rk_stick / (rk_slip + rk_stick)).margin(1e-4));
  CHECK(cycle.stick_ratio == Approx(0.27501).margin(1e-4));
  for (double x : cycle.entry_positions) CHECK(x == Approx(cycle.entry_x).margin(1e-6));  // period one
}

TEST_CASE("deterministic R falls with rotary speed and grows with WOB (Figs 4.17, 4.19)", "[sdof]") {
  // Rotary speed, WOB 200 kN (Fig 4.17). Over 50-80 RPM R falls; stick vanishes before 90 RPM. (Below
  // 50 RPM this model's R rises with RPM: 0.26 at 30, 0.42 at 40 -- see docs/stick-slip.md.)
  double previous = 1.0;
  for (double rpm : {50.0, 60.0, 70.0, 75.0, 80.0}) {
    const auto cycle = cycle_of(base_case({{"top_speed_rpm", rpm}}));
    INFO("RPM " << rpm);
    REQUIRE(cycle.has_stick);
    CHECK(cycle.long_run_stick_ratio < previous);
    previous = cycle.long_run_stick_ratio;
  }
  const auto fast = cycle_of(base_case({{"top_speed_rpm", 90.0}}));
  CHECK_FALSE(fast.has_stick);
  CHECK(fast.long_run_stick_ratio == 0.0);
  // WOB at 30 RPM (Fig 4.19): R grows from 40 to 100 kN.
  previous = 0.0;
  for (double wob : {40e3, 60e3, 80e3, 100e3}) {
    const auto cycle = cycle_of(base_case({{"top_speed_rpm", 30.0}, {"weight_on_bit", wob}}));
    INFO("WOB " << wob);
    REQUIRE(cycle.has_stick);
    CHECK(cycle.long_run_stick_ratio > previous);
    previous = cycle.long_run_stick_ratio;
  }
}
