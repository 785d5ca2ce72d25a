// Shared by the [drag] tests: the seed's S-well and string, a geometry view for the drag model, a
// straightforward Monte Carlo driver over the random-input plugins, and a minimal StudyContext so the
// torque_drag solver runs without the host.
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

#include "engines/well/discretisation.hpp"
#include "engines/well/section_builder.hpp"
#include "plugins/drag/soft_string/soft_string_kernel.hpp"
#include "support/plugin_fixture.hpp"
#include "support/serial_study_context.hpp"

namespace drillsim::test::drag {

inline constexpr double unset = std::numeric_limits<double>::quiet_NaN();
inline constexpr double deg = well::degree;

/// Seed 6.5.1: 200 m drill collar (0.2286 / 0.0762 m) and drill pipe (0.127 / 0.095 m) to the surface.
inline std::vector<well::StringSectionSpec> seed_string_specs() {
  return {{"solver.string[0]", "drill_collar", 0.2286, 0.0762, unset, 200.0},
          {"solver.string[1]", "drill_pipe", 0.127, 0.095, unset, unset}};
}
inline well::Fluids seed_fluids() { return well::Fluids{7850.0, 1300.0, 9.80665}; }

/// A well with its string and elements, and the geometry view the drag model takes.
struct Case {
  std::unique_ptr<well::Trajectory> trajectory;
  std::unique_ptr<well::Drillstring> string;
  well::Elements elements;
  DragGeometry geometry;

  Case(std::vector<well::Station> stations, std::vector<well::StringSectionSpec> string_specs, double element_length,
       bool split_straight, well::Fluids fluids = seed_fluids(), double bit_depth = unset) {
    trajectory = std::make_unique<well::Trajectory>(std::move(stations), "test");
    string = std::make_unique<well::Drillstring>(string_specs, fluids, trajectory->total_depth(), bit_depth);
    elements = well::discretise(*trajectory, *string, element_length, split_straight);
    geometry.element_count = elements.count;
    geometry.length = elements.length.data();
    geometry.inclination_lower = elements.inclination_lower.data();
    geometry.inclination_upper = elements.inclination_upper.data();
    geometry.azimuth_lower = elements.azimuth_lower.data();
    geometry.azimuth_upper = elements.azimuth_upper.data();
    geometry.buoyed_unit_weight = elements.buoyed_unit_weight.data();
    geometry.outer_diameter = elements.outer_diameter.data();
  }
  Case(Case&&) = default;
};

inline std::vector<well::Station> s_well_stations(double hold_length = 300.0, double hold_inclination = 45.0) {
  return well::build_sections(well::s_well_sections(300.0, 3.0, hold_inclination, hold_length, 3.0, 200.0, 0.0));
}

inline Case seed_s_well(double element_length = 30.0, bool split_straight = false) {
  return Case(s_well_stations(), seed_string_specs(), element_length, split_straight);
}

struct Profile {
  std::vector<double> force, torque, normal;
  [[nodiscard]] double surface() const { return force.back(); }
  [[nodiscard]] double surface_torque() const { return torque.back(); }
};

/// One deterministic profile with constant friction (and optional per-element contact).
inline Profile profile(const DragModel& model, const Case& c, DragLoadCase load, double friction,
                       const std::vector<double>* contact = nullptr) {
  const std::size_t n = c.elements.count;
  std::vector<double> mu(n, friction);
  Profile p;
  p.force.assign(n + 1, 0.0);
  p.torque.assign(n + 1, 0.0);
  p.normal.assign(n, 0.0);
  DragRequest r;
  r.geometry = &c.geometry;
  r.load = load;
  r.sample_count = 1;
  r.friction = mu.data();
  r.contact = contact ? contact->data() : nullptr;
  r.tension = p.force.data();
  r.torque = p.torque.data();
  r.normal_force_per_length = p.normal.data();
  const Status s = model.evaluate(r);
  if (!s) throw std::runtime_error(s.message());
  return p;
}

inline DragLoadCase load_of(DragOperation op) {
  DragLoadCase l;
  l.operation = op;
  return l;
}

/// The values a random input gives per element for `samples` samples (sample-major), stepping a process
/// along MD with dt = element length.
/// Strategy-1 friction N(mean, sigma) per element as the ch6 configs give it: the gaussian plugin with
/// generator = "block" (the vectorised block generator, one call per element over a block of samples).
inline std::shared_ptr<RandomInput> block_gaussian(double mean, double sigma) {
  return make_plugin<RandomInput>("gaussian", {{"mean", mean}, {"std", sigma}, {"generator", std::string("block")}});
}

inline std::vector<double> per_element_draws(const RandomInput& input, std::uint64_t stream, std::size_t samples,
                                             const well::Elements& el, std::uint64_t seed = 20261214) {
  const std::size_t n = el.count;
  std::vector<double> out(samples * n), values(samples), state(samples * input.state_size(), 0.0);
  RandomRequest r;
  r.seed = seed;
  r.stream = stream;
  r.sample_count = samples;
  r.values = values.data();
  r.state = state.empty() ? nullptr : state.data();
  for (std::size_t e = 0; e < n; ++e) {
    r.step = e;
    r.dt = el.length[e];
    const Status s = input.draw(r);
    if (!s) throw std::runtime_error(s.message());
    for (std::size_t i = 0; i < samples; ++i) out[i * n + e] = values[i];
  }
  return out;
}

/// Surface hook load of every sample for per-element friction (and contact) arrays.
inline std::vector<double> surface_hook_loads(const DragModel& model, const Case& c, std::size_t samples,
                                              const std::vector<double>& friction,
                                              const std::vector<double>* contact = nullptr,
                                              DragOperation op = DragOperation::hoisting) {
  const std::size_t n = c.elements.count;
  std::vector<double> tension(samples * (n + 1)), out(samples);
  DragRequest r;
  r.geometry = &c.geometry;
  r.load = load_of(op);
  r.sample_count = samples;
  r.friction = friction.data();
  r.contact = contact ? contact->data() : nullptr;
  r.tension = tension.data();
  const Status s = model.evaluate(r);
  if (!s) throw std::runtime_error(s.message());
  for (std::size_t i = 0; i < samples; ++i) out[i] = tension[i * (n + 1) + n];
  return out;
}

// --- a StudyContext without the host --------------------------------------------------------------------

class CapturingSink final : public ResultSink {
 public:
  void scalar(const std::string& name, double value) override { scalars[name] = value; }
  void table(Table t) override { tables.push_back(std::move(t)); }
  void array(Array a) override { arrays.push_back(std::move(a)); }
  void plot(Plot p) override { plots.push_back(std::move(p)); }
  void samples(SampleSet s) override { sets.push_back(std::move(s)); }

  std::map<std::string, double> scalars;
  std::vector<Table> tables;
  std::vector<Array> arrays;
  std::vector<Plot> plots;
  std::vector<SampleSet> sets;

  [[nodiscard]] const SampleSet* set(const std::string& name) const {
    for (const auto& s : sets)
      if (s.name == name) return &s;
    return nullptr;
  }
  [[nodiscard]] const Table* table_named(const std::string& name) const {
    for (const auto& t : tables)
      if (t.name == name) return &t;
    return nullptr;
  }
};

/// Serial map_samples in blocks of 256, components by table name ("model", "random.friction").
class FakeStudyContext final : public SerialStudyContext {
 public:
  FakeStudyContext(const ParameterSet& parameters, std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> parts,
                   std::uint64_t seed = 20261214)
      : parameters_(parameters), parts_(std::move(parts)), seed_(seed) {
    block = 256;
  }

  const ParameterSet& parameters() const noexcept override { return parameters_; }
  Plugin* component(const std::string& role) const noexcept override {
    for (const auto& [name, plugin] : parts_)
      if (name == role) return plugin.get();
    return nullptr;
  }
  std::vector<std::pair<std::string, Plugin*>> components(const std::string& role) const override {
    std::vector<std::pair<std::string, Plugin*>> out;
    for (const auto& [name, plugin] : parts_)
      if (name.rfind(role + ".", 0) == 0) out.emplace_back(name.substr(role.size() + 1), plugin.get());
    return out;
  }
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

/// Sub-table of the seed's string for the solver's [[solver.string]].
inline std::vector<ParameterSet> seed_string_tables() {
  ParameterSet collar, pipe;
  collar.set("component", std::string("drill_collar"));
  collar.set("outer_diameter", 0.2286);
  collar.set("inner_diameter", 0.0762);
  collar.set("length", 200.0);
  pipe.set("component", std::string("drill_pipe"));
  pipe.set("outer_diameter", 0.127);
  pipe.set("inner_diameter", 0.095);
  return {collar, pipe};
}

/// The solver's parameters for the seed's study (s_well), with `changes` applied on top.
inline std::map<std::string, Value> seed_solver_parameters(std::map<std::string, Value> changes = {}) {
  std::map<std::string, Value> p{{"trajectory", std::string("s_well")},
                                 {"friction", 0.22},
                                 {"mud_density", 1300.0},
                                 {"string", seed_string_tables()}};
  for (auto& [k, v] : changes) p[k] = v;
  return p;
}

}  // namespace drillsim::test::drag
