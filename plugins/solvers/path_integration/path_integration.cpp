// Solver `path_integration`: the response density of the single-DOF stick-slip model over one slip stage by
// numerical path integration (seed section 4.5, eqs 4.24-4.35, Figs 4.4, 4.5), for comparison with the Monte
// Carlo solver `stick_slip_monte_carlo` on the same grid and at the same marked instants (docs/stick-slip.md).
//
// The equations are the Monte Carlo solver's (its SdofSystem and deterministic reference cycle are compiled in):
// slip, eq 4.22, as the drift of a general 2-D path integration (engine/, docs/path-integration.md); stick,
// eq 4.21, as the stick line v = omega~ (entered at omega~ - e~, eq 4.10) that probability is dragged onto and
// moves along until x reaches x0 = f1 - c omega~ (eq 4.23). With Coulomb friction the slip drift is linear and
// the Gaussian transition density is exact (eqs 4.30-4.32, Van Loan); a speed-dependent law (exponential) takes
// the short-time Gaussian with the drift linearised along each mean path, found by sampling the drift.
//
// Starting field (Fig 4.4): at t0 = t1 - Delta all probability is stuck on the line at x0(mu1) - omega~ Delta
// and leaves exactly at t1 from (x0(mu1), omega~): a point for a deterministic mu1, a Gaussian along the line
// for a random one (mean and variance of the [random.static_friction] input).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <drillsim/sdk.hpp>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engines/path_integration/balance_table.hpp"
#include "engines/path_integration/grid.hpp"
#include "engines/path_integration/kernel_resolution.hpp"
#include "engines/path_integration/path_integrator.hpp"
#include "engines/path_integration/release_window.hpp"
#include "engines/path_integration/stuck_start.hpp"
#include "engines/stick_slip/reference_cycle.hpp"
#include "engines/stick_slip/sdof_system.hpp"
#include "sdof_slip.hpp"

namespace {

using drillsim::Status;
namespace pi = drillsim::path_integration;
namespace sdof = drillsim::sdof;

constexpr std::size_t marked_points = 14;   // t0..t13 (seed section 4.6)
constexpr std::size_t slip_intervals = 12;  // t1 = leave, t13 = entry (docs/stick-slip.md section 4)
constexpr const char* kinetic_role = "kinetic_friction";
constexpr const char* static_role = "static_friction";

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

/// Every digit (17 significant), for values written as text that programs read back as numbers.
std::string exact(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

/// Whether the law's kinetic coefficient moves with mu1 over the spread of the random static coefficient (mean +-
/// 2 sd), probed at sliding speeds from 0.01 to 100 (the law's own speed unit, rad/s for the bit).
bool kinetic_depends_on_static(const drillsim::FrictionLaw& friction, const drillsim::RandomInput& static_input) {
  const double mean = static_input.mean(0.0);
  const double spread = 2.0 * std::sqrt(std::max(static_input.variance(0.0), 0.0));
  if (!(spread > 0.0)) return false;
  const std::vector<double> speeds = {0.01, 0.1, 1.0, 10.0, 100.0};
  std::vector<double> low(speeds.size()), high(speeds.size());
  const std::vector<double> mu_low(speeds.size(), mean - spread), mu_high(speeds.size(), mean + spread);
  friction.kinetic({speeds.size(), speeds.data(), mu_low.data(), low.data(), nullptr});
  friction.kinetic({speeds.size(), speeds.data(), mu_high.data(), high.data(), nullptr});
  for (std::size_t i = 0; i < speeds.size(); ++i)
    if (std::abs(high[i] - low[i]) > 1e-9 * spread) return true;
  return false;
}

std::string indexed(const char* stem, std::size_t k) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%s_%02zu", stem, k);
  return buffer;
}

drillsim::Plot plot(std::string name, std::string title, std::string x_label, std::string y_label) {
  drillsim::Plot p;
  p.name = std::move(name);
  p.title = std::move(title);
  p.x_label = std::move(x_label);
  p.y_label = std::move(y_label);
  return p;
}

/// One output instant: a marked point or a requested time.
struct Output {
  std::string name;
  double time = 0.0;  // dimensionless absolute
};

/// The first-passage (slip-duration) distribution F(t): probability that has entered stick since the leave t1
/// (entered once: the run refuses to march past the first re-release), after every path-integration step.
/// Between steps F is taken linear in t: F is known only at the step instants, so a quantile carries an error of
/// order the step (the chord against the true curve), besides the path integration's own.
struct FirstPassage {
  std::vector<double> time, mass;
  void record(double t, double m) {
    time.push_back(t);
    mass.push_back(m);
  }
  /// The first t with F(t) = level on the piecewise-linear curve; NaN if it never reaches it.
  [[nodiscard]] double quantile(double level) const {
    for (std::size_t k = 1; k < time.size(); ++k)
      if (mass[k] >= level && mass[k] > mass[k - 1])
        return time[k - 1] + (level - mass[k - 1]) / (mass[k] - mass[k - 1]) * (time[k] - time[k - 1]);
    return std::numeric_limits<double>::quiet_NaN();
  }
  /// start + integral of 1 - F over the recorded times (trapezoids: exact for the piecewise-linear F).
  [[nodiscard]] double mean_after(double start) const {
    double mean = start;
    for (std::size_t k = 1; k < time.size(); ++k)
      mean += (time[k] - time[k - 1]) * (1.0 - 0.5 * (mass[k] + mass[k - 1]));
    return mean;
  }
};

/// What is written for one output instant.
struct Snapshot {
  std::vector<double> density, stick_line, marginal_x, marginal_v;
  double stick_mass = 0.0, outside = 0.0;
  pi::Gaussian moments;
};

class PathIntegration final : public drillsim::Solver {
 public:
  static drillsim::Schema schema() {
    using drillsim::integer;
    using drillsim::real;
    return {
        real("time_step", "s",
             "step of the deterministic reference cycle that fixes t0..t13 (the Monte Carlo solver's time_step, so "
             "both mark the same instants); stable for omega_n dt < 2")
            .above(0.0)
            .otherwise(0.006),
        integer("settle_periods", "most forcing periods to find the deterministic cycle")
            .at_least(20)
            .otherwise(std::int64_t{400}),
        real("x_min", "1", "density grid: lowest x = phi / 2 pi (seed: 1.0)").otherwise(1.0),
        real("x_max", "1", "density grid: highest x (seed: 3.5)").otherwise(3.5),
        integer("x_cells", "density grid cells along x (seed: 200)").at_least(1).otherwise(std::int64_t{200}),
        real("v_min", "1", "density grid: lowest dimensionless velocity x' (seed: -0.8)").otherwise(-0.8),
        real("v_max", "1", "density grid: highest x' (seed: 0.8)").otherwise(0.8),
        integer("v_cells", "density grid cells along x' (seed: 120)").at_least(1).otherwise(std::int64_t{120}),
        drillsim::reals("output_times", "s", "extra instants for densities, after the deterministic leave t1")
            .otherwise(std::vector<double>{}),
        integer("gauss_points", "Gauss-Legendre points per cell and axis (seed: 4)")
            .within(1, 8)
            .otherwise(std::int64_t{4}),
        real("truncation", "1", "transition kernel cut at this many standard deviations, Mahalanobis (seed: 4)")
            .within(2.0, 8.0)
            .otherwise(4.0),
        drillsim::boolean("moment_matched",
                          "widen the kernel so the truncated kernel keeps the exact covariance (removes a "
                          "-0.27 % variance bias per step at 4 sigma)")
            .otherwise(true),
        integer("substeps", "path-integration steps per marked interval (1 is exact for a linear slip law)")
            .within(1, 64)
            .otherwise(std::int64_t{1}),
        integer("release_substeps",
                "0: the first marked interval (t1 -> t2, from the leave point) like any other; n > 0: in n steps on "
                "a fine window grid around the leave point, handed to the main grid as point masses at t2. Right "
                "after the leave most paths return to the stick speed inside the first step (velocity-weakening "
                "law: 80-90 %) and the reversed friction (eq 4.8) pushes them back, which one step of the marked "
                "interval cannot resolve (docs/path-integration.md 6.1)")
            .within(0, 64)
            .otherwise(std::int64_t{0}),
        integer("release_x_cells", "cells along x of the release window grid (release_substeps > 0)")
            .at_least(1)
            .otherwise(std::int64_t{400}),
        integer("release_v_cells", "cells along x' of the release window grid (release_substeps > 0)")
            .at_least(1)
            .otherwise(std::int64_t{110}),
        integer("rk4_substeps", "RK4 sub-steps of the transition mean and linearised covariance per PI step")
            .within(1, 256)
            .otherwise(std::int64_t{8}),
        drillsim::boolean("stick_line_crossings",
                          "move the share exp(-2 d0 d1 / (G tau)) of each transition that touches the stick line "
                          "inside the step onto the line (Brownian bridge, docs/path-integration.md 2.1); off: only "
                          "probability beyond the line at the step's end is dragged onto it (seed Fig 4.5)")
            .otherwise(false),
        drillsim::boolean("reflection_pause",
                          "where the line cannot hold the bit, the reflected paths pause at the line for the time "
                          "the finite reversed friction takes to push them back, as the Monte Carlo solver's "
                          "reflection does (eqs 4.8, 4.21, docs/path-integration.md 6.2); off: the pure reflection")
            .otherwise(true),
        drillsim::boolean("reflection_drift",
                          "where the line cannot hold the bit, the reflected kernel is the exact transition of the "
                          "speed with its drift reflected at the line (with the pause), not the mirror image about "
                          "the line, which leaves out what the drift does to the paths that touch it (eqs 4.8, "
                          "4.21, 4.22, docs/path-integration.md 6.4)")
            .otherwise(true),
        real("first_passage_end", "s",
             "0: off; t > 0: march on to t after the leave t1 (past t13 if need be) and report the first-passage "
             "(slip-duration) distribution from the mass entered into stick after every step: pi.slip_duration_s "
             "p10, p50, p90 (and the mean if at most 1e-3 has not entered by then); refused if the distribution has "
             "not reached 0.9 by t or if entered mass would be released again before t (docs/path-integration.md "
             "6.6)")
            .at_least(0.0)
            .otherwise(0.0),
        real("max_outside", "1",
             "probability that may leave the grid (cumulative) before the run fails naming the bound to widen "
             "(1: never fails, e.g. for a grid that covers only the first marked points)")
            .within(0.0, 1.0)
            .otherwise(1e-3),
    };
  }

  static std::vector<drillsim::Slot> slots() {
    using drillsim::PluginKind;
    return {
        {"model", PluginKind::element_model, true, false, "one torsional DOF with a weight on bit (sdof_torsional)"},
        {"bit_rock", PluginKind::bit_rock_law, true, false, "cutting and friction torque (harmonic_cutting)"},
        {"friction", PluginKind::friction_law, true, false, "mu1, kinetic mu and stick tolerance (coulomb, ...)"},
        {"random",
         PluginKind::random_input,
         true,
         true,
         "kinetic_friction: white noise W(t) in slip (eq 4.22, required); static_friction: mu1 as a Gaussian "
         "random variable (eq 4.23, optional)",
         drillsim::RandomNature::any,
         {{"kinetic_friction", drillsim::RandomNature::process, true, "white noise W(t) in slip, eq 4.22"},
          {"static_friction", drillsim::RandomNature::variable, false, "mu1 as a Gaussian variable, eq 4.23"}}},
    };
  }

  explicit PathIntegration(const drillsim::ParameterSet& p) : p_(p) {
    spec_.x_min = p.real("x_min");
    spec_.x_max = p.real("x_max");
    spec_.x_cells = static_cast<std::size_t>(p.integer("x_cells"));
    spec_.v_min = p.real("v_min");
    spec_.v_max = p.real("v_max");
    spec_.v_cells = static_cast<std::size_t>(p.integer("v_cells"));
    spec_.order = static_cast<std::size_t>(p.integer("gauss_points"));
    if (!(spec_.x_max > spec_.x_min))
      throw std::invalid_argument("parameter 'x_max' = " + number(spec_.x_max) +
                                  " is not above 'x_min' = " + number(spec_.x_min) + " (rule: x_min < x_max)");
    if (!(spec_.v_max > spec_.v_min))
      throw std::invalid_argument("parameter 'v_max' = " + number(spec_.v_max) +
                                  " is not above 'v_min' = " + number(spec_.v_min) + " (rule: v_min < v_max)");
    for (double t : p.reals("output_times"))
      if (!(t >= 0.0) || !std::isfinite(t))
        throw std::invalid_argument("parameter 'output_times' holds " + number(t) +
                                    " (rule: finite times >= 0 s after the deterministic leave t1)");
  }

  Status validate(drillsim::StudyContext& context, drillsim::ConfigReport& report) noexcept override {
    const Status status = guarded(context, &report);
    if (!status) report.failed("", status);
    return Status::ok();
  }

  Status run(drillsim::StudyContext& context) noexcept override { return guarded(context, nullptr); }

 private:
  /// With a `check` report (dry run): everything up to the first path-integration step (the cycle, the grid, the
  /// starting field), its warnings into `check`.
  Status guarded(drillsim::StudyContext& context, drillsim::ConfigReport* check) noexcept {
    try {
      return run_study(context, check);
    } catch (const drillsim::ParameterError& error) {
      return Status::invalid_key(error.key(), error.what());
    } catch (const std::invalid_argument& error) {
      return Status::invalid(error.what());
    } catch (const std::exception& error) {
      return Status::failure(std::string("path_integration: ") + error.what());
    }
  }

  Status run_study(drillsim::StudyContext& context, drillsim::ConfigReport* check) {
    const bool dry = check != nullptr;
    auto* model = context.get<drillsim::ElementModel>("model");
    auto* bit = context.get<drillsim::BitRockLaw>("bit_rock");
    auto* friction = context.get<drillsim::FrictionLaw>("friction");
    if (model == nullptr || bit == nullptr || friction == nullptr)
      return Status::invalid("path_integration needs [model], [bit_rock] and [friction] tables");
    const drillsim::RandomInput* noise_input = nullptr;
    const drillsim::RandomInput* static_input = nullptr;
    for (const auto& [name, plugin] : context.components("random")) {
      auto* input = dynamic_cast<const drillsim::RandomInput*>(plugin);
      if (name == kinetic_role)
        noise_input = input;
      else if (name == static_role)
        static_input = input;
      else
        return Status::invalid("[random." + name + "] is not an input of path_integration (valid: random." +
                               kinetic_role + ", random." + static_role + ")");
    }
    if (noise_input == nullptr || !noise_input->is_process())
      return Status::invalid(
          "path_integration needs [random.kinetic_friction], a white-noise process (eq 4.22): "
          "path integration follows a diffusion, and without noise the density is a point");
    if (static_input != nullptr && static_input->is_process())
      return Status::invalid(
          "[random.static_friction] must be a random variable (e.g. gaussian): it is mu1 of one "
          "sample (eq 4.23)");
    if (static_input != nullptr && std::string(static_input->unit()) != "1")
      return Status::invalid(std::string("[random.static_friction] has unit '") + static_input->unit() +
                             "'; a friction coefficient is dimensionless (unit = \"1\")");
    const double nominal_static = static_input != nullptr ? static_input->mean(0.0) : friction->static_coefficient();
    const sdof::SdofSystem system(*model, *bit, *friction, nominal_static);
    auto& results = context.results();
    // A random mu1 reaches the PI only through the starting field and the release threshold (eq 4.23); the slip
    // stage runs with the nominal mu1. A law whose kinetic branch depends on mu1 (the exponential law, eq 3.8:
    // mu = mu2 + (mu1 - mu2) e^{-gamma |u|}) gives every Monte Carlo sample its own slip friction, which a 2-D
    // density of (x, x') cannot carry (docs/path-integration.md 6.5: t2..t13 std x 7-39 standard errors off).
    if (dry && static_input != nullptr && kinetic_depends_on_static(*friction, *static_input)) {
      const std::string message =
          "[random.static_friction] with a friction law whose kinetic coefficient depends on mu1 (e.g. "
          "exponential, eq 3.8): the path integration slips with the nominal mu1 " +
          number(nominal_static) +
          " and carries the random mu1 only in the starting field, so the slip-stage density is not the Monte "
          "Carlo's (docs/path-integration.md 6.5)";
      check->warning_at("random.static_friction", "plugin", message);
    }

    const double dt_seconds = p_.real("time_step");
    const double dt = dt_seconds * system.natural_frequency;
    if (!(dt < 2.0))
      return Status::invalid("parameter 'time_step' = " + number(dt_seconds) +
                             " s is at or above the central-difference stability limit 2 / omega_n = " +
                             number(2.0 / system.natural_frequency) + " s of the reference cycle");

    // Noise intensity G = 2 pi S0 of eq 4.35 in eq 4.22's units: from any white-noise plugin through
    // variance(dt) dt (= 2 pi S0, independent of dt for white noise), scaled like the Monte Carlo solver
    // scales its draws (a torque in N m: divided by 2 pi K, with t = t~ / omega_n).
    const std::string unit = noise_input->unit();
    double scale = 1.0, step_unit = 1.0;
    if (unit == "N m") {
      scale = 1.0 / system.torque_scale;
      step_unit = system.time_scale;  // one dimensionless time unit in s
    } else if (unit != "1") {
      return Status::invalid("[random.kinetic_friction] has unit '" + unit +
                             "'; use \"1\" for the dimensionless W(t) of eq 4.22 or \"N m\" for a bit torque");
    }
    const double g_coarse = noise_input->variance(1e-2 * step_unit) * 1e-2 * step_unit;
    const double g_fine = noise_input->variance(1e-4 * step_unit) * 1e-4 * step_unit;
    if (!(std::abs(g_coarse - g_fine) <= 1e-9 * std::abs(g_coarse)) || !std::isfinite(g_coarse))
      return Status::invalid("[random.kinetic_friction] is not white: variance(dt) dt changes with dt (" +
                             number(g_coarse) + " at dt = 0.01, " + number(g_fine) +
                             " at 1e-4); path integration needs a Markov (x, x') state, i.e. white noise");
    // E[W(t~) W(t~ + s~)] = G~ delta(s~): a torque of intensity G in N^2 m^2 s gives G~ = G omega_n / (2 pi K)^2.
    const double G = g_coarse * scale * scale / step_unit;
    const double noise_mean = noise_input->mean(1e-2 * step_unit) * scale;
    if (!(G > 0.0))
      return Status::invalid(
          "[random.kinetic_friction] has S0 = 0: path integration needs a positive noise "
          "intensity (run the Monte Carlo solver for the deterministic cycle)");

    for (const auto& [name, value] : model->derived_quantities()) results.scalar(name, value);
    for (const auto& [name, value] : system.summary()) results.scalar(name, value);
    results.scalar("pi.noise_intensity", G);
    results.scalar("pi.S0", G / (2.0 * 3.14159265358979323846));

    // The deterministic cycle and its marked instants (the same search as the Monte Carlo solver's).
    sdof::CycleSearch search;
    search.dt = dt;
    search.max_periods = static_cast<std::size_t>(p_.integer("settle_periods"));
    // The search integrates up to settle_periods forcing periods of one sample: a step (or a rotary speed) off by
    // many orders of magnitude would make it run for ever instead of failing.
    const double search_steps = static_cast<double>(search.max_periods) * system.forcing_period() / dt;
    if (!(search_steps <= 1e9))
      return Status::invalid_key("time_step", "the deterministic cycle search needs up to " + number(search_steps) +
                                                  " steps of " + number(dt_seconds) + " s (settle_periods x the " +
                                                  "forcing period " +
                                                  number(system.forcing_period() * system.time_scale) +
                                                  " s; rule: at most 1e9): check time_step and the rotary speed");
    context.progress("deterministic cycle", 0.0);
    const sdof::ReferenceCycle cycle = sdof::find_reference_cycle(system, search);
    if (!cycle.has_stick)
      return Status::invalid("the deterministic motion has no stick-slip cycle (no stick in the second half of " +
                             std::to_string(cycle.simulated_periods) +
                             " forcing periods), so there is no slip stage to integrate; the Monte Carlo solver "
                             "covers pure slip");
    if (cycle.multiplicity == 0)
      context.warn("the deterministic stick-slip motion did not become periodic within " +
                   std::to_string(cycle.simulated_periods) + " forcing periods: the marked points use its last cycle");
    const double delta = cycle.slip_duration / static_cast<double>(slip_intervals);
    const double t1 = cycle.leave_time, t0 = t1 - delta;
    results.scalar("pi.leave_time", t1);
    results.scalar("pi.slip_duration", cycle.slip_duration);
    results.scalar("pi.marked_interval", delta);

    // Starting field (eq 4.23, Fig 4.4).
    const double x0 = system.leave_position(system.f_s);
    double x0_std = 0.0;
    if (static_input != nullptr) {
      const double mu_std = std::sqrt(std::max(static_input->variance(0.0), 0.0));
      std::vector<double> mu = {nominal_static, nominal_static + 1.0}, torque(2), capacity(2), zero(2, 0.0);
      const std::vector<std::uint8_t> stuck(2, 1);
      sdof::TorqueScratch scratch;
      DRILLSIM_TRY(
          system.torque({2, t0, zero.data(), stuck.data(), mu.data(), torque.data(), capacity.data()}, scratch));
      x0_std = std::abs(capacity[1] - capacity[0]) * mu_std;  // x0 is linear in mu1 (f_s = W r_b mu1 / 2 pi K)
    }
    results.scalar("pi.leave_x", x0);
    results.scalar("pi.leave_x_std", x0_std);
    const pi::Grid grid(spec_);
    const double truncation = p_.real("truncation");
    if (x0 - truncation * x0_std < spec_.x_min || x0 + truncation * x0_std > spec_.x_max ||
        !(system.stick_speed > spec_.v_min && system.stick_speed <= spec_.v_max)) {
      return Status::invalid("the grid x in [" + number(spec_.x_min) + ", " + number(spec_.x_max) +
                             "] (x_min, x_max), "
                             "x' in (" +
                             number(spec_.v_min) + ", " + number(spec_.v_max) +
                             "] (v_min, v_max) does not "
                             "contain the starting field: leave point x0 = " +
                             number(x0) + " +- " + number(truncation) + " x " + number(x0_std) +
                             " on the stick line x' = " + number(system.stick_speed));
    }
    const double spacing = grid.dx() / static_cast<double>(grid.order());
    if (x0_std > 0.0 && x0_std < spacing)
      return Status::invalid("the starting spread of x0 (std " + number(x0_std) + ") is below the x node spacing " +
                             number(spacing) + "; raise x_cells or make mu1 deterministic");

    pi::StickLine line;
    line.velocity = system.stick_speed;
    line.entry_velocity = system.stick_speed - system.tolerance;  // eq 4.10: stick is entered at |u| = e~
    // Probability dragged back onto the line near the leave point slips on (it left stick there: eq 4.21 no
    // longer holds); the lowest threshold in the starting field keeps a random mu1's samples from re-sticking.
    line.release_position = x0 - truncation * x0_std;
    std::vector<pi::StuckMass> start;
    if (x0_std == 0.0) {
      start.push_back({x0 - system.stick_speed * delta, 1.0, x0});
    } else {
      start = pi::gaussian_stuck_start(grid, x0, x0_std, truncation, system.stick_speed * delta);
    }

    // One step's x-kernel against the x nodes (docs/path-integration.md 8.1), in eq 4.22's units: x'' + c x' + x.
    const auto substeps = static_cast<std::size_t>(p_.integer("substeps"));
    const double tau = delta / static_cast<double>(substeps);
    const pi::KernelResolution resolution =
        pi::x_kernel_resolution(G, tau, 1.0, system.c, grid.x(), grid.order(), grid.dx(), spec_.x_max - spec_.x_min);
    if (resolution.ratio < pi::refuse_ratio)
      return Status::invalid_key("substeps", pi::describe(resolution, "step (marked interval / substeps)", "x_cells"));
    if (dry && resolution.ratio < pi::warn_ratio)
      check->warning("substeps", pi::describe(resolution, "step (marked interval / substeps)", "x_cells") +
                                     " (an error above the step's bias is likely)");
    // The partial steps to output_times between the step instants t0 + k tau, held to the same rule.
    DRILLSIM_TRY(check_partial_steps(G, system.c, grid, tau, t0, t1, system.time_scale, dry ? check : nullptr));
    if (p_.integer("release_substeps") > 0)
      for (double requested_time : p_.reals("output_times"))
        if (requested_time / system.time_scale < delta)
          return Status::invalid_key(
              "output_times", "an output time inside the first marked interval (" + number(requested_time) + " s < " +
                                  number(delta * system.time_scale) + " s) cannot be taken with release_substeps > 0");
    if (dry) return Status::ok();
    results.scalar("pi.x_kernel_sd_over_node_gap", resolution.ratio);
    const pi::SdofSlip slip(system, G, noise_mean);
    pi::Options options;
    options.truncation = truncation;
    options.moment_matched = p_.boolean("moment_matched");
    options.rk4_substeps = static_cast<std::size_t>(p_.integer("rk4_substeps"));
    options.bridge_crossings = p_.boolean("stick_line_crossings");
    // Where the rock cannot hold the bit (eq 4.21) a path that reaches the stick speed slips through and is pushed
    // back by the reversed friction (eq 4.8), as the Monte Carlo solver integrates it: reflected, not re-released.
    options.reflect_unheld = true;
    // The finite reversed friction's pause at the line (eqs 4.8, 4.21; the Monte Carlo's reflect_at_zero).
    if (p_.boolean("reflection_pause"))
      options.reflection_pause = [&slip](double x, double time) { return slip.reflection_pause(x, time); };
    results.scalar("pi.reflection_pause", p_.boolean("reflection_pause") ? 1.0 : 0.0);
    options.reflection_drift = p_.boolean("reflection_drift");
    results.scalar("pi.reflection_drift", options.reflection_drift ? 1.0 : 0.0);
    // mu / b at the leave point (x0, t1): the share of a reflected path's push that its pause costs.
    results.scalar("pi.reflection_pause_kappa_at_leave", slip.reflection_pause(x0, t1));
    results.scalar("pi.stick_line_crossings", options.bridge_crossings ? 1.0 : 0.0);
    const pi::ParallelFor parallel = [&context](std::size_t count,
                                                const std::function<void(std::size_t, std::size_t)>& body) {
      context.parallel_for(count, body);
    };
    pi::PathIntegrator integrator(slip, grid, line, options, parallel);
    integrator.start_stuck(start, t0);

    // The first marked interval on a fine window around the leave point (release_substeps, the engine's rule:
    // engines/path_integration/release_window.hpp), from the one-step moments at t2 on the main grid.
    pi::ReleaseWindowSpec release;
    release.substeps = static_cast<std::size_t>(p_.integer("release_substeps"));
    release.x_cells = static_cast<std::size_t>(p_.integer("release_x_cells"));
    release.v_cells = static_cast<std::size_t>(p_.integer("release_v_cells"));
    std::optional<pi::Grid> window;
    if (release.substeps > 0) {
      const pi::GridSpec fine =
          pi::release_window_grid(integrator, 1, delta, x0 - truncation * x0_std, x0 + truncation * x0_std, release);
      window.emplace(fine);
      // The window's sub-step kernel against its x nodes, by the main grid's rule (docs/path-integration.md 8.1).
      const pi::KernelResolution fine_resolution =
          pi::release_window_resolution(fine, G, delta, release.substeps, 1.0, system.c);
      results.scalar("pi.release_x_kernel_sd_over_node_gap", fine_resolution.ratio);
      if (fine_resolution.ratio < pi::refuse_ratio)
        return Status::invalid_key("release_x_cells", pi::describe(fine_resolution,
                                                                   "release sub-step (marked interval / "
                                                                   "release_substeps)",
                                                                   "release_x_cells"));
      if (fine_resolution.ratio < pi::warn_ratio)
        context.warn(
            "release_x_cells: " +
            pi::describe(fine_resolution, "release sub-step (marked interval / release_substeps)", "release_x_cells") +
            " (an error above the step's bias is likely)");
      results.scalar("pi.release_window_x_min", fine.x_min);
      results.scalar("pi.release_window_x_max", fine.x_max);
      results.scalar("pi.release_window_v_min", fine.v_min);
    }

    // Output instants in time order.
    std::vector<Output> outputs;
    for (std::size_t k = 0; k < marked_points; ++k)
      outputs.push_back({indexed("point", k), t1 + (static_cast<double>(k) - 1.0) * delta});
    const auto& requested = p_.reals("output_times");
    for (std::size_t k = 0; k < requested.size(); ++k)
      outputs.push_back({indexed("time", k), t1 + requested[k] / system.time_scale});
    std::vector<std::size_t> order(outputs.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return outputs[a].time < outputs[b].time; });

    std::vector<Snapshot> snapshots(outputs.size());
    drillsim::Table balance = pi::balance_table("1");
    const double max_outside = p_.real("max_outside");
    double worst_step_outflow = 0.0;
    std::size_t step_count = 0;
    double worst_step = 0.0, worst_total = 0.0;
    bool all_linear = true;
    double resolution_x = std::numeric_limits<double>::infinity(), resolution_v = resolution_x;
    auto take = [&](const pi::PathIntegrator& state, Snapshot& snap) {
      snap.density = state.density_map();
      snap.stick_line = state.line_marginal();
      snap.marginal_x = state.x_marginal();
      snap.marginal_v = state.v_marginal();
      snap.stick_mass = state.line_total();
      snap.outside = state.outflow();
      snap.moments = state.total_moments();
    };
    // First passage (slip duration): the curve F(t) of the mass that has entered stick since the leave t1.
    const double passage_seconds = p_.real("first_passage_end");
    const bool passage = passage_seconds > 0.0;
    const double passage_end = t1 + passage_seconds / system.time_scale;
    FirstPassage curve;
    double re_released = 0.0;                   // entered after t1 and released again (counted once in F)
    constexpr double passage_tolerance = 1e-6;  // the most of it that may be re-released (and might enter twice)
    curve.record(t1, 0.0);                      // at t1 everything leaves: nothing has entered yet
    const double end_time = std::max(outputs[order.back()].time, passage ? passage_end : t0);
    std::size_t next = 0;
    auto still_marching = [&] { return next < order.size() || (passage && integrator.time() < end_time - 1e-9 * tau); };
    std::size_t window_fallbacks = 0;  // the release window's (Options::reflection_drift)
    // t0 itself.
    while (next < order.size() && outputs[order[next]].time <= t0 + 1e-12 * delta)
      take(integrator, snapshots[order[next++]]);
    while (still_marching()) {
      if (context.stop_requested()) return Status::error(drillsim::StatusCode::cancelled, "path_integration: stopped");
      const double t_now = integrator.time();
      double t_next = t_now + tau;
      // Requested instants inside this step: a partial step from a copy (exact for a linear slip law).
      while (next < order.size() && outputs[order[next]].time < t_next - 1e-9 * tau) {
        const double target = outputs[order[next]].time;
        if (target - t_now > 1e-12 * tau) {
          pi::PathIntegrator copy = integrator;
          copy.step(target - t_now);
          take(copy, snapshots[order[next]]);
        } else {
          take(integrator, snapshots[order[next]]);
        }
        ++next;
      }
      if (!still_marching()) break;
      if (window && std::abs(t_now - t1) <= 1e-9 * delta) {
        // t1 -> t2 in release_substeps steps on the window grid, then its state as point masses on the main grid.
        const pi::ReleaseWindowReport released = pi::step_on_release_window(
            integrator, slip, *window, options, parallel, release.substeps, delta,
            [&](const pi::PathIntegrator& fine) { curve.record(fine.time(), stuck_total(fine.stuck())); });
        window_fallbacks = released.reflection_fallbacks;
        results.scalar("pi.release_window_outflow", released.outflow);
        if (released.outflow > pi::release_window_max_outflow)
          return Status::invalid_key("release_x_cells", "the release window lost " + number(released.outflow) +
                                                            " of the probability (rule: at most " +
                                                            number(pi::release_window_max_outflow) + ")");
        continue;
      }
      const double outflow_before = integrator.outflow();
      // Mass that entered stick after t1 and is released in this step has passed once: it stays counted in F(t)
      // (re_released), and whatever of it enters again would be counted twice, so at most passage_tolerance of it
      // may be re-released before first_passage_end.
      if (passage && t_now > t1 + 1e-9 * delta) {
        re_released += releasing_mass(integrator, t_next - t_now);
        if (re_released > passage_tolerance && t_now < passage_end - 1e-9 * tau)
          return Status::invalid_key(
              "first_passage_end",
              "probability " + number(re_released) + " that entered stick after the leave is released again by t = " +
                  number((t_next - t1) * system.time_scale) + " s after t1, before first_passage_end = " +
                  number(passage_seconds) + " s (rule: at most " + number(passage_tolerance) +
                  " released again, else its second entries would count twice: first_passage_end at most " +
                  number((t_now - t1) * system.time_scale) + " s)");
      }
      const pi::StepReport report = integrator.step(t_next - t_now);
      if (t_now >= t1 - 1e-9 * delta) curve.record(integrator.time(), stuck_total(integrator.stuck()) + re_released);
      ++step_count;
      pi::add_balance_row(balance, step_count, report.time, report, report.outflow - outflow_before);
      worst_step_outflow = std::max(worst_step_outflow, report.outflow - outflow_before);
      if (max_outside < 1.0 && report.outflow > max_outside)
        return left_grid(report, t1, delta, system.time_scale, max_outside);
      worst_step = std::max(worst_step, report.step_error);
      worst_total = std::max(worst_total, std::abs(report.total - 1.0));
      all_linear = all_linear && report.linear;
      if (report.linear && report.sources > 1) {
        resolution_x = std::min(resolution_x, report.sigma_x_per_node);
        resolution_v = std::min(resolution_v, report.sigma_v_per_node);
      }
      while (next < order.size() && outputs[order[next]].time <= integrator.time() + 1e-9 * tau)
        take(integrator, snapshots[order[next++]]);
      context.progress("path integration", std::min(1.0, (integrator.time() - t0) / (end_time - t0)));
    }

    results.scalar("pi.steps", static_cast<double>(step_count));
    results.scalar("pi.linear", all_linear ? 1.0 : 0.0);
    results.scalar("pi.max_step_error", worst_step);
    results.scalar("pi.max_total_error", worst_total);
    results.scalar("pi.outside_total", integrator.outflow());
    results.scalar("pi.max_step_outflow", worst_step_outflow);
    results.scalar("pi.unresolved", integrator.balance().unresolved);
    // Reflected (source, column) pairs outside the drift-aware kernel's formula, given the mirror image instead.
    const std::size_t fallbacks = integrator.reflection_fallbacks() + window_fallbacks;
    results.scalar("pi.reflection_drift_fallbacks", static_cast<double>(fallbacks));
    if (fallbacks > 0)
      context.warn("the drift-aware reflected kernel did not hold for " + std::to_string(fallbacks) +
                   " reflected transitions (a pause mu / b >= 1): the mirror image about the line was used there "
                   "(docs/path-integration.md 6.4)");
    for (std::size_t side = 0; side < pi::bound_count; ++side)
      results.scalar(std::string("pi.outflow_") + pi::bound_names[side],
                     integrator.outflow(static_cast<pi::Bound>(side)));
    if (std::isfinite(resolution_x)) {
      results.scalar("pi.sigma_x_per_node", resolution_x);
      results.scalar("pi.sigma_v_per_node", resolution_v);
      if (resolution_x < 0.5 || resolution_v < 0.5)
        context.warn("the one-step transition is narrower than half the node spacing (sigma_x / spacing = " +
                     number(resolution_x) + ", sigma_v|x / spacing = " + number(resolution_v) +
                     "): refine the grid or lengthen the step (substeps)");
    }
    results.table(std::move(balance));
    report(grid, system, outputs, snapshots, results);
    if (passage) {
      DRILLSIM_TRY(report_first_passage(curve, re_released, t1, system.time_scale, results));
    }
    return Status::ok();
  }

  /// Stuck probability: after t1 every stuck mass entered the line once since the leave.
  static double stuck_total(const std::vector<pi::StuckMass>& stuck) {
    double total = 0.0;
    for (const pi::StuckMass& s : stuck) total += s.mass;
    return total;
  }

  /// Stuck mass a step of tau releases (it reaches its release position: the engine's rule).
  static double releasing_mass(const pi::PathIntegrator& state, double tau) {
    const pi::StickLine& line = *state.stick_line();
    double released = 0.0;
    for (const pi::StuckMass& s : state.stuck()) {
      const double release = std::isnan(s.release) ? line.release_position : s.release;
      if (s.x + line.velocity * tau >= release - 1e-12 * std::max(1.0, std::abs(release))) released += s.mass;
    }
    return released;
  }

  /// pi.slip_duration_s.p10/p50/p90 (s after t1) from the curve linear between steps, and the mean only when the
  /// curve has reached 1 - 1e-3; a quantile the curve does not reach by first_passage_end is refused.
  static Status report_first_passage(const FirstPassage& curve, double re_released, double t1, double time_scale,
                                     drillsim::ResultSink& results) {
    const double reached = curve.mass.back();
    // The curve runs to first_passage_end or t13, whichever is later.
    const double end_seconds = (curve.time.back() - t1) * time_scale;
    results.scalar("pi.slip_duration_s.entered", reached);
    results.scalar("pi.slip_duration_s.end", end_seconds);
    results.scalar("pi.slip_duration_s.steps", static_cast<double>(curve.time.size() - 1));
    results.scalar("pi.slip_duration_s.re_released", re_released);
    for (const auto& [name, level] : {std::pair<const char*, double>{"p10", 0.1}, {"p50", 0.5}, {"p90", 0.9}}) {
      const double t = curve.quantile(level);
      if (!std::isfinite(t))
        return Status::invalid_key("first_passage_end", "the first-passage distribution reaches only " +
                                                            number(reached) + " by " + number(end_seconds) +
                                                            " s after the leave t1, below the " + name + " level " +
                                                            number(level) + ": lengthen first_passage_end");
      results.scalar(std::string("pi.slip_duration_s.") + name, (t - t1) * time_scale);
    }
    // The mean is the integral of 1 - F (exact for F linear between steps); with mass not entered it is truncated.
    if (1.0 - reached <= 1e-3) results.scalar("pi.slip_duration_s.mean", (curve.mean_after(t1) - t1) * time_scale);
    return Status::ok();
  }

  /// A requested output instant between two step instants is reached by a partial step (a copy of the state
  /// stepped by tau_p < tau), whose x-kernel is narrower than a full step's (~ tau_p^1.5): refused below
  /// refuse_ratio, warned (in `check`) below warn_ratio, at `output_times` (docs/path-integration.md 8.1).
  /// Refused rather than sub-stepped: more, shorter steps would narrow the kernel further.
  Status check_partial_steps(double G, double damping, const pi::Grid& grid, double tau, double t0, double t1,
                             double time_scale, drillsim::ConfigReport* check) const {
    const auto& requested = p_.reals("output_times");
    for (std::size_t k = 0; k < requested.size(); ++k) {
      const double partial = pi::partial_step(t1 + requested[k] / time_scale, t0, tau);
      if (partial == 0.0) continue;
      pi::KernelResolution r = pi::x_kernel_resolution(G, partial, 1.0, damping, grid.x(), grid.order(), grid.dx(),
                                                       spec_.x_max - spec_.x_min);
      if (r.ratio >= pi::warn_ratio) continue;
      r.tau_needed *= time_scale;  // in s, as output_times
      const std::string message = "output_times[" + std::to_string(k) + "] = " + number(requested[k]) + " s lies " +
                                  number(partial * time_scale) + " s after a step instant (steps of " +
                                  number(tau * time_scale) + " s from t1): the partial step to it: " +
                                  pi::describe(r, "partial step (s after the step instant before it)", "x_cells");
      if (r.ratio < pi::refuse_ratio) return Status::invalid_key("output_times", message);
      if (check != nullptr) check->warning("output_times", message + " (an error above the step's bias is likely)");
    }
    return Status::ok();
  }

  /// The run fails (exit 3) when more than `max_outside` has left the grid: the density would be normalised
  /// by probability that is no longer integrated (issue: no silent wrong answers).
  Status left_grid(const pi::StepReport& report, double t1, double delta, double time_scale, double limit) const {
    std::size_t side = 0;
    for (std::size_t b = 1; b < pi::bound_count; ++b)
      if (report.outflow_by_bound[b] > report.outflow_by_bound[side]) side = b;
    const double after = (report.time - t1) / delta + 1.0;  // in marked intervals: point k is at k
    if (report.unresolved >= report.outflow_by_bound[side]) {
      std::ostringstream message;
      message << "path_integration: probability " << number(report.outflow)
              << " is lost by t = " << number((report.time - t1) * time_scale) << " s after the leave t1 (marked point "
              << number(after) << "), above 'max_outside' = " << number(limit) << "; most of it ("
              << number(report.unresolved)
              << ") inside the grid, from transition kernels narrower than the node spacing that fall between the "
                 "nodes: raise 'x_cells' (or 'gauss_points'), or lower 'substeps'";
      return Status::error(drillsim::StatusCode::diverged, message.str());
    }
    const double bound = side == 0 ? spec_.x_min : side == 1 ? spec_.x_max : side == 2 ? spec_.v_min : spec_.v_max;
    std::ostringstream message;
    message << "path_integration: probability " << number(report.outflow)
            << " has left the grid by t = " << number((report.time - t1) * time_scale)
            << " s after the leave t1 (marked point " << number(after) << "), above 'max_outside' = " << number(limit)
            << "; most of it (" << number(report.outflow_by_bound[side]) << ") through '" << pi::bound_names[side]
            << "' = " << number(bound) << ": widen '" << pi::bound_names[side] << "'";
    if (side >= 2)
      message << " (or check that the step resolves the kernel: sigma_v of one step against the v node spacing)";
    return Status::error(drillsim::StatusCode::diverged, message.str());
  }

  void report(const pi::Grid& grid, const sdof::SdofSystem& system, const std::vector<Output>& outputs,
              const std::vector<Snapshot>& snapshots, drillsim::ResultSink& results) const {
    const std::vector<double> xs = grid.x_centres(), vs = grid.v_centres();
    const std::size_t nx = spec_.x_cells, nv = spec_.v_cells;
    results.array({"pi/x", "1", "cell centres along x = phi / 2 pi", {xs.size()}, {"x"}, xs, {}});
    results.array({"pi/v", "1", "cell centres along x'", {vs.size()}, {"v"}, vs, {}});
    drillsim::Table marginal_x{"pi/marginal_x", "marginal density of x, stick line included", {{"x", "1", xs}}};
    drillsim::Table marginal_v{"pi/marginal_v", "marginal density of x' of the slipping part", {{"v", "1", vs}}};
    drillsim::Table table{"pi/marked_points",
                          "path-integration statistics at the marked instants and output times",
                          {{"index", "1", {}},
                           {"t", "1", {}},
                           {"t_s", "s", {}},
                           {"stick_mass", "1", {}},
                           {"outside", "1", {}},
                           {"mean_x", "1", {}},
                           {"std_x", "1", {}},
                           {"mean_v", "1", {}},
                           {"std_v", "1", {}}}};
    for (std::size_t r = 0; r < outputs.size(); ++r) {
      const Snapshot& s = snapshots[r];
      const std::string& name = outputs[r].name;
      results.array({"pi/density/" + name,
                     "1",
                     "joint density of (x, x') of the slipping part, normalised by all probability",
                     {nv, nx},
                     {"v", "x"},
                     s.density,
                     // The instant in the seed's dimensionless time and in seconds: numbers with units in results.h5,
                     // as the Monte Carlo's densities have them.
                     {{"time", exact(outputs[r].time)},
                      {"time_unit", "1"},
                      {"time_s", exact(outputs[r].time * system.time_scale)},
                      {"time_s_unit", "s"}}});
      results.array({"pi/stick_line/" + name,
                     "1",
                     "density along x of the probability on the stick line",
                     {nx},
                     {"x"},
                     s.stick_line,
                     {}});
      marginal_x.columns.push_back({name, "1", s.marginal_x});
      marginal_v.columns.push_back({name, "1", s.marginal_v});
      const double row[] = {static_cast<double>(r),
                            outputs[r].time,
                            outputs[r].time * system.time_scale,
                            s.stick_mass,
                            s.outside,
                            s.moments.mean_x,
                            std::sqrt(std::max(s.moments.var_x, 0.0)),
                            s.moments.mean_v,
                            std::sqrt(std::max(s.moments.var_v, 0.0))};
      for (std::size_t c = 0; c < 9; ++c) table.columns[c].values.push_back(row[c]);
      results.scalar("pi.stick_mass." + name, s.stick_mass);
      results.scalar("pi.outside." + name, s.outside);
      drillsim::Plot map =
          plot("pi/density_" + name, "path-integration density at " + name, "x = phi / 2 pi (1)", "x' (1)");
      map.map_array = "pi/density/" + name;
      map.x_array = "pi/x";
      map.y_array = "pi/v";
      map.colour_label = "density (1)";
      map.notes = {"stick mass = " + number(s.stick_mass)};
      results.plot(std::move(map));
    }
    // All marked densities in one map, the seed's picture of the evolution (Figs 4.7, 4.8).
    std::vector<double> evolution(nv * nx, 0.0);
    for (std::size_t r = 0; r < marked_points && r < snapshots.size(); ++r)
      for (std::size_t i = 0; i < evolution.size(); ++i) evolution[i] += snapshots[r].density[i];
    results.array({"pi/density/evolution",
                   "1",
                   "sum of the slipping densities at t0..t13 (Figs 4.7, 4.8)",
                   {nv, nx},
                   {"v", "x"},
                   std::move(evolution),
                   {}});
    drillsim::Plot evolution_map =
        plot("pi/density_evolution", "path-integration density evolution, t0..t13", "x = phi / 2 pi (1)", "x' (1)");
    evolution_map.map_array = "pi/density/evolution";
    evolution_map.x_array = "pi/x";
    evolution_map.y_array = "pi/v";
    evolution_map.colour_label = "density (1)";
    results.plot(std::move(evolution_map));
    results.table(std::move(marginal_x));
    results.table(std::move(marginal_v));
    results.table(std::move(table));
    const std::string last = indexed("point", marked_points - 1);
    drillsim::Plot marginal = plot("pi/marginal_x_" + last, "marginal density of x at " + last + " (Fig 4.11)",
                                   "x = phi / 2 pi (1)", "density (1)");
    marginal.series = {{"pi/marginal_x", "x", last, "", "path integration", drillsim::SeriesStyle::steps}};
    results.plot(std::move(marginal));
    drillsim::Plot balance =
        plot("pi/balance", "probability balance of the path integration", "t (1)", "probability (1)");
    balance.series = {{"pi/balance", "t", "density", "", "slipping density", drillsim::SeriesStyle::line},
                      {"pi/balance", "t", "stick", "", "stuck", drillsim::SeriesStyle::line},
                      {"pi/balance", "t", "total", "", "total", drillsim::SeriesStyle::points}};
    results.plot(std::move(balance));
  }

  drillsim::ParameterSet p_;
  pi::GridSpec spec_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(PathIntegration, "path_integration", "1.0.0",
                       "path integration of the single-DOF stick-slip density over one slip stage (seed ch. 4)")
