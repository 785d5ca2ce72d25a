// Each value is a pure function of (seed, stream, sample, step): the same keys give bit-identical values
// whatever the block layout, and other streams, seeds or steps give other values.
#include <catch2/catch.hpp>

#include "random/random_test_support.hpp"

namespace rt = drillsim::test::random;

namespace {

struct Named {
  std::string name;
  std::map<std::string, drillsim::Value> parameters;
};

std::vector<Named> every_input() {
  return {
      {"white_noise", {{"S0", 15.0}}},
      {"gaussian", {{"mean", 0.3}, {"std", 0.05}}},
      {"gaussian", {{"mean", 0.3}, {"std", 0.05}, {"lower", 0.25}, {"upper", 0.4}}},
      {"bernoulli", {{"p", 0.4}}},
      {"uniform", {{"lower", 0.2}, {"upper", 0.5}}},
      {"lognormal", {{"mean", 0.3}, {"std", 0.1}}},
      {"ornstein_uhlenbeck", {{"std", 0.05}, {"correlation_time", 2.0}}},
      {"kanai_tajimi", {{"S0", 1.0}, {"omega_g", 15.6}, {"zeta_g", 0.6}}},
  };
}

/// Fraction of positions where two equally long draws agree exactly.
double agreement(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  std::size_t same = 0, total = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t i = 0; i < a[k].size(); ++i, ++total) same += a[k][i] == b[k][i];
  return static_cast<double>(same) / static_cast<double>(total);
}

}  // namespace

TEST_CASE("random inputs: bit-identical values for any block layout", "[random]") {
  for (const Named& input : every_input()) {
    auto plugin = rt::make(input.name, input.parameters);
    INFO(input.name);
    const auto whole = rt::draw_paths(*plugin, 99, 5, 1000, 6, {0.01}, 1000);
    for (std::size_t block : {7, 100}) {
      const auto blocked = rt::draw_paths(*plugin, 99, 5, 1000, 6, {0.01}, block);
      INFO("blocks of " << block);
      CHECK(agreement(whole, blocked) == 1.0);  // every value compared with ==
    }
    // A block that starts mid-range sees the same keys.
    if (!plugin->is_process() || plugin->state_size() == 0) {
      std::vector<double> tail(500);
      drillsim::RandomRequest request{99, 5, 500, 500, 0, 0.01, nullptr, tail.data()};
      REQUIRE(plugin->draw(request));
      for (std::size_t i = 0; i < 500; ++i) REQUIRE(tail[i] == whole[0][500 + i]);
    }
  }
}

TEST_CASE("random inputs: other streams, seeds and steps give other values", "[random]") {
  for (const Named& input : every_input()) {
    auto plugin = rt::make(input.name, input.parameters);
    INFO(input.name);
    const auto base = rt::draw_paths(*plugin, 99, 5, 1000, 3, {0.01});
    const auto other_stream = rt::draw_paths(*plugin, 99, 6, 1000, 3, {0.01});
    const auto other_seed = rt::draw_paths(*plugin, 100, 5, 1000, 3, {0.01});
    // Continuous laws never agree by chance; a 0/1 variable with p = 0.4 agrees with probability 0.52.
    const bool binary = input.name == "bernoulli";
    const double chance = binary ? 0.52 : 0.0;
    auto tolerance = [&](double n) { return binary ? 4.0 * std::sqrt(0.52 * 0.48 / n) : 0.0; };
    CHECK(std::abs(agreement(base, other_stream) - chance) <= tolerance(3000.0));
    CHECK(std::abs(agreement(base, other_seed) - chance) <= tolerance(3000.0));
    if (plugin->state_size() == 0) {
      // Memoryless: a new step is a new independent value.
      CHECK(std::abs(agreement({base[1]}, {base[2]}) - chance) <= tolerance(1000.0));
    }
  }
}

TEST_CASE("random inputs: stream ids come from role names", "[random]") {
  // Two roles of one study draw from unrelated streams.
  auto law = rt::make("gaussian", {{"mean", 0.0}, {"std", 1.0}});
  const auto friction = rt::draw_values(*law, 200, 1.0, 0, 1, drillsim::stream_id("friction"));
  const auto contact = rt::draw_values(*law, 200, 1.0, 0, 1, drillsim::stream_id("contact"));
  CHECK(std::abs(rt::correlation(friction, contact)) < 4.0 / std::sqrt(200.0));
  for (std::size_t i = 0; i < friction.size(); ++i) REQUIRE(friction[i] != contact[i]);
}
