#include "study_config.hpp"

#include <algorithm>
#include <cmath>
#include <drillsim/units.hpp>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "nearest_name.hpp"

namespace drillsim::host {

namespace fs = std::filesystem;

const Schema& study_schema() {
  static const Schema schema = {
      text("name", "study name; the results folder is results/<name>-<UTC timestamp> unless --out"),
      integer("seed", "master seed of every random stream (same seed and config: bit-identical results)")
          .at_least(0)
          .otherwise(std::int64_t{1}),
      text("description", "one line shown in run.json").otherwise(std::string{}),
      choice("units", {"si", "field"},
             "unit system of inputs and outputs: si, or field (ft, in, lbf, klbf, ft lbf, ppg, deg/100ft, rpm; "
             "every dimensional number then written with its unit, \"3000 ft\"; docs/units.md)")
          .otherwise(std::string("si")),
      boolean("strict", "treat every warning as an error: the run stops with exit 3 (as --strict)").otherwise(false),
  };
  return schema;
}

const Schema& plugins_schema() {
  static const Schema schema = {
      texts("paths", "extra plugin folders, searched after the built-in one (relative to this file)")
          .otherwise(std::vector<std::string>{}),
  };
  return schema;
}

const Schema& output_schema() {
  static const Schema schema = {
      texts("writers", "writer post-processors run at the end of the study")
          .otherwise(std::vector<std::string>{"csv", "hdf5", "gnuplot"}),
  };
  return schema;
}

namespace {

const std::set<std::string> host_tables = {"study", "plugins", "solver", "post", "output", "cases", "sweep", "compare"};

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a real number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

std::string expected_name(const ParamSpec& spec) {
  switch (spec.type) {
    case ParamType::real: return "a real number" + (spec.unit.empty() ? "" : " in " + spec.unit);
    case ParamType::integer: return "an integer";
    case ParamType::boolean: return "a boolean (true or false)";
    case ParamType::text: return "a string";
    case ParamType::file: return "a file path (a string, relative to the config file)";
    case ParamType::choice: return "a string, " + spec.rule();
    case ParamType::reals: return "an array of real numbers" + (spec.unit.empty() ? "" : " in " + spec.unit);
    case ParamType::texts: return "an array of strings";
    case ParamType::tables: return "an array of tables ([[" + spec.name + "]])";
  }
  return "?";
}

/// Collects issues, filling in the location from a node (or from an override's text when it has none).
class IssueLog {
 public:
  IssueLog(std::string file, std::vector<ConfigIssue>& issues) : file_(std::move(file)), issues_(issues) {}

  /// file:line:column of a node, or the --set argument that gave `table.key` (nodes an override made have no
  /// source).
  [[nodiscard]] SourceSpot locate(const toml::source_region& where, const std::string& table,
                                  const std::string& key) const {
    SourceSpot spot;
    spot.file = where.path ? *where.path : file_;
    if (!where.path && where.begin.line == 0) {
      auto it = override_origin_.find(table + "." + key);
      spot.file = it != override_origin_.end() ? "--set " + it->second : file_;
    }
    spot.line = static_cast<int>(where.begin.line);
    spot.column = static_cast<int>(where.begin.column);
    return spot;
  }

  void add(const toml::source_region& where, const std::string& table, const std::string& key,
           const std::string& message) {
    add_at(locate(where, table, key), table, key, message);
  }
  void add_at(const SourceSpot& spot, const std::string& table, const std::string& key, const std::string& message) {
    ConfigIssue issue;
    issue.file = spot.file;
    issue.line = spot.line;
    issue.column = spot.column;
    issue.table = table;
    issue.key = key;
    issue.message = message;
    const std::string text = issue.format();
    if (seen_.insert(text).second) issues_.push_back(std::move(issue));
  }
  void note_override(const std::string& path, const std::string& argument) { override_origin_[path] = argument; }
  /// The [study] units of the config being validated: "field" refuses bare numbers that have a field unit.
  void set_unit_system(std::string system) { unit_system_ = std::move(system); }
  [[nodiscard]] const std::string& unit_system() const noexcept { return unit_system_; }
  [[nodiscard]] std::size_t count() const { return issues_.size(); }

 private:
  std::string file_;
  std::vector<ConfigIssue>& issues_;
  std::set<std::string> seen_;
  std::map<std::string, std::string> override_origin_;
  std::string unit_system_ = "si";
};

bool is_finite_number(double x) { return std::isfinite(x); }

bool in_range(const ParamSpec& spec, double x) {
  if (spec.minimum && (spec.minimum_exclusive ? !(x > *spec.minimum) : !(x >= *spec.minimum))) return false;
  if (spec.maximum && (spec.maximum_exclusive ? !(x < *spec.maximum) : !(x <= *spec.maximum))) return false;
  return true;
}

std::string number_text(double x) {
  std::ostringstream out;
  out.precision(12);
  out << x;
  return out.str();
}

ParameterSet validate_parameters(const toml::table& table, const Schema& schema, const std::string& path,
                                 const std::set<std::string>& skip, IssueLog& log);

/// "3000 ft" for a length: the example a message gives for a quantity in `si` under the field system.
std::string example_quantity(const std::string& si) {
  const std::string field = units::display_unit(si, "field");
  return "1000 " + (field == si ? si : field);
}

/// A real parameter's value in SI: a number in the schema's unit, or a string with its unit ("3000 ft",
/// "12.5 ppg"), converted by the one unit table (drillsim/units.hpp). With [study] units = "field" a bare
/// number is refused where the quantity has a field unit: the reader could not tell 3000 m from 3000 ft.
std::optional<double> real_value(const toml::node& node, const ParamSpec& spec, const std::string& path,
                                 const std::string& key, IssueLog& log) {
  const bool dimensional = !spec.unit.empty() && spec.unit != "1";
  if (node.is_string()) {
    const std::string& text = node.as_string()->get();
    units::Quantity quantity;
    if (!dimensional || !units::parse_quantity(text, quantity)) {
      log.add(node.source(), path, key,
              "expected " + expected_name(spec) + ", found the string '" + text + "'" +
                  (dimensional ? " (a quantity is a number and its unit, e.g. \"" + example_quantity(spec.unit) + "\")"
                               : ""));
      return std::nullopt;
    }
    try {
      return units::to_si(quantity.value, quantity.unit, spec.unit);
    } catch (const std::invalid_argument& error) {
      log.add(node.source(), path, key, std::string(error.what()) + " (the parameter is in " + spec.unit + ")");
      return std::nullopt;
    }
  }
  if (!node.is_number()) {
    log.add(node.source(), path, key, "expected " + expected_name(spec) + ", found " + type_name(node));
    return std::nullopt;
  }
  const double x = node.value<double>().value_or(0.0);
  if (log.unit_system() == "field" && dimensional && units::display_unit(spec.unit, "field") != spec.unit) {
    log.add(node.source(), path, key,
            "[study] units = \"field\": the bare number " + number_text(x) + " is ambiguous (" + spec.unit + " or " +
                units::display_unit(spec.unit, "field") + "?); write it with its unit, e.g. \"" +
                example_quantity(spec.unit) + "\"");
    return std::nullopt;
  }
  return x;
}

std::optional<Value> convert(const toml::node& node, const ParamSpec& spec, const std::string& path,
                             const std::string& key, IssueLog& log) {
  auto wrong_type = [&] {
    log.add(node.source(), path, key, "expected " + expected_name(spec) + ", found " + type_name(node));
    return std::nullopt;
  };
  auto check_number = [&](double x) -> bool {
    if (!is_finite_number(x)) {
      log.add(node.source(), path, key, "must be a finite number, found " + number_text(x));
      return false;
    }
    if (!in_range(spec, x)) {
      log.add(node.source(), path, key,
              "out of range: must satisfy " + spec.rule() + " (found " + number_text(x) + ")");
      return false;
    }
    return true;
  };
  switch (spec.type) {
    case ParamType::real: {
      const std::optional<double> x = real_value(node, spec, path, key, log);
      if (!x) return std::nullopt;
      if (!check_number(*x)) return std::nullopt;
      return Value{*x};
    }
    case ParamType::integer: {
      if (!node.is_integer()) {
        if (node.is_floating_point()) {
          log.add(node.source(), path, key,
                  "expected an integer, found the real number " + number_text(node.value<double>().value_or(0.0)));
          return std::nullopt;
        }
        return wrong_type();
      }
      const std::int64_t i = node.as_integer()->get();
      if (!check_number(static_cast<double>(i))) return std::nullopt;
      return Value{i};
    }
    case ParamType::boolean:
      if (!node.is_boolean()) return wrong_type();
      return Value{node.as_boolean()->get()};
    case ParamType::text:
      if (!node.is_string()) return wrong_type();
      return Value{node.as_string()->get()};
    case ParamType::file: {
      // Relative to the file that wrote it, so the study runs the same from any working directory; a
      // --set value has no file and is taken relative to where drillsim was started.
      if (!node.is_string()) return wrong_type();
      fs::path file = node.as_string()->get();
      if (file.is_relative() && node.source().path) file = fs::path(*node.source().path).parent_path() / file;
      return Value{fs::absolute(file).lexically_normal().string()};
    }
    case ParamType::choice: {
      if (!node.is_string()) return wrong_type();
      const std::string& s = node.as_string()->get();
      if (std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
        log.add(node.source(), path, key,
                "invalid choice '" + s + "'" + did_you_mean(s, spec.choices) + "; expected " + spec.rule());
        return std::nullopt;
      }
      return Value{s};
    }
    case ParamType::reals: {
      if (!node.is_array()) return wrong_type();
      std::vector<double> out;
      bool ok = true;
      for (const auto& item : *node.as_array()) {
        const std::optional<double> value = real_value(item, spec, path, key, log);
        if (!value) {
          ok = false;
          continue;
        }
        const double x = *value;
        if (!is_finite_number(x) || !in_range(spec, x)) {
          log.add(item.source(), path, key,
                  "element out of range: must satisfy " + (spec.rule().empty() ? "finite" : spec.rule()) + " (found " +
                      number_text(x) + ")");
          ok = false;
          continue;
        }
        out.push_back(x);
      }
      if (!ok) return std::nullopt;
      return Value{std::move(out)};
    }
    case ParamType::texts: {
      if (!node.is_array()) return wrong_type();
      std::vector<std::string> out;
      bool ok = true;
      for (const auto& item : *node.as_array()) {
        if (!item.is_string()) {
          log.add(item.source(), path, key,
                  "expected an array of strings, found an element that is " + type_name(item));
          ok = false;
          continue;
        }
        out.push_back(item.as_string()->get());
      }
      if (!ok) return std::nullopt;
      return Value{std::move(out)};
    }
    case ParamType::tables: {
      if (!node.is_array() || !node.as_array()->is_array_of_tables()) {
        if (node.is_array() && node.as_array()->empty()) return Value{std::vector<ParameterSet>{}};
        return wrong_type();
      }
      std::vector<ParameterSet> out;
      std::size_t index = 0;
      for (const auto& item : *node.as_array()) {
        const std::string item_path = path + "." + key + "[" + std::to_string(index++) + "]";
        out.push_back(validate_parameters(*item.as_table(), spec.fields, item_path, {}, log));
      }
      return Value{std::move(out)};
    }
  }
  return std::nullopt;
}

ParameterSet validate_parameters(const toml::table& table, const Schema& schema, const std::string& path,
                                 const std::set<std::string>& skip, IssueLog& log) {
  ParameterSet out;
  std::vector<std::string> valid;
  for (const auto& spec : schema) valid.push_back(spec.name);
  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    if (skip.count(name) != 0) continue;
    auto spec = std::find_if(schema.begin(), schema.end(), [&](const ParamSpec& s) { return s.name == name; });
    if (spec == schema.end()) {
      log.add(key.source(), path, name,
              "unknown key" + did_you_mean(name, valid) + "; valid keys: " + sorted_list(valid));
      continue;
    }
    if (auto value = convert(node, *spec, path, name, log)) out.set(name, std::move(*value));
  }
  for (const auto& spec : schema) {
    if (table.contains(spec.name)) continue;
    if (spec.required) {
      std::string what = expected_name(spec);
      log.add(table.source(), path, spec.name, "missing required key (" + what + ": " + spec.doc + ")");
    } else {
      out.set(spec.name, spec.default_value);
    }
  }
  return out;
}

// --- TOML tree helpers -------------------------------------------------------------------------------

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream stream(path);
  std::string item;
  while (std::getline(stream, item, '.')) parts.push_back(item);
  return parts;
}

/// Deep merge of `overlay` into `base`, moving nodes (toml++ keeps source locations only on a move, and
/// error messages need them). A component table whose `plugin` changes is replaced whole: the old
/// plugin's parameters mean nothing to the new one.
void deep_merge(toml::table& base, toml::table&& overlay) {
  for (auto&& [key, node] : overlay) {
    toml::node* existing = base.get(key.str());
    if (existing != nullptr && existing->is_table() && node.is_table()) {
      toml::table& over = *node.as_table();
      toml::table& into = *existing->as_table();
      const auto* new_plugin = over.get_as<std::string>("plugin");
      const auto* old_plugin = into.get_as<std::string>("plugin");
      if (new_plugin != nullptr && old_plugin != nullptr && new_plugin->get() != old_plugin->get()) {
        base.insert_or_assign(key, std::move(over));
      } else {
        deep_merge(into, std::move(over));
      }
    } else {
      base.insert_or_assign(key, std::move(node));
    }
  }
}

toml::table* table_at(toml::table& root, const std::vector<std::string>& parts, std::size_t count, bool create) {
  toml::table* current = &root;
  for (std::size_t i = 0; i < count; ++i) {
    toml::node* next = current->get(parts[i]);
    if (next == nullptr) {
      if (!create) return nullptr;
      current->insert(parts[i], toml::table{});
      next = current->get(parts[i]);
    }
    if (!next->is_table()) return nullptr;
    current = next->as_table();
  }
  return current;
}

/// Schema of the table at `table_path` in `tree`, for typing an override, or null if unknown.
const ParamSpec* spec_for(const toml::table& tree, const std::vector<std::string>& parts,
                          const PluginRegistry& registry) {
  if (parts.size() < 2) return nullptr;
  const std::string& key = parts.back();
  auto find_in = [&](const Schema& schema) -> const ParamSpec* {
    for (const auto& spec : schema)
      if (spec.name == key) return &spec;
    return nullptr;
  };
  if (parts.size() == 2 && parts[0] == "study") return find_in(study_schema());
  if (parts.size() == 2 && parts[0] == "plugins") return find_in(plugins_schema());
  if (parts.size() == 2 && parts[0] == "output") return find_in(output_schema());
  const toml::node* table = &tree;
  for (std::size_t i = 0; i + 1 < parts.size() && table != nullptr; ++i)
    table = table->is_table() ? table->as_table()->get(parts[i]) : nullptr;
  if (table == nullptr || !table->is_table()) return nullptr;
  const auto* plugin = table->as_table()->get_as<std::string>("plugin");
  if (plugin == nullptr) return nullptr;
  for (const PluginEntry* entry : registry.entries_named(plugin->get()))
    if (const ParamSpec* spec = find_in(entry->description->parameters)) return spec;
  return nullptr;
}

/// The string a --set value spells as TOML ("\"a b\"", "'C:\\x'"), or nothing when it is not exactly one TOML string.
std::optional<std::string> quoted_string(const std::string& value) {
  try {
    const toml::table parsed = toml::parse("value = " + value);
    if (const auto* text = parsed.get_as<std::string>("value"); text != nullptr && parsed.size() == 1)
      return text->get();
  } catch (const toml::parse_error&) {
  }
  return std::nullopt;
}

/// The override's value as a TOML node, typed by the schema where the target is known. False (nothing applied)
/// when a value that is not a table stands on the path ("solver.samples.x").
bool apply_override(toml::table& tree, const Override& override, const PluginRegistry& registry) {
  const auto parts = split_path(override.path);
  toml::table* table = table_at(tree, parts, parts.size() - 1, true);
  if (table == nullptr) return false;
  const ParamSpec* spec = spec_for(tree, parts, registry);
  const bool wants_text = spec != nullptr && (spec->type == ParamType::text || spec->type == ParamType::choice ||
                                              spec->type == ParamType::file);
  if (wants_text) {
    // A quoted value is a TOML string, as in the file: 'solver.survey="/abs/path.csv"' sets /abs/path.csv, not
    // a name with quotes in it (the trailing-text check has refused a quoted value that is not one string).
    const std::string& v = override.value;
    if (!v.empty() && (v.front() == '"' || v.front() == '\''))
      if (const auto text = quoted_string(v)) {
        table->insert_or_assign(parts.back(), *text);
        return true;
      }
    table->insert_or_assign(parts.back(), v);  // a bare word: the string itself
    return true;
  }
  try {
    toml::table parsed = toml::parse("value = " + override.value);
    toml::node* node = parsed.get("value");
    if (spec != nullptr && spec->type == ParamType::real && node->is_integer())
      table->insert_or_assign(parts.back(), static_cast<double>(node->as_integer()->get()));
    else
      table->insert_or_assign(parts.back(), *node);
  } catch (const toml::parse_error&) {
    table->insert_or_assign(parts.back(), override.value);  // a bare word: a string
  }
  return true;
}

/// An override that a case's table cannot take: the table names a plugin whose schema lacks the key (and the
/// case does not write it either). With several cases on different solvers, `--set solver.samples=N` applies to
/// the cases that have `samples` and is skipped, with a note, in the others.
bool unknown_to_plugin(const toml::table& tree, const Override& override, const PluginRegistry& registry) {
  const auto parts = split_path(override.path);
  if (parts.size() < 2 || (host_tables.count(parts[0]) != 0 && parts[0] != "solver" && parts[0] != "post"))
    return false;
  const toml::node* table = &tree;
  for (std::size_t i = 0; i + 1 < parts.size() && table != nullptr; ++i)
    table = table->is_table() ? table->as_table()->get(parts[i]) : nullptr;
  if (table == nullptr || !table->is_table() || table->as_table()->contains(parts.back())) return false;
  const auto* plugin = table->as_table()->get_as<std::string>("plugin");
  if (plugin == nullptr) return false;
  if (!registry.entries_named(plugin->get()).empty()) return spec_for(tree, parts, registry) == nullptr;
  return false;
}

bool has_path(const toml::table& tree, const std::vector<std::string>& parts) {
  const toml::node* node = &tree;
  for (const auto& part : parts) {
    if (!node->is_table()) return false;
    node = node->as_table()->get(part);
    if (node == nullptr) return false;
  }
  return true;
}

std::vector<std::pair<std::string, const toml::node*>> in_file_order(const toml::table& table) {
  std::vector<std::pair<std::string, const toml::node*>> out;
  for (const auto& [key, node] : table) out.emplace_back(std::string(key.str()), &node);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const auto& sa = a.second->source().begin;
    const auto& sb = b.second->source().begin;
    return std::tie(sa.line, sa.column) < std::tie(sb.line, sb.column);
  });
  return out;
}

/// How config.resolved.toml writes values. Under [study] units = "field" a bare number would be refused when
/// it is read back, so every value with a field unit is written as an exact SI quantity string ("914.4 m").
struct ResolvedStyle {
  const Schema* schema = nullptr;  // the parameters' schema (null: write every value as it is)
  bool quantities = false;         // write dimensional reals as "<17 digits> <SI unit>"
};

toml::table to_toml_table(const ParameterSet& set, ResolvedStyle style = {});

std::string si_quantity_text(double x, const std::string& unit) {
  std::ostringstream out;
  out.precision(17);
  out << x << ' ' << unit;
  return out.str();
}

void insert_value(toml::table& table, const std::string& key, const Value& value, const ParamSpec* spec,
                  bool quantities) {
  const bool as_quantity = quantities && spec != nullptr && !spec->unit.empty() && spec->unit != "1" &&
                           units::display_unit(spec->unit, "field") != spec->unit;
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          // An optional parameter left unset stays absent: "not given" is its resolved value.
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          toml::array array;
          for (const double item : v) {
            if (as_quantity)
              array.push_back(si_quantity_text(item, spec->unit));
            else
              array.push_back(item);
          }
          table.insert_or_assign(key, std::move(array));
        } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          toml::array array;
          for (const auto& item : v) array.push_back(item);
          table.insert_or_assign(key, std::move(array));
        } else if constexpr (std::is_same_v<T, std::vector<ParameterSet>>) {
          toml::array array;
          for (const auto& item : v)
            array.push_back(to_toml_table(item, {spec != nullptr ? &spec->fields : nullptr, quantities}));
          table.insert_or_assign(key, std::move(array));
        } else if constexpr (std::is_same_v<T, double>) {
          if (as_quantity)
            table.insert_or_assign(key, si_quantity_text(v, spec->unit));
          else
            table.insert_or_assign(key, v);
        } else {
          table.insert_or_assign(key, v);
        }
      },
      value);
}

toml::table to_toml_table(const ParameterSet& set, ResolvedStyle style) {
  toml::table out;
  for (const auto& [key, value] : set.entries()) {
    const ParamSpec* spec = nullptr;
    if (style.schema != nullptr)
      for (const ParamSpec& s : *style.schema)
        if (s.name == key) spec = &s;
    insert_value(out, key, value, spec, style.quantities);
  }
  return out;
}

/// The resolved-config style of a component's parameters under the config's unit system.
ResolvedStyle resolved_style(const ComponentConfig& component, const IssueLog& log) {
  return {&component.plugin->description->parameters, log.unit_system() == "field"};
}

// --- validation of one concrete config --------------------------------------------------------------

std::optional<ComponentConfig> validate_component(const toml::node& node, const std::string& table_path,
                                                  const std::string& role, PluginKind kind,
                                                  const PluginRegistry& registry, IssueLog& log) {
  if (!node.is_table()) {
    log.add(node.source(), table_path, "", "expected a table, found " + type_name(node));
    return std::nullopt;
  }
  const toml::table& table = *node.as_table();
  const toml::node* plugin_node = table.get("plugin");
  if (plugin_node == nullptr || !plugin_node->is_string()) {
    log.add(plugin_node ? plugin_node->source() : table.source(), table_path, "plugin",
            std::string(plugin_node ? "expected a string" : "missing required key") + " (the name of a " +
                to_string(kind) + " plugin; valid names: " + sorted_list(registry.names(kind)) + ")");
    return std::nullopt;
  }
  const std::string name = plugin_node->as_string()->get();
  const PluginEntry* entry = nullptr;
  try {
    entry = &registry.find(kind, name);
  } catch (const PluginError& error) {
    log.add(plugin_node->source(), table_path, "plugin", error.what());
    return std::nullopt;
  }
  ComponentConfig component;
  component.table = table_path;
  component.role = role;
  component.plugin = entry;
  component.parameters = validate_parameters(table, entry->description->parameters, table_path, {"plugin"}, log);
  component.spot = log.locate(plugin_node->source(), table_path, "plugin");
  for (const auto& [key, value] : table)
    component.spots[std::string(key.str())] = log.locate(value.source(), table_path, std::string(key.str()));
  return component;
}

const char* nature_name(RandomNature nature) {
  return nature == RandomNature::process ? "a random process (it evolves with time or along measured depth)"
                                         : "a random variable (drawn once per sample, or once per element or node)";
}

/// A random input wired where the solver wants the other nature: a Gaussian force redrawn at every step is white
/// noise whose intensity depends on dt, not a random constant, so the two must never be swapped silently.
void check_nature(const ComponentConfig& component, RandomNature wanted, const PluginRegistry& registry,
                  IssueLog& log) {
  const RandomNature found = component.plugin->description->nature;
  if (wanted == RandomNature::any || found == RandomNature::any || found == wanted) return;
  std::vector<std::string> alternatives;
  for (const PluginEntry* entry : registry.entries())
    if (entry->kind == PluginKind::random_input && entry->description->nature == wanted)
      alternatives.push_back(entry->name);
  log.add_at(component.spot, component.table, "plugin",
             "'" + component.plugin->name + "' is " + nature_name(found) + ", but this role takes " +
                 nature_name(wanted) + "; use one of: " + sorted_list(alternatives));
}

ResolvedStudy validate_tree(const toml::table& tree, const PluginRegistry& registry, IssueLog& log) {
  ResolvedStudy study;
  toml::table resolved;
  std::vector<std::string> allowed(host_tables.begin(), host_tables.end());

  auto host_table = [&](const char* name, const Schema& schema, bool required) {
    const toml::node* node = tree.get(name);
    if (node == nullptr) {
      if (required) log.add(tree.source(), name, "", std::string("missing table [") + name + "]");
      toml::table empty;
      return validate_parameters(empty, schema, name, {}, log);
    }
    if (!node->is_table()) {
      log.add(node->source(), name, "", "expected a table, found " + type_name(*node));
      return ParameterSet{};
    }
    return validate_parameters(*node->as_table(), schema, name, {}, log);
  };
  const ParameterSet study_table = host_table("study", study_schema(), true);
  resolved.insert("study", to_toml_table(study_table));
  // Every later table reads its numbers under this config's unit system (a bad value was reported above).
  log.set_unit_system(study_table.has("units") && !study_table.text("units").empty() ? study_table.text("units")
                                                                                     : std::string("si"));
  if (study_table.has("name")) {
    // The name becomes a folder name under results/: it must stay one folder there.
    const std::string& name = study_table.text("name");
    std::string problem;
    if (name.empty()) problem = "is empty";
    if (name == "." || name == "..") problem = "is '" + name + "', which names a folder, not a study";
    if (!name.empty() && name.front() == '.') problem = "starts with '.' (drillsim's hidden .partial folders do)";
    for (const unsigned char c : name) {
      if (c == '/' || c == '\\') problem = "contains a path separator ('" + std::string(1, static_cast<char>(c)) + "')";
      if (c < 0x20 || c == 0x7f) problem = "contains a control character";
    }
    if (!problem.empty()) {
      const toml::node* node = tree.at_path("study.name").node();
      log.add(node != nullptr ? node->source() : tree.source(), "study", "name",
              "'" + name + "' " + problem + " (rule: a study name is one folder name: no '/', '\\', control " +
                  "characters or leading '.')");
    }
  }
  resolved.insert("plugins", to_toml_table(host_table("plugins", plugins_schema(), false)));
  const ParameterSet output = host_table("output", output_schema(), false);
  resolved.insert("output", to_toml_table(output));

  std::vector<Slot> slots;
  if (const toml::node* solver = tree.get("solver")) {
    if (auto component = validate_component(*solver, "solver", "solver", PluginKind::solver, registry, log)) {
      study.solver = std::move(*component);
      slots = study.solver.plugin->description->slots;
    }
  } else {
    log.add(tree.source(), "solver", "",
            "missing table [solver] (with plugin = the name of a solver plugin; valid names: " +
                sorted_list(registry.names(PluginKind::solver)) + ")");
  }
  if (study.solver.plugin != nullptr) {
    toml::table solver_table = to_toml_table(study.solver.parameters, resolved_style(study.solver, log));
    solver_table.insert("plugin", study.solver.plugin->name);
    resolved.insert("solver", std::move(solver_table));
  }

  for (const Slot& slot : slots) {
    allowed.push_back(slot.role);
    const toml::node* node = tree.get(slot.role);
    if (node == nullptr) {
      if (slot.required)
        log.add(tree.source(), slot.role, "",
                "missing table [" + slot.role + "]: solver '" + study.solver.plugin->name + "' needs a " +
                    to_string(slot.kind) + " plugin here (" + slot.doc +
                    "; valid names: " + sorted_list(registry.names(slot.kind)) + ")");
      continue;
    }
    if (!slot.multiple) {
      if (auto component = validate_component(*node, slot.role, slot.role, slot.kind, registry, log)) {
        if (slot.kind == PluginKind::random_input) check_nature(*component, slot.nature, registry, log);
        toml::table t = to_toml_table(component->parameters, resolved_style(*component, log));
        t.insert("plugin", component->plugin->name);
        resolved.insert(slot.role, std::move(t));
        study.components.push_back(std::move(*component));
      }
      continue;
    }
    if (!node->is_table()) {
      log.add(node->source(), slot.role, "", "expected a table of named sub-tables ([" + slot.role + ".<name>])");
      continue;
    }
    toml::table group;
    std::vector<std::string> member_names;
    for (const auto& member : slot.members) member_names.push_back(member.name);
    for (const auto& member : slot.members)
      if (member.required && !node->as_table()->contains(member.name))
        log.add(node->source(), slot.role + "." + member.name, "",
                "missing table [" + slot.role + "." + member.name + "]: solver '" + study.solver.plugin->name +
                    "' needs it (" + member.doc + ")");
    for (const auto& [name, child] : in_file_order(*node->as_table())) {
      const std::string path = slot.role + "." + name;
      if (!member_names.empty() && std::find(member_names.begin(), member_names.end(), name) == member_names.end()) {
        // A misspelt role would otherwise be constructed and never read: the study would run without it.
        log.add(child->source(), path, "",
                "unknown " + slot.role + " role '" + name + "'" + did_you_mean(name, member_names) + "; solver '" +
                    study.solver.plugin->name + "' reads: " + sorted_list(member_names));
        continue;
      }
      if (auto component = validate_component(*child, path, slot.role, slot.kind, registry, log)) {
        if (slot.kind == PluginKind::random_input)
          for (const auto& member : slot.members)
            if (member.name == name) check_nature(*component, member.nature, registry, log);
        toml::table t = to_toml_table(component->parameters, resolved_style(*component, log));
        t.insert("plugin", component->plugin->name);
        group.insert(name, std::move(t));
        study.components.push_back(std::move(*component));
      }
    }
    resolved.insert(slot.role, std::move(group));
  }

  if (const toml::node* post = tree.get("post")) {
    if (!post->is_table()) {
      log.add(post->source(), "post", "", "expected a table of named sub-tables ([post.<name>])");
    } else {
      toml::table group;
      for (const auto& [name, child] : in_file_order(*post->as_table())) {
        if (auto component =
                validate_component(*child, "post." + name, "post", PluginKind::post_processor, registry, log)) {
          toml::table t = to_toml_table(component->parameters, resolved_style(*component, log));
          t.insert("plugin", component->plugin->name);
          group.insert(name, std::move(t));
          study.post.push_back(std::move(*component));
        }
      }
      resolved.insert("post", std::move(group));
    }
  }

  const toml::node* output_node = tree.get("output");
  for (const auto& writer : output.texts("writers")) {
    try {
      const PluginEntry& entry = registry.find(PluginKind::post_processor, writer);
      ComponentConfig component;
      component.table = "output";
      component.role = "writer";
      component.plugin = &entry;
      toml::table empty;
      component.parameters = validate_parameters(empty, entry.description->parameters, "output", {}, log);
      study.writers.push_back(std::move(component));
    } catch (const PluginError& error) {
      const toml::node* writers =
          output_node && output_node->is_table() ? output_node->as_table()->get("writers") : nullptr;
      log.add(writers ? writers->source() : tree.source(), "output", "writers", error.what());
    }
  }

  for (const auto& [key, node] : tree) {
    const std::string name(key.str());
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string hint = did_you_mean(name, allowed);
      log.add(key.source(), name, "",
              "unknown table" + hint + "; this study uses: " + sorted_list(allowed) +
                  (study.solver.plugin ? " (solver '" + study.solver.plugin->name + "' declares its slots)" : ""));
    }
  }
  study.tree = std::move(resolved);
  return study;
}

/// Parses `text` (the contents of `file`; the whole file is read when `text` is null).
toml::table parse_or_throw(const fs::path& file, const std::string* text = nullptr) {
  try {
    if (text != nullptr) return toml::parse(*text, file.string());
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& error) {
    ConfigIssue issue;
    issue.file = file.string();
    issue.line = static_cast<int>(error.source().begin.line);
    issue.column = static_cast<int>(error.source().begin.column);
    issue.message = "TOML syntax error: " + std::string(error.description());
    throw ConfigError({issue});
  }
}

/// A swept path and how many values it takes; the values themselves are read from a fresh parse for each
/// point (see below), so their source locations survive for error messages.
struct Axis {
  std::string path;
  std::size_t count = 0;
};

/// The values of one axis, read from `node` (an array, or a range table). Empty on error (logged).
/// The most points a sweep may have over all its ranges: check validates every point (about 0.1 ms each,
/// docs/performance.md), so a mistyped steps = 1e12 is refused rather than left to exhaust memory.
constexpr std::size_t max_sweep_points = 1'000'000;

toml::array sweep_values(const std::string& path, toml::node& node, IssueLog& log) {
  toml::array values;
  if (node.is_array()) {
    values = std::move(*node.as_array());
  } else if (node.is_table()) {
    const toml::table& range = *node.as_table();
    const auto from = range["from"].value<double>();
    const auto to = range["to"].value<double>();
    const auto steps = range["steps"].value<std::int64_t>();
    const std::string scale = range["scale"].value_or(std::string("linear"));
    for (const auto& [key, value] : range) {
      const std::string k(key.str());
      if (k != "from" && k != "to" && k != "steps" && k != "scale" && k != "unit")
        log.add(key.source(), "sweep", path,
                "unknown key '" + k + "' in a range" + did_you_mean(k, {"from", "to", "steps", "scale", "unit"}) +
                    "; a range is { from = a, to = b, steps = n, scale = \"linear\" | \"log\", unit = \"ft\" }");
    }
    if (steps && *steps > static_cast<std::int64_t>(max_sweep_points)) {
      log.add(range["steps"].node()->source(), "sweep", path,
              "steps = " + std::to_string(*steps) + " is above the limit of " + std::to_string(max_sweep_points) +
                  " sweep points (each point is validated and run as a study of its own)");
      return {};
    }
    if (!from || !to || !steps || *steps < 1 || (scale != "linear" && scale != "log") ||
        (scale == "log" && (*from <= 0 || *to <= 0))) {
      log.add(node.source(), "sweep", path,
              "expected an array of values or a range { from = a, to = b, steps = n >= 1, scale = \"linear\" | "
              "\"log\" } (log needs positive ends)");
      return {};
    }
    // Integer ends with integral steps give integers, so a range can sweep an integer parameter.
    const bool integral = range["from"].is_integer() && range["to"].is_integer() && scale == "linear" &&
                          (*steps == 1 || static_cast<std::int64_t>(*to - *from) % (*steps - 1) == 0);
    for (std::int64_t i = 0; i < *steps; ++i) {
      const double f = *steps == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(*steps - 1);
      const double x = scale == "log" ? std::exp(std::log(*from) + f * (std::log(*to) - std::log(*from)))
                                      : *from + f * (*to - *from);
      if (const auto unit = range["unit"].value<std::string>()) {
        // The ends are in `unit`: each value is the quantity string "x unit", read as any other quantity.
        std::ostringstream text;
        text.precision(17);
        text << x << ' ' << *unit;
        values.push_back(text.str());
      } else if (integral)
        values.push_back(static_cast<std::int64_t>(std::llround(x)));
      else
        values.push_back(x);
    }
  } else {
    log.add(node.source(), "sweep", path, "expected an array of values or a range table, found " + type_name(node));
    return {};
  }
  if (values.empty()) log.add(node.source(), "sweep", path, "a swept value list must not be empty");
  return values;
}

void set_path(toml::table& tree, const std::string& path, toml::node&& value) {
  const auto parts = split_path(path);
  if (toml::table* table = table_at(tree, parts, parts.size() - 1, true))
    table->insert_or_assign(parts.back(), std::move(value));
}

}  // namespace

Override parse_override(const std::string& argument) {
  const auto eq = argument.find('=');
  const std::string path = eq == std::string::npos ? argument : argument.substr(0, eq);
  if (eq == std::string::npos || path.find('.') == std::string::npos || path.front() == '.' || path.back() == '.') {
    ConfigIssue issue;
    issue.file = "--set " + argument;
    issue.message = "expected table.key=value (e.g. --set solver.samples=1000)";
    throw ConfigError({issue});
  }
  return {path, argument.substr(eq + 1)};
}

std::vector<std::string> config_plugin_paths(const fs::path& file, const std::string* text) {
  const toml::table tree = parse_or_throw(file, text);
  std::vector<std::string> paths;
  if (const auto* array = tree.at_path("plugins.paths").as_array())
    for (const auto& item : *array)
      if (item.is_string()) paths.push_back(item.as_string()->get());
  return paths;
}

namespace {

/// [[compare]] entries: names unique, both cases among [cases], table pairs as two-element string arrays.
std::vector<Comparison> parse_comparisons(const toml::node& node, const std::vector<std::string>& case_names,
                                          bool has_sweep, IssueLog& log) {
  std::vector<Comparison> out;
  const auto* entries = node.as_array();
  if (entries == nullptr || !entries->is_array_of_tables()) {
    log.add(node.source(), "compare", "", "expected [[compare]] tables (name, cases, densities, statistics)");
    return out;
  }
  if (has_sweep) {
    log.add(node.source(), "compare", "", "comparisons set cases side by side; a study with a [sweep] has none");
    return out;
  }
  const std::vector<std::string> keys = {"name", "cases", "densities", "statistics", "maps"};
  for (const auto& item : *entries) {
    const toml::table& entry = *item.as_table();
    Comparison c;
    for (const auto& [key, value] : entry) {
      const std::string k(key.str());
      if (std::find(keys.begin(), keys.end(), k) == keys.end())
        log.add(value.source(), "compare", k,
                "unknown key (did you mean '" + nearest_name(k, keys) +
                    "'? valid: name, cases, densities, statistics, maps)");
    }
    if (const auto* name = entry.get_as<std::string>("name")) {
      c.name = name->get();
      for (const auto& other : out)
        if (other.name == c.name) log.add(name->source(), "compare", "name", "'" + c.name + "' is used twice");
    } else {
      log.add(entry.source(), "compare", "name", "expected a string naming the comparison (its summary key)");
    }
    const auto* cases = entry.get_as<toml::array>("cases");
    if (cases == nullptr || cases->size() != 2 || !cases->is_homogeneous(toml::node_type::string)) {
      log.add(cases ? cases->source() : entry.source(), "compare", "cases",
              "expected two case names, [\"reference\", \"candidate\"]");
    } else {
      for (std::size_t i = 0; i < 2; ++i) {
        const std::string name = cases->get(i)->as_string()->get();
        if (std::find(case_names.begin(), case_names.end(), name) == case_names.end())
          log.add(cases->get(i)->source(), "compare", "cases",
                  "no case named '" + name + "'" +
                      (case_names.empty() ? std::string(" (the study has no [cases])")
                                          : " (did you mean '" + nearest_name(name, case_names) + "'?)"));
        (i == 0 ? c.reference : c.candidate) = name;
      }
    }
    auto pairs = [&](const char* key, std::vector<std::pair<std::string, std::string>>& target) {
      const toml::node* n = entry.get(key);
      if (n == nullptr) return;
      const auto* list = n->as_array();
      bool ok = list != nullptr;
      if (ok)
        for (const auto& pair : *list) {
          const auto* two = pair.as_array();
          if (two == nullptr || two->size() != 2 || !two->is_homogeneous(toml::node_type::string)) {
            ok = false;
            break;
          }
          target.emplace_back(two->get(0)->as_string()->get(), two->get(1)->as_string()->get());
        }
      if (!ok)
        log.add(n->source(), "compare", key,
                "expected pairs of table names, [[\"reference table\", \"candidate table\"], ...]");
    };
    pairs("densities", c.densities);
    pairs("statistics", c.statistics);
    pairs("maps", c.maps);
    for (const auto& [a, b] : c.maps)
      if ((!a.empty() && a.back() == '*') != (!b.empty() && b.back() == '*'))
        log.add(entry.get("maps")->source(), "compare", "maps",
                "'" + a + "' and '" + b + "': both names end in '*' (a prefix) or neither does");
    if (c.densities.empty() && c.statistics.empty() && c.maps.empty())
      log.add(entry.source(), "compare", "densities", "a comparison needs densities, statistics or maps to compare");
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

StudyPlan load_study(const fs::path& file, const PluginRegistry& registry, const std::vector<Override>& overrides,
                     std::optional<std::uint64_t> seed_override, const std::vector<std::string>& only_cases,
                     const std::string* text) {
  std::vector<ConfigIssue> issues;
  IssueLog log(file.string(), issues);
  for (const auto& o : overrides) log.note_override(o.path, o.path + "=" + o.value);

  // One parse gives the structure: the case names (in file order) and the sweep axes. Every later parse reads
  // the same text from memory.
  toml::table tree = parse_or_throw(file, text);
  std::string file_text = text != nullptr ? *text : std::string();
  if (text == nullptr) {
    std::ifstream in(file);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    file_text = buffer.str();
  }
  std::vector<std::string> case_names;
  std::vector<Axis> axes;
  if (toml::node* cases = tree.get("cases")) {
    if (!cases->is_table()) {
      log.add(cases->source(), "cases", "", "expected a table of named cases ([cases.<name>])");
    } else {
      for (const auto& [name, node] : in_file_order(*cases->as_table())) {
        if (node->is_table())
          case_names.push_back(name);
        else
          log.add(node->source(), "cases." + name, "", "expected a table of overrides, found " + type_name(*node));
      }
    }
  }
  if (toml::node* sweep = tree.get("sweep")) {
    if (!sweep->is_table()) {
      log.add(sweep->source(), "sweep", "", "expected a table of swept paths ([sweep])");
    } else {
      for (const auto& [path, node] : in_file_order(*sweep->as_table())) {
        toml::table again = parse_or_throw(file, &file_text);
        toml::node* fresh = again.at_path("sweep").as_table()->get(path);
        const std::size_t count = sweep_values(path, *fresh, log).size();
        if (count > 0) axes.push_back({path, count});
        for (const auto& o : overrides)
          if (o.path == path)
            log.add(node->source(), "sweep", path, "is swept in [sweep], so --set " + o.path + " cannot override it");
      }
    }
  }
  std::vector<Comparison> comparisons;
  if (toml::node* compare = tree.get("compare"))
    comparisons = parse_comparisons(*compare, case_names, !axes.empty(), log);
  std::vector<std::string> skipped_comparisons;
  if (!only_cases.empty()) {
    for (const auto& wanted : only_cases)
      if (std::find(case_names.begin(), case_names.end(), wanted) == case_names.end()) {
        ConfigIssue issue;
        issue.file = "--case " + wanted;
        issue.message = case_names.empty() ? "the study has no [cases]"
                                           : "no case named '" + wanted + "' (did you mean '" +
                                                 nearest_name(wanted, case_names) + "'?)";
        issues.push_back(issue);
      }
    std::erase_if(case_names, [&](const std::string& name) {
      return std::find(only_cases.begin(), only_cases.end(), name) == only_cases.end();
    });
    std::erase_if(comparisons, [&](const Comparison& c) {
      const bool kept = std::find(case_names.begin(), case_names.end(), c.reference) != case_names.end() &&
                        std::find(case_names.begin(), case_names.end(), c.candidate) != case_names.end();
      if (!kept) skipped_comparisons.push_back(c.name);
      return !kept;
    });
  }
  // --set cases.<name>.<path>=v sets <path> in that case only (after the case's own values are merged in).
  const std::vector<std::string> all_cases = case_names;
  auto case_override = [](const Override& o) -> std::optional<std::pair<std::string, std::string>> {
    if (o.path.rfind("cases.", 0) != 0) return std::nullopt;
    const std::size_t dot = o.path.find('.', 6);
    if (dot == std::string::npos || dot + 1 >= o.path.size()) return std::pair<std::string, std::string>{"", ""};
    return std::pair<std::string, std::string>{o.path.substr(6, dot - 6), o.path.substr(dot + 1)};
  };
  for (const auto& o : overrides)
    if (const auto target = case_override(o)) {
      ConfigIssue issue;
      issue.file = "--set " + o.path + "=" + o.value;
      if (target->first.empty() || target->second.find('.') == std::string::npos)
        issue.message = "expected cases.<case>.<table>.<key>=value";
      else if (std::find(all_cases.begin(), all_cases.end(), target->first) == all_cases.end())
        issue.message = all_cases.empty() ? "the study has no [cases]"
                                          : "no case named '" + target->first + "' (did you mean '" +
                                                nearest_name(target->first, all_cases) + "'?)";
      else
        log.note_override(target->second, o.path + "=" + o.value);
      if (!issue.message.empty()) issues.push_back(issue);
    }
  for (const auto& o : overrides) {
    // The swept values and the comparisons are read from the file before any override is applied, so a --set
    // under [sweep] or [compare] would land in a table nothing reads again: refused rather than silently ignored.
    for (const std::string table : {"sweep", "compare"}) {
      if (o.path == table || o.path.rfind(table + ".", 0) == 0) {
        ConfigIssue issue;
        issue.file = "--set " + o.path + "=" + o.value;
        issue.message = "--set cannot change [" + table +
                        "]: its paths and values are read from the config file; "
                        "edit the file (or a copy of it)";
        issues.push_back(issue);
      }
    }
    // A value that opens with a quote is a TOML string and must be one: "abc (unclosed) or "a" b would
    // otherwise reach a text parameter with its quotes (a name no file has).
    if (!o.value.empty() && (o.value.front() == '"' || o.value.front() == '\'') && !quoted_string(o.value)) {
      ConfigIssue issue;
      issue.file = "--set " + o.path + "=" + o.value;
      issue.message =
          "a value that opens with a quote must be one TOML string (e.g. --set 'solver.survey=\"a b.csv\"')";
      issues.push_back(issue);
      continue;
    }
    // TOML would read "5 # five" as 5: a value with trailing text is a typo, not a comment.
    bool quoted = false;
    for (const char c : o.value) {
      if (c == '"' || c == '\'') quoted = !quoted;
      if ((c == '#' && !quoted) || c == '\n') {
        ConfigIssue issue;
        issue.file = "--set " + o.path + "=" + o.value;
        issue.message = "trailing text after the value (a '#' or a line break); quote a string that holds one";
        issues.push_back(issue);
        break;
      }
    }
  }
  std::vector<toml::array> range_cache(axes.size());
  std::vector<std::set<std::string>> skipped(overrides.size());
  std::vector<bool> used(overrides.size(), false), not_a_table(overrides.size(), false);
  if (case_names.empty()) case_names.push_back("");
  const bool multiple_cases = case_names.size() > 1;

  // Each concrete config comes from a fresh parse with its nodes moved into place, so every value keeps
  // the line and column it was written at (toml++ drops them on copy).
  auto concrete = [&](const std::string& case_name, std::size_t point, SweepPoint& sweep_point) {
    toml::table t = parse_or_throw(file, &file_text);
    toml::table cases, sweep;
    if (toml::node* c = t.get("cases"); c != nullptr && c->is_table()) cases = std::move(*c->as_table());
    if (toml::node* s = t.get("sweep"); s != nullptr && s->is_table()) sweep = std::move(*s->as_table());
    t.erase("cases");
    t.erase("sweep");
    t.erase("compare");
    if (seed_override)
      if (toml::table* study = table_at(t, {"study"}, 1, true))
        study->insert_or_assign("seed", static_cast<std::int64_t>(*seed_override));
    if (!case_name.empty()) deep_merge(t, std::move(*cases.get(case_name)->as_table()));
    // General overrides first, then the case's own: `cases.<case>.<path>` wins whatever the order on the line.
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < overrides.size(); ++i)
      if (!case_override(overrides[i])) order.push_back(i);
    for (std::size_t i = 0; i < overrides.size(); ++i)
      if (case_override(overrides[i])) order.push_back(i);
    for (const std::size_t i : order) {
      const Override& o = overrides[i];
      Override applied = o;
      if (const auto target = case_override(o)) {
        if (target->first != case_name) continue;
        applied.path = target->second;
      } else if (multiple_cases && unknown_to_plugin(t, o, registry)) {
        skipped[i].insert(case_name);
        continue;
      }
      if (!apply_override(t, applied, registry) && !not_a_table[i]) {
        not_a_table[i] = true;
        ConfigIssue issue;
        issue.file = "--set " + o.path + "=" + o.value;
        issue.message = "a value that is not a table stands on the path '" + applied.path + "' (nothing to set in it)";
        issues.push_back(issue);
      }
      used[i] = true;
    }
    std::size_t rest = point;
    std::vector<toml::array> values(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {  // the first axis varies slowest
      const std::size_t index = rest % axes[a].count;
      rest /= axes[a].count;
      toml::node* listed = sweep.get(axes[a].path);
      toml::node* picked = nullptr;
      if (listed->is_array()) {
        picked = listed->as_array()->get(index);  // moved below: keeps its line and column
      } else {
        // A range: its values are computed once per axis (not once per point, which made big sweeps quadratic).
        if (range_cache[a].empty()) {
          std::vector<ConfigIssue> ignored;  // already reported while counting
          IssueLog silent(file.string(), ignored);
          toml::table again = parse_or_throw(file, &file_text);
          range_cache[a] = sweep_values(axes[a].path, *again.at_path("sweep").as_table()->get(axes[a].path), silent);
        }
        values[a].push_back(*range_cache[a].get(index));
        picked = values[a].get(0);
      }
      toml::node& value = *picked;
      // A swept quantity written with its unit ("3000 ft") is a number too: its column holds the SI value.
      units::Quantity quantity;
      const ParamSpec* swept_spec = value.is_string() ? spec_for(t, split_path(axes[a].path), registry) : nullptr;
      double swept_si = 0.0;
      bool swept_quantity = false;
      if (swept_spec != nullptr && swept_spec->type == ParamType::real &&
          units::parse_quantity(value.as_string()->get(), quantity)) {
        try {
          swept_si = units::to_si(quantity.value, quantity.unit, swept_spec->unit);
          swept_quantity = true;
        } catch (const std::invalid_argument&) {
          // reported by the validation of this point
        }
      }
      if (swept_quantity)
        sweep_point.numeric.emplace(sweep_point.numeric.begin(), axes[a].path, swept_si);
      else if (value.is_number())
        sweep_point.numeric.emplace(sweep_point.numeric.begin(), axes[a].path, value.value<double>().value_or(0.0));
      else
        sweep_point.labels.emplace(sweep_point.labels.begin(), axes[a].path,
                                   value.is_string() ? value.as_string()->get() : std::string("?"));
      set_path(t, axes[a].path, std::move(value));  // a move keeps the source location
    }
    return t;
  };

  StudyPlan plan;
  plan.config_file = file;
  plan.has_cases = !(case_names.size() == 1 && case_names.front().empty());
  plan.has_sweep = !axes.empty();
  for (const auto& axis : axes) plan.swept_paths.push_back(axis.path);
  std::size_t point_count = 1;
  for (const auto& axis : axes) {
    if (point_count > max_sweep_points / axis.count) {
      log.add(tree.get("sweep")->source(), "sweep", axis.path,
              "the ranges together give more than " + std::to_string(max_sweep_points) +
                  " sweep points (each point is validated and run as a study of its own)");
      point_count = 0;  // refused: no point is expanded, and the log's error stops the study
      break;
    }
    point_count *= axis.count;
  }
  for (const auto& name : case_names) {
    CasePlan case_plan;
    case_plan.name = name.empty() ? "base" : name;
    for (std::size_t point = 0; point < point_count; ++point) {
      SweepPoint sweep_point;
      const toml::table t = concrete(name, point, sweep_point);
      sweep_point.study = validate_tree(t, registry, log);
      case_plan.points.push_back(std::move(sweep_point));
    }
    plan.cases.push_back(std::move(case_plan));
  }
  plan.comparisons = std::move(comparisons);
  plan.skipped_comparisons = std::move(skipped_comparisons);
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    if (skipped[i].empty()) continue;
    std::string names;
    for (const auto& name : skipped[i]) names += (names.empty() ? "" : ", ") + name;
    if (!used[i]) {
      ConfigIssue issue;
      issue.file = "--set " + overrides[i].path + "=" + overrides[i].value;
      issue.message = "no case's plugin has this key (cases: " + names + ")";
      issues.push_back(issue);
    } else {
      plan.notes.push_back("--set " + overrides[i].path + " was not applied to case" +
                           (skipped[i].size() == 1 ? " " : "s ") + names + ": its plugin has no such key");
    }
  }
  if (!issues.empty()) throw ConfigError(issues);

  const toml::table& base_resolved = plan.cases.front().points.front().study.tree;
  plan.name = base_resolved.at_path("study.name").value_or(std::string("study"));
  plan.description = base_resolved.at_path("study.description").value_or(std::string());
  plan.seed = static_cast<std::uint64_t>(base_resolved.at_path("study.seed").value_or(std::int64_t{0}));
  plan.strict = base_resolved.at_path("study.strict").value_or(false);
  plan.units = base_resolved.at_path("study.units").value_or(std::string("si"));

  // config.resolved.toml: the base with every default filled, then the cases and sweep as given (with the
  // command-line overrides folded in), so rerunning it rebuilds exactly the same concrete configs.
  toml::table base = tree;
  toml::table cases_table, sweep_table;
  toml::array compare_array;
  if (const auto* c = base.get_as<toml::table>("cases")) cases_table = *c;
  if (const auto* s = base.get_as<toml::table>("sweep")) sweep_table = *s;
  if (const auto* c = base.get_as<toml::array>("compare")) compare_array = *c;
  base.erase("cases");
  base.erase("sweep");
  base.erase("compare");
  if (seed_override)
    if (toml::table* study = table_at(base, {"study"}, 1, true))
      study->insert_or_assign("seed", static_cast<std::int64_t>(*seed_override));
  for (const auto& o : overrides)
    if (!case_override(o)) (void)apply_override(base, o, registry);
  toml::table resolved_base;
  {
    std::vector<ConfigIssue> ignored;
    IssueLog quiet(file.string(), ignored);
    resolved_base = validate_tree(base, registry, quiet).tree;
    if (!ignored.empty()) resolved_base = base;  // only the cases make the base valid: keep it as written
  }
  // --case: the resolved config holds the cases (and comparisons) that ran, so rerunning it reproduces them.
  if (!only_cases.empty()) {
    std::vector<std::string> dropped;
    for (auto&& [name, node] : cases_table)
      if (std::find(only_cases.begin(), only_cases.end(), std::string(name.str())) == only_cases.end())
        dropped.emplace_back(name.str());
    for (const auto& name : dropped) cases_table.erase(name);
    toml::array kept;
    for (auto& entry : compare_array) {
      const auto* t = entry.as_table();
      const std::string name =
          t != nullptr ? t->get_as<std::string>("name") ? t->get_as<std::string>("name")->get() : "" : "";
      if (std::find(plan.skipped_comparisons.begin(), plan.skipped_comparisons.end(), name) ==
          plan.skipped_comparisons.end())
        kept.push_back(entry);
    }
    compare_array = std::move(kept);
  }
  if (!cases_table.empty()) {
    for (auto&& [name, node] : cases_table) {
      if (!node.is_table()) continue;
      for (const auto& o : overrides)
        if (!case_override(o) && has_path(*node.as_table(), split_path(o.path)))
          (void)apply_override(*node.as_table(), o, registry);
      for (const auto& o : overrides)
        if (const auto target = case_override(o); target && target->first == std::string(name.str()))
          (void)apply_override(*node.as_table(), {target->second, o.value}, registry);
      // A `file` value a case writes is relative to this config: store the absolute path the run used, so the
      // resolved config reruns from any folder (the base's values are absolute already, from validation).
      for (const CasePlan& case_plan : plan.cases) {
        if (case_plan.name != std::string(name.str()) || case_plan.points.empty()) continue;
        const ResolvedStudy& study = case_plan.points.front().study;
        std::vector<const ComponentConfig*> used{&study.solver};
        for (const auto& c : study.components) used.push_back(&c);
        for (const ComponentConfig* c : used) {
          if (c->plugin == nullptr) continue;
          for (const ParamSpec& spec : c->plugin->description->parameters) {
            if (spec.type != ParamType::file || !c->parameters.has(spec.name)) continue;
            auto parts = split_path(c->table);
            parts.push_back(spec.name);
            if (has_path(*node.as_table(), parts))
              set_path(*node.as_table(), c->table + "." + spec.name,
                       toml::value<std::string>(c->parameters.text(spec.name)));
          }
        }
      }
    }
    resolved_base.insert("cases", cases_table);
  }
  if (!sweep_table.empty()) resolved_base.insert("sweep", sweep_table);
  if (!compare_array.empty()) resolved_base.insert("compare", compare_array);
  std::ostringstream out;
  out << "# Resolved by drillsim: every default filled in. `drillsim run` on this file reproduces the run.\n"
      << resolved_base << "\n";
  plan.resolved_toml = out.str();
  return plan;
}

}  // namespace drillsim::host
