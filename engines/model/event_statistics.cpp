#include "event_statistics.hpp"

#include <cmath>
#include <drillsim/sample_sets.hpp>
#include <drillsim/statistics.hpp>
#include <drillsim/stick_slip.hpp>
#include <limits>
#include <utility>

namespace drillsim::model_mc {

namespace {

constexpr double two_pi = 6.283185307179586476925286766559;
constexpr double undefined = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void SampleEvents::write(double* row) const noexcept {
  const double values[event_values] = {
      first_period, first_slip_duration,    first_stick_duration,   mean_period, stick_ratio, stick_entry_x,
      severity,     stick_slip ? 1.0 : 0.0, never_stuck ? 1.0 : 0.0};
  for (std::size_t j = 0; j < event_values; ++j) row[j] = values[j];
}

SampleEvents sample_events(const double* times, const std::int8_t* kinds, const double* positions, std::size_t n,
                           bool sticking_at_start, double begin, double end, bool rotation, double severity) noexcept {
  const stick_slip::CycleSummary c = stick_slip::summarize_cycles(times, kinds, n, sticking_at_start, begin, end);
  SampleEvents out;
  out.first_period = c.first_period;
  out.first_slip_duration = c.first_slip_duration;
  out.first_stick_duration = c.first_stick_duration;
  out.mean_period = c.mean_period;
  out.stick_ratio = c.stick_ratio;
  out.severity = severity;
  out.stick_slip = c.complete_cycles > 0;
  out.never_stuck = c.stick_time == 0.0;
  // The chapter's random bifurcation (Fig 4.14d): where the first slip after the first leave ends, in x = q / 2 pi.
  out.stick_entry_x = undefined;
  if (rotation && std::isfinite(c.first_leave))
    for (std::size_t k = 0; k < n; ++k)
      if (kinds[k] < 0 && times[k] > c.first_leave) {
        out.stick_entry_x = positions[k] / two_pi;
        break;
      }
  return out;
}

void report_events(ResultSink& sink, const double* rows, std::size_t samples, std::size_t width, std::size_t base,
                   const EventReport& report) {
  const auto column = [&](std::size_t j) {
    std::vector<double> values;
    for (std::size_t s = 0; s < samples; ++s) {
      const double value = rows[s * width + base + j];
      if (std::isfinite(value)) values.push_back(value);
    }
    return values;
  };
  const auto fraction = [&](std::size_t j) {
    double sum = 0.0;
    for (std::size_t s = 0; s < samples; ++s) sum += rows[s * width + base + j];
    return sum / static_cast<double>(samples);
  };
  sink.scalar("mc.samples", static_cast<double>(samples));
  sink.scalar("mc.fraction_with_stick_slip", fraction(7));
  sink.scalar("mc.fraction_never_stuck", fraction(8));
  // The chapter solver's counts of steps with more than its 8 located events, and of samples whose transition log
  // was full: monte_carlo locates one transition per contact and step and its log grows, so neither can happen.
  sink.scalar("mc.event_limit_hits", 0.0);
  sink.scalar("mc.log_overflow_samples", 0.0);

  const auto publish = [&](const std::string& name, const std::string& stem, const std::string& unit,
                           const std::string& doc, std::vector<double> values, bool time) {
    if (values.empty()) return;
    const stats::Moments m = stats::moments(values.data(), values.size());
    sink.scalar("mc." + name + ".mean", m.mean);
    sink.scalar("mc." + name + ".count", static_cast<double>(m.count));
    if (std::isfinite(m.std)) sink.scalar("mc." + name + ".std", m.std);
    if (std::isfinite(m.mean_stderr)) sink.scalar("mc." + name + ".mean_stderr", m.mean_stderr);
    // The chapter's bins: automatic, R on [0, 1] in 50 (its distribution_bins = 0).
    const stats::Histogram h = name == "stick_ratio"
                                   ? stats::histogram_density(values.data(), values.size(), 50, 0.0, 1.0)
                                   : stats::histogram_density(values.data(), values.size());
    const std::string per = unit == "1" ? "1" : "1/" + unit;
    Table table{"mc/" + stem + "_density",
                doc,
                {{name, unit, h.centres}, {"density", per, h.density}, {"density_stderr", per, h.density_stderr}}};
    if (time && report.natural_frequency > 0.0) {
      // The seed plots these in its dimensionless time t~ = omega_n t (eq 4.15): the same histogram in t~.
      std::vector<double> centres, density;
      for (double c : h.centres) centres.push_back(c * report.natural_frequency);
      for (double p : h.density) density.push_back(p / report.natural_frequency);
      table.columns.push_back({name + "_dimensionless", "1", centres});
      table.columns.push_back({"density_dimensionless", "1", density});
    }
    sink.table(std::move(table));
    Plot plot;
    plot.name = "mc/" + stem + "_density";
    plot.title = doc;
    plot.x_label = name + " (" + unit + ")";
    plot.y_label = "density (" + per + ")";
    plot.series = {{"mc/" + stem + "_density", name, "density", "", "Monte Carlo", SeriesStyle::boxes}};
    plot.notes = {"mean = " + post::short_number(m.mean), "n = " + std::to_string(m.count)};
    sink.plot(std::move(plot));
    sink.samples({name, unit, doc, std::move(values)});
  };
  publish("period_s", "period", "s", "stick-slip period of the first cycle, leave to leave (Fig 4.12)", column(0),
          true);
  publish("slip_duration_s", "slip_duration", "s", "first-passage time: first leave to the next entry (Fig 4.13)",
          column(1), true);
  publish("stick_duration_s", "stick_duration", "s", "stick duration of the first cycle", column(2), true);
  publish("mean_period_s", "mean_period", "s", "mean stick-slip period over each sample's complete cycles", column(3),
          true);
  publish("stick_ratio", "stick_ratio", "1",
          "R = stick duration / period over complete cycles (eq 4.40; Figs 4.18-4.24)", column(4), false);
  if (report.rotation)
    publish("stick_entry_x", "stick_entry_x", "1",
            "x = q / 2 pi of the contact DOF at the first entry into stick (random bifurcation, Fig 4.14d)", column(5),
            false);
  const std::vector<double> severity = column(6);
  if (severity.size() < samples)
    sink.scalar("mc.stick_slip_severity_undefined_samples_1", static_cast<double>(samples - severity.size()));
  publish("stick_slip_severity_1", "stick_slip_severity", "1",
          "stick-slip severity (max - min) / (2 mean) of the sliding speed per cycle, mean over the sample's cycles",
          severity, false);
}

}  // namespace drillsim::model_mc
