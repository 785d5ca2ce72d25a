// Plugin kind: post-processor. Two roles, a plugin may play either or both:
//  - analysis: called once per case with every SampleSet the solver published (moments, percentiles,
//    histograms); a plugin analyses the sets its parameters select (by default, all of them);
//  - writing: called once at the end with the whole result store (CSV, HDF5, plots).
#pragma once

#include <string>
#include <vector>

#include "drillsim/plugin.hpp"
#include "drillsim/results.hpp"

namespace drillsim {

struct WriteReport {
  std::vector<std::string> files;     // paths relative to the results folder
  std::vector<std::string> warnings;  // e.g. "gnuplot not found: plots skipped"
};

class PostProcessor : public Plugin {
 public:
  static constexpr PluginKind kind = PluginKind::post_processor;
  ~PostProcessor() override;

  virtual Status analyse(const std::vector<SampleSet>& sets, ResultSink& sink) noexcept;
  virtual Status write(const ResultStore& store, const std::string& directory, WriteReport& report) noexcept;
};

}  // namespace drillsim
