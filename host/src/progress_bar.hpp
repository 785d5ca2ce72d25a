// Progress bar with ETA on stderr, only when stderr is a terminal and the user did not ask for quiet.
#pragma once

#include <chrono>
#include <functional>
#include <mutex>
#include <string>

namespace drillsim::host {

class ProgressBar {
 public:
  /// `listener`, when set, hears every update (label, fraction), drawn or not (the Python module's bar).
  explicit ProgressBar(bool enabled, std::function<void(const std::string&, double)> listener = {});
  ~ProgressBar();
  /// fraction in [0, 1]; redraws at most ten times a second.
  void update(const std::string& label, double fraction);
  void finish();

 private:
  bool enabled_;
  std::function<void(const std::string&, double)> listener_;
  std::mutex mutex_;
  std::string label_;
  std::chrono::steady_clock::time_point stage_start_, last_draw_;
  bool drawn_ = false;
};

}  // namespace drillsim::host
