// Solver `torsional_monte_carlo`: the torsional finite-element drillstring under deterministic and random bit
// excitation (seed chapter 3), Monte Carlo over samples of the white-noise bit torque xi(t) (eqs 3.9, 3.17).
//
// Components: [model] a torsional string (torsional_bar), [bit_rock] the cutting and friction torque at the bit
// (harmonic_cutting, eqs 3.5-3.7) with its [friction] law (exponential, eq 3.8, or coulomb), [integrator] the
// time integrator (central_difference, eqs 3.10-3.16, or newmark), [random.bit_torque] xi(t) (white_noise in
// N m), optionally [random.static_friction] (mu1 per sample). Without [bit_rock] the string is linear and the
// random input is the whole bit torque (the Lyapunov check of tests/fem). [controller] drives a top drive
// (torsional_bar top_drive = "controller"): docs/control.md, "Top drive on the FEM strings".
//
// Every case first integrates the deterministic reference (xi replaced by its mean): its main slip stage that
// starts nearest leave_reference_time gives the two representative points, leaving and entering stick (seed:
// 184.2 s and 186.7 s at 10 rad/s). With a random input of positive variance the Monte Carlo then runs `samples`
// samples in blocks (StudyContext::map_samples, structure of arrays inside a block; with adaptive_quantities, batch
// after batch through drillsim/adaptive_sampling.hpp until the targets hold), and each sample's
// leave/enter instants nearest the reference ones give the distributions of Fig 3.9 (SampleSets for the
// moments and histogram post-processors). docs/torsional-fem.md lists every output.
#include <cmath>
#include <drillsim/adaptive_sampling.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "block_run.hpp"
#include "response_outputs.hpp"
#include "string_setup.hpp"

namespace {

using drillsim::Status;
namespace torsional = drillsim::torsional;

std::string number(double x) {
  std::ostringstream out;
  out.precision(10);
  out << x;
  return out.str();
}

/// n such that n * dt = value (>= 1 when `at_least_one`), or an error at the key; 0 after an error.
std::size_t whole_steps(drillsim::ConfigReport& report, const std::string& key, double value, double dt,
                        bool at_least_one = true) {
  if (!at_least_one && value == 0.0) return 0;
  try {
    return static_cast<std::size_t>(drillsim::whole_count(value, dt, key, "'" + key + "' / 'dt'"));
  } catch (const drillsim::ParameterError& error) {
    report.error(key, error.what());
    return 0;
  }
}

bool require_within(drillsim::ConfigReport& report, const std::string& key, double value, double low, double high,
                    const std::string& what) {
  if (value >= low - 1e-12 && value <= high + 1e-12) return true;
  report.error(key, number(value) + " s is outside " + what + " [" + number(low) + ", " + number(high) + "] s");
  return false;
}

class TorsionalMonteCarlo final : public drillsim::Solver {
 public:
  static drillsim::Schema schema() {
    using drillsim::integer;
    using drillsim::real;
    drillsim::Schema schema = {
        integer("samples", "Monte Carlo samples (seed 3.6.2: 200); 1 when the bit torque is deterministic")
            .at_least(1)
            .otherwise(std::int64_t{200}),
        real("dt", "s", "time step (Table 3.2: 2e-4); checked against the integrator's stability limit")
            .above(0.0)
            .otherwise(2.0e-4),
        real("duration", "s", "simulated span from rest (the seed's instants 184.2 s and 186.7 s need >= 190 s)")
            .above(0.0)
            .otherwise(190.0),
        real("output_interval", "s", "spacing of the stored histories (a multiple of dt; decimation)")
            .above(0.0)
            .otherwise(0.02),
        real("output_start", "s", "first stored output time").at_least(0.0).otherwise(0.0),
        real("output_end", "s", "last stored output time (default: the end of the run)").optional_without_default(),
        real("analysis_start", "s",
             "start of the window of the stick fraction and cycle statistics (after the "
             "transient from rest)")
            .at_least(0.0)
            .otherwise(100.0),
        real("leave_reference_time", "s",
             "the representative slip stage is the main one starting nearest this "
             "instant (seed 3.6.2: leaves stick at 184.2 s, enters at 186.7 s)")
            .at_least(0.0)
            .otherwise(184.2),
        real("representative_slip_fraction", "1",
             "a slip is a main one (a representative point) when it lasts at "
             "least this fraction of the reference's longest slip")
            .within(0.0, 1.0)
            .otherwise(0.5),
        drillsim::choice("initial_state", {"rest", "steady_slip"},
                         "rest: string at rest, top started at full speed, bit stuck; steady_slip: static twist "
                         "under the slip torque, rotating rigidly")
            .otherwise(std::string("rest")),
        real("density_start", "s", "first output of the density evolution (Fig 3.8)").at_least(0.0).otherwise(180.0),
        real("density_end", "s", "last output of the density evolution").at_least(0.0).otherwise(190.0),
        integer("density_angle_cells", "cells along the bit angle (eqs 3.18, 3.19)")
            .at_least(2)
            .otherwise(std::int64_t{60}),
        integer("density_speed_cells", "cells along the bit speed (eq 3.18)").at_least(2).otherwise(std::int64_t{40}),
        real("density_angle_min", "rad", "grid limit (default: from the data)").optional_without_default(),
        real("density_angle_max", "rad", "grid limit (default: from the data)").optional_without_default(),
        real("density_speed_min", "rad/s", "grid limit (default: from the data)").optional_without_default(),
        real("density_speed_max", "rad/s", "grid limit (default: from the data)").optional_without_default(),
        drillsim::choice("stick_cutting_torque", {"harmonic", "law"},
                         "cutting torque while the bit sticks: harmonic = a + b sin(N omega t) as in slip (eqs 3.5, "
                         "3.9); law = the bit-rock law's stick value (harmonic_cutting: a alone, eq 4.7)")
            .otherwise(std::string("harmonic")),
        drillsim::boolean("noise_in_stick",
                          "let xi also enter the stick condition (eq 3.9 read literally; the leave "
                          "instant then depends on dt); default: xi acts in slip only")
            .otherwise(false),
        drillsim::boolean("model_scalars",
                          "write the model's and the integrator's constants (model.*, integrator.*) "
                          "to summary.json (off in sweeps, where they would only repeat)")
            .otherwise(true),
        integer("transition_log_capacity",
                "stick/slip transitions reserved per sample; the log grows beyond it (nothing is dropped)")
            .at_least(16)
            .otherwise(std::int64_t{256}),
    };
    schema.push_back(drillsim::boolean("sample_table",
                                       "write table `samples`: each sample's stick fraction, from which a study "
                                       "with cases over a two-range sweep gives the paired standard errors of its "
                                       "difference maps (docs/control.md section 8)")
                         .otherwise(false));
    // The same keys and batches as monte_carlo's (drillsim/adaptive_sampling.hpp): `samples` is the first batch.
    drillsim::adaptive::add_parameters(schema);
    return schema;
  }

  static std::vector<drillsim::Slot> slots() {
    using drillsim::PluginKind;
    return {
        {"model", PluginKind::element_model, true, false, "torsional string (torsional_bar)"},
        {"bit_rock", PluginKind::bit_rock_law, false, false, "cutting + friction torque at the bit (harmonic_cutting)"},
        {"friction", PluginKind::friction_law, false, false, "friction law of the bit (exponential or coulomb)"},
        {"integrator", PluginKind::solver, true, false, "time integrator (central_difference or newmark)"},
        {"random",
         PluginKind::random_input,
         false,
         true,
         "random.bit_torque: xi(t) in N m (white_noise, eq 3.9); random.static_friction: mu1 per sample",
         drillsim::RandomNature::any,
         {{"bit_torque", drillsim::RandomNature::process, false, "xi(t) in N m, eq 3.9 (white_noise)"},
          {"static_friction", drillsim::RandomNature::variable, false, "mu1 per sample (gaussian)"}}},
        {"controller", PluginKind::controller, false, false,
         "top-drive controller: the motor torque on the model's top node each step (torsional_bar top_drive = "
         "\"controller\")"},
    };
  }

  explicit TorsionalMonteCarlo(const drillsim::ParameterSet& p)
      : p_(p),
        adaptive_(drillsim::adaptive::read_settings(p, static_cast<std::uint64_t>(p.integer("samples")),
                                                    adaptive_quantity_names())) {}

  Status validate(drillsim::StudyContext& context, drillsim::ConfigReport& report) noexcept override {
    try {
      // The components and the stability limit are checked whatever the timing rules found, so that every
      // broken rule is reported at once.
      const bool timed = plan_timing(report);
      const auto* model = context.get<drillsim::ElementModel>("model");
      if (model != nullptr &&
          !drillsim::require_dof_roles(report, *model, {drillsim::dof_roles::bit_torsional}, "the bit-rock law"))
        return Status::ok();
      if (model != nullptr && !check_drive(*model, context, report)) return Status::ok();
      const torsional::StringSetup setup =
          torsional::make_setup(context, dt_, p_.text("stick_cutting_torque") == "harmonic");
      if (!timed) return Status::ok();
      const auto samples =
          static_cast<double>(!setup.random() ? 1
                                              : (adaptive_.enabled() ? static_cast<std::int64_t>(adaptive_.max_samples)
                                                                     : p_.integer("samples")));
      drillsim::require_memory(
          report, adaptive_.enabled() && setup.random() ? "max_samples" : "samples",
          8.0 * samples * static_cast<double>(torsional::values_per_sample(options_)),
          number(samples) + " samples x " + std::to_string(torsional::values_per_sample(options_)) + " stored values");
    } catch (const std::exception& error) {
      return Status::invalid(error.what());
    }
    return Status::ok();
  }

  Status run(drillsim::StudyContext& context) noexcept override {
    try {
      drillsim::RunReport report(context);
      if (!plan_timing(report)) return report.status();
      return run_checked(context);
    } catch (const std::exception& error) {
      return Status::invalid(error.what());
    }
  }

 private:
  /// One drive per top: a model with a controlled top needs a [controller], and a [controller] a controlled top.
  /// Reported at the table at fault (file and line). False when either rule is broken.
  static bool check_drive(const drillsim::ElementModel& model, drillsim::StudyContext& context,
                          drillsim::ConfigReport& report) {
    bool controlled = false;
    for (const drillsim::BoundaryDrive& drive : model.drives())
      controlled = controlled || drive.kind == drillsim::BoundaryDrive::Kind::controller_torque;
    const bool has_controller = context.get<drillsim::Controller>("controller") != nullptr;
    if (controlled && !has_controller)
      report.error_at("model", "top_drive",
                      "this model's top drive is driven by a controller (top_drive = \"controller\") and the config "
                      "has no [controller] table (e.g. plugin = \"pi_speed\"); without one the top would run free");
    if (!controlled && has_controller)
      report.error_at("controller", "plugin",
                      "the model prescribes its top speed and the config has a [controller] that would drive it too "
                      "(rule: one drive; torsional_bar takes top_drive = \"controller\", frame = \"real\")");
    return controlled == has_controller;
  }

  /// The step counts and output windows from the parameters; every broken rule is reported (not only the first),
  /// so a config is mended in one edit. False when any rule is broken.
  bool plan_timing(drillsim::ConfigReport& report) {
    const drillsim::ParameterSet& p = p_;
    bool ok = true;
    const auto fail = [&](const std::string& key, const std::string& message) {
      report.error(key, message);
      ok = false;
    };
    dt_ = p.real("dt");
    duration_ = p.real("duration");
    steps_ = whole_steps(report, "duration", duration_, dt_);
    stride_ = whole_steps(report, "output_interval", p.real("output_interval"), dt_);
    if (steps_ == 0 || stride_ == 0) return false;
    if (stride_ > steps_) fail("output_interval", "is longer than 'duration' (rule: at least one stored output)");
    const double output_end = p.has("output_end") ? p.real("output_end") : duration_;
    ok = require_within(report, "output_start", p.real("output_start"), 0.0, duration_, "the run") && ok;
    ok = require_within(report, "output_end", output_end, p.real("output_start"), duration_,
                        "the run from output_start") &&
         ok;
    const std::size_t first = whole_steps(report, "output_start", p.real("output_start"), dt_, false);
    if (!ok) return false;
    const std::size_t last = static_cast<std::size_t>(std::floor(output_end / dt_ + 1e-9));
    options_.output_first = (first + stride_ - 1) / stride_ * stride_;
    options_.output_count = last >= options_.output_first ? (last - options_.output_first) / stride_ + 1 : 0;
    if (options_.output_count == 0)
      fail("output_interval", "'output_start' .. 'output_end' holds no output time of spacing " +
                                  number(p.real("output_interval")) + " s");
    options_.steps = steps_;
    options_.output_stride = stride_;
    options_.initial =
        p.text("initial_state") == "steady_slip" ? torsional::InitialState::steady_slip : torsional::InitialState::rest;
    options_.log_capacity = static_cast<std::size_t>(p.integer("transition_log_capacity"));
    if (!(p.real("analysis_start") < duration_))
      fail("analysis_start", number(p.real("analysis_start")) +
                                 " s leaves no analysis window before 'duration' = " + number(duration_) + " s");
    options_.analysis_start = p.real("analysis_start");
    ok =
        require_within(report, "leave_reference_time", p.real("leave_reference_time"), 0.0, duration_, "the run") && ok;
    options_.representative_fraction = p.real("representative_slip_fraction");
    options_.noise_in_stick = p.boolean("noise_in_stick");
    if (options_.output_count > 0) {
      const double output_begin = static_cast<double>(options_.output_first) * dt_;
      const double output_last =
          static_cast<double>(options_.output_first + (options_.output_count - 1) * stride_) * dt_;
      ok = require_within(report, "density_start", p.real("density_start"), output_begin, output_last,
                          "the stored outputs") &&
           ok;
      ok = require_within(report, "density_end", p.real("density_end"), p.real("density_start"), output_last,
                          "the stored outputs from density_start") &&
           ok;
    }
    for (const char* key : {"density_angle_min", "density_angle_max", "density_speed_min", "density_speed_max"})
      grid_limit_[key] = p.has(key) ? p.real(key) : std::numeric_limits<double>::quiet_NaN();
    if (p.has("density_angle_min") != p.has("density_angle_max"))
      fail(p.has("density_angle_min") ? "density_angle_min" : "density_angle_max",
           "'density_angle_min' and 'density_angle_max' must be given together");
    if (p.has("density_speed_min") != p.has("density_speed_max"))
      fail(p.has("density_speed_min") ? "density_speed_min" : "density_speed_max",
           "'density_speed_min' and 'density_speed_max' must be given together");
    return ok;
  }

  Status run_checked(drillsim::StudyContext& context) {
    const torsional::StringSetup setup =
        torsional::make_setup(context, dt_, p_.text("stick_cutting_torque") == "harmonic");
    auto& sink = context.results();
    const bool random = setup.random();
    auto samples = static_cast<std::uint64_t>(p_.integer("samples"));
    if (!random && adaptive_.enabled())
      context.warn("adaptive stopping is off: the inputs are deterministic, so one sample is the whole answer");
    if (!random && samples > 1)
      context.warn(
          "the inputs are deterministic (no [random.*] input with a positive variance): one sample is run "
          "instead of " +
          std::to_string(samples));

    torsional::Histories base;
    base.points = options_.output_count;
    base.top_speed = setup.top_speed;
    for (std::size_t k = 0; k < base.points; ++k)
      base.times.push_back(static_cast<double>(options_.output_first + k * stride_) * dt_);

    // Deterministic reference.
    torsional::RunOptions reference_options = options_;
    reference_options.leave_reference = p_.real("leave_reference_time");
    reference_options.minimum_slip = -1.0;
    reference_options.context = &context;
    const std::size_t values = torsional::values_per_sample(options_);
    std::vector<double> reference(values);
    context.progress("deterministic reference", 0.0);
    std::vector<torsional::TransitionRecord> transitions;
    DRILLSIM_TRY(torsional::run_block(setup, reference_options, 0, 1, false, reference.data(), &transitions));
    context.progress("deterministic reference", 1.0);
    const double* ref_summary = reference.data() + 3 * options_.output_count;
    torsional::Histories reference_histories = base;
    reference_histories.data = reference.data();
    reference_histories.samples = 1;
    reference_histories.values = values;
    torsional::write_deterministic(sink, reference_histories);
    torsional::write_transitions(sink, transitions);

    const std::string det = random ? "deterministic." : "";
    const auto put = [&](const std::string& key, double value) {
      if (std::isfinite(value)) sink.scalar(key, value);
    };
    put(det + "stick_fraction", ref_summary[torsional::stick_fraction]);
    put(det + "stick_ratio", ref_summary[torsional::stick_ratio]);
    put(det + "leave_stick_count", ref_summary[torsional::leaves]);
    put(det + "main_slip_count", ref_summary[torsional::main_slips]);
    put(det + "leave_stick_time_s", ref_summary[torsional::leave_near]);
    put(det + "enter_stick_time_s", ref_summary[torsional::enter_near]);
    put(det + "slip_duration_s", ref_summary[torsional::slip_duration]);
    put(det + "stick_duration_s", ref_summary[torsional::stick_duration]);
    put(det + "period_s", ref_summary[torsional::period]);
    // Severity over the analysis window, the window of the stick fraction (docs/stick-slip.md).
    put(det + "stick_slip_severity_1",
        torsional::severity_per_sample(reference_histories, options_.analysis_start, duration_).front());
    if (ref_summary[torsional::lost_transitions] > 0.0)
      context.warn("the deterministic run had more transitions than solver.transition_log_capacity");

    if (p_.boolean("model_scalars")) {
      put("integrator.dt_s", dt_);
      put("integrator.dt_limit_s", setup.plan->stability().dt_limit);
      put("integrator.omega_max_rad_s", setup.plan->stability().omega_max);
      put("integrator.damping_ratio_at_omega_max", setup.plan->stability().damping_ratio_at_max);
      for (Eigen::Index k = 0; k < std::min<Eigen::Index>(3, setup.spectrum.frequencies.size()); ++k) {
        put("model.natural_frequency_" + std::to_string(k + 1) + "_rad_s", setup.spectrum.frequencies(k));
        put("model.damping_ratio_" + std::to_string(k + 1), setup.spectrum.damping_ratios(k));
      }
      for (const auto& [name, value] : setup.model->derived_quantities()) put("model." + name, value);
      put("steps", static_cast<double>(steps_));
    }
    if (setup.controlled) {
      for (const auto& [name, value] : setup.controller->gains()) put("controller." + name, value);
      put(det + "controller.saturated_step_fraction",
          ref_summary[torsional::saturated_steps] / static_cast<double>(steps_));
      put(det + "controller.top_speed_error_max_rad_s", ref_summary[torsional::top_speed_error_max]);
      put(det + "controller.surface_torque_change_max_N_m", ref_summary[torsional::surface_torque_change]);
      put(det + "controller.angular_momentum_end_N_m_s", ref_summary[torsional::angular_momentum_end]);
      if (ref_summary[torsional::saturated_steps] > 0.0)
        context.warn("the deterministic run's top drive was at its torque or power limit in " +
                     number(ref_summary[torsional::saturated_steps] / static_cast<double>(steps_) * 100.0) +
                     " % of the steps: its response there is the drive's limit");
    }

    // The representative window: the deterministic leave -> enter around the references (Fig 3.7).
    const double leave_ref = ref_summary[torsional::leave_near];
    const double enter_after = leave_ref + ref_summary[torsional::slip_duration];
    const bool has_cycle = std::isfinite(leave_ref) && std::isfinite(enter_after);
    const double window_begin = has_cycle ? leave_ref : p_.real("density_start");
    const double window_end = has_cycle ? enter_after : p_.real("density_end");

    if (!random) {
      if (p_.boolean("model_scalars")) put("samples", 1.0);
      return Status::ok();
    }

    torsional::RunOptions mc_options = options_;
    mc_options.context = &context;
    mc_options.leave_reference = std::isfinite(leave_ref) ? leave_ref : p_.real("leave_reference_time");
    mc_options.minimum_slip = std::isfinite(ref_summary[torsional::longest_slip])
                                  ? options_.representative_fraction * ref_summary[torsional::longest_slip]
                                  : -1.0;
    std::vector<double> results;
    const auto kernel = [&](std::uint64_t first, std::size_t count, double* out) -> Status {
      return torsional::run_block(setup, mc_options, first, count, true, out);
    };
    // Batches are whole sample ranges of the same counter-based streams, so a run that stops adaptively at n
    // samples is the fixed run of n samples, bit for bit.
    drillsim::adaptive::Outcome outcome;
    DRILLSIM_TRY(drillsim::adaptive::map_samples(context, adaptive_, samples, values, kernel,
                                                 adaptive_quantities(base, values), results, outcome));
    drillsim::adaptive::report(context, outcome);
    samples = results.size() / values;  // `samples`, or what adaptive stopping ran

    torsional::Histories histories = base;
    histories.data = results.data();
    histories.samples = static_cast<std::size_t>(samples);
    histories.values = values;
    torsional::write_mean_response(sink, histories);
    if (has_cycle) torsional::write_phase_plane(sink, histories, reference_histories, window_begin, window_end);
    torsional::DensityGrid grid;
    grid.angle_cells = static_cast<std::size_t>(p_.integer("density_angle_cells"));
    grid.speed_cells = static_cast<std::size_t>(p_.integer("density_speed_cells"));
    grid.angle_min = grid_limit_.at("density_angle_min");
    grid.angle_max = grid_limit_.at("density_angle_max");
    grid.speed_min = grid_limit_.at("density_speed_min");
    grid.speed_max = grid_limit_.at("density_speed_max");
    const double snapshot =
        has_cycle ? 0.5 * (window_begin + window_end) : 0.5 * (p_.real("density_start") + p_.real("density_end"));
    torsional::write_density(sink, histories, grid, p_.real("density_start"), p_.real("density_end"), snapshot);

    // Per-sample summaries: stick fraction, and the instants of Fig 3.9 as SampleSets.
    std::vector<double> fraction, leave, enter, slip;
    double lost = 0.0;
    std::size_t without_stick = 0;
    for (std::uint64_t s = 0; s < samples; ++s) {
      const double* summary = results.data() + s * values + 3 * options_.output_count;
      fraction.push_back(summary[torsional::stick_fraction]);
      if (std::isfinite(summary[torsional::leave_near])) leave.push_back(summary[torsional::leave_near]);
      if (std::isfinite(summary[torsional::enter_near])) enter.push_back(summary[torsional::enter_near]);
      if (std::isfinite(summary[torsional::slip_duration])) slip.push_back(summary[torsional::slip_duration]);
      if (summary[torsional::leaves] == 0.0 && summary[torsional::stick_time] == 0.0) ++without_stick;
      lost += summary[torsional::lost_transitions];
    }
    if (lost > 0.0)
      context.warn(std::to_string(static_cast<long long>(lost)) +
                   " transitions exceeded solver.transition_log_capacity and were not logged");
    if (setup.controlled) write_controller(context, results, values, samples);
    const drillsim::stats::Moments f = drillsim::stats::moments(fraction.data(), fraction.size());
    put("samples", static_cast<double>(samples));
    put("stick_fraction", f.mean);
    put("stick_fraction_stderr", f.mean_stderr);
    put("samples_without_stick", static_cast<double>(without_stick));
    if (p_.boolean("sample_table")) {
      drillsim::Table table;
      table.name = "samples";
      table.doc = "each sample's stick fraction: their mean is the summary's stick_fraction";
      table.columns = {{"sample", "1", {}}, {"stick_fraction", "1", fraction}};
      for (std::uint64_t s = 0; s < samples; ++s) table.columns[0].values.push_back(static_cast<double>(s));
      sink.table(std::move(table));
    }
    put("leave_reference_time_s", mc_options.leave_reference);
    if (mc_options.minimum_slip >= 0.0) put("minimum_main_slip_s", mc_options.minimum_slip);
    const auto publish = [&](const std::string& name, const std::string& doc, std::vector<double> v) {
      if (v.empty()) return;
      drillsim::SampleSet set;
      set.name = name;
      set.unit = "s";
      set.doc = doc;
      set.values = std::move(v);
      sink.samples(std::move(set));
    };
    publish("leave_stick_time_s", "start of the main slip nearest the deterministic one (Fig 3.9a)", std::move(leave));
    publish("enter_stick_time_s", "end of that slip, entering stick (Fig 3.9b)", std::move(enter));
    publish("slip_duration_s", "duration of that slip", std::move(slip));
    // Per-sample stick-slip severity; the analysis post-processors give its moments, percentiles and density.
    std::vector<double> severity;
    for (double v : torsional::severity_per_sample(histories, options_.analysis_start, duration_))
      if (std::isfinite(v)) severity.push_back(v);
    if (severity.size() < static_cast<std::size_t>(samples))
      put("stick_slip_severity_undefined_samples", static_cast<double>(samples - severity.size()));
    if (!severity.empty()) {
      drillsim::SampleSet set;
      set.name = "stick_slip_severity_1";
      set.unit = "1";
      set.doc = "stick-slip severity (max - min) / (2 mean) of the bit speed per cycle over the analysis window";
      set.values = std::move(severity);
      sink.samples(std::move(set));
    }
    return Status::ok();
  }

  /// The Monte Carlo's drive statistics: how often the drive was at its limit, and the top speed's largest error.
  void write_controller(drillsim::StudyContext& context, const std::vector<double>& results, std::size_t values,
                        std::uint64_t samples) const {
    double steps = 0.0, ever = 0.0;
    std::vector<double> error;
    for (std::uint64_t s = 0; s < samples; ++s) {
      const double* summary = results.data() + s * values + 3 * options_.output_count;
      steps += summary[torsional::saturated_steps];
      ever += summary[torsional::saturated_steps] > 0.0 ? 1.0 : 0.0;
      error.push_back(summary[torsional::top_speed_error_max]);
    }
    auto& sink = context.results();
    const double total = static_cast<double>(steps_) * static_cast<double>(samples);
    sink.scalar("controller.saturated_step_fraction", steps / total);
    sink.scalar("controller.samples_saturated_fraction", ever / static_cast<double>(samples));
    const drillsim::stats::Moments e = drillsim::stats::moments(error.data(), error.size());
    sink.scalar("controller.top_speed_error_max_rad_s", e.mean);
    sink.scalar("controller.top_speed_error_max_rad_s_stderr", e.mean_stderr);
    if (steps > 0.0)
      context.warn("the top drive was at its torque or power limit in " + number(steps / total * 100.0) +
                   " % of the steps (controller.saturated_step_fraction): its response there is the drive's limit");
  }

  /// The adaptive stopping quantities, in the order of adaptive_quantities().
  static std::vector<std::string> adaptive_quantity_names() {
    return {"stick_slip_probability", "stick_fraction", "severity_index"};
  }
  /// Per sample: 1{the bit stuck in the analysis window} (its mean is the share of samples with stick), the stick
  /// fraction, the severity index of the bit speed over the window (NaN where undefined, left out as in the
  /// summary's statistics).
  [[nodiscard]] std::vector<drillsim::adaptive::Quantity> adaptive_quantities(const torsional::Histories& base,
                                                                              std::size_t values) const {
    const std::vector<std::string> names = adaptive_quantity_names();
    const std::size_t summary = 3 * options_.output_count;
    const double begin = options_.analysis_start, end = duration_;
    const auto stuck = [summary](const double* row) {
      return row[summary + torsional::leaves] > 0.0 || row[summary + torsional::stick_time] > 0.0 ? 1.0 : 0.0;
    };
    const auto severity = [base, values, begin, end](const double* row) {
      torsional::Histories one = base;
      one.data = row;
      one.samples = 1;
      one.values = values;
      return torsional::severity_per_sample(one, begin, end).front();
    };
    return {{names[0], stuck},
            drillsim::adaptive::column(names[1], summary + torsional::stick_fraction),
            {names[2], severity}};
  }

  drillsim::ParameterSet p_;
  drillsim::adaptive::Settings adaptive_ = {};
  double dt_ = 0.0, duration_ = 0.0;
  std::size_t steps_ = 0, stride_ = 1;
  torsional::RunOptions options_;
  std::map<std::string, double> grid_limit_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(TorsionalMonteCarlo, "torsional_monte_carlo", "1.0.0",
                       "torsional FEM drillstring with bit stick-slip under white-noise bit torque, Monte Carlo (ch 3)")
