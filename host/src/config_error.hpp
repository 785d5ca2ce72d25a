// Config problems, each located at file:line:column with the table and key, collected and reported
// together so a user fixes all of them in one edit.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace drillsim::host {

struct ConfigIssue {
  std::string file;
  int line = 0;
  int column = 0;
  std::string table;  // e.g. "solver" or "random.friction"
  std::string key;    // may be empty for a whole-table problem
  std::string message;

  [[nodiscard]] std::string format() const;
};

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<ConfigIssue> issues);
  [[nodiscard]] const std::vector<ConfigIssue>& issues() const noexcept { return issues_; }

 private:
  std::vector<ConfigIssue> issues_;
};

}  // namespace drillsim::host
