// Plot -> gnuplot script + data files (see gnuplot_script.hpp).
#include "gnuplot_script.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace drillsim::post {
namespace {

// Viridis at five stops: perceptually uniform and readable in grey-scale print.
constexpr const char* palette =
    "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n";

const Table* find_table(const ResultStore& store, const std::string& name) {
  for (const Table& table : store.tables) {
    if (table.name == name) return &table;
  }
  return nullptr;
}

const Column* find_column(const Table& table, const std::string& name) {
  for (const Column& column : table.columns) {
    if (column.name == name) return &column;
  }
  return nullptr;
}

const Array* find_array(const ResultStore& store, const std::string& name) {
  for (const Array& array : store.arrays) {
    if (array.name == name) return &array;
  }
  return nullptr;
}

// %.17g keeps every digit; gnuplot reads "NaN" as undefined and leaves a gap, so infinities become NaN too.
void put_number(std::ostream& out, double value) {
  if (!std::isfinite(value)) {
    out << "NaN";
    return;
  }
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out << buffer;
}

Status write_lines(const std::filesystem::path& file, const std::string& content) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << content;
  out.close();
  if (!out) return Status::failure("gnuplot: cannot write the data file '" + file.string() + "'");
  return Status::ok();
}

int draw_order(SeriesStyle style) {
  switch (style) {
    case SeriesStyle::band: return 0;  // the grey band of all samples stays behind everything
    case SeriesStyle::boxes: return 1;
    default: return 2;
  }
}

// Bands after the first with a label of their own get the next of these, translucent, so buckled intervals of
// different modes or operations stay apart and the curves show through; the first keeps the grey of the
// Monte Carlo envelope (seed Fig 6.7a). An unlabelled band continues the previous labelled one.
constexpr const char* band_colours[] = {"#c8c8c8", "#f4a582", "#92c5de", "#d6604d", "#4393c3", "#b2abd2"};

std::string band_clause(int band) {
  if (band == 0) return "with filledcurves fc rgb '#c8c8c8' fs solid 1.0 noborder";
  return std::string("with filledcurves fc rgb '") + band_colours[band % 6] + "' fs transparent solid 0.5 noborder";
}

// Depth is drawn downward, as on every well chart: a y column named like a depth.
bool is_depth(const std::string& column) {
  const std::string suffix = "_depth";
  return column == "depth" || column == "measured_depth" || column == "true_vertical_depth" ||
         (column.size() > suffix.size() && column.compare(column.size() - suffix.size(), suffix.size(), suffix) == 0);
}

// `curve` counts the line and step series drawn so far: each next one gets the next dash pattern, so two
// curves that coincide (the Monte Carlo mean on the deterministic line, seed Fig 6.7a) both stay visible,
// also in grey-scale print.
std::string style_clause(SeriesStyle style, int curve) {
  const std::string dash = " dt " + std::to_string(curve % 5 + 1);
  switch (style) {
    case SeriesStyle::line: return "with lines lw 2" + dash;
    case SeriesStyle::points: return "with points pt 7 ps 0.6";
    case SeriesStyle::band: return "with filledcurves fc rgb '#c8c8c8' fs solid 1.0 noborder";
    case SeriesStyle::steps: return "with steps lw 2" + dash;
    case SeriesStyle::boxes: return "with boxes fc rgb '#7fa7d9' fs solid 0.8 border lc rgb '#1f3f6f'";
  }
  return "with lines";
}

// Cell edges of coordinate centres: midpoints inside, half a neighbouring spacing outside.
std::vector<double> cell_edges(const std::vector<double>& centres) {
  const std::size_t n = centres.size();
  std::vector<double> edges(n + 1);
  if (n == 1) {
    edges[0] = centres[0] - 0.5;
    edges[1] = centres[0] + 0.5;
    return edges;
  }
  for (std::size_t i = 1; i < n; ++i) edges[i] = 0.5 * (centres[i - 1] + centres[i]);
  edges[0] = centres[0] - 0.5 * (centres[1] - centres[0]);
  edges[n] = centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]);
  return edges;
}

bool is_uniform(const std::vector<double>& centres) {
  if (centres.size() < 3) return true;
  const double step = (centres.back() - centres.front()) / static_cast<double>(centres.size() - 1);
  for (std::size_t i = 1; i < centres.size(); ++i) {
    if (std::fabs(centres[i] - centres[i - 1] - step) > 1e-6 * std::fabs(step)) return false;
  }
  return true;
}

bool is_increasing(const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1])) return false;
  }
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

struct MapLayer {
  std::string clause;  // the plot command's first element
  std::string settings;
};

Status make_map(const Plot& plot, const ResultStore& store, const GnuplotScriptOptions& options, MapLayer& layer,
                bool& has_data) {
  const std::string where = "gnuplot: plot '" + plot.name + "'";
  const Array* map = find_array(store, plot.map_array);
  const Array* xs = find_array(store, plot.x_array);
  const Array* ys = find_array(store, plot.y_array);
  if (map == nullptr) return Status::invalid(where + ": map_array '" + plot.map_array + "' is not in the result store");
  if (xs == nullptr) return Status::invalid(where + ": x_array '" + plot.x_array + "' is not in the result store");
  if (ys == nullptr) return Status::invalid(where + ": y_array '" + plot.y_array + "' is not in the result store");
  const std::size_t nx = xs->data.size(), ny = ys->data.size();
  if (map->shape.size() != 2 || map->shape[0] != ny || map->shape[1] != nx || map->data.size() != nx * ny) {
    return Status::invalid(where + ": map_array '" + map->name + "' must have shape {ny, nx} = {" + std::to_string(ny) +
                           ", " + std::to_string(nx) + "} to match its coordinate arrays");
  }
  if (nx == 0 || ny == 0) return Status::ok();
  if (!is_increasing(xs->data) || !is_increasing(ys->data)) {
    return Status::invalid(where + ": coordinate arrays '" + xs->name + "' and '" + ys->name +
                           "' must be finite and strictly increasing");
  }
  has_data = std::any_of(map->data.begin(), map->data.end(), [](double v) { return std::isfinite(v); });
  const std::vector<double> x_edges = cell_edges(xs->data), y_edges = cell_edges(ys->data);
  const bool uniform = is_uniform(xs->data) && is_uniform(ys->data);

  std::ostringstream data;
  for (std::size_t iy = 0; iy < ny; ++iy) {
    for (std::size_t ix = 0; ix < nx; ++ix) {
      put_number(data, xs->data[ix]);
      data << ' ';
      put_number(data, ys->data[iy]);
      if (!uniform) {
        data << ' ';
        put_number(data, 0.5 * (x_edges[ix + 1] - x_edges[ix]));
        data << ' ';
        put_number(data, 0.5 * (y_edges[iy + 1] - y_edges[iy]));
      }
      data << ' ';
      put_number(data, map->data[iy * nx + ix]);
      data << '\n';
    }
    data << '\n';  // gnuplot's scan-line separator
  }
  const std::filesystem::path file = options.work_folder / (options.file_stem + "_map.dat");
  DRILLSIM_TRY(write_lines(file, data.str()));

  std::ostringstream settings;
  settings.precision(17);
  settings << palette;
  settings << "set xrange [" << x_edges.front() << ":" << x_edges.back() << "]\n";
  settings << "set yrange [" << y_edges.front() << ":" << y_edges.back() << "]\n";
  settings << "set cblabel " << gnuplot_string(plot.colour_label) << "\n";
  // A shared scale when the plot asks for one; else gnuplot's own, except for a constant map (e.g. a
  // density before any probability has left the stick line), where gnuplot would warn about an empty range.
  double low = plot.colour_min, high = plot.colour_max;
  if (!(std::isfinite(low) && std::isfinite(high) && low < high)) {
    low = std::numeric_limits<double>::infinity();
    high = -low;
    for (double v : map->data)
      if (std::isfinite(v)) {
        low = std::min(low, v);
        high = std::max(high, v);
      }
    if (low < high)
      low = high = std::nan("");  // varies: leave it to gnuplot
    else if (std::isfinite(low))
      high = low + 1.0;
  }
  if (std::isfinite(low) && std::isfinite(high)) settings << "set cbrange [" << low << ":" << high << "]\n";
  settings << "set grid front lc rgb '#ffffff' lw 0.5\n";
  settings << "set rmargin 16\n";  // room for the colour box and its rotated label
  layer.settings = settings.str();
  // A uniform grid renders as an image (compact in SVG); a non-uniform one as one filled box per cell.
  layer.clause = gnuplot_string(file.string()) +
                 (uniform ? " using 1:2:3 with image notitle"
                          : " using 1:2:3:4:5 with boxxyerror fs solid 1.0 noborder lc palette notitle");
  return Status::ok();
}

struct Range {
  double low = std::numeric_limits<double>::infinity(), high = -std::numeric_limits<double>::infinity();
  void add(double v) {
    low = std::min(low, v);
    high = std::max(high, v);
  }
  [[nodiscard]] bool degenerate() const { return std::isfinite(low) && low == high; }
  [[nodiscard]] double span() const { return std::isfinite(low) ? high - low : 0.0; }
};

// A constant axis (the plan view of a well in one vertical plane, a flat profile) makes gnuplot warn "empty
// range" and pick [-1:1]; a range as wide as the other axis's, centred on the value, keeps the picture in
// proportion and the user's terminal quiet.
std::string degenerate_range(const char* axis, const Range& range, const Range& other, bool downward) {
  if (!range.degenerate()) return "";
  const double half = other.span() > 0.0 ? 0.5 * other.span() : std::max(1.0, 0.1 * std::fabs(range.low));
  std::ostringstream out;
  out.precision(17);
  const double low = range.low - half, high = range.low + half;
  out << "set " << axis << "range [" << (downward ? high : low) << ":" << (downward ? low : high) << "]\n";
  return out.str();
}

// A round tick step near span / 5: 1, 2 or 5 times a power of ten.
double tick_step(double span) {
  const double raw = span / 5.0, power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10.0 * power;
}

// The 3-D view: equal scales on all three axes (a well 3 km deep and 1 km out looks like one), in a cube whose
// side is the largest span (the horizontal ranges widened around the path, so the figure fits its frame), a
// constant axis (a well in one vertical plane) included. gnuplot does not reverse a 3-D axis, so a depth goes
// into the data file negated (up is shallow) and the z tics are labelled with the depth itself.
std::string three_d_settings(const Plot& plot, const ResultStore& store, const Range& x, const Range& y, const Range& z,
                             bool z_down) {
  double side = std::max({x.span(), y.span(), z.span()});
  if (!(side > 0.0)) side = std::max(1.0, 0.2 * std::fabs(z.low));
  std::ostringstream out;
  out.precision(17);
  for (const auto& [axis, r] : {std::pair<const char*, const Range*>{"x", &x}, {"y", &y}}) {
    const double centre = 0.5 * (r->low + r->high);
    out << "set " << axis << "range [" << centre - 0.5 * side << ":" << centre + 0.5 * side << "]\n";
  }
  double low = z.low, high = z.high;
  if (!(high > low)) {
    low -= 0.5 * side;
    high += 0.5 * side;
  }
  if (z_down) {
    out << "set zrange [" << 0.0 - high << ":" << 0.0 - low << "]\n";  // 0 - 0 is +0, not -0
    const double step = tick_step(high - low);
    std::string tics;
    for (double depth = std::ceil(low / step) * step; depth <= high + 1e-9 * step; depth += step) {
      char label[48];
      std::snprintf(label, sizeof label, "%.10g", depth == 0.0 ? 0.0 : depth);
      std::ostringstream position;
      position.precision(17);
      position << 0.0 - depth;
      tics += (tics.empty() ? "" : ", ") + gnuplot_string(label) + " " + position.str();
    }
    out << "set ztics (" << tics << ")\n";
  } else {
    out << "set zrange [" << low << ":" << high << "]\n";
    out << "set format z '%.10g'\n";
  }
  // The z axis is named after the first series's z column and its unit ("true vertical depth (ft)" under field
  // units): a Plot has no z label of its own.
  const PlotSeries& first = plot.series.front();
  std::string label = first.y_high;
  std::replace(label.begin(), label.end(), '_', ' ');
  if (const Table* table = find_table(store, first.table))
    if (const Column* column = find_column(*table, first.y_high); column != nullptr && !column->unit.empty())
      label += " (" + column->unit + ")";
  out << "set zlabel " << gnuplot_string(label + (z_down ? ", downward" : "")) << " rotate parallel\n";
  out << "set view 60, 30, 0.9\n";
  out << "set view equal xyz\n";
  out << "set xyplane relative 0\n";
  out << "set border 4095 lw 0.8 lc rgb '#a0a0a0'\n";  // the whole box: where the surface and TD lie
  return out.str();
}

}  // namespace

std::string gnuplot_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '\\': out += "\\\\"; break;
      case '"': out += "\\\""; break;
      case '\n': out += "\\n"; break;
      case '\r': break;
      default: out += c;
    }
  }
  return out + "\"";
}

Status make_gnuplot_script(const Plot& plot, const ResultStore& store, const std::vector<GnuplotOutput>& outputs,
                           const GnuplotScriptOptions& options, std::string& script, std::string& skipped) {
  script.clear();
  skipped.clear();
  const std::string where = "gnuplot: plot '" + plot.name + "'";
  if (plot.series.empty() && plot.map_array.empty()) {
    return Status::invalid(where + " has neither series nor a map_array");
  }

  std::vector<std::string> clauses;
  bool any_data = false, any_title = false;
  int curves = 0, titles = 0, bands = -1;
  Range x_range, y_range, z_range;  // of the curves (bands span what the curves need)
  // A line or points series with a third column (y_high, the z of a 3-D curve; a band's upper edge otherwise)
  // makes the figure 3-D, e.g. a well path (east, north, TVD): splot, every series a curve.
  const bool three_d = std::any_of(plot.series.begin(), plot.series.end(), [](const PlotSeries& s) {
    return s.style != SeriesStyle::band && !s.y_high.empty();
  });
  if (three_d && !plot.map_array.empty()) return Status::invalid(where + ": a 3-D plot cannot also draw a map");
  const bool z_down = three_d && is_depth(plot.series.front().y_high);
  for (const PlotSeries& series : plot.series)
    if (three_d && series.style == SeriesStyle::band)
      return Status::invalid(where + ": a 3-D plot draws curves and points, not bands");
  // Bands (shaded intervals) follow the curves' axes: they decide nothing.
  bool depth_down = false;
  for (const PlotSeries& series : plot.series) {
    if (series.style == SeriesStyle::band) continue;
    depth_down = is_depth(series.y);
    if (!depth_down) break;
  }
  MapLayer map;
  if (!plot.map_array.empty()) {
    bool map_data = false;
    DRILLSIM_TRY(make_map(plot, store, options, map, map_data));
    if (map_data) clauses.push_back(map.clause);
    any_data = any_data || map_data;
  }

  std::vector<std::size_t> order(plot.series.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return draw_order(plot.series[a].style) < draw_order(plot.series[b].style);
  });
  for (std::size_t k : order) {
    const PlotSeries& series = plot.series[k];
    const std::string which = where + ", series " + std::to_string(k) + " ('" + series.label + "')";
    const Table* table = find_table(store, series.table);
    if (table == nullptr) return Status::invalid(which + ": table '" + series.table + "' is not in the result store");
    std::vector<const Column*> columns;
    std::vector<std::string> names = {series.x, series.y};
    if (three_d) {
      if (series.y_high.empty())
        return Status::invalid(which + ": a 3-D plot needs a z column (y_high) in every series");
      names.push_back(series.y_high);
    }
    if (series.style == SeriesStyle::band) {
      if (series.y_high.empty()) return Status::invalid(which + ": a band needs y_high (the upper edge)");
      names.push_back(series.y_high);
    }
    for (const std::string& name : names) {
      const Column* column = find_column(*table, name);
      if (column == nullptr)
        return Status::invalid(which + ": table '" + table->name + "' has no column '" + name + "'");
      if (column->values.size() != table->columns.front().values.size()) {
        return Status::invalid(which + ": table '" + table->name + "' has columns of different lengths");
      }
      columns.push_back(column);
    }
    std::ostringstream data;
    bool finite = false;
    for (std::size_t r = 0; r < columns[0]->values.size(); ++r) {
      bool row_finite = true;
      for (std::size_t c = 0; c < columns.size(); ++c) {
        if (c) data << ' ';
        put_number(data, c == 2 && z_down ? -columns[c]->values[r] : columns[c]->values[r]);
        row_finite = row_finite && std::isfinite(columns[c]->values[r]);
      }
      data << '\n';
      finite = finite || row_finite;
      if (row_finite && series.style != SeriesStyle::band) {
        x_range.add(columns[0]->values[r]);
        y_range.add(columns[1]->values[r]);
        if (three_d) z_range.add(columns[2]->values[r]);
      }
    }
    if (!finite) continue;  // gnuplot stops on a series without a single point
    const std::filesystem::path file =
        options.work_folder / (options.file_stem + "_series" + std::to_string(k) + ".dat");
    DRILLSIM_TRY(write_lines(file, data.str()));
    const std::string using_clause = series.style == SeriesStyle::band || three_d ? " using 1:2:3 " : " using 1:2 ";
    const std::string title = series.label.empty() ? "notitle" : "title " + gnuplot_string(series.label);
    any_title = any_title || !series.label.empty();
    titles += series.label.empty() ? 0 : 1;
    if (series.style == SeriesStyle::band && (bands < 0 || !series.label.empty())) ++bands;
    const std::string style =
        series.style == SeriesStyle::band ? band_clause(bands) : style_clause(series.style, curves);
    clauses.push_back(gnuplot_string(file.string()) + using_clause + style + " " + title);
    if (series.style == SeriesStyle::line || series.style == SeriesStyle::steps) ++curves;
    any_data = true;
  }
  if (!any_data) {
    skipped = "plot '" + plot.name + "' has no finite data: skipped";
    return Status::ok();
  }

  std::ostringstream out;
  out.precision(17);
  out << "# drillsim plot '" << plot.name << "'\n";
  out << "set encoding utf8\n";
  out << "set title " << gnuplot_string(plot.title) << " font ',14'\n";
  out << "set xlabel " << gnuplot_string(plot.x_label) << "\n";
  out << "set ylabel " << gnuplot_string(plot.y_label) << "\n";
  out << "set grid back lc rgb '#d9d9d9'\n";
  out << "set colorsequence podo\n";
  out << "set border lw 1.2\n";
  // Plain numbers up to 10 digits (1225000, not 1.225e+06), exponents only where they are shorter. The colour
  // bar's are padded to 8 characters: gnuplot places the rotated colour-box label by the format's width, and with
  // none it drew "hookload surface, std (N)" across 5-digit ticks (28000).
  out << "set format x '%.10g'\nset format y '%.10g'\nset format cb '%8.10g'\n";
  if (three_d) {
    out << three_d_settings(plot, store, x_range, y_range, z_range, z_down);
  } else if (plot.map_array.empty()) {
    out << degenerate_range("x", x_range, y_range, false);
    const std::string y = degenerate_range("y", y_range, x_range, depth_down);
    out << (y.empty() && depth_down ? std::string("set yrange [*:*] reverse\n") : y);
  }
  // Well charts carry many curves (every operation, limits, shaded intervals) that fan out over the whole
  // frame: their key goes outside it, on the right, where it can hide nothing.
  if (any_title && three_d)
    out << "set key top right opaque box\n";
  else if (any_title)
    out << (depth_down ? "set key outside right top box\n" : "set key top right opaque box\n");
  else
    out << "unset key\n";
  if (plot.log_x) out << "set logscale x\n";
  if (plot.log_y) out << "set logscale y\n";
  if (!plot.notes.empty()) {
    std::string notes;
    for (const std::string& note : plot.notes) notes += (notes.empty() ? "" : "\n") + note;
    out << "set style textbox opaque border lc rgb '#808080'\n";
    out << "set label 1 " << gnuplot_string(notes) << " at graph 0.02, graph 0.97 left front boxed\n";
  }
  // Room above the data for the notes and the key, so neither hides a curve or a histogram peak: a text
  // line of the 12 pt font is about 20 px, the plot area about 85 % of the image height. A map has fixed
  // ranges (its cells fill the frame) and keeps the notes inside.
  std::size_t note_lines = 0;
  for (const std::string& note : plot.notes) note_lines += 1 + std::count(note.begin(), note.end(), '\n');
  const std::size_t top_lines = std::max<std::size_t>(note_lines, static_cast<std::size_t>(titles));
  if (plot.map_array.empty() && top_lines > 0 && !depth_down && !three_d) {
    const double band = std::min(0.6, (20.0 * static_cast<double>(top_lines) + 20.0) / (0.85 * options.height));
    out << "set offsets graph 0, graph 0, graph " << band / (1.0 - band) << ", graph 0\n";
  }
  out << map.settings;
  std::string command = three_d ? "splot " : "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) command += (i ? ", \\\n     " : "") + clauses[i];
  for (const GnuplotOutput& output : outputs) {
    out << "set terminal " << output.terminal << " size " << options.width << "," << options.height
        << " noenhanced font 'sans,12'" << (output.terminal == "svg" ? " background rgb 'white'" : "") << "\n";
    out << "set output " << gnuplot_string(output.file.string()) << "\n";
    out << command << "\n";
    out << "unset output\n";
  }
  script = out.str();
  return Status::ok();
}

}  // namespace drillsim::post
