// Solver `monte_carlo`: Monte Carlo of any ElementModel (its linear part, nonlinear force, drives and friction
// contacts, drillsim/element_model.hpp) under any random input at its `excitation` DOF, stepped by a stochastic
// scheme chosen in the config (engines/model/model_system.hpp: semi-implicit Euler-Maruyama or stochastic Heun), a
// block of samples at a time in structure-of-arrays layout. It reports the stationary moments of the response DOF -
// mean, E[x^2] and P(x < 0) of the displacement (second-order models) and of the rate - as averages over the
// window [statistics_start, duration] of each sample, with standard errors over the independent samples. With
// `reference`, it compares them with an exact value (engines/model/stationary_reference.hpp) and writes the z-scores:
// the benchmarks of configs/benchmarks/ (docs/benchmarks.md).
// With contact_model = "stick_slip" the friction contacts stick and slip (engines/model/contact_events.hpp: the seed's
// rule through drillsim/stick_slip.hpp) under any drive and input, and the solver also reports per sample the stick
// ratio, whether it has stick-slip (a complete stick-slip cycle in the window), the severity index of the bit's
// sliding speed and its slip phases (leave stick -> next entry, those cut by the window's ends counted apart: mean
// and first duration, mc::slip_phases); an optional [controller] then drives the model's `top` DOF with the motor
// torque it sets each step from the measured top speed and surface torque (docs/control.md). With [integrator]
// central_difference or newmark the same stick-slip rule and controller run through the structural stepper
// (engines/model/structural_stepping.hpp). With initial_state = "leave_stick" (a one-DOF model with one contact: seed
// chapter 4) every sample leaves stick at the deterministic cycle's leave instant t1 at its own static capacity, and
// the solver reports the stick mass and each DOF's moments at the marked instants t0..t13 (leave_stick.hpp), and with
// the grid keys x_min..v_cells the chapter solver's phase-plane densities, marginals and statistics (phase_maps.hpp).
// With event_statistics = true it also writes the chapter solver's per-sample event statistics (period, slip and stick
// durations, R, the entry position x = q / 2 pi, the severity sampled at every step) as its sample sets, mc.* keys and
// density tables (engines/model/event_statistics.hpp).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <drillsim/adaptive_sampling.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <drillsim/stick_slip.hpp>
#include <drillsim/time_integrator.hpp>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "engines/model/closed_loop_linearisation.hpp"
#include "engines/model/contact_events.hpp"
#include "engines/model/event_statistics.hpp"
#include "engines/model/model_setup.hpp"
#include "engines/model/model_system.hpp"
#include "engines/model/moment_keys.hpp"
#include "engines/model/stationary_reference.hpp"
#include "engines/model/structural_stepping.hpp"
#include "leave_stick.hpp"
#include "phase_maps.hpp"

namespace {

using drillsim::Status;
namespace mc = drillsim::model_mc;
namespace stick_slip = drillsim::stick_slip;

constexpr std::size_t window_values = 6;  // x, x^2, 1{x<0}, v, v^2, 1{v<0}, averaged over the window
constexpr std::size_t values_per_sample = window_values + 2;  // and the final x, v
// With stick events: stick ratio, 1{stick-slip}, severity index, steps the drive was at a limit, and the sample's
// static and kinetic friction coefficients (the law's own unless [static_friction] / [kinetic_friction] draw them),
// and the slip phases in the window (mc::slip_phases): their mean duration, the first one's, how many were complete
// and how many the window's ends cut, its entries into stick by the stick-line crossing draw, and its stick fraction
// (time in stick over the window, the FEM chapter's stick_fraction).
constexpr std::size_t stick_values = 12;

class MonteCarlo final : public mc::ContractSolver<MonteCarlo> {
 public:
  static drillsim::Schema schema() {
    using drillsim::real;
    drillsim::Schema schema = {
        drillsim::integer("samples", "independent samples").at_least(2).otherwise(std::int64_t{1000}),
        real("dt", "s", "time step").above(0.0),
        real("duration", "s", "simulated time span of each sample").above(0.0),
        real("statistics_start", "s", "start of the averaging window (the transient from rest is left out)")
            .at_least(0.0),
        drillsim::integer("record_every", "steps between the values the window averages")
            .at_least(1)
            .otherwise(std::int64_t{1}),
        drillsim::choice("scheme", {"heun", "euler_maruyama"},
                         "deprecated (warns; removed in the next release): write [integrator] plugin = "
                         "\"stochastic_heun\" or \"euler_maruyama\" instead. Without either, stochastic Heun")
            .optional_without_default(),
        drillsim::text("response_dof", "DOF role whose statistics are reported").otherwise(std::string("response")),
        drillsim::choice("reference", {"none", "fokker_planck", "lyapunov"},
                         "exact stationary moments to compare with: the Fokker-Planck density of a one-DOF "
                         "system with a potential, or the Lyapunov covariance of a linear model (white noise)")
            .otherwise(std::string("none")),
        drillsim::choice("contact_model", {"slip_only", "stick_slip"},
                         "slip_only: contact forces without a stick state (white noise on the contact DOF only); "
                         "stick_slip: the contacts stick and slip by the seed's rule (eqs 4.10, 4.21-4.23)")
            .otherwise(std::string("slip_only")),
        drillsim::choice(
            "initial_state", {"rest", "steady_rotation", "leave_stick", "string_at_rest"},
            "rest: every DOF at rest but the driven ones; steady_rotation (contact_model = stick_slip): "
            "every DOF turning at the model's top speed (in a rotating-ground model without a top DOF, "
            "sdof_torsional: with the fixed top), the string wound to carry the steady torque, the "
            "contacts slipping (the state a linear stability analysis perturbs); leave_stick "
            "(contact_model = stick_slip, a one-DOF model with one contact): every sample on the stick "
            "line at t0, leaving stick at the deterministic cycle's leave instant t1 at its own static "
            "capacity (eq 4.23, Fig 4.4), with the state reported at the marked instants t0..t13; string_at_rest "
            "(contact_model = stick_slip): the string at rest in the ground's frame, the top started "
            "at full speed, the contacts stuck (seed chapter 3's start; in a rotating-ground model, "
            "torsional_bar's frame = seed, every free DOF turns with the rock)")
            .otherwise(std::string("rest")),
        real("leave_stick_search_duration", "s",
             "initial_state = leave_stick: the deterministic run from rest in which the stick-slip cycle (its leave "
             "instant t1 and slip duration) is found")
            .above(0.0)
            .otherwise(120.0),
        drillsim::boolean("stick_line_crossings",
                          "contact_model = stick_slip: a slipping contact whose sliding speed is beyond the stick band "
                          "at both ends of a step enters stick with the Brownian-bridge probability exp(-2 d0 d1 / (G "
                          "dt)), G = 2 pi S0 / M^2 (white noise on the contact DOF only; docs/path-integration.md "
                          "2.1); off: the band is tested at the step ends only, an error of order sqrt(dt)")
            .otherwise(false),
    };
    drillsim::adaptive::add_parameters(schema);
    add_linear_check_parameters(schema);
    mc::add_phase_map_parameters(schema);
    schema.push_back(drillsim::choice("stick_cutting_torque", {"law", "harmonic"},
                                      "a bit-rock contact's cutting torque in stick: law: the law's stick value a (eq "
                                      "4.7, seed chapter 4); harmonic: a + b sin(N omega t) in both stages (eq 3.9, "
                                      "seed chapter 3; contact_model = stick_slip)")
                         .otherwise(std::string("law")));
    schema.push_back(drillsim::boolean(
                         "event_statistics",
                         "contact_model = stick_slip: the chapter-4 Monte Carlo's per-sample event statistics of the "
                         "reported contact over the window (seed Figs 4.12-4.14, 4.17-4.24): sample sets and mc.* keys "
                         "period_s, slip_duration_s, stick_duration_s, mean_period_s (s), stick_ratio (1, eq 4.40), "
                         "stick_entry_x (1: revolutions q / 2 pi of a rotation DOF, the seed's x; not written for a "
                         "translation), stick_slip_severity_1 (1, sampled at every step), their mc/*_density tables, "
                         "mc.samples, mc.fraction_with_stick_slip, mc.fraction_never_stuck (docs/architecture.md)")
                         .otherwise(false));
    schema.push_back(drillsim::boolean("sample_table",
                                       "write table `samples`: each sample's stick-slip indicator, stick ratio and "
                                       "severity index (contact_model = stick_slip), from which a study with cases "
                                       "over a two-range sweep gives the paired standard errors of its difference "
                                       "maps (docs/control.md section 8)")
                         .otherwise(false));
    return schema;
  }
  static std::vector<drillsim::Slot> slots() {
    return {{"model", drillsim::PluginKind::element_model, true, false, "any element model (ABI 4 contract)"},
            {"excitation", drillsim::PluginKind::random_input, true, false,
             "random force at the model's 'excitation' DOF (N, or N m on a rotation)"},
            {"friction", drillsim::PluginKind::friction_law, false, false,
             "the law of the model's friction contacts (required when the model has one)"},
            {"bit_rock", drillsim::PluginKind::bit_rock_law, false, false,
             "the law of the model's bit-rock contact (sdof_torsional): a cutting torque plus the [friction] law's "
             "W r_b mu sgn (harmonic_cutting, eqs 4.7-4.8)"},
            {"controller", drillsim::PluginKind::controller, false, false,
             "top-drive controller: the motor torque at the model's `top` DOF each step (contact_model = "
             "stick_slip)"},
            {"integrator", drillsim::PluginKind::solver, false, false,
             "time integrator: stochastic_heun (the default) or euler_maruyama for any model; central_difference or "
             "newmark for a second-order model (a [controller] and random friction coefficients: see docs/plugins.md)"},
            {"static_friction", drillsim::PluginKind::random_input, false, false,
             "the friction law's static coefficient mu_s (mu1) per sample, eq 4.23 (unit \"1\"; contact_model = "
             "stick_slip)",
             drillsim::RandomNature::variable},
            {"kinetic_friction", drillsim::PluginKind::random_input, false, false,
             "the friction law's kinetic coefficient per sample (coulomb's mu2, eq 4.8; exponential's mu_c, eq 3.8; "
             "unit \"1\"; contact_model = stick_slip)",
             drillsim::RandomNature::variable}};
  }

  explicit MonteCarlo(const drillsim::ParameterSet& p)
      : samples_(static_cast<std::uint64_t>(p.integer("samples"))),
        dt_(p.real("dt")),
        duration_(p.real("duration")),
        start_(p.real("statistics_start")),
        record_every_(static_cast<std::uint64_t>(p.integer("record_every"))),
        scheme_given_(p.has("scheme")),
        scheme_(!scheme_given_ || p.text("scheme") == "heun" ? mc::Scheme::heun : mc::Scheme::euler_maruyama),
        response_role_(p.text("response_dof")),
        reference_(p.text("reference")),
        stick_(p.text("contact_model") == "stick_slip"),
        steady_start_(p.text("initial_state") == "steady_rotation"),
        leave_start_(p.text("initial_state") == "leave_stick"),
        string_rest_(p.text("initial_state") == "string_at_rest"),
        search_duration_(p.real("leave_stick_search_duration")),
        sample_table_(p.boolean("sample_table")),
        crossings_(p.boolean("stick_line_crossings")),
        harmonic_in_stick_(p.text("stick_cutting_torque") == "harmonic"),
        event_statistics_(p.boolean("event_statistics")) {
    if (harmonic_in_stick_ && !stick_)
      throw drillsim::ParameterError("stick_cutting_torque",
                                     "\"harmonic\" sets the cutting torque in stick: it needs contact_model = "
                                     "\"stick_slip\"");
    if (sample_table_ && p.text("contact_model") != "stick_slip")
      throw drillsim::ParameterError("sample_table",
                                     "the per-sample table holds the stick-slip values: it needs "
                                     "contact_model = \"stick_slip\"");
    if (steady_start_ && !stick_)
      throw drillsim::ParameterError("initial_state", "\"steady_rotation\" needs contact_model = \"stick_slip\"");
    if (string_rest_ && !stick_)
      throw drillsim::ParameterError("initial_state", "\"string_at_rest\" needs contact_model = \"stick_slip\"");
    if (leave_start_ && !stick_)
      throw drillsim::ParameterError("initial_state", "\"leave_stick\" needs contact_model = \"stick_slip\"");
    if (crossings_ && !stick_)
      throw drillsim::ParameterError("stick_line_crossings",
                                     "the crossings enter stick: they need contact_model = "
                                     "\"stick_slip\"");
    if (event_statistics_ && !stick_)
      throw drillsim::ParameterError("event_statistics",
                                     "the event statistics are of the stick-slip transitions: they need "
                                     "contact_model = \"stick_slip\"");
    width_ = values_per_sample + (stick_ ? stick_values : 0) + (event_statistics_ ? mc::event_values : 0);
    steps_ = drillsim::whole_count(duration_, dt_, "dt", "the number of steps duration / dt");
    if (!(start_ < duration_))
      throw drillsim::ParameterError("statistics_start", "statistics_start = " + std::to_string(start_) +
                                                             " s is not below duration = " + std::to_string(duration_) +
                                                             " s (rule: a window)");
    first_recorded_ = static_cast<std::uint64_t>(std::ceil(start_ / dt_ - 1e-9));
    if (first_recorded_ == 0) first_recorded_ = record_every_;
    first_recorded_ = (first_recorded_ + record_every_ - 1) / record_every_ * record_every_;
    if (first_recorded_ > steps_)
      throw drillsim::ParameterError("record_every",
                                     "no recorded step falls inside the window (rule: record_every "
                                     "<= the steps from statistics_start to duration)");
    adaptive_ = drillsim::adaptive::read_settings(p, samples_, adaptive_quantity_names());
    read_linear_check(p);
    phase_maps_ = mc::read_phase_maps(p, leave_start_);
    if (adaptive_.enabled() && !stick_)
      throw drillsim::ParameterError("adaptive_quantities",
                                     "adaptive stopping in monte_carlo watches the stick-slip quantities: it needs "
                                     "contact_model = \"stick_slip\"");
  }

  friend class mc::ContractSolver<MonteCarlo>;

 private:
  struct Setup : mc::ModelSetup {
    mc::Scheme scheme = mc::Scheme::heun;  // the stochastic scheme (structural = false)
    // Its step: the [integrator] plugin's StochasticStepper, or the SDK's own for the scheme (no [integrator], or a
    // scheme plugin that only names its kind).
    const drillsim::StochasticStepper* stepper = nullptr;
    bool structural = false;                  // [integrator] is central_difference or newmark
    bool stochastic = true;                   // [integrator] is a stochastic scheme (or none: Heun)
    mc::StructuralPlan structural_plan = {};  // its plan for this model and dt
    mc::StickRule rule = {};
    std::size_t bit_contact = 0;  // the contact whose stick-slip is reported
    drillsim::Controller* controller = nullptr;
    std::size_t top = 0;
    std::size_t bit_speed_delay_steps = 0;  // the downhole measurement's delay / dt (controller->uses_bit_speed())
    std::vector<double> steady_q = {}, steady_v = {};  // initial_state = steady_rotation: one sample's state
    double steady_torque = 0.0;                        // the top's torque at steady rotation, N m
    double steady_speed = 0.0;       // the DOFs' speed at steady rotation in the model's frame, rad/s (0: ground frame)
    double ground_rest_speed = 0.0;  // initial_state = string_at_rest: the free DOFs' speed, rad/s
    // Random friction coefficients per sample (null: the law's own).
    const drillsim::RandomInput* static_input = nullptr;
    const drillsim::RandomInput* kinetic_input = nullptr;
    double kinetic_coefficient = 0.0;  // the law's own kinetic coefficient mu_k (far from stick)
    bool own_kinetic = true;           // false: the law's branch far from stick follows mu_s (no mu_k of its own)
    // Per contact, steady rotation: the twist per unit load at the contact DOF (K^-1 e_c, top fixed), and the
    // top torque it adds; a sample whose friction differs from the law's is wound by that much more or less.
    std::vector<std::vector<double>> steady_q_per_load = {};
    std::vector<double> steady_torque_per_load = {};
    // initial_state = leave_stick: the deterministic cycle's leave instant, the marked instants and where each falls
    // between two steps (leave_stick.hpp); the per-sample columns of the marked states: per mark the stick flag and
    // every DOF's coordinate and rate.
    mc::LeaveStickPlan leave = {};
    drillsim::sdof::ChapterCycle chapter = {};  // the chapter-4 cycle whose keys it also writes (null system: none)
    std::size_t marked_columns = 0;
    mc::PhaseMaps phase_maps = {};  // the grid keys, with omega_n from the model (phase_maps.hpp)
    mc::EventReport events = {};    // event_statistics: the contact DOF a rotation, omega_n of a one-DOF model
    // event_statistics: the severity's sliding speed is reference - v of the contact DOF times this sign (+1 in a
    // rotating-ground frame, u = Omega - v as the chapter's u = omega~ - v; -1 where the ground is fixed, u = v).
    double severity_sign = 1.0;
  };

  /// Every rule run_checked() relies on, before any sample is drawn.
  void check_rules(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    if (!mc::set_up_model(context, report, {"monte_carlo", response_role_, false, true, true, true}, dt_, setup))
      return;
    const drillsim::ElementModel* model = setup.system.model;
    auto* excitation = context.get<drillsim::RandomInput>("excitation");
    setup.system.harmonic_in_stick = harmonic_in_stick_;
    if (harmonic_in_stick_ && setup.system.bit_rock == nullptr)
      report.error("stick_cutting_torque",
                   "\"harmonic\" needs a model with a bit-rock contact and a [bit_rock] law (this config has none)");
    choose_integrator(context, report, *excitation, setup);

    // contact_model = slip_only: slip forces without a stick state (engines/model/model_system.hpp), right only
    // while white noise acts on each contact DOF, which leaves no stick phase of finite length. Anything else is
    // refused there; stick_slip handles the stick phase.
    const bool white = std::isfinite(setup.spectral_density);
    if (!stick_)
      for (const drillsim::ContactPoint& contact : setup.system.contacts)
        if (!white || contact.dof != setup.system.excitation_dof)
          report.error_at("model", "plugin",
                          "this model has a friction contact at DOF " + std::to_string(contact.dof) +
                              "; with contact_model = \"slip_only\" monte_carlo runs a contact only with white noise "
                              "acting on that DOF (no stick phase of finite length: docs/benchmarks.md); write "
                              "contact_model = \"stick_slip\" for stick-slip under other inputs");
    if (stick_) check_stick(*model, context, report, setup);
    if (event_statistics_ && stick_ && !setup.system.contacts.empty()) check_events(*model, report, setup);
    check_random_friction(context, report, setup);
    if (!stick_ && context.get<drillsim::Controller>("controller") != nullptr)
      report.error("contact_model",
                   "a [controller] drives the top with contact_model = \"stick_slip\" only (with "
                   "\"slip_only\" it would not act)");
    if (!setup.system.controlled_dofs.empty() && context.get<drillsim::Controller>("controller") == nullptr)
      report.error_at("model", "plugin",
                      "this model's top drive is driven by a controller (top_drive = \"controller\") and the config "
                      "has no [controller] table (e.g. plugin = \"pi_speed\"); without one the top would run free");
    const bool bit_rock = setup.system.bit_rock != nullptr &&
                          std::any_of(setup.system.contacts.begin(), setup.system.contacts.end(),
                                      [](const auto& c) { return c.law == drillsim::ContactPoint::Law::bit_rock; });
    if (bit_rock && steady_start_) {
      // Steady rotation needs a cutting torque constant in slip (eq 4.7 with b = 0): a + b sin(omega_1 t) has no
      // steady state. Probed at instants spread over many harmonic periods.
      for (const drillsim::ContactPoint& c : setup.system.contacts)
        for (double t : {0.1, 0.37, 1.3, 2.9, 7.1})
          if (c.law == drillsim::ContactPoint::Law::bit_rock &&
              !(mc::cutting_torque(setup.system, c, t, false) == mc::cutting_torque(setup.system, c, 0.0, false)))
            return report.error("initial_state",
                                "\"steady_rotation\" with a bit-rock contact needs a cutting torque constant in "
                                "slip: this one varies in time (a harmonic b sin(omega_1 t), eq 4.7), so there is no "
                                "steady state; use \"rest\" or \"leave_stick\", or harmonic_amplitude = 0");
    }
    if (bit_rock && linear_check_)
      report.error("linear_check",
                   "the linear check does not run a bit-rock contact: it linearises about every DOF at the top "
                   "speed, the stuck bit in this model's rotating-ground frame, and a harmonic cutting torque leaves "
                   "a periodic motion, not a steady one (docs/plugins.md)");
    if (steady_start_) steady_state(*model, report, setup);
    if (string_rest_) {
      const drillsim::OperatingPoint point = model->operating_point();
      const bool rotating = point.frame == drillsim::OperatingPoint::Frame::rotating_ground;
      if (rotating && !(point.top_speed > 0.0))
        report.error("initial_state", "\"string_at_rest\" in a rotating-ground model needs its top speed");
      setup.ground_rest_speed = rotating ? point.top_speed : 0.0;
      for (const drillsim::ContactPoint& c : setup.system.contacts)
        if (c.ground_speed != setup.ground_rest_speed)
          report.error("initial_state", "\"string_at_rest\": the contact at DOF " + std::to_string(c.dof) +
                                            " has ground speed " + std::to_string(c.ground_speed) +
                                            " rad/s, not the frame's " + std::to_string(setup.ground_rest_speed) +
                                            " rad/s, so it would not start stuck");
    }
    if (leave_start_ && stick_) plan_leave_stick(context, report, setup);  // its deterministic cycle: no crossings
    if (crossings_ && stick_) set_up_crossings(context, report, setup);
    setup.phase_maps = phase_maps_;
    mc::check_phase_maps(setup.system, report, setup.phase_maps);
    if (linear_check_ && !stick_)
      report.error("linear_check", "the linear check needs contact_model = \"stick_slip\" (a friction contact)");
    const double radius = !setup.stochastic ? 0.0 : mc::step_map_radius(setup.system, setup.scheme, dt_);
    if (radius > 1.0 + 1e-12)
      report.error("dt", "dt = " + std::to_string(dt_) + " s is above the " + mc::to_string(setup.scheme) +
                             " stability limit of the model's linear part, " +
                             std::to_string(mc::largest_stable_step(setup.system, setup.scheme, dt_)) +
                             " s (the one-step map's spectral radius is " + std::to_string(radius) + " > 1)");
    const double mean = excitation->mean(dt_), variance = excitation->variance(dt_);
    if (!std::isfinite(mean) || !std::isfinite(variance))
      report.error_at("excitation", "",
                      "its mean or variance at dt = " + std::to_string(dt_) + " s is not a finite number");
    mc::set_up_reference(report, reference_, setup);
    const std::uint64_t most = adaptive_.enabled() ? adaptive_.max_samples : samples_;
    drillsim::require_memory(report, adaptive_.enabled() ? "max_samples" : "samples",
                             8.0 * static_cast<double>(most) * static_cast<double>(width_ + setup.marked_columns),
                             std::to_string(most) + " samples x " + std::to_string(width_) + " values");
  }

  /// event_statistics: where its quantities have a meaning, said at check (never silently left out).
  void check_events(const drillsim::ElementModel& model, drillsim::ConfigReport& report, Setup& setup) const {
    const mc::ModelSystem& s = setup.system;
    const std::size_t dof = s.contacts[setup.bit_contact].dof;
    setup.events.rotation = mc::coordinate_unit(model, dof) == "rad";
    if (!setup.events.rotation)
      report.warning("event_statistics",
                     "the contact DOF's coordinate has unit '" + mc::coordinate_unit(model, dof) +
                         "', not a rotation: stick_entry_x (x = q / 2 pi, revolutions) is not written");
    if (s.dofs == 1 && s.stiffness(0, 0) > 0.0 && s.mass(0, 0) > 0.0)
      setup.events.natural_frequency = std::sqrt(s.stiffness(0, 0) / s.mass(0, 0));
    setup.severity_sign =
        model.operating_point().frame == drillsim::OperatingPoint::Frame::rotating_ground ? 1.0 : -1.0;
  }

  /// The rules of contact_model = stick_slip and of a [controller].
  void check_stick(const drillsim::ElementModel& model, drillsim::StudyContext& context, drillsim::ConfigReport& report,
                   Setup& setup) const {
    const Status rule = mc::make_stick_rule(setup.system, setup.rule);
    // A contact DOF coupled through M (torsional_bar's consistent mass, eq 3.2) is refused on both paths: on the
    // structural one the rule ran with that row uncoupled, but its deterministic FEM cycle then missed the re-stick
    // after each short slip (stick fraction 0.165 against torsional_monte_carlo's 0.209 over [10, 20] s, both
    // converged in dt), while the lumped mass agrees to 5e-7 (docs/architecture.md).
    if (!rule)
      return report.error_at("model", "plugin",
                             rule.message() +
                                 "; a lumped model serves (torsional_bar: mass = \"lumped\"): the stick rule with a "
                                 "mass-coupled contact DOF does not reproduce the chapter solver's cycle");
    if (setup.system.contacts.empty())
      report.error("contact_model", "\"stick_slip\" needs a model with a friction contact (this one has none)");
    for (std::size_t k = 0; k < setup.system.contacts.size(); ++k)
      if (static_cast<std::ptrdiff_t>(setup.system.contacts[k].dof) == model.dof(drillsim::dof_roles::bit_torsional))
        setup.bit_contact = k;
    setup.controller = context.get<drillsim::Controller>("controller");
    if (setup.controller == nullptr) return;
    if (!drillsim::require_dof_roles(report, model, {drillsim::dof_roles::top}, "the [controller]")) return;
    setup.top = static_cast<std::size_t>(model.dof(drillsim::dof_roles::top));
    for (const drillsim::BoundaryDrive& drive : model.drives())
      if (drive.dof == setup.top && drive.kind != drillsim::BoundaryDrive::Kind::controller_torque)
        return report.error_at("model", "plugin",
                               "the model drives its top DOF itself (a prescribed speed or torque) and the config has "
                               "a [controller] that would drive it too (rule: one drive; the two-inertia pendulum "
                               "takes top_drive = \"controller\")");
    const Status lumped = mc::check_lumped(setup.system, setup.top, "its top DOF");
    if (!lumped) return report.failed("model", lumped);
    if (setup.controller->uses_bit_speed()) {
      // A whole number of steps within 1e-9 relative, refused otherwise (never rounded: the delay sets the phase
      // lag the loop is tuned against), as torsional_monte_carlo does.
      const double delay = setup.controller->downhole_delay();
      if (!(delay >= 0.0) || !std::isfinite(delay))
        return report.error_at("controller", "measurement_delay",
                               std::to_string(delay) + " s (rule: a finite delay >= 0)");
      try {
        setup.bit_speed_delay_steps =
            delay > 0.0 ? static_cast<std::size_t>(drillsim::whole_count(delay, dt_, "controller.measurement_delay",
                                                                         "'measurement_delay' / 'solver.dt'"))
                        : 0;
      } catch (const drillsim::ParameterError& error) {
        return report.error_at("controller", "measurement_delay", error.what());
      }
    }
    const Status configured = setup.controller->configure(controller_setup(model, setup));
    if (!configured) report.failed("controller", configured);
  }

  /// initial_state = steady_rotation: every free DOF at the top speed Omega, the contacts slipping at Omega minus
  /// their ground speed with their kinetic friction, and the twist q solving K q = b - C Omega 1 - friction with
  /// the top's rotation 0 (K's rigid mode: a free top). The top's torque that holds this is the controller's start.
  /// A model in the rotating-ground frame without a `top` DOF (sdof_torsional: the top fixed, the rock turning at
  /// Omega, eq 4.1) turns with the top at q' = 0 and slips at -Omega: its whole K q = b - friction + cutting torque
  /// (a bit-rock contact's constant slip value, eq 4.7 with b = 0) is solved, no DOF held.
  void steady_state(const drillsim::ElementModel& model, drillsim::ConfigReport& report, Setup& setup) const {
    const mc::ModelSystem& s = setup.system;
    const double top_speed = model.operating_point().top_speed;
    if (!(top_speed > 0.0))
      return report.error("initial_state",
                          "\"steady_rotation\" needs the model's top speed (its operating point has none)");
    const std::ptrdiff_t top_role = model.dof(drillsim::dof_roles::top);
    const bool ground_frame =
        top_role < 0 && model.operating_point().frame == drillsim::OperatingPoint::Frame::rotating_ground;
    const double omega = ground_frame ? 0.0 : top_speed;
    setup.steady_speed = omega;
    const auto n = static_cast<Eigen::Index>(s.dofs);
    const Eigen::VectorXd v = Eigen::VectorXd::Constant(n, omega);
    Eigen::VectorXd f = s.load - s.damping * v;
    for (std::size_t k = 0; k < s.contacts.size(); ++k) {
      const drillsim::ContactPoint& c = s.contacts[k];
      double speed = std::abs(omega - c.ground_speed), mu = 0.0;
      drillsim::FrictionRequest request;
      request.count = 1;
      request.sliding_speed = &speed;
      request.coefficient = &mu;
      s.friction->kinetic(request);
      f(static_cast<Eigen::Index>(c.dof)) -= c.normal_force * c.lever_arm * mu * (omega > c.ground_speed ? 1.0 : -1.0);
      f(static_cast<Eigen::Index>(c.dof)) += mc::cutting_torque(s, c, 0.0, false);  // 0 for a friction contact
    }
    // Fix the top (or the first driven DOF) at q = 0 and solve the others' twist; none in the ground's frame.
    const Eigen::Index fixed = ground_frame ? -1 : top_role >= 0 ? static_cast<Eigen::Index>(top_role) : 0;
    std::vector<Eigen::Index> rest;
    for (Eigen::Index i = 0; i < n; ++i)
      if (i != fixed) rest.push_back(i);
    const auto m = static_cast<Eigen::Index>(rest.size());
    Eigen::MatrixXd K(m, m);
    Eigen::VectorXd g(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      g(i) = f(rest[i]);
      for (Eigen::Index j = 0; j < m; ++j) K(i, j) = s.stiffness(rest[i], rest[j]);
    }
    Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (m > 0 && !lu.isInvertible())
      return report.error("initial_state", "\"steady_rotation\": the string's stiffness below the top is singular");
    if (m > 0) {
      const Eigen::VectorXd twist = lu.solve(g);
      for (Eigen::Index i = 0; i < m; ++i) q(rest[i]) = twist(i);
    }
    setup.steady_q.assign(q.data(), q.data() + n);
    setup.steady_v.assign(v.data(), v.data() + n);
    // The torque the drive supplies at the top: (K q + C v)_top - b_top.
    setup.steady_torque = fixed < 0 ? 0.0 : (s.stiffness.row(fixed) * q + s.damping.row(fixed) * v)(0) - s.load(fixed);
    steady_load_responses(s, fixed, rest, lu, setup);
  }

  /// stick_line_crossings: the Brownian-bridge test needs a white noise (a Markov speed) and the stochastic schemes,
  /// whose step ends lie on the speed's path.
  void set_up_crossings(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    if (!std::isfinite(setup.spectral_density))
      return report.error("stick_line_crossings",
                          "true needs [excitation] to be a white noise (the Brownian-bridge crossing probability "
                          "holds for a Markov speed; this input has state or a variance not ~ 1/dt); set it to false "
                          "for this input");
    if (setup.structural)
      return report.error(
          "stick_line_crossings",
          "true runs with the stochastic schemes (stochastic_heun, euler_maruyama) only: the structural "
          "integrators' stick rule has no crossing test; set it to false or change [integrator]");
    const std::size_t active = mc::set_stick_line_crossings(setup.system, setup.spectral_density, context.seed(),
                                                            context.stream("solver.stick_line_crossings"), setup.rule);
    if (active == 0)
      report.warning("stick_line_crossings",
                     "has no effect: no white noise acts on a friction-contact DOF (S0 = 0, or the excitation DOF "
                     "carries no contact), so every sliding speed is smooth and the step ends find its crossings");
  }

  /// initial_state = leave_stick: where it applies, and the deterministic cycle that places t0..t13 (leave_stick.hpp).
  void plan_leave_stick(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    const std::string why = mc::leave_stick_refusal(setup.system);
    if (!why.empty()) return report.error("initial_state", "\"leave_stick\": " + why);
    if (!setup.stochastic)
      return report.error("initial_state",
                          "\"leave_stick\" runs with the stochastic schemes (stochastic_heun, euler_maruyama): a "
                          "structural integrator holds its state at its own force instant, not at the step ends the "
                          "marked states are read between");
    if (context.get<drillsim::Controller>("controller") != nullptr)
      return report.error("initial_state", "\"leave_stick\" starts a model whose top is fixed: no [controller]");
    if (setup.rule.capacity.empty()) return;  // the stick rule was refused (reported by check_stick)
    const Status planned =
        leave_search_.plan(setup.system, setup.rule, *setup.stepper, dt_, search_duration_, setup.leave);
    if (!planned) return report.error("initial_state", planned.message());
    const mc::LeaveStickPlan& plan = setup.leave;
    if (std::abs(plan.period - plan.previous_period) > 2.0 * dt_)
      report.warning("leave_stick_search_duration",
                     "the deterministic stick-slip period changed from " + std::to_string(plan.previous_period) +
                         " s to " + std::to_string(plan.period) +
                         " s over the last two cycles of the search (not settled, or not period-1): the marked "
                         "instants use the last cycle");
    if (!(plan.mark_times.back() + dt_ <= duration_))
      return report.error("duration", "duration = " + std::to_string(duration_) +
                                          " s ends before the last marked instant t13 = t0 + " +
                                          std::to_string(plan.mark_times.back()) + " s (rule: duration beyond it)");
    setup.marked_columns = mc::leave_stick_marks * (1 + 2 * setup.system.dofs);
    std::string no_chapter;
    mc::plan_chapter_cycle(setup.system, setup.static_input, dt_, setup.chapter, no_chapter);
    if (!no_chapter.empty() && setup.system.bit_rock != nullptr)
      report.warning("initial_state", "the chapter-4 deterministic.* keys are not written: " + no_chapter);
  }

  /// summary.json of the marked instants (leave_stick): at t0..t13, the stick mass (the fraction of samples in stick)
  /// and every DOF's mean and std of coordinate and rate, each with its standard error over the samples; the stick
  /// mass under the chapter solver's key mc.stick_mass.point_KK. Also the table `mc/marked_points`.
  void report_marked(drillsim::StudyContext& context, const Setup& setup, const std::vector<double>& results) const {
    auto& sink = context.results();
    const mc::LeaveStickPlan& plan = setup.leave;
    const drillsim::ElementModel& model = *setup.system.model;
    sink.scalar("leave_stick.leave_time_s", plan.leave_time);
    sink.scalar("leave_stick.start_time_s", plan.t_start);
    sink.scalar("leave_stick.marked_interval_s", plan.delta);
    sink.scalar("leave_stick.period_s", plan.period);
    sink.scalar("leave_stick.slip_duration_s", plan.slip_duration);
    sink.scalar("leave_stick.run_searches", leave_search_.reused() ? 0.0 : 1.0);  // 0: validate()'s cycle
    if (setup.chapter.system) drillsim::sdof::write_chapter_cycle_keys(setup.chapter, model, true, sink);
    const std::size_t n = setup.system.dofs, per_mark = 1 + 2 * n, ran = results.size() / width_;
    const std::size_t base = values_per_sample + stick_values;
    const std::vector<drillsim::DofInfo> infos = model.dofs();
    drillsim::Table table;
    table.name = "mc/marked_points";
    table.doc = "Monte Carlo statistics at the marked instants t0..t13 (initial_state = leave_stick)";
    table.columns = {{"index", "1", {}}, {"t_s", "s", {}}, {"stick_mass", "1", {}}, {"stick_mass_stderr", "1", {}}};
    std::vector<std::string> stems;
    for (std::size_t j = 0; j < n; ++j) {
      const std::string name = j < infos.size() && !infos[j].name.empty() ? infos[j].name : "dof_" + std::to_string(j);
      const std::string u = mc::coordinate_unit(model, j);
      for (const auto& [stem, unit] : {std::pair<std::string, std::string>{name + ".mean_" + u, u},
                                       {name + ".std_" + u, u},
                                       {name + ".rate_mean_" + u + "_per_s", u + "/s"},
                                       {name + ".rate_std_" + u + "_per_s", u + "/s"}}) {
        stems.push_back(stem);
        table.columns.push_back({stem, unit, {}});
        table.columns.push_back({stem + "_stderr", unit, {}});
      }
    }
    std::vector<double> column(ran);
    for (std::size_t m = 0; m < mc::leave_stick_marks; ++m) {
      const auto values = [&](std::size_t c) {
        for (std::size_t s = 0; s < ran; ++s) column[s] = results[s * width_ + base + m * per_mark + c];
        return drillsim::stats::moments(column.data(), ran);
      };
      const std::string point = std::string(m < 10 ? "point_0" : "point_") + std::to_string(m);
      const double p = values(0).mean, p_stderr = std::sqrt(std::max(p * (1.0 - p), 0.0) / static_cast<double>(ran));
      sink.scalar("mc.stick_mass." + point, p);
      sink.scalar("marked." + point + ".stick_mass_stderr", p_stderr);
      sink.scalar("marked." + point + ".time_s", plan.mark_times[m]);
      std::vector<double> row = {static_cast<double>(m), plan.mark_times[m], p, p_stderr};
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t r = 0; r < 2; ++r) {  // coordinate, rate
          const drillsim::stats::Moments moments = values(1 + r * n + j);
          const double estimates[] = {moments.mean, moments.mean_stderr, moments.std, moments.std_stderr};
          for (std::size_t e = 0; e < 2; ++e) {  // mean, std
            const std::string& stem = stems[4 * j + 2 * r + e];
            sink.scalar("marked." + point + "." + stem, estimates[2 * e]);
            sink.scalar("marked." + point + "." + stem + "_stderr", estimates[2 * e + 1]);
          }
          for (double estimate : estimates) row.push_back(estimate);
        }
      for (std::size_t c = 0; c < row.size(); ++c) table.columns[c].values.push_back(row[c]);
    }
    if (setup.phase_maps.enabled)
      mc::report_phase_maps(sink, setup.phase_maps, plan, results.data(), ran, width_, base, table);
    sink.table(std::move(table));
  }

  /// Per contact: the steady twist per unit load at its DOF, K^-1 e_c with the top fixed, and the top torque
  /// K_top q it adds (random friction: each sample's steady state is the law's plus its friction difference).
  static void steady_load_responses(const mc::ModelSystem& s, Eigen::Index fixed, const std::vector<Eigen::Index>& rest,
                                    const Eigen::FullPivLU<Eigen::MatrixXd>& lu, Setup& setup) {
    const auto n = static_cast<Eigen::Index>(s.dofs), m = static_cast<Eigen::Index>(rest.size());
    setup.steady_q_per_load.assign(s.contacts.size(), std::vector<double>(s.dofs, 0.0));
    setup.steady_torque_per_load.assign(s.contacts.size(), 0.0);
    for (std::size_t k = 0; k < s.contacts.size(); ++k) {
      const auto dof = static_cast<Eigen::Index>(s.contacts[k].dof);
      if (dof == fixed || m == 0) continue;
      Eigen::VectorXd unit = Eigen::VectorXd::Zero(m);
      for (Eigen::Index i = 0; i < m; ++i)
        if (rest[i] == dof) unit(i) = 1.0;
      const Eigen::VectorXd twist = lu.solve(unit);
      Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
      for (Eigen::Index i = 0; i < m; ++i) q(rest[i]) = twist(i);
      setup.steady_q_per_load[k].assign(q.data(), q.data() + n);
      setup.steady_torque_per_load[k] = fixed < 0 ? 0.0 : (s.stiffness.row(fixed) * q)(0);
    }
  }

  /// [static_friction] and [kinetic_friction]: random coefficients of the friction law, one per sample.
  void check_random_friction(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    setup.static_input = context.get<drillsim::RandomInput>("static_friction");
    setup.kinetic_input = context.get<drillsim::RandomInput>("kinetic_friction");
    const auto* friction = context.get<drillsim::FrictionLaw>("friction");
    for (const auto& [role, input] :
         {std::pair<std::string, const drillsim::RandomInput*>{"static_friction", setup.static_input},
          {"kinetic_friction", setup.kinetic_input}}) {
      if (input == nullptr) continue;
      if (!stick_)
        report.error_at(role, "plugin",
                        "a random friction coefficient acts through the stick-slip events: it needs contact_model = "
                        "\"stick_slip\"");
      if (friction == nullptr || setup.system.contacts.empty())
        return report.error_at(role, "plugin",
                               "the model has no friction contact with a [friction] law whose coefficient this "
                               "would draw");
      if (std::string(input->unit()) != "1")
        report.error_at(role, "unit",
                        std::string("unit = \"") + input->unit() +
                            "\": a friction coefficient is dimensionless (expected unit = \"1\")");
      // Both coefficients reach the law through its kinetic branch's static coefficient (contact_events.hpp).
      const std::string why = mc::affine_kinetic_branch(*friction, role == "kinetic_friction");
      if (!why.empty())
        report.error_at(role, "plugin",
                        "the [friction] law has no " + std::string(role == "static_friction" ? "static" : "kinetic") +
                            " coefficient this can replace per sample: " + why);
    }
    if (friction == nullptr) return;
    setup.kinetic_coefficient = mc::law_kinetic_coefficient(*friction);
    setup.own_kinetic = mc::affine_kinetic_branch(*friction, true).empty();
  }

  /// The block's friction coefficients: drawn from [static_friction] / [kinetic_friction] (streams keyed by the
  /// sample), else the law's own. Refuses a draw with kinetic above static or below 0 (nothing is clamped).
  Status draw_friction(drillsim::StudyContext& context, const Setup& setup, std::uint64_t first, std::size_t count,
                       std::vector<double>& mu_s, std::vector<double>& mu_k) const {
    const auto* friction = context.get<drillsim::FrictionLaw>("friction");
    mu_s.assign(count, friction != nullptr ? friction->static_coefficient() : 0.0);
    mu_k.assign(count, setup.kinetic_coefficient);
    for (const auto& [role, input, values] :
         {std::tuple<std::string, const drillsim::RandomInput*, std::vector<double>*>{"static_friction",
                                                                                      setup.static_input, &mu_s},
          {"kinetic_friction", setup.kinetic_input, &mu_k}}) {
      if (input == nullptr) continue;
      std::vector<double> state(input->state_size() * count, 0.0);
      drillsim::RandomRequest request;
      request.seed = context.seed();
      request.stream = context.stream(role);
      request.first_sample = first;
      request.sample_count = count;
      request.dt = dt_;
      request.state = state.data();
      request.values = values->data();
      DRILLSIM_TRY(input->draw(request));
    }
    if (setup.kinetic_input == nullptr && !setup.own_kinetic) mu_k = mu_s;  // far from stick the law is mu_s
    for (std::size_t i = 0; i < count; ++i)
      if (!(mu_k[i] >= 0.0 && mu_k[i] <= mu_s[i]))
        return Status::invalid("sample " + std::to_string(first + i) + " has static friction coefficient " +
                               std::to_string(mu_s[i]) + " and kinetic " + std::to_string(mu_k[i]) +
                               " (rule: 0 <= kinetic <= static); bound the [static_friction] / [kinetic_friction] "
                               "distributions (uniform, or gaussian with lower / upper) so that every draw keeps it");
    return Status::ok();
  }

  /// Per-sample friction in the block's stick state, and with initial_state = steady_rotation each sample wound to
  /// its own steady friction torque (the controller then holds that sample's torque).
  void apply_sample_friction(const Setup& setup, std::size_t count, const std::vector<double>& mu_s,
                             const std::vector<double>& mu_k, double* q, std::vector<double>& held,
                             mc::StickBlock& sticks) const {
    const mc::ModelSystem& s = setup.system;
    std::vector<double> shift(count);
    for (std::size_t i = 0; i < count; ++i)
      shift[i] = setup.kinetic_input != nullptr ? mu_k[i] - setup.kinetic_coefficient : 0.0;
    mc::set_sample_friction(s, count, mu_s.data(), shift.data(), sticks);
    if (!steady_start_) return;
    const double omega = setup.steady_speed;
    std::vector<double> speed(count), shifted(count), nominal(count), sample(count);
    for (std::size_t k = 0; k < s.contacts.size(); ++k) {
      const drillsim::ContactPoint& c = s.contacts[k];
      speed.assign(count, std::abs(omega - c.ground_speed));
      for (std::size_t i = 0; i < count; ++i) shifted[i] = mu_s[i] - shift[i];
      drillsim::FrictionRequest request;
      request.count = count;
      request.sliding_speed = speed.data();
      request.coefficient = nominal.data();
      s.friction->kinetic(request);
      request.static_coefficient = shifted.data();
      request.coefficient = sample.data();
      s.friction->kinetic(request);
      const double direction = omega > c.ground_speed ? 1.0 : -1.0;
      for (std::size_t i = 0; i < count; ++i) {
        // The sample's friction torque minus the law's: the load at the contact DOF is lower by that much.
        const double extra = c.normal_force * c.lever_arm * (sample[i] + shift[i] - nominal[i]) * direction;
        if (extra == 0.0) continue;
        if (q != nullptr)
          for (std::size_t j = 0; j < s.dofs; ++j) q[j * count + i] -= extra * setup.steady_q_per_load[k][j];
        held[i] -= extra * setup.steady_torque_per_load[k];
      }
    }
  }

  /// What the controller needs from the model: set speed, J_t, the string below the top as one lumped inertia on
  /// its static stiffness, its first mode with the top clamped, and its impedance sqrt(k J) (for a uniform pipe of
  /// stiffness G I_p / L and inertia rho I_p L this is I_p sqrt(G rho), the characteristic impedance exactly).
  drillsim::ControllerSetup controller_setup(const drillsim::ElementModel& model, const Setup& setup) const {
    const mc::ModelSystem& s = setup.system;
    drillsim::ControllerSetup out;
    out.set_speed = model.operating_point().top_speed;
    out.dt = dt_;
    const auto top = static_cast<Eigen::Index>(setup.top);
    out.drive_inertia = s.mass(top, top);
    std::vector<Eigen::Index> rest;
    for (std::size_t i : s.free_dofs)
      if (static_cast<Eigen::Index>(i) != top) rest.push_back(static_cast<Eigen::Index>(i));
    const auto m = static_cast<Eigen::Index>(rest.size());
    if (m == 0) return out;
    Eigen::MatrixXd M(m, m), K(m, m);
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j < m; ++j) M(i, j) = s.mass(rest[i], rest[j]), K(i, j) = s.stiffness(rest[i], rest[j]);
    out.string_inertia = M.sum();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(K, M);
    if (modes.info() == Eigen::Success && modes.eigenvalues()(0) > 0.0) {
      out.first_mode_frequency = std::sqrt(modes.eigenvalues()(0));
      // Static stiffness of the string from the top to its far end (the last DOF below the top): 1 / compliance.
      const Eigen::MatrixXd compliance = K.inverse();
      out.string_stiffness = 1.0 / compliance(m - 1, m - 1);
      out.pipe_impedance = std::sqrt(out.string_stiffness * out.string_inertia);
    }
    return out;
  }

  Status run_checked(drillsim::StudyContext& context, const Setup& setup) {
    auto* excitation = context.get<drillsim::RandomInput>("excitation");
    const mc::ModelSystem& system = setup.system;
    const std::size_t n = system.dofs, response = setup.response, state_size = excitation->state_size();
    const bool process = excitation->is_process(), second = !system.first_order;
    const std::uint64_t seed = context.seed(), stream = context.stream("excitation");
    const std::uint64_t recorded = (steps_ - first_recorded_) / record_every_ + 1;
    width_ = values_per_sample + (stick_ ? stick_values : 0) + setup.marked_columns +
             (event_statistics_ ? mc::event_values : 0);

    auto kernel = [&](std::uint64_t first, std::size_t count, double* out) -> Status {
      if (stick_) return stick_kernel(context, setup, first, count, out);
      if (setup.structural) return structural_kernel(context, setup, first, count, out);
      std::vector<double> q(second ? n * count : 0), v(n * count), xi(count), state(count * state_size, 0.0);
      std::vector<double> sums(window_values * count, 0.0);
      mc::Workspace work;
      mc::start_at_rest(system, count, second ? q.data() : nullptr, v.data());
      drillsim::RandomRequest request;
      request.seed = seed;
      request.stream = stream;
      request.first_sample = first;
      request.sample_count = count;
      request.dt = dt_;
      request.state = state.data();
      request.values = xi.data();
      if (!process) DRILLSIM_TRY(excitation->draw(request));  // a random variable: one value per sample, held
      for (std::uint64_t k = 0; k < steps_; ++k) {
        if (process) {
          request.step = k;
          DRILLSIM_TRY(excitation->draw(request));
        }
        DRILLSIM_TRY(mc::step(system, *setup.stepper, count, static_cast<double>(k) * dt_, dt_,
                              second ? q.data() : nullptr, v.data(), xi.data(), work));
        const std::uint64_t done = k + 1;
        if (done < first_recorded_ || (done - first_recorded_) % record_every_ != 0) continue;
        const double* x = second ? q.data() + response * count : nullptr;
        const double* w = v.data() + response * count;
        for (std::size_t s = 0; s < count; ++s) {
          if (second) {
            sums[s] += x[s];
            sums[count + s] += x[s] * x[s];
            sums[2 * count + s] += x[s] < 0.0 ? 1.0 : 0.0;
          }
          sums[3 * count + s] += w[s];
          sums[4 * count + s] += w[s] * w[s];
          sums[5 * count + s] += w[s] < 0.0 ? 1.0 : 0.0;
        }
        if (context.stop_requested()) return Status::error(drillsim::StatusCode::cancelled, "interrupted");
      }
      for (std::size_t s = 0; s < count; ++s) {
        double* row = out + s * width_;
        for (std::size_t j = 0; j < window_values; ++j) row[j] = sums[j * count + s] / static_cast<double>(recorded);
        row[window_values] = second ? q[response * count + s] : 0.0;
        row[window_values + 1] = v[response * count + s];
        for (std::size_t j = 0; j < values_per_sample; ++j)
          if (!std::isfinite(row[j]))
            return Status::error(drillsim::StatusCode::diverged, "sample " + std::to_string(first + s) +
                                                                     " diverged (a non-finite state at t = " +
                                                                     std::to_string(duration_) + " s): reduce dt");
      }
      return Status::ok();
    };
    std::vector<double> results;
    if (linear_check_) DRILLSIM_TRY(report_linear_check(context, setup));
    drillsim::adaptive::Outcome outcome;
    DRILLSIM_TRY(drillsim::adaptive::map_samples(context, adaptive_, samples_, width_, kernel, adaptive_quantities(),
                                                 results, outcome));
    drillsim::adaptive::report(context, outcome);
    const std::uint64_t ran = results.size() / width_;  // samples_, or what adaptive stopping ran

    auto& sink = context.results();
    sink.scalar("samples", static_cast<double>(ran));
    sink.scalar("dt_s", dt_);
    sink.scalar("window_s", duration_ - static_cast<double>(first_recorded_) * dt_);
    // An unconditionally stable integrator (Newmark) has no limit to write.
    const double limit = setup.structural ? setup.structural_plan.plan->stability().dt_limit
                                          : mc::largest_stable_step(system, setup.scheme, dt_);
    if (!setup.structural || std::isfinite(limit)) sink.scalar("stability_limit_dt_s", limit);
    std::vector<double> column(ran);
    auto estimate = [&](std::size_t j) {
      for (std::uint64_t s = 0; s < ran; ++s) column[s] = results[s * width_ + j];
      return drillsim::stats::moments(column.data(), column.size());
    };
    auto report = [&](const std::string& prefix, std::size_t first_column, const std::string& unit,
                      const std::string& unit2, const mc::StationaryMoments* exact) {
      const char* names[] = {"mean_", "second_moment_", "negative_probability"};
      const std::string units[] = {unit, unit2, ""};
      const double exact_values[] = {exact ? exact->mean : 0.0, exact ? exact->second_moment : 0.0,
                                     exact ? exact->negative_probability : 0.0};
      for (std::size_t i = 0; i < 3; ++i) {
        const auto m = estimate(first_column + i);
        const std::string key = prefix + "." + names[i] + units[i];
        sink.scalar(key, m.mean);
        sink.scalar(key + "_stderr", m.mean_stderr);
        if (exact == nullptr) continue;
        // An exact value that is zero (a symmetric density's mean, which the reference's quadrature gives as
        // round-off of either sign, ~1e-18) has no relative error: the absolute error _error instead, beside the
        // z-score (engines/model/moment_keys.hpp).
        const bool zero = mc::exact_is_zero(*exact, i);
        const double target = zero ? 0.0 : exact_values[i];
        sink.scalar(key + "_exact", target);
        // A zero standard error (every sample on one side of 0) leaves no z-score: the error alone.
        if (m.mean_stderr > 0.0) sink.scalar(key + "_z", (m.mean - target) / m.mean_stderr);
        if (zero)
          sink.scalar(key + "_error", m.mean);
        else
          sink.scalar(key + "_relative_error", m.mean / target - 1.0);
      }
    };
    const std::string& u = setup.unit;
    const mc::StationaryReference* ref = setup.has_reference ? &setup.reference : nullptr;
    if (second) report("displacement", 0, u, u + "2", ref ? &ref->displacement : nullptr);
    report("rate", 3, u + "_per_s", u + "2_per_s2", ref ? &ref->rate : nullptr);
    for (const auto& [name, value] : system.model->derived_quantities()) sink.scalar("model." + name, value);

    drillsim::SampleSet final_rate;
    final_rate.name = "rate_final";
    final_rate.unit = u + "/s";
    final_rate.doc = "the response DOF's rate at the final time, one value per sample";
    for (std::uint64_t s = 0; s < ran; ++s) final_rate.values.push_back(results[s * width_ + window_values + 1]);
    sink.samples(std::move(final_rate));
    if (stick_) report_stick(context, setup, results);
    if (leave_start_) report_marked(context, setup, results);
    if (event_statistics_)
      mc::report_events(sink, results.data(), ran, width_, values_per_sample + stick_values + setup.marked_columns,
                        setup.events);
    return Status::ok();
  }

  /// The kernel of contact_model = stick_slip: the same moments as the slip-only kernel, and the stick-slip
  /// columns. Controller state lives in this block's arrays (SoA), so the result is independent of the blocking.
  Status stick_kernel(drillsim::StudyContext& context, const Setup& setup, std::uint64_t first, std::size_t count,
                      double* out) const {
    auto* excitation = context.get<drillsim::RandomInput>("excitation");
    const mc::ModelSystem& system = setup.system;
    const std::size_t n = system.dofs, response = setup.response, state_size = excitation->state_size();
    const bool process = excitation->is_process(), second = !system.first_order;
    const std::uint64_t recorded = (steps_ - first_recorded_) / record_every_ + 1;
    // leave_stick runs from the deterministic cycle's t0 in model time (the harmonic's phase at the leave is the
    // cycle's): duration and statistics_start count from there.
    const double t0 = leave_start_ ? setup.leave.t_start : 0.0;
    const double window_start = t0 + static_cast<double>(first_recorded_) * dt_;
    std::vector<double> q(second ? n * count : 0), v(n * count), xi(count), state(count * state_size, 0.0);
    std::vector<double> sums(window_values * count, 0.0);
    mc::Workspace work;
    mc::start_at_rest(system, count, second ? q.data() : nullptr, v.data());
    if (steady_start_)
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t i = 0; i < count; ++i) {
          if (second) q[j * count + i] = setup.steady_q[j];
          v[j * count + i] = setup.steady_v[j];
        }
    if (string_rest_)  // at rest in the ground's frame: q' = Omega in a rotating-ground model (the rock's speed)
      for (std::size_t j : system.free_dofs)
        for (std::size_t i = 0; i < count; ++i) v[j * count + i] = setup.ground_rest_speed;
    mc::StickBlock sticks;
    mc::start_stick(system, setup.rule, count, v.data(), 64, sticks);
    sticks.first_sample = first;
    std::vector<double> mu_s, mu_k, motor_torque(count, 0.0);
    DRILLSIM_TRY(draw_friction(context, setup, first, count, mu_s, mu_k));
    if (leave_start_) {
      // Each sample on the stick line, Omega (Delta + 1e-6 dt) before the twist at which its own capacity W r_b mu1_i
      // is reached (eq 4.23): all leave at t1 (leave_stick.hpp).
      const drillsim::ContactPoint& contact = system.contacts[setup.bit_contact];
      for (std::size_t i = 0; i < count; ++i) {
        q[setup.leave.dof * count + i] =
            mc::leave_stick_start(setup.leave, contact.normal_force * contact.lever_arm * mu_s[i], dt_);
        v[setup.leave.dof * count + i] = setup.leave.ground_speed;
      }
      mc::start_stick(system, setup.rule, count, v.data(), 64, sticks);
    }
    // The marked states (leave_stick): per mark, the stick flag and each DOF's coordinate and rate, read between the
    // two step ends around the mark (coordinate and rate linearly interpolated, the flag of the nearer end).
    const std::size_t marks = leave_start_ ? mc::leave_stick_marks : 0, per_mark = 1 + 2 * n;
    std::vector<double> marked(marks * per_mark * count, 0.0), previous_q(q), previous_v(v);
    std::vector<std::uint8_t> previous_stuck(count, 0);
    std::size_t next_mark = 0;
    const auto capture = [&](std::uint64_t done) {
      const stick_slip::ContactBlock& contact = sticks.contacts[setup.bit_contact];
      for (; next_mark < marks; ++next_mark) {
        const double node = setup.leave.mark_times[next_mark] / dt_;
        if (node > static_cast<double>(done) + 1e-9) break;
        const double f = done == 0 ? 1.0 : std::clamp(node - static_cast<double>(done - 1), 0.0, 1.0);
        double* at = marked.data() + next_mark * per_mark * count;
        for (std::size_t i = 0; i < count; ++i)
          at[i] = (f < 0.5 ? previous_stuck[i] != 0 : contact.sticking(i)) ? 1.0 : 0.0;
        for (std::size_t j = 0; j < n; ++j)
          for (std::size_t i = 0; i < count; ++i) {
            const std::size_t c = j * count + i;
            at[(1 + j) * count + i] = previous_q[c] + f * (q[c] - previous_q[c]);
            at[(1 + n + j) * count + i] = previous_v[c] + f * (v[c] - previous_v[c]);
          }
      }
      if (next_mark == marks) return;
      previous_q = q;
      previous_v = v;
      for (std::size_t i = 0; i < count; ++i) previous_stuck[i] = contact.sticking(i) ? 1 : 0;
    };
    if (marks > 0) capture(0);
    // From rest there is no torque to hold yet; at steady rotation the drive holds the steady torque.
    std::vector<double> held(count, steady_start_ ? setup.steady_torque : 0.0);
    if (setup.static_input != nullptr || setup.kinetic_input != nullptr)
      apply_sample_friction(setup, count, mu_s, mu_k, second ? q.data() : nullptr, held, sticks);
    // A structural integrator (central difference, Newmark) steps the same held-stick rule at its force instant
    // (engines/model/structural_stepping.hpp); q and v then hold its state there after each step.
    mc::StructuralBlock structural;
    const mc::StructuralStick structural_stick{&setup.rule, &sticks, drive_torque(setup, motor_torque)};
    const drillsim::ContactPoint& bit = system.contacts[setup.bit_contact];
    // The bit's sliding speed and phase at the recorded steps, for the severity index.
    std::vector<double> speed(recorded * count), times(recorded);
    std::vector<std::uint8_t> stuck(recorded * count);
    std::vector<std::uint8_t> stuck_at_window(count, 0);
    std::vector<std::size_t> log_at_window(count, 0);
    // event_statistics: the severity of the bit's sliding speed at every step of the window, streamed (the chapter
    // solver's SeverityBlock, so its bits), not from the recorded steps.
    std::vector<double> signed_speed(event_statistics_ ? count : 0);
    stick_slip::SeverityBlock every_step(event_statistics_ ? count : 0);
    const auto observe = [&](double time) {
      const double* bit_v = v.data() + bit.dof * count;
      if (setup.severity_sign > 0.0)
        return every_step.add(time, bit.ground_speed, bit_v, sticks.contacts[setup.bit_contact].sticking_flags());
      for (std::size_t i = 0; i < count; ++i) signed_speed[i] = -bit_v[i];
      every_step.add(time, -bit.ground_speed, signed_speed.data(), sticks.contacts[setup.bit_contact].sticking_flags());
    };
    // The controller: its state, measurements and torque, one entry per sample.
    drillsim::Controller* controller = setup.controller;
    std::vector<double> control_state, top_speed(count), surface_torque(count);
    std::vector<std::uint64_t> saturation(count, 0);
    if (controller != nullptr) {
      control_state.assign(controller->state_size() * count, 0.0);
      DRILLSIM_TRY(controller->initialise(count, held.data(), control_state.data()));
    }
    // A controller that reads the bit: the bit DOF's speed through a delay line per block (SDK controller.hpp),
    // filled with the speed at the start (the telemetry's last value before the run).
    const bool reads_bit = controller != nullptr && controller->uses_bit_speed();
    std::vector<double> bit_speed(reads_bit ? count : 0);
    drillsim::DelayLine bit_speed_line;
    if (reads_bit) {
      for (std::size_t i = 0; i < count; ++i) bit_speed[i] = v[bit.dof * count + i];
      bit_speed_line = drillsim::DelayLine(count, setup.bit_speed_delay_steps, bit_speed.data());
    }
    const mc::DriveTorque drive = drive_torque(setup, motor_torque);
    const auto top = static_cast<Eigen::Index>(setup.top);
    drillsim::RandomRequest request = excitation_request(context, first, count, state.data(), xi.data());
    if (!process) DRILLSIM_TRY(excitation->draw(request));
    std::uint64_t record = 0;
    for (std::uint64_t k = 0; k < steps_; ++k) {
      const double time = t0 + static_cast<double>(k) * dt_;
      if (process) {
        request.step = k;
        DRILLSIM_TRY(excitation->draw(request));
      }
      if (controller != nullptr) {
        // What the rig measures: the top drive's speed and the string's torque at the top, (K q + C q')_top.
        for (std::size_t i = 0; i < count; ++i) {
          double torque = 0.0;
          for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(n); ++j)
            torque += system.stiffness(top, j) * (second ? q[static_cast<std::size_t>(j) * count + i] : 0.0) +
                      system.damping(top, j) * v[static_cast<std::size_t>(j) * count + i];
          surface_torque[i] = torque;
          top_speed[i] = v[setup.top * count + i];
        }
        drillsim::ControllerBlock block;
        block.samples = count;
        block.time = time;
        block.dt = dt_;
        block.top_speed = top_speed.data();
        block.surface_torque = surface_torque.data();
        if (reads_bit) {
          for (std::size_t i = 0; i < count; ++i) bit_speed[i] = v[bit.dof * count + i];
          block.bit_speed = bit_speed_line.push(bit_speed.data());
        }
        block.state = control_state.data();
        block.motor_torque = motor_torque.data();
        block.saturation_steps = saturation.data();
        DRILLSIM_TRY(controller->control(block));
      }
      if (setup.structural) {
        // Started here, once the controller has set the motor torque that acts from t = 0.
        if (k == 0)
          DRILLSIM_TRY(structural.start(system, setup.structural_plan, count, &structural_stick, q.data(), v.data()));
        DRILLSIM_TRY(structural.step(time, xi.data()));
        for (std::size_t j = 0; j < n; ++j) {
          structural.displacement(j, q.data() + j * count);
          structural.velocity(j, v.data() + j * count);
        }
      } else {
        DRILLSIM_TRY(mc::step_with_stick(system, setup.rule, *setup.stepper, count, time, dt_,
                                         second ? q.data() : nullptr, v.data(), xi.data(), drive, sticks, work, k));
      }
      const std::uint64_t done = k + 1;
      if (next_mark < marks) capture(done);
      if (event_statistics_ && done >= first_recorded_) observe(t0 + static_cast<double>(done) * dt_);
      if (done == first_recorded_)
        for (std::size_t i = 0; i < count; ++i) {
          stuck_at_window[i] = sticks.contacts[setup.bit_contact].sticking(i) ? 1 : 0;
          log_at_window[i] = sticks.contacts[setup.bit_contact].transition_count(i);
        }
      if (done < first_recorded_ || (done - first_recorded_) % record_every_ != 0) continue;
      const double* x = second ? q.data() + response * count : nullptr;
      const double* w = v.data() + response * count;
      for (std::size_t i = 0; i < count; ++i) {
        if (second) {
          sums[i] += x[i];
          sums[count + i] += x[i] * x[i];
          sums[2 * count + i] += x[i] < 0.0 ? 1.0 : 0.0;
        }
        sums[3 * count + i] += w[i];
        sums[4 * count + i] += w[i] * w[i];
        sums[5 * count + i] += w[i] < 0.0 ? 1.0 : 0.0;
        speed[record * count + i] = v[bit.dof * count + i] - bit.ground_speed;
        stuck[record * count + i] = sticks.contacts[setup.bit_contact].sticking(i) ? 1 : 0;
      }
      times[record] = t0 + static_cast<double>(done) * dt_;
      ++record;
      if (context.stop_requested()) return Status::error(drillsim::StatusCode::cancelled, "interrupted");
    }
    std::vector<double> history(recorded);
    std::vector<std::uint8_t> phase(recorded);
    for (std::size_t i = 0; i < count; ++i) {
      double* row = out + i * width_;
      for (std::size_t j = 0; j < window_values; ++j) row[j] = sums[j * count + i] / static_cast<double>(recorded);
      row[window_values] = second ? q[response * count + i] : 0.0;
      row[window_values + 1] = v[response * count + i];
      // Stick-slip inside the window [statistics_start, duration]: the log from the window's start on.
      const stick_slip::ContactBlock& contact = sticks.contacts[setup.bit_contact];
      const std::size_t logged = contact.logged(i), from = std::min(log_at_window[i], logged);
      const stick_slip::CycleSummary cycles =
          stick_slip::summarize_cycles(contact.log_times(i) + from, contact.log_kinds(i) + from, logged - from,
                                       stuck_at_window[i] != 0, window_start, t0 + duration_);
      double mean = 0.0;
      for (std::uint64_t r = 0; r < recorded; ++r) mean += speed[r * count + i];
      const double direction = mean < 0.0 ? -1.0 : 1.0;  // the bit's speed along its mean sense of rotation
      for (std::uint64_t r = 0; r < recorded; ++r) {
        history[r] = direction * speed[r * count + i];
        phase[r] = stuck[r * count + i];
      }
      const stick_slip::Severity severity =
          stick_slip::severity_index(times.data(), history.data(), phase.data(), recorded);
      double* extra = row + values_per_sample;
      extra[0] = cycles.stick_ratio;
      extra[1] = cycles.complete_cycles > 0 ? 1.0 : 0.0;
      extra[2] = severity.index;
      extra[3] = static_cast<double>(saturation[i]);
      extra[4] = mu_s[i];
      extra[5] = mu_k[i];
      const mc::SlipPhases slips = mc::slip_phases(contact.log_times(i) + from, contact.log_kinds(i) + from,
                                                   logged - from, stuck_at_window[i] != 0);
      extra[6] = slips.mean;
      extra[7] = slips.first;
      extra[8] = static_cast<double>(slips.complete);
      extra[9] = static_cast<double>(slips.cut);
      std::uint64_t crossing_entries = 0;
      for (std::size_t k = 0; k < system.contacts.size(); ++k)
        crossing_entries += sticks.crossing_entries[k * count + i];
      extra[10] = static_cast<double>(crossing_entries);
      const double window = t0 + duration_ - window_start;
      extra[11] = window > 0.0 ? cycles.stick_time / window : std::numeric_limits<double>::quiet_NaN();
      for (std::size_t m = 0; m < marks * per_mark; ++m) extra[stick_values + m] = marked[m * count + i];
      if (event_statistics_)
        mc::sample_events(contact.log_times(i) + from, contact.log_kinds(i) + from, contact.log_positions(i) + from,
                          logged - from, stuck_at_window[i] != 0, window_start, t0 + duration_, setup.events.rotation,
                          every_step.result(i).index)
            .write(extra + stick_values + marks * per_mark);
      for (std::size_t j = 0; j < values_per_sample; ++j)
        if (!std::isfinite(row[j]))
          return Status::error(drillsim::StatusCode::diverged, "sample " + std::to_string(first + i) +
                                                                   " diverged (a non-finite state at t = " +
                                                                   std::to_string(duration_) + " s): reduce dt");
    }
    return Status::ok();
  }

  /// summary.json of the slip phases (mc::slip_phases: leave stick -> next entry, phases cut by the window's ends
  /// left out and counted): each sample's mean over its complete phases, and its first complete phase, over samples.
  static void report_slip_durations(drillsim::StudyContext& context, const std::vector<double>& sample_mean,
                                    const std::vector<double>& first, const std::vector<double>& complete,
                                    const std::vector<double>& cut) {
    auto& sink = context.results();
    sink.scalar("stick_slip.slip_phases_complete", std::accumulate(complete.begin(), complete.end(), 0.0));
    sink.scalar("stick_slip.slip_phases_cut", std::accumulate(cut.begin(), cut.end(), 0.0));
    for (const auto& [key, values] :
         {std::pair<std::string, const std::vector<double>*>{"stick_slip.slip_duration_s", &sample_mean},
          {"stick_slip.first_slip_duration_s", &first}}) {
      // Samples without a complete slip phase have no duration: left out, counted by _samples.
      sink.scalar(key + "_samples", static_cast<double>(values->size()));
      if (values->size() < 2) continue;  // no spread to estimate: absent, with the warning below
      const auto m = drillsim::stats::moments(values->data(), values->size());
      sink.scalar(key, m.mean);
      sink.scalar(key + "_stderr", m.mean_stderr);
      sink.scalar(key + "_std", m.std);
      sink.scalar(key + "_std_stderr", m.std_stderr);
    }
    if (first.size() < 2)
      context.warn(
          "fewer than 2 samples have a complete slip phase (leave stick -> enter stick) inside [statistics_start, "
          "duration]: stick_slip.slip_duration_s is not reported (see stick_slip.slip_phases_cut)");
  }

  /// The controller's motor torque on the top DOF (none without a controller).
  static mc::DriveTorque drive_torque(const Setup& setup, std::vector<double>& motor_torque) {
    mc::DriveTorque drive;
    drive.dof = setup.top;
    drive.values = setup.controller != nullptr ? motor_torque.data() : nullptr;
    return drive;
  }

  /// summary.json of the stick-slip columns: each estimate with its standard error over the samples.
  void report_stick(drillsim::StudyContext& context, const Setup& setup, const std::vector<double>& results) const {
    auto& sink = context.results();
    const std::uint64_t ran = results.size() / width_;
    auto column = [&](std::size_t j) {
      std::vector<double> values;
      for (std::uint64_t s = 0; s < ran; ++s) {
        const double value = results[s * width_ + values_per_sample + j];
        if (std::isfinite(value)) values.push_back(value);
      }
      return values;
    };
    auto publish = [&](const std::string& key, const std::vector<double>& values) {
      sink.scalar(key + "_samples", static_cast<double>(values.size()));
      if (values.empty()) return;
      const auto m = drillsim::stats::moments(values.data(), values.size());
      sink.scalar(key, m.mean);
      if (values.size() >= 2) sink.scalar(key + "_stderr", m.mean_stderr);  // one value has no spread to estimate
    };
    const std::vector<double> with = column(1);
    const double p = std::accumulate(with.begin(), with.end(), 0.0) / static_cast<double>(with.size());
    sink.scalar("stick_slip.probability", p);
    // The binomial standard error sqrt(p (1 - p) / n) (0 when every sample agrees: then see _samples).
    sink.scalar("stick_slip.probability_stderr", std::sqrt(p * (1.0 - p) / static_cast<double>(with.size())));
    // A bit stuck through the whole window has no cycle, so it is no stick-slip sample: it is stalled, reported apart.
    const std::vector<double> ratio = column(0);
    const double stalled = static_cast<double>(std::count(ratio.begin(), ratio.end(), 1.0)) / static_cast<double>(ran);
    sink.scalar("stick_slip.stalled_probability", stalled);
    sink.scalar("stick_slip.stalled_probability_stderr",
                std::sqrt(stalled * (1.0 - stalled) / static_cast<double>(ran)));
    publish("stick_slip.stick_ratio", ratio);
    publish("stick_slip.severity_index", column(2));
    publish("stick_slip.stick_fraction", column(11));  // time in stick over the window (torsional_monte_carlo's)
    if (sample_table_) {
      // One row per sample, by global sample index (NaN: undefined for that sample, as the estimates leave it out).
      drillsim::Table table;
      table.name = "samples";
      table.doc = "each sample's stick-slip values: the means over the finite ones are the summary's estimates";
      table.columns = {{"sample", "1", {}},
                       {"stick_slip.probability", "1", {}},
                       {"stick_slip.stick_ratio", "1", {}},
                       {"stick_slip.severity_index", "1", {}}};
      for (std::uint64_t s = 0; s < ran; ++s) {
        const double* row = results.data() + s * width_ + values_per_sample;
        table.columns[0].values.push_back(static_cast<double>(s));
        table.columns[1].values.push_back(row[1]);
        table.columns[2].values.push_back(row[0]);
        table.columns[3].values.push_back(row[2]);
      }
      sink.table(std::move(table));
    }
    sink.scalar("stick_slip.contact_dof", static_cast<double>(setup.system.contacts[setup.bit_contact].dof));
    if (crossings_) {  // entries into stick found by the crossing draw alone, over every contact and sample
      const std::vector<double> entries = column(10);
      sink.scalar("mc.bridge_entries", std::accumulate(entries.begin(), entries.end(), 0.0));
    }
    report_slip_durations(context, column(6), column(7), column(8), column(9));
    report_random_friction(context, setup, column(4), column(5));
    if (setup.controller == nullptr) return;
    const std::vector<double> saturated = column(3);
    double steps = 0.0, ever = 0.0;
    for (double value : saturated) steps += value, ever += value > 0.0 ? 1.0 : 0.0;
    const double total = static_cast<double>(steps_) * static_cast<double>(saturated.size());
    sink.scalar("controller.saturated_step_fraction", steps / total);
    sink.scalar("controller.samples_saturated_fraction", ever / static_cast<double>(saturated.size()));
    for (const auto& [name, value] : setup.controller->gains()) sink.scalar("controller." + name, value);
    if (steps > 0.0)
      context.warn("the top drive was at its torque or power limit in " + std::to_string(steps / total * 100.0) +
                   " % of the steps (controller.saturated_step_fraction): its response there is the drive's limit");
  }

  /// The [integrator] slot (or the deprecated `scheme`): a stochastic scheme for any model, or a structural
  /// integrator planned for this model and dt (engines/model/structural_stepping.hpp), refused where it cannot serve.
  void choose_integrator(drillsim::StudyContext& context, drillsim::ConfigReport& report,
                         const drillsim::RandomInput& excitation, Setup& setup) const {
    drillsim::Plugin* component = context.component("integrator");
    setup.scheme = scheme_;
    setup.stepper = &mc::builtin_stepper(scheme_);
    if (component == nullptr) {
      if (scheme_given_)
        report.warning("scheme",
                       "'scheme' is deprecated and goes in the next release: write an [integrator] table with plugin = "
                       "\"" +
                           std::string(scheme_ == mc::Scheme::heun ? "stochastic_heun" : "euler_maruyama") + "\"");
      return;
    }
    if (scheme_given_)
      return report.error("scheme",
                          "the config has both 'scheme' (deprecated) and an [integrator] table; remove 'scheme'");
    if (const auto* scheme = dynamic_cast<const drillsim::StochasticScheme*>(component)) {
      setup.scheme =
          scheme->scheme_kind() == drillsim::StochasticSchemeKind::heun ? mc::Scheme::heun : mc::Scheme::euler_maruyama;
      const auto* stepper = dynamic_cast<const drillsim::StochasticStepper*>(component);
      setup.stepper = stepper != nullptr ? stepper : &mc::builtin_stepper(setup.scheme);
      return;
    }
    setup.stochastic = false;
    const auto* integrator = dynamic_cast<const drillsim::TimeIntegrator*>(component);
    if (integrator == nullptr)
      return report.error_at("integrator", "plugin",
                             "this solver is not a time integrator (expected stochastic_heun, euler_maruyama, "
                             "central_difference or newmark)");
    const std::string why = mc::structural_refusal(setup.system, "the " + integrator->method(), stick_);
    if (!why.empty()) return report.error_at("integrator", "plugin", why);
    const double scale = std::sqrt(std::abs(excitation.variance(dt_))) + std::abs(excitation.mean(dt_));
    const Status planned = mc::plan_structural(setup.system, *integrator, dt_, "dt", scale, setup.structural_plan);
    if (!planned) return report.error("dt", planned.message());
    setup.structural = true;
  }

  /// The draw of the excitation for samples [first, first + count) (its step set per step for a process).
  drillsim::RandomRequest excitation_request(drillsim::StudyContext& context, std::uint64_t first, std::size_t count,
                                             double* state, double* values) const {
    drillsim::RandomRequest request;
    request.seed = context.seed();
    request.stream = context.stream("excitation");
    request.first_sample = first;
    request.sample_count = count;
    request.dt = dt_;
    request.state = state;
    request.values = values;
    return request;
  }

  /// The slip-only kernel through a structural integrator: the same window averages as the kernel of run_checked,
  /// of the state at the integrator's force instant of each recorded step.
  Status structural_kernel(drillsim::StudyContext& context, const Setup& setup, std::uint64_t first, std::size_t count,
                           double* out) const {
    auto* excitation = context.get<drillsim::RandomInput>("excitation");
    const mc::ModelSystem& system = setup.system;
    const std::size_t response = setup.response;
    const bool process = excitation->is_process();
    const std::uint64_t recorded = (steps_ - first_recorded_) / record_every_ + 1;
    std::vector<double> xi(count), state(count * excitation->state_size(), 0.0), x(count), w(count);
    std::vector<double> sums(window_values * count, 0.0);
    mc::StructuralBlock block;
    DRILLSIM_TRY(block.start(system, setup.structural_plan, count));
    drillsim::RandomRequest request = excitation_request(context, first, count, state.data(), xi.data());
    if (!process) DRILLSIM_TRY(excitation->draw(request));  // a random variable: one value per sample, held
    for (std::uint64_t k = 0; k < steps_; ++k) {
      if (process) {
        request.step = k;
        DRILLSIM_TRY(excitation->draw(request));
      }
      DRILLSIM_TRY(block.step(static_cast<double>(k) * dt_, xi.data()));
      const std::uint64_t done = k + 1;
      if (done < first_recorded_ || (done - first_recorded_) % record_every_ != 0) continue;
      block.displacement(response, x.data());
      block.velocity(response, w.data());
      for (std::size_t s = 0; s < count; ++s) {
        const double values[window_values] = {x[s], x[s] * x[s], x[s] < 0.0 ? 1.0 : 0.0,
                                              w[s], w[s] * w[s], w[s] < 0.0 ? 1.0 : 0.0};
        for (std::size_t j = 0; j < window_values; ++j) sums[j * count + s] += values[j];
      }
      if (context.stop_requested()) return Status::error(drillsim::StatusCode::cancelled, "interrupted");
    }
    block.displacement(response, x.data());
    block.velocity(response, w.data());
    for (std::size_t s = 0; s < count; ++s) {
      double* row = out + s * width_;
      for (std::size_t j = 0; j < window_values; ++j) row[j] = sums[j * count + s] / static_cast<double>(recorded);
      row[window_values] = x[s];
      row[window_values + 1] = w[s];
      if (!std::all_of(row, row + values_per_sample, [](double value) { return std::isfinite(value); }))
        return Status::error(drillsim::StatusCode::diverged, "sample " + std::to_string(first + s) +
                                                                 " diverged (a non-finite state at t = " +
                                                                 std::to_string(duration_) + " s): reduce dt");
    }
    return Status::ok();
  }

  static void add_linear_check_parameters(drillsim::Schema& schema) {
    schema.push_back(drillsim::boolean("linear_check",
                                       "linearise the closed loop (string, top drive, controller, friction slope) "
                                       "about steady rotation and report its modes' damping (docs/control.md)")
                         .otherwise(false));
    schema.push_back(drillsim::real("linear_check_speed_min", "rad/s",
                                    "linear check: lowest top speed of the scan for the damping's sign change")
                         .above(0.0)
                         .optional_without_default());
    schema.push_back(drillsim::real("linear_check_speed_max", "rad/s",
                                    "linear check: highest top speed of the scan (above linear_check_speed_min)")
                         .above(0.0)
                         .optional_without_default());
    schema.push_back(drillsim::integer("linear_check_points", "linear check: speeds of the scan, evenly spaced")
                         .at_least(2)
                         .otherwise(std::int64_t{201}));
  }

  void read_linear_check(const drillsim::ParameterSet& p) {
    linear_check_ = p.boolean("linear_check");
    const bool has_min = p.has("linear_check_speed_min"), has_max = p.has("linear_check_speed_max");
    if (!linear_check_ && (has_min || has_max))
      throw drillsim::ParameterError(has_min ? "linear_check_speed_min" : "linear_check_speed_max",
                                     "a speed range for the linear check is written but linear_check = false");
    if (!linear_check_) return;
    if (has_min != has_max)
      throw drillsim::ParameterError(has_min ? "linear_check_speed_max" : "linear_check_speed_min",
                                     "the linear check's scan needs both linear_check_speed_min and _max");
    if (!has_min) return;  // the operating speed alone
    scan_min_ = p.real("linear_check_speed_min");
    scan_max_ = p.real("linear_check_speed_max");
    scan_points_ = static_cast<std::size_t>(p.integer("linear_check_points"));
    if (!(scan_max_ > scan_min_))
      throw drillsim::ParameterError("linear_check_speed_max", "linear_check_speed_max = " + std::to_string(scan_max_) +
                                                                   " rad/s is not above linear_check_speed_min = " +
                                                                   std::to_string(scan_min_) + " rad/s");
  }

  /// linear_check: the closed loop linearised at the operating speed (the modes, least damping ratio) and, with a
  /// speed range, the speeds where the least damping ratio changes sign. With a controller it is re-tuned for each
  /// scan speed as its set speed (configure()), and configured back for the operating point afterwards.
  Status report_linear_check(drillsim::StudyContext& context, const Setup& setup) const {
    auto& sink = context.results();
    const mc::ModelSystem& system = setup.system;
    const drillsim::ElementModel& model = *system.model;
    const double operating = model.operating_point().top_speed;
    if (!(operating > 0.0)) return Status::invalid("linear_check needs the model's top speed (its operating point)");
    mc::LinearCheckSetup linear;
    linear.controller = setup.controller;
    linear.top = setup.top;
    linear.dt = dt_;
    linear.bit_contact = setup.bit_contact;
    linear.bit_speed_delay_steps = setup.bit_speed_delay_steps;
    auto at = [&](double speed, mc::LinearCheck& out) -> Status {
      linear.speed = speed;
      if (setup.controller != nullptr) {
        drillsim::ControllerSetup tuning = controller_setup(model, setup);
        tuning.set_speed = speed;
        DRILLSIM_TRY(setup.controller->configure(tuning));
      }
      return mc::linearise_closed_loop(system, linear, out);
    };
    mc::LinearCheck here;
    DRILLSIM_TRY(at(operating, here));
    if (here.saturated)
      context.warn("linear_check: the top drive is at its torque or power limit at steady rotation (" +
                   std::to_string(here.held_torque) + " N m at " + std::to_string(operating) +
                   " rad/s): no linear loop there, so no linear_check.damping_ratio");
    if (!here.saturated) sink.scalar("linear_check.damping_ratio", here.least_damping_ratio);
    sink.scalar("linear_check.friction_slope_s_per_rad", here.friction_slope);
    sink.scalar("linear_check.held_torque_Nm", here.held_torque);
    for (std::size_t i = 0; i < std::min<std::size_t>(3, here.modes.size()); ++i) {
      const std::string key = "linear_check.mode_" + std::to_string(i + 1);
      sink.scalar(key + ".frequency_rad_s", here.modes[i].frequency);
      sink.scalar(key + ".damping_ratio", here.modes[i].damping_ratio);
    }
    if (scan_points_ > 0) {
      std::vector<double> speeds(scan_points_), damping(scan_points_);
      std::size_t saturated = 0;
      for (std::size_t k = 0; k < scan_points_; ++k) {
        speeds[k] =
            scan_min_ + (scan_max_ - scan_min_) * static_cast<double>(k) / static_cast<double>(scan_points_ - 1);
        mc::LinearCheck point;
        DRILLSIM_TRY(at(speeds[k], point));
        damping[k] = point.least_damping_ratio;  // NaN where the drive is at a limit: no sign change counted there
        saturated += point.saturated ? 1 : 0;
      }
      sink.scalar("linear_check.saturated_points", static_cast<double>(saturated));
      if (saturated > 0)
        context.warn("linear_check: the top drive is at a limit at steady rotation at " + std::to_string(saturated) +
                     " of the scan's " + std::to_string(scan_points_) + " speeds (no damping ratio there)");
      const std::vector<double> crossings = mc::damping_sign_changes(speeds, damping);
      sink.scalar("linear_check.sign_changes", static_cast<double>(crossings.size()));
      sink.scalar("linear_check.scan_step_rad_s", (scan_max_ - scan_min_) / static_cast<double>(scan_points_ - 1));
      // The onset: the highest speed where the damping changes sign (the loop is stable above it when the damping
      // there is positive, as with a velocity-weakening law whose slope fades with speed).
      if (!crossings.empty()) sink.scalar("linear_check.onset_speed_rad_s", crossings.back());
      if (crossings.empty())
        context.warn("linear_check: the least damping ratio keeps its sign over " + std::to_string(scan_min_) + " .. " +
                     std::to_string(scan_max_) + " rad/s (no onset speed in the scan)");
      drillsim::Table table;
      table.name = "linear_check";
      table.doc = "least damping ratio of the closed loop linearised about steady rotation, per top speed";
      table.columns = {{"top_speed", "rad/s", speeds}, {"damping_ratio", "1", damping}};
      sink.table(std::move(table));
    }
    if (setup.controller != nullptr) DRILLSIM_TRY(setup.controller->configure(controller_setup(model, setup)));
    return Status::ok();
  }

  /// The adaptive stopping quantities (drillsim/adaptive_sampling.hpp), in the order of adaptive_quantities().
  static std::vector<std::string> adaptive_quantity_names() {
    return {"stick_slip_probability", "stick_ratio", "severity_index"};
  }
  /// Per sample: 1{stick-slip} (its mean is P(stick-slip)), the stick ratio, the severity index.
  [[nodiscard]] std::vector<drillsim::adaptive::Quantity> adaptive_quantities() const {
    const std::vector<std::string> names = adaptive_quantity_names();
    return {drillsim::adaptive::column(names[0], values_per_sample + 1),
            drillsim::adaptive::column(names[1], values_per_sample + 0),
            drillsim::adaptive::column(names[2], values_per_sample + 2)};
  }

  /// The drawn coefficients: mean and variance, each with its standard error, and one value per sample.
  static void report_random_friction(drillsim::StudyContext& context, const Setup& setup,
                                     const std::vector<double>& static_values,
                                     const std::vector<double>& kinetic_values) {
    auto& sink = context.results();
    for (const auto& [name, input, values] :
         {std::tuple<std::string, const drillsim::RandomInput*, const std::vector<double>*>{
              "static_coefficient", setup.static_input, &static_values},
          {"kinetic_coefficient", setup.kinetic_input, &kinetic_values}}) {
      if (input == nullptr || values->size() < 2) continue;
      const auto n = static_cast<double>(values->size());
      double mean = 0.0;
      for (double v : *values) mean += v;
      mean /= n;
      double m2 = 0.0, m4 = 0.0;
      for (double v : *values) {
        const double d = (v - mean) * (v - mean);
        m2 += d;
        m4 += d * d;
      }
      const double variance = m2 / (n - 1.0);
      m2 /= n;
      m4 /= n;
      const std::string key = "random_friction." + name;
      sink.scalar(key, mean);
      sink.scalar(key + "_stderr", std::sqrt(variance / n));
      sink.scalar(key + "_variance", variance);
      // Large-sample standard error of the sample variance, sqrt((m4 - m2^2) / n).
      sink.scalar(key + "_variance_stderr", std::sqrt(std::max(0.0, m4 - m2 * m2) / n));
      drillsim::SampleSet set;
      set.name = name;
      set.unit = "1";
      set.doc = "the friction law's " + name.substr(0, name.find('_')) + " coefficient of each sample";
      set.values = *values;
      sink.samples(std::move(set));
    }
  }

  std::uint64_t samples_;
  double dt_, duration_, start_;
  std::uint64_t record_every_, steps_ = 0, first_recorded_ = 0;
  bool scheme_given_;
  mc::Scheme scheme_;
  std::string response_role_, reference_;
  bool stick_, steady_start_;
  bool leave_start_ = false;
  bool string_rest_ = false;      // initial_state = string_at_rest
  double search_duration_ = 0.0;  // s, leave_stick's deterministic run
  // Its plan, searched by validate() and kept for run() (the host runs the object it validated): a cache of this
  // object's own, filled from check_rules(), which is const because every other rule there is.
  mutable mc::LeaveStickSearch leave_search_ = {};
  drillsim::adaptive::Settings adaptive_ = {};
  bool sample_table_ = false;
  bool crossings_ = false;          // stick_line_crossings
  bool harmonic_in_stick_ = false;  // stick_cutting_torque = "harmonic"
  bool event_statistics_ = false;
  bool linear_check_ = false;
  double scan_min_ = 0.0, scan_max_ = 0.0;
  std::size_t scan_points_ = 0;  // 0: no speed scan
  mc::PhaseMaps phase_maps_ = {};
  std::size_t width_ = values_per_sample;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(MonteCarlo, "monte_carlo", "1.0.0",
                       "Monte Carlo of any element model (nonlinear force, drives, friction contacts) under a random "
                       "force: stationary moments, with exact references")
