// Monte Carlo estimate of a one-DOF response density on a phase-plane grid (x, v), with a stick line apart
// (seed chapter 4, Figs 4.7-4.11; docs/stick-slip.md section 5): the slipping samples as a joint density, the
// stuck samples as a density along the stick line, both normalised by the total number of samples, so that
//   integral of the joint density + stick mass + outside = 1,
//   integral of the stick-line density = stick mass - stick_outside.
// Nothing off the grid is dropped silently: it is counted in `outside` / `stick_outside`.
//
// In numerics, not in a solver's folder: the chapter solver stick_slip_monte_carlo and the general monte_carlo
// (its phase maps of a one-DOF model with a friction contact) write the same maps from it, so that [[compare]]
// sets either beside path integration, and an out-of-tree solver can write them too. It knows nothing of the
// model: x and v are whatever coordinates the caller bins (the chapter's x = phi / 2 pi and x').
#pragma once

#include <cstddef>
#include <drillsim/results.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace drillsim::stats {

struct PhaseGrid {
  double x_min = 1.0, x_max = 3.5;
  std::size_t x_cells = 200;
  double v_min = -0.8, v_max = 0.8;
  std::size_t v_cells = 120;

  [[nodiscard]] double dx() const noexcept { return (x_max - x_min) / static_cast<double>(x_cells); }
  [[nodiscard]] double dv() const noexcept { return (v_max - v_min) / static_cast<double>(v_cells); }
  /// Cell of a value on each axis: [min + k d, min + (k+1) d), or -1 outside [min, max).
  [[nodiscard]] long x_cell(double x) const noexcept;
  [[nodiscard]] long v_cell(double v) const noexcept;
  [[nodiscard]] std::vector<double> x_centres() const;
  [[nodiscard]] std::vector<double> v_centres() const;
};

struct PhaseDensity {
  std::vector<double> joint;       // {v_cells, x_cells} row-major, slipping samples / (N dx dv)
  std::vector<double> stick_line;  // {x_cells}, stuck samples / (N dx)
  std::vector<double> marginal_x;  // x marginal of both parts, per unit x
  std::vector<double> marginal_v;  // v marginal of the slipping part only, per unit v
  double stick_mass = 0.0;         // fraction of samples stuck (on or off the grid)
  double outside = 0.0;            // fraction of samples slipping outside the grid
  double stick_outside = 0.0;      // fraction of samples stuck at an x outside the grid
  double mean_x = 0.0, std_x = 0.0, mean_v = 0.0, std_v = 0.0;  // over all samples
  // Standard errors over the N samples, so that [[compare]] states a difference in them (z-scores): a proportion
  // sqrt(p (1 - p) / N); a mean s / sqrt(N); a std by the delta method sqrt((m4 - s^4) / (4 s^2 N)), m4 the
  // fourth central moment (0 when s = 0: every sample in one state).
  double stick_mass_stderr = 0.0, mean_x_stderr = 0.0, std_x_stderr = 0.0, mean_v_stderr = 0.0, std_v_stderr = 0.0;
};

/// n samples with state (x[k], v[k], sticking[k]) read at stride `stride` (so a sample-major output buffer can
/// be used directly). Throws std::invalid_argument for n = 0 or an empty grid.
PhaseDensity phase_density(const PhaseGrid& grid, std::size_t n, const double* x, const double* v,
                           const double* sticking, std::size_t stride);

/// The plot of the joint density array `<prefix>/density/<name>` over `<prefix>/x` and `<prefix>/v`, titled
/// "<method> density at <name>", its stick mass noted (6 digits): the map every phase-density writer draws.
Plot phase_density_plot(const std::string& prefix, const std::string& name, const std::string& method,
                        const std::string& x_label, double stick_mass);

/// What differs between the solvers that write the phase maps: the words for the axes, and which method's maps they
/// are (the Monte Carlo solvers' "mc/" of samples, or a path integration's "pi/" of probability, whose maps
/// [[compare]] sets beside them under the same names).
struct PhaseMapAxes {
  std::string x_doc;                              // of mc/x, after "cell centres along ": "x = q / 2 pi"
  std::string v_doc;                              // of mc/v, after "cell centres along ": "x' = q' / (2 pi omega_n)"
  std::string x_label;                            // of the density and marginal plots' x axis: "x = q / 2 pi (1)"
  std::string prefix = "mc";                      // of every name written: "<prefix>/density/<name>"
  std::string method = "Monte Carlo";             // of the plots' titles and series
  std::string slipping = "the slipping samples";  // what the joint density is of
  std::string all = "all samples";                // what it is normalised by
};

/// One instant of the maps: its name (the arrays' and columns' key, "point_05") and when it is, in the seed's
/// dimensionless time (the `time` attribute) and in seconds (`time_s`), each as the caller counts it.
struct PhaseMapInstant {
  std::string name;
  double time = 0.0;
  double time_s = 0.0;
};

/// The phase maps of `densities[k]` at `instants[k]` (seed Figs 4.7-4.11; docs/stick-slip.md section 5), under the
/// names every writer shares (mc/ standing for axes.prefix): arrays mc/x, mc/v, mc/density/<name> (with the
/// instant's time attributes), mc/stick_line/<name>; tables mc/marginal_x and mc/marginal_v (a column per instant);
/// the plot mc/density_<name> of each instant with slipping probability on the grid; the Fig 4.11 plot
/// mc/marginal_x_<marginal> of the instant named `marginal`. Only the densities' joint, stick_line, marginal_x,
/// marginal_v and stick_mass are read: a path integration fills those from its own density. The scalars and the
/// statistics table are each solver's own: it writes them from the same densities. Throws std::invalid_argument when
/// the two lists differ in length or `marginal` names no instant.
void write_phase_maps(ResultSink& sink, const PhaseGrid& grid, const PhaseMapAxes& axes,
                      const std::vector<PhaseMapInstant>& instants, const std::vector<PhaseDensity>& densities,
                      const std::string& marginal);

}  // namespace drillsim::stats
