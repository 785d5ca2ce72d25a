// [adaptive] Adaptive stopping (issue 7, item 3): the stopping rule of drillsim/adaptive_sampling.hpp on a
// kernel with known outputs, and through the linear_monte_carlo, stick_slip_monte_carlo and torque_drag solvers.
// The reported standard error is below the target and is the column's std / sqrt(n) recomputed from the
// outputs; one batch fewer would not have met it; max_samples stops a run with converged = 0; results do not
// depend on block size or threads; bad names are refused.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <drillsim/adaptive_sampling.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "sdof/fake_study.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using namespace drillsim;
using Catch::Matchers::Contains;
using drillsim::test::make_plugin;
using drillsim::test::sdof::FakeStudy;

/// Like FakeStudy, but map_samples runs its blocks on two threads in an interleaved order and counts its calls.
class ThreadedStudy final : public drillsim::test::SerialStudyContext {
 public:
  std::size_t calls = 0;
  ParameterSet solver_parameters;
  drillsim::test::sdof::MemoryResults sink;
  std::string name = "base";

  const ParameterSet& parameters() const noexcept override { return solver_parameters; }
  Plugin* component(const std::string&) const noexcept override { return nullptr; }
  std::vector<std::pair<std::string, Plugin*>> components(const std::string&) const override { return {}; }
  std::uint64_t seed() const noexcept override { return 7; }
  std::size_t threads() const noexcept override { return 2; }
  const std::string& case_name() const noexcept override { return name; }
  ResultSink& results() noexcept override { return sink; }
  Status map_samples(std::uint64_t count, std::size_t width, const SampleKernel& kernel,
                     std::vector<double>& out) override {
    ++calls;
    out.assign(count * width, 0.0);
    const std::uint64_t blocks = (count + block - 1) / block;
    Status status[2];
    auto work = [&](unsigned t) {
      for (std::uint64_t b = blocks; b-- > 0;)  // last block first
        if (b % 2 == t) {
          const std::uint64_t first = b * block;
          const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(block, count - first));
          const Status s = kernel(first, n, out.data() + first * width);
          if (!s) status[t] = s;
        }
    };
    std::thread other(work, 1u);
    work(0u);
    other.join();
    if (!status[0]) return status[0];
    return status[1];
  }
};

/// The adaptive parameters' defaults with `given` on top, as the host would hand them to a solver.
ParameterSet adaptive_parameters(const std::map<std::string, Value>& given) {
  Schema schema;
  adaptive::add_parameters(schema);
  ParameterSet p;
  for (const ParamSpec& spec : schema) {
    auto it = given.find(spec.name);
    if (it != given.end())
      p.set(spec.name, it->second);
    else if (!spec.required && !std::holds_alternative<std::monostate>(spec.default_value))
      p.set(spec.name, spec.default_value);
  }
  return p;
}

constexpr std::size_t width = 3;
const std::vector<std::string> names = {"x_m", "x_squared_m2", "sometimes_s"};

/// Row of sample i: x = 3 + 2 z with z standard normal from (seed, stream, i), x^2, and a value defined only for
/// every third sample (NaN otherwise).
const SampleKernel kernel = [](std::uint64_t first, std::size_t count, double* out) {
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint64_t i = first + k;
    const double x = 3.0 + 2.0 * standard_normals({11, 5, i, 0}, 0)[0];
    out[k * width] = x;
    out[k * width + 1] = x * x;
    out[k * width + 2] = i % 3 == 0 ? x : std::numeric_limits<double>::quiet_NaN();
  }
  return Status::ok();
};

std::vector<adaptive::Quantity> quantities() {
  return {adaptive::column(names[0], 0), adaptive::column(names[1], 1), adaptive::column(names[2], 2)};
}

/// Standard error of the mean of the finite values of column c over the first n rows, recomputed.
double standard_error(const std::vector<double>& out, std::size_t n, std::size_t c) {
  std::vector<double> v;
  for (std::size_t s = 0; s < n; ++s)
    if (std::isfinite(out[s * width + c])) v.push_back(out[s * width + c]);
  const double mean = [&] {
    double sum = 0.0;
    for (double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  }();
  double squares = 0.0;
  for (double x : v) squares += (x - mean) * (x - mean);
  return std::sqrt(squares / static_cast<double>(v.size() - 1)) / std::sqrt(static_cast<double>(v.size()));
}

/// Bit-for-bit equality (the outputs hold NaN, which == would call different).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

struct Result {
  Status status;
  std::vector<double> out;
  adaptive::Outcome outcome;
};

template <class Context>
Result run(Context& context, const std::map<std::string, Value>& given, std::uint64_t samples = 200) {
  const adaptive::Settings settings = adaptive::read_settings(adaptive_parameters(given), samples, names);
  Result r;
  r.status = adaptive::map_samples(context, settings, samples, width, kernel, quantities(), r.out, r.outcome);
  return r;
}

TEST_CASE("adaptive: stops at the first batch boundary where the standard error meets the target", "[adaptive]") {
  FakeStudy study;
  study.block = 64;
  const double target = 0.08;  // SE = 2 / sqrt(n): about 625 samples
  const Result r = run(study, {{"adaptive_quantities", std::vector<std::string>{"x_m"}},
                               {"target_standard_error", std::vector<double>{target}},
                               {"batch_samples", std::int64_t{50}}});
  REQUIRE(r.status);
  const auto& o = r.outcome;
  REQUIRE(o.enabled);
  CHECK(o.converged);
  CHECK(o.samples > 200);
  CHECK((o.samples - 200) % 50 == 0);
  CHECK(o.batches == 1 + (o.samples - 200) / 50);
  REQUIRE(r.out.size() == o.samples * width);
  REQUIRE(o.quantities.size() == 1);
  const auto& q = o.quantities[0];
  CHECK(q.count == o.samples);
  CHECK(q.target == target);
  CHECK(q.standard_error <= target);
  // The reported error is the column's std / sqrt(n), and the same as the statistics module's.
  CHECK(q.standard_error == Approx(standard_error(r.out, o.samples, 0)).epsilon(1e-12));
  std::vector<double> x;
  for (std::size_t s = 0; s < o.samples; ++s) x.push_back(r.out[s * width]);
  CHECK(q.standard_error == stats::moments(x.data(), x.size()).mean_stderr);
  CHECK(q.relative_error == Approx(q.standard_error / std::abs(q.mean)).epsilon(1e-15));
  // Every earlier boundary missed the target.
  for (std::uint64_t n = 200; n < o.samples; n += 50) {
    INFO("n = " << n);
    CHECK(standard_error(r.out, n, 0) > target);
  }
  // The rows are those of one uninterrupted run: the batches continue the global sample index.
  std::vector<double> whole;
  REQUIRE(study.map_samples(o.samples, width, kernel, whole));
  CHECK(same_bits(whole, r.out));
}

TEST_CASE("adaptive: relative and absolute targets, both must hold; undefined samples are left out", "[adaptive]") {
  FakeStudy study;
  const Result relative = run(study, {{"adaptive_quantities", std::vector<std::string>{"x_squared_m2"}},
                                      {"target_relative_error", 0.03},
                                      {"batch_samples", std::int64_t{100}}});
  REQUIRE(relative.status);
  const auto& q = relative.outcome.quantities.at(0);
  CHECK(relative.outcome.converged);
  CHECK(q.relative_error <= 0.03);
  CHECK(q.target == Approx(0.03 * std::abs(q.mean)).epsilon(1e-15));
  CHECK(q.standard_error == Approx(standard_error(relative.out, relative.outcome.samples, 1)).epsilon(1e-12));
  std::vector<double> fewer;  // one batch fewer
  for (std::size_t s = 0; s + 100 < relative.outcome.samples; ++s) fewer.push_back(relative.out[s * width + 1]);
  const auto m = stats::moments(fewer.data(), fewer.size());
  CHECK(m.mean_stderr > 0.03 * std::abs(m.mean));

  // Both targets on two quantities: the absolute one (looser here) and the relative one must both hold.
  const Result both = run(study, {{"adaptive_quantities", std::vector<std::string>{"x_m", "sometimes_s"}},
                                  {"target_standard_error", std::vector<double>{1.0, 1.0}},
                                  {"target_relative_error", 0.05},
                                  {"batch_samples", std::int64_t{100}}});
  REQUIRE(both.status);
  CHECK(both.outcome.converged);
  for (const auto& qo : both.outcome.quantities) {
    INFO(qo.name);
    CHECK(qo.target == Approx(std::min(1.0, 0.05 * std::abs(qo.mean))).epsilon(1e-15));
    CHECK(qo.standard_error <= qo.target);
  }
  const auto& sometimes = both.outcome.quantities.at(1);
  CHECK(sometimes.count == (both.outcome.samples + 2) / 3);  // samples 0, 3, 6, ...
  CHECK(sometimes.standard_error == Approx(standard_error(both.out, both.outcome.samples, 2)).epsilon(1e-12));
  CHECK(both.outcome.samples > relative.outcome.samples / 10);  // the sparse quantity needed more samples
}

TEST_CASE("adaptive: max_samples stops the run with converged = 0, reported and warned", "[adaptive]") {
  FakeStudy study;
  const Result r = run(study, {{"adaptive_quantities", std::vector<std::string>{"x_m"}},
                               {"target_standard_error", std::vector<double>{1e-4}},
                               {"max_samples", std::int64_t{1030}},
                               {"batch_samples", std::int64_t{200}}});
  REQUIRE(r.status);
  CHECK_FALSE(r.outcome.converged);
  CHECK(r.outcome.samples == 1030);  // 200, then 4 x 200, then the last batch cut to 30
  CHECK(r.outcome.batches == 6);
  adaptive::report(study, r.outcome);
  const auto& s = study.sink;
  CHECK(s.at("adaptive.samples") == 1030);
  CHECK(s.at("adaptive.converged") == 0);
  CHECK(s.at("adaptive.x_m.standard_error") == r.outcome.quantities[0].standard_error);
  CHECK(s.at("adaptive.x_m.target") == 1e-4);
  CHECK(s.at("adaptive.x_m.relative_error") > 0.0);
  REQUIRE(study.warnings.size() == 1);
  CHECK_THAT(study.warnings[0], Contains("max_samples = 1030") && Contains("x_m"));

  // The default max_samples is 10 x samples.
  FakeStudy other;
  const Result by_default = run(other, {{"adaptive_quantities", std::vector<std::string>{"x_m"}},
                                        {"target_standard_error", std::vector<double>{1e-4}}});
  CHECK(by_default.outcome.samples == 2000);
}

TEST_CASE("adaptive: the result does not depend on block size or threads", "[adaptive]") {
  const std::map<std::string, Value> given{{"adaptive_quantities", std::vector<std::string>{"x_m", "sometimes_s"}},
                                           {"target_relative_error", 0.01},
                                           {"batch_samples", std::int64_t{37}}};
  FakeStudy a;
  a.block = 1000;
  FakeStudy b;
  b.block = 7;
  ThreadedStudy c;
  c.block = 13;
  const Result ra = run(a, given), rb = run(b, given), rc = run(c, given);
  REQUIRE(ra.status);
  REQUIRE(rb.status);
  REQUIRE(rc.status);
  CHECK(ra.outcome.samples == rb.outcome.samples);
  CHECK(ra.outcome.samples == rc.outcome.samples);
  CHECK(same_bits(ra.out, rb.out));
  CHECK(same_bits(ra.out, rc.out));
  for (std::size_t q = 0; q < 2; ++q) {
    CHECK(ra.outcome.quantities[q].standard_error == rb.outcome.quantities[q].standard_error);
    CHECK(ra.outcome.quantities[q].standard_error == rc.outcome.quantities[q].standard_error);
  }
  CHECK(c.calls == rc.outcome.batches);
}

TEST_CASE("adaptive: off by default, one map_samples call and nothing reported", "[adaptive]") {
  ThreadedStudy study;
  const Result r = run(study, {});
  REQUIRE(r.status);
  CHECK_FALSE(r.outcome.enabled);
  CHECK(study.calls == 1);
  CHECK(r.out.size() == 200 * width);
  adaptive::report(study, r.outcome);
  CHECK(study.sink.scalars.empty());
  CHECK(study.warnings.empty());
}

TEST_CASE("adaptive: bad settings are refused naming the key", "[adaptive]") {
  const auto refuse = [](const std::map<std::string, Value>& given, std::uint64_t samples = 200) {
    return adaptive::read_settings(adaptive_parameters(given), samples, names);
  };
  CHECK_THROWS_WITH(
      refuse({{"adaptive_quantities", std::vector<std::string>{"x_mm"}}, {"target_relative_error", 0.01}}),
      Contains("[solver] adaptive_quantities: unknown quantity 'x_mm' (did you mean 'x_m'?)") &&
          Contains("valid: x_m, x_squared_m2, sometimes_s"));
  CHECK_THROWS_WITH(
      refuse({{"adaptive_quantities", std::vector<std::string>{"nothing_like_it"}}, {"target_relative_error", 0.01}}),
      !Contains("did you mean") && Contains("valid: x_m"));
  CHECK_THROWS_WITH(
      refuse({{"adaptive_quantities", std::vector<std::string>{"x_m", "x_m"}}, {"target_relative_error", 0.01}}),
      Contains("'x_m' is named twice"));
  CHECK_THROWS_WITH(refuse({{"adaptive_quantities", std::vector<std::string>{"x_m"}}}),
                    Contains("[solver] adaptive_quantities is set but no target is"));
  CHECK_THROWS_WITH(refuse({{"target_relative_error", 0.01}}),
                    Contains("[solver] target_relative_error is set but adaptive_quantities is empty"));
  CHECK_THROWS_WITH(refuse({{"adaptive_quantities", std::vector<std::string>{"x_m", "sometimes_s"}},
                            {"target_standard_error", std::vector<double>{1.0, 2.0, 3.0}}}),
                    Contains("[solver] target_standard_error holds 3 values for 2 adaptive_quantities"));
  CHECK_THROWS_WITH(refuse({{"adaptive_quantities", std::vector<std::string>{"x_m"}},
                            {"target_standard_error", std::vector<double>{-1.0}}}),
                    Contains("[solver] target_standard_error holds -1"));
  CHECK_THROWS_WITH(refuse({{"adaptive_quantities", std::vector<std::string>{"x_m"}},
                            {"target_relative_error", 0.01},
                            {"max_samples", std::int64_t{100}}}),
                    Contains("[solver] max_samples (100) is below samples (200)"));
  CHECK(drillsim::nearest_name("hookload_surfce_N", {"hookload_surface_N", "slackoff_surface_N"}) ==
        "hookload_surface_N");
}

// --- through the solvers ----------------------------------------------------------------------------------

struct SolverRun {
  FakeStudy study;
  Status status;
};

void run_linear(SolverRun& r, std::map<std::string, Value> solver) {
  solver.emplace("dt", 0.01);
  solver.emplace("duration", 2.0);
  solver.emplace("output_points", std::int64_t{20});
  r.study.single["model"] = make_plugin<ElementModel>(
      "linear_oscillator", {{"natural_frequency", 6.283185307179586}, {"damping_ratio", 0.05}});
  r.study.single["excitation"] = make_plugin<RandomInput>("white_noise", {{"S0", 0.01}});
  r.status = make_plugin<Solver>("linear_monte_carlo", solver)->run(r.study);
}

TEST_CASE("adaptive: linear_monte_carlo stops on the final response squared", "[adaptive]") {
  const std::map<std::string, Value> adaptive{
      {"samples", std::int64_t{200}},
      {"adaptive_quantities", std::vector<std::string>{"response_squared_final_m2"}},
      {"target_relative_error", 0.05},
      {"batch_samples", std::int64_t{100}}};
  SolverRun a, b, off;
  b.study.block = 33;
  run_linear(a, adaptive);
  run_linear(b, adaptive);
  run_linear(off, {{"samples", std::int64_t{200}}});
  REQUIRE(a.status);
  REQUIRE(b.status);
  REQUIRE(off.status);
  const auto& s = a.study.sink;
  const double n = s.at("adaptive.samples");
  CHECK(s.at("adaptive.converged") == 1);
  CHECK(n > 200);
  CHECK(s.at("samples") == n);  // every statistic uses all the samples run
  const auto& final_response = s.set_named("response_final_m").values;
  REQUIRE(final_response.size() == n);
  std::vector<double> squared;
  for (double u : final_response) squared.push_back(u * u);
  const auto m = stats::moments(squared.data(), squared.size());
  CHECK(s.at("adaptive.response_squared_final_m2.standard_error") == m.mean_stderr);
  CHECK(s.at("adaptive.response_squared_final_m2.standard_error") <= s.at("adaptive.response_squared_final_m2.target"));
  CHECK(s.at("adaptive.response_squared_final_m2.target") == Approx(0.05 * m.mean).epsilon(1e-14));
  const auto fewer = stats::moments(squared.data(), squared.size() - 100);
  CHECK(fewer.mean_stderr > 0.05 * fewer.mean);  // one batch fewer did not meet it
  CHECK(a.study.sink.scalars == b.study.sink.scalars);
  CHECK(a.study.sink.set_named("response_final_m").values == b.study.sink.set_named("response_final_m").values);
  // Off: no adaptive keys, and the first 200 samples are the same samples.
  CHECK(off.study.sink.scalars.count("adaptive.samples") == 0);
  const auto& first = off.study.sink.set_named("response_final_m").values;
  CHECK(std::vector<double>(final_response.begin(), final_response.begin() + 200) == first);

  SolverRun bad;
  CHECK_THROWS_WITH(run_linear(bad, {{"adaptive_quantities", std::vector<std::string>{"response_final"}},
                                     {"target_relative_error", 0.05}}),
                    Contains("[solver] adaptive_quantities: unknown quantity 'response_final' (did you mean "
                             "'response_final_m'?)"));
}

TEST_CASE("adaptive: stick_slip_monte_carlo stops on the stick-slip period", "[adaptive]") {
  const double omega_n = std::sqrt(1349.2 / 137.689);
  auto components = [&](FakeStudy& study) {
    study.single["model"] = make_plugin<ElementModel>("sdof_torsional", {{"inertia", 137.689},
                                                                         {"stiffness", 1349.2},
                                                                         {"weight_on_bit", 2.0e5},
                                                                         {"top_speed_rpm", 0.4 * 60.0 * omega_n}});
    study.single["bit_rock"] =
        make_plugin<BitRockLaw>("harmonic_cutting", {{"harmonic_frequency", std::string("revolution_rate")}});
    study.single["friction"] =
        make_plugin<FrictionLaw>("coulomb", {{"stick_tolerance", 0.003 * 6.283185307179586 * omega_n}});
    study.random.emplace_back("kinetic_friction", make_plugin<RandomInput>("white_noise", {{"S0", 2e-4}}));
    study.random.emplace_back("static_friction", make_plugin<RandomInput>("gaussian", {{"mean", 0.3}, {"std", 0.01}}));
  };
  const std::map<std::string, Value> solver{{"samples", std::int64_t{100}},
                                            {"cycles", std::int64_t{3}},
                                            {"adaptive_quantities", std::vector<std::string>{"period_s"}},
                                            {"target_relative_error", 0.002},
                                            {"batch_samples", std::int64_t{50}},
                                            {"max_samples", std::int64_t{600}}};
  FakeStudy a, b;
  b.block = 37;
  components(a);
  components(b);
  REQUIRE(make_plugin<Solver>("stick_slip_monte_carlo", solver)->run(a));
  REQUIRE(make_plugin<Solver>("stick_slip_monte_carlo", solver)->run(b));
  const auto& s = a.sink;
  // The stopping rule and the period statistics see the same values.
  CHECK(s.at("adaptive.period_s.standard_error") == s.at("mc.period_s.mean_stderr"));
  CHECK(s.at("adaptive.period_s.mean") == s.at("mc.period_s.mean"));
  CHECK(s.at("adaptive.period_s.count") == s.at("mc.period_s.count"));
  CHECK(s.at("mc.samples") == s.at("adaptive.samples"));
  // A 0.2 % target on the period is out of reach of 600 samples here: the run stops at max_samples, unconverged,
  // with the standard error still above the target (the converging branch is tested above on linear_monte_carlo).
  CHECK(s.at("adaptive.converged") == 0.0);
  CHECK(s.at("adaptive.samples") == 600);
  CHECK(s.at("adaptive.period_s.standard_error") > s.at("adaptive.period_s.target"));
  CHECK(a.sink.scalars == b.sink.scalars);
  CHECK(a.sink.set_named("period_s").values == b.sink.set_named("period_s").values);

  FakeStudy bad;
  components(bad);
  CHECK_THROWS_WITH(
      make_plugin<Solver>("stick_slip_monte_carlo", {{"adaptive_quantities", std::vector<std::string>{"period"}},
                                                     {"target_relative_error", 0.01}}),
      Contains("did you mean 'period_s'?"));
}

}  // namespace
