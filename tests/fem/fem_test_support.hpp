// Support for the [fem] tests: the seed's chapter-3 components as plugins, an in-memory StudyContext that runs
// a solver serially, and small helpers.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "support/plugin_fixture.hpp"
#include "support/serial_study_context.hpp"

namespace drillsim::test::fem {

inline constexpr double pi = 3.14159265358979323846;

/// Polar moment pi (D^4 - d^4) / 32.
inline double polar_moment(double outer, double inner) { return pi / 32.0 * (std::pow(outer, 4) - std::pow(inner, 4)); }

/// One [[model.sections]] entry.
inline ParameterSet section(double length, double outer, double inner, std::int64_t elements, double density = 7850.0,
                            double shear_modulus = 7.6923e10, const std::string& name = "section") {
  ParameterSet s;
  s.set("name", name);
  s.set("length", length);
  s.set("outer_diameter", outer);
  s.set("inner_diameter", inner);
  s.set("elements", elements);
  s.set("density", density);
  s.set("shear_modulus", shear_modulus);
  return s;
}

/// The seed's string (Table 3.1) with `refine` times the element counts 20 + 10.
inline std::vector<ParameterSet> seed_sections(std::int64_t refine = 1) {
  return {section(1000.0, 0.127, 0.095, 20 * refine, 7850.0, 7.6923e10, "pipe"),
          section(200.0, 0.2286, 0.0762, 10 * refine, 7850.0, 7.6923e10, "collar")};
}

/// Assembled M, C, K of an element model.
struct Assembled {
  Eigen::MatrixXd M, C, K;
};
inline Assembled assemble(const ElementModel& model) {
  const auto n = static_cast<Eigen::Index>(model.dof_count());
  Assembled a{Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n)};
  const Status status = model.assemble(a.M.data(), a.C.data(), a.K.data());
  if (!status) throw std::runtime_error("assemble: " + status.message());
  return a;
}

inline StructuralSystem structural_system(const ElementModel& model) {
  const Assembled a = assemble(model);
  StructuralSystem s;
  s.mass = a.M;
  s.damping = a.C;
  s.stiffness = a.K;
  s.half_bandwidth = model.half_bandwidth();
  s.interface_dofs = {static_cast<std::size_t>(model.dof("bit_torsional"))};
  return s;
}

/// Keeps whatever a solver writes.
class Sink final : public ResultSink {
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
  [[nodiscard]] bool has(const std::string& name) const { return scalars.count(name) != 0; }
  [[nodiscard]] const Table& find_table(const std::string& name) const {
    for (const auto& t : tables)
      if (t.name == name) return t;
    throw std::out_of_range("table '" + name + "' was not written");
  }
  [[nodiscard]] const std::vector<double>& column(const std::string& table, const std::string& name) const {
    for (const auto& c : find_table(table).columns)
      if (c.name == name) return c.values;
    throw std::out_of_range("column '" + name + "' not in table '" + table + "'");
  }
  [[nodiscard]] const SampleSet& find_set(const std::string& name) const {
    for (const auto& s : sets)
      if (s.name == name) return s;
    throw std::out_of_range("sample set '" + name + "' was not published");
  }

  std::map<std::string, double> scalars;
  std::vector<Table> tables;
  std::vector<Array> arrays;
  std::vector<Plot> plots;
  std::vector<SampleSet> sets;
};

/// A serial StudyContext over explicit components: `single` by role, `random` as the random inputs.
class Context final : public SerialStudyContext {
 public:
  const ParameterSet& parameters() const noexcept override { return parameters_; }
  Plugin* component(const std::string& role) const noexcept override {
    auto it = single.find(role);
    return it == single.end() ? nullptr : it->second.get();
  }
  std::vector<std::pair<std::string, Plugin*>> components(const std::string& role) const override {
    std::vector<std::pair<std::string, Plugin*>> out;
    for (const auto& [name, plugin] : random)
      if (role == "random") out.emplace_back(name, plugin.get());
    return out;
  }
  std::uint64_t seed() const noexcept override { return seed_value; }
  const std::string& case_name() const noexcept override { return case_; }
  ResultSink& results() noexcept override { return sink; }

  std::map<std::string, std::shared_ptr<Plugin>> single;
  std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> random;
  std::uint64_t seed_value = 20261214;
  Sink sink;

 private:
  ParameterSet parameters_;
  std::string case_ = "base";
};

/// The seed's bit excitation (Table 3.2): a = 2e4 N m, b = 5e3 N m, N = 3, r_b = 0.22 m.
inline std::shared_ptr<BitRockLaw> seed_bit_law(std::map<std::string, Value> extra = {}) {
  std::map<std::string, Value> p{
      {"mean_torque", 2.0e4}, {"harmonic_amplitude", 5.0e3}, {"cutters", std::int64_t{3}}, {"bit_radius", 0.22}};
  for (auto& [k, v] : extra) p[k] = v;
  return make_plugin<BitRockLaw>("harmonic_cutting", p);
}

/// The seed's friction: mu1 = 0.3, mu_cb = 0.21, e = 0.01 rad/s (Table 3.2), gamma_b = 1 s/rad (our default).
inline std::shared_ptr<FrictionLaw> seed_friction(double decay = 1.0) {
  return make_plugin<FrictionLaw>(
      "exponential",
      {{"static_coefficient", 0.3}, {"coulomb_coefficient", 0.21}, {"decay", decay}, {"stick_tolerance", 0.01}});
}

/// A context wired with the seed's chapter-3 components; `model` and `integrator` parameters override defaults.
inline std::unique_ptr<Context> seed_context(std::map<std::string, Value> model, const std::string& integrator,
                                             double S0, bool with_bit_law = true) {
  auto c = std::make_unique<Context>();
  c->single["model"] = make_plugin<ElementModel>("torsional_bar", model);
  c->single["integrator"] = make_plugin<Solver>(integrator);
  if (with_bit_law) {
    c->single["bit_rock"] = seed_bit_law();
    c->single["friction"] = seed_friction();
  }
  if (S0 >= 0.0)
    c->random.emplace_back("bit_torque",
                           make_plugin<RandomInput>("white_noise", {{"S0", S0}, {"unit", std::string("N m")}}));
  return c;
}

/// Runs torsional_monte_carlo with `parameters` in `context`; throws with the solver's message on failure.
inline void run_solver(Context& context, const std::map<std::string, Value>& parameters) {
  auto solver = make_plugin<Solver>("torsional_monte_carlo", parameters);
  const Status status = solver->run(context);
  if (!status) throw std::runtime_error(status.message());
}

}  // namespace drillsim::test::fem
