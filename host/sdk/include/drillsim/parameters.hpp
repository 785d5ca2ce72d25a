// Typed parameter schema and the validated parameter set a plugin is built from.
//
// A plugin declares its parameters once, in a static `schema()`. The host uses that declaration to
// validate the config (before anything is constructed), to fill defaults into config.resolved.toml, to type
// `--set` overrides, and to print `drillsim plugins` documentation. Units are SI and part of each entry.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace drillsim {

/// `file`: a path given relative to the config file that names it (or absolute); the host hands the plugin
/// the absolute path, so a study runs the same from any working directory.
enum class ParamType { real, integer, boolean, text, choice, reals, texts, tables, file };

const char* to_string(ParamType type) noexcept;

class ParameterSet;

/// One parameter value. `tables` holds an array of sub-tables (e.g. drillstring sections).
using Value = std::variant<std::monostate, double, std::int64_t, bool, std::string, std::vector<double>,
                           std::vector<std::string>, std::vector<ParameterSet>>;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::real;
  std::string unit;  // SI unit, "1" for dimensionless, "" for non-numeric
  std::string doc;   // one line
  bool required = true;
  Value default_value;  // monostate when required
  std::optional<double> minimum, maximum;
  bool minimum_exclusive = false, maximum_exclusive = false;
  std::vector<std::string> choices;  // for ParamType::choice
  std::vector<ParamSpec> fields;     // for ParamType::tables: the schema of each sub-table

  // Builder helpers, so a schema reads as a list of one-liners.
  ParamSpec& otherwise(Value value);  // optional, with this default
  ParamSpec& optional_without_default();
  ParamSpec& at_least(double value);
  ParamSpec& above(double value);  // exclusive
  ParamSpec& at_most(double value);
  ParamSpec& below(double value);  // exclusive
  ParamSpec& within(double low, double high) { return at_least(low).at_most(high); }

  /// Human-readable rule, e.g. "0 <= mu <= 2" or "one of: coulomb, exponential".
  [[nodiscard]] std::string rule() const;
};

using Schema = std::vector<ParamSpec>;

ParamSpec real(std::string name, std::string unit, std::string doc);
ParamSpec integer(std::string name, std::string doc);
ParamSpec boolean(std::string name, std::string doc);
ParamSpec text(std::string name, std::string doc);
ParamSpec file(std::string name, std::string doc);  // read with ParameterSet::text(): an absolute path
ParamSpec choice(std::string name, std::vector<std::string> choices, std::string doc);
ParamSpec reals(std::string name, std::string unit, std::string doc);
ParamSpec texts(std::string name, std::string doc);
ParamSpec tables(std::string name, Schema fields, std::string doc);

/// Validated values keyed by name. The host fills every default before a plugin sees the set, so the
/// accessors never need a fallback; asking for a name the schema does not declare is a programming error
/// and returns a NaN / empty value (and `has` tells whether an optional-without-default value was given).
class ParameterSet {
 public:
  void set(const std::string& name, Value value);
  [[nodiscard]] bool has(const std::string& name) const noexcept;
  [[nodiscard]] const Value* find(const std::string& name) const noexcept;

  [[nodiscard]] double real(const std::string& name) const noexcept;
  [[nodiscard]] std::int64_t integer(const std::string& name) const noexcept;
  [[nodiscard]] bool boolean(const std::string& name) const noexcept;
  [[nodiscard]] const std::string& text(const std::string& name) const noexcept;
  [[nodiscard]] const std::vector<double>& reals(const std::string& name) const noexcept;
  [[nodiscard]] const std::vector<std::string>& texts(const std::string& name) const noexcept;
  [[nodiscard]] const std::vector<ParameterSet>& tables(const std::string& name) const noexcept;

  [[nodiscard]] const std::vector<std::pair<std::string, Value>>& entries() const noexcept { return entries_; }

 private:
  std::vector<std::pair<std::string, Value>> entries_;  // declaration order, for stable output
};

}  // namespace drillsim
