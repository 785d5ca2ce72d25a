// Parameters outside their rules are refused before any value is drawn: range rules are declared in the
// schema (so the host's validator rejects the config) and also enforced by the constructor (so a direct
// make_plugin throws); cross-parameter rules throw from the constructor naming both keys.
#include <catch2/catch.hpp>
#include <limits>

#include "random/random_test_support.hpp"

namespace rt = drillsim::test::random;

namespace {

struct Bad {
  std::string plugin;
  std::map<std::string, drillsim::Value> parameters;  // valid except `key`
  std::string key;
  double value;
};

/// make_plugin must throw, and its message must name every key in `keys`.
void check_refused(const std::string& plugin, const std::map<std::string, drillsim::Value>& parameters,
                   const std::vector<std::string>& keys) {
  std::string message;
  try {
    rt::make(plugin, parameters);
  } catch (const std::exception& error) {
    message = error.what();
  }
  INFO(plugin << ": message \"" << message << "\"");
  REQUIRE_FALSE(message.empty());
  for (const std::string& key : keys) CHECK(message.find("'" + key + "'") != std::string::npos);
}

}  // namespace

TEST_CASE("random inputs: range rules live in the schema and the constructor", "[random]") {
  const std::vector<Bad> cases = {
      {"gaussian", {{"mean", 0.3}, {"std", 0.05}}, "std", -0.01},
      {"lognormal", {{"mean", 0.3}, {"std", 0.05}}, "std", -1.0},
      {"lognormal", {{"mean", 0.3}, {"std", 0.05}}, "mean", 0.0},
      {"bernoulli", {{"p", 0.5}}, "p", -0.1},
      {"bernoulli", {{"p", 0.5}}, "p", 1.5},
      {"white_noise", {{"S0", 1.0}}, "S0", -1.0},
      {"kanai_tajimi", {{"S0", 1.0}, {"omega_g", 15.6}, {"zeta_g", 0.6}}, "S0", -1.0},
      {"kanai_tajimi", {{"S0", 1.0}, {"omega_g", 15.6}, {"zeta_g", 0.6}}, "omega_g", 0.0},
      {"kanai_tajimi", {{"S0", 1.0}, {"omega_g", 15.6}, {"zeta_g", 0.6}}, "zeta_g", 0.0},
      {"ornstein_uhlenbeck", {{"std", 0.05}, {"correlation_time", 1.0}}, "correlation_time", 0.0},
      {"ornstein_uhlenbeck", {{"std", 0.05}, {"correlation_time", 1.0}}, "correlation_time", -2.0},
      {"ornstein_uhlenbeck", {{"std", 0.05}, {"correlation_time", 1.0}}, "std", -0.05},
  };
  for (const Bad& bad : cases) {
    INFO(bad.plugin << ": " << bad.key << " = " << bad.value);
    const drillsim::Schema schema = rt::schema_of(bad.plugin);
    // The declaration allows the valid value and refuses the bad one, naming the key.
    CHECK(rt::schema_violation(schema, bad.key, std::get<double>(bad.parameters.at(bad.key))).empty());
    const std::string violation = rt::schema_violation(schema, bad.key, bad.value);
    CHECK(violation.find("'" + bad.key + "'") != std::string::npos);
    auto parameters = bad.parameters;
    parameters[bad.key] = bad.value;
    check_refused(bad.plugin, parameters, {bad.key});
  }
  // The boundary values themselves are allowed where the rule is inclusive.
  CHECK_NOTHROW(rt::make("bernoulli", {{"p", 0.0}}));
  CHECK_NOTHROW(rt::make("bernoulli", {{"p", 1.0}}));
  CHECK_NOTHROW(rt::make("white_noise", {{"S0", 0.0}}));
  CHECK_NOTHROW(rt::make("gaussian", {{"mean", 1.0}, {"std", 0.0}}));
}

TEST_CASE("random inputs: non-finite values are refused", "[random]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  check_refused("gaussian", {{"mean", nan}, {"std", 0.05}}, {"mean"});
  check_refused("uniform", {{"lower", 0.0}, {"upper", std::numeric_limits<double>::infinity()}}, {"upper"});
}

TEST_CASE("random inputs: cross-parameter rules name both keys", "[random]") {
  check_refused("uniform", {{"lower", 0.5}, {"upper", 0.2}}, {"upper", "lower"});
  check_refused("uniform", {{"lower", 0.5}, {"upper", 0.5}}, {"upper", "lower"});
  check_refused("gaussian", {{"mean", 0.3}, {"std", 0.05}, {"lower", 0.4}, {"upper", 0.25}}, {"upper", "lower"});
  check_refused("gaussian", {{"mean", 0.3}, {"std", 0.05}, {"lower", 0.4}, {"upper", 0.4}}, {"upper", "lower"});
  // std = 0 with the mean outside the interval: no mass at all.
  check_refused("gaussian", {{"mean", 0.3}, {"std", 0.0}, {"lower", 0.4}}, {"mean", "lower", "upper", "std"});
  // An interval 60 standard deviations out holds no representable probability.
  check_refused("gaussian", {{"mean", 0.0}, {"std", 1.0}, {"lower", 60.0}}, {"lower", "upper", "mean", "std"});
}

TEST_CASE("random inputs: draw refuses unusable requests with a Status", "[random]") {
  std::vector<double> values(4), state(8);
  for (const std::string name : {"white_noise", "ornstein_uhlenbeck", "kanai_tajimi"}) {
    std::map<std::string, drillsim::Value> parameters;
    if (name == "white_noise") parameters = {{"S0", 1.0}};
    if (name == "ornstein_uhlenbeck") parameters = {{"std", 1.0}, {"correlation_time", 1.0}};
    if (name == "kanai_tajimi") parameters = {{"S0", 1.0}, {"omega_g", 10.0}, {"zeta_g", 0.5}};
    auto process = rt::make(name, parameters);
    INFO(name);
    for (double dt : {0.0, -0.01, std::numeric_limits<double>::quiet_NaN()}) {
      const drillsim::Status status = process->draw({1, 2, 0, 4, 1, dt, state.data(), values.data()});
      CHECK(status.code() == drillsim::StatusCode::invalid_parameter);
      CHECK(status.message().find("dt") != std::string::npos);
    }
    CHECK_FALSE(process->draw({1, 2, 0, 4, 0, 0.01, state.data(), nullptr}));
    if (process->state_size() > 0) CHECK_FALSE(process->draw({1, 2, 0, 4, 0, 0.01, nullptr, values.data()}));
  }
}
