#include "response_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <drillsim/statistics.hpp>
#include <drillsim/stick_slip.hpp>
#include <limits>

namespace drillsim::torsional {

namespace {

Plot line_plot(const std::string& name, const std::string& title, const std::string& x_label,
               const std::string& y_label) {
  Plot p;
  p.name = name;
  p.title = title;
  p.x_label = x_label;
  p.y_label = y_label;
  return p;
}

/// Output indices inside [begin, end].
std::vector<std::size_t> window(const std::vector<double>& times, double begin, double end) {
  std::vector<std::size_t> out;
  const double slack = 1e-9 * std::max(1.0, std::abs(end));
  for (std::size_t k = 0; k < times.size(); ++k)
    if (times[k] >= begin - slack && times[k] <= end + slack) out.push_back(k);
  return out;
}

}  // namespace

void write_deterministic(ResultSink& sink, const Histories& h) {
  Table t;
  t.name = "deterministic_response";
  t.doc =
      "deterministic response of the bit (no noise): angle and speed in the seed's frame (relative to the top), "
      "speed relative to the rock, stick flag (Figs 3.3, 3.4)";
  std::vector<double> angle(h.points), speed(h.points), relative(h.points), stick(h.points);
  for (std::size_t k = 0; k < h.points; ++k) {
    angle[k] = h.angle(0, k);
    speed[k] = h.speed(0, k);
    relative[k] = h.top_speed - speed[k];
    stick[k] = h.sticking(0, k) ? 1.0 : 0.0;
  }
  t.columns = {{"time", "s", h.times},
               {"bit_angle", "rad", angle},
               {"bit_speed", "rad/s", speed},
               {"relative_speed", "rad/s", relative},
               {"sticking", "1", stick}};
  sink.table(std::move(t));

  Plot history =
      line_plot("deterministic_relative_speed", "Bit speed relative to the rock, deterministic (Fig 3.3a/3.4a)",
                "time (s)", "relative speed omega - omega_b (rad/s)");
  history.series.push_back(
      {"deterministic_response", "time", "relative_speed", "", "deterministic", SeriesStyle::line});
  sink.plot(std::move(history));
  Plot phase = line_plot("deterministic_phase_plane", "Phase plane of the bit, deterministic (Fig 3.3b/3.4b)",
                         "bit angle q_b (rad)", "bit speed q_b' (rad/s)");
  phase.series.push_back({"deterministic_response", "bit_angle", "bit_speed", "", "deterministic", SeriesStyle::line});
  sink.plot(std::move(phase));
}

void write_transitions(ResultSink& sink, const std::vector<TransitionRecord>& transitions) {
  Table t;
  t.name = "deterministic_transitions";
  t.doc = "stick/slip transitions of the deterministic reference: +1 leaves stick, -1 enters stick";
  std::vector<double> time, kind, angle;
  for (const TransitionRecord& r : transitions) {
    time.push_back(r.time);
    kind.push_back(r.leave ? 1.0 : -1.0);
    angle.push_back(r.angle);
  }
  t.columns = {{"time", "s", time}, {"kind", "1", kind}, {"bit_angle", "rad", angle}};
  sink.table(std::move(t));
}

void write_mean_response(ResultSink& sink, const Histories& h) {
  Table t;
  t.name = "mean_response";
  t.doc =
      "Monte Carlo mean and standard deviation of the bit angle and speed (seed frame) and the probability of "
      "stick at each output time (Figs 3.5, 3.6)";
  const std::size_t n = h.points;
  std::vector<double> angle_mean(n), angle_std(n), speed_mean(n), speed_std(n), relative_mean(n), low(n), high(n),
      stick(n), column(h.samples);
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t s = 0; s < h.samples; ++s) column[s] = h.angle(s, k);
    const stats::Moments a = stats::moments(column.data(), h.samples);
    double sticking = 0.0;
    for (std::size_t s = 0; s < h.samples; ++s) {
      column[s] = h.speed(s, k);
      sticking += h.sticking(s, k) ? 1.0 : 0.0;
    }
    const stats::Moments v = stats::moments(column.data(), h.samples);
    angle_mean[k] = a.mean;
    angle_std[k] = h.samples > 1 ? a.std : 0.0;
    speed_mean[k] = v.mean;
    speed_std[k] = h.samples > 1 ? v.std : 0.0;
    relative_mean[k] = h.top_speed - v.mean;
    low[k] = relative_mean[k] - speed_std[k];
    high[k] = relative_mean[k] + speed_std[k];
    stick[k] = sticking / static_cast<double>(h.samples);
  }
  t.columns = {{"time", "s", h.times},
               {"bit_angle_mean", "rad", angle_mean},
               {"bit_angle_std", "rad", angle_std},
               {"bit_speed_mean", "rad/s", speed_mean},
               {"bit_speed_std", "rad/s", speed_std},
               {"relative_speed_mean", "rad/s", relative_mean},
               {"relative_speed_mean_minus_std", "rad/s", low},
               {"relative_speed_mean_plus_std", "rad/s", high},
               {"stick_probability", "1", stick}};
  sink.table(std::move(t));

  Plot history = line_plot("mean_relative_speed", "Mean bit speed relative to the rock, +-1 std (Fig 3.5a/3.6a)",
                           "time (s)", "relative speed omega - omega_b (rad/s)");
  history.series.push_back({"mean_response", "time", "relative_speed_mean_minus_std", "relative_speed_mean_plus_std",
                            "+-1 std", SeriesStyle::band});
  history.series.push_back({"mean_response", "time", "relative_speed_mean", "", "mean", SeriesStyle::line});
  sink.plot(std::move(history));
  Plot phase = line_plot("mean_phase_plane", "Phase plane of the mean response (Fig 3.5b/3.6b)", "mean bit angle (rad)",
                         "mean bit speed (rad/s)");
  phase.series.push_back({"mean_response", "bit_angle_mean", "bit_speed_mean", "", "mean", SeriesStyle::line});
  sink.plot(std::move(phase));
}

void write_phase_plane(ResultSink& sink, const Histories& h, const Histories& reference, double begin, double end) {
  const std::vector<std::size_t> ks = window(h.times, begin, end);
  Table t;
  t.name = "phase_plane_samples";
  t.doc =
      "bit angle and speed (seed frame) of every sample at the outputs between the two representative points "
      "(Fig 3.7), one row per sample and time";
  std::vector<double> sample, time, angle, speed;
  for (std::size_t s = 0; s < h.samples; ++s)
    for (std::size_t k : ks) {
      sample.push_back(static_cast<double>(s));
      time.push_back(h.times[k]);
      angle.push_back(h.angle(s, k));
      speed.push_back(h.speed(s, k));
    }
  t.columns = {
      {"sample", "1", sample}, {"time", "s", time}, {"bit_angle", "rad", angle}, {"bit_speed", "rad/s", speed}};
  sink.table(std::move(t));

  Table r;
  r.name = "phase_plane_reference";
  r.doc = "the deterministic trajectory over the same window";
  std::vector<double> rt, ra, rv;
  for (std::size_t k : window(reference.times, begin, end)) {
    rt.push_back(reference.times[k]);
    ra.push_back(reference.angle(0, k));
    rv.push_back(reference.speed(0, k));
  }
  r.columns = {{"time", "s", rt}, {"bit_angle", "rad", ra}, {"bit_speed", "rad/s", rv}};
  sink.table(std::move(r));

  Plot p = line_plot("phase_plane_samples", "Phase plane of all samples between the representative points (Fig 3.7)",
                     "bit angle q_b (rad)", "bit speed q_b' (rad/s)");
  p.series.push_back({"phase_plane_samples", "bit_angle", "bit_speed", "", "samples", SeriesStyle::points});
  p.series.push_back({"phase_plane_reference", "bit_angle", "bit_speed", "", "deterministic", SeriesStyle::line});
  p.notes.push_back("window " + std::to_string(begin) + " s to " + std::to_string(end) + " s");
  sink.plot(std::move(p));
}

void write_density(ResultSink& sink, const Histories& h, DensityGrid grid, double begin, double end, double snapshot) {
  const std::vector<std::size_t> ks = window(h.times, begin, end);
  if (ks.empty()) return;
  // Automatic limits: the range of the window's data with half a cell of margin on each side.
  if (std::isnan(grid.angle_min) || std::isnan(grid.angle_max) || std::isnan(grid.speed_min) ||
      std::isnan(grid.speed_max)) {
    double amin = std::numeric_limits<double>::infinity(), amax = -amin, vmin = amin, vmax = -amin;
    for (std::size_t s = 0; s < h.samples; ++s)
      for (std::size_t k : ks) {
        amin = std::min(amin, h.angle(s, k));
        amax = std::max(amax, h.angle(s, k));
        vmin = std::min(vmin, h.speed(s, k));
        vmax = std::max(vmax, h.speed(s, k));
      }
    const auto widen = [](double& lo, double& hi, std::size_t cells) {
      if (!(hi > lo)) {
        lo -= 0.5;
        hi += 0.5;
      }
      const double half = 0.5 * (hi - lo) / static_cast<double>(cells - 1);
      lo -= half;
      hi += half;
    };
    if (std::isnan(grid.angle_min) || std::isnan(grid.angle_max)) {
      widen(amin, amax, grid.angle_cells);
      grid.angle_min = amin;
      grid.angle_max = amax;
    }
    if (std::isnan(grid.speed_min) || std::isnan(grid.speed_max)) {
      widen(vmin, vmax, grid.speed_cells);
      grid.speed_min = vmin;
      grid.speed_max = vmax;
    }
  }
  const std::size_t nq = grid.angle_cells, nv = grid.speed_cells, nt = ks.size();
  const double dq = (grid.angle_max - grid.angle_min) / static_cast<double>(nq);
  const double dv = (grid.speed_max - grid.speed_min) / static_cast<double>(nv);
  const double total = static_cast<double>(h.samples);
  std::vector<double> slip(nt * nv * nq, 0.0), stick(nt * nq, 0.0), stick_mass(nt, 0.0), outside(nt, 0.0), time(nt);
  std::vector<double> xs, ys, xstick;
  const stats::Binning qbin{nq, grid.angle_min, grid.angle_max}, vbin{nv, grid.speed_min, grid.speed_max};
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t k = ks[t];
    time[t] = h.times[k];
    xs.clear();
    ys.clear();
    xstick.clear();
    for (std::size_t s = 0; s < h.samples; ++s) {
      if (h.sticking(s, k)) {
        xstick.push_back(h.angle(s, k));
      } else {
        xs.push_back(h.angle(s, k));
        ys.push_back(h.speed(s, k));
      }
    }
    std::size_t out = 0;
    if (!xs.empty()) {  // eq 3.18: p1 = n1 / (N dq dq'), N all samples
      const stats::Histogram2D d = stats::histogram_density_2d(xs.data(), ys.data(), xs.size(), qbin, vbin);
      const double scale = static_cast<double>(xs.size()) / total;
      for (std::size_t c = 0; c < nv * nq; ++c) slip[t * nv * nq + c] = d.density[c] * scale;
      out += d.outside;
    }
    if (!xstick.empty()) {  // eq 3.19: p2 = n2 / (N dq) along the stick line
      const stats::Histogram d = stats::histogram_density(xstick.data(), xstick.size(), qbin);
      const double scale = static_cast<double>(xstick.size()) / total;
      for (std::size_t c = 0; c < nq; ++c) stick[t * nq + c] = d.density[c] * scale;
      out += d.outside;
    }
    stick_mass[t] = static_cast<double>(xstick.size()) / total;
    outside[t] = static_cast<double>(out) / total;
  }
  std::vector<double> angle(nq), speed(nv);
  for (std::size_t i = 0; i < nq; ++i) angle[i] = grid.angle_min + (static_cast<double>(i) + 0.5) * dq;
  for (std::size_t j = 0; j < nv; ++j) speed[j] = grid.speed_min + (static_cast<double>(j) + 0.5) * dv;

  const auto array = [&](const std::string& name, const std::string& unit, const std::string& doc,
                         std::vector<std::size_t> shape, std::vector<std::string> dims, std::vector<double> data) {
    Array a;
    a.name = "density/" + name;
    a.unit = unit;
    a.doc = doc;
    a.shape = std::move(shape);
    a.dimension_names = std::move(dims);
    a.data = std::move(data);
    a.attributes = {{"equation", name == "slip"    ? "3.18"
                                 : name == "stick" ? "3.19"
                                                   : ""},
                    {"normalisation", "by all " + std::to_string(h.samples) + " samples"}};
    sink.array(std::move(a));
  };
  array("time", "s", "output instants of the density evolution", {nt}, {"time"}, time);
  array("angle", "rad", "cell centres of the bit angle q_b (seed frame)", {nq}, {"angle"}, angle);
  array("speed", "rad/s", "cell centres of the bit speed q_b' (seed frame)", {nv}, {"speed"}, speed);
  array("slip", "1/(rad rad/s)", "joint density of the slipping samples, p1 = n1 / (N dq dq') (eq 3.18)", {nt, nv, nq},
        {"time", "speed", "angle"}, slip);
  array("stick", "1/rad", "density along the stick line q_b' = omega, p2 = n2 / (N dq) (eq 3.19)", {nt, nq},
        {"time", "angle"}, stick);
  array("stick_mass", "1", "fraction of samples in stick", {nt}, {"time"}, stick_mass);
  array("outside", "1", "fraction of samples outside the grid", {nt}, {"time"}, outside);

  // One snapshot as a 2-D map (the plot needs a {ny, nx} array).
  std::size_t best = 0;
  for (std::size_t t = 1; t < nt; ++t)
    if (std::abs(time[t] - snapshot) < std::abs(time[best] - snapshot)) best = t;
  std::vector<double> map(slip.begin() + static_cast<std::ptrdiff_t>(best * nv * nq),
                          slip.begin() + static_cast<std::ptrdiff_t>((best + 1) * nv * nq));
  array("snapshot_slip", "1/(rad rad/s)", "eq 3.18 density at t = " + std::to_string(time[best]) + " s", {nv, nq},
        {"speed", "angle"}, map);
  Plot p = line_plot("density_snapshot",
                     "Density of the slipping samples at t = " + std::to_string(time[best]) + " s (eq 3.18, Fig 3.8)",
                     "bit angle q_b (rad)", "bit speed q_b' (rad/s)");
  p.map_array = "density/snapshot_slip";
  p.x_array = "density/angle";
  p.y_array = "density/speed";
  p.colour_label = "density (1/(rad rad/s))";
  p.notes.push_back("stick mass " + std::to_string(stick_mass[best]));
  sink.plot(std::move(p));
}

std::vector<double> severity_per_sample(const Histories& h, double begin, double end) {
  const std::vector<std::size_t> ks = window(h.times, begin, end);
  std::vector<double> out(h.samples, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> times(ks.size()), speeds(ks.size());
  std::vector<std::uint8_t> sticking(ks.size());
  for (std::size_t i = 0; i < ks.size(); ++i) times[i] = h.times[ks[i]];
  for (std::size_t s = 0; s < h.samples; ++s) {
    for (std::size_t i = 0; i < ks.size(); ++i) {
      speeds[i] = h.top_speed - h.speed(s, ks[i]);  // the bit's speed over the rock: 0 in stick (q_b' = omega)
      sticking[i] = h.sticking(s, ks[i]) ? 1 : 0;
    }
    out[s] = stick_slip::severity_index(times.data(), speeds.data(), sticking.data(), ks.size()).index;
  }
  return out;
}

}  // namespace drillsim::torsional
