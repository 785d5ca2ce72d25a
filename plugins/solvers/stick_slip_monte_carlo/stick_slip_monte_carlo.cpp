// Solver `stick_slip_monte_carlo`: Monte Carlo simulation of the single-DOF bit stick-slip model with random
// friction (seed chapter 4; docs/stick-slip.md): stick (eq 4.21) and slip (eq 4.22) integrated by central
// differences with the white-noise samples of eq 4.39, stick/slip transitions located inside the step, the
// static coefficient mu1 deterministic or random per sample (eq 4.23, Fig 4.4).
//
// Per sample it records the state at the marked instants t0..t13 of the deterministic cycle's slip stage and at
// requested times, and the instants of every leave and entry (up to a maximum count); from these it reports the
// densities on the path-integration grid (Figs 4.7-4.11), the stick-slip period (Fig 4.12), the slip duration
// (first-passage time, Fig 4.13) and R = stick duration / period (eq 4.40, Figs 4.17-4.24). Optionally it stops
// adaptively (drillsim/adaptive_sampling.hpp) on the per-sample cycle statistics.
#include <algorithm>
#include <cmath>
#include <drillsim/adaptive_sampling.hpp>
#include <drillsim/phase_density.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <drillsim/stick_slip.hpp>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engines/stick_slip/block_simulation.hpp"
#include "engines/stick_slip/reference_cycle.hpp"
#include "engines/stick_slip/reference_cycle_report.hpp"
#include "engines/stick_slip/sdof_system.hpp"

namespace {

using drillsim::Status;
namespace sdof = drillsim::sdof;
namespace stick_slip = drillsim::stick_slip;

constexpr double two_pi = 6.283185307179586476925286766559;
constexpr std::size_t marked_points = 14;   // t0..t13 (seed section 4.6)
constexpr std::size_t slip_intervals = 12;  // t1 = leave, t13 = entry
constexpr std::size_t sub_block = 512;      // samples integrated together (cache-sized state)
constexpr const char* kinetic_role = "kinetic_friction";
constexpr const char* static_role = "static_friction";

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::string indexed(const std::string& stem, std::size_t k) { return stem + (k < 10 ? "_0" : "_") + std::to_string(k); }

drillsim::Plot make_plot(std::string name, std::string title, std::string x_label, std::string y_label) {
  drillsim::Plot plot;
  plot.name = std::move(name);
  plot.title = std::move(title);
  plot.x_label = std::move(x_label);
  plot.y_label = std::move(y_label);
  return plot;
}

/// Where a sample's outputs sit in its row of the map_samples buffer.
struct Layout {
  std::size_t records = 0, log_capacity = 0;
  [[nodiscard]] std::size_t record(std::size_t r) const { return 3 * r; }  // x, v, sticking
  [[nodiscard]] std::size_t static_coefficient() const { return 3 * records; }
  [[nodiscard]] std::size_t initially_sticking() const { return 3 * records + 1; }
  [[nodiscard]] std::size_t transitions() const { return 3 * records + 2; }
  [[nodiscard]] std::size_t limit_hits() const { return 3 * records + 3; }
  [[nodiscard]] std::size_t bridge_entries() const { return 3 * records + 4; }
  [[nodiscard]] std::size_t severity() const { return 3 * records + 5; }                  // stick-slip severity index
  [[nodiscard]] std::size_t log(std::size_t k) const { return 3 * records + 6 + 3 * k; }  // time, x, kind
  [[nodiscard]] std::size_t width() const { return 3 * records + 6 + 3 * log_capacity; }
};

/// Per-sample quantities the stopping rule can watch: the mc.<name> statistics, and mu1 of each sample.
std::vector<std::string> quantity_names() {
  return {"period_s",    "slip_duration_s", "stick_duration_s",  "mean_period_s",
          "stick_ratio", "stick_entry_x",   "static_coefficient"};
}

/// The run every sample follows.
struct Plan {
  bool has_cycle = false;
  double dt = 0.0;       // dimensionless, commensurate with the marked spacing
  double t_start = 0.0;  // dimensionless absolute
  std::uint64_t steps = 0;
  double delta = 0.0;                       // marked spacing T_slip / 12
  std::vector<std::uint64_t> record_nodes;  // ascending
  std::vector<double> record_times;         // dimensionless absolute, of each record
  std::vector<std::string> record_names;
  bool leave_per_sample = true;
  // Start state without a reference cycle.
  double x0 = 0.0, v0 = 0.0;
  bool start_sticking = false;
  int start_direction = 1;

  /// x at t0 of a sample with static capacity f_s: on the stick line, omega~ Delta before its leave point, and a
  /// further 1e-6 dt back so that at the node t1 every sample is still (just) stuck instead of rounding deciding.
  [[nodiscard]] double stick_start(const sdof::SdofSystem& system, double capacity) const {
    return system.leave_position(capacity) - system.stick_speed * (delta + 1e-6 * dt);
  }
};

class StickSlipMonteCarlo final : public drillsim::Solver {
 public:
  static drillsim::Schema schema() {
    using drillsim::integer;
    using drillsim::real;
    drillsim::Schema schema{
        integer("samples", "Monte Carlo samples (1 is used when no input is random)")
            .at_least(1)
            .otherwise(std::int64_t{10000}),
        real("time_step", "s", "central-difference step; stable for omega_n dt < 2").above(0.0).otherwise(0.006),
        integer("cycles", "simulated length in deterministic stick-slip periods (forcing periods without stick)")
            .at_least(1)
            .otherwise(std::int64_t{20}),
        real("duration", "s", "simulated length, instead of cycles").above(0.0).optional_without_default(),
        drillsim::choice("initial_state", {"leave_stick", "common_state"},
                         "leave_stick: each sample leaves stick at t1 from its own x0(mu1) (the PI's starting "
                         "field, Fig 4.4); common_state: all share the deterministic state at t0")
            .otherwise(std::string("leave_stick")),
        real("x_min", "1", "density grid: lowest x = phi / 2 pi (seed: 1.0)").otherwise(1.0),
        real("x_max", "1", "density grid: highest x (seed: 3.5)").otherwise(3.5),
        integer("x_cells", "density grid cells along x (seed: 200)").at_least(1).otherwise(std::int64_t{200}),
        real("v_min", "1", "density grid: lowest dimensionless velocity x' (seed: -0.8)").otherwise(-0.8),
        real("v_max", "1", "density grid: highest x' (seed: 0.8)").otherwise(0.8),
        integer("v_cells", "density grid cells along x' (seed: 120)").at_least(1).otherwise(std::int64_t{120}),
        drillsim::reals("output_times", "s", "extra instants for densities, after the deterministic leave t1")
            .otherwise(std::vector<double>{}),
        integer("max_recorded_cycles", "leave/entry pairs kept per sample (0: 1.5 x the deterministic count + 4)")
            .at_least(0)
            .otherwise(std::int64_t{0}),
        integer("settle_periods", "most forcing periods to find the deterministic cycle")
            .at_least(20)
            .otherwise(std::int64_t{400}),
        integer("bifurcation_points", "deterministic entries and stroboscopic points reported")
            .at_least(1)
            .otherwise(std::int64_t{16}),
        integer("distribution_bins", "bins of the period, slip-duration and R densities (0: automatic)")
            .at_least(0)
            .otherwise(std::int64_t{0}),
        drillsim::boolean("stick_line_crossings",
                          "count a slip path that touches the stick band inside a step and returns (Brownian "
                          "bridge of the speed, white noise only; docs/path-integration.md 2.1); off: the band is "
                          "tested at the step ends only, an error of order sqrt(time_step)")
            .otherwise(false),
    };
    drillsim::adaptive::add_parameters(schema);
    return schema;
  }

  static std::vector<drillsim::Slot> slots() {
    using drillsim::PluginKind;
    return {
        {"model", PluginKind::element_model, true, false, "one torsional DOF with a weight on bit (sdof_torsional)"},
        {"bit_rock", PluginKind::bit_rock_law, true, false, "cutting and friction torque (harmonic_cutting)"},
        {"friction", PluginKind::friction_law, true, false, "mu1, kinetic mu and stick tolerance (coulomb, ...)"},
        {"random",
         PluginKind::random_input,
         false,
         true,
         "kinetic_friction: noise W(t) in slip (eq 4.22); static_friction: mu1 per sample (eq 4.23)",
         drillsim::RandomNature::any,
         {{"kinetic_friction", drillsim::RandomNature::process, false, "W(t) in slip, eq 4.22 (white_noise)"},
          {"static_friction", drillsim::RandomNature::variable, false, "mu1 per sample, eq 4.23 (gaussian)"}}},
    };
  }

  explicit StickSlipMonteCarlo(const drillsim::ParameterSet& p) : p_(p) {
    grid_ = {p.real("x_min"), p.real("x_max"), static_cast<std::size_t>(p.integer("x_cells")),
             p.real("v_min"), p.real("v_max"), static_cast<std::size_t>(p.integer("v_cells"))};
    if (!(grid_.x_max > grid_.x_min))
      throw std::invalid_argument("parameter 'x_max' = " + number(grid_.x_max) +
                                  " is not above 'x_min' = " + number(grid_.x_min) + " (rule: x_min < x_max)");
    if (!(grid_.v_max > grid_.v_min))
      throw std::invalid_argument("parameter 'v_max' = " + number(grid_.v_max) +
                                  " is not above 'v_min' = " + number(grid_.v_min) + " (rule: v_min < v_max)");
    for (double t : p.reals("output_times"))
      if (!std::isfinite(t))
        throw std::invalid_argument("parameter 'output_times' holds " + number(t) + " (rule: finite times)");
    adaptive_ =
        drillsim::adaptive::read_settings(p, static_cast<std::uint64_t>(p.integer("samples")), quantity_names());
  }

  Status validate(drillsim::StudyContext& context, drillsim::ConfigReport& report) noexcept override {
    const Status status = guarded(context, true);
    if (!status) report.failed("", status);
    return Status::ok();
  }

  Status run(drillsim::StudyContext& context) noexcept override { return guarded(context, false); }

 private:
  /// `dry`: everything up to the first Monte Carlo sample (the deterministic cycle, the plan, the memory the
  /// samples need), for validate().
  Status guarded(drillsim::StudyContext& context, bool dry) noexcept {
    try {
      return run_study(context, dry);
    } catch (const drillsim::ParameterError& error) {
      return Status::invalid_key(error.key(), error.what());
    } catch (const std::invalid_argument& error) {
      return Status::invalid(error.what());
    } catch (const std::exception& error) {
      return Status::failure(std::string("stick_slip_monte_carlo: ") + error.what());
    }
  }

  Status run_study(drillsim::StudyContext& context, bool dry) {
    auto* model = context.get<drillsim::ElementModel>("model");
    auto* bit = context.get<drillsim::BitRockLaw>("bit_rock");
    auto* friction = context.get<drillsim::FrictionLaw>("friction");
    if (model == nullptr || bit == nullptr || friction == nullptr)
      return Status::invalid("stick_slip_monte_carlo needs [model], [bit_rock] and [friction] tables");

    // Random inputs by name.
    const drillsim::RandomInput* noise_input = nullptr;
    const drillsim::RandomInput* static_input = nullptr;
    for (const auto& [name, plugin] : context.components("random")) {
      auto* input = dynamic_cast<const drillsim::RandomInput*>(plugin);
      if (name == kinetic_role) {
        noise_input = input;
        if (input != nullptr && !input->is_process())
          return Status::invalid(
              "[random.kinetic_friction] must be a random process (e.g. white_noise): it is "
              "the noise W(t) on the kinetic friction in slip (eq 4.22)");
      } else if (name == static_role) {
        static_input = input;
        if (input != nullptr && input->is_process())
          return Status::invalid(
              "[random.static_friction] must be a random variable (e.g. gaussian): it is mu1 "
              "of one sample (eq 4.23)");
      } else {
        return Status::invalid("[random." + name + "] is not an input of stick_slip_monte_carlo (valid: random." +
                               kinetic_role + ", random." + static_role + ")");
      }
    }
    if (static_input != nullptr && std::string(static_input->unit()) != "1")
      return Status::invalid(std::string("[random.static_friction] has unit '") + static_input->unit() +
                             "'; a friction coefficient is dimensionless (unit = \"1\")");
    const double nominal_static = static_input != nullptr ? static_input->mean(0.0) : friction->static_coefficient();

    const sdof::SdofSystem system(*model, *bit, *friction, nominal_static);
    auto& results = context.results();

    // Stability of the central-difference scheme (omega_n dt < 2) before anything runs.
    const double dt_seconds = p_.real("time_step");
    const double dt = dt_seconds * system.natural_frequency;
    if (!(dt < 2.0))
      return Status::invalid("parameter 'time_step' = " + number(dt_seconds) +
                             " s is at or above the central-difference stability limit 2 / omega_n = " +
                             number(2.0 / system.natural_frequency) +
                             " s (omega_n = " + number(system.natural_frequency) + " rad/s)");
    if (dt > 0.05)
      context.warn("time_step = " + number(dt_seconds) + " s is omega_n dt = " + number(dt) +
                   " in dimensionless time: stable, but stick-slip instants carry an O(dt^2) error of about " +
                   number(0.08 * dt * dt) + " (dimensionless); 0.01-0.02 is the recommended range");

    // Noise in eq 4.22's units ("1", with the dimensionless step) or as a bit torque ("N m", step in s).
    sdof::NoiseSource noise;
    if (noise_input != nullptr) {
      const std::string unit = noise_input->unit();
      noise.process = noise_input;
      noise.seed = context.seed();
      noise.stream = context.stream(std::string("random.") + kinetic_role);
      // draw_step is set from the plan's step below (the marked spacing makes it slightly below time_step).
      if (unit == "1") {
        noise.scale = 1.0;
      } else if (unit == "N m") {
        noise.scale = 1.0 / system.torque_scale;
      } else {
        return Status::invalid("[random.kinetic_friction] has unit '" + unit +
                               "'; use \"1\" for the dimensionless W(t) of eq 4.22 or \"N m\" for a bit torque");
      }
    }

    for (const auto& [name, value] : model->derived_quantities()) results.scalar(name, value);
    for (const auto& [name, value] : system.summary()) results.scalar(name, value);
    results.scalar("time_step_requested_s", dt_seconds);

    // The deterministic cycle (Fig 4.6) and the plan of the run.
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
    search.bifurcation_points = static_cast<std::size_t>(p_.integer("bifurcation_points"));
    context.progress("deterministic cycle", 0.0);
    const sdof::ReferenceCycle cycle = sdof::find_reference_cycle(system, search);
    if (cycle.has_stick && cycle.multiplicity == 0)
      context.warn("the deterministic stick-slip motion did not become periodic within " +
                   std::to_string(cycle.simulated_periods) +
                   " forcing periods (settle_periods): the marked points use its last cycle");
    const Plan plan = make_plan(system, cycle, dt);
    results.scalar("time_step", plan.dt);  // the step taken: time_step shortened to divide the marked spacing
    results.scalar("time_step_s", plan.dt * system.time_scale);
    // Eq 4.39: W_i = sqrt(2 pi S0 / dt) U_i with the step actually taken, dimensionless for a noise in eq 4.22's
    // units, in seconds for a torque.
    if (noise.process != nullptr)
      noise.draw_step = std::string(noise.process->unit()) == "1" ? plan.dt : plan.dt * system.time_scale;
    if (noise.process != nullptr && p_.boolean("stick_line_crossings")) {
      // G = variance(dt) dt in eq 4.22's units (2 pi S0 for white noise). The bridge needs a white (memoryless,
      // Markov) speed: a process with state, or one whose variance(dt) dt changes with dt, is refused.
      const double g = noise.process->variance(noise.draw_step) * noise.draw_step;
      const double g_half = noise.process->variance(0.5 * noise.draw_step) * 0.5 * noise.draw_step;
      if (noise.process->state_size() != 0 || !(std::abs(g - g_half) <= 1e-9 * std::abs(g)) || !std::isfinite(g))
        return Status::invalid(
            "parameter 'stick_line_crossings' = true needs [random.kinetic_friction] to be a white noise (the "
            "Brownian-bridge crossing probability holds for a Markov speed); set it to false for this input");
      noise.bridge = g > 0.0;  // S0 = 0: a smooth speed, whose crossings the step ends already find
      noise.bridge_stream = context.stream("solver.stick_line_crossings");
      noise.intensity =
          noise.process->variance(noise.draw_step) * noise.scale * noise.scale * plan.dt;  // Var W = G / dt
    }
    report_deterministic(system, cycle, plan, results);

    // Monte Carlo.
    const bool random = noise_input != nullptr || static_input != nullptr;
    const std::uint64_t samples = random ? static_cast<std::uint64_t>(p_.integer("samples")) : 1;
    Layout layout;
    layout.records = plan.record_nodes.size();
    std::size_t kept_cycles = static_cast<std::size_t>(p_.integer("max_recorded_cycles"));
    if (kept_cycles == 0) {
      const double length = cycle.has_stick ? cycle.period : system.forcing_period();
      kept_cycles = static_cast<std::size_t>(std::ceil(1.5 * static_cast<double>(plan.steps) * plan.dt / length)) + 4;
    }
    layout.log_capacity = 2 * kept_cycles + 2;
    const std::uint64_t static_stream = context.stream(std::string("random.") + static_role);
    const std::uint64_t seed = context.seed();
    drillsim::adaptive::Settings adaptive = adaptive_;
    if (adaptive.enabled() && !random) {
      context.warn("adaptive stopping is off: no input is random, so the one sample run is exact");
      adaptive = drillsim::adaptive::Settings{};
    }
    if (dry) {
      const std::uint64_t most = adaptive.enabled() ? adaptive.max_samples : samples;
      const std::uint64_t values = drillsim::checked_product(
          most, layout.width(), adaptive.enabled() ? "max_samples" : "samples", "samples x values per sample");
      const double needed = 8.0 * static_cast<double>(values);
      if (needed > static_cast<double>(drillsim::available_memory_bytes()) && drillsim::available_memory_bytes() > 0)
        return Status::invalid_key(adaptive.enabled() ? "max_samples" : "samples",
                                   "needs " + number(needed / 1073741824.0) + " GiB for " + std::to_string(most) +
                                       " samples x " + std::to_string(layout.width()) + " values, " +
                                       number(static_cast<double>(drillsim::available_memory_bytes()) / 1073741824.0) +
                                       " GiB available (rule: the run's memory must fit the machine's)");
      return Status::ok();
    }
    context.progress("monte carlo", 0.0);
    std::vector<double> out;
    drillsim::adaptive::Outcome outcome;
    DRILLSIM_TRY(drillsim::adaptive::map_samples(
        context, adaptive, samples, layout.width(),
        [&](std::uint64_t first, std::size_t count, double* row) -> Status {
          return simulate(system, noise, static_input, seed, static_stream, plan, layout, first, count, row);
        },
        quantities(plan, layout, system.time_scale), out, outcome));
    context.progress("monte carlo", 1.0);
    // Each row keeps the first log_capacity transitions only; statistics from a cut log would be wrong (the
    // stick time after the last kept transition is misattributed), so a cut log stops the run (issue 13 item 6).
    std::size_t cut = 0;
    for (std::uint64_t s = 0; s < outcome.samples; ++s)
      cut += out[s * layout.width() + layout.transitions()] > static_cast<double>(layout.log_capacity) ? 1 : 0;
    if (cut > 0)
      return Status::failure("stick_slip_monte_carlo: " + std::to_string(cut) + " samples had more than " +
                             std::to_string(layout.log_capacity) + " stick/slip transitions (" +
                             std::to_string((layout.log_capacity - 2) / 2) +
                             " leave/entry pairs): raise 'max_recorded_cycles' (0 chooses 1.5 x the deterministic "
                             "count + 4)");
    drillsim::adaptive::report(context, outcome);
    report_monte_carlo(system, plan, layout, static_input != nullptr, outcome.samples, out, context);
    return Status::ok();
  }

  Plan make_plan(const sdof::SdofSystem& system, const sdof::ReferenceCycle& cycle, double dt) const {
    Plan plan;
    plan.has_cycle = cycle.has_stick;
    plan.leave_per_sample = p_.text("initial_state") == "leave_stick";
    const double length_hint = cycle.has_stick ? cycle.period : system.forcing_period();
    const double duration = p_.has("duration") ? p_.real("duration") / system.time_scale
                                               : static_cast<double>(p_.integer("cycles")) * length_hint;
    double origin = 0.0;  // dimensionless time of "t = 0" for output_times
    if (cycle.has_stick) {
      plan.delta = cycle.slip_duration / static_cast<double>(slip_intervals);
      const auto per_interval = static_cast<std::uint64_t>(std::ceil(plan.delta / dt - 1e-9));
      plan.dt = plan.delta / static_cast<double>(per_interval);
      plan.t_start = cycle.leave_time - plan.delta;  // t0
      origin = cycle.leave_time;                     // t1
      for (std::size_t k = 0; k < marked_points; ++k) {
        plan.record_nodes.push_back(k * per_interval);
        plan.record_names.push_back(indexed("point", k));
      }
    } else {
      plan.dt = dt;
      plan.t_start = cycle.end_time;
      origin = cycle.end_time;
      plan.x0 = cycle.end_x;
      plan.v0 = cycle.end_v;
      plan.start_sticking = cycle.end_sticking;
      plan.start_direction = cycle.end_direction;
    }
    const double steps = std::ceil(duration / plan.dt);
    if (!(steps >= 1.0 && steps <= static_cast<double>(drillsim::max_exact_count)))
      throw drillsim::ParameterError(p_.has("duration") ? "duration" : "cycles",
                                     "the run would take " + number(steps) + " steps of " +
                                         number(plan.dt * system.time_scale) + " s (rule: between 1 and 2^53)");
    plan.steps = static_cast<std::uint64_t>(steps);
    const auto& requested = p_.reals("output_times");
    for (std::size_t k = 0; k < requested.size(); ++k) {
      const double t = origin + requested[k] / system.time_scale;
      const double node = std::round((t - plan.t_start) / plan.dt);
      if (node < 0.0)
        throw std::invalid_argument("parameter 'output_times' holds " + number(requested[k]) +
                                    " s, before the start of the run (" +
                                    number((plan.t_start - origin) * system.time_scale) + " s)");
      plan.record_nodes.push_back(static_cast<std::uint64_t>(node));
      plan.record_names.push_back(indexed("time", k));
    }
    for (std::uint64_t node : plan.record_nodes) {
      plan.record_times.push_back(plan.t_start + static_cast<double>(node) * plan.dt);
      plan.steps = std::max(plan.steps, node);  // a run always reaches its last record
    }
    return plan;
  }

  /// Integrates samples [first, first + count) and writes their rows.
  static Status simulate(const sdof::SdofSystem& system, const sdof::NoiseSource& noise,
                         const drillsim::RandomInput* static_input, std::uint64_t seed, std::uint64_t static_stream,
                         const Plan& plan, const Layout& layout, std::uint64_t first, std::size_t count, double* rows) {
    // Record nodes in time order (requested times may come before marked ones).
    std::vector<std::size_t> order(plan.record_nodes.size());
    for (std::size_t r = 0; r < order.size(); ++r) order[r] = r;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return plan.record_nodes[a] < plan.record_nodes[b]; });
    std::vector<double> mu;
    for (std::size_t begin = 0; begin < count; begin += sub_block) {
      const std::size_t n = std::min(sub_block, count - begin);
      const std::uint64_t first_sample = first + begin;
      double* block_rows = rows + begin * layout.width();
      const double* mu_data = nullptr;
      if (static_input != nullptr) {
        mu.assign(n, 0.0);
        drillsim::RandomRequest request;
        request.seed = seed;
        request.stream = static_stream;
        request.first_sample = first_sample;
        request.sample_count = n;
        request.step = 0;  // one value per sample
        request.values = mu.data();
        DRILLSIM_TRY(static_input->draw(request));
        mu_data = mu.data();
      }
      sdof::BlockSimulation sim(system, noise, first_sample, n, mu_data, plan.dt, plan.t_start, layout.log_capacity);
      if (plan.has_cycle) {
        // Everyone on the stick line at t0 (eq 4.21): at x0(mu1) - omega~ Delta, or at the deterministic state.
        std::vector<double> capacity(n, system.f_s), cutting(n), zero(n, 0.0);
        const std::vector<std::uint8_t> stuck(n, 1);
        sdof::TorqueScratch scratch;
        if (plan.leave_per_sample)
          DRILLSIM_TRY(system.torque(
              {n, plan.t_start, zero.data(), stuck.data(), mu_data, cutting.data(), capacity.data()}, scratch));
        for (std::size_t i = 0; i < n; ++i) sim.start_in_stick(i, plan.stick_start(system, capacity[i]));
      } else {
        const bool armed = std::abs(system.stick_speed - plan.v0) > system.tolerance;
        for (std::size_t i = 0; i < n; ++i) {
          if (plan.start_sticking)
            sim.start_in_stick(i, plan.x0);
          else
            sim.start_in_slip(i, plan.x0, plan.v0, plan.start_direction, armed);
        }
      }
      for (std::size_t i = 0; i < n; ++i)
        block_rows[i * layout.width() + layout.initially_sticking()] = sim.sticking(i) ? 1.0 : 0.0;
      DRILLSIM_TRY(sim.initialise());
      // The bit's speed over the rock, u = omega~ - v in slip and 0 in stick, at every node, for the severity
      // index: advancing one step at a time gives the same bits as whole stretches (the noise is keyed by step).
      stick_slip::SeverityBlock severity(n);
      const auto observe = [&] {
        severity.add(sim.time(), system.stick_speed, sim.velocities(), sim.contact().sticking_flags());
      };
      const auto advance_to = [&](std::uint64_t node) -> Status {
        while (sim.step() < node) {
          DRILLSIM_TRY(sim.advance(1));
          observe();
        }
        return Status::ok();
      };
      observe();
      for (std::size_t r : order) {
        DRILLSIM_TRY(advance_to(plan.record_nodes[r]));
        for (std::size_t i = 0; i < n; ++i) {
          double* row = block_rows + i * layout.width() + layout.record(r);
          row[0] = sim.x(i);
          row[1] = sim.v(i);
          row[2] = sim.sticking(i) ? 1.0 : 0.0;
        }
      }
      DRILLSIM_TRY(advance_to(plan.steps));
      const auto& contact = sim.contact();
      for (std::size_t i = 0; i < n; ++i) {
        double* row = block_rows + i * layout.width();
        row[layout.static_coefficient()] = mu_data != nullptr ? mu_data[i] : system.static_coefficient;
        row[layout.transitions()] = static_cast<double>(contact.transition_count(i));
        row[layout.limit_hits()] = i == 0 ? static_cast<double>(sim.event_limit_hits()) : 0.0;
        row[layout.bridge_entries()] = i == 0 ? static_cast<double>(sim.bridge_entries()) : 0.0;
        row[layout.severity()] = severity.result(i).index;
        const std::size_t logged = contact.logged(i);
        for (std::size_t k = 0; k < layout.log_capacity; ++k) {
          double* entry = row + layout.log(k);
          entry[0] = k < logged ? contact.log_times(i)[k] : 0.0;
          entry[1] = k < logged ? contact.log_positions(i)[k] : 0.0;
          entry[2] = k < logged ? contact.log_kinds(i)[k] : 0.0;
        }
      }
    }
    return Status::ok();
  }

  void report_deterministic(const sdof::SdofSystem& system, const sdof::ReferenceCycle& cycle, const Plan& plan,
                            drillsim::ResultSink& results) const {
    sdof::CycleMarks marks;
    marks.marked_dt = plan.dt;
    marks.delta = plan.delta;
    marks.steps_per_interval = plan.record_nodes.size() > 1 ? plan.record_nodes[1] : 0;
    marks.marked_points = marked_points;
    marks.bifurcation_points = static_cast<std::size_t>(p_.integer("bifurcation_points"));
    sdof::write_reference_cycle(system, cycle, marks, results);
    if (!cycle.has_stick) return;
    drillsim::Plot phase =
        make_plot("deterministic/phase_plane", "deterministic stick-slip cycle", "x = phi / 2 pi (1)", "x' (1)");
    phase.series = {{"deterministic/cycle", "x", "v", "", "cycle", drillsim::SeriesStyle::line},
                    {"deterministic/marked_points", "x", "v", "", "t0..t13", drillsim::SeriesStyle::points}};
    results.plot(std::move(phase));
  }

  /// One sample's cycles read back from its row: shared by the report and the stopping rule, so both see the
  /// same values. The vectors are scratch space, reused across rows.
  struct SampleCycles {
    stick_slip::CycleSummary summary;
    std::size_t transitions = 0;  // all of them, logged or not
    bool has_entry = false;       // an entry into stick after the first leave was logged
    double entry_x = std::numeric_limits<double>::quiet_NaN();
  };

  static SampleCycles read_cycles(const double* row, const Plan& plan, const Layout& layout, std::vector<double>& times,
                                  std::vector<double>& positions, std::vector<std::int8_t>& kinds) {
    SampleCycles sample;
    const double t_end = plan.t_start + static_cast<double>(plan.steps) * plan.dt;
    sample.transitions = static_cast<std::size_t>(row[layout.transitions()]);
    const std::size_t logged = std::min(sample.transitions, layout.log_capacity);
    times.resize(logged);
    positions.resize(logged);
    kinds.resize(logged);
    for (std::size_t k = 0; k < logged; ++k) {
      times[k] = row[layout.log(k)];
      positions[k] = row[layout.log(k) + 1];
      kinds[k] = static_cast<std::int8_t>(row[layout.log(k) + 2]);
    }
    const bool initially = row[layout.initially_sticking()] != 0.0;
    sample.summary = stick_slip::summarize_cycles(times.data(), kinds.data(), logged, initially, plan.t_start, t_end);
    const stick_slip::CycleSummary& c = sample.summary;
    for (std::size_t k = 0; k < logged; ++k)
      if (kinds[k] < 0 && std::isfinite(c.first_leave) && times[k] > c.first_leave) {
        sample.has_entry = true;
        sample.entry_x = positions[k];
        break;
      }
    return sample;
  }

  /// The adaptive quantities, in the order of quantity_names, with the same arithmetic as the mc.* statistics
  /// (a sample without the quantity gives NaN and is left out, as there).
  static std::vector<drillsim::adaptive::Quantity> quantities(const Plan& plan, const Layout& layout, double ts) {
    const std::vector<std::string> names = quantity_names();
    std::vector<drillsim::adaptive::Quantity> out;
    for (std::size_t q = 0; q < names.size(); ++q)
      out.push_back({names[q], [&plan, layout, ts, q](const double* row) {
                       std::vector<double> times, positions;
                       std::vector<std::int8_t> kinds;
                       const SampleCycles s = read_cycles(row, plan, layout, times, positions, kinds);
                       switch (q) {
                         case 0: return s.summary.first_period * ts;
                         case 1: return s.summary.first_slip_duration * ts;
                         case 2: return s.summary.first_stick_duration * ts;
                         case 3: return s.summary.mean_period * ts;
                         case 4: return s.summary.stick_ratio;
                         case 5: return s.has_entry ? s.entry_x : std::numeric_limits<double>::quiet_NaN();
                         default: return row[layout.static_coefficient()];
                       }
                     }});
    return out;
  }

  void report_monte_carlo(const sdof::SdofSystem& system, const Plan& plan, const Layout& layout, bool random_static,
                          std::uint64_t samples, const std::vector<double>& out,
                          drillsim::StudyContext& context) const {
    auto& results = context.results();
    const std::size_t n = static_cast<std::size_t>(samples), width = layout.width();
    const double ts = system.time_scale;
    results.scalar("mc.samples", static_cast<double>(n));

    // Densities at the records (Figs 4.7-4.11).
    if (!plan.record_nodes.empty()) {
      std::vector<drillsim::stats::PhaseMapInstant> instants;
      std::vector<drillsim::stats::PhaseDensity> densities;
      for (std::size_t r = 0; r < plan.record_nodes.size(); ++r) {
        const std::size_t at = layout.record(r);
        densities.push_back(
            drillsim::stats::phase_density(grid_, n, out.data() + at, out.data() + at + 1, out.data() + at + 2, width));
        // The instant in the seed's dimensionless time and in seconds.
        instants.push_back({plan.record_names[r], plan.record_times[r], plan.record_times[r] * ts});
      }
      const std::string& last = plan.record_names[std::min<std::size_t>(13, plan.record_names.size() - 1)];
      drillsim::stats::write_phase_maps(results, grid_, {"x = phi / 2 pi", "x'", "x = phi / 2 pi (1)"}, instants,
                                        densities, last);
      drillsim::Table table{"mc/marked_points",
                            "Monte Carlo statistics at the marked instants and output times",
                            {{"index", "1", {}},
                             {"t", "1", {}},
                             {"t_s", "s", {}},
                             {"stick_mass", "1", {}},
                             {"outside", "1", {}},
                             {"mean_x", "1", {}},
                             {"std_x", "1", {}},
                             {"mean_v", "1", {}},
                             {"std_v", "1", {}},
                             {"samples", "1", {}},
                             {"stick_mass_stderr", "1", {}},
                             {"mean_x_stderr", "1", {}},
                             {"std_x_stderr", "1", {}},
                             {"mean_v_stderr", "1", {}},
                             {"std_v_stderr", "1", {}}}};
      for (std::size_t r = 0; r < plan.record_nodes.size(); ++r) {
        const drillsim::stats::PhaseDensity& d = densities[r];
        const double row[] = {static_cast<double>(r),
                              instants[r].time,
                              instants[r].time_s,
                              d.stick_mass,
                              d.outside,
                              d.mean_x,
                              d.std_x,
                              d.mean_v,
                              d.std_v,
                              static_cast<double>(n),
                              d.stick_mass_stderr,
                              d.mean_x_stderr,
                              d.std_x_stderr,
                              d.mean_v_stderr,
                              d.std_v_stderr};
        for (std::size_t c = 0; c < 15; ++c) table.columns[c].values.push_back(row[c]);
        results.scalar("mc.stick_mass." + instants[r].name, d.stick_mass);
        results.scalar("mc.outside." + instants[r].name, d.outside);
      }
      results.table(std::move(table));
    }

    // Cycles per sample (Figs 4.12, 4.13, 4.17-4.24).
    std::vector<double> period, slip, stick, mean_period, ratio, entry_x, mu, severity;
    std::vector<double> times, positions;
    std::vector<std::int8_t> kinds;
    std::size_t overflow = 0, with_cycle = 0, never_stuck = 0;
    double limit_hits = 0.0, bridge_entries = 0.0;
    for (std::size_t s = 0; s < n; ++s) {
      const double* row = out.data() + s * width;
      const SampleCycles sample = read_cycles(row, plan, layout, times, positions, kinds);
      const stick_slip::CycleSummary& c = sample.summary;
      overflow += sample.transitions > layout.log_capacity ? 1 : 0;
      limit_hits += row[layout.limit_hits()];
      bridge_entries += row[layout.bridge_entries()];
      if (std::isfinite(c.first_period)) period.push_back(c.first_period * ts);
      if (std::isfinite(c.first_slip_duration)) slip.push_back(c.first_slip_duration * ts);
      if (std::isfinite(c.first_stick_duration)) stick.push_back(c.first_stick_duration * ts);
      if (std::isfinite(c.mean_period)) mean_period.push_back(c.mean_period * ts);
      if (std::isfinite(c.stick_ratio)) ratio.push_back(c.stick_ratio);
      with_cycle += c.complete_cycles > 0 ? 1 : 0;
      never_stuck += c.stick_time == 0.0 ? 1 : 0;
      if (sample.has_entry) entry_x.push_back(sample.entry_x);
      mu.push_back(row[layout.static_coefficient()]);
      if (std::isfinite(row[layout.severity()])) severity.push_back(row[layout.severity()]);
    }
    results.scalar("mc.fraction_with_stick_slip", static_cast<double>(with_cycle) / static_cast<double>(n));
    results.scalar("mc.fraction_never_stuck", static_cast<double>(never_stuck) / static_cast<double>(n));
    results.scalar("mc.log_overflow_samples", static_cast<double>(overflow));
    results.scalar("mc.event_limit_hits", limit_hits);
    results.scalar("mc.bridge_entries", bridge_entries);
    if (overflow > 0)
      context.warn(std::to_string(overflow) +
                   " samples had more transitions than max_recorded_cycles keeps; their "
                   "statistics use the recorded cycles only");

    const auto publish = [&](const std::string& name, const std::string& stem, const std::string& unit,
                             const std::string& doc, std::vector<double> values, double to_dimensionless) {
      if (values.empty()) return;
      const drillsim::stats::Moments m = drillsim::stats::moments(values.data(), values.size());
      results.scalar("mc." + name + ".mean", m.mean);
      results.scalar("mc." + name + ".count", static_cast<double>(m.count));
      if (std::isfinite(m.std)) results.scalar("mc." + name + ".std", m.std);
      if (std::isfinite(m.mean_stderr)) results.scalar("mc." + name + ".mean_stderr", m.mean_stderr);
      const auto bins = static_cast<std::size_t>(p_.integer("distribution_bins"));
      const bool ratio_like = unit == "1" && name == "stick_ratio";
      const drillsim::stats::Histogram h =
          ratio_like ? drillsim::stats::histogram_density(values.data(), values.size(), bins == 0 ? 50 : bins, 0.0, 1.0)
                     : drillsim::stats::histogram_density(values.data(), values.size(), bins);
      const std::string per = unit == "1" ? "1" : "1/" + unit;
      drillsim::Table table{
          "mc/" + stem + "_density",
          doc,
          {{name, unit, h.centres}, {"density", per, h.density}, {"density_stderr", per, h.density_stderr}}};
      if (to_dimensionless != 1.0) {
        // The seed plots these in dimensionless time: the same histogram in t~ units.
        std::vector<double> centres, density;
        for (double c : h.centres) centres.push_back(c * to_dimensionless);
        for (double p : h.density) density.push_back(p / to_dimensionless);
        table.columns.push_back({name + "_dimensionless", "1", centres});
        table.columns.push_back({"density_dimensionless", "1", density});
      }
      results.table(std::move(table));
      drillsim::Plot plot =
          make_plot("mc/" + stem + "_density", doc, name + " (" + unit + ")", "density (" + per + ")");
      plot.series = {{"mc/" + stem + "_density", name, "density", "", "Monte Carlo", drillsim::SeriesStyle::boxes}};
      plot.notes = {"mean = " + number(m.mean), "n = " + std::to_string(m.count)};
      results.plot(std::move(plot));
      results.samples({name, unit, doc, std::move(values)});
    };
    const double to_t = 1.0 / ts;
    publish("period_s", "period", "s", "stick-slip period of the first cycle, leave to leave (Fig 4.12)", period, to_t);
    publish("slip_duration_s", "slip_duration", "s", "first-passage time: first leave to the next entry (Fig 4.13)",
            slip, to_t);
    publish("stick_duration_s", "stick_duration", "s", "stick duration of the first cycle", stick, to_t);
    publish("mean_period_s", "mean_period", "s", "mean stick-slip period over each sample's complete cycles",
            mean_period, to_t);
    publish("stick_ratio", "stick_ratio", "1",
            "R = stick duration / period over complete cycles (eq 4.40; Figs 4.18-4.24)", ratio, 1.0);
    publish("stick_entry_x", "stick_entry_x", "1",
            "x = phi / 2 pi at the first entry into stick (random bifurcation, Fig 4.14d)", entry_x, 1.0);
    publish("stick_slip_severity_1", "stick_slip_severity", "1",
            "stick-slip severity (max - min) / (2 mean) of the bit speed per cycle, mean over the sample's cycles",
            severity, 1.0);
    if (severity.size() < n)
      results.scalar("mc.stick_slip_severity_undefined_samples_1", static_cast<double>(n - severity.size()));
    if (random_static) results.samples({"static_coefficient", "1", "mu1 of each sample (eq 4.23)", std::move(mu)});
  }

  drillsim::ParameterSet p_;
  drillsim::stats::PhaseGrid grid_;
  drillsim::adaptive::Settings adaptive_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(StickSlipMonteCarlo, "stick_slip_monte_carlo", "1.0.0",
                       "Monte Carlo of single-DOF bit stick-slip with random friction (seed chapter 4)")
