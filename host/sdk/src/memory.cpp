// How much memory a run may still take, for the solvers' estimates in validate(): a run that cannot fit is
// refused up front with the estimate, instead of dying of std::bad_alloc (or the OOM killer) hours in.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "drillsim/solver.hpp"

namespace drillsim {

namespace {

std::uint64_t meminfo_available() {
  std::ifstream meminfo("/proc/meminfo");
  std::string name, unit;
  std::uint64_t kib = 0;
  while (meminfo >> name >> kib) {
    std::getline(meminfo, unit);
    if (name == "MemAvailable:") return kib * 1024;
  }
  return 0;
}

/// The cgroup v2 (or v1) memory limit minus what the group uses, where one is set.
std::uint64_t cgroup_headroom() {
  for (const auto& [limit_file, usage_file] :
       {std::pair{"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"},
        std::pair{"/sys/fs/cgroup/memory/memory.limit_in_bytes", "/sys/fs/cgroup/memory/memory.usage_in_bytes"}}) {
    std::ifstream limit_in(limit_file), usage_in(usage_file);
    std::uint64_t limit = 0, usage = 0;
    if (limit_in >> limit && usage_in >> usage) return limit > usage ? limit - usage : 0;
  }
  return 0;
}

std::string gibibytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return text;
}

}  // namespace

std::uint64_t available_memory_bytes() noexcept {
  // Read once per process: `check` asks for every point of a sweep (100,000 of them), and the answer is an
  // estimate for the run about to start, not a live gauge.
  static const std::uint64_t bytes = []() noexcept -> std::uint64_t {
    try {
      const std::uint64_t system = meminfo_available();
      const std::uint64_t group = cgroup_headroom();
      if (system == 0) return group;
      return group != 0 && group < system ? group : system;
    } catch (...) {
      return 0;
    }
  }();
  return bytes;
}

void require_memory(ConfigReport& report, const std::string& key, double bytes, const std::string& what) {
  const std::uint64_t available = available_memory_bytes();
  if (!(bytes >= 0.0) || available == 0) return;
  if (bytes > static_cast<double>(available))
    report.error(key, "needs " + gibibytes(bytes) + " for " + what + ", " + gibibytes(static_cast<double>(available)) +
                          " available (rule: the run's memory must fit the machine's)");
}

}  // namespace drillsim
