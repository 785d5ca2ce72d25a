// The chapter-4 deterministic reference cycle for the general solvers (monte_carlo with initial_state =
// "leave_stick", model_path_integration with initial_state = "leave_stick"): the same search as the chapter solvers
// stick_slip_monte_carlo and path_integration (engines/stick_slip/reference_cycle.hpp: the dimensionless single-DOF
// system of seed eqs 4.12-4.22 from the model, the bit-rock law and the friction law, integrated from the leave point
// x0 = f1 - c omega~ (eq 4.23) until the leave phase and entry position repeat), at the same step, so the general
// solvers write the chapter's summary keys with its names, values and units:
//   the top-level groups (f0, f1, f2, f_cutting, f_kinetic, f_static, xi, omega_1, leave_x, stick_tolerance, ... from
//   SdofSystem::summary(); the model's derived quantities J_kg_m2, C_..., K_..., omega_n_rad_s, ...; time_step,
//   time_step_s, time_step_requested_s), the deterministic.* keys (period, slip and stick durations, leave and entry
//   x, leave phase, R of eq 4.40, the bifurcation points of Figs 4.14-4.16, the severity of the cycle) and the tables
//   deterministic/bifurcation, deterministic/cycle (Fig 4.6) and deterministic/marked_points.
// It applies to a one-DOF torsional model with a weight on bit and a rotary speed (sdof_torsional), a bit-rock law
// (harmonic_cutting) and a friction law; chapter_cycle_refusal says why not otherwise.
#pragma once

#include <cstddef>
#include <drillsim/sdk.hpp>
#include <memory>
#include <string>

#include "engines/stick_slip/reference_cycle.hpp"
#include "engines/stick_slip/sdof_system.hpp"

namespace drillsim::sdof {

constexpr std::size_t chapter_marked_points = 14;   // t0..t13 (seed section 4.6)
constexpr std::size_t chapter_slip_intervals = 12;  // t1 = leave, t13 = entry

struct ChapterCycleSettings {
  double time_step_s = 0.0;             // the chapter solver's time_step: the search's step, s
  std::size_t settle_periods = 400;     // the chapter solvers' default settle_periods
  std::size_t bifurcation_points = 16;  // the chapter Monte Carlo's default bifurcation_points
};

struct ChapterCycle {
  std::shared_ptr<const SdofSystem> system = {};  // the dimensionless system (its laws outlive the run)
  ReferenceCycle cycle = {};
  ChapterCycleSettings settings = {};
  double dt = 0.0;         // the search's dimensionless step omega_n time_step
  double marked_dt = 0.0;  // the chapter Monte Carlo's step: dt shortened to divide delta (dt without stick)
  double delta = 0.0;      // the marked spacing T_slip / 12, dimensionless (0 without stick)
  std::size_t steps_per_interval = 0;  // delta / marked_dt
};

/// Empty if the chapter's system can be built from these components, else why not (for a refusal or a note).
[[nodiscard]] std::string chapter_cycle_refusal(const ElementModel* model, const BitRockLaw* bit,
                                                const FrictionLaw* friction, double nominal_static_coefficient);

/// The search of the chapter solvers (stick_slip_monte_carlo, path_integration) at settings.time_step_s; an invalid
/// Status names what does not fit (the step at or above the stability limit 2 / omega_n, a search of more than 1e9
/// steps, a model the system cannot be built from). `nominal_static_coefficient`: mu1 (NaN: the friction law's own).
Status find_chapter_cycle(const ElementModel& model, const BitRockLaw& bit, const FrictionLaw& friction,
                          double nominal_static_coefficient, const ChapterCycleSettings& settings, ChapterCycle& out);

/// The chapter Monte Carlo's keys and tables of the cycle (stick_slip_monte_carlo's summary, before its samples);
/// `with_steps`: also its time_step (the marked step taken), time_step_s and time_step_requested_s, which a path
/// integration (stepping tau, as the chapter's path_integration, which writes none of them) leaves out.
void write_chapter_cycle_keys(const ChapterCycle& chapter, const ElementModel& model, bool with_steps,
                              ResultSink& results);

}  // namespace drillsim::sdof
