// What a study produces. Solvers and post-processors write into a ResultSink; the host keeps everything
// in memory per case, and writer post-processors turn it into files (CSV, HDF5, PNG/SVG) at the end.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace drillsim {

struct Column {
  std::string name;
  std::string unit;  // SI, "1" if dimensionless
  std::vector<double> values;
};

/// A CSV table; every column has the same length.
struct Table {
  std::string name;  // file stem, may contain '/' for a subfolder
  std::string doc;
  std::vector<Column> columns;
};

/// An HDF5 dataset, row-major.
struct Array {
  std::string name;  // dataset path, e.g. "density/slip"
  std::string unit;
  std::string doc;
  std::vector<std::size_t> shape;
  std::vector<std::string> dimension_names;
  std::vector<double> data;
  std::vector<std::pair<std::string, std::string>> attributes;
};

enum class SeriesStyle { line, points, band, steps, boxes };

/// One curve of a plot, read from columns of a table in the same result store.
struct PlotSeries {
  std::string table;
  std::string x, y;
  std::string y_high;  // for SeriesStyle::band: y is the lower edge
  std::string label;
  SeriesStyle style = SeriesStyle::line;
};

/// A figure. Either xy series from tables, or a 2-D density map from an Array of shape {ny, nx} with
/// coordinate vectors in `x_array` / `y_array` (1-D arrays in the store).
struct Plot {
  std::string name;  // file stem
  std::string title;
  std::string x_label, y_label;  // with units, e.g. "measured depth (m)"
  std::vector<PlotSeries> series;
  std::string map_array, x_array, y_array, colour_label;
  bool log_x = false, log_y = false;
  std::vector<std::string> notes;  // printed in the corner, e.g. "mean = 1.2e5 N"
  // Colour scale of a map; NaN: from the data. Plots meant to be read side by side (path integration and
  // Monte Carlo densities) share one, so equal colours mean equal densities.
  double colour_min = std::numeric_limits<double>::quiet_NaN();
  double colour_max = std::numeric_limits<double>::quiet_NaN();
};

/// One value per Monte Carlo sample of a named quantity, handed to the analysis post-processors.
struct SampleSet {
  std::string name;  // summary key with unit suffix, e.g. "hookload_surface_N"
  std::string unit;
  std::string doc;
  std::vector<double> values;
};

class ResultSink {
 public:
  ResultSink() = default;
  ResultSink(const ResultSink&) = delete;
  ResultSink& operator=(const ResultSink&) = delete;
  virtual ~ResultSink();

  /// A summary.json entry; dots nest ("hookload_surface_N.mean"). The key ends in its SI unit.
  virtual void scalar(const std::string& name, double value) = 0;
  virtual void table(Table table) = 0;
  virtual void array(Array array) = 0;
  virtual void plot(Plot plot) = 0;
  virtual void samples(SampleSet set) = 0;
};

/// Everything one run produced, for the writers. Names already carry their case prefix.
struct ResultStore {
  std::vector<Table> tables;
  std::vector<Array> arrays;
  std::vector<Plot> plots;
};

}  // namespace drillsim
