// What the torsional FEM Monte Carlo writes (seed Figs 3.3-3.9): the deterministic response, the mean response,
// the phase plane of every sample between the two representative points, and the density evolution with slip
// cells (eq 3.18) and stick intervals (eq 3.19).
#pragma once

#include <cstddef>
#include <drillsim/results.hpp>
#include <string>
#include <vector>

#include "block_run.hpp"

namespace drillsim::torsional {

/// Per-sample histories as run_block() writes them (sample-major rows of `values` doubles).
struct Histories {
  const double* data = nullptr;
  std::size_t samples = 0, values = 0, points = 0;
  std::vector<double> times;  // s, the output instants
  double top_speed = 0.0;     // rad/s
  [[nodiscard]] double angle(std::size_t s, std::size_t k) const { return data[s * values + k]; }
  [[nodiscard]] double speed(std::size_t s, std::size_t k) const { return data[s * values + points + k]; }
  [[nodiscard]] bool sticking(std::size_t s, std::size_t k) const { return data[s * values + 2 * points + k] != 0.0; }
};

/// Figs 3.3 / 3.4: table `deterministic_response` and its time-history and phase-plane plots.
void write_deterministic(ResultSink& sink, const Histories& reference);

/// Table `deterministic_transitions`: time, kind (+1 leave stick, -1 enter stick) and bit angle of each
/// transition of the deterministic reference.
void write_transitions(ResultSink& sink, const std::vector<TransitionRecord>& transitions);

/// Figs 3.5 / 3.6: table `mean_response` (mean and std of the bit angle and speed, stick probability) and plots.
void write_mean_response(ResultSink& sink, const Histories& samples);

/// Fig 3.7: table `phase_plane_samples` (long format: sample, time, angle, speed) for the outputs in
/// [begin, end], with the deterministic trajectory over the same window in `phase_plane_reference`.
void write_phase_plane(ResultSink& sink, const Histories& samples, const Histories& reference, double begin,
                       double end);

/// Grid of the density evolution; NaN limits are taken from the data (with a half-cell margin).
struct DensityGrid {
  std::size_t angle_cells = 80, speed_cells = 60;
  double angle_min, angle_max, speed_min, speed_max;
};

/// Fig 3.8: arrays density/{time, angle, speed, slip, stick, stick_mass, outside} for every output in
/// [begin, end] and a density map at `snapshot` (the output nearest it).
void write_density(ResultSink& sink, const Histories& samples, DensityGrid grid, double begin, double end,
                   double snapshot);

/// The stick-slip severity index (max - min) / (2 mean) of the bit speed per cycle (stick_slip::severity_index)
/// of every sample, from its output history in [begin, end] (sampled at the output interval: a peak between
/// two outputs is missed by O(interval^2)). NaN for a sample whose mean speed there is not positive.
std::vector<double> severity_per_sample(const Histories& samples, double begin, double end);

}  // namespace drillsim::torsional
