// Solver `stationary_path_integration`: the stationary density of any one-DOF ElementModel under white noise at
// its DOF by path integration (engines/model/model_path_integration.hpp): a first-order model (one rate w, the
// friction equation of rigid_rotor) by the 1-D engine's direct stationary solve (engines/path_integration/
// first_order.hpp), a second-order model (x, v; the Duffing oscillator of nonlinear_oscillator) by the 2-D engine
// (engines/path_integration/path_integrator.hpp, seed section 4.5.2) stepped from the Gaussian closure's density
// (engines/model/gaussian_closure.hpp) for `duration`. It reports E[.], E[.^2] and P(. < 0) of the density and,
// with `reference = "fokker_planck"`, the exact values and the relative errors (docs/benchmarks.md).
// A bit-rock contact with a constant cutting torque (harmonic_cutting, b = 0) runs as the friction contact plus that
// torque (eqs 4.7-4.8, engines/model/stationary_reference.hpp); a periodic one has no stationary state: refused.
//
// Its own plugin, not a branch of the chapter-4 `path_integration`: that one integrates the single-DOF stick-slip
// model with its stick line and released-mass bookkeeping, and its results must stay bit for bit; here white noise
// acts on the contact DOF, which leaves no stick phase (docs/benchmarks.md, section 2), so there is no stick line.
#include <cmath>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

#include "engines/model/gaussian_closure.hpp"
#include "engines/model/model_path_integration.hpp"
#include "engines/model/model_setup.hpp"
#include "engines/model/model_system.hpp"
#include "engines/model/moment_keys.hpp"
#include "engines/model/stationary_reference.hpp"
#include "engines/path_integration/grid.hpp"
#include "engines/path_integration/kernel_resolution.hpp"

namespace {

using drillsim::Status;
namespace mc = drillsim::model_mc;
namespace pi = drillsim::path_integration;

class StationaryPathIntegration final : public mc::ContractSolver<StationaryPathIntegration> {
 public:
  static drillsim::Schema schema() {
    using drillsim::integer;
    using drillsim::real;
    drillsim::Schema schema = mc::path_integration_grid_keys();
    const drillsim::Schema own = {
        real("duration", "s", "time stepped from the Gaussian-closure start (second-order models only)")
            .above(0.0)
            .optional_without_default(),
        integer("gauss_points", "Gauss-Legendre nodes per cell and axis").within(1, 8).otherwise(std::int64_t{4}),
        drillsim::choice("reference", {"none", "fokker_planck"},
                         "exact stationary moments to compare with: the Fokker-Planck density")
            .otherwise(std::string("none")),
    };
    schema.insert(schema.end(), own.begin(), own.end());
    return schema;
  }
  static std::vector<drillsim::Slot> slots() {
    std::vector<drillsim::Slot> slots = mc::path_integration_slots("a one-DOF element model (ABI 4 contract)");
    slots.push_back({"bit_rock", drillsim::PluginKind::bit_rock_law, false, false,
                     "the law of the model's bit-rock contact (sdof_torsional): a constant cutting torque plus the "
                     "[friction] law's W r_b mu sgn (harmonic_cutting with harmonic_amplitude = 0, eqs 4.7-4.8)"});
    return slots;
  }

  explicit StationaryPathIntegration(const drillsim::ParameterSet& p)
      : dt_(p.real("dt")),
        tau_(p.real("tau")),
        rate_min_(p.real("rate_min")),
        rate_max_(p.real("rate_max")),
        rate_cells_(static_cast<std::size_t>(p.integer("rate_cells"))),
        has_x_(p.has("x_min") || p.has("x_max") || p.has("x_cells")),
        complete_x_(p.has("x_min") && p.has("x_max") && p.has("x_cells")),
        has_duration_(p.has("duration")),
        x_min_(p.real("x_min")),
        x_max_(p.real("x_max")),
        x_cells_(p.has("x_cells") ? static_cast<std::size_t>(p.integer("x_cells")) : 0),
        duration_(p.real("duration")),
        order_(static_cast<std::size_t>(p.integer("gauss_points"))),
        reference_(p.text("reference")) {
    if (!(rate_max_ > rate_min_))
      throw drillsim::ParameterError("rate_max", "rate_max is not above rate_min (rule: a grid range)");
    if (has_duration_) steps_ = drillsim::whole_count(duration_, tau_, "tau", "the number of steps duration / tau");
    if (complete_x_ && !(x_max_ > x_min_))
      throw drillsim::ParameterError("x_max", "x_max is not above x_min (rule: a grid range)");
  }

  friend class mc::ContractSolver<StationaryPathIntegration>;

 private:
  struct Setup : mc::ModelSetup {
    std::size_t steps = 0;
    double x_kernel_ratio = NAN;  // second order: the step's x-kernel sd over the widest x-node gap
  };

  void check_rules(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    mc::SetupNeeds needs{"stationary_path_integration", ""};
    needs.bit_rock = true;
    if (!mc::set_up_model(context, report, needs, dt_, setup)) return;
    if (!mc::time_invariant_bit_rock(report, "stationary_path_integration", setup.system)) return;
    const Status fits = mc::check_path_integrable(setup.system);
    if (!fits) return report.error_at("model", "plugin", fits.message());
    const bool first = setup.system.first_order;
    if (first) {
      if (has_x_) report.error(p_x_key(), "the model is of first order (one rate): the grid has no x axis");
      if (has_duration_)
        report.error("duration", "a first-order model's stationary density is solved directly: no duration");
      // The contact's jump must fall on a cell boundary (first_order.hpp).
      for (const drillsim::ContactPoint& contact : setup.system.contacts) {
        const double at =
            (contact.ground_speed - rate_min_) / ((rate_max_ - rate_min_) / static_cast<double>(rate_cells_));
        if (!(contact.ground_speed > rate_min_ && contact.ground_speed < rate_max_) ||
            std::abs(at - std::round(at)) > 1e-9)
          report.error("rate_cells", "the friction contact's jump at u = 0 (rate " +
                                         std::to_string(contact.ground_speed) +
                                         ") is not on a cell boundary of [rate_min, rate_max] with rate_cells cells");
      }
      check_rate_kernel(report, setup);
    } else {
      if (!complete_x_) report.error(p_x_key(), "a second-order model needs x_min, x_max and x_cells");
      if (!has_duration_) report.error("duration", "a second-order model is stepped: give duration");
      setup.steps = steps_;
      if (complete_x_) check_x_kernel(report, setup);
    }
    if (setup.system.contacts.size() > 1) report.error_at("model", "plugin", "more than one friction contact");
    mc::set_up_reference(report, reference_, setup);
  }

  [[nodiscard]] std::string p_x_key() const { return "x_cells"; }

  /// A step whose x-kernel (sd ~ sqrt(G tau^3 / 3)) is narrow against the x nodes gives a wrong density without
  /// any sign in the probability balance (docs/path-integration.md 8.1): refused below refuse_ratio, warned
  /// below warn_ratio, at the `tau` key. The kernel is the linear part's (M, C, K), the engine's at leading order.
  void check_x_kernel(drillsim::ConfigReport& report, Setup& setup) const {
    const mc::ModelSystem& s = setup.system;
    const double m = s.mass(0, 0);
    const double G = 2.0 * 3.141592653589793238462643383279502884 * setup.spectral_density / (m * m);
    pi::GridSpec spec;
    spec.x_min = x_min_, spec.x_max = x_max_, spec.x_cells = x_cells_;
    spec.v_min = rate_min_, spec.v_max = rate_max_, spec.v_cells = rate_cells_;
    spec.order = order_;
    const pi::Grid grid(spec);
    const pi::KernelResolution r = pi::x_kernel_resolution(G, tau_, s.stiffness(0, 0) / m, s.damping(0, 0) / m,
                                                           grid.x(), order_, grid.dx(), x_max_ - x_min_);
    setup.x_kernel_ratio = r.ratio;
    if (r.ratio < pi::refuse_ratio)
      report.error("tau", pi::describe(r, "tau", "x_cells"));
    else if (r.ratio < pi::warn_ratio)
      report.warning("tau", pi::describe(r, "tau", "x_cells") + " (an error above the step's bias is likely)");
  }

  /// The same rule for the 1-D engine (first_order.hpp, which also refuses on its actual kernels): one step's
  /// kernel sd ~ sqrt(G tau) against the widest gap of the rate nodes, with the linear part's decay c / m.
  void check_rate_kernel(drillsim::ConfigReport& report, const Setup& setup) const {
    const mc::ModelSystem& s = setup.system;
    const double m = s.mass(0, 0);
    const double G = 2.0 * 3.141592653589793238462643383279502884 * setup.spectral_density / (m * m);
    const double cell = (rate_max_ - rate_min_) / static_cast<double>(rate_cells_);
    const pi::KernelResolution r =
        pi::rate_kernel_resolution(G, tau_, s.damping(0, 0) / m, order_, cell, rate_max_ - rate_min_);
    if (r.ratio < pi::refuse_ratio)
      report.error("tau", pi::describe(r, "tau", "rate_cells"));
    else if (r.ratio < pi::warn_ratio)
      report.warning("tau", pi::describe(r, "tau", "rate_cells") + " (an error above the step's bias is likely)");
  }

  Status run_checked(drillsim::StudyContext& context, const Setup& setup) const {
    auto& sink = context.results();
    const mc::ModelSystem& s = setup.system;
    const std::string& u = setup.unit;
    sink.scalar("excitation_S0", setup.spectral_density);
    sink.scalar("tau_s", tau_);
    auto put = [&](const std::string& prefix, double mean, double second, double negative, const std::string& unit,
                   const std::string& unit2, const mc::StationaryMoments* exact) {
      mc::write_moments(sink, prefix, {mean, second, negative}, unit, unit2, exact);
    };
    const mc::StationaryReference* ref = setup.has_reference ? &setup.reference : nullptr;
    if (s.first_order) {
      pi::ScalarGridSpec grid;
      grid.low = rate_min_, grid.high = rate_max_, grid.cells = rate_cells_, grid.order = order_;
      grid.break_point = s.contacts.empty() ? 0.0 : s.contacts.front().ground_speed;
      if (s.contacts.empty()) {
        // P(w < 0) needs a boundary at 0 only for a kinked density; without a contact the density is smooth.
        const double at = (0.0 - rate_min_) / ((rate_max_ - rate_min_) / static_cast<double>(rate_cells_));
        if (!(rate_min_ < 0.0 && rate_max_ > 0.0) || std::abs(at - std::round(at)) > 1e-9) grid.break_point = NAN;
      }
      mc::FirstOrderRun run;
      DRILLSIM_TRY(mc::path_integrate_first_order(s, setup.spectral_density, setup.noise_mean, grid, tau_, run));
      const auto& r = run.result;
      put("rate", r.mean, r.second_moment, r.below_break, u + "_per_s", u + "2_per_s2", ref ? &ref->rate : nullptr);
      sink.scalar("pi.nodes", static_cast<double>(r.nodes.size()));
      sink.scalar("pi.kernel_sd_per_node", r.sigma_per_node);
      sink.scalar("pi.edge_density_over_peak", r.edge_density);
      sink.scalar("pi.fixed_point_residual", r.residual);
    } else {
      // Start from the Gaussian closure's stationary density: near the stationary one, so `duration` only has to
      // carry the non-Gaussian correction (its decay time is the system's, 2 m / c).
      mc::ClosureResult closure;
      DRILLSIM_TRY(mc::gaussian_closure(s, setup.spectral_density, setup.noise_mean, mc::ClosureOptions{}, closure));
      const double start_mean[2] = {closure.mean(0), closure.mean(1)};
      const double start_covariance[3] = {closure.covariance(0, 0), closure.covariance(0, 1), closure.covariance(1, 1)};
      pi::GridSpec grid;
      grid.x_min = x_min_, grid.x_max = x_max_, grid.x_cells = x_cells_;
      grid.v_min = rate_min_, grid.v_max = rate_max_, grid.v_cells = rate_cells_;
      grid.order = order_;
      mc::SecondOrderRun run;
      DRILLSIM_TRY(mc::path_integrate_second_order(s, setup.spectral_density, setup.noise_mean, grid, tau_, setup.steps,
                                                   start_mean, start_covariance, run));
      put("displacement", run.mean_x, run.second_moment_x, run.negative_x, u, u + "2",
          ref && ref->has_displacement ? &ref->displacement : nullptr);
      put("rate", run.mean_v, run.second_moment_v, run.negative_v, u + "_per_s", u + "2_per_s2",
          ref ? &ref->rate : nullptr);
      sink.scalar("pi.steps", static_cast<double>(run.steps));
      sink.scalar("pi.x_kernel_sd_over_node_gap", setup.x_kernel_ratio);
      sink.scalar("pi.last_step_relative_change", run.last_change);
      sink.scalar("pi.outflow", run.outflow);
      // The kernel's resolution is reported for a linear kernel only (the engine's StepReport: NaN otherwise).
      if (std::isfinite(run.sigma_x_per_node)) sink.scalar("pi.sigma_x_per_node", run.sigma_x_per_node);
      if (std::isfinite(run.sigma_v_per_node)) sink.scalar("pi.sigma_v_per_node", run.sigma_v_per_node);
    }
    for (const auto& [name, value] : s.model->derived_quantities()) sink.scalar("model." + name, value);
    return Status::ok();
  }

  double dt_, tau_, rate_min_, rate_max_;
  std::size_t rate_cells_;
  bool has_x_, complete_x_, has_duration_;
  double x_min_, x_max_;
  std::size_t x_cells_;
  double duration_;
  std::uint64_t steps_ = 0;
  std::size_t order_;
  std::string reference_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(StationaryPathIntegration, "stationary_path_integration", "1.0.0",
                       "stationary density of a one-DOF model under white noise by path integration (first-order "
                       "rate or second-order (x, v)), with the exact Fokker-Planck reference")
