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

#include "support/serial_study_context.hpp"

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

class FakeStudy final : public SerialStudyContext {
 public:
  std::map<std::string, std::shared_ptr<Plugin>> single;
  std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> random;
  std::uint64_t master_seed = 20261214;
  FakeStudy() { block = 1000; }

  ParameterSet solver_parameters;
  MemoryResults sink;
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
  std::uint64_t seed() const noexcept override { return master_seed; }
  const std::string& case_name() const noexcept override { return name; }
  ResultSink& results() noexcept override { return sink; }
};

}  // namespace drillsim::test::sdof
