// Reads a study config (TOML), applies --set overrides, expands [cases] and [sweep], and validates every
// table against its plugin's schema before anything is constructed (see docs/config.md).
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config_error.hpp"
#include "drillsim/parameters.hpp"
#include "plugin_registry.hpp"

namespace drillsim::host {

/// Where a value was written: file:line:column, or the --set argument that gave it (line 0).
struct SourceSpot {
  std::string file;
  int line = 0, column = 0;
};

/// One plugin wired to a table, with its validated parameters.
struct ComponentConfig {
  std::string table;  // "model", "random.friction", "post.moments"
  std::string role;   // slot role: "model", "random", "post"
  const PluginEntry* plugin = nullptr;
  ParameterSet parameters;
  SourceSpot spot;                          // the table's `plugin` key (or the table)
  std::map<std::string, SourceSpot> spots;  // every key the config wrote, for errors found after validation
};

/// A fully resolved, validated configuration of one (case, sweep point).
struct ResolvedStudy {
  ComponentConfig solver;
  std::vector<ComponentConfig> components;  // solver slots, in config order
  std::vector<ComponentConfig> post;        // analysis post-processors
  std::vector<ComponentConfig> writers;     // writer post-processors
  toml::table tree;                         // the concrete config with every default filled
};

struct SweepPoint {
  std::vector<std::pair<std::string, double>> numeric;      // swept numeric values (table columns)
  std::vector<std::pair<std::string, std::string>> labels;  // swept non-numeric values
  ResolvedStudy study;
};

struct CasePlan {
  std::string name;                // "base" without [cases]
  std::vector<SweepPoint> points;  // one point without [sweep]
};

/// A [[compare]] entry: tables of two cases set side by side after the run (path integration vs Monte Carlo,
/// statistical linearisation vs Monte Carlo, two friction laws, ...).
struct Comparison {
  std::string name;                  // summary key under "comparisons"
  std::string reference, candidate;  // case names
  // Density tables (first column the abscissa, the others densities over it): L1 distance per column.
  std::vector<std::pair<std::string, std::string>> densities;
  // Statistics tables (same rows): candidate - reference per column and row.
  std::vector<std::pair<std::string, std::string>> statistics;
  // Map arrays (a trailing '*' matches every array with that prefix and the same rest in both cases): the
  // plots drawing them get one colour scale, so the two cases' maps can be read side by side.
  std::vector<std::pair<std::string, std::string>> maps;
};

struct StudyPlan {
  std::filesystem::path config_file;
  std::string name;
  std::string description;
  std::string units = "si";  // [study] units: "si" or "field", the system of the CSVs, plots and summary's display
  std::uint64_t seed = 0;
  bool strict = false;  // [study] strict: every warning stops the run
  bool has_cases = false;
  bool has_sweep = false;
  std::vector<std::string> swept_paths;
  std::vector<CasePlan> cases;
  std::vector<Comparison> comparisons;
  std::vector<std::string> skipped_comparisons;  // [[compare]] entries whose cases --case left out
  std::vector<std::string> notes;                // e.g. a --set skipped in cases whose plugin lacks the key
  std::string resolved_toml;                     // config.resolved.toml: rerunning it reproduces the run
};

struct Override {
  std::string path;   // "solver.samples"
  std::string value;  // text as typed on the command line
};

/// Parses the file and returns the plugin folders it names ([plugins] paths), for loading the registry.
/// `text`, when given, is the config's contents (a study built in memory, e.g. from Python); `file` then
/// only names it in error messages and anchors its relative paths.
std::vector<std::string> config_plugin_paths(const std::filesystem::path& file, const std::string* text = nullptr);

/// Parses, overrides, expands and validates. Throws ConfigError listing every problem.
/// `only_cases` (from --case) keeps those [cases] alone, in file order; empty keeps all. `text`, when given,
/// is the config's contents, read instead of the file (see config_plugin_paths).
StudyPlan load_study(const std::filesystem::path& file, const PluginRegistry& registry,
                     const std::vector<Override>& overrides, std::optional<std::uint64_t> seed_override,
                     const std::vector<std::string>& only_cases = {}, const std::string* text = nullptr);

/// Parses "table.key=value" (throws ConfigError naming the argument when malformed).
Override parse_override(const std::string& argument);

/// Host-level schemas ([study], [plugins], [output]) documented like a plugin's.
const Schema& study_schema();
const Schema& plugins_schema();
const Schema& output_schema();

}  // namespace drillsim::host
