// Solver `model_path_integration`: the transient density of any one-DOF ElementModel under white noise at its DOF
// by path integration, from a deterministic or Gaussian start, with its moments and the probability held in stick
// at the marked `output_times` (engines/model/model_path_integration.hpp):
//   first order (one rate w; rigid_rotor): the 1-D engine with a stick point where the model has a friction
//     contact (engines/path_integration/first_order_transient.hpp): probability that reaches the law's band
//     |u| <= e is held while the contact can hold the DOF (|r| <= F_N r mu_s, seed eqs 4.10, 4.21) and does not
//     diffuse (the static friction takes up the noise, as W(t) of eq 4.22 acts in slip only), the rule monte_carlo
//     applies with contact_model = "stick_slip" (engines/model/contact_events.hpp);
//   second order (x, v; linear_oscillator, nonlinear_oscillator) without a contact: the 2-D engine
//     (engines/path_integration/path_integrator.hpp, seed section 4.5.2);
//   with phase_maps = true, for a one-DOF rotation model with a stick line, also the chapter-4 path_integration's
//     tables and maps in its dimensionless units (phase_maps.hpp), for a config's [[compare]] against a Monte Carlo.
//
// Its own plugin, not a mode of `stationary_path_integration`: that one has no start, no instants and starts the
// 2-D march from the Gaussian closure; keys such as `duration` and `reference = "fokker_planck"` mean nothing here,
// and a mode would make half of each schema refused by the other half. Not a branch of the chapter-4
// `path_integration` either: that one is welded to the sdof stick-slip model and its marked cycle.
#include "engines/model/model_path_integration.hpp"

#include <algorithm>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

#include "diagnostics.hpp"
#include "engines/model/model_setup.hpp"
#include "engines/model/model_system.hpp"
#include "engines/path_integration/grid.hpp"
#include "engines/path_integration/kernel_resolution.hpp"
#include "leave_stick.hpp"
#include "phase_maps.hpp"
#include "static_friction.hpp"

namespace {

using drillsim::Status;
namespace mc = drillsim::model_mc;
namespace pi = drillsim::path_integration;
constexpr double two_pi = 6.283185307179586476925286766559;

class ModelPathIntegration final : public mc::ContractSolver<ModelPathIntegration> {
 public:
  static drillsim::Schema schema() {
    using drillsim::integer;
    using drillsim::real;
    drillsim::Schema schema = mc::path_integration_grid_keys();
    // initial_state = "leave_stick" takes tau from the deterministic cycle search: given, it is refused
    // (leave_stick.hpp).
    for (drillsim::ParamSpec& spec : schema)
      if (spec.name == "tau") {
        spec.doc += " (leave it out with initial_state = \"leave_stick\")";
        spec.optional_without_default();
      }
    const drillsim::Schema own = {
        drillsim::reals("output_times", "s",
                        "marked instants after the start, each a whole number of tau steps (initial_state = "
                        "\"given\" only)")
            .optional_without_default(),
        drillsim::choice("initial_state", {"given", "leave_stick"},
                         "given: the start, tau, start_time and output_times as the keys give them; leave_stick: "
                         "from the chapter-4 deterministic cycle search at dt (the chapter's time_step) of a one-DOF "
                         "torsional model with a bit-rock and a friction law, the start stuck at t0 = t1 - delta on "
                         "the stick line, tau = delta / marked_substeps, the outputs t1..t13, and the chapter's "
                         "deterministic.* keys (docs/path-integration.md 9)")
            .otherwise(std::string("given")),
        integer("marked_substeps",
                "initial_state = \"leave_stick\": path-integration steps per marked interval delta (the chapter "
                "path_integration's substeps)")
            .within(1, 64)
            .optional_without_default(),
        real("start_time", "s",
             "the model's time at the start (the phase of a time-dependent bit-rock torque; one-DOF model with a "
             "contact only; 0 when left out)")
            .optional_without_default(),
        integer("gauss_points", "Gauss-Legendre nodes per cell and axis").within(1, 8).otherwise(std::int64_t{4}),
        real("initial_rate", "m/s or rad/s", "mean of the start's rate (0 when left out)").optional_without_default(),
        real("initial_rate_sd", "m/s or rad/s", "sd of the start's rate (0 when left out: deterministic)")
            .at_least(0.0)
            .optional_without_default(),
        real("initial_displacement", "m or rad", "mean of the start's displacement (second-order models only)")
            .optional_without_default(),
        real("initial_displacement_sd", "m or rad",
             "sd of the start's displacement (second-order models only; 0 with initial_rate_sd = 0: a point)")
            .at_least(0.0)
            .optional_without_default(),
        real("max_outside", "1", "probability that may leave the grid before the run fails naming the bound")
            .within(0.0, 1.0)
            .otherwise(1e-6),
        drillsim::boolean("stick_line_crossings",
                          "with a stick line: paths that touch it inside a step and return join it with the "
                          "Brownian-bridge probability exp(-2 d0 d1 / (G tau)) (docs/path-integration.md 2.1); off: "
                          "only what ends a step beyond the line, an O(sqrt(tau)) undercount")
            .otherwise(false),
        drillsim::boolean("reflection_drift",
                          "with a stick line that cannot hold (eq 4.21): the drift-aware reflected kernel with the "
                          "reversed friction's pause (docs/path-integration.md 6.2, 6.4); off: the mirror image")
            .otherwise(false),
        // The chapter-4 path_integration's keys, with its meaning (engines/path_integration/release_window.hpp).
        integer("release_substeps",
                "0: the step from the leave of a start stuck on the stick line like any other; n > 0: in n steps on "
                "a fine window grid around the leave point, handed to the main grid as point masses one tau later. "
                "Right after the leave most paths return to the stick speed inside the first step (velocity-"
                "weakening law: 80-90 %) and the reversed friction (eq 4.8) pushes them back, which one step cannot "
                "resolve (docs/path-integration.md 6.1, 6.5); the leave must be a step instant")
            .within(0, 64)
            .otherwise(std::int64_t{0}),
        integer("release_x_cells", "cells along x of the release window grid (release_substeps > 0)")
            .at_least(1)
            .otherwise(std::int64_t{400}),
        integer("release_v_cells", "cells along the rate of the release window grid (release_substeps > 0)")
            .at_least(1)
            .otherwise(std::int64_t{110}),
        integer("release_steps",
                "main steps (tau) the release window spans (release_substeps > 0): the chapter-4 path_integration's "
                "window spans its marked interval, which is its `substeps` steps, so its substeps = n is tau = marked "
                "interval / n with release_steps = n here; no output instant may fall inside the window")
            .within(1, 64)
            .otherwise(std::int64_t{1}),
        drillsim::boolean("phase_maps",
                          "write the chapter-4 path_integration's outputs under its names, columns and dimensionless "
                          "units (x = q / 2 pi, x' = q' / (2 pi omega_n), t = omega_n t_s): pi/marked_points, "
                          "pi/marginal_x, pi/marginal_v, pi/density/point_KK, pi/stick_line/point_KK, "
                          "pi/density/evolution and pi.stick_mass.point_KK, instant KK = 0 the start; for a one-DOF "
                          "rotation model (unit rad, K > 0) with a stick line only, refused otherwise "
                          "(docs/path-integration.md 9)")
            .otherwise(false),
    };
    schema.insert(schema.end(), own.begin(), own.end());
    return schema;
  }
  static std::vector<drillsim::Slot> slots() {
    std::vector<drillsim::Slot> slots = mc::path_integration_slots(
        "a one-DOF element model, or the stick-slip pendulum with its top at a prescribed speed (ABI 4 contract)");
    slots.push_back({"bit_rock", drillsim::PluginKind::bit_rock_law, false, false,
                     "the law of the model's bit-rock contact (sdof_torsional): a cutting torque plus the [friction] "
                     "law's W r_b mu sgn (harmonic_cutting, eqs 4.7-4.8)"});
    slots.push_back({"static_friction", drillsim::PluginKind::random_input, false, false,
                     "the friction law's static coefficient mu_s (mu1) as a Gaussian random variable (gaussian, "
                     "untruncated, unit \"1\"), eq 4.23: the start stuck on the stick line leaves it along a "
                     "Gaussian of twists at capacity (Fig 4.4; one-DOF model with a contact, as monte_carlo's "
                     "[static_friction])",
                     drillsim::RandomNature::variable});
    return slots;
  }

  explicit ModelPathIntegration(const drillsim::ParameterSet& p)
      : dt_(p.real("dt")),
        tau_(p.has("tau") ? p.real("tau") : NAN),
        rate_min_(p.real("rate_min")),
        rate_max_(p.real("rate_max")),
        rate_cells_(static_cast<std::size_t>(p.integer("rate_cells"))),
        has_x_(p.has("x_min") || p.has("x_max") || p.has("x_cells")),
        complete_x_(p.has("x_min") && p.has("x_max") && p.has("x_cells")),
        x_min_(p.real("x_min")),
        x_max_(p.real("x_max")),
        x_cells_(p.has("x_cells") ? static_cast<std::size_t>(p.integer("x_cells")) : 0),
        order_(static_cast<std::size_t>(p.integer("gauss_points"))),
        max_outside_(p.real("max_outside")) {
    stick_line_.crossings = p.boolean("stick_line_crossings");
    stick_line_.reflection_drift = p.boolean("reflection_drift");
    stick_line_.release.substeps = static_cast<std::size_t>(p.integer("release_substeps"));
    stick_line_.release.x_cells = static_cast<std::size_t>(p.integer("release_x_cells"));
    stick_line_.release.v_cells = static_cast<std::size_t>(p.integer("release_v_cells"));
    stick_line_.phase_maps = p.boolean("phase_maps");
    stick_line_.release_steps = static_cast<std::size_t>(p.integer("release_steps"));
    if (!(rate_max_ > rate_min_))
      throw drillsim::ParameterError("rate_max", "rate_max is not above rate_min (rule: a grid range)");
    if (complete_x_ && !(x_max_ > x_min_))
      throw drillsim::ParameterError("x_max", "x_max is not above x_min (rule: a grid range)");
    refuse_leave_stick_conflicts(p);
    start_.mean_v = p.has("initial_rate") ? p.real("initial_rate") : 0.0;
    start_.sd_v = p.has("initial_rate_sd") ? p.real("initial_rate_sd") : 0.0;
    has_start_x_ = p.has("initial_displacement") || p.has("initial_displacement_sd");
    start_.mean_x = p.has("initial_displacement") ? p.real("initial_displacement") : 0.0;
    start_.sd_x = p.has("initial_displacement_sd") ? p.real("initial_displacement_sd") : 0.0;
    start_.time = p.has("start_time") ? p.real("start_time") : 0.0;
    if (leave_stick_) return;  // tau, the start and the outputs come from the cycle search (plan_leave_stick)
    const std::vector<double> times = p.has("output_times") ? p.reals("output_times") : std::vector<double>{};
    if (times.empty()) throw drillsim::ParameterError("output_times", "at least one output instant");
    for (std::size_t k = 0; k < times.size(); ++k) {
      if (k > 0 && !(times[k] > times[k - 1]))
        throw drillsim::ParameterError("output_times", "output_times are not ascending (rule: t_k < t_k+1)");
      // On the step grid: a partial step's kernel is narrower than a full step's (docs/path-integration.md 8.1).
      steps_.push_back(drillsim::whole_count(times[k], tau_, "output_times", "an output time / tau"));
    }
  }

  friend class mc::ContractSolver<ModelPathIntegration>;

 private:
  struct Setup : mc::ModelSetup {
    double kernel_ratio = NAN;  // the step's kernel sd over the widest node gap (x for second order, rate first)
    double release_kernel_ratio = NAN;  // the release window's sub-step kernel, the same ratio on its x nodes
    bool relative = false;              // the lumped stick-slip pendulum (mc::relative_frame): x is the twist theta
    double omega = 0.0;                 // its top speed
    std::size_t free = 0;               // its free DOF (0 for a one-DOF model)
    double natural_frequency = NAN;     // omega_n = sqrt(K / M) of the chapter-4 phase maps (phase_maps)
    // The step, the start and the output steps: the keys', or the cycle search's (initial_state = leave_stick).
    double tau = NAN;
    mc::TransientStart start = {};
    std::vector<std::uint64_t> steps = {};
    drillsim::model_pi::LeaveStickStart cycle = {};  // the cycle search's plan
    mc::LeaveSpread leave = {};  // the leave point's mean and sd along the line (random mu_s; sd 0 without)
  };

  void check_rules(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    // What the general path integration cannot serve, named before the shared set-up refuses it in its own terms.
    const auto* model = context.get<drillsim::ElementModel>("model");
    const auto* excitation = context.get<drillsim::RandomInput>("excitation");
    if (!std::isfinite(mc::white_noise_density(*excitation, dt_)))
      return report.error_at("excitation", "plugin",
                             "the input is not white noise (its variance does not scale as 1 / dt): path "
                             "integration needs a Markov state, which a coloured input is not; give white_noise, or "
                             "run monte_carlo, which serves any input");
    if (!mc::set_up_model(context, report, {"model_path_integration", "", true, false, true, true}, dt_, setup)) return;
    setup.tau = tau_, setup.start = start_, setup.steps = steps_;
    const mc::ModelSystem& s = setup.system;
    const bool pendulum = s.dofs == 2 && s.driven_dofs.size() == 1;
    if (s.dofs != 1 && !pendulum) {
      const std::size_t free = s.free_dofs.size(), dimension = s.first_order ? free : 2 * free;
      return report.error_at("model", "plugin",
                             "the model has " + std::to_string(s.dofs) + " DOFs (" + std::to_string(free) +
                                 " free of a prescribed speed), a state of dimension " + std::to_string(dimension) +
                                 ": path integration serves a 2-D state (one DOF of second order, or the lumped "
                                 "stick-slip pendulum with its top at a prescribed speed) or a 1-D first-order "
                                 "state; monte_carlo or statistical_linearisation serve this model");
    }
    const Status fits = mc::check_transient_path_integrable(s);
    if (!fits) return report.error_at("model", "plugin", fits.message());
    if (pendulum) {
      mc::RelativeFrame frame;
      (void)mc::relative_frame(s, frame);
      setup.omega = frame.omega;
      setup.free = frame.free;
      setup.relative = true;
      setup.unit = mc::coordinate_unit(*model, frame.free);
      if (setup.start.mean_v != 0.0 || setup.start.sd_v != 0.0 || setup.start.mean_x != 0.0 || setup.start.sd_x != 0.0)
        report.error("initial_rate",
                     "the pendulum with a prescribed top speed starts from rest (stuck, no twist), as monte_carlo's "
                     "initial_state = \"rest\": leave the initial_* keys out");
    }
    if (leave_stick_ && !plan_leave_stick(report, setup)) return;
    check_static_friction(context, report, setup);
    mc::OneDofLine line;
    if (setup.start.time != 0.0 && !(s.contacts.size() == 1 && mc::one_dof_line(s, line)))
      report.error("start_time",
                   "only a one-DOF second-order model with a contact has a time-dependent drift here (its bit-rock "
                   "torque); the other kinds are autonomous: leave start_time out");
    const auto fi = static_cast<Eigen::Index>(setup.free);
    const double m = s.mass(fi, fi);
    const double G = two_pi * setup.spectral_density / (m * m);
    if (!(G > 0.0)) return report.error_at("excitation", "S0", "path integration needs a positive noise intensity");
    if (s.first_order) {
      if (has_x_) report.error("x_cells", "the model is of first order (one rate): the grid has no x axis");
      if (has_start_x_)
        report.error("initial_displacement", "a first-order model's state is its rate: give initial_rate only");
      for (const drillsim::ContactPoint& contact : s.contacts) {
        // The drift jumps at u = 0: the stick point must be a cell boundary (first_order_transient.hpp).
        const double at =
            (contact.ground_speed - rate_min_) / ((rate_max_ - rate_min_) / static_cast<double>(rate_cells_));
        if (!(contact.ground_speed > rate_min_ && contact.ground_speed < rate_max_) ||
            std::abs(at - std::round(at)) > 1e-9)
          report.error("rate_cells", "the friction contact's stick point (rate " +
                                         std::to_string(contact.ground_speed) +
                                         ") is not on an inner cell boundary of [rate_min, rate_max] with rate_cells "
                                         "cells");
      }
      // The chapter PI's kernel-resolution rule (kernel_resolution.hpp, docs/path-integration.md 8.1) at the step.
      const double cell = (rate_max_ - rate_min_) / static_cast<double>(rate_cells_);
      const pi::KernelResolution r =
          pi::rate_kernel_resolution(G, setup.tau, s.damping(0, 0) / m, order_, cell, rate_max_ - rate_min_);
      setup.kernel_ratio = r.ratio;
      judge(report, r, "rate_cells");
    } else {
      if (!complete_x_) return report.error("x_cells", "a second-order model needs x_min, x_max and x_cells");
      if ((setup.start.sd_x > 0.0) != (setup.start.sd_v > 0.0))
        report.error("initial_displacement_sd",
                     "the start is a point (both sd 0) or a 2-D Gaussian (both sd > 0), not a line");
      pi::GridSpec spec = grid(setup);
      const pi::Grid g(spec);
      const pi::KernelResolution r = pi::x_kernel_resolution(
          G, setup.tau, s.stiffness(fi, fi) / m, s.damping(fi, fi) / m, g.x(), order_, g.dx(), x_max_ - x_min_);
      setup.kernel_ratio = r.ratio;
      judge(report, r, "x_cells");
      if (!(setup.start.mean_x > x_min_ && setup.start.mean_x < x_max_))
        report.error("initial_displacement", "the start lies outside [x_min, x_max]");
      if (setup.relative || !s.contacts.empty()) {
        const double ground = s.contacts.front().ground_speed;
        if (!(ground >= rate_min_ && ground < rate_max_))
          report.error("rate_min", "the contact's ground speed (the stick line) is outside [rate_min, rate_max)");
      }
    }
    if (!(setup.start.mean_v > rate_min_ && setup.start.mean_v < rate_max_))
      report.error("initial_rate", "the start lies outside [rate_min, rate_max]");
    // The keys act on the 2-D march's stick line only; asked of anything else they would change nothing.
    const bool two_d_line = !s.first_order && (setup.relative || !s.contacts.empty());
    const std::string no_line =
        std::string("this model has no stick line in a 2-D state (") +
        (s.first_order ? "a first-order model's stick point holds what reaches it" : "no friction contact") + "): ";
    if (!two_d_line && stick_line_.crossings)
      report.error("stick_line_crossings", no_line + "set it false or leave it out");
    if (!two_d_line && stick_line_.reflection_drift)
      report.error("reflection_drift", no_line + "set it false or leave it out");
    if (!two_d_line && stick_line_.release.substeps > 0)
      report.error("release_substeps", no_line + "no leave from stick to resolve: set it 0 or leave it out");
    if (stick_line_.phase_maps) {
      const Status mapped = drillsim::model_pi::phase_map_frequency(s, setup.unit, setup.natural_frequency);
      if (!mapped) report.error("phase_maps", mapped.message());
    }
    if (stick_line_.release_steps != 1 && stick_line_.release.substeps == 0)
      report.error("release_steps",
                   "release_steps spans the release window: it needs release_substeps > 0 (rule: "
                   "leave it out, or give release_substeps)");
    if (two_d_line && stick_line_.release.substeps > 0) {
      // The window from the one-step moments after the leave (the engine's trial, as the chapter PI's), held to the
      // rule of section 8.1 at its sub-step: refused below 0.45, warned below 0.6, at release_x_cells.
      mc::ReleaseWindowPlan plan;
      const Status planned = mc::release_window_plan(s, setup.spectral_density, setup.noise_mean, grid(setup),
                                                     setup.tau, setup.start, stick_line_, plan);
      if (!planned) return report.error("release_substeps", planned.message());
      setup.release_kernel_ratio = plan.resolution.ratio;
      for (std::uint64_t step : setup.steps)
        if (step > plan.leave_step && step < plan.leave_step + stick_line_.release_steps)
          report.error("output_times", "output step " + std::to_string(step) +
                                           " (t = " + std::to_string(static_cast<double>(step) * setup.tau) +
                                           " s) falls inside the release window, steps " +
                                           std::to_string(plan.leave_step) + " to " +
                                           std::to_string(plan.leave_step + stick_line_.release_steps) +
                                           " (rule: no output instant inside the window's release_steps steps)");
      const std::string what = "release sub-step (tau / release_substeps)";
      if (plan.resolution.ratio < pi::refuse_ratio)
        report.error("release_x_cells", pi::describe(plan.resolution, what, "release_x_cells"));
      else if (plan.resolution.ratio < pi::warn_ratio)
        report.warning("release_x_cells", pi::describe(plan.resolution, what, "release_x_cells") +
                                              " (an error above the step's bias is likely)");
    }
  }

  /// With initial_state = "leave_stick" the keys that the cycle search sets are refused when given (none is ignored).
  void refuse_leave_stick_conflicts(const drillsim::ParameterSet& p) {
    leave_stick_ = p.text("initial_state") == "leave_stick";
    if (!leave_stick_) {
      if (p.has("marked_substeps"))
        throw drillsim::ParameterError("marked_substeps",
                                       "marked_substeps divides the deterministic cycle's marked "
                                       "interval: it needs initial_state = \"leave_stick\"");
      if (!p.has("tau"))
        throw drillsim::ParameterError("tau", "tau is missing (or set initial_state = \"leave_stick\")");
      return;
    }
    marked_substeps_ = p.has("marked_substeps") ? static_cast<std::size_t>(p.integer("marked_substeps")) : 1;
    for (const char* key : {"tau", "output_times", "start_time", "initial_displacement", "initial_displacement_sd",
                            "initial_rate", "initial_rate_sd"})
      if (p.has(key))
        throw drillsim::ParameterError(key, std::string(key) +
                                                " is set by the deterministic cycle search with initial_state = "
                                                "\"leave_stick\" (docs/path-integration.md 9): leave it out, or "
                                                "give the numbers with initial_state = \"given\"");
  }

  /// initial_state = "leave_stick": tau, the start and the outputs from the chapter's cycle search (leave_stick.hpp).
  bool plan_leave_stick(drillsim::ConfigReport& report, Setup& setup) const {
    if (setup.relative) {
      report.error("initial_state",
                   "\"leave_stick\" starts the chapter-4 one-DOF model; the pendulum starts from rest");
      return false;
    }
    const Status planned = drillsim::model_pi::plan_leave_stick_start(setup.system, dt_, marked_substeps_, setup.cycle);
    if (!planned) {
      report.error("initial_state", planned.message());
      return false;
    }
    setup.tau = setup.cycle.tau, setup.start = setup.cycle.start, setup.steps = setup.cycle.steps;
    return true;
  }

  /// [static_friction]: mu_s as a Gaussian variable (seed eq 4.23), into setup.start and setup.leave. Served where
  /// it reaches the density only through the starting field, as in the chapter-4 path_integration: a point start
  /// stuck on a one-DOF model's stick line, a friction law whose kinetic branch does not depend on mu_s (a 2-D
  /// density cannot carry a slip friction per sample), and an untruncated Gaussian, recognised by its draws.
  /// setup.start is the keys' start or the cycle search's (plan_leave_stick runs first).
  void check_static_friction(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    const auto* input = context.get<drillsim::RandomInput>("static_friction");
    if (input == nullptr) return;
    const mc::ModelSystem& s = setup.system;
    mc::OneDofLine line;
    if (s.first_order || s.dofs != 1 || s.contacts.size() != 1 || !mc::one_dof_line(s, line))
      return report.error_at("static_friction", "plugin",
                             "a random static friction reaches this path integration only as the starting field "
                             "along a one-DOF second-order model's stick line (sdof_torsional with its bit-rock "
                             "contact); monte_carlo with contact_model = \"stick_slip\" serves this model");
    if (std::string(input->unit()) != "1")
      return report.error_at("static_friction", "unit",
                             std::string("unit = \"") + input->unit() +
                                 "\": a friction coefficient is dimensionless (expected unit = \"1\")");
    if (!drillsim::model_pi::untruncated_gaussian(*input))
      return report.error_at("static_friction", "plugin",
                             "the input is not an untruncated Gaussian (its draws are not mean + sd N(0, 1) of the "
                             "SDK's normal): the starting field along the line is the Gaussian of the leave twists "
                             "(eq 4.23, Fig 4.4); give plugin = \"gaussian\" without lower / upper, or run "
                             "monte_carlo, which serves any law");
    const double mean = input->mean(0.0), sd = std::sqrt(std::max(input->variance(0.0), 0.0));
    const std::string dependent = drillsim::model_pi::kinetic_follows_static(*s.friction, mean, sd);
    if (!dependent.empty())
      return report.error_at("static_friction", "plugin",
                             "the [friction] law's kinetic coefficient depends on mu_s (" + dependent +
                                 "): each sample would slip with its own friction, which a 2-D density of (x, v) "
                                 "cannot carry (docs/path-integration.md 6.5, 9); use a law whose kinetic branch "
                                 "is its own (coulomb), or run monte_carlo");
    const mc::TransientStart& start = setup.start;
    const bool stuck =
        start.sd_x == 0.0 && start.sd_v == 0.0 && std::abs(start.mean_v - line.ground) <= 1e-9 * line.ground;
    if (!stuck)
      return report.error("initial_rate",
                          "a random static friction needs a point start stuck on the stick line (initial_rate = the "
                          "contact's ground speed " +
                              std::to_string(line.ground) +
                              ", initial_rate_sd = 0, initial_displacement_sd = 0): its mu_s acts through the "
                              "leave from stick only");
    const Status spread = mc::random_leave(s, mean, sd, setup.leave);
    if (!spread) return report.error_at("static_friction", "plugin", spread.message());
    setup.start.static_friction_mean = mean;
    setup.start.static_friction_sd = sd;
    if (!(sd > 0.0)) return;
    // The chapter-4 solver's rules for the field (at the grid keys): +-4 sd inside the grid (the kernel's
    // truncation), the sd at least the x node spacing; the start behind the mean leave point.
    if (!complete_x_) return;
    const pi::Grid g(grid(setup));
    const double reach = pi::Options{}.truncation * setup.leave.sd, spacing = g.dx() / static_cast<double>(order_);
    if (setup.leave.mean - reach < x_min_ || setup.leave.mean + reach > x_max_)
      report.error("x_min", "the leave points of the random static friction, " + std::to_string(setup.leave.mean) +
                                " +- 4 x " + std::to_string(setup.leave.sd) + ", leave [x_min, x_max]: widen it");
    if (setup.leave.sd < spacing)
      report.error("x_cells", "the leave points' sd " + std::to_string(setup.leave.sd) +
                                  " is below the x node spacing " + std::to_string(spacing) +
                                  " (rule: a field of several nodes): raise x_cells");
    if (!(start.mean_x <= setup.leave.mean))
      report.error("initial_displacement", "the start lies beyond the mean leave point " +
                                               std::to_string(setup.leave.mean) + ": start behind it on the line");
  }

  /// Refused below refuse_ratio, warned below warn_ratio, at `tau` (as the chapter PI at `substeps`).
  void judge(drillsim::ConfigReport& report, const pi::KernelResolution& r, const std::string& cells_key) const {
    if (r.ratio < pi::refuse_ratio)
      report.error("tau", pi::describe(r, "tau", cells_key));
    else if (r.ratio < pi::warn_ratio)
      report.warning("tau", pi::describe(r, "tau", cells_key) + " (an error above the step's bias is likely)");
  }

  /// The 2-D grid; for the pendulum in (theta, v = Omega - q_f'), so the rate range [rate_min, rate_max] of the free
  /// DOF's speed maps to v in [Omega - rate_max, Omega - rate_min].
  [[nodiscard]] pi::GridSpec grid(const Setup& setup) const {
    pi::GridSpec spec;
    spec.x_min = x_min_, spec.x_max = x_max_, spec.x_cells = x_cells_;
    spec.v_min = rate_min_, spec.v_max = rate_max_, spec.v_cells = rate_cells_;
    if (setup.relative) spec.v_min = setup.omega - rate_max_, spec.v_max = setup.omega - rate_min_;
    spec.order = order_;
    return spec;
  }

  Status run_checked(drillsim::StudyContext& context, const Setup& setup) const {
    auto& sink = context.results();
    const mc::ModelSystem& s = setup.system;
    const std::string& u = setup.unit;
    std::vector<std::uint64_t> outputs = {0};
    outputs.insert(outputs.end(), setup.steps.begin(), setup.steps.end());
    std::vector<mc::TransientSnapshot> snaps;
    mc::MarchDiagnostics diagnostics;
    if (s.first_order) {
      pi::ScalarGridSpec g;
      g.low = rate_min_, g.high = rate_max_, g.cells = rate_cells_, g.order = order_;
      g.break_point = NAN;
      DRILLSIM_TRY(mc::path_integrate_first_order_transient(s, setup.spectral_density, setup.noise_mean, g, setup.tau,
                                                            setup.start, outputs, snaps));
    } else {
      DRILLSIM_TRY(mc::path_integrate_second_order_transient(
          s, setup.spectral_density, setup.noise_mean, grid(setup), setup.tau, setup.start, outputs, snaps, stick_line_,
          [&context](std::size_t count, const auto& body) { context.parallel_for(count, body); }, &diagnostics));
    }
    sink.scalar("pi.stick_line_crossings", stick_line_.crossings ? 1.0 : 0.0);
    sink.scalar("pi.reflection_drift", stick_line_.reflection_drift ? 1.0 : 0.0);
    const std::size_t fallbacks = snaps.empty() ? 0 : snaps.back().reflection_fallbacks;
    if (stick_line_.reflection_drift) sink.scalar("pi.reflection_drift_fallbacks", static_cast<double>(fallbacks));
    if (fallbacks > 0)
      context.warn("the drift-aware reflected kernel did not hold for " + std::to_string(fallbacks) +
                   " reflected columns (the pause kappa >= 1 or a non-finite input), which took the mirror image "
                   "(docs/path-integration.md 6.4)");
    sink.scalar("pi.release_substeps", static_cast<double>(stick_line_.release.substeps));
    if (stick_line_.release.substeps > 0) {
      sink.scalar("pi.release_x_kernel_sd_over_node_gap", setup.release_kernel_ratio);
      sink.scalar("pi.release_window_outflow", snaps.empty() ? 0.0 : snaps.back().release_window_outflow);
    }
    sink.scalar("excitation_S0", setup.spectral_density);
    sink.scalar("tau_s", setup.tau);
    sink.scalar("pi.kernel_sd_over_node_gap", setup.kernel_ratio);
    sink.scalar("pi.has_stick_point", s.contacts.empty() ? 0.0 : 1.0);
    sink.scalar("transient.instants", static_cast<double>(snaps.size()));
    drillsim::Table table{"transient_moments", "the path-integration density's moments at the output instants", {}};
    std::vector<double> columns[7];
    for (std::size_t k = 0; k < snaps.size(); ++k) {
      const mc::TransientSnapshot& snap = snaps[k];
      if (snap.outflow > max_outside_)
        return Status::error(drillsim::StatusCode::diverged,
                             "model_path_integration: probability " + std::to_string(snap.outflow) +
                                 " has left the grid by t = " + std::to_string(snap.time) +
                                 " s, above 'max_outside': widen [rate_min, rate_max] (or [x_min, x_max])" +
                                 (snap.outflow_bound.empty() ? std::string()
                                                             : " (most through the engine's " + snap.outflow_bound +
                                                                   "; v = top speed - rate for the pendulum)"));
      const std::string prefix = "transient." + std::to_string(k);
      sink.scalar(prefix + ".time_s", snap.time);
      if (!s.first_order) {
        sink.scalar(prefix + ".displacement.mean_" + u, snap.mean_x);
        sink.scalar(prefix + ".displacement.variance_" + u + "2", snap.second_moment_x - snap.mean_x * snap.mean_x);
      }
      sink.scalar(prefix + ".rate.mean_" + u + "_per_s", snap.mean_v);
      sink.scalar(prefix + ".rate.variance_" + u + "2_per_s2", snap.second_moment_v - snap.mean_v * snap.mean_v);
      sink.scalar(prefix + ".stick_probability", snap.stick_mass);
      sink.scalar(prefix + ".outside", snap.outflow);
      const double row[7] = {snap.time,
                             snap.mean_x,
                             snap.second_moment_x - snap.mean_x * snap.mean_x,
                             snap.mean_v,
                             snap.second_moment_v - snap.mean_v * snap.mean_v,
                             snap.stick_mass,
                             snap.outflow};
      for (std::size_t c = 0; c < 7; ++c) columns[c].push_back(row[c]);
    }
    table.columns = {{"time", "s", columns[0]},
                     {"displacement_mean", u, columns[1]},
                     {"displacement_variance", u + "^2", columns[2]},
                     {"rate_mean", u + "/s", columns[3]},
                     {"rate_variance", u + "^2/s^2", columns[4]},
                     {"stick_probability", "1", columns[5]},
                     {"outside", "1", columns[6]}};
    sink.table(std::move(table));
    if (stick_line_.phase_maps)
      drillsim::model_pi::write_chapter_phase_maps(sink, grid(setup), setup.natural_frequency, setup.start.time, snaps);
    write_leave(sink, setup);
    if (!s.first_order) {
      drillsim::model_pi::write_chapter_diagnostics(
          sink, diagnostics, stick_line_.phase_maps ? setup.natural_frequency : NAN, stick_line_.reflection_drift);
      sink.scalar("pi.x_kernel_sd_over_node_gap", setup.kernel_ratio);  // the chapter's name of the same ratio
    }
    for (const auto& [name, value] : s.model->derived_quantities()) sink.scalar("model." + name, value);
    if (leave_stick_) drillsim::model_pi::write_leave_stick_keys(setup.cycle, *s.model, sink);
    return Status::ok();
  }

  /// pi.leave_x and pi.leave_x_std, the chapter solver's keys: the leave point along the line and its sd (0 for a
  /// deterministic mu_s), in the chapter's x = q / 2 pi with phase_maps, else in the DOF's unit.
  void write_leave(drillsim::ResultSink& sink, const Setup& setup) const {
    const mc::ModelSystem& s = setup.system;
    mc::OneDofLine line;
    if (s.first_order || s.dofs != 1 || s.contacts.size() != 1 || !mc::one_dof_line(s, line)) return;
    const mc::TransientStart& start = setup.start;
    if (!(start.sd_x == 0.0 && std::abs(start.mean_v - line.ground) <= 1e-9 * line.ground)) return;  // not stuck
    // The cycle search writes pi.leave_x in the chapter's x (write_leave_stick_keys), so the sd follows its unit.
    const double scale = stick_line_.phase_maps || leave_stick_ ? 1.0 / two_pi : 1.0;
    const double mean = setup.start.static_friction_sd > 0.0 ? setup.leave.mean : line.release_position;
    if (!leave_stick_) sink.scalar("pi.leave_x", mean * scale);
    sink.scalar("pi.leave_x_std", setup.start.static_friction_sd > 0.0 ? setup.leave.sd * scale : 0.0);
  }

  double dt_, tau_, rate_min_, rate_max_;
  std::size_t rate_cells_;
  bool has_x_, complete_x_;
  double x_min_, x_max_;
  std::size_t x_cells_;
  std::size_t order_;
  double max_outside_;
  mc::TransientStart start_ = {};
  mc::StickLineOptions stick_line_ = {};
  bool has_start_x_ = false;
  std::vector<std::uint64_t> steps_ = {};
  bool leave_stick_ = false;
  std::size_t marked_substeps_ = 1;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(ModelPathIntegration, "model_path_integration", "1.0.0",
                       "transient density of a one-DOF model under white noise by path integration, from a "
                       "deterministic or Gaussian start, with a friction contact's stick point (first-order models)")
