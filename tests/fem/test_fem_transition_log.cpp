// [fem] The torsional solver's stick/slip transition log grows instead of dropping transitions (issue 13 item 6):
// a run whose log starts far too small gives the same cycle statistics as one whose log never fills.
#include <catch2/catch.hpp>
#include <cstdint>
#include <map>
#include <string>

#include "fem/fem_test_support.hpp"

namespace {

using namespace drillsim::test::fem;
using drillsim::Value;

/// The seed's string at 10 rad/s, deterministic, 40 s analysed over the second half (about 10 stick-slip cycles,
/// some 20-30 transitions), with a transition log of `capacity` entries per sample to start with.
std::unique_ptr<Context> logged_run(std::int64_t capacity) {
  auto c = seed_context({{"top_speed", 10.0}}, "central_difference", -1.0);
  run_solver(*c, {{"samples", std::int64_t{1}},
                  {"dt", 2e-4},
                  {"duration", 40.0},
                  {"output_interval", 0.01},
                  {"analysis_start", 20.0},
                  {"leave_reference_time", 30.0},
                  {"density_start", 30.0},
                  {"density_end", 40.0},
                  {"transition_log_capacity", capacity}});
  return c;
}

}  // namespace

TEST_CASE("torsional Monte Carlo: a transition log smaller than the run's transitions grows (no truncation)", "[fem]") {
  auto small = logged_run(16);  // the schema's minimum; the run has more transitions than this
  auto large = logged_run(4096);
  const Sink &s = small->sink, &l = large->sink;
  CAPTURE(s.scalars);
  // The run must really overflow 16 entries, or the comparison below proves nothing.
  const auto& table = l.find_table("deterministic_transitions");
  REQUIRE(table.columns.front().values.size() > 16);
  // With the old fixed log (later transitions counted, not stored) the stick fraction, the slip count and the
  // representative instants came from the first 16 transitions only; the growing log gives the same bits.
  for (const char* key : {"stick_fraction", "leave_stick_count", "main_slip_count", "leave_stick_time_s",
                          "enter_stick_time_s", "slip_duration_s", "period_s"}) {
    INFO(key);
    CHECK(s.at(key) == l.at(key));
  }
  CHECK(small->warnings.empty());
}
