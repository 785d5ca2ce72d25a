// Post-processor `histogram_2d`: joint probability density of two SampleSets of equal length, e.g. bit
// angle and bit speed at one instant (seed eq 3.18: p = n_cell / (N dq dq'), Fig 3.8).
//
// Writes, for sets <x> (unit ux) and <y> (unit uy), with <base> = <y>_vs_<x>:
//   array <base>/density        shape {ny, nx}, unit 1/(ux uy), dimension_names {<y>, <x>}
//   array <base>/density_stderr shape {ny, nx}, Poisson counting error sqrt(n_cell) / (N dx dy)
//   arrays <base>/x (nx cell centres, ux) and <base>/y (ny cell centres, uy)
//   plot <base>_density: the density map.
#include <cmath>
#include <drillsim/sample_sets.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using drillsim::post::short_number;

drillsim::stats::Binning read_binning(const drillsim::ParameterSet& p, const std::string& bins_key,
                                      const std::string& range_key) {
  drillsim::stats::Binning binning;
  const std::int64_t bins = p.integer(bins_key);
  if (bins < 0 || bins > 10000) {
    throw std::invalid_argument("histogram_2d: '" + bins_key + "' must satisfy 0 <= " + bins_key + " <= 10000, got " +
                                std::to_string(bins));
  }
  binning.bins = static_cast<std::size_t>(bins);
  if (p.has(range_key)) {
    const std::vector<double>& range = p.reals(range_key);
    if (range.size() != 2 || !(std::isfinite(range[0]) && std::isfinite(range[1]) && range[0] < range[1])) {
      std::string found;
      for (double v : range) found += (found.empty() ? "" : ", ") + short_number(v);
      throw std::invalid_argument("histogram_2d: '" + range_key + "' must be [low, high] with low < high, got [" +
                                  found + "]");
    }
    binning.low = range[0];
    binning.high = range[1];
  }
  return binning;
}

const drillsim::SampleSet* find_set(const std::vector<drillsim::SampleSet>& sets, const std::string& name) {
  for (const drillsim::SampleSet& set : sets) {
    if (set.name == name) return &set;
  }
  return nullptr;
}

class Histogram2DPostProcessor final : public drillsim::PostProcessor {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::text("x", "name of the SampleSet on the horizontal axis"),
        drillsim::text("y", "name of the SampleSet on the vertical axis"),
        drillsim::integer("bins_x", "cells along x; 0 = automatic (Freedman-Diaconis, clamped to [10, 200])")
            .within(0, 10000)
            .otherwise(std::int64_t{0}),
        drillsim::integer("bins_y", "cells along y; 0 = automatic (Freedman-Diaconis, clamped to [10, 200])")
            .within(0, 10000)
            .otherwise(std::int64_t{0}),
        drillsim::reals("x_range", "unit of x", "[low, high] along x; omitted = sample min/max + half a cell")
            .optional_without_default(),
        drillsim::reals("y_range", "unit of y", "[low, high] along y; omitted = sample min/max + half a cell")
            .optional_without_default(),
    };
  }

  explicit Histogram2DPostProcessor(const drillsim::ParameterSet& p)
      : x_(p.text("x")),
        y_(p.text("y")),
        x_binning_(read_binning(p, "bins_x", "x_range")),
        y_binning_(read_binning(p, "bins_y", "y_range")) {
    if (x_.empty()) throw std::invalid_argument("histogram_2d: 'x' must name a SampleSet, got an empty string");
    if (y_.empty()) throw std::invalid_argument("histogram_2d: 'y' must name a SampleSet, got an empty string");
  }

  drillsim::Status analyse(const std::vector<drillsim::SampleSet>& sets, drillsim::ResultSink& sink) noexcept override {
    try {
      std::vector<const drillsim::SampleSet*> pair;
      for (const std::string* name : {&x_, &y_}) {
        const drillsim::SampleSet* set = find_set(sets, *name);
        if (set == nullptr) {
          std::string available;
          for (const drillsim::SampleSet& s : sets) available += (available.empty() ? "" : ", ") + s.name;
          return drillsim::Status::invalid(
              "histogram_2d: '" + std::string(name == &x_ ? "x" : "y") + "' names '" + *name +
              "', which the solver did not publish; available: " + (available.empty() ? "(none)" : available));
        }
        pair.push_back(set);
      }
      const drillsim::SampleSet& x = *pair[0];
      const drillsim::SampleSet& y = *pair[1];
      if (x.values.size() != y.values.size()) {
        return drillsim::Status::invalid("histogram_2d: sets '" + x.name + "' and '" + y.name +
                                         "' must have the same number of samples, got " +
                                         std::to_string(x.values.size()) + " and " + std::to_string(y.values.size()));
      }
      drillsim::stats::Histogram2D h;
      try {
        h = drillsim::stats::histogram_density_2d(x.values.data(), y.values.data(), x.values.size(), x_binning_,
                                                  y_binning_);
      } catch (const std::invalid_argument& error) {
        return drillsim::Status::invalid("histogram_2d: sets '" + x.name + "', '" + y.name + "': " + error.what());
      }
      publish(x, y, h, sink);
      return drillsim::Status::ok();
    } catch (const std::exception& error) {
      return drillsim::Status::failure(std::string("histogram_2d: ") + error.what());
    }
  }

 private:
  static void publish(const drillsim::SampleSet& x, const drillsim::SampleSet& y, const drillsim::stats::Histogram2D& h,
                      drillsim::ResultSink& sink) {
    const std::string base = y.name + "_vs_" + x.name;
    const std::string density_unit = drillsim::post::reciprocal_unit(drillsim::post::product_unit(x.unit, y.unit));
    const std::vector<std::pair<std::string, std::string>> attributes = {
        {"samples", std::to_string(h.total)},
        {"samples_outside", std::to_string(h.outside)},
        {"cell_width_x", short_number(h.x_axis.width) + " " + x.unit},
        {"cell_width_y", short_number(h.y_axis.width) + " " + y.unit},
    };

    drillsim::Array density;
    density.name = base + "/density";
    density.unit = density_unit;
    density.doc =
        "joint probability density of (" + x.name + ", " + y.name + "), p = n_cell / (N dx dy) (seed eq 3.18)";
    density.shape = {h.ny, h.nx};
    density.dimension_names = {y.name, x.name};
    density.data = h.density;
    density.attributes = attributes;
    sink.array(density);

    drillsim::Array error = density;
    error.name = base + "/density_stderr";
    error.doc = "standard error of the density, sqrt(n_cell) / (N dx dy)";
    error.data = h.density_stderr;
    sink.array(std::move(error));

    sink.array({base + "/x", x.unit, "cell centres along " + x.name, {h.nx}, {x.name}, h.x_axis.centres, {}});
    sink.array({base + "/y", y.unit, "cell centres along " + y.name, {h.ny}, {y.name}, h.y_axis.centres, {}});

    drillsim::Plot plot;
    plot.name = base + "_density";
    plot.title =
        "Joint probability density of " + (y.doc.empty() ? y.name : y.doc) + " and " + (x.doc.empty() ? x.name : x.doc);
    plot.x_label = drillsim::post::quantity_label(x);
    plot.y_label = drillsim::post::quantity_label(y);
    plot.map_array = density.name;
    plot.x_array = base + "/x";
    plot.y_array = base + "/y";
    plot.colour_label = "probability density (" + density_unit + ")";
    plot.notes.push_back("N = " + std::to_string(h.total));
    if (h.outside > 0) plot.notes.push_back(std::to_string(h.outside) + " samples outside the range");
    sink.plot(std::move(plot));
  }

  std::string x_, y_;
  drillsim::stats::Binning x_binning_, y_binning_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(Histogram2DPostProcessor, "histogram_2d", "1.0.0",
                       "joint probability density of two SampleSets (seed eq 3.18) as an array and a density map")
