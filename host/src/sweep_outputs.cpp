#include "sweep_outputs.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace drillsim::host {
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  return parts;
}

bool is_statistic(const std::string& s) {
  if (s == "mean" || s == "std" || s == "min" || s == "max" || s == "minimum" || s == "maximum" || s == "skewness" ||
      s == "kurtosis")
    return true;
  return s.size() > 1 && s[0] == 'p' &&
         std::all_of(s.begin() + 1, s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

const std::map<std::string, std::string>& two_token_units() {
  static const std::map<std::string, std::string> two = {
      {"rad_s", "rad/s"}, {"m_s", "m/s"}, {"N_m", "N m"}, {"kg_m2", "kg m^2"}, {"kg_m3", "kg/m^3"}};
  return two;
}

/// Unit tokens of a key, SI and (in summary.json's display block) the field units of docs/units.md. "SI": a
/// benchmark quantity in the SI unit of its response, whatever that is.
const std::map<std::string, std::string>& one_token_units() {
  static const std::map<std::string, std::string> one = {{"1", "1"},          {"s", "s"},
                                                         {"m", "m"},          {"N", "N"},
                                                         {"Nm", "N m"},       {"Pa", "Pa"},
                                                         {"Hz", "Hz"},        {"rad", "rad"},
                                                         {"kg", "kg"},        {"J", "J"},
                                                         {"W", "W"},          {"deg", "deg"},
                                                         {"m2", "m^2"},       {"m3", "m^3"},
                                                         {"m4", "m^4"},       {"s2", "s^2"},
                                                         {"rad2", "rad^2"},   {"rpm", "rpm"},
                                                         {"kN", "kN"},        {"kNm", "kN m"},
                                                         {"ft", "ft"},        {"in", "in"},
                                                         {"lbf", "lbf"},      {"klbf", "klbf"},
                                                         {"ftlbf", "ft lbf"}, {"kftlbf", "kft lbf"},
                                                         {"ppg", "ppg"},      {"psi", "psi"},
                                                         {"SI", "SI"}};
  return one;
}

/// Names of dimensional quantities that keys carry without a unit suffix (a spectral density S0 is in the
/// square of its excitation's unit times s): never read as dimensionless.
bool dimensional_symbol(const std::string& token) { return token == "S0"; }

/// The unit a key's last '_' token(s) name, with how many tokens it took (0: none).
std::pair<std::string, std::size_t> unit_suffix(const std::vector<std::string>& tokens) {
  const auto& two = two_token_units();
  const auto& one = one_token_units();
  // Words after the unit: <q>_<unit>_z and <q>_relative_error are ratios; <q>_<unit>_stderr, _exact and _error
  // are in <q>'s unit, <q>_variance in its square.
  if (tokens.size() >= 2) {
    const std::string& last = tokens.back();
    const std::vector<std::string> rest(tokens.begin(), tokens.end() - 1);
    if (last == "z" || (last == "error" && rest.back() == "relative")) return {"1", 0};
    if (last == "stderr" || last == "exact" || last == "error") return {unit_suffix(rest).first, 0};
    if (last == "variance") {
      const std::string u = unit_suffix(rest).first;
      if (u.empty() || u == "1") return {u, 0};
      return {(u.find_first_of(" /") == std::string::npos ? u : "(" + u + ")") + "^2", 0};
    }
  }
  // "<name>_N_m_per_rad": the unit tokens before `per` over those after it (N m/rad), at least one name token.
  const auto per = std::find(tokens.begin(), tokens.end(), "per");
  if (per != tokens.end() && per + 1 != tokens.end()) {
    std::string denominator, numerator;
    bool all_units = true;
    for (auto it = per + 1; it != tokens.end(); ++it) {
      const auto unit = one.find(*it);
      if (unit == one.end())
        all_units = false;
      else
        denominator += (denominator.empty() ? "" : " ") + unit->second;
    }
    auto first = per;
    while (first - 1 > tokens.begin() && one.count(*(first - 1)) > 0) --first;
    for (auto it = first; it != per; ++it) numerator += (numerator.empty() ? "" : " ") + one.at(*it);
    if (all_units && first != per)
      return {numerator + "/" + denominator, static_cast<std::size_t>(tokens.end() - first)};
    if (all_units) return {"", 0};  // "<name>_per_s" with no numerator: not a unit drillsim names
  }
  // Counts, fractions, ratios, indices and flags are dimensionless by what they are, whatever their key's suffix.
  static const std::set<std::string> dimensionless = {
      "count",        "fraction",    "ratio",    "samples",    "probability", "crossings", "hits",
      "multiplicity", "entries",     "steps",    "periods",    "iterations",  "order",     "points",
      "changes",      "nodes",       "elements", "dimensions", "warnings",    "instants",  "index",
      "dof",          "coefficient", "residual", "change",     "converged",   "exists"};
  if (!tokens.empty() && dimensionless.count(tokens.back()) > 0) return {"1", 0};
  if (tokens.size() >= 2 && tokens.front() == "has") return {"1", 0};  // has_stick: a flag
  if (tokens.size() >= 3) {
    const auto it = two.find(tokens[tokens.size() - 2] + "_" + tokens.back());
    if (it != two.end()) return {it->second, 2};
  }
  if (tokens.size() >= 2) {
    const auto it = one.find(tokens.back());
    if (it != one.end()) return {it->second, 1};
  }
  return {"", 0};
}

/// A key that names no unit anywhere (no unit token, no dimensional symbol in any of its parts) is dimensionless
/// by the naming rule (docs/config.md, Results): ch4's dimensionless variables (eqs 4.12-4.19: x, t~, omega~, f0,
/// ...), flags, counts. A key with a unit word the table cannot read is left without a unit, never guessed.
bool names_no_unit(const std::vector<std::string>& parts) {
  for (const std::string& part : parts)
    for (const std::string& token : split(part, '_'))
      if (one_token_units().count(token) > 0 || dimensional_symbol(token)) return false;
  return true;
}

std::string words(const std::vector<std::string>& tokens, std::size_t drop) {
  std::string out;
  for (std::size_t i = 0; i + drop < tokens.size(); ++i) out += (i ? " " : "") + tokens[i];
  return out;
}

bool varies(const std::vector<double>& values) {
  bool any = false;
  double first = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    if (!any) {
      first = v;
      any = true;
    } else if (v != first) {
      return true;
    }
  }
  return false;  // constant, or no finite value at all
}

std::vector<double> distinct_sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

std::string sweep_point_name(std::size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "point_%02zu", index);
  return buffer;
}

QuantityName describe_quantity(const std::string& key) {
  std::vector<std::string> parts = split(key, '.');
  if (parts.empty()) return {key, ""};
  std::string statistic;
  bool stderr_of = false;
  std::string last = parts.back();
  if (last.size() > 7 && last.compare(last.size() - 7, 7, "_stderr") == 0 &&
      is_statistic(last.substr(0, last.size() - 7))) {
    stderr_of = true;
    last = last.substr(0, last.size() - 7);
  }
  if (parts.size() >= 2 && is_statistic(last)) {
    statistic = last;
    parts.pop_back();
  }
  const std::vector<std::string> tokens = split(parts.back(), '_');
  const auto [unit, taken] = unit_suffix(tokens);
  std::string label;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) label += words(split(parts[i], '_'), 0) + ", ";
  label += words(tokens, taken);
  if (!statistic.empty()) label += ", " + statistic;
  if (stderr_of) label += ", standard error";
  const bool dimensionless =
      statistic == "skewness" || statistic == "kurtosis" || (unit.empty() && names_no_unit(parts));
  return {label, dimensionless ? std::string("1") : unit};
}

std::string axis_label(const QuantityName& q) { return q.unit.empty() ? q.label : q.label + " (" + q.unit + ")"; }

std::string swept_unit(const ResolvedStudy& study, const std::string& path) {
  const std::size_t dot = path.rfind('.');
  if (dot == std::string::npos) return "";
  const std::string table = path.substr(0, dot), key = path.substr(dot + 1);
  const ComponentConfig* component = table == "solver" ? &study.solver : nullptr;
  for (const auto* list : {&study.components, &study.post})
    for (const ComponentConfig& c : *list)
      if (c.table == table) component = &c;
  if (component == nullptr || component->plugin == nullptr || component->plugin->description == nullptr) return "";
  for (const ParamSpec& spec : component->plugin->description->parameters) {
    if (spec.name != key) continue;
    // A random input's values are in the unit its own `unit` parameter names (schema: "(unit)").
    std::string unit = spec.unit;
    const std::size_t at = unit.find("(unit)");
    if (at != std::string::npos && component->parameters.has("unit"))
      unit.replace(at, 6, component->parameters.text("unit"));
    return unit;
  }
  return "";
}

std::string shortest_number(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc() ? std::string(buffer, end) : std::string("nan");
}

void add_sweep_outputs(const CasePlan& case_plan, const std::string& prefix,
                       const std::vector<std::string>& scalar_names,
                       const std::vector<std::vector<std::pair<std::string, double>>>& scalars, ResultStore& store) {
  Table sweep_table;
  sweep_table.name = prefix + "sweep";
  sweep_table.doc = "one row per sweep point: its number KK (point_KK), the swept values, then every scalar result";
  const SweepPoint& first_point = case_plan.points.front();
  const std::size_t axes = first_point.numeric.size();
  // Column `point`: KK of the row's point_KK, its group in results.h5 and its entry in summary.json's sweep.
  sweep_table.columns.push_back({"point", "1", {}});
  for (const auto& [path, value] : first_point.numeric)
    sweep_table.columns.push_back({path, swept_unit(first_point.study, path), {}});
  for (const auto& name : scalar_names) sweep_table.columns.push_back({name, describe_quantity(name).unit, {}});
  for (std::size_t p = 0; p < case_plan.points.size(); ++p) {
    sweep_table.columns[0].values.push_back(static_cast<double>(p));
    std::size_t c = 1;
    for (const auto& [path, value] : case_plan.points[p].numeric) sweep_table.columns[c++].values.push_back(value);
    for (const auto& name : scalar_names) {
      double value = std::nan("");
      for (const auto& [n, v] : scalars[p])
        if (n == name) value = v;
      sweep_table.columns[c++].values.push_back(value);
    }
  }
  auto column = [&](const std::string& name) -> const Column* {
    for (const Column& c : sweep_table.columns)
      if (c.name == name) return &c;
    return nullptr;
  };

  if (axes > 0) {
    const std::string& x = first_point.numeric.front().first;
    const QuantityName x_name{x, swept_unit(first_point.study, x)};
    // Series: one per combination of the other swept values, in the order the points first show them.
    std::vector<std::vector<double>> keys;
    std::vector<std::size_t> group_of(case_plan.points.size());
    for (std::size_t p = 0; p < case_plan.points.size(); ++p) {
      std::vector<double> key;
      for (std::size_t a = 1; a < axes; ++a) key.push_back(case_plan.points[p].numeric[a].second);
      const auto it = std::find(keys.begin(), keys.end(), key);
      group_of[p] = static_cast<std::size_t>(it - keys.begin());
      if (it == keys.end()) keys.push_back(key);
    }
    std::vector<std::string> group_labels;
    for (const auto& key : keys) {
      std::string label;
      for (std::size_t a = 1; a < axes; ++a)
        label += (a > 1 ? ", " : "") + first_point.numeric[a].first + " = " + shortest_number(key[a - 1]);
      group_labels.push_back(label);
    }
    // Two swept ranges on a full grid: a colour map per quantity as well.
    std::vector<double> xs, ys;
    bool grid = false;
    if (axes == 2) {
      std::vector<double> all_x, all_y;
      for (const SweepPoint& point : case_plan.points) {
        all_x.push_back(point.numeric[0].second);
        all_y.push_back(point.numeric[1].second);
      }
      xs = distinct_sorted(all_x);
      ys = distinct_sorted(all_y);
      grid = xs.size() >= 2 && ys.size() >= 2 && xs.size() * ys.size() == case_plan.points.size();
      if (grid) {
        store.arrays.push_back({prefix + "sweep_map/" + x, x_name.unit, "swept values", {xs.size()}, {x}, xs, {}});
        const std::string& y = first_point.numeric[1].first;
        store.arrays.push_back(
            {prefix + "sweep_map/" + y, swept_unit(first_point.study, y), "swept values", {ys.size()}, {y}, ys, {}});
      }
    }

    for (std::size_t q = 0; q < scalar_names.size(); ++q) {
      const std::string& name = scalar_names[q];
      // A quantity that does not change over the sweep (sample counts, fixed model data), has no finite
      // value, or is itself a standard error has nothing to show against the swept value.
      const Column& values = sweep_table.columns[1 + axes + q];
      if (!varies(values.values) || name.find("stderr") != std::string::npos) continue;
      const QuantityName quantity = describe_quantity(name);
      const Column* stderr_column = column(name + "_stderr");
      Plot plot;
      plot.name = prefix + "sweep_" + name;
      plot.title = quantity.label + " against " + x;
      plot.x_label = axis_label(x_name);
      plot.y_label = axis_label(quantity);
      for (std::size_t g = 0; g < keys.size(); ++g) {
        Table t;
        t.name = prefix + "sweep_plot/" + name + (keys.size() > 1 ? "_" + std::to_string(g) : std::string());
        t.doc = "plot data of " + name + (group_labels[g].empty() ? "" : " at " + group_labels[g]) +
                (stderr_column ? ", with the 95 % band (value -+ 1.96 standard errors)" : "");
        Column cx{x, x_name.unit, {}}, cy{name, quantity.unit, {}}, low{"low95", quantity.unit, {}},
            high{"high95", quantity.unit, {}};
        for (std::size_t p = 0; p < case_plan.points.size(); ++p) {
          if (group_of[p] != g) continue;
          cx.values.push_back(case_plan.points[p].numeric[0].second);
          cy.values.push_back(values.values[p]);
          if (stderr_column) {
            low.values.push_back(values.values[p] - 1.96 * stderr_column->values[p]);
            high.values.push_back(values.values[p] + 1.96 * stderr_column->values[p]);
          }
        }
        t.columns = {cx, cy};
        if (stderr_column) {
          t.columns.push_back(low);
          t.columns.push_back(high);
          plot.series.push_back({t.name, x, "low95", "high95",
                                 g == 0 ? "95 % interval (value -+ 1.96 standard errors)" : std::string(),
                                 SeriesStyle::band});
        }
        plot.series.push_back({t.name, x, name, "", group_labels[g].empty() ? quantity.label : group_labels[g],
                               keys.size() > 1 ? SeriesStyle::line : SeriesStyle::points});
        store.tables.push_back(std::move(t));
      }
      store.plots.push_back(std::move(plot));
      if (grid) {
        Array map;
        map.name = prefix + "sweep_map/" + name;
        map.unit = quantity.unit;
        map.doc = name + " over the two swept values";
        map.shape = {ys.size(), xs.size()};
        map.dimension_names = {first_point.numeric[1].first, x};
        map.data.assign(xs.size() * ys.size(), std::nan(""));
        for (std::size_t p = 0; p < case_plan.points.size(); ++p) {
          const auto ix = static_cast<std::size_t>(
              std::lower_bound(xs.begin(), xs.end(), case_plan.points[p].numeric[0].second) - xs.begin());
          const auto iy = static_cast<std::size_t>(
              std::lower_bound(ys.begin(), ys.end(), case_plan.points[p].numeric[1].second) - ys.begin());
          map.data[iy * xs.size() + ix] = values.values[p];
        }
        Plot heat;
        heat.name = prefix + "sweep_map_" + name;
        heat.title = quantity.label + " over " + x + " and " + first_point.numeric[1].first;
        heat.x_label = axis_label(x_name);
        heat.y_label =
            axis_label({first_point.numeric[1].first, swept_unit(first_point.study, first_point.numeric[1].first)});
        heat.colour_label = axis_label(quantity);
        heat.map_array = map.name;
        heat.x_array = prefix + "sweep_map/" + x;
        heat.y_array = prefix + "sweep_map/" + first_point.numeric[1].first;
        store.arrays.push_back(std::move(map));
        store.plots.push_back(std::move(heat));
      }
    }
  }
  store.tables.push_back(std::move(sweep_table));
}

double paired_difference_stderr(const std::vector<double>& a, const std::vector<double>& b) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t shared = std::min(a.size(), b.size());
  // Every sample finite in both (the common case): the per-sample differences' standard error.
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (a.size() == b.size() && finite(a) && finite(b)) {
    if (a.size() < 2) return nan;
    const auto n = static_cast<double>(a.size());
    double mean = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) mean += a[i] - b[i];
    mean /= n;
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i] - mean) * (a[i] - b[i] - mean);
    return std::sqrt(sum / (n - 1.0) / n);
  }
  const auto moments = [](const std::vector<double>& v, double& mean, double& variance) {
    double n = 0.0, sum = 0.0;
    for (double x : v)
      if (std::isfinite(x)) n += 1.0, sum += x;
    mean = sum / n;
    double squares = 0.0;
    for (double x : v)
      if (std::isfinite(x)) squares += (x - mean) * (x - mean);
    variance = squares / (n - 1.0);
    return n;
  };
  double mean_a = 0.0, mean_b = 0.0, var_a = 0.0, var_b = 0.0;
  const double na = moments(a, mean_a, var_a), nb = moments(b, mean_b, var_b);
  double m = 0.0, pa = 0.0, pb = 0.0;
  for (std::size_t i = 0; i < shared; ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) m += 1.0, pa += a[i], pb += b[i];
  if (na < 2.0 || nb < 2.0 || m < 2.0) return nan;
  pa /= m, pb /= m;
  double covariance = 0.0;
  for (std::size_t i = 0; i < shared; ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) covariance += (a[i] - pa) * (b[i] - pb);
  covariance /= m - 1.0;
  const double variance = var_a / na + var_b / nb - 2.0 * covariance * m / (na * nb);
  return variance >= 0.0 ? std::sqrt(variance) : nan;
}

void add_case_map_comparisons(const StudyPlan& plan, ResultStore& store) {
  if (!plan.has_cases || !plan.has_sweep || plan.cases.size() < 2 || plan.swept_paths.size() != 2) return;
  const std::string& x = plan.swept_paths[0];
  const std::string& y = plan.swept_paths[1];
  auto find_table = [&](const std::string& name) -> const Table* {
    for (const Table& t : store.tables)
      if (t.name == name) return &t;
    return nullptr;
  };
  auto find_column = [](const Table& t, const std::string& name) -> const Column* {
    for (const Column& c : t.columns)
      if (c.name == name) return &c;
    return nullptr;
  };
  // Every case's sweep table, on one full grid.
  std::vector<const Table*> tables;
  std::vector<double> xs, ys;
  for (const CasePlan& c : plan.cases) {
    const Table* t = find_table(c.name + "/sweep");
    if (t == nullptr) return;
    const Column* cx = find_column(*t, x);
    const Column* cy = find_column(*t, y);
    if (cx == nullptr || cy == nullptr) return;
    const std::vector<double> tx = distinct_sorted(cx->values), ty = distinct_sorted(cy->values);
    if (tx.size() < 2 || ty.size() < 2 || tx.size() * ty.size() != cx->values.size()) return;
    if (tables.empty()) {
      xs = tx;
      ys = ty;
    } else if (tx != xs || ty != ys) {
      return;
    }
    tables.push_back(t);
  }
  auto grid = [&](const Table& t, const Column& values) {
    std::vector<double> data(xs.size() * ys.size(), std::nan(""));
    const Column& cx = *find_column(t, x);
    const Column& cy = *find_column(t, y);
    for (std::size_t p = 0; p < values.values.size(); ++p) {
      const auto ix = static_cast<std::size_t>(std::lower_bound(xs.begin(), xs.end(), cx.values[p]) - xs.begin());
      const auto iy = static_cast<std::size_t>(std::lower_bound(ys.begin(), ys.end(), cy.values[p]) - ys.begin());
      data[iy * xs.size() + ix] = values.values[p];
    }
    return data;
  };
  const std::string& reference = plan.cases.front().name;
  const std::string x_unit = swept_unit(plan.cases.front().points.front().study, x);
  const std::string y_unit = swept_unit(plan.cases.front().points.front().study, y);
  auto heat = [&](const std::string& name, const std::string& title, const std::string& colour,
                  const std::string& array, const std::string& axes_prefix) {
    Plot plot;
    plot.name = name;
    plot.title = title;
    plot.x_label = axis_label({x, x_unit});
    plot.y_label = axis_label({y, y_unit});
    plot.colour_label = colour;
    plot.map_array = array;
    plot.x_array = axes_prefix + "sweep_map/" + x;
    plot.y_array = axes_prefix + "sweep_map/" + y;
    return plot;
  };
  // Per case, its per-sample table (a solver's sample_table = true), or null: the paired standard errors need it.
  std::vector<const Table*> sample_tables;
  for (const CasePlan& c : plan.cases) {
    const Table* t = find_table(c.name + "/samples");
    sample_tables.push_back(t != nullptr && find_column(*t, x) != nullptr && find_column(*t, y) != nullptr &&
                                    find_column(*t, "sample") != nullptr
                                ? t
                                : nullptr);
  }
  // One cell's per-sample values of q in case c, indexed by sample (NaN where a sample is missing); empty when the
  // case has no per-sample q, or when their mean is not the map's value (then they are not that estimate's samples).
  auto cell_samples = [&](std::size_t c, const std::string& q, double cx, double cy, double estimate) {
    std::vector<double> values;
    const Table* t = sample_tables[c];
    if (t == nullptr) return values;
    const Column* column = find_column(*t, q);
    if (column == nullptr) return values;
    const Column& tx = *find_column(*t, x);
    const Column& ty = *find_column(*t, y);
    const Column& index = *find_column(*t, "sample");
    double sum = 0.0, count = 0.0;
    for (std::size_t r = 0; r < column->values.size(); ++r) {
      if (tx.values[r] != cx || ty.values[r] != cy) continue;
      const auto i = static_cast<std::size_t>(index.values[r]);
      if (values.size() <= i) values.resize(i + 1, std::numeric_limits<double>::quiet_NaN());
      values[i] = column->values[r];
      if (std::isfinite(column->values[r])) sum += column->values[r], count += 1.0;
    }
    if (!(count > 0.0) || !(std::abs(sum / count - estimate) <= 1e-9 * std::max(1.0, std::abs(estimate))))
      values.clear();
    return values;
  };
  // The quantities some case maps (add_sweep_outputs drew a map for it: it varies there).
  std::vector<std::string> quantities;
  for (const CasePlan& c : plan.cases)
    for (const Array& a : store.arrays) {
      const std::string head = c.name + "/sweep_map/";
      if (a.name.rfind(head, 0) != 0 || a.shape.size() != 2) continue;
      const std::string q = a.name.substr(head.size());
      if (std::find(quantities.begin(), quantities.end(), q) == quantities.end()) quantities.push_back(q);
    }
  for (const std::string& q : quantities) {
    const QuantityName name = describe_quantity(q);
    std::vector<std::vector<double>> maps, errors;
    bool everywhere = true, with_errors = true;
    for (const Table* t : tables) {
      const Column* values = find_column(*t, q);
      const Column* stderr_column = find_column(*t, q + "_stderr");
      if (values == nullptr) {
        everywhere = false;
        break;
      }
      maps.push_back(grid(*t, *values));
      if (stderr_column == nullptr)
        with_errors = false;
      else
        errors.push_back(grid(*t, *stderr_column));
    }
    if (!everywhere) continue;
    // One colour scale over every case's map of q.
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (const auto& m : maps)
      for (double v : m)
        if (std::isfinite(v)) low = std::min(low, v), high = std::max(high, v);
    for (std::size_t c = 0; c < plan.cases.size(); ++c) {
      const std::string prefix = plan.cases[c].name + "/";
      const std::string array = prefix + "sweep_map/" + q;
      const bool drawn =
          std::any_of(store.arrays.begin(), store.arrays.end(), [&](const Array& a) { return a.name == array; });
      if (!drawn) {  // constant in this case: add its map so the set is complete
        store.arrays.push_back(
            {array, name.unit, q + " over the two swept values", {ys.size(), xs.size()}, {y, x}, maps[c], {}});
        store.plots.push_back(
            heat(prefix + "sweep_map_" + q, name.label + " over " + x + " and " + y, axis_label(name), array, prefix));
      }
      for (Plot& plot : store.plots)
        if (plot.map_array == array && low < high) plot.colour_min = low, plot.colour_max = high;
    }
    // Case minus reference, for the estimates (the quantities with a standard error): a difference of model data or
    // of sample counts says nothing a reader needs beside the maps.
    if (!with_errors) continue;
    for (std::size_t c = 1; c < plan.cases.size(); ++c) {
      const std::string group = "differences/" + plan.cases[c].name + "_minus_" + reference + "/";
      std::vector<double> difference(maps[c].size()), error(maps[c].size()), paired(maps[c].size(), 0.0);
      double largest = 0.0;
      std::size_t paired_cells = 0;
      for (std::size_t i = 0; i < difference.size(); ++i) {
        difference[i] = maps[c][i] - maps[0][i];
        if (std::isfinite(difference[i])) largest = std::max(largest, std::abs(difference[i]));
        error[i] = std::sqrt(errors[c][i] * errors[c][i] + errors[0][i] * errors[0][i]);
        if (!std::isfinite(difference[i])) continue;
        const double cx = xs[i % xs.size()], cy = ys[i / xs.size()];
        const std::vector<double> mine = cell_samples(c, q, cx, cy, maps[c][i]);
        const std::vector<double> theirs = cell_samples(0, q, cx, cy, maps[0][i]);
        if (mine.empty() || theirs.empty()) continue;
        // A cell where both cases agree in every sample has a paired error of 0, as it should.
        const double se = paired_difference_stderr(mine, theirs);
        if (std::isnan(se)) continue;
        error[i] = se;
        paired[i] = 1.0;
        ++paired_cells;
      }
      if (std::none_of(store.arrays.begin(), store.arrays.end(),
                       [&](const Array& a) { return a.name == group + "sweep_map/" + x; })) {
        store.arrays.push_back({group + "sweep_map/" + x, x_unit, "swept values", {xs.size()}, {x}, xs, {}});
        store.arrays.push_back({group + "sweep_map/" + y, y_unit, "swept values", {ys.size()}, {y}, ys, {}});
      }
      const std::string array = group + "sweep_map/" + q;
      store.arrays.push_back({array,
                              name.unit,
                              q + " of case " + plan.cases[c].name + " minus case " + reference,
                              {ys.size(), xs.size()},
                              {y, x},
                              difference,
                              {}});
      Plot plot = heat(group + "sweep_map_" + q, name.label + ": " + plan.cases[c].name + " minus " + reference,
                       axis_label({name.label + ", difference", name.unit}), array, group);
      if (largest > 0.0) plot.colour_min = -largest, plot.colour_max = largest;
      store.plots.push_back(std::move(plot));
      const std::string bound =
          "sqrt(se_case^2 + se_reference^2), the cases' samples taken as independent (they share the seed, so this "
          "bounds the error from above when their samples are positively correlated)";
      const std::string exact =
          "the paired standard error (the cases share the seed: sample i of both shares its random draws), from "
          "each sample's values in <case>/samples";
      store.arrays.push_back(
          {array + "_stderr",
           name.unit,
           "standard error of the difference: " +
               (paired_cells == difference.size()
                    ? exact
                    : (paired_cells == 0 ? bound
                                         : exact + " where " + array + "_stderr_paired is 1, elsewhere " + bound)),
           {ys.size(), xs.size()},
           {y, x},
           error,
           {}});
      store.arrays.push_back({array + "_stderr_paired",
                              "1",
                              "1 where " + array +
                                  "_stderr is the paired standard error, 0 where it is the bound "
                                  "sqrt(se_case^2 + se_reference^2) (no per-sample values of both cases)",
                              {ys.size(), xs.size()},
                              {y, x},
                              paired,
                              {}});
    }
  }
}

}  // namespace drillsim::host
