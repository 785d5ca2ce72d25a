#include "release_window.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace drillsim::path_integration {

GridSpec release_window_grid(const PathIntegrator& state, std::size_t steps_to_leave, double interval, double leave_low,
                             double leave_high, const ReleaseWindowSpec& window) {
  if (!state.stick_line()) throw std::invalid_argument("a release window needs a stick line");
  const double line = state.stick_line()->velocity;
  PathIntegrator trial = state;
  for (std::size_t k = 0; k <= steps_to_leave; ++k) trial.step(interval);
  const Gaussian after = trial.total_moments();
  const double sx = std::sqrt(after.var_x), sv = std::sqrt(after.var_v);
  const Grid& main = state.grid();
  // Margins as shares of the main grid's extent, not of its cells: the window is its own grid (release_x_cells,
  // release_v_cells), so refining the main grid must not move it. On the chapter's [1, 3.5] x [-0.8, 0.8] these are
  // its pre-engine 1e-3 and 0.02 at any cell count (issue 19: tied to the cells, 420 x 240 halved them and the
  // exponential t13 stick mass moved by 6.4e-4, mostly the window's own grid error at its 400 x 110 default cells:
  // 800 x 220 and 1600 x 440 windows give 0.542019 and 0.542030 with these margins, 0.542258 and 0.542259 with
  // the halved ones).
  constexpr double x_pad_share = 1e-3 / 2.5, v_above_share = 0.02 / 1.6;
  const double x_pad = x_pad_share * (main.spec().x_max - main.spec().x_min);
  const double v_above = v_above_share * (main.spec().v_max - main.spec().v_min);
  GridSpec fine;
  fine.x_min = std::min(leave_low, after.mean_x - 8.0 * sx) - x_pad;
  fine.x_max = std::max(leave_high, after.mean_x + 8.0 * sx) + x_pad;
  fine.v_min = std::min(line, after.mean_v) - 8.0 * sv;
  fine.v_max = line + v_above;
  fine.x_cells = window.x_cells;
  fine.v_cells = window.v_cells;
  fine.order = main.order();
  return fine;
}

KernelResolution release_window_resolution(const GridSpec& window_grid, double G, double interval, std::size_t substeps,
                                           double a_x, double a_v) {
  const Grid grid(window_grid);
  return x_kernel_resolution(G, interval / static_cast<double>(substeps), a_x, a_v, grid.x(), grid.order(), grid.dx(),
                             window_grid.x_max - window_grid.x_min);
}

ReleaseWindowReport step_on_release_window(PathIntegrator& main, const System& system, const Grid& window,
                                           const Options& options, const ParallelFor& parallel, std::size_t substeps,
                                           double interval,
                                           const std::function<void(const PathIntegrator&)>& after_substep) {
  const double start = main.time();
  PathIntegrator fine(system, window, main.stick_line(), options, parallel);
  fine.start_points(main.state_as_points(), main.stuck(), start, main.outflow());
  const double h = interval / static_cast<double>(substeps);
  for (std::size_t k = 0; k < substeps; ++k) {
    fine.step(h);
    if (after_substep) after_substep(fine);
  }
  ReleaseWindowReport report;
  report.outflow = fine.outflow() - main.outflow();
  report.reflection_fallbacks = fine.reflection_fallbacks();
  main.start_points(fine.state_as_points(), fine.stuck(), start + interval, fine.outflow());
  return report;
}

}  // namespace drillsim::path_integration
