#include "comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "study_runner.hpp"

namespace drillsim::host {

namespace {

const Table& find_table(const ResultStore& store, const Comparison& c, const std::string& case_name,
                        const std::string& name) {
  const std::string full = case_name + "/" + name;
  std::string available;
  for (const auto& t : store.tables) {
    if (t.name == full) return t;
    if (t.name.rfind(case_name + "/", 0) == 0)
      available += (available.empty() ? "" : ", ") + t.name.substr(case_name.size() + 1);
  }
  throw RunError("comparison '" + c.name + "': case '" + case_name + "' wrote no table '" + name +
                 "' (it wrote: " + (available.empty() ? std::string("none") : available) + ")");
}

const Column* find_column(const Table& t, const std::string& name) {
  for (const auto& column : t.columns)
    if (column.name == name) return &column;
  return nullptr;
}

std::string stem(const std::string& table) {
  const auto slash = table.rfind('/');
  return slash == std::string::npos ? table : table.substr(slash + 1);
}

/// L1 distance of every density column the two tables share, over the shared abscissa (cell centres, each
/// cell as wide as the spacing to its neighbour). With the reference's sample count N (> 0), also the L1 that
/// sampling noise alone gives: a histogram of N samples misses p_i dx in cell i by |B - N p_i dx| / N with B
/// binomial, whose mean is sqrt(2 / pi) sqrt(p_i dx / N) while p_i dx << 1 << N p_i dx, so
///   floor = sqrt(2 / (pi N)) sum_i sqrt(p_i dx_i),
/// p the mean of the two densities. An L1 near the floor is noise; well above it, a real difference.
/// KK of a column named point_KK (the solvers' name of output instant KK, summary.json's too), so that the L1 table
/// numbers its rows as every other file does; a column named otherwise gives its position.
double point_number(const std::string& name, std::size_t position) {
  const std::string stem = "point_";
  if (name.size() > stem.size() && name.compare(0, stem.size(), stem) == 0 &&
      std::all_of(name.begin() + static_cast<std::ptrdiff_t>(stem.size()), name.end(),
                  [](char c) { return c >= '0' && c <= '9'; }))
    return std::stod(name.substr(stem.size()));
  return static_cast<double>(position);
}

void compare_densities(const Comparison& c, const Table& a, const Table& b, const std::string& label, double samples,
                       ResultStore& store, Json& summary) {
  if (a.columns.empty() || b.columns.empty())
    throw RunError("comparison '" + c.name + "': density table '" + label + "' is empty");
  const auto& xa = a.columns.front().values;
  const auto& xb = b.columns.front().values;
  bool same = xa.size() == xb.size() && xa.size() >= 2;
  for (std::size_t i = 0; same && i < xa.size(); ++i)
    same = std::abs(xa[i] - xb[i]) <= 1e-9 * std::max(1.0, std::abs(xa[i]));
  if (!same)
    throw RunError("comparison '" + c.name + "': the density tables of '" + label +
                   "' are on different grids (first columns differ); give both cases the same grid");
  Table out{"comparisons/" + c.name + "/l1_" + label,
            "L1 distance between the two cases' densities, one row per shared column; `point` is KK of the "
            "density column point_KK (a column named otherwise: its position after the abscissa, from 0)",
            {{"point", "1", {}}, {"l1", "1", {}}}};
  const bool with_floor = samples > 0.0;
  if (with_floor) out.columns.push_back({"l1_noise_floor", "1", {}});
  double worst = 0.0;
  Json& by_column = summary["l1_" + label];
  by_column = Json::object();
  Json* floors = nullptr;
  if (with_floor) {
    floors = &summary["l1_noise_floor_" + label];
    *floors = Json::object();
  }
  for (std::size_t k = 1; k < a.columns.size(); ++k) {
    const Column* other = find_column(b, a.columns[k].name);
    if (other == nullptr) continue;
    double l1 = 0.0, root_sum = 0.0;
    for (std::size_t i = 0; i < xa.size(); ++i) {
      const double width = std::abs(i + 1 < xa.size() ? xa[i + 1] - xa[i] : xa[i] - xa[i - 1]);
      l1 += std::abs(a.columns[k].values[i] - other->values[i]) * width;
      root_sum += std::sqrt(std::max(0.0, 0.5 * (a.columns[k].values[i] + other->values[i])) * width);
    }
    by_column[a.columns[k].name] = l1;
    out.columns[0].values.push_back(point_number(a.columns[k].name, k - 1));
    out.columns[1].values.push_back(l1);
    if (with_floor) {
      const double floor = std::sqrt(2.0 / (3.14159265358979323846 * samples)) * root_sum;
      (*floors)[a.columns[k].name] = floor;
      out.columns[2].values.push_back(floor);
    }
    worst = std::max(worst, l1);
  }
  if (out.columns[1].values.empty())
    throw RunError("comparison '" + c.name + "': the density tables of '" + label + "' share no column");
  by_column["max"] = worst;
  Plot plot;
  plot.name = out.name;
  plot.title = c.name + ": L1 distance of " + label + " (" + c.candidate + " vs " + c.reference + ")";
  plot.x_label = "point KK of " + label + " (output instant point_KK)";
  plot.y_label = "L1 distance";
  plot.series.push_back({out.name, "point", "l1", "", "L1", SeriesStyle::points});
  store.tables.push_back(std::move(out));
  store.plots.push_back(std::move(plot));
}

const Column* stderr_of(const Table& t, const std::string& name) {
  const Column* column = find_column(t, name + "_stderr");
  return column;
}

/// For every shared column X for which either table has a standard-error column X_stderr (a Monte Carlo
/// estimate), the z-score of the difference row by row, z = (b - a) / sqrt(se_a^2 + se_b^2): |z| <= 2 is what
/// sampling noise gives 95 % of the time, so a larger |z| is a real difference (or too few samples).
void compare_z_scores(const Comparison& c, const Table& a, const Table& b, const std::string& label, ResultStore& store,
                      Json& summary) {
  Table out{"comparisons/" + c.name + "/z_" + label,
            "z-score of candidate minus reference, row by row, for every shared column with a standard error",
            {}};
  Json worst = Json::object();
  for (const auto& column : a.columns) {
    const Column* other = find_column(b, column.name);
    const Column* se_a = stderr_of(a, column.name);
    const Column* se_b = stderr_of(b, column.name);
    if (other == nullptr || other->values.size() != column.values.size() || (se_a == nullptr && se_b == nullptr))
      continue;
    if ((se_a != nullptr && se_a->values.size() != column.values.size()) ||
        (se_b != nullptr && se_b->values.size() != column.values.size()))
      continue;
    Column z{column.name, "1", {}};
    double largest = 0.0;
    for (std::size_t i = 0; i < column.values.size(); ++i) {
      const double ea = se_a != nullptr ? se_a->values[i] : 0.0, eb = se_b != nullptr ? se_b->values[i] : 0.0;
      const double difference = other->values[i] - column.values[i];
      const double spread = std::sqrt(ea * ea + eb * eb);
      // A spread at rounding level (every sample in one state, e.g. all on the stick line at t1) carries no
      // statistical meaning: the row's z is 0 if the two agree exactly, NaN (null in JSON) otherwise.
      const double scale = std::max({std::abs(column.values[i]), std::abs(other->values[i]), 1e-300});
      const double value = spread > 1e-12 * scale ? difference / spread
                           : difference == 0.0    ? 0.0
                                                  : std::numeric_limits<double>::quiet_NaN();
      z.values.push_back(value);
      if (std::isfinite(value)) largest = std::max(largest, std::abs(value));
    }
    worst[column.name] = largest;
    out.columns.push_back(std::move(z));
  }
  if (out.columns.empty()) return;
  summary["max_abs_z_" + label] = std::move(worst);
  Json rows = Json::object();
  for (const auto& column : out.columns) {
    Json values = Json::array();
    for (double v : column.values) values.push_back(v);
    rows[column.name] = std::move(values);
  }
  summary["z_" + label] = std::move(rows);
  store.tables.push_back(std::move(out));
}

/// The sample count N of a statistics table: its `samples` column (first row), or 0 without one.
double samples_of(const Table& t) {
  const Column* column = find_column(t, "samples");
  return column != nullptr && !column->values.empty() && column->values.front() > 0.0 ? column->values.front() : 0.0;
}

/// candidate - reference for every column of equal length the tables share, row by row.
void compare_statistics(const Comparison& c, const Table& a, const Table& b, const std::string& label,
                        ResultStore& store, Json& summary) {
  Table out{"comparisons/" + c.name + "/difference_" + label,
            "candidate minus reference, row by row, for every shared column",
            {}};
  Json& by_column = summary["max_abs_difference_" + label];
  by_column = Json::object();
  for (const auto& column : a.columns) {
    const Column* other = find_column(b, column.name);
    if (other == nullptr || other->values.size() != column.values.size()) continue;
    Column difference{column.name, column.unit, {}};
    double largest = 0.0;
    for (std::size_t i = 0; i < column.values.size(); ++i) {
      difference.values.push_back(other->values[i] - column.values[i]);
      largest = std::max(largest, std::abs(difference.values.back()));
    }
    by_column[column.name] = largest;
    out.columns.push_back(std::move(difference));
  }
  if (out.columns.empty())
    throw RunError("comparison '" + c.name + "': the statistics tables of '" + label + "' share no column");
  // a and b live in store.tables: the z-scores read them before anything is added (a push_back may reallocate and
  // leave them dangling), and the difference table goes in ahead of the z-score table, as it is listed.
  const std::size_t position = store.tables.size();
  compare_z_scores(c, a, b, label, store, summary);
  store.tables.insert(store.tables.begin() + static_cast<std::ptrdiff_t>(position), std::move(out));
}

/// One colour scale (the range of both maps) for every plot drawing a matched pair of map arrays.
void share_colour_scales(const Comparison& c, const std::string& pattern_a, const std::string& pattern_b,
                         ResultStore& store, Json& summary) {
  const bool prefix = !pattern_a.empty() && pattern_a.back() == '*';
  const std::string a = c.reference + "/" + (prefix ? pattern_a.substr(0, pattern_a.size() - 1) : pattern_a);
  const std::string b = c.candidate + "/" + (prefix ? pattern_b.substr(0, pattern_b.size() - 1) : pattern_b);
  std::size_t pairs = 0;
  for (const auto& first : store.arrays) {
    if (prefix ? first.name.rfind(a, 0) != 0 : first.name != a) continue;
    const std::string other_name = b + first.name.substr(a.size());
    const Array* second = nullptr;
    for (const auto& candidate : store.arrays)
      if (candidate.name == other_name) second = &candidate;
    if (second == nullptr) continue;
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (const auto* array : {&first, second})
      for (double v : array->data)
        if (std::isfinite(v)) {
          low = std::min(low, v);
          high = std::max(high, v);
        }
    if (!(low < high)) continue;  // constant maps: nothing to share
    for (auto& plot : store.plots)
      if (plot.map_array == first.name || plot.map_array == other_name) {
        plot.colour_min = low;
        plot.colour_max = high;
      }
    ++pairs;
  }
  if (pairs == 0)
    throw RunError("comparison '" + c.name + "': no map array pair matches '" + pattern_a + "' (case '" + c.reference +
                   "') and '" + pattern_b + "' (case '" + c.candidate + "')");
  summary["shared_colour_scales"] = static_cast<double>(pairs);
}

}  // namespace

void compare_cases(const Comparison& c, ResultStore& store, Json& summary) {
  summary["reference"] = c.reference;
  summary["candidate"] = c.candidate;
  // The reference's sample count, for the L1 noise floor: the `samples` column of a statistics table.
  double samples = 0.0;
  for (const auto& [ta, tb] : c.statistics)
    samples = std::max(samples, samples_of(find_table(store, c, c.reference, ta)));
  for (const auto& [ta, tb] : c.densities)
    compare_densities(c, find_table(store, c, c.reference, ta), find_table(store, c, c.candidate, tb), stem(tb),
                      samples, store, summary);
  for (const auto& [ta, tb] : c.statistics)
    compare_statistics(c, find_table(store, c, c.reference, ta), find_table(store, c, c.candidate, tb), stem(tb), store,
                       summary);
  for (const auto& [ma, mb] : c.maps) share_colour_scales(c, ma, mb, store, summary);
}

}  // namespace drillsim::host
