// The phase-plane density of drillsim/phase_density.hpp.
#include "drillsim/phase_density.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace drillsim::stats {

namespace {
long cell(double value, double low, double high, std::size_t cells) noexcept {
  if (!(value >= low && value < high)) return -1;
  const auto k = static_cast<long>(std::floor((value - low) / (high - low) * static_cast<double>(cells)));
  return k < static_cast<long>(cells) ? k : static_cast<long>(cells) - 1;
}
/// All 17 digits: an attribute that results.h5 stores as a number reads back as the double itself.
std::string exact(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}
std::vector<double> centres(double low, double high, std::size_t cells) {
  std::vector<double> out(cells);
  const double d = (high - low) / static_cast<double>(cells);
  for (std::size_t k = 0; k < cells; ++k) out[k] = low + (static_cast<double>(k) + 0.5) * d;
  return out;
}
}  // namespace

long PhaseGrid::x_cell(double x) const noexcept { return cell(x, x_min, x_max, x_cells); }
long PhaseGrid::v_cell(double v) const noexcept { return cell(v, v_min, v_max, v_cells); }
std::vector<double> PhaseGrid::x_centres() const { return centres(x_min, x_max, x_cells); }
std::vector<double> PhaseGrid::v_centres() const { return centres(v_min, v_max, v_cells); }

PhaseDensity phase_density(const PhaseGrid& grid, std::size_t n, const double* x, const double* v,
                           const double* sticking, std::size_t stride) {
  if (n == 0) throw std::invalid_argument("phase_density: no samples");
  if (grid.x_cells == 0 || grid.v_cells == 0 || !(grid.x_max > grid.x_min) || !(grid.v_max > grid.v_min))
    throw std::invalid_argument("phase_density: empty grid");
  const std::size_t nx = grid.x_cells, nv = grid.v_cells;
  PhaseDensity out;
  out.joint.assign(nx * nv, 0.0);
  out.stick_line.assign(nx, 0.0);
  std::size_t stuck = 0, outside = 0, stuck_outside = 0;
  double sum_x = 0.0, sum_v = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double xk = x[k * stride], vk = v[k * stride];
    sum_x += xk;
    sum_v += vk;
    const long i = grid.x_cell(xk);
    if (sticking[k * stride] != 0.0) {
      ++stuck;
      if (i < 0) {
        ++stuck_outside;
      } else {
        out.stick_line[static_cast<std::size_t>(i)] += 1.0;
      }
      continue;
    }
    const long j = grid.v_cell(vk);
    if (i < 0 || j < 0) {
      ++outside;
    } else {
      out.joint[static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i)] += 1.0;
    }
  }
  const double total = static_cast<double>(n);
  out.mean_x = sum_x / total;
  out.mean_v = sum_v / total;
  double ss_x = 0.0, ss_v = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    ss_x += (x[k * stride] - out.mean_x) * (x[k * stride] - out.mean_x);
    ss_v += (v[k * stride] - out.mean_v) * (v[k * stride] - out.mean_v);
  }
  out.std_x = n > 1 ? std::sqrt(ss_x / (total - 1.0)) : 0.0;
  out.std_v = n > 1 ? std::sqrt(ss_v / (total - 1.0)) : 0.0;
  const auto std_error = [&](const double* values, double mean, double sd) {
    double m4 = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double d4 = values[k * stride] - mean;
      m4 += d4 * d4 * d4 * d4;
    }
    m4 /= total;
    const double var = sd * sd;
    return var > 0.0 ? std::sqrt(std::max(m4 - var * var, 0.0) / (4.0 * var * total)) : 0.0;
  };
  out.mean_x_stderr = out.std_x / std::sqrt(total);
  out.std_x_stderr = std_error(x, out.mean_x, out.std_x);
  out.mean_v_stderr = out.std_v / std::sqrt(total);
  out.std_v_stderr = std_error(v, out.mean_v, out.std_v);
  out.stick_mass = static_cast<double>(stuck) / total;
  out.outside = static_cast<double>(outside) / total;
  out.stick_outside = static_cast<double>(stuck_outside) / total;
  out.stick_mass_stderr = std::sqrt(std::max(out.stick_mass * (1.0 - out.stick_mass), 0.0) / total);

  const double dx = grid.dx(), dv = grid.dv();
  out.marginal_x.assign(nx, 0.0);
  out.marginal_v.assign(nv, 0.0);
  for (std::size_t j = 0; j < nv; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double count = out.joint[j * nx + i];
      out.marginal_x[i] += count / (total * dx);
      out.marginal_v[j] += count / (total * dv);
      out.joint[j * nx + i] = count / (total * dx * dv);
    }
  for (std::size_t i = 0; i < nx; ++i) {
    out.stick_line[i] /= total * dx;
    out.marginal_x[i] += out.stick_line[i];
  }
  return out;
}

Plot phase_density_plot(const std::string& prefix, const std::string& name, const std::string& method,
                        const std::string& x_label, double stick_mass) {
  std::ostringstream mass;
  mass.precision(6);
  mass << stick_mass;
  Plot map;
  map.name = prefix + "/density_" + name;
  map.title = method + " density at " + name;
  map.x_label = x_label;
  map.y_label = "x' (1)";
  map.map_array = prefix + "/density/" + name;
  map.x_array = prefix + "/x";
  map.y_array = prefix + "/v";
  map.colour_label = "density (1)";
  map.notes = {"stick mass = " + mass.str()};
  return map;
}

void write_phase_maps(ResultSink& sink, const PhaseGrid& grid, const PhaseMapAxes& axes,
                      const std::vector<PhaseMapInstant>& instants, const std::vector<PhaseDensity>& densities,
                      const std::string& marginal) {
  if (instants.size() != densities.size())
    throw std::invalid_argument("write_phase_maps: " + std::to_string(instants.size()) + " instants, " +
                                std::to_string(densities.size()) + " densities");
  // The Fig 4.11 plot reads its column from mc/marginal_x: a name that is not there would draw nothing.
  if (std::none_of(instants.begin(), instants.end(), [&](const PhaseMapInstant& at) { return at.name == marginal; }))
    throw std::invalid_argument("write_phase_maps: the marginal plot's instant '" + marginal + "' is not an instant");
  const std::string& p = axes.prefix;
  const std::vector<double> xs = grid.x_centres(), vs = grid.v_centres();
  sink.array({p + "/x", "1", "cell centres along " + axes.x_doc, {xs.size()}, {"x"}, xs, {}});
  sink.array({p + "/v", "1", "cell centres along " + axes.v_doc, {vs.size()}, {"v"}, vs, {}});
  Table marginal_x{p + "/marginal_x", "marginal density of x, stick line included", {{"x", "1", xs}}};
  Table marginal_v{p + "/marginal_v", "marginal density of x' of " + axes.slipping, {{"v", "1", vs}}};
  for (std::size_t k = 0; k < instants.size(); ++k) {
    const PhaseMapInstant& at = instants[k];
    const PhaseDensity& d = densities[k];
    sink.array({p + "/density/" + at.name,
                "1",
                "joint density of (x, x') of " + axes.slipping + ", normalised by " + axes.all,
                {grid.v_cells, grid.x_cells},
                {"v", "x"},
                d.joint,
                // Numbers with their units, all 17 digits: results.h5 reads an attribute back as the double itself.
                {{"time", exact(at.time)}, {"time_unit", "1"}, {"time_s", exact(at.time_s)}, {"time_s_unit", "s"}}});
    sink.array({p + "/stick_line/" + at.name,
                "1",
                "density along x of what is on the stick line (per unit x)",
                {grid.x_cells},
                {"x"},
                d.stick_line,
                {}});
    marginal_x.columns.push_back({at.name, "1", d.marginal_x});
    marginal_v.columns.push_back({at.name, "1", d.marginal_v});
    // Nothing slips on the grid at this instant (t0, t1): no map to draw.
    if (std::all_of(d.joint.begin(), d.joint.end(), [](double p) { return p == 0.0; })) continue;
    sink.plot(phase_density_plot(p, at.name, axes.method, axes.x_label, d.stick_mass));
  }
  sink.table(std::move(marginal_x));
  sink.table(std::move(marginal_v));
  Plot plot;
  plot.name = p + "/marginal_x_" + marginal;
  plot.title = "marginal density of x at " + marginal + " (Fig 4.11)";
  plot.x_label = axes.x_label;
  plot.y_label = "density (1)";
  plot.series = {{p + "/marginal_x", "x", marginal, "", axes.method, SeriesStyle::steps}};
  sink.plot(std::move(plot));
}

}  // namespace drillsim::stats
