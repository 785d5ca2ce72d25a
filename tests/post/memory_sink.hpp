// An in-memory ResultSink for post-processor tests: keeps everything it is given, in order.
#pragma once

#include <drillsim/results.hpp>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace drillsim::test {

class MemorySink final : public ResultSink {
 public:
  void scalar(const std::string& name, double value) override {
    if (!scalars.emplace(name, value).second) throw std::logic_error("scalar '" + name + "' written twice");
  }
  void table(Table t) override { store.tables.push_back(std::move(t)); }
  void array(Array a) override { store.arrays.push_back(std::move(a)); }
  void plot(Plot p) override { store.plots.push_back(std::move(p)); }
  void samples(SampleSet set) override { sets.push_back(std::move(set)); }

  /// The value of a scalar; throws if it was never written (so a missing key fails the test loudly).
  [[nodiscard]] double at(const std::string& name) const {
    auto it = scalars.find(name);
    if (it == scalars.end()) throw std::out_of_range("scalar '" + name + "' was not written");
    return it->second;
  }
  [[nodiscard]] bool has(const std::string& name) const { return scalars.count(name) != 0; }

  std::map<std::string, double> scalars;
  ResultStore store;
  std::vector<SampleSet> sets;
};

}  // namespace drillsim::test
