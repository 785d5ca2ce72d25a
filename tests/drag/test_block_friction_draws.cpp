// The gaussian friction law with generator = "block" (what the ch6 configs draw, issue 15): the values are
// the block generator's normals scaled by the law, a pure function of (seed, stream, sample, step) whatever
// the block, and the law has the planned moments.
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/random_block.hpp>
#include <drillsim/statistics.hpp>

#include "drag/drag_test_support.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::drag;
using Catch::Matchers::Contains;
using drillsim::test::make_plugin;

std::vector<double> draw(const RandomInput& law, std::uint64_t first, std::size_t count, std::uint64_t step) {
  std::vector<double> values(count);
  RandomRequest r;
  r.seed = 20261214;
  r.stream = stream_id("random.friction");
  r.first_sample = first;
  r.sample_count = count;
  r.step = step;
  r.dt = 30.0;
  r.values = values.data();
  const Status s = law.draw(r);
  if (!s) throw std::runtime_error(s.message());
  return values;
}

TEST_CASE("block friction: mean + std x the block generator's normal, at every instruction-set level", "[drag]") {
  const auto law = block_gaussian(0.22, 0.02);
  const std::vector<double> values = draw(*law, 5, 301, 17);
  for (SimdLevel level : {SimdLevel::sse2, SimdLevel::avx2, SimdLevel::avx512}) {
    if (!simd_level_supported(level)) continue;
    std::vector<double> normals(301);
    fill_standard_normals(level, {20261214, stream_id("random.friction"), 5, 17}, normals.size(), normals.data());
    for (std::size_t i = 0; i < normals.size(); ++i) CHECK(values[i] == 0.22 + 0.02 * normals[i]);
  }
  // A different generator from the scalar default: not one value in common.
  const std::vector<double> scalar =
      draw(*make_plugin<RandomInput>("gaussian", {{"mean", 0.22}, {"std", 0.02}}), 5, 301, 17);
  std::size_t equal = 0;
  for (std::size_t i = 0; i < values.size(); ++i) equal += values[i] == scalar[i];
  CHECK(equal == 0);
}

TEST_CASE("block friction: the same bits whatever the blocks the samples are drawn in", "[drag]") {
  const auto law = block_gaussian(0.22, 0.02);
  const std::size_t total = 1000;
  const std::vector<double> whole = draw(*law, 0, total, 3);
  for (std::size_t block : {1u, 2u, 7u, 256u, 333u}) {
    std::vector<double> pieces;
    for (std::size_t first = 0; first < total; first += block) {
      const auto part = draw(*law, first, std::min(block, total - first), 3);
      pieces.insert(pieces.end(), part.begin(), part.end());
    }
    CHECK(pieces == whole);
  }
}

TEST_CASE("block friction: N(0.22, 0.02) within 4 standard errors over 20,000 x 33 values", "[drag]") {
  const auto law = block_gaussian(0.22, 0.02);
  std::vector<double> all;
  for (std::uint64_t e = 0; e < 33; ++e) {
    const auto v = draw(*law, 0, 20000, e);
    all.insert(all.end(), v.begin(), v.end());
  }
  const stats::Moments m = stats::moments(all.data(), all.size());
  CHECK(std::fabs(m.mean - 0.22) < 4.0 * m.mean_stderr);
  CHECK(std::fabs(m.std - 0.02) < 4.0 * m.std_stderr);
  CHECK(std::fabs(m.skewness) < 4.0 * m.skewness_stderr);
  CHECK(std::fabs(m.kurtosis - 3.0) < 4.0 * m.kurtosis_stderr);
  // Neighbouring elements are independent: the lag-one correlation along the string within 4 / sqrt(n).
  double sum = 0.0;
  for (std::size_t s = 0; s < 20000; ++s)
    for (std::size_t e = 0; e + 1 < 33; ++e) sum += (all[e * 20000 + s] - 0.22) * (all[(e + 1) * 20000 + s] - 0.22);
  const double pairs = 20000.0 * 32.0, correlation = sum / pairs / (0.02 * 0.02);
  CHECK(std::fabs(correlation) < 4.0 / std::sqrt(pairs));
}

TEST_CASE("block friction: a truncated law with the block generator, or an unknown generator, is refused", "[drag]") {
  CHECK_THROWS_WITH(
      make_plugin<RandomInput>("gaussian",
                               {{"mean", 0.22}, {"std", 0.02}, {"lower", 0.0}, {"generator", std::string("block")}}),
      Contains("'generator' = \"block\"") && Contains("generator = \"scalar\""));
  CHECK_THROWS_WITH(
      make_plugin<RandomInput>("gaussian", {{"mean", 0.22}, {"std", 0.02}, {"generator", std::string("blok")}}),
      Contains("'generator' = \"blok\" is not one of \"scalar\", \"block\""));
}

}  // namespace
