#include "config_error.hpp"

namespace drillsim::host {

std::string ConfigIssue::format() const {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line) + ":" + std::to_string(column);
  std::string what = table.empty() ? std::string{} : "[" + table + "]";
  if (!key.empty()) what += (what.empty() ? "" : " ") + key;
  return where + ": " + (what.empty() ? "" : what + ": ") + message;
}

namespace {
std::string join(const std::vector<ConfigIssue>& issues) {
  std::string out = std::to_string(issues.size()) + (issues.size() == 1 ? " config error" : " config errors");
  for (const auto& issue : issues) out += "\n  " + issue.format();
  return out;
}
}  // namespace

ConfigError::ConfigError(std::vector<ConfigIssue> issues)
    : std::runtime_error(join(issues)), issues_(std::move(issues)) {}

}  // namespace drillsim::host
