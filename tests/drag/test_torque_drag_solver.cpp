// The torque_drag solver run through a StudyContext without the host: wiring of the random strategies,
// what it publishes, and its errors (issue 3, items 5-7 and bad input).
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/statistics.hpp>

#include "drag/drag_test_support.hpp"
#include "engines/well/buckling.hpp"
#include "engines/well/torque_drag_setup.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::drag;
using Catch::Matchers::Contains;
using drillsim::test::make_plugin;

/// The full parameter set the host would hand the solver: the schema's defaults with `given` on top.
ParameterSet full_parameters(const std::map<std::string, Value>& given) {
  ParameterSet p;
  for (const ParamSpec& spec : torque_drag::torque_drag_schema()) {
    auto it = given.find(spec.name);
    if (it != given.end())
      p.set(spec.name, it->second);
    else if (!spec.required)
      p.set(spec.name, spec.default_value);
  }
  return p;
}

struct Run {
  std::shared_ptr<Solver> solver;
  std::unique_ptr<FakeStudyContext> context;
  Status status;
};

Run run(const std::map<std::string, Value>& given,
        std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> random = {}, std::uint64_t block = 256) {
  Run r;
  r.solver = make_plugin<Solver>("torque_drag", given);
  random.emplace_back("model", make_plugin<DragModel>("soft_string"));
  r.context = std::make_unique<FakeStudyContext>(full_parameters(given), std::move(random));
  r.context->block = block;
  r.status = r.solver->run(*r.context);
  return r;
}

std::shared_ptr<Plugin> gaussian(double mean, double sigma) { return block_gaussian(mean, sigma); }
std::shared_ptr<Plugin> unit_uniform() { return make_plugin<RandomInput>("uniform", {{"lower", 0.0}, {"upper", 1.0}}); }

TEST_CASE("deterministic case: the summary quantities of ch6_hoisting_drag", "[drag]") {
  const Run r = run(seed_solver_parameters());
  REQUIRE(r.status.is_ok());
  const auto& s = r.context->sink.scalars;
  const auto model = make_plugin<DragModel>("soft_string");
  const Case c = seed_s_well();
  CHECK(s.at("hookload_surface_N") == profile(*model, c, load_of(DragOperation::hoisting), 0.22).surface());
  CHECK(s.at("slackoff_surface_N") == profile(*model, c, load_of(DragOperation::lowering), 0.22).surface());
  CHECK(s.at("torque_rotating_surface_Nm") ==
        profile(*model, c, load_of(DragOperation::rotating_off_bottom), 0.22).surface_torque());
  CHECK(s.at("static_hookload_surface_N") == Approx(s.at("hookload_rotating_surface_N")).epsilon(1e-15));
  CHECK(s.at("elements_1") == 33);
  CHECK(s.count("buckling.lowering.sinusoidal_length_m") == 1);
  CHECK(r.context->sink.sets.empty());  // nothing random
  const Table* hoisting = r.context->sink.table_named("hoisting_profile");
  REQUIRE(hoisting != nullptr);
  CHECK(hoisting->columns[0].name == "measured_depth");
  CHECK(hoisting->columns[0].values.front() == 0.0);  // surface first
  CHECK(hoisting->columns[0].values.back() == 1700.0);
  CHECK(hoisting->columns[2].values.front() == s.at("hookload_surface_N"));
  CHECK(r.context->sink.table_named("elements") != nullptr);
  CHECK(r.context->sink.table_named("trajectory") != nullptr);
}

TEST_CASE("strategy 1 through the solver equals the direct computation sample by sample", "[drag]") {
  const Run r =
      run(seed_solver_parameters({{"strategy", std::string("random_friction")},
                                  {"samples", std::int64_t{3000}},
                                  {"operations", std::vector<std::string>{"hoisting", "rotating_off_bottom"}}}),
          {{"random.friction", gaussian(0.22, 0.02)}});
  REQUIRE(r.status.is_ok());
  const SampleSet* hook = r.context->sink.set("hookload_surface_N");
  REQUIRE(hook != nullptr);
  REQUIRE(hook->values.size() == 3000);
  REQUIRE(r.context->sink.set("torque_rotating_surface_Nm") != nullptr);
  const Case c = seed_s_well();
  const auto direct = surface_hook_loads(
      *make_plugin<DragModel>("soft_string"), c, 3000,
      per_element_draws(*block_gaussian(0.22, 0.02), stream_id("random.friction"), 3000, c.elements));
  for (std::size_t i = 0; i < 3000; ++i) CHECK(hook->values[i] == direct[i]);
  // Seed Fig 6.6: the drawn friction has the planned mean and std (33 x 3000 values).
  const auto& s = r.context->sink.scalars;
  const double draws = 33.0 * 3000.0;
  CHECK(std::fabs(s.at("drawn_friction.mean_1") - 0.22) < 4.0 * 0.02 / std::sqrt(draws));
  CHECK(std::fabs(s.at("drawn_friction.std_1") - 0.02) < 4.0 * 0.02 / std::sqrt(2.0 * draws));
  CHECK(s.count("reference.hookload_surface_N") == 1);
  // The profile table carries the envelope, and the plot draws it as a band.
  const Table* t = r.context->sink.table_named("hoisting_profile");
  REQUIRE(t != nullptr);
  std::vector<std::string> names;
  for (const auto& col : t->columns) names.push_back(col.name);
  for (const char* want : {"axial_force_mean", "axial_force_min", "axial_force_max", "axial_force_p05",
                           "axial_force_p50", "axial_force_p95"})
    CHECK(std::find(names.begin(), names.end(), want) != names.end());
  bool band = false;
  for (const auto& plot : r.context->sink.plots)
    if (plot.name == "hoisting_axial_force")
      for (const auto& series : plot.series) band = band || series.style == SeriesStyle::band;
  CHECK(band);
}

TEST_CASE("strategy 1 with the block generator: the same bits for any sample block the host hands out", "[drag]") {
  // The host splits the samples into blocks of its choosing (threads, ranks, adaptive batches); the block
  // generator pairs samples 2g and 2g + 1, so odd block sizes start blocks on either half of a pair.
  const auto params =
      seed_solver_parameters({{"strategy", std::string("random_friction_and_contact")},
                              {"samples", std::int64_t{1000}},
                              {"contact_probability_curved", 0.5},
                              {"operations", std::vector<std::string>{"hoisting", "rotating_off_bottom"}}});
  std::vector<std::vector<double>> hook, torque;
  for (std::uint64_t block : {256u, 1u, 7u, 1000u}) {
    const Run r = run(params, {{"random.friction", gaussian(0.22, 0.02)}, {"random.contact", unit_uniform()}}, block);
    REQUIRE(r.status.is_ok());
    hook.push_back(r.context->sink.set("hookload_surface_N")->values);
    torque.push_back(r.context->sink.set("torque_rotating_surface_Nm")->values);
  }
  for (std::size_t k = 1; k < hook.size(); ++k) {
    CHECK(hook[k] == hook[0]);
    CHECK(torque[k] == torque[0]);
  }
  // Not a constant: the draws reach the hook load (sample spread of order sigma dF/dmu, some kN).
  const stats::Moments m = stats::moments(hook[0].data(), hook[0].size());
  CHECK(m.std > 1e3);
}

TEST_CASE("strategy 2 through the solver: contact fraction per section kind", "[drag]") {
  const std::size_t n = 4000;
  const Run r = run(seed_solver_parameters({{"strategy", std::string("random_contact")},
                                            {"samples", std::int64_t{4000}},
                                            {"operations", std::vector<std::string>{"hoisting"}},
                                            {"contact_probability_curved", 0.3}}),
                    {{"random.contact", unit_uniform()}});
  REQUIRE(r.status.is_ok());
  const auto& s = r.context->sink.scalars;
  const double draws = 30.0 * static_cast<double>(n);  // 30 curved elements
  CHECK(std::fabs(s.at("drawn_contact_fraction.curved_1") - 0.3) < 4.0 * std::sqrt(0.3 * 0.7 / draws));
  CHECK(s.at("drawn_contact_fraction.hold_1") == 1.0);
  CHECK(s.at("drawn_contact_fraction.vertical_1") == 0.0);
  const SampleSet* hook = r.context->sink.set("hookload_surface_N");
  REQUIRE(hook != nullptr);
  const stats::Moments m = stats::moments(hook->values.data(), n);
  CHECK(m.maximum < s.at("reference.hookload_surface_N"));
  CHECK(m.minimum > s.at("static_hookload_surface_N"));
}

TEST_CASE("both strategies and a correlated field run; the field of length ~0 is strategy 1", "[drag]") {
  const auto params = seed_solver_parameters({{"strategy", std::string("random_friction")},
                                              {"samples", std::int64_t{1000}},
                                              {"split_straight_sections", true},
                                              {"operations", std::vector<std::string>{"hoisting"}}});
  // The OU field draws its innovations with the scalar generator: its twin is the gaussian law with the same one.
  const Run iid =
      run(params, {{"random.friction", make_plugin<RandomInput>("gaussian", {{"mean", 0.22}, {"std", 0.02}})}});
  const Run field = run(
      params,
      {{"random.friction",
        make_plugin<RandomInput>("ornstein_uhlenbeck", {{"mean", 0.22}, {"std", 0.02}, {"correlation_time", 1e-3}})}});
  REQUIRE(iid.status.is_ok());
  REQUIRE(field.status.is_ok());
  const auto& a = iid.context->sink.set("hookload_surface_N")->values;
  const auto& b = field.context->sink.set("hookload_surface_N")->values;
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(b[i] == Approx(a[i]).epsilon(1e-12));
  auto both_params = params;
  both_params["strategy"] = std::string("random_friction_and_contact");
  both_params["contact_probability_curved"] = 0.5;
  const Run both = run(both_params, {{"random.friction", gaussian(0.22, 0.02)}, {"random.contact", unit_uniform()}});
  REQUIRE(both.status.is_ok());
  CHECK(both.context->sink.scalars.count("drawn_friction.mean_1") == 1);
  CHECK(both.context->sink.scalars.count("drawn_contact_fraction.curved_1") == 1);
}

TEST_CASE("compressive operations are checked for buckling", "[drag]") {
  const Run r = run(seed_solver_parameters({{"operations", std::vector<std::string>{"rotating_on_bottom"}},
                                            {"weight_on_bit", 250e3},
                                            {"torque_on_bit", 5e3}}));
  REQUIRE(r.status.is_ok());
  const auto& s = r.context->sink.scalars;
  // The vertical 200 m collar weighs about 469 kN in mud, so 250 kN on the bit puts its lower part in
  // compression, 250 kN - w z at z above the bit; it exceeds Lubinski's 2.55 (EI w^2)^(1/3) over
  // z < (250 kN - F_sin) / w and stays below the helical 5.55 (EI w^2)^(1/3) everywhere.
  CHECK(s.at("buckling.rotating_on_bottom.max_compression_N") == Approx(250e3).epsilon(1e-12));
  const Case c = seed_s_well();
  const auto& collar = c.string->sections()[0];
  buckling::BucklingElement e;
  e.buoyed_unit_weight = collar.buoyed_unit_weight;
  e.bending_stiffness = 207e9 * collar.second_moment_of_area();
  e.radial_clearance = 0.5 * (0.31115 - collar.outer_diameter);
  const buckling::CriticalLoads critical = buckling::critical_loads(e);
  REQUIRE(critical.sinusoidal < 250e3);
  REQUIRE(critical.helical > 250e3);
  CHECK(s.at("buckling.rotating_on_bottom.sinusoidal_length_m") ==
        Approx((250e3 - critical.sinusoidal) / collar.buoyed_unit_weight).epsilon(1e-12));
  CHECK(s.at("buckling.rotating_on_bottom.helical_length_m") == 0.0);
  CHECK(s.at("hookload_drilling_surface_N") == Approx(s.at("static_hookload_surface_N") - 250e3).epsilon(1e-12));
  CHECK(s.at("torque_drilling_surface_Nm") > 5e3);
  REQUIRE(r.context->sink.table_named("buckling_rotating_on_bottom") != nullptr);
  REQUIRE(r.context->sink.table_named("buckling_rotating_on_bottom_ranges") != nullptr);
}

TEST_CASE("solver errors name the table or key", "[drag]") {
  {
    const Run r = run(seed_solver_parameters({{"strategy", std::string("random_friction")}}));
    CHECK_FALSE(r.status.is_ok());
    CHECK_THAT(r.status.message(), Contains("needs a [random.friction] table"));
  }
  {
    const Run r = run(seed_solver_parameters({{"strategy", std::string("random_contact")}}),
                      {{"random.contact", make_plugin<RandomInput>("bernoulli", {{"p", 0.5}})}});
    CHECK_FALSE(r.status.is_ok());
    CHECK_THAT(r.status.message(), Contains("[random.contact]: must be uniform on (0, 1)"));
  }
  {
    const Run r = run(seed_solver_parameters(), {{"random.frixion", gaussian(0.2, 0.01)}});
    CHECK_FALSE(r.status.is_ok());
    CHECK_THAT(r.status.message(), Contains("[random.frixion]"));
  }
  {
    const Run r = run(seed_solver_parameters(), {{"random.friction", gaussian(0.2, 0.01)}});
    CHECK(r.status.is_ok());
    REQUIRE(r.context->warnings.size() == 1);
    CHECK_THAT(r.context->warnings[0], Contains("[random.friction] is given but solver.strategy"));
  }
}

TEST_CASE("bad solver parameters are rejected at construction, naming the key", "[drag]") {
  auto fails = [](std::map<std::string, Value> changes, const std::string& expect) {
    INFO(expect);
    CHECK_THROWS_WITH(make_plugin<Solver>("torque_drag", seed_solver_parameters(changes)), Contains(expect));
  };
  fails({{"contact_probability_curved", 1.5}}, "solver.contact_probability_curved = 1.5: the rule is 0 <= p <= 1");
  fails({{"contact_probability_hold", -0.1}}, "solver.contact_probability_hold = -0.1");
  fails({{"friction", -0.2}}, "solver.friction = -0.2");
  fails({{"operations", std::vector<std::string>{"hoisting", "tripping"}}}, "solver.operations: 'tripping'");
  fails({{"element_length", 0.0}}, "element_length = 0: the rule is 0 < element_length");
  fails({{"bit_depth", 1800.0}}, "bit_depth = 1800: the string is longer than the well");
  fails({{"hole_diameter", 0.2}}, "solver.hole_diameter = 0.2");
  fails({{"trajectory", std::string("sections")}}, "solver.well: required");
  fails({{"trajectory", std::string("survey")}}, "solver.survey: required");
  fails({{"trajectory", std::string("survey")}, {"survey", std::string("/no/such/survey.csv")}},
        "/no/such/survey.csv: cannot open");
  fails({{"s_well_hold_length", -10.0}}, "s_well (C, hold).length = -10");
  std::vector<ParameterSet> bad_string = seed_string_tables();
  bad_string[0].set("inner_diameter", 0.3);
  fails({{"string", bad_string}}, "solver.string[0].inner_diameter = 0.3");
  bad_string = seed_string_tables();
  bad_string[1].set("outer_diameter", -0.127);
  fails({{"string", bad_string}}, "solver.string[1].outer_diameter = -0.127");
  // sigma < 0 is the random input's own rule.
  CHECK_THROWS_WITH(make_plugin<RandomInput>("gaussian", {{"mean", 0.22}, {"std", -0.02}}), Contains("'std' = -0.02"));
}

}  // namespace
