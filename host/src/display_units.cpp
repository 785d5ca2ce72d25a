#include "display_units.hpp"

#include <drillsim/units.hpp>
#include <regex>

namespace drillsim::host {
namespace {

/// A unit the system shows otherwise: its display unit and the SI value of one display unit (0: unchanged).
struct Conversion {
  std::string unit;
  double factor = 0.0;
};

/// The unit the results show for `si`: the unit table's field unit, except that forces and torques are in
/// thousands, klbf and kft lbf, as drilling engineers read hook loads and torques (275 klbf, not 275395 lbf).
std::string shown_unit(const std::string& si, const std::string& system) {
  const std::string shown = units::display_unit(si, system);
  if (system == "field" && shown == "lbf") return "klbf";
  if (system == "field" && shown == "ft lbf") return "kft lbf";
  return shown;
}

Conversion conversion(const std::string& si, const std::string& system) {
  if (system == "si" || si.empty() || si == "1") return {si, 0.0};
  const std::string shown = shown_unit(si, system);
  if (shown != si) return {shown, units::to_si(1.0, shown, si)};
  // A density over a quantity: "1/N" or "1/(N m)" -> "1/lbf", "1/(ft lbf)"; per display unit = per SI x factor.
  std::string inner;
  if (si.rfind("1/(", 0) == 0 && si.back() == ')') inner = si.substr(3, si.size() - 4);
  if (si.rfind("1/", 0) == 0 && si.find('(') == std::string::npos) inner = si.substr(2);
  if (!inner.empty()) {
    const std::string inner_shown = shown_unit(inner, system);
    if (inner_shown != inner) {
      const bool compound = inner_shown.find_first_of(" /*^") != std::string::npos;
      return {compound ? "1/(" + inner_shown + ")" : "1/" + inner_shown, 1.0 / units::to_si(1.0, inner_shown, inner)};
    }
  }
  return {si, 0.0};
}

/// Summary keys end in their SI unit spelled for a name: suffix -> SI unit, longest first.
const std::pair<const char*, const char*> suffixes[] = {
    {"_rad_per_s", "rad/s"},
    {"_rad_s", "rad/s"},
    {"_kg_per_m3", "kg/m^3"},
    {"_kg_m3", "kg/m^3"},
    {"_N_per_m", "N/m"},
    {"_kNm", "kN m"},
    {"_Nm", "N m"},
    {"_kN", "kN"},
    {"_Pa", "Pa"},
    {"_N", "N"},
    {"_m", "m"},
};

/// A display unit spelled for a key: "kft lbf" -> "kftlbf", "deg/100ft" -> "deg_per_100ft".
std::string key_spelling(const std::string& unit) {
  std::string out;
  for (const char c : unit) {
    if (c == ' ') continue;
    if (c == '/')
      out += "_per_";
    else if (c == '^')
      continue;
    else
      out += c;
  }
  return out;
}

bool linear_statistic(const std::string& member) {
  static const std::regex percentile("p[0-9]+(_[0-9]+)?");
  return member == "mean" || member == "std" || member == "standard_error" || member == "min" || member == "max" ||
         member == "median" || std::regex_match(member, percentile);
}

void convert_object(const Json& from, Json& into, const std::string& system) {
  const auto* object = std::get_if<std::shared_ptr<JsonObject>>(&from.value);
  if (object == nullptr) return;
  for (const auto& [key, value] : **object) {
    double factor = 0.0;
    const std::string shown = display_key(key, system, factor);
    if (const double* x = std::get_if<double>(&value.value)) {
      if (!shown.empty()) into[shown] = *x / factor;
      continue;
    }
    if (!value.is_object()) continue;  // arrays (sweep lists) are not repeated: their SI rows are in sweep.csv
    if (!shown.empty()) {
      Json stats = Json::object();
      bool any = false;
      for (const auto& [member, entry] : **std::get_if<std::shared_ptr<JsonObject>>(&value.value))
        if (const double* x = std::get_if<double>(&entry.value); x != nullptr && linear_statistic(member)) {
          stats[member] = *x / factor;
          any = true;
        }
      if (any) into[shown] = stats;
      continue;
    }
    Json nested = Json::object();
    convert_object(value, nested, system);
    if (!std::get<std::shared_ptr<JsonObject>>(nested.value)->empty()) into[key] = nested;
  }
}

}  // namespace

std::string display_unit_of(const std::string& si, const std::string& system) { return conversion(si, system).unit; }

std::string display_key(const std::string& name, const std::string& system, double& factor) {
  for (const auto& [suffix, si] : suffixes) {
    const std::string s(suffix);
    if (name.size() <= s.size() || name.compare(name.size() - s.size(), s.size(), s) != 0) continue;
    if (name.size() >= s.size() + 4 && name.compare(name.size() - s.size() - 4, 4, "_per") == 0) return {};  // 1/m
    const Conversion c = conversion(si, system);
    if (c.factor == 0.0) return {};
    factor = c.factor;
    return name.substr(0, name.size() - s.size()) + "_" + key_spelling(c.unit);
  }
  return {};
}

std::string display_label(const std::string& label, const std::string& system) {
  if (system == "si") return label;
  for (const auto& [open, close] : {std::pair<char, char>{'(', ')'}, std::pair<char, char>{'[', ']'}}) {
    std::size_t start = 0;
    while ((start = label.find(open, start)) != std::string::npos) {
      const std::size_t end = label.find(close, start + 1);
      if (end == std::string::npos) break;
      const std::string inside = label.substr(start + 1, end - start - 1);
      const Conversion c = conversion(inside, system);
      if (c.factor != 0.0) return label.substr(0, start + 1) + c.unit + label.substr(end);  // the one unit of the axis
      start = end;
    }
  }
  return label;
}

ResultStore to_display_units(const ResultStore& store, const std::string& system) {
  ResultStore out = store;
  if (system == "si") return out;
  for (Table& table : out.tables)
    for (Column& column : table.columns) {
      const Conversion c = conversion(column.unit, system);
      if (c.factor == 0.0) continue;
      for (double& x : column.values) x /= c.factor;
      column.unit = c.unit;
    }
  for (Array& array : out.arrays) {
    const Conversion c = conversion(array.unit, system);
    if (c.factor == 0.0) continue;
    for (double& x : array.data) x /= c.factor;
    array.unit = c.unit;
  }
  for (Plot& plot : out.plots) {
    plot.x_label = display_label(plot.x_label, system);
    plot.y_label = display_label(plot.y_label, system);
    plot.colour_label = display_label(plot.colour_label, system);
    // A shared colour scale is in the map's unit: converted with it.
    for (const Array& array : store.arrays)
      if (array.name == plot.map_array) {
        const Conversion c = conversion(array.unit, system);
        if (c.factor != 0.0) {
          plot.colour_min /= c.factor;
          plot.colour_max /= c.factor;
        }
      }
  }
  return out;
}

Json display_block(const Json& summary, const std::string& system) {
  if (system == "si") return Json();
  Json block = Json::object();
  block["system"] = system;
  const auto* object = std::get_if<std::shared_ptr<JsonObject>>(&summary.value);
  if (object == nullptr) return block;
  for (const auto& [name, value] : **object) {
    if (name == "comparisons" || !value.is_object()) continue;
    Json converted = Json::object();
    convert_object(value, converted, system);
    block[name] = converted;
  }
  return block;
}

}  // namespace drillsim::host
