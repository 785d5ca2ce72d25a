// The deterministic stick-slip cycle (no noise, nominal mu1) that defines the marked instants t0..t13 of the
// slip stage (docs/stick-slip.md section 4) and the deterministic results (Fig 4.6, the R curves of
// Figs 4.17, 4.19, 4.21, 4.23 and the bifurcation data of Figs 4.14-4.16).
//
// Found by integrating from the leave point x0 = f1 - c omega~ (eq 4.23) until the harmonic phase at leaving
// and the entry position repeat with some multiplicity p = 1..4 (period-p orbits, e.g. the two-period motion
// of Fig 4.15b), or until `max_periods` forcing periods have passed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sdof_system.hpp"

namespace drillsim::sdof {

struct CycleSearch {
  double dt = 0.01;              // dimensionless step
  std::size_t min_periods = 20;  // forcing periods before convergence is tested
  std::size_t max_periods = 400;
  std::size_t bifurcation_points = 16;  // entries / strobe points kept for the bifurcation diagram
};

struct ReferenceCycle {
  bool has_stick = false;  // stick-slip persists (at least two leaves in the settled window)
  int multiplicity = 0;    // p of a converged period-p orbit, 0 if not converged (or no stick)
  std::size_t simulated_periods = 0;
  // Last complete cycle, dimensionless absolute times: leave -> entry -> next leave.
  double leave_time = 0.0, entry_time = 0.0, next_leave_time = 0.0;
  double leave_x = 0.0, entry_x = 0.0;
  double slip_duration = 0.0, stick_duration = 0.0, period = 0.0, stick_ratio = 0.0;
  double leave_phase = 0.0;  // omega_1 t_L mod 2 pi
  // State at the end of the search (to continue a run without stick on its attractor).
  double end_time = 0.0, end_x = 0.0, end_v = 0.0;
  bool end_sticking = false;
  int end_direction = 1;
  // The settled motion over bifurcation_points forcing periods after the search (bifurcation, Fig 4.14b):
  std::vector<double> entry_positions;     // x at each stick entry in that window
  std::vector<double> strobe_x, strobe_v;  // state at each forcing period (stroboscopic section)
  /// R over the settled window (whole cycles; the stick fraction without them): the deterministic R curves.
  double long_run_stick_ratio = 0.0;
};

/// Throws std::runtime_error if the integration fails.
ReferenceCycle find_reference_cycle(const SdofSystem& system, const CycleSearch& search);

/// The trajectory of one period of the reference cycle from its leave point (the phase plane of Fig 4.6).
struct Trace {
  std::vector<double> time, x, v;
  std::vector<double> sticking;
};
Trace trace_cycle(const SdofSystem& system, const ReferenceCycle& cycle, double dt, std::size_t max_points);

}  // namespace drillsim::sdof
