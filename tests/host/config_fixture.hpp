// Writes a config to a temporary file and loads it against the built-in plugins.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "plugin_registry.hpp"
#include "study_config.hpp"

namespace drillsim::test {

inline const host::PluginRegistry& builtin_registry() {
  static const host::PluginRegistry registry = [] {
    host::PluginRegistry r;
    r.index_builtin_directory(DRILLSIM_TEST_PLUGIN_DIR);  // as the host does: opens the plugins a test names
    return r;
  }();
  return registry;
}

class TempConfig {
 public:
  explicit TempConfig(const std::string& text, const std::string& name = "study.toml") {
    dir_ = std::filesystem::temp_directory_path() /
           ("drillsim-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::create_directories(dir_);
    path_ = dir_ / name;
    std::ofstream(path_) << text;
  }
  ~TempConfig() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }

 private:
  static int& counter() {
    static int value = 0;
    return value;
  }
  std::filesystem::path dir_, path_;
};

/// The quickstart study, small, as a base that tests edit.
inline std::string small_study() {
  return R"([study]
name = "small"
seed = 7

[solver]
plugin = "linear_monte_carlo"
samples = 64
dt = 0.01
duration = 1.0
output_points = 10

[model]
plugin = "linear_oscillator"
natural_frequency = 6.283185307179586
damping_ratio = 0.05

[excitation]
plugin = "white_noise"
S0 = 0.01
)";
}

/// Replaces the first occurrence of `from` in `text`.
inline std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The issues load_study reports for `text` (empty if it loads).
inline std::vector<host::ConfigIssue> issues_of(const std::string& text, std::vector<host::Override> overrides = {}) {
  TempConfig config(text);
  try {
    (void)host::load_study(config.path(), builtin_registry(), overrides, std::nullopt);
  } catch (const host::ConfigError& error) {
    return error.issues();
  }
  return {};
}

}  // namespace drillsim::test
