// A StudyContext for driving a solver plugin in a unit test without the host: components by role, sequential
// map_samples in blocks of a chosen size (so chunking independence can be tested), results kept in memory.
#pragma once

#include <drillsim/sdk.hpp>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace drillsim::test::sdof {

class MemoryResults final : public ResultSink {
 public:
  void scalar(const std::string& name, double value) override { scalars[name] = value; }
  void table(Table t) override { tables.push_back(std::move(t)); }
  void array(Array a) override { arrays.push_back(std::move(a)); }
  void plot(Plot p) override { plots.push_back(std::move(p)); }
  void samples(SampleSet s) override { sets.push_back(std::move(s)); }

  [[nodiscard]] double at(const std::string& name) const {
    auto it = scalars.find(name);
    if (it == scalars.end()) throw std::out_of_range("scalar '" + name + "' was not written");
    return it->second;
  }
  [[nodiscard]] const Table& table_named(const std::string& name) const {
    for (const auto& t : tables)
      if (t.name == name) return t;
    throw std::out_of_range("table '" + name + "' was not written");
  }
  [[nodiscard]] const Array& array_named(const std::string& name) const {
    for (const auto& a : arrays)
      if (a.name == name) return a;
    throw std::out_of_range("array '" + name + "' was not written");
  }
  [[nodiscard]] const SampleSet& set_named(const std::string& name) const {
    for (const auto& s : sets)
      if (s.name == name) return s;
    throw std::out_of_range("sample set '" + name + "' was not written");
  }

  std::map<std::string, double> scalars;
  std::vector<Table> tables;
  std::vector<Array> arrays;
  std::vector<Plot> plots;
  std::vector<SampleSet> sets;
};

inline const std::vector<double>& column(const Table& table, const std::string& name) {
  for (const auto& c : table.columns)
    if (c.name == name) return c.values;
  throw std::out_of_range("table '" + table.name + "' has no column '" + name + "'");
}

class FakeStudy final : public StudyContext {
 public:
  std::map<std::string, std::shared_ptr<Plugin>> single;
  std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> random;
  std::uint64_t master_seed = 20261214;
  std::size_t block = 1000;
  ParameterSet solver_parameters;
  MemoryResults sink;
  std::vector<std::string> warnings;
  std::string name = "base";

  const ParameterSet& parameters() const noexcept override { return solver_parameters; }
  Plugin* component(const std::string& role) const noexcept override {
    auto it = single.find(role);
    return it == single.end() ? nullptr : it->second.get();
  }
  std::vector<std::pair<std::string, Plugin*>> components(const std::string& role) const override {
    std::vector<std::pair<std::string, Plugin*>> out;
    if (role == "random")
      for (const auto& [n, p] : random) out.emplace_back(n, p.get());
    return out;
  }
  std::uint64_t stream(const std::string& role) const noexcept override { return stream_id(role.c_str()); }
  std::uint64_t seed() const noexcept override { return master_seed; }
  std::size_t threads() const noexcept override { return 1; }
  const std::string& case_name() const noexcept override { return name; }
  Status map_samples(std::uint64_t count, std::size_t width, const SampleKernel& kernel,
                     std::vector<double>& out) override {
    out.assign(count * width, 0.0);
    for (std::uint64_t first = 0; first < count; first += block) {
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(block, count - first));
      DRILLSIM_TRY(kernel(first, n, out.data() + first * width));
    }
    return Status::ok();
  }
  void parallel_for(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) override {
    body(0, count);
  }
  ResultSink& results() noexcept override { return sink; }
  void progress(const std::string&, double) noexcept override {}
  bool stop_requested() const noexcept override { return false; }
  void warn(const std::string& message) override { warnings.push_back(message); }
};

}  // namespace drillsim::test::sdof
