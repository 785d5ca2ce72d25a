#include "progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace drillsim::host {

ProgressBar::ProgressBar(bool enabled, std::function<void(const std::string&, double)> listener)
    : enabled_(enabled && isatty(STDERR_FILENO) == 1), listener_(std::move(listener)) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(const std::string& label, double fraction) {
  if (listener_) listener_(label, fraction);
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (label != label_) {
    label_ = label;
    stage_start_ = now;
  } else if (now - last_draw_ < std::chrono::milliseconds(100) && fraction < 1.0) {
    return;
  }
  last_draw_ = now;
  fraction = fraction < 0 ? 0 : (fraction > 1 ? 1 : fraction);
  const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
  const int width = 30;
  const int filled = static_cast<int>(fraction * width);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  char eta[32] = "--:--";
  if (fraction > 0.01) {
    const int seconds = static_cast<int>(elapsed * (1.0 - fraction) / fraction + 0.5);
    std::snprintf(eta, sizeof eta, "%02d:%02d", seconds / 60, seconds % 60);
  }
  std::fprintf(stderr, "\r%-40.40s [%s] %3d%% ETA %s ", label.c_str(), bar.c_str(), static_cast<int>(fraction * 100),
               eta);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

}  // namespace drillsim::host
