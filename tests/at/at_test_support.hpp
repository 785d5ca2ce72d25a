// Shared by the [at] tests (seed chapter 5): the seed's components as plugins, a StudyContext without the host,
// and the seed's numbers computed by hand from section 5.6.1 so the tests check the code against them.
#pragma once

#include <cmath>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engines/axial_torsional/study.hpp"
#include "support/plugin_fixture.hpp"
#include "support/serial_study_context.hpp"

namespace drillsim::test::at {

inline constexpr double pi = 3.141592653589793238462643383279502884;

// --- seed 5.6.1, by hand ------------------------------------------------------------------------------------------
inline constexpr double rho = 7850.0, rho1 = 1310.0, g = 9.81;
inline double ring_area(double outer, double inner) { return pi / 4.0 * (outer * outer - inner * inner); }
/// Eq 5.6: W_d = rho g (A_p l_p + A_c l_c) (1 - rho_1 / rho).
inline double seed_buoyant_weight() {
  return rho * g * (ring_area(0.127, 0.095) * 1000.0 + ring_area(0.2286, 0.0762) * 200.0) * (1.0 - rho1 / rho);
}
/// Sum over the nodes of eq 5.4's viscous term -C_f rho_1 l_e D_o U_o^2 / 4 (two nodes per element).
inline double seed_fluid_force() { return -0.5 * 0.0125 * rho1 * 1.5 * 1.5 * (1000.0 * 0.127 + 200.0 * 0.2286); }
// Drag bit: d* = R_b sigma l / k_c (eq 5.9), k1 = k_c n, k3 = zeta eps R_b n, k4 = eps R_b^2 n / 2.
inline constexpr double critical_depth = 0.22 * 45e6 * 0.005 / 37.5e6;
inline constexpr double k1 = 37.5e6 * 3, k3 = 0.8 * 45e6 * 0.22 * 3, k4 = 45e6 * 0.22 * 0.22 * 3 / 2;
inline constexpr double saturated_wear_flat_force = 0.22 * 45e6 * 3 * 0.005;
/// Depth of cut carrying `wob` (eqs 5.9, 5.12 inverted by hand).
inline double hand_depth_of_cut(double wob) {
  const double below = wob / (k1 + k3);
  return below < critical_depth ? below : (wob - saturated_wear_flat_force) / k3;
}

// --- components ----------------------------------------------------------------------------------------------------
inline std::map<std::string, Value> model_parameters(double hook_load_factor, std::map<std::string, Value> more = {}) {
  std::map<std::string, Value> p{{"hook_load_factor", hook_load_factor}};
  for (auto& [k, v] : more) p[k] = v;
  return p;
}
inline std::shared_ptr<Plugin> seed_friction() {
  return make_plugin<FrictionLaw>("exponential",
                                  {{"static_coefficient", 0.30}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}});
}
inline std::shared_ptr<Plugin> white_noise(double S0) {
  return make_plugin<RandomInput>("white_noise", {{"S0", S0}, {"unit", std::string("N")}});
}

/// The full parameter set the host would hand a solver: its schema's defaults with `given` on top.
inline ParameterSet solver_parameters(const Schema& schema, const std::map<std::string, Value>& given) {
  ParameterSet p;
  for (const ParamSpec& spec : schema) {
    auto it = given.find(spec.name);
    if (it != given.end())
      p.set(spec.name, it->second);
    else if (!spec.required)
      p.set(spec.name, spec.default_value);
  }
  return p;
}

class CapturingSink final : public ResultSink {
 public:
  void scalar(const std::string& name, double value) override { scalars[name] = value; }
  void table(Table t) override { tables.push_back(std::move(t)); }
  void array(Array a) override { arrays.push_back(std::move(a)); }
  void plot(Plot p) override { plots.push_back(std::move(p)); }
  void samples(SampleSet s) override { sets.push_back(std::move(s)); }
  [[nodiscard]] const Table* table_named(const std::string& name) const {
    for (const auto& t : tables)
      if (t.name == name) return &t;
    return nullptr;
  }
  [[nodiscard]] const std::vector<double>* column(const std::string& table, const std::string& name) const {
    const Table* t = table_named(table);
    if (t == nullptr) return nullptr;
    for (const auto& c : t->columns)
      if (c.name == name) return &c.values;
    return nullptr;
  }
  std::map<std::string, double> scalars;
  std::vector<Table> tables;
  std::vector<Array> arrays;
  std::vector<Plot> plots;
  std::vector<SampleSet> sets;
};

/// Serial map_samples in blocks of `block`, components by table name.
class FakeStudyContext final : public SerialStudyContext {
 public:
  FakeStudyContext(ParameterSet parameters, std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> parts,
                   std::uint64_t seed = 20170406, std::uint64_t sample_block = 64)
      : parameters_(std::move(parameters)), parts_(std::move(parts)), seed_(seed) {
    block = sample_block;
  }

  const ParameterSet& parameters() const noexcept override { return parameters_; }
  Plugin* component(const std::string& role) const noexcept override {
    for (const auto& [name, plugin] : parts_)
      if (name == role) return plugin.get();
    return nullptr;
  }
  std::vector<std::pair<std::string, Plugin*>> components(const std::string&) const override { return {}; }
  std::uint64_t seed() const noexcept override { return seed_; }
  const std::string& case_name() const noexcept override { return case_name_; }
  ResultSink& results() noexcept override { return sink; }

  CapturingSink sink;

 private:
  ParameterSet parameters_;
  std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> parts_;
  std::uint64_t seed_;
  std::string case_name_ = "test";
};

/// A study of the seed's string, drag bit and friction, built like a solver builds it.
struct SeedStudy {
  std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> parts;
  std::unique_ptr<FakeStudyContext> context;
  drillsim::at::Study study;
  Status status;
};

inline SeedStudy make_seed_study(const std::map<std::string, Value>& model, double S0,
                                 const std::map<std::string, Value>& solver = {},
                                 const std::map<std::string, Value>& bit = {}) {
  SeedStudy s;
  s.parts = {{"model", make_plugin<ElementModel>("axial_torsional_bar", model)},
             {"bit_rock", make_plugin<BitRockLaw>("drag_bit", bit)},
             {"friction", seed_friction()},
             {"excitation", white_noise(S0)}};
  s.context = std::make_unique<FakeStudyContext>(solver_parameters(drillsim::at::common_schema(), solver), s.parts);
  s.status = drillsim::at::make_study(*s.context, s.study);
  return s;
}

}  // namespace drillsim::test::at
