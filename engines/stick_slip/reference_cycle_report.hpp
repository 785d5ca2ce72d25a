// The deterministic reference cycle's summary keys and tables, written alike by the chapter-4 Monte Carlo
// (stick_slip_monte_carlo) and by the general solvers that take its cycle (engines/model/reference_cycle_keys.hpp):
// deterministic.* (period, slip and stick durations, leave and entry x, leave phase, R of eq 4.40, the bifurcation
// points of Figs 4.14-4.16, the cycle's severity) and the tables deterministic/bifurcation, deterministic/cycle
// (Fig 4.6) and deterministic/marked_points (t0..t13 on the cycle).
#pragma once

#include <cstddef>
#include <drillsim/sdk.hpp>

#include "reference_cycle.hpp"
#include "sdof_system.hpp"

namespace drillsim::sdof {

/// The marked instants on the cycle: t0 = t1 - delta and t_k = t0 + k delta, each delta in steps_per_interval steps
/// of marked_dt (dimensionless); unused without stick.
struct CycleMarks {
  double marked_dt = 0.0;
  double delta = 0.0;
  std::size_t steps_per_interval = 0;
  std::size_t marked_points = 14;       // t0..t13 (seed section 4.6)
  std::size_t bifurcation_points = 16;  // strobe and entry points written (a fixed count, for sweep columns)
};

void write_reference_cycle(const SdofSystem& system, const ReferenceCycle& cycle, const CycleMarks& marks,
                           ResultSink& results);

}  // namespace drillsim::sdof
