// Results in the study's display units ([study] units = "field"): the CSV tables and plots a writer gets, and
// summary.json's "display" block. Everything is computed in SI; this is the one place results are converted,
// and every factor comes from the unit table (drillsim/units.hpp). See docs/units.md.
#pragma once

#include <drillsim/results.hpp>
#include <string>

#include "json_writer.hpp"

namespace drillsim::host {

/// The display unit of an SI unit under `system`, for a column or an array: "kN" -> "klbf" under "field";
/// forces and torques in thousands ("N" -> "klbf", "N m" -> "kft lbf"); a density "1/N" -> "1/klbf". Returns
/// `si` itself when the system has no other unit for it.
std::string display_unit_of(const std::string& si, const std::string& system);

/// A copy of `store` whose table columns and arrays are in `system`'s units (values and unit strings), and
/// whose plot axis labels name those units ("measured depth (m)" -> "measured depth (ft)"). "si": a copy.
ResultStore to_display_units(const ResultStore& store, const std::string& system);

/// A label with its parenthesised or bracketed SI unit replaced by the display unit: "torque (kN m)" ->
/// "torque (kft lbf)". Labels without a known unit are returned unchanged.
std::string display_label(const std::string& label, const std::string& system);

/// summary.json's "display" block: {"system": "field", "<case>": {"<quantity with display suffix>": value}}
/// for every quantity whose key ends in an SI unit suffix with a display counterpart (hookload_surface_N ->
/// hookload_surface_klbf); of a statistics object only the members linear in the quantity (mean, std,
/// standard_error, min, max, median, percentiles pNN) are converted. Null for "si".
Json display_block(const Json& summary, const std::string& system);

/// The key `name` (its unit suffix in SI, e.g. "hookload_surface_N") under `system` ("hookload_surface_klbf"), or empty
/// when it has no unit suffix with a display counterpart. `factor` receives the SI value per display value.
std::string display_key(const std::string& name, const std::string& system, double& factor);

}  // namespace drillsim::host
