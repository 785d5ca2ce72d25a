// Status: the only way an error crosses the plugin boundary (exceptions never do).
#pragma once

#include <string>
#include <utility>

namespace drillsim {

enum class StatusCode {
  ok = 0,
  invalid_parameter,  // a value the schema accepted but the model cannot use
  not_provided,       // an optional capability the plugin does not implement
  diverged,           // an integration blew up
  not_converged,      // an iterative solve failed
  cancelled,          // the user asked to stop (Ctrl-C)
  failed,             // anything else
};

class Status {
 public:
  Status() = default;
  static Status ok() { return {}; }
  static Status error(StatusCode code, std::string message) { return Status(code, std::move(message)); }
  static Status invalid(std::string message) { return error(StatusCode::invalid_parameter, std::move(message)); }
  /// A rule broken by parameter `key` of the reporting plugin's own table: the host reports it at that key's
  /// file:line:column (or the --set argument that gave it).
  static Status invalid_key(std::string key, std::string message) {
    Status status = invalid(std::move(message));
    status.key_ = std::move(key);
    return status;
  }
  static Status failure(std::string message) { return error(StatusCode::failed, std::move(message)); }
  static Status not_provided(std::string message = {}) { return error(StatusCode::not_provided, std::move(message)); }

  [[nodiscard]] bool is_ok() const noexcept { return code_ == StatusCode::ok; }
  explicit operator bool() const noexcept { return is_ok(); }
  [[nodiscard]] StatusCode code() const noexcept { return code_; }
  [[nodiscard]] const std::string& message() const noexcept { return message_; }
  /// The parameter the problem is about (empty: the plugin's table as a whole, or not a config problem).
  [[nodiscard]] const std::string& key() const noexcept { return key_; }

 private:
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  StatusCode code_ = StatusCode::ok;
  std::string message_;
  std::string key_;
};

/// Returns from the enclosing function when `expr` is not ok.
#define DRILLSIM_TRY(expr)                          \
  do {                                              \
    ::drillsim::Status drillsim_status_ = (expr);   \
    if (!drillsim_status_) return drillsim_status_; \
  } while (false)

}  // namespace drillsim
