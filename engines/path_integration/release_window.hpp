// The first interval after the leave from stick on a fine window grid (docs/path-integration.md 6.1, 6.4, 6.5).
// Right after the leave most paths return to the stick speed inside the first step (velocity-weakening law: 80-90 %)
// and the reversed friction (seed eq 4.8) pushes them back (eq 4.21), which one step of the main grid cannot
// resolve. The interval is then marched in `substeps` steps on a window grid around the leave point, and its state
// is handed to the main grid as point masses at the interval's end (start_points: nothing is interpolated).
// One rule for both path-integration solvers: the chapter-4 `path_integration` and the general
// `model_path_integration` (keys release_substeps, release_x_cells, release_v_cells).
#pragma once

#include <cstddef>
#include <functional>

#include "grid.hpp"
#include "kernel_resolution.hpp"
#include "path_integrator.hpp"
#include "system.hpp"

namespace drillsim::path_integration {

/// The window's sub-step count and cells (the keys release_substeps, release_x_cells, release_v_cells).
struct ReleaseWindowSpec {
  std::size_t substeps = 0;  // 0: no window
  std::size_t x_cells = 400, v_cells = 110;
};

/// The most probability the window may lose through its bounds (the run is refused above it, at release_x_cells).
inline constexpr double release_window_max_outflow = 1e-6;

/// The window grid for the interval of `interval` from the leave. `state` is the main march `steps_to_leave`
/// intervals before the leave (0: at it); a copy of it is stepped to one interval after the leave, and the window
/// covers that state's mean +- 8 sd in x and the leave points' range [leave_low, leave_high], widened by 4e-4 of the
/// main grid's x extent on each side; in v from min(line, mean v) - 8 sd up to 0.0125 of its v extent above the
/// stick line (for the chapter's grid: 1e-3 and 0.02 in its dimensionless units, whatever its cell counts). Gauss
/// points as the main grid's.
GridSpec release_window_grid(const PathIntegrator& state, std::size_t steps_to_leave, double interval, double leave_low,
                             double leave_high, const ReleaseWindowSpec& window);

/// The window's sub-step kernel against its x nodes, by the rule of section 8.1 (x_kernel_resolution with the
/// drift's linear slopes a_x, a_v in the march's units).
KernelResolution release_window_resolution(const GridSpec& window_grid, double G, double interval, std::size_t substeps,
                                           double a_x, double a_v);

/// What the window's march left behind.
struct ReleaseWindowReport {
  double outflow = 0.0;                  // probability lost through the window's bounds
  std::size_t reflection_fallbacks = 0;  // the window's (Options::reflection_drift)
};

/// Advances `main` by `interval` on the window (`system`, `options` and `parallel` as main's): main's state as point
/// masses onto the window, `substeps` steps of interval / substeps there (after_substep, if given, sees the window
/// after each), then the window's state back onto main as point masses at main.time() + interval.
ReleaseWindowReport step_on_release_window(PathIntegrator& main, const System& system, const Grid& window,
                                           const Options& options, const ParallelFor& parallel, std::size_t substeps,
                                           double interval,
                                           const std::function<void(const PathIntegrator&)>& after_substep = {});

}  // namespace drillsim::path_integration
