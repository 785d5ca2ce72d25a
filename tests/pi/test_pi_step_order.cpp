// [pi] Order of convergence in the step of the stick mass with stick-line crossings counted inside a step (issue 19
// item 2; docs/path-integration.md sections 2.1 and 6.1).
//
// Monte Carlo: the stick_slip_monte_carlo solver at 4, 8 and 16 steps per marked interval on the same Brownian
// paths. The test's white noise gives each node of a step r x finer than the finest the sum of r consecutive
// finest-step normals divided by sqrt(r): at every step it is exactly the white_noise plugin's law (sqrt(2 pi S0 /
// dt) U, eq 4.39), so each run's expectation is the solver's own, but the runs see one noise path per sample
// (common random numbers) and the difference of two runs' stick masses is resolved far below the standard error of
// one run. Its standard error is that of the paired per-sample indicators (stuck at t13 or not).
//
// Path integration: the engine's stick mass with 1, 2, 4, 8 steps over one marked interval against an independent
// fine 1-D reference, on the chapter-4 speed's drift near the end of slip.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <drillsim/random_block.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "pi/pi_test_support.hpp"
#include "sdof/fake_study.hpp"
#include "sdof/sdof_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;
using drillsim::test::make_plugin;

/// White noise of density S0 (dimensionless unit "1", eq 4.39) whose value at a step r x the finest is the
/// normalised sum of the r finest normals it spans: the same law as white_noise at every step, one path for all.
class NestedWhiteNoise final : public drillsim::RandomInput {
 public:
  NestedWhiteNoise(double spectral_density, double finest_step)
      : spectral_density_(spectral_density), finest_step_(finest_step) {}
  bool is_process() const noexcept override { return true; }
  const char* unit() const noexcept override { return "1"; }
  double mean(double) const noexcept override { return 0.0; }
  double variance(double dt) const noexcept override { return two_pi * spectral_density_ / dt; }
  drillsim::Status draw(const drillsim::RandomRequest& request) const noexcept override {
    const double ratio = request.dt / finest_step_;
    const auto r = static_cast<std::uint64_t>(std::llround(ratio));
    // The steps differ from exact multiples by the reference cycle's dependence on the step (1e-4 relative for
    // the Coulomb law, 1.6e-3 for the exponential law at 4 steps per interval, 5.5e-3 at 2). The scale below uses
    // the request's own step, so the law is exact whatever the mismatch; only the pairing of the paths loosens.
    if (r < 1 || std::abs(ratio - static_cast<double>(r)) > 1e-2 * ratio)
      return drillsim::Status::invalid("nested noise: step " + std::to_string(request.dt) + " is not a multiple of " +
                                       std::to_string(finest_step_));
    const double scale = std::sqrt(two_pi * spectral_density_ / request.dt / static_cast<double>(r));
    std::vector<double> part(request.sample_count);
    for (std::size_t i = 0; i < request.sample_count; ++i) request.values[i] = 0.0;
    for (std::uint64_t j = 0; j < r; ++j) {
      drillsim::fill_standard_normals({request.seed, request.stream, request.first_sample, request.step * r + j},
                                      request.sample_count, part.data());
      for (std::size_t i = 0; i < request.sample_count; ++i) request.values[i] += part[i];
    }
    for (std::size_t i = 0; i < request.sample_count; ++i) request.values[i] *= scale;
    return drillsim::Status::ok();
  }

 private:
  double spectral_density_, finest_step_;
};

constexpr double noise_density = 2e-4;  // S0 of the base case (eq 4.22)

constexpr int marked_count = 13;  // t1..t13 (t0 is before the leave)

struct LevelRun {
  double stick_mass = 0.0;
  std::vector<double> masses;       // mc.stick_mass.point_01..13
  std::vector<std::uint8_t> stuck;  // per sample: entered stick by t13
  std::vector<double> slip;         // per sample: first slip duration (s)
};

/// The base case's Monte Carlo with `per_interval` steps per marked interval (slip duration / 12), on the nested
/// noise whose finest step is the marked interval / `finest_per_interval`.
/// The friction law of a run: the base case's Coulomb law or the exponential (velocity-weakening) law with
/// decay 0.3 s/rad (tests/pi/crossing_convergence.sh), both mu1 = 0.3, mu2 = 0.21.
enum class Law { coulomb, exponential };

Components law_case(Law law) {
  Components c = base_case();
  if (law == Law::exponential)
    c.friction = make_plugin<drillsim::FrictionLaw>("exponential",
                                                    {{"static_coefficient", 0.3},
                                                     {"coulomb_coefficient", 0.21},
                                                     {"decay", 0.3},
                                                     {"stick_tolerance", tolerance_rad_s(0.003, text_omega_n())}});
  return c;
}

LevelRun run_level(std::int64_t samples, int per_interval, int finest_per_interval, bool crossings,
                   double marked_interval_s, Law law = Law::coulomb) {
  Components c = law_case(law);
  FakeStudy study;
  study.single["model"] = c.model;
  study.single["bit_rock"] = c.bit;
  study.single["friction"] = c.friction;
  const double omega_n = text_omega_n();  // the noise's dimensionless step is dt omega_n
  study.random.emplace_back("kinetic_friction", std::make_shared<NestedWhiteNoise>(
                                                    noise_density, marked_interval_s * omega_n / finest_per_interval));
  // A step a little above interval / n makes the solver take exactly n steps per interval (ceil, make_plan).
  const double step = marked_interval_s / (per_interval - 0.5);
  // 3 s from t0: every sample's first entry (slip durations 1.1-1.5 s; a few samples pass the band once and
  // enter a cycle later), so that the first slip durations are one per sample, in sample order.
  auto solver = make_plugin<drillsim::Solver>(
      "stick_slip_monte_carlo",
      {{"samples", samples}, {"duration", 5.0}, {"time_step", step}, {"stick_line_crossings", crossings}});
  const drillsim::Status status = solver->run(study);
  INFO(status.message());
  REQUIRE(status);
  const MemoryResults& r = study.sink;
  LevelRun out;
  out.stick_mass = r.at("mc.stick_mass.point_13");
  for (int k = 1; k <= marked_count; ++k)
    out.masses.push_back(r.at("mc.stick_mass.point_" + std::string(k < 10 ? "0" : "") + std::to_string(k)));
  // t13 - t1 = the deterministic slip duration.
  const double window = r.at("deterministic.slip_duration_s");
  out.slip = r.set_named("slip_duration_s").values;
  REQUIRE(out.slip.size() == static_cast<std::size_t>(samples));
  out.stuck.resize(out.slip.size());
  double count = 0.0;
  for (std::size_t i = 0; i < out.slip.size(); ++i) {
    out.stuck[i] = out.slip[i] <= window * (1.0 + 1e-9) ? 1 : 0;
    count += out.stuck[i];
  }
  // The indicators reproduce the solver's own stick mass (an entry exactly at t13 counts as stuck there).
  REQUIRE(count / static_cast<double>(samples) == Approx(out.stick_mass).margin(0.5 / static_cast<double>(samples)));
  return out;
}

struct Difference {
  double value, se;
};

/// Mean and standard error of the paired per-sample difference a - b.
template <typename T>
Difference paired(const std::vector<T>& a, const std::vector<T>& b) {
  double sum = 0.0, square = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = static_cast<double>(a[i]) - static_cast<double>(b[i]);
    sum += d;
    square += d * d;
  }
  const double n = static_cast<double>(a.size());
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(square / n - mean * mean, 0.0) / (n - 1.0))};
}

/// The base case's marked interval (slip duration / 12, docs/stick-slip.md section 4), from a short run.
double marked_interval(Law law = Law::coulomb) {
  Components c = law_case(law);
  FakeStudy study;
  study.single["model"] = c.model;
  study.single["bit_rock"] = c.bit;
  study.single["friction"] = c.friction;
  auto solver = make_plugin<drillsim::Solver>("stick_slip_monte_carlo",
                                              {{"samples", std::int64_t{10}}, {"duration", 0.5}, {"time_step", 0.006}});
  REQUIRE(solver->run(study));
  return study.sink.at("deterministic.slip_duration_s") / 12.0;
}

}  // namespace

TEST_CASE(
    "long: MC stick mass at t13 on common Brownian paths at 4, 8, 16 steps per interval, with and without "
    "the crossing correction",
    "[pi][long]") {
  constexpr std::int64_t samples = 40000;
  const double interval = marked_interval();
  const LevelRun coarse = run_level(samples, 4, 16, true, interval);
  const LevelRun middle = run_level(samples, 8, 16, true, interval);
  const LevelRun fine = run_level(samples, 16, 16, true, interval);
  const LevelRun uncorrected = run_level(samples, 8, 16, false, interval);
  const Difference first = paired(coarse.stuck, middle.stuck), second = paired(middle.stuck, fine.stuck);
  const Difference correction = paired(middle.stuck, uncorrected.stuck);
  CAPTURE(coarse.stick_mass, middle.stick_mass, fine.stick_mass, uncorrected.stick_mass);
  CAPTURE(first.value, first.se, second.value, second.se, correction.value, correction.se);
  // 1. The correction adds the crossings inside a step: measured +0.00345 (se 1.04e-3) at 8 steps, k = 2.5
  //    standard errors of the paired difference; a bridge probability off by a factor moves it by its own size.
  CHECK(correction.value > 2.5 * correction.se);
  CHECK(correction.value < 0.008);
  // 2. With the band tested on the path points after the node impulses (block_simulation enter_on_path, eq
  //    4.39) the stick mass no longer moves with the step: the paired differences 4 -> 8 and 8 -> 16 steps are
  //    within k = 3.5 of their standard errors: measured -0.00033 (se 1.2e-3) and 0.00015
  //    (se 1.0e-3), stick mass 0.52155, 0.52188, 0.52173. Testing the band at the node values and at the
  //    smooth part's end (before the fix) gave 0.00535 (6.4 se) and 0.00435 (6.0 se), falling by 1.2-1.6 per
  //    halving: the error the issue-19 measurements showed.
  CHECK(std::abs(first.value) < 3.5 * first.se);
  CHECK(std::abs(second.value) < 3.5 * second.se);
}

TEST_CASE("long: MC stick mass at t13 on common Brownian paths at 8, 16, 32 steps per interval (exponential law)",
          "[pi][long]") {
  constexpr std::int64_t samples = 40000;
  const double interval = marked_interval(Law::exponential);
  const LevelRun coarse = run_level(samples, 8, 32, true, interval, Law::exponential);
  const LevelRun middle = run_level(samples, 16, 32, true, interval, Law::exponential);
  const LevelRun fine = run_level(samples, 32, 32, true, interval, Law::exponential);
  const Difference first = paired(coarse.stuck, middle.stuck), second = paired(middle.stuck, fine.stuck);
  const Difference overall = paired(coarse.stuck, fine.stuck);
  CAPTURE(coarse.stick_mass, middle.stick_mass, fine.stick_mass);
  CAPTURE(first.value, first.se, second.value, second.se, overall.value, overall.se);
  // With the reflection at u = 0 (eqs 4.8, 4.21) tested on the path points after the node impulses, as the band
  // entry is (block_simulation reflect_at_zero, enter_on_path, eq 4.39), the paired differences are within
  // k = 3.5 of their standard errors: measured -0.00118 (se 0.00093) and -0.00183 (se 0.00078), 8 -> 32 steps
  // -0.0030 (se 0.0010), stick mass 0.54008, 0.54125, 0.54308. Testing the reflection at the node values (before
  // the fix) gave -0.0032 (se 0.0009) and -0.0028 (se 0.0008), a drift of 0.003 per halving that did not shrink:
  // the 8 -> 32 difference (about -0.006) resolves it.
  CHECK(std::abs(first.value) < 3.5 * first.se);
  CHECK(std::abs(second.value) < 3.5 * second.se);
  CHECK(std::abs(overall.value) < 3.5 * overall.se);
}
namespace {

/// n path-integration steps of tau / n of x'' = a0 + a1 t + sqrt(G) xi from (0, -d0), the stick line at v = 0
/// absorbing (nothing is released): the stuck probability is the first passage of the speed to the line by tau.
double ramp_stick_mass(double a0, double a1, double G, double tau, double d0, int n, bool curvature) {
  namespace engine = drillsim::path_integration;
  const drillsim::test::pi::RampAcceleration system(a0, a1, G);
  // x nodes at most 2e-4 apart against sigma_x = sqrt(G h^3 / 3) = 1.6e-4 of the shortest step (n = 8); v nodes
  // 2e-3 apart against sigma_v|x = sqrt(G h / 4) = 3.5e-3.
  const engine::Grid grid(engine::GridSpec{-0.08, 0.04, 240, -0.6, 0.0, 100, 4});
  engine::StickLine line;
  line.velocity = 0.0;
  engine::Options options;
  options.truncation = 6.0;
  options.bridge_crossings = true;
  options.bridge_curvature = curvature;
  engine::PathIntegrator pi(system, grid, line, options);
  pi.start_point(0.0, -d0, 0.0);
  engine::StepReport report;
  for (int k = 0; k < n; ++k) report = pi.step(tau / n);
  CHECK(report.outflow < 1e-9);
  return report.stick_mass;
}

struct RampCase {
  double d0, a0, a1;
};

/// Errors of `steps` step counts 1, 2, 4, ... against the fine 1-D reference, with the engine's curved bridge.
std::vector<double> ramp_errors(const RampCase& c, int steps) {
  const double G = 2.0 * std::numbers::pi * 2e-4, tau = 0.316;  // chapter 4: G = 2 pi S0, one marked interval
  const double reference = drillsim::test::pi::ramp_first_passage(c.a0, c.a1, G, tau, c.d0, 256, 1200);
  const double coarser = drillsim::test::pi::ramp_first_passage(c.a0, c.a1, G, tau, c.d0, 128, 1200);
  std::vector<double> errors;
  for (int n = 1; n <= steps; n *= 2) errors.push_back(reference - ramp_stick_mass(c.a0, c.a1, G, tau, c.d0, n, true));
  CAPTURE(reference, coarser, errors);
  // The reference's own step error (128 -> 256 sub-steps, measured 1-3e-6) is far below the smallest error.
  CHECK(std::abs(reference - coarser) < 0.05 * errors.back());
  return errors;
}

/// First order or better: each halving of the step divides the error by at least 1.9 (measured 2.09-4.5; the
/// frozen-drift bridge alone gives 1.61-3.5, an uncorrected scheme's sqrt(step) error 1.41).
void check_first_order(const std::vector<double>& errors) {
  for (std::size_t j = 0; j + 1 < errors.size(); ++j) {
    INFO("steps " << (1 << j) << " -> " << (2 << j));
    CHECK(errors[j + 1] > 0.0);  // below the reference: the residual curvature is not modelled
    CHECK(errors[j] >= 1.9 * errors[j + 1]);
  }
}

}  // namespace

// The path integration's stick mass in its step, on the drift of the chapter-4 speed near the end of slip
// (x'' = a0 + a1 t + sqrt(G) xi, the stick line at v = 0) against the independent 1-D reference of
// test_pi_crossings.cpp (64-256 exact sub-steps of the speed alone): 1, 2, 4, 8 PI steps over one marked interval.
// Measured errors (curved bridge): 0.01024, 0.00299, 0.00082, 0.00026 (d0 = 0.05); 0.00197, 0.00081, 0.00027,
// 0.00006 (0.10); 0.00393, 0.00187, 0.00065, 0.00019 (0.15).
TEST_CASE("long: path integration's stick mass converges at first order in its step (three drifts, 1-8 steps)",
          "[pi][long]") {
  for (const RampCase c : {RampCase{0.05, 0.3, -0.6}, RampCase{0.1, 0.5, -0.6}, RampCase{0.15, 0.6, -1.5}}) {
    CAPTURE(c.d0, c.a0, c.a1);
    check_first_order(ramp_errors(c, 8));
  }
}

// The short twin for the sanitizer pass: the hardest case (ratio 2.09 at the first halving), 1, 2, 4 steps.
TEST_CASE("path integration's stick mass converges at first order in its step (one drift, 1-4 steps)", "[pi]") {
  check_first_order(ramp_errors(RampCase{0.15, 0.6, -1.5}, 4));
}

namespace {

/// Type-7 quantile of `values` at level p (the percentiles post-processor's, drillsim::stats::percentile).
double quantile_of(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return drillsim::stats::percentile(values.data(), values.size(), p);
}

/// Quantile difference q_p(a) - q_p(b) of paired samples and its standard error from `batches` batches.
Difference paired_quantile(const std::vector<double>& a, const std::vector<double>& b, double p, int batches) {
  const double whole = quantile_of(a, p) - quantile_of(b, p);
  const std::size_t size = a.size() / static_cast<std::size_t>(batches);
  double sum = 0.0, square = 0.0;
  for (int j = 0; j < batches; ++j) {
    const auto first = a.begin() + static_cast<std::ptrdiff_t>(j * size);
    const auto first_b = b.begin() + static_cast<std::ptrdiff_t>(j * size);
    const double d = quantile_of({first, first + static_cast<std::ptrdiff_t>(size)}, p) -
                     quantile_of({first_b, first_b + static_cast<std::ptrdiff_t>(size)}, p);
    sum += d;
    square += d * d;
  }
  const double mean = sum / batches;
  return {whole, std::sqrt(std::max(square / batches - mean * mean, 0.0) / (batches - 1.0))};
}

/// A quantity's errors against the finest level at each coarser level (paired, common paths).
struct QuantityErrors {
  std::string name;
  std::vector<Difference> errors;
};

/// Stick mass at t13 (as the paired stuck indicators), slip-duration p10, p50, p90 (standard errors from 20
/// batches of the paired samples) and mean slip duration of each run against the last (finest) run.
std::vector<QuantityErrors> level_errors(const std::vector<LevelRun>& runs) {
  std::vector<QuantityErrors> out{
      {"stick mass t13", {}}, {"slip p10", {}}, {"slip p50", {}}, {"slip p90", {}}, {"slip mean", {}}};
  const LevelRun& fine = runs.back();
  for (std::size_t j = 0; j + 1 < runs.size(); ++j) {
    out[0].errors.push_back(paired(runs[j].stuck, fine.stuck));
    out[1].errors.push_back(paired_quantile(runs[j].slip, fine.slip, 0.1, 20));
    out[2].errors.push_back(paired_quantile(runs[j].slip, fine.slip, 0.5, 20));
    out[3].errors.push_back(paired_quantile(runs[j].slip, fine.slip, 0.9, 20));
    out[4].errors.push_back(paired(runs[j].slip, fine.slip));
  }
  return out;
}

struct OrderFit {
  double order = 0.0, constant = 0.0, chi2 = 0.0;
};

/// The order p of e(n) = C (n^-p - nf^-p), the error of n steps per interval against nf (the finest level, itself
/// in error by C nf^-p): weighted least squares in C (weights 1 / se^2) for each p of 0.10, 0.11, ..., 4.00.
OrderFit fit_order(const std::vector<int>& levels, int finest, const std::vector<Difference>& errors) {
  OrderFit best;
  best.chi2 = INFINITY;
  for (int step = 10; step <= 400; ++step) {
    const double p = 0.01 * step;
    double gg = 0.0, ge = 0.0;
    std::vector<double> g(errors.size());
    for (std::size_t j = 0; j < errors.size(); ++j) {
      g[j] = std::pow(levels[j], -p) - std::pow(finest, -p);
      const double w = 1.0 / (errors[j].se * errors[j].se);
      gg += w * g[j] * g[j];
      ge += w * g[j] * errors[j].value;
    }
    const double c = ge / gg;
    double chi2 = 0.0;
    for (std::size_t j = 0; j < errors.size(); ++j) chi2 += std::pow((errors[j].value - c * g[j]) / errors[j].se, 2);
    if (chi2 < best.chi2) best = {p, c, chi2};
  }
  return best;
}

/// The runs of one law at `levels` steps per interval (the last the finest), on one set of Brownian paths.
std::vector<LevelRun> order_runs(Law law, bool crossings, std::int64_t samples, const std::vector<int>& levels) {
  const double interval = marked_interval(law);
  std::vector<LevelRun> runs;
  // 5 s from t0 holds every sample's first entry, so the slip vectors pair up (at 2 s, 31 of 40,000 Coulomb
  // samples had passed the band and not yet entered, at 3 s one).
  for (int n : levels) runs.push_back(run_level(samples, n, levels.back(), crossings, interval, law));
  return runs;
}

/// The stick mass at t1 (the leave instant: every sample on the line) and t2..t12 (first passages there are
/// rare: at most 5e-5 measured) agree between every level and the finest within k = 3 standard errors of the
/// difference (the binomial variances of both, floored at one sample).
void check_early_instants(const std::vector<LevelRun>& runs, std::int64_t samples) {
  const double n = static_cast<double>(samples);
  for (const LevelRun& run : runs) {
    CHECK(run.masses[0] == 1.0);
    for (int k = 1; k + 1 < marked_count; ++k) {
      const double a = run.masses[k], b = runs.back().masses[k];
      const double se = std::sqrt((std::max(a, 1.0 / n) + std::max(b, 1.0 / n)) / n);
      INFO("t" << k + 1);
      CHECK(std::abs(a - b) <= 3.0 * se);
    }
  }
}

/// Prints one line per quantity and level for docs/figures (DRILLSIM_PRINT_ORDERS set): law, crossings,
/// quantity, n, error, se, fitted order.
void print_orders(const char* law, bool crossings, const std::vector<int>& levels,
                  const std::vector<QuantityErrors>& quantities, const std::vector<OrderFit>& fits) {
  if (std::getenv("DRILLSIM_PRINT_ORDERS") == nullptr) return;
  for (std::size_t q = 0; q < quantities.size(); ++q)
    for (std::size_t j = 0; j < quantities[q].errors.size(); ++j)
      std::printf("%s %s \"%s\" %d %.4e %.2e %.2f\n", law, crossings ? "on" : "off", quantities[q].name.c_str(),
                  levels[j], quantities[q].errors[j].value, quantities[q].errors[j].se, fits[q].order);
}

/// Prints (DRILLSIM_PRINT_ORDERS set), per level, the largest share of slip durations in one 1/2000 of the step's
/// phase (the atom of the bridge entries at a step's middle, or of the node-impulse entries at a step instant) and
/// where it sits, and the step phase of p10, p50, p90 (docs/path-integration.md 6.6, the Coulomb quantiles).
void print_phases(const char* law, bool crossings, const std::vector<LevelRun>& runs, const std::vector<int>& levels,
                  double interval) {
  if (std::getenv("DRILLSIM_PRINT_ORDERS") == nullptr) return;
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const double h = interval / levels[j];
    std::vector<double> bins(2000, 0.0);
    for (double d : runs[j].slip)
      bins[std::min<std::size_t>(1999, static_cast<std::size_t>((d / h - std::floor(d / h)) * 2000.0))] += 1.0;
    const auto top = std::max_element(bins.begin(), bins.end());
    std::printf("phases %s %s n=%d atom %.4f at phase %.4f", law, crossings ? "on" : "off", levels[j],
                *top / static_cast<double>(runs[j].slip.size()), static_cast<double>(top - bins.begin()) / 2000.0);
    for (double p : {0.1, 0.5, 0.9}) {
      const double q = quantile_of(runs[j].slip, p);
      std::printf(" p%02d %.6f phase %.3f", static_cast<int>(std::lround(100 * p)), q, q / h - std::floor(q / h));
    }
    std::printf("\n");
  }
}

/// The first-order constant C of e(n) = C (h_n - h_f) (h the step, h_f the finest's) by weighted least squares
/// (weights 1 / se^2) and its standard error (the errors taken independent; they share the finest run, so the se is
/// a little low).
Difference first_order_constant(const std::vector<int>& levels, double interval, const std::vector<Difference>& e) {
  double gg = 0.0, ge = 0.0;
  for (std::size_t j = 0; j < e.size(); ++j) {
    const double g = interval / levels[j] - interval / levels.back(), w = 1.0 / (e[j].se * e[j].se);
    gg += w * g * g;
    ge += w * g * e[j].value;
  }
  return {ge / gg, 1.0 / std::sqrt(gg)};
}

/// The Coulomb law's slip-duration quantiles with the crossings (docs/path-integration.md 6.6): the distribution of
/// every run has atoms on its step lattice (the bridge entries, put at a step's middle: 2.3 % of the samples at 2
/// steps per interval, 24 % at 32), so a quantile's error depends on where the level falls against the lattice
/// (sign changes, not a power of the step). p50: every error within k = 3 standard errors of zero and the
/// first-order constant within 3 of its se of zero (measured C = -0.0025 +- 0.0031). p10, p90: each sample's entry
/// time is within one step of its path's first passage (a bridge entry within half a step, an interpolated one
/// within the step where the path points cross), so |e(n)| <= h_n + h_32 + 3 se (measured at most 0.14 h_n).
void check_coulomb_quantiles(const std::vector<int>& levels, double interval, const std::vector<QuantityErrors>& q) {
  const Difference median = first_order_constant(levels, interval, q[2].errors);
  INFO("p50 first-order constant " << median.value << " (" << median.se << ")");
  CHECK(std::abs(median.value) <= 3.0 * median.se);
  for (std::size_t j = 0; j < q[2].errors.size(); ++j) {
    INFO("p50 at n = " << levels[j] << ": " << q[2].errors[j].value << " (" << q[2].errors[j].se << ")");
    CHECK(std::abs(q[2].errors[j].value) <= 3.0 * q[2].errors[j].se);
  }
  for (std::size_t k : {std::size_t{1}, std::size_t{3}})
    for (std::size_t j = 0; j < q[k].errors.size(); ++j) {
      const double bound = interval / levels[j] + interval / levels.back() + 3.0 * q[k].errors[j].se;
      INFO(q[k].name << " at n = " << levels[j] << ": " << q[k].errors[j].value << ", bound " << bound);
      CHECK(std::abs(q[k].errors[j].value) <= bound);
    }
}

std::vector<OrderFit> fit_all(const std::vector<int>& levels, const std::vector<QuantityErrors>& quantities) {
  std::vector<OrderFit> fits;
  for (const QuantityErrors& q : quantities) {
    fits.push_back(fit_order(levels, levels.back(), q.errors));
    INFO(q.name << ": order " << fits.back().order << ", chi2 " << fits.back().chi2);
    for (const Difference& e : q.errors) INFO(e.value << " (" << e.se << ")");
  }
  return fits;
}

}  // namespace

// Orders in the step of the Monte Carlo's first passage on common Brownian paths (docs/path-integration.md section
// 6.6): each quantity's errors at n = 2, 4, 8, 16 steps per interval against n = 32, fitted by e(n) = C (n^-p -
// 32^-p) with weights 1 / se^2 (paired standard errors of 40,000 samples: 0.8-1.7e-3 for the stick mass, 1-2e-4 for
// the quantiles, 1-4e-5 for the exponential mean). First order or better: p >= 0.9. Measured with the crossings:
// Coulomb stick mass t13 1.27, mean slip duration 1.14; exponential p10 1.49, p50 1.26, p90 1.61, mean 1.19, stick
// mass 2.82. Without them (the half-order scheme the issue found): Coulomb stick mass 0.45, mean 0.10; exponential
// p10 0.75, p50 0.58, mean 0.78, so the checks below fail for it, and the test asserts that they do.
// Not asserted: the Coulomb quantiles (p50 within 1 se of the finest from 2 steps on: no error to fit; p10 and p90
// not monotone in the step, e.g. p90 +1.7e-3 at 8 steps, 8 se, against +1.1e-3 at 4) and the exponential p90
// without the crossings (0.92: it does not separate the schemes).
TEST_CASE("long: MC stick mass t1..t13 and slip-duration quantiles converge at first order in the step, both laws",
          "[pi][long]") {
  constexpr std::int64_t samples = 40000;
  const std::vector<int> levels{2, 4, 8, 16, 32};
  for (Law law : {Law::coulomb, Law::exponential})
    for (bool crossings : {true, false}) {
      const char* name = law == Law::coulomb ? "coulomb" : "exponential";
      CAPTURE(name, crossings);
      const std::vector<LevelRun> runs = order_runs(law, crossings, samples, levels);
      const std::vector<QuantityErrors> q = level_errors(runs);
      const std::vector<OrderFit> fit = fit_all(levels, q);
      print_orders(name, crossings, levels, q, fit);
      const double interval = marked_interval(law);
      print_phases(name, crossings, runs, levels, interval);
      if (crossings) check_early_instants(runs, samples);
      if (crossings && law == Law::coulomb) check_coulomb_quantiles(levels, interval, q);
      // 0 stick mass t13, 1 p10, 2 p50, 3 p90, 4 mean slip duration.
      const std::vector<std::size_t> asserted =
          law == Law::coulomb ? std::vector<std::size_t>{0, 4} : std::vector<std::size_t>{1, 2, 3, 4, 0};
      for (std::size_t k : asserted) {
        INFO(q[k].name << ": fitted order " << fit[k].order << ", chi2 " << fit[k].chi2);
        if (crossings) CHECK(fit[k].order >= 0.9);
        // The half-order scheme fails the same check (the exponential stick mass and p90 excepted, above).
        else if (k != 0 && k != 3)
          CHECK(fit[k].order < 0.9);
        else if (law == Law::coulomb)
          CHECK(fit[k].order < 0.9);
      }
    }
}

// The short twin for the sanitizer pass: the exponential law with the crossings, 10,000 samples, 2, 4, 8 steps
// per interval against 16; the mean and median slip duration (paired se 2-8e-5 and 1-3e-4).
TEST_CASE("MC slip-duration median and mean converge at first order in the step (exponential law, 2-16 steps)",
          "[pi]") {
  constexpr std::int64_t samples = 10000;
  const std::vector<int> levels{2, 4, 8, 16};
  const std::vector<LevelRun> runs = order_runs(Law::exponential, true, samples, levels);
  const std::vector<QuantityErrors> q = level_errors(runs);
  const std::vector<OrderFit> fit = fit_all(levels, q);
  print_orders("exponential-short", true, levels, q, fit);
  check_early_instants(runs, samples);
  for (std::size_t k : {std::size_t{2}, std::size_t{4}}) {
    INFO(q[k].name << ": fitted order " << fit[k].order << ", chi2 " << fit[k].chi2);
    CHECK(fit[k].order >= 0.9);
  }
}
