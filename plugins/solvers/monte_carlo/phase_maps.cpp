#include "phase_maps.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace drillsim::model_mc {

namespace {

constexpr double two_pi = 6.283185307179586476925286766559;
const char* const grid_keys[] = {"x_min", "x_max", "x_cells", "v_min", "v_max", "v_cells"};

}  // namespace

void add_phase_map_parameters(Schema& schema) {
  const std::string grid = " (initial_state = leave_stick; all six grid keys or none)";
  schema.push_back(real("x_min", "1", "phase maps: lowest x = q / 2 pi of the contact DOF's rotation q" + grid)
                       .optional_without_default());
  schema.push_back(real("x_max", "1", "phase maps: highest x (above x_min)" + grid).optional_without_default());
  schema.push_back(integer("x_cells", "phase maps: cells along x" + grid).at_least(1).optional_without_default());
  schema.push_back(real("v_min", "1", "phase maps: lowest x' = q' / (2 pi omega_n), omega_n = sqrt(K / M)" + grid)
                       .optional_without_default());
  schema.push_back(real("v_max", "1", "phase maps: highest x' (above v_min)" + grid).optional_without_default());
  schema.push_back(integer("v_cells", "phase maps: cells along x'" + grid).at_least(1).optional_without_default());
}

PhaseMaps read_phase_maps(const ParameterSet& p, bool leave_stick) {
  PhaseMaps maps;
  std::size_t given = 0;
  for (const char* key : grid_keys) given += p.has(key) ? 1 : 0;
  if (given == 0) return maps;
  for (const char* key : grid_keys)
    if (!p.has(key))
      throw ParameterError(key,
                           std::string("the phase-map grid is given in part: '") + key +
                               "' is missing (rule: all of x_min, x_max, x_cells, v_min, v_max, v_cells, or none)");
  if (!leave_stick)
    throw ParameterError(
        "x_min", "the phase maps are of the marked instants t0..t13: they need initial_state = \"leave_stick\"");
  maps.enabled = true;
  maps.grid = {p.real("x_min"), p.real("x_max"), static_cast<std::size_t>(p.integer("x_cells")),
               p.real("v_min"), p.real("v_max"), static_cast<std::size_t>(p.integer("v_cells"))};
  if (!(maps.grid.x_max > maps.grid.x_min))
    throw ParameterError("x_max", "x_max = " + std::to_string(maps.grid.x_max) + " is not above x_min = " +
                                      std::to_string(maps.grid.x_min) + " (rule: x_min < x_max)");
  if (!(maps.grid.v_max > maps.grid.v_min))
    throw ParameterError("v_max", "v_max = " + std::to_string(maps.grid.v_max) + " is not above v_min = " +
                                      std::to_string(maps.grid.v_min) + " (rule: v_min < v_max)");
  return maps;
}

void check_phase_maps(const ModelSystem& system, ConfigReport& report, PhaseMaps& maps) {
  if (!maps.enabled || system.dofs != 1) return;  // leave_stick_refusal names a model with more DOFs
  const std::string unit = coordinate_unit(*system.model, 0);
  if (unit != "rad")
    return report.error("x_min",
                        "the phase maps use seed chapter 4's x = q / 2 pi (revolutions) of a rotation: this "
                        "model's DOF has unit '" +
                            unit + "' (rule: a DOF in rad)");
  const double k = system.stiffness(0, 0), m = system.mass(0, 0);
  if (!(k > 0.0 && m > 0.0))
    return report.error("x_min", "the phase maps scale x' by omega_n = sqrt(K / M): this model's K = " +
                                     std::to_string(k) + ", M = " + std::to_string(m) + " (rule: both above 0)");
  maps.natural_frequency = std::sqrt(k / m);
}

void report_phase_maps(ResultSink& sink, const PhaseMaps& maps, const LeaveStickPlan& plan, const double* rows,
                       std::size_t samples, std::size_t width, std::size_t base, Table& marked) {
  const double omega_n = maps.natural_frequency;
  const std::size_t per_mark = 3;  // stick flag, coordinate, rate of the one DOF
  std::vector<double> scaled(3 * samples);
  std::vector<stats::PhaseMapInstant> instants;
  std::vector<stats::PhaseDensity> densities;
  for (std::size_t m = 0; m < leave_stick_marks; ++m) {
    // Eq 4.15: x = q / 2 pi, x' = q' / (2 pi omega_n); the flag as it is.
    for (std::size_t s = 0; s < samples; ++s) {
      const double* at = rows + s * width + base + m * per_mark;
      scaled[3 * s] = at[1] / two_pi;
      scaled[3 * s + 1] = at[2] / (two_pi * omega_n);
      scaled[3 * s + 2] = at[0];
    }
    densities.push_back(
        stats::phase_density(maps.grid, samples, scaled.data(), scaled.data() + 1, scaled.data() + 2, 3));
    // The instant after t0 in the seed's dimensionless time t~ = omega_n t and in seconds.
    const double t_s = plan.mark_times[m];
    instants.push_back({std::string(m < 10 ? "point_0" : "point_") + std::to_string(m), omega_n * t_s, t_s});
  }
  stats::write_phase_maps(sink, maps.grid, {"x = q / 2 pi", "x' = q' / (2 pi omega_n)", "x = q / 2 pi (1)"}, instants,
                          densities, instants.back().name);

  const char* names[] = {"t",       "outside",       "mean_x",       "std_x",         "mean_v",      "std_v",
                         "samples", "mean_x_stderr", "std_x_stderr", "mean_v_stderr", "std_v_stderr"};
  std::vector<Column> columns;
  for (const char* name : names) columns.push_back({name, "1", {}});
  for (std::size_t m = 0; m < leave_stick_marks; ++m) {
    const stats::PhaseDensity& d = densities[m];
    const double row[] = {instants[m].time,
                          d.outside,
                          d.mean_x,
                          d.std_x,
                          d.mean_v,
                          d.std_v,
                          static_cast<double>(samples),
                          d.mean_x_stderr,
                          d.std_x_stderr,
                          d.mean_v_stderr,
                          d.std_v_stderr};
    for (std::size_t c = 0; c < columns.size(); ++c) columns[c].values.push_back(row[c]);
    sink.scalar("mc.outside." + instants[m].name, d.outside);
    sink.scalar("mc.stick_outside." + instants[m].name, d.stick_outside);
  }
  for (Column& column : columns) marked.columns.push_back(std::move(column));
}

}  // namespace drillsim::model_mc
