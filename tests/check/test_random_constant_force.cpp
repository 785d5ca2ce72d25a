// A random variable means the same thing in every solver: drawn once per sample, not once per step. Under a
// Gaussian force held constant, the linear oscillator m x'' + c x' + k x = F from rest has the exact response
//   x(t) = (F / k) h(t),  h(t) = 1 - exp(-zeta omega t) (cos(omega_d t) + zeta / sqrt(1 - zeta^2) sin(omega_d t)),
// omega_d = omega sqrt(1 - zeta^2), so var x(t) = sigma^2 h(t)^2 / k^2 for F ~ N(0, sigma^2), whatever dt is.
// Redrawing F at every step (the defect this guards against) makes it white noise of intensity sigma^2 dt / 2 pi:
// at dt = 0.002 s its variance was 4.1e-7 instead of the 5.1e-3 below, and it changed with dt.
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <map>
#include <string>
#include <vector>

#include "support/plugin_fixture.hpp"
#include "support/serial_study_context.hpp"

namespace {

class ConstantForceStudy final : public drillsim::test::SerialStudyContext {
 public:
  ConstantForceStudy(drillsim::ParameterSet parameters, std::map<std::string, drillsim::Plugin*> components)
      : parameters_(std::move(parameters)), components_(std::move(components)) {}
  const drillsim::ParameterSet& parameters() const noexcept override { return parameters_; }
  drillsim::Plugin* component(const std::string& role) const noexcept override {
    auto it = components_.find(role);
    return it == components_.end() ? nullptr : it->second;
  }
  std::vector<std::pair<std::string, drillsim::Plugin*>> components(const std::string&) const override { return {}; }
  std::uint64_t seed() const noexcept override { return 20261217; }
  const std::string& case_name() const noexcept override { return name_; }
  drillsim::ResultSink& results() noexcept override { return sink_; }

  class Sink final : public drillsim::ResultSink {
   public:
    void scalar(const std::string&, double) override {}
    void table(drillsim::Table t) override { tables.push_back(std::move(t)); }
    void array(drillsim::Array) override {}
    void plot(drillsim::Plot) override {}
    void samples(drillsim::SampleSet) override {}
    std::vector<drillsim::Table> tables;
  };
  Sink sink_;

 private:
  drillsim::ParameterSet parameters_;
  std::map<std::string, drillsim::Plugin*> components_;
  std::string name_ = "constant_force";
};

const std::vector<double>& column(const drillsim::Table& table, const std::string& name) {
  for (const auto& c : table.columns)
    if (c.name == name) return c.values;
  FAIL("no column " << name);
  static const std::vector<double> none;
  return none;
}

}  // namespace

TEST_CASE("linear_monte_carlo holds a random-variable force constant: exact variance at any dt", "[check][random]") {
  const double mass = 2.0, omega = 2.0 * M_PI, zeta = 0.05, sigma = 3.0;
  const double stiffness = mass * omega * omega;
  auto model = drillsim::test::make_plugin<drillsim::ElementModel>(
      "linear_oscillator", {{"mass", mass}, {"natural_frequency", omega}, {"damping_ratio", zeta}});
  auto force = drillsim::test::make_plugin<drillsim::RandomInput>(
      "gaussian", {{"mean", 0.0}, {"std", sigma}, {"unit", std::string("N")}});
  for (const double dt : {0.002, 0.0005}) {
    const std::int64_t samples = 6000;
    auto solver = drillsim::test::make_plugin<drillsim::Solver>(
        "linear_monte_carlo",
        {{"samples", samples}, {"dt", dt}, {"duration", 1.0}, {"output_points", std::int64_t{10}}});
    drillsim::ParameterSet p;  // the solver reads its own parameters from its constructor
    ConstantForceStudy study(p, {{"model", model.get()}, {"excitation", force.get()}});
    REQUIRE(solver->run(study).is_ok());
    REQUIRE(study.sink_.tables.size() == 1);
    const auto& table = study.sink_.tables.front();
    const auto& time = column(table, "time");
    const auto& variance = column(table, "variance_mc");
    const auto& exact_from_solver = column(table, "variance_exact");
    const double omega_d = omega * std::sqrt(1.0 - zeta * zeta);
    // Several instants across the first cycle and the decay (0.1 s .. 1 s).
    for (std::size_t j = 0; j < time.size(); ++j) {
      const double t = time[j];
      const double h = 1.0 - std::exp(-zeta * omega * t) *
                                 (std::cos(omega_d * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(omega_d * t));
      const double exact = sigma * sigma * h * h / (stiffness * stiffness);
      // The sample variance of n normals has standard error sqrt(2 / (n - 1)) var; 3 of them bound it (a failure
      // rate of 3e-3 per instant), far inside the 1000-fold error of a redrawn force. Newmark's period error
      // (omega dt)^2 / 12 <= 1.3e-4 moves h by less than that.
      const double se = std::sqrt(2.0 / static_cast<double>(samples - 1)) * exact;
      INFO("dt = " << dt << ", t = " << t << " s: Monte Carlo " << variance[j] << ", exact " << exact);
      CHECK(std::abs(variance[j] - exact) <= 3.0 * se + 1e-12);
      CHECK(exact_from_solver[j] == Approx(exact).epsilon(2e-3));  // the solver's own exact column agrees
    }
  }
}
