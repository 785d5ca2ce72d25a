// The part of a test's StudyContext that every area shares: one thread, sample blocks computed one after another
// in sample order, warnings collected. An area's fake adds what differs: its parameters, how it names its
// components, its seed and case name, and the result sink its checks read.
#pragma once

#include <algorithm>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <functional>
#include <string>
#include <vector>

namespace drillsim::test {

class SerialStudyContext : public StudyContext {
 public:
  std::uint64_t stream(const std::string& role) const noexcept override { return stream_id(role.c_str()); }
  std::size_t threads() const noexcept override { return 1; }
  Status map_samples(std::uint64_t count, std::size_t values_per_sample, const SampleKernel& kernel,
                     std::vector<double>& out) override {
    out.assign(static_cast<std::size_t>(count) * values_per_sample, 0.0);
    for (std::uint64_t first = 0; first < count; first += block) {
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(block, count - first));
      DRILLSIM_TRY(kernel(first, n, out.data() + first * values_per_sample));
    }
    return Status::ok();
  }
  void parallel_for(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) override {
    body(0, count);
  }
  void progress(const std::string&, double) noexcept override {}
  bool stop_requested() const noexcept override { return false; }
  void warn(const std::string& message) override { warnings.push_back(message); }

  std::uint64_t block = 64;  // samples per kernel call
  std::vector<std::string> warnings;
};

}  // namespace drillsim::test
