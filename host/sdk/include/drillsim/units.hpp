// Units for input and display: one table converts every unit drillsim reads or prints to and from SI.
//
// Everything inside drillsim is SI. Files a user writes (surveys, field data) may name a unit per column
// ("md [ft]", "hook_load [klbf]"), and a study may ask for its plots and tables in field units
// ([study] units = "field"). Both go through this table, so a conversion is defined once.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace drillsim::units {

/// One unit: value_SI = value * factor. `si` is the SI unit of the same quantity (as drillsim spells it).
struct Unit {
  const char* name;  // e.g. "ft", "klbf", "kft lbf", "deg/100ft"
  const char* si;    // e.g. "m", "N", "N m", "deg/30m"
  double factor;     // SI per unit
};

/// Every unit in the table (SI units themselves included, factor 1).
const std::vector<Unit>& table();

/// The unit spelled `name` (case-sensitive; spaces, '.' and '-' between a product's factors are the same:
/// "ft lbf", "ft.lbf", "ft-lbf"), or null.
const Unit* find(std::string_view name) noexcept;

/// Throws std::invalid_argument naming the unit and, when it is known but measures something else, both
/// quantities: e.g. "'klbf' is a unit of N, not of m".
double to_si(double value, std::string_view unit, std::string_view si);
double from_si(double value, std::string_view unit, std::string_view si);

/// The unit a display system shows an SI unit in: `system` "si" returns `si` itself (except the few SI
/// multiples drilling charts use: none here, the caller picks kN for charts); "field" returns the oilfield
/// unit (m -> ft, N -> lbf, N m -> ft lbf, kN -> klbf, kN m -> kft lbf, kg/m^3 -> ppg, deg/30m -> deg/100ft,
/// Pa -> psi, rad/s -> rpm, m/s -> ft/min). A unit without a field counterpart ("1", "deg", "s") is returned unchanged.
/// Throws std::invalid_argument for a system other than "si" and "field".
std::string display_unit(std::string_view si, std::string_view system);

/// A quantity written with its unit, "3000 ft" or "12.5 ppg": the number (all of strtod's syntax) and the
/// trimmed rest (the unit). False when the text does not start with a finite number or names no unit.
struct Quantity {
  double value = 0.0;
  std::string unit;
};
bool parse_quantity(std::string_view text, Quantity& out);

/// Splits a CSV header field "name [unit]" or "name (unit)" into its name and unit (trimmed; the unit is
/// empty when the field names none).
struct HeaderField {
  std::string name, unit;
};
HeaderField parse_header(std::string_view field);

}  // namespace drillsim::units
