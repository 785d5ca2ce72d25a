#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <drillsim/units.hpp>
#include <stdexcept>

namespace drillsim::units {
namespace {

// Exact definitions: 1 ft = 0.3048 m, 1 in = 0.0254 m (international yard, 1959); 1 lbf = 0.45359237 kg x
// 9.80665 m/s^2; 1 US gal = 231 in^3, so 1 ppg = 0.45359237 kg / 3.785411784e-3 m^3; 1 psi = 1 lbf/in^2.
constexpr double foot = 0.3048, inch = 0.0254, pound_force = 0.45359237 * 9.80665;
constexpr double gallon = 231.0 * inch * inch * inch;
constexpr double pi = 3.14159265358979323846;

std::string canonical(std::string_view name) {
  std::string out;
  for (char c : name) {
    if (c == '.' || c == '-' || c == '*' || c == '_') c = ' ';
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  // "deg/100 ft" and "deg/100ft" alike
  std::string compact;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!(out[i] == ' ' && i > 0 &&
          (out[i - 1] == '/' || std::isdigit(static_cast<unsigned char>(out[i - 1])) ||
           (i + 1 < out.size() && out[i + 1] == '/'))))
      compact += out[i];
  return compact;
}

}  // namespace

const std::vector<Unit>& table() {
  static const std::vector<Unit> units = {
      {"m", "m", 1.0},
      {"km", "m", 1e3},
      {"mm", "m", 1e-3},
      {"ft", "m", foot},
      {"in", "m", inch},
      {"N", "N", 1.0},
      {"kN", "N", 1e3},
      {"MN", "N", 1e6},
      {"lbf", "N", pound_force},
      {"klbf", "N", 1e3 * pound_force},
      {"N m", "N m", 1.0},
      {"kN m", "N m", 1e3},
      {"ft lbf", "N m", foot * pound_force},
      {"kft lbf", "N m", 1e3 * foot * pound_force},
      {"kN", "kN", 1.0},
      {"klbf", "kN", pound_force},
      {"kN m", "kN m", 1.0},
      {"kft lbf", "kN m", foot * pound_force},
      {"N/m", "N/m", 1.0},
      {"lbf/ft", "N/m", pound_force / foot},
      {"kg/m^3", "kg/m^3", 1.0},
      {"g/cm^3", "kg/m^3", 1e3},
      {"ppg", "kg/m^3", 0.45359237 / gallon},
      {"Pa", "Pa", 1.0},
      {"GPa", "Pa", 1e9},
      {"kPa", "Pa", 1e3},
      {"MPa", "Pa", 1e6},
      {"psi", "Pa", pound_force / (inch * inch)},
      {"deg/30m", "deg/30m", 1.0},
      {"deg/100ft", "deg/30m", 30.0 / (100.0 * foot)},
      {"deg", "deg", 1.0},
      {"rad", "deg", 180.0 / pi},
      {"rad/s", "rad/s", 1.0},
      {"rpm", "rad/s", 2.0 * pi / 60.0},  // revolutions per minute
      {"rev/min", "rad/s", 2.0 * pi / 60.0},
      {"m/s", "m/s", 1.0},
      {"ft/s", "m/s", foot},
      {"ft/min", "m/s", foot / 60.0},
      {"1", "1", 1.0},
  };
  return units;
}

const Unit* find(std::string_view name) noexcept {
  try {
    const std::string key = canonical(name);
    for (const Unit& unit : table())
      if (canonical(unit.name) == key) return &unit;
  } catch (...) {
  }
  return nullptr;
}

namespace {

const Unit& lookup(std::string_view unit, std::string_view si) {
  const std::string key = canonical(unit), quantity = canonical(si);
  const Unit* other = nullptr;
  for (const Unit& u : table()) {
    if (canonical(u.name) != key) continue;
    if (canonical(u.si) == quantity) return u;
    if (other == nullptr) other = &u;
  }
  if (other != nullptr)
    throw std::invalid_argument("'" + std::string(unit) + "' is a unit of " + other->si + ", not of " +
                                std::string(si));
  throw std::invalid_argument("unknown unit '" + std::string(unit) + "' (for a quantity in " + std::string(si) + ")");
}

/// SI per `unit`, over SI per `target`. `target` is an SI unit of the table, or a unit of the table whose quantity
/// `unit` measures too (a schema in rev/min takes "6.283 rad/s"; the same table defines both).
double ratio(std::string_view unit, std::string_view target) {
  try {
    return lookup(unit, target).factor;
  } catch (const std::invalid_argument&) {
    const std::string key = canonical(target);
    for (const Unit& u : table())
      if (canonical(u.name) == key && canonical(u.si) != key) {
        try {
          return lookup(unit, u.si).factor / u.factor;
        } catch (const std::invalid_argument&) {
        }
      }
    throw;
  }
}

}  // namespace

double to_si(double value, std::string_view unit, std::string_view si) { return value * ratio(unit, si); }

double from_si(double value, std::string_view unit, std::string_view si) { return value / ratio(unit, si); }

std::string display_unit(std::string_view si, std::string_view system) {
  if (system == "si") return std::string(si);
  if (system != "field")
    throw std::invalid_argument("unit system '" + std::string(system) + "': the rule is one of: si, field");
  static const std::pair<const char*, const char*> field[] = {
      {"m", "ft"},       {"N", "lbf"},  {"N m", "ft lbf"}, {"kN", "klbf"},           {"kN m", "kft lbf"},
      {"kg/m^3", "ppg"}, {"Pa", "psi"}, {"N/m", "lbf/ft"}, {"deg/30m", "deg/100ft"}, {"rad/s", "rpm"},
      {"m/s", "ft/min"},
  };
  const std::string key = canonical(si);
  for (const auto& [from, to] : field)
    if (canonical(from) == key) return to;
  return std::string(si);
}

bool parse_quantity(std::string_view text, Quantity& out) {
  const std::string copy(text);
  const char* begin = copy.c_str();
  while (*begin != '\0' && std::isspace(static_cast<unsigned char>(*begin))) ++begin;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (end == begin || errno == ERANGE || !std::isfinite(value)) return false;
  std::string_view rest(end);
  while (!rest.empty() && std::isspace(static_cast<unsigned char>(rest.front()))) rest.remove_prefix(1);
  while (!rest.empty() && std::isspace(static_cast<unsigned char>(rest.back()))) rest.remove_suffix(1);
  if (rest.empty()) return false;
  out.value = value;
  out.unit = std::string(rest);
  return true;
}

HeaderField parse_header(std::string_view field) {
  auto trim = [](std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return std::string(s);
  };
  const std::string_view text = field;
  for (const auto& [open, close] : {std::pair<char, char>{'[', ']'}, std::pair<char, char>{'(', ')'}}) {
    const std::size_t a = text.rfind(open);
    const std::size_t b = text.rfind(close);
    if (a != std::string_view::npos && b != std::string_view::npos && b > a && trim(text.substr(b + 1)).empty())
      return {trim(text.substr(0, a)), trim(text.substr(a + 1, b - a - 1))};
  }
  return {trim(text), std::string()};
}

}  // namespace drillsim::units
