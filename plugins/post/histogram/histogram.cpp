// Post-processor `histogram`: the probability density of every selected SampleSet as a histogram
// (seed Fig 6.7b: density of the surface hoisting drag with its mean, std, skewness and kurtosis listed).
//
// Writes, per set <set> of unit u:
//   table <set>_density: bin_centre (u), density (1/u), density_stderr (1/u, Poisson counting error
//     sqrt(count) / (N width)), count (1), and normal_density (1/u): the normal pdf with the sample mean and
//     std, for judging Gaussianity by eye (omitted when the std is 0 or undefined);
//   plot <set>_density: boxes of the density, the normal curve, and the moments as notes.
#include <cmath>
#include <cstdio>
#include <drillsim/sample_sets.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using drillsim::post::short_number;

// "value +/- error" with the error to two significant digits and the value to the same decimal place
// ("200044 +/- 57", "2.912 +/- 0.069"); scientific notation for very large or small magnitudes.
std::string with_error(double value, double error) {
  if (!std::isfinite(value)) return "undefined";
  if (!std::isfinite(error)) return short_number(value);
  char buffer[96];
  const int decimals = error > 0.0 ? 1 - static_cast<int>(std::floor(std::log10(error))) : 6;
  if (decimals >= 0 && decimals <= 9 && std::fabs(value) < 1e9) {
    std::snprintf(buffer, sizeof buffer, "%.*f +/- %.*f", decimals, value, decimals, error);
  } else if (decimals < 0 && std::fabs(value) < 1e15) {
    const double scale = std::pow(10.0, -decimals);
    std::snprintf(buffer, sizeof buffer, "%.0f +/- %.0f", std::round(value / scale) * scale,
                  std::round(error / scale) * scale);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.6g +/- %.2g", value, error);
  }
  return buffer;
}

class HistogramPostProcessor final : public drillsim::PostProcessor {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::texts("quantities", "names of the SampleSets to analyse; empty = every set the solver publishes")
            .otherwise(std::vector<std::string>{}),
        drillsim::integer("bins", "number of bins; 0 = automatic (Freedman-Diaconis, clamped to [10, 200])")
            .within(0, 100000)
            .otherwise(std::int64_t{0}),
        drillsim::reals("range", "set unit",
                        "[low, high] of the bins in each set's own SI unit; omitted = sample min/max + half a bin")
            .optional_without_default(),
    };
  }

  explicit HistogramPostProcessor(const drillsim::ParameterSet& p) : quantities_(p.texts("quantities")) {
    const std::int64_t bins = p.integer("bins");
    if (bins < 0 || bins > 100000) {
      throw std::invalid_argument("histogram: 'bins' must satisfy 0 <= bins <= 100000, got " + std::to_string(bins));
    }
    binning_.bins = static_cast<std::size_t>(bins);
    if (p.has("range")) {
      const std::vector<double>& range = p.reals("range");
      if (range.size() != 2 || !(std::isfinite(range[0]) && std::isfinite(range[1]) && range[0] < range[1])) {
        std::string found;
        for (double v : range) found += (found.empty() ? "" : ", ") + short_number(v);
        throw std::invalid_argument("histogram: 'range' must be [low, high] with low < high, got [" + found + "]");
      }
      binning_.low = range[0];
      binning_.high = range[1];
    }
  }

  drillsim::Status analyse(const std::vector<drillsim::SampleSet>& sets, drillsim::ResultSink& sink) noexcept override {
    try {
      std::vector<const drillsim::SampleSet*> selected;
      DRILLSIM_TRY(drillsim::post::select_sets("histogram", sets, quantities_, selected));
      for (const drillsim::SampleSet* set : selected) DRILLSIM_TRY(analyse_one(*set, sink));
      return drillsim::Status::ok();
    } catch (const std::exception& error) {
      return drillsim::Status::failure(std::string("histogram: ") + error.what());
    }
  }

 private:
  drillsim::Status analyse_one(const drillsim::SampleSet& set, drillsim::ResultSink& sink) const {
    drillsim::stats::Histogram h;
    drillsim::stats::Moments m;
    try {
      h = drillsim::stats::histogram_density(set.values.data(), set.values.size(), binning_);
      m = drillsim::stats::moments(set.values.data(), set.values.size());
    } catch (const std::invalid_argument& error) {
      return drillsim::Status::invalid("histogram: set '" + set.name + "': " + error.what());
    }
    const std::string density_unit = drillsim::post::reciprocal_unit(set.unit);
    const std::string name = set.name + "_density";

    drillsim::Table table;
    table.name = name;
    table.doc = "Probability density of " + set.name + " from " + std::to_string(h.total) + " samples, bin width " +
                short_number(h.width) + " " + set.unit + "; density_stderr = sqrt(count)/(N width)" +
                (h.outside > 0 ? "; " + std::to_string(h.outside) + " samples outside the range" : "") +
                "; normal_density = normal pdf with the sample mean and std";
    table.columns.push_back({"bin_centre", set.unit, h.centres});
    table.columns.push_back({"density", density_unit, h.density});
    table.columns.push_back({"density_stderr", density_unit, h.density_stderr});
    table.columns.push_back({"count", "1", h.counts});
    const bool has_normal = std::isfinite(m.std) && m.std > 0.0;
    if (has_normal) {
      std::vector<double> normal(h.centres.size());
      for (std::size_t i = 0; i < normal.size(); ++i) {
        const double u = (h.centres[i] - m.mean) / m.std;
        normal[i] = std::exp(-0.5 * u * u) / (m.std * 2.5066282746310005024157652848110);
      }
      table.columns.push_back({"normal_density", density_unit, std::move(normal)});
    }
    sink.table(std::move(table));

    drillsim::Plot plot;
    plot.name = name;
    plot.title = "Probability density of " + (set.doc.empty() ? set.name : set.doc);
    plot.x_label = drillsim::post::quantity_label(set);
    plot.y_label = "probability density (" + density_unit + ")";
    plot.series.push_back({name, "bin_centre", "density", "", "Monte Carlo histogram", drillsim::SeriesStyle::boxes});
    if (has_normal) {
      plot.series.push_back(
          {name, "bin_centre", "normal_density", "", "normal, same mean and std", drillsim::SeriesStyle::line});
    }
    const std::string unit = set.unit == "1" ? "" : " " + set.unit;
    plot.notes.push_back("N = " + std::to_string(m.count));
    plot.notes.push_back("mean = " + with_error(m.mean, m.mean_stderr) + unit);
    plot.notes.push_back("std = " + with_error(m.std, m.std_stderr) + unit);
    plot.notes.push_back("skewness = " + with_error(m.skewness, m.skewness_stderr));
    plot.notes.push_back("kurtosis = " + with_error(m.kurtosis, m.kurtosis_stderr));
    plot.notes.push_back("(+/- 1 standard error; normal theory for skewness, kurtosis)");
    if (h.outside > 0) plot.notes.push_back(std::to_string(h.outside) + " samples outside the range");
    sink.plot(std::move(plot));
    return drillsim::Status::ok();
  }

  std::vector<std::string> quantities_;
  drillsim::stats::Binning binning_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(HistogramPostProcessor, "histogram", "1.0.0",
                       "probability density histogram of each SampleSet (table + plot with the moments)")
