// [sdof] The shared stick/slip state machine (drillsim/stick_slip.hpp): event location, the arming rule, the
// transition log and the cycle statistics (eq 4.40).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <drillsim/stick_slip.hpp>
#include <vector>

namespace ss = drillsim::stick_slip;

TEST_CASE("slip detector: band entry at |u| = e, only when armed; reversal at u = 0", "[sdof]") {
  const double e = 0.01;
  // Armed, speed falls from 0.05 to 0.0 through e: linear location at (0.05 - 0.01) / 0.05 = 0.8.
  ss::Located at = ss::locate_in_slip(0.05, 0.0, 1, true, e);
  CHECK(at.event == ss::Event::reach_band);
  CHECK(at.fraction == Approx(0.8).epsilon(1e-14));
  // A step that jumps over the whole band meets the level e first.
  at = ss::locate_in_slip(0.05, -0.05, 1, true, e);
  CHECK(at.event == ss::Event::reach_band);
  CHECK(at.fraction == Approx(0.4).epsilon(1e-14));
  // Not armed (just left stick, |u| has not exceeded e yet): no entry, even inside the band.
  CHECK(ss::locate_in_slip(0.0, 0.005, 1, false, e).event == ss::Event::none);
  // Not armed and u changes sign: reversal, located at the zero.
  at = ss::locate_in_slip(0.004, -0.012, 1, false, e);
  CHECK(at.event == ss::Event::reverse);
  CHECK(at.fraction == Approx(0.25).epsilon(1e-14));
  CHECK(at.direction == -1);
  // Backward slip (direction -1) mirrors it.
  at = ss::locate_in_slip(-0.05, 0.0, -1, true, e);
  CHECK(at.event == ss::Event::reach_band);
  CHECK(at.fraction == Approx(0.8).epsilon(1e-14));
  CHECK(ss::locate_in_slip(0.05, 0.02, 1, true, e).event == ss::Event::none);
}

TEST_CASE("stick detector: leave where |r| reaches the capacity, with the direction of r", "[sdof]") {
  ss::Located at = ss::locate_in_stick(0.9, 1.1, 1.0, 1.0);  // r - s: -0.1 -> 0.1, crosses at 0.5
  CHECK(at.event == ss::Event::leave_stick);
  CHECK(at.fraction == Approx(0.5).epsilon(1e-14));
  CHECK(at.direction == 1);
  at = ss::locate_in_stick(-0.5, -1.5, 1.0, 0.8);  // -r - s: -0.5 -> 0.7, crosses at 0.5 / 1.2
  CHECK(at.event == ss::Event::leave_stick);
  CHECK(at.fraction == Approx(0.5 / 1.2).epsilon(1e-14));
  CHECK(at.direction == -1);
  CHECK(ss::locate_in_stick(0.5, 0.99, 1.0, 1.0).event == ss::Event::none);
  CHECK(ss::holds(0.99, 1.0));
  CHECK(ss::holds(-1.0, 1.0));
  CHECK_FALSE(ss::holds(1.01, 1.0));
}

TEST_CASE("Hermite interpolation is exact for cubics; refined crossings for cubic event functions", "[sdof]") {
  const auto p = [](double t) { return 1.0 - 2.0 * t + 0.5 * t * t * t; };
  const auto dp = [](double t) { return -2.0 + 1.5 * t * t; };
  const double h = 0.3, t0 = 0.4;
  for (double f : {0.0, 0.2, 0.5, 0.9, 1.0})
    CHECK(ss::hermite(p(t0), dp(t0), p(t0 + h), dp(t0 + h), h, f) == Approx(p(t0 + f * h)).epsilon(1e-14));
  // g(f) = 0.2 - f + 0.3 f^3 on [0, 1]: linear location 0.2 / 0.7 = 0.286, root 0.2025
  const auto g = [](double f) { return 0.2 - f + 0.3 * f * f * f; };
  const auto dg = [](double f) { return -1.0 + 0.9 * f * f; };
  const double linear = g(0.0) / (g(0.0) - g(1.0));
  const double refined = ss::refine_crossing(g(0.0), g(1.0), dg(0.0), dg(1.0), linear);
  CHECK(std::abs(g(refined)) < 1e-14);
  CHECK(std::abs(linear - refined) > 0.08);  // the linear guess is far off; the cubic is exact here
}

TEST_CASE("contact block: transitions, arming and the log", "[sdof]") {
  ss::ContactBlock block(2, 0.01, 3);
  block.start_in_stick(0);
  block.start_in_slip(1, 1, true);
  CHECK(block.sticking(0));
  CHECK_FALSE(block.sticking(1));
  CHECK(block.sticking_flags()[0] == 1);
  block.leave_stick(0, 1.0, 2.5, 1);
  CHECK_FALSE(block.sticking(0));
  CHECK_FALSE(block.armed(0));  // must exceed e before it can stick again
  block.track(0, 0.005);
  CHECK_FALSE(block.armed(0));
  block.track(0, 0.02);
  CHECK(block.armed(0));
  block.enter_stick(0, 4.0, 2.0);
  block.leave_stick(0, 5.5, 2.6, 1);
  block.enter_stick(0, 9.0, 2.1);  // fourth transition: counted, not stored (capacity 3)
  CHECK(block.transition_count(0) == 4);
  CHECK(block.logged(0) == 3);
  CHECK(block.log_times(0)[1] == 4.0);
  CHECK(block.log_positions(0)[1] == 2.0);
  CHECK(block.log_kinds(0)[0] == static_cast<std::int8_t>(ss::Transition::leave_stick));
  CHECK(block.log_kinds(0)[1] == static_cast<std::int8_t>(ss::Transition::enter_stick));
  block.reverse(1);
  CHECK(block.direction(1) == -1);
  CHECK_FALSE(block.armed(1));
  CHECK(block.logged(1) == 0);
}

TEST_CASE("cycle statistics: period, first passage, R = stick / period (eq 4.40)", "[sdof]") {
  // Starts stuck at 0, leaves at 1, enters at 4, leaves at 5, enters at 8, leaves at 9, enters at 12; ends at 13.
  const std::vector<double> t{1, 4, 5, 8, 9, 12};
  const std::vector<std::int8_t> k{1, -1, 1, -1, 1, -1};
  const ss::CycleSummary c = ss::summarize_cycles(t.data(), k.data(), t.size(), true, 0.0, 13.0);
  CHECK(c.leaves == 3);
  CHECK(c.entries == 3);
  CHECK(c.complete_cycles == 2);
  CHECK(c.first_leave == 1.0);
  CHECK(c.first_entry == 4.0);
  CHECK(c.first_slip_duration == 3.0);
  CHECK(c.first_stick_duration == 1.0);
  CHECK(c.first_period == 4.0);
  CHECK(c.mean_period == 4.0);
  CHECK(c.stick_ratio == Approx(0.25).epsilon(1e-15));                  // over [1, 9]: stick 4-5 and 8-9
  CHECK(c.stick_time == Approx(1.0 + 1.0 + 1.0 + 1.0).epsilon(1e-15));  // 0-1, 4-5, 8-9, 12-13
  // A sample that never sticks: R = 0; one that never leaves: R = 1.
  const ss::CycleSummary never = ss::summarize_cycles(nullptr, nullptr, 0, false, 0.0, 10.0);
  CHECK(never.stick_ratio == 0.0);
  CHECK(std::isnan(never.first_period));
  const ss::CycleSummary stuck = ss::summarize_cycles(nullptr, nullptr, 0, true, 0.0, 10.0);
  CHECK(stuck.stick_ratio == 1.0);
}

TEST_CASE("a growing transition log keeps every transition of every sample (no silent truncation)", "[sdof]") {
  // Capacity 2 per sample, 37 transitions on sample 1 and 5 on sample 0, interleaved: the log must grow (several
  // doublings, each re-laying out both samples) and keep both samples' entries in order.
  ss::ContactBlock block(2, 0.01, 2, ss::LogGrowth::grow);
  block.start_in_stick(0);
  block.start_in_stick(1);
  for (int k = 0; k < 37; ++k) {
    const double t = static_cast<double>(k);
    if (k % 2 == 0)
      block.leave_stick(1, t, 10.0 + t, 1);
    else
      block.enter_stick(1, t, 10.0 + t);
    if (k < 5) {
      if (k % 2 == 0)
        block.leave_stick(0, 100.0 + t, -t, 1);
      else
        block.enter_stick(0, 100.0 + t, -t);
    }
  }
  REQUIRE(block.transition_count(1) == 37);
  REQUIRE(block.logged(1) == 37);
  REQUIRE(block.logged(0) == 5);
  CHECK(block.log_capacity() >= 37);
  for (std::size_t k = 0; k < 37; ++k) {
    CHECK(block.log_times(1)[k] == static_cast<double>(k));
    CHECK(block.log_positions(1)[k] == 10.0 + static_cast<double>(k));
    CHECK(block.log_kinds(1)[k] ==
          static_cast<std::int8_t>(k % 2 == 0 ? ss::Transition::leave_stick : ss::Transition::enter_stick));
  }
  for (std::size_t k = 0; k < 5; ++k) CHECK(block.log_times(0)[k] == 100.0 + static_cast<double>(k));
  // The cycle reader sees all of them: 19 leaves, 18 entries.
  const ss::CycleSummary c =
      ss::summarize_cycles(block.log_times(1), block.log_kinds(1), block.logged(1), true, 0.0, 40.0);
  CHECK(c.leaves == 19);
  CHECK(c.entries == 18);
}
