#include "phase_maps.hpp"

#include <algorithm>
#include <cmath>
#include <drillsim/phase_density.hpp>
#include <string>
#include <utility>
#include <vector>

namespace drillsim::model_pi {

namespace {
constexpr double two_pi = 6.283185307179586476925286766559;

std::string instant_name(std::size_t k) { return std::string(k < 10 ? "point_0" : "point_") + std::to_string(k); }

std::vector<double> scaled(const std::vector<double>& values, double factor) {
  std::vector<double> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) out[i] = values[i] * factor;
  return out;
}
}  // namespace

Status phase_map_frequency(const model_mc::ModelSystem& s, const std::string& unit, double& omega_n) {
  model_mc::OneDofLine line;
  if (s.first_order || s.dofs != 1 || s.contacts.size() != 1 || !model_mc::one_dof_line(s, line))
    return Status::invalid(
        "the chapter-4 phase maps are of a one-DOF second-order model with a stick line (sdof_torsional with its "
        "bit-rock contact, or a friction contact): this model is not of that kind; leave phase_maps out and read "
        "transient_moments");
  if (unit != "rad")
    return Status::invalid(
        "the chapter-4 phase maps use x = q / 2 pi (revolutions) of a rotation: this model's DOF "
        "has unit '" +
        unit + "' (rule: a DOF in rad)");
  const double k = s.stiffness(0, 0), m = s.mass(0, 0);
  if (!(k > 0.0 && m > 0.0))
    return Status::invalid("the chapter-4 phase maps scale x' by omega_n = sqrt(K / M): this model's K = " +
                           std::to_string(k) + ", M = " + std::to_string(m) + " (rule: both above 0)");
  omega_n = std::sqrt(k / m);
  return Status::ok();
}

void write_chapter_phase_maps(ResultSink& sink, const path_integration::GridSpec& grid, double omega_n,
                              double start_time, const std::vector<model_mc::TransientSnapshot>& snaps) {
  // Eq 4.15: x = q / 2 pi, x' = q' / (2 pi omega_n); a density per unit x is 2 pi times one per unit q.
  const double per_x = two_pi, per_v = two_pi * omega_n;
  const stats::PhaseGrid chapter{grid.x_min / per_x, grid.x_max / per_x, grid.x_cells,
                                 grid.v_min / per_v, grid.v_max / per_v, grid.v_cells};
  std::vector<stats::PhaseMapInstant> instants;
  std::vector<stats::PhaseDensity> densities;
  // The chapter PI's columns, in its order: all dimensionless but t_s.
  Table marked{"pi/marked_points", "path-integration statistics at the marked instants", {}};
  for (const char* column : {"index", "t", "t_s", "stick_mass", "outside", "mean_x", "std_x", "mean_v", "std_v"})
    marked.columns.push_back({column, std::string(column) == "t_s" ? "s" : "1", {}});
  std::vector<double> evolution(grid.x_cells * grid.v_cells, 0.0);
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const model_mc::TransientSnapshot& snap = snaps[k];
    const double t_s = start_time + snap.time;
    instants.push_back({instant_name(k), omega_n * t_s, t_s});
    stats::PhaseDensity d;
    d.joint = scaled(snap.density, per_x * per_v);
    d.stick_line = scaled(snap.stick_line, per_x);
    d.marginal_x = scaled(snap.marginal_x, per_x);
    d.marginal_v = scaled(snap.marginal_v, per_v);
    d.stick_mass = snap.stick_mass;
    for (std::size_t i = 0; i < evolution.size() && i < d.joint.size(); ++i) evolution[i] += d.joint[i];
    const double var_x = snap.second_moment_x - snap.mean_x * snap.mean_x;
    const double var_v = snap.second_moment_v - snap.mean_v * snap.mean_v;
    const double row[] = {static_cast<double>(k),
                          omega_n * t_s,
                          t_s,
                          snap.stick_mass,
                          snap.outflow,
                          snap.mean_x / per_x,
                          std::sqrt(std::max(var_x, 0.0)) / per_x,
                          snap.mean_v / per_v,
                          std::sqrt(std::max(var_v, 0.0)) / per_v};
    for (std::size_t c = 0; c < marked.columns.size(); ++c) marked.columns[c].values.push_back(row[c]);
    sink.scalar("pi.stick_mass." + instants.back().name, snap.stick_mass);
    sink.scalar("pi.outside." + instants.back().name, snap.outflow);
    densities.push_back(std::move(d));
  }
  stats::PhaseMapAxes axes{"x = q / 2 pi", "x' = q' / (2 pi omega_n)", "x = q / 2 pi (1)"};
  axes.prefix = "pi";
  axes.method = "path integration";
  axes.slipping = "the slipping part";
  axes.all = "all probability";
  stats::write_phase_maps(sink, chapter, axes, instants, densities, instants.back().name);
  // All instants' slipping densities in one map, the seed's picture of the evolution (Figs 4.7, 4.8).
  sink.array({"pi/density/evolution",
              "1",
              "sum of the slipping densities at the marked instants (Figs 4.7, 4.8)",
              {grid.v_cells, grid.x_cells},
              {"v", "x"},
              std::move(evolution),
              {}});
  Plot map = stats::phase_density_plot("pi", "evolution", "path integration", axes.x_label, 0.0);
  map.title = "path-integration density evolution over the marked instants";
  map.notes.clear();
  sink.plot(std::move(map));
  sink.table(std::move(marked));
}

}  // namespace drillsim::model_pi
