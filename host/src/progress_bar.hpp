// Progress bar with ETA on stderr, only when stderr is a terminal and the user did not ask for quiet.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace drillsim::host {

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled);
  ~ProgressBar();
  /// fraction in [0, 1]; redraws at most ten times a second.
  void update(const std::string& label, double fraction);
  void finish();

 private:
  bool enabled_;
  std::mutex mutex_;
  std::string label_;
  std::chrono::steady_clock::time_point stage_start_, last_draw_;
  bool drawn_ = false;
};

}  // namespace drillsim::host
