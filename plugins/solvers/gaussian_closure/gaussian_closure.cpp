// Solver `gaussian_closure`: stationary statistical linearisation (Gaussian closure) of any ElementModel with a
// nonlinear force f(q, q') and/or friction contacts under white noise at its `excitation` DOF
// (engines/model/gaussian_closure.hpp: K_eq = E[df/dq], C_eq = E[df/dq'] + the contact's E[slope], iterated with the
// Lyapunov equation; Roberts & Spanos 1990, ch. 5; seed eqs 5.19-5.21). A linear model converges in one iteration
// to the Lyapunov covariance. It reports the response DOF's mean, second moment and P(< 0) as the closure's
// Gaussian gives them, the iteration count and the equivalent stiffness and damping, and with `reference` the exact
// stationary values (engines/model/stationary_reference.hpp) and the closure's relative error against them: the
// benchmarks of configs/benchmarks/ (docs/benchmarks.md). Where the closure is known to be poor (a friction
// contact, a strongly hardening or softening force, negative damping) `check` and `run` warn.
//
// With mode = "transient" it marches the closure's moment equations in time instead
// (engines/model/gaussian_closure.hpp: mean' = E[F], P' = A_eq P + P A_eq^T + Q) from a deterministic initial state and
// reports the response DOF's moments at `output_times`, and the stationary closure's values beside them; for a linear
// model with reference = "lyapunov" the exact transient moments (Van Loan 1978) and the relative errors
// (docs/benchmarks.md, section 7).
//
// A model with a DOF at a prescribed speed (two_inertia_pendulum with top_drive = "speed"): the driven angle Omega t
// is a known load on the free DOFs (seed eqs 5.14, 5.42, 5.44). The transient mode marches the free DOFs' moments
// with the driven ones at their known values; the stationary mode runs in coordinates relative to the rigid drift
// q = t w + y (w: the mean rates at which the springs balance the drive), reporting y's displacement moments, the
// absolute rate's moments and w (closure.drift_rate_*); it refuses, naming the transient mode, a model whose
// force is not invariant under that drift. docs/benchmarks.md, section 9.
//
// A bit-rock contact (sdof_torsional + harmonic_cutting) runs when its cutting torque is constant (b = 0): it is then
// the friction contact plus that torque (eqs 4.7-4.8, engines/model/stationary_reference.hpp); a periodic cutting
// torque has no stationary state and is refused by `check`, naming monte_carlo and model_path_integration.
//
// A plugin of its own rather than a branch of `statistical_linearisation`: that one is the chapter-5 solver, whose
// schema (hook load, bit laws, output times) and summary keys belong to the axial-torsional bar; one plugin with
// two disjoint schemas would accept keys that mean nothing for the other model.
#include "engines/model/gaussian_closure.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <drillsim/linear_response.hpp>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

#include "engines/model/model_setup.hpp"
#include "engines/model/model_system.hpp"
#include "engines/model/moment_keys.hpp"
#include "engines/model/stationary_reference.hpp"

namespace {

using drillsim::Status;
namespace mc = drillsim::model_mc;

class GaussianClosure final : public mc::ContractSolver<GaussianClosure> {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("dt", "s", "step at which the white-noise input is read to find its density S0").above(0.0),
        drillsim::text("response_dof", "DOF role whose moments are reported").otherwise(std::string("response")),
        drillsim::real("tolerance", "1", "relative change of mean and covariance at which the iteration stops")
            .above(0.0)
            .below(1e-2)
            .otherwise(1e-12),
        drillsim::integer("max_iterations", "iterations before the closure is declared not converged")
            .at_least(1)
            .otherwise(std::int64_t{500}),
        drillsim::integer("quadrature_order",
                          "Gauss-Hermite nodes per state component the model's force depends on "
                          "(exact for a polynomial force of degree < 2 order)")
            .at_least(2)
            .at_most(200)
            .otherwise(std::int64_t{20}),
        drillsim::choice("reference", {"none", "fokker_planck", "lyapunov"},
                         "exact moments to compare with: the Fokker-Planck density of a one-DOF system with a "
                         "potential (stationary), or a linear model's Lyapunov covariance (stationary) and Van Loan "
                         "transient covariance (transient)")
            .otherwise(std::string("none")),
        drillsim::choice("mode", {"stationary", "transient"},
                         "stationary: the closure's fixed point; transient: its moment equations marched in time "
                         "from the initial state")
            .otherwise(std::string("stationary")),
        drillsim::real("step", "s", "RK4 step of the transient moment equations (mode = \"transient\")")
            .above(0.0)
            .optional_without_default(),
        drillsim::reals("output_times", "s",
                        "instants of the transient moments, ascending, each a whole number of steps "
                        "(mode = \"transient\")")
            .otherwise(std::vector<double>{}),
        drillsim::real("initial_displacement", "m or rad",
                       "the response DOF's displacement at t = 0 (mode = \"transient\"; the others at rest, "
                       "no spread; default 0)")
            .optional_without_default(),
        drillsim::real("initial_rate", "m/s or rad/s",
                       "the response DOF's rate at t = 0 (mode = \"transient\"; default 0)")
            .optional_without_default(),
    };
  }
  static std::vector<drillsim::Slot> slots() {
    return {{"model", drillsim::PluginKind::element_model, true, false, "any element model (ABI 4 contract)"},
            {"excitation", drillsim::PluginKind::random_input, true, false,
             "white noise at the model's 'excitation' DOF", drillsim::RandomNature::process},
            {"friction", drillsim::PluginKind::friction_law, false, false,
             "the law of the model's friction contacts (required when the model has one)"},
            {"bit_rock", drillsim::PluginKind::bit_rock_law, false, false,
             "the law of the model's bit-rock contact (sdof_torsional): a constant cutting torque plus the "
             "[friction] law's W r_b mu sgn (harmonic_cutting with harmonic_amplitude = 0, eqs 4.7-4.8)"}};
  }

  explicit GaussianClosure(const drillsim::ParameterSet& p)
      : dt_(p.real("dt")),
        role_(p.text("response_dof")),
        reference_(p.text("reference")),
        transient_(p.text("mode") == "transient"),
        initial_displacement_(p.has("initial_displacement") ? p.real("initial_displacement") : 0.0),
        initial_rate_(p.has("initial_rate") ? p.real("initial_rate") : 0.0) {
    options_.tolerance = p.real("tolerance");
    options_.max_iterations = static_cast<std::size_t>(p.integer("max_iterations"));
    options_.hermite_order = static_cast<std::size_t>(p.integer("quadrature_order"));
    const std::vector<double>& times = p.reals("output_times");
    if (!transient_) {
      for (const char* key : {"step", "output_times", "initial_displacement", "initial_rate"})
        if (p.has(key) && (std::string(key) != "output_times" || !times.empty()))
          throw drillsim::ParameterError(key, std::string(key) + " is for mode = \"transient\" only");
      return;
    }
    if (!p.has("step")) throw drillsim::ParameterError("step", "mode = \"transient\" needs the RK4 step `step`");
    if (times.empty())
      throw drillsim::ParameterError("output_times", "mode = \"transient\" needs at least one output instant");
    step_ = p.real("step");
    for (std::size_t k = 0; k < times.size(); ++k) {
      if (k > 0 && !(times[k] > times[k - 1]))
        throw drillsim::ParameterError("output_times", "output_times are not ascending (rule: t_k < t_k+1)");
      record_steps_.push_back(drillsim::whole_count(times[k], step_, "output_times", "an output time / step"));
    }
  }

  friend class mc::ContractSolver<GaussianClosure>;

 private:
  struct Setup : mc::ModelSetup {
    mc::ClosureResult closure = {};
    bool has_closure = false;                          // the stationary closure (transient: where it exists)
    std::vector<mc::TransientMoments> transient = {};  // mode = transient, one per output instant
    std::vector<mc::TransientMoments> exact = {};      // reference = lyapunov in transient mode
  };

  /// Runs the closure itself (it is cheap): a closure without a stationary solution is a config error.
  void check_rules(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    mc::SetupNeeds needs{"gaussian_closure", role_};
    needs.bit_rock = true;
    if (!mc::set_up_model(context, report, needs, dt_, setup)) return;
    if (!mc::time_invariant_bit_rock(report, "gaussian_closure", setup.system)) return;
    if (transient_) return check_transient(report, setup);
    const Status closed =
        mc::gaussian_closure(setup.system, setup.spectral_density, setup.noise_mean, options_, setup.closure);
    if (!closed) return report.error_at("model", "plugin", closed.message());
    setup.has_closure = true;
    for (const std::string& warning : setup.closure.warnings) report.warning_at("model", "plugin", warning);
    if (reference_ != "none" && !setup.system.driven_dofs.empty())
      return report.error("reference", "\"" + reference_ +
                                           "\" is a stationary reference of a model without a prescribed speed; "
                                           "for a driven linear model use mode = \"transient\" with reference = "
                                           "\"lyapunov\" (its exact transient, with the drive's ramp)");
    mc::set_up_reference(report, reference_, setup);
  }

  /// mode = transient: marches the moment equations (cheap: a few thousand RK4 steps of an n x n system), and with
  /// reference = lyapunov the exact transient of a linear model.
  void check_transient(drillsim::ConfigReport& report, Setup& setup) const {
    const mc::ModelSystem& s = setup.system;
    const auto n = static_cast<Eigen::Index>(s.dofs), size = s.first_order ? n : 2 * n;
    const auto r = static_cast<Eigen::Index>(setup.response);
    mc::TransientPlan plan;
    plan.step = step_;
    plan.record_steps = record_steps_;
    plan.start_mean = Eigen::VectorXd::Zero(size);
    plan.start_covariance = Eigen::MatrixXd::Zero(size, size);
    if (s.first_order) {
      if (initial_displacement_ != 0.0)
        report.error("initial_displacement", "a first-order model's state is its rate: give initial_rate only");
      plan.start_mean(r) = initial_rate_;
    } else {
      plan.start_mean(r) = initial_displacement_;
      plan.start_mean(n + r) = initial_rate_;
      // A driven DOF starts at its prescribed speed, angle 0 (as monte_carlo's start_at_rest).
      for (std::size_t k = 0; k < s.driven_dofs.size(); ++k)
        plan.start_mean(n + static_cast<Eigen::Index>(s.driven_dofs[k])) = s.driven_speed[k];
    }
    const Status marched =
        mc::gaussian_closure_transient(s, setup.spectral_density, setup.noise_mean, options_, plan, setup.transient);
    if (!marched) return report.error_at("model", "plugin", marched.message());
    // The stationary closure beside it, the long-time limit the transient must reach (none: e.g. no stable one).
    setup.has_closure =
        static_cast<bool>(mc::gaussian_closure(s, setup.spectral_density, setup.noise_mean, options_, setup.closure));
    if (reference_ == "fokker_planck")
      return report.error("reference",
                          "\"fokker_planck\" is a stationary density: in mode = \"transient\" use "
                          "\"lyapunov\" (a linear model) or \"none\"");
    if (reference_ != "lyapunov") return;
    // Exact (engines/model/gaussian_closure.hpp, linear_transient_exact: Van Loan 1978, with the drive's ramp).
    std::vector<double> times;
    for (const mc::TransientMoments& m : setup.transient) times.push_back(m.time);
    const Status exact =
        mc::linear_transient_exact(s, setup.spectral_density, setup.noise_mean, plan, times, setup.exact);
    if (!exact) report.error("reference", "\"lyapunov\" does not apply: " + exact.message());
  }

  Status run_checked(drillsim::StudyContext& context, const Setup& setup) const {
    if (transient_) return write_transient(context, setup);
    auto& sink = context.results();
    const mc::ModelSystem& s = setup.system;
    const mc::ClosureResult& g = setup.closure;
    const auto r = static_cast<Eigen::Index>(setup.response);
    sink.scalar("excitation_S0", setup.spectral_density);
    sink.scalar("closure.iterations", static_cast<double>(g.iterations));
    sink.scalar("closure.converged", g.converged ? 1.0 : 0.0);
    sink.scalar("closure.last_relative_change", g.change);
    sink.scalar("closure.force_dimensions", static_cast<double>(g.force_dimensions));
    sink.scalar("closure.quadrature_order", static_cast<double>(g.hermite_order));
    sink.scalar("closure.warnings", static_cast<double>(g.warnings.size()));
    // K_eq and C_eq of the response DOF, in the units of the model's K and C (N/m, N s/m; N m/rad, N m s/rad).
    const std::string& u = setup.unit;
    if (!s.first_order) sink.scalar("closure.equivalent_stiffness_SI", g.equivalent_stiffness(r, r));
    sink.scalar("closure.equivalent_damping_SI", g.equivalent_damping(r, r));
    // A prescribed speed: the displacement keys are relative to the rigid drift q = t w + y (its mean rate w, the
    // response DOF's below); the rate keys are the absolute rate's.
    if (!s.driven_dofs.empty()) sink.scalar("closure.drift_rate_" + u + "_per_s", g.drift_rate(r));

    // The closure's Gaussian: E[z^2] = var + mean^2, P(z < 0) = Phi(-mean / sd).
    auto put = [&](const std::string& prefix, Eigen::Index i, const std::string& unit, const std::string& unit2,
                   const mc::StationaryMoments* exact) {
      const double mean = g.mean(i), variance = g.covariance(i, i);
      sink.scalar(prefix + ".variance_" + unit2, variance);
      mc::write_moments(sink, prefix, {mean, variance + mean * mean, 0.5 * std::erfc(mean / std::sqrt(2.0 * variance))},
                        unit, unit2, exact);
    };
    const mc::StationaryReference* ref = setup.has_reference ? &setup.reference : nullptr;
    const auto n = static_cast<Eigen::Index>(s.dofs);
    if (!s.first_order) put("displacement", r, u, u + "2", ref && ref->has_displacement ? &ref->displacement : nullptr);
    put("rate", s.first_order ? r : n + r, u + "_per_s", u + "2_per_s2", ref ? &ref->rate : nullptr);
    for (const auto& [name, value] : s.model->derived_quantities()) sink.scalar("model." + name, value);
    return Status::ok();
  }

  /// mode = transient: per instant k, transient.<k>.time_s and the response DOF's moments under
  /// transient.<k>.displacement / .rate (mean, variance, second moment, P(< 0); with the exact transient _exact and
  /// _relative_error), the table transient_moments, and the stationary closure's values under stationary.
  static Status write_transient(drillsim::StudyContext& context, const Setup& setup) {
    auto& sink = context.results();
    const mc::ModelSystem& s = setup.system;
    const auto n = static_cast<Eigen::Index>(s.dofs), r = static_cast<Eigen::Index>(setup.response);
    const Eigen::Index x = r, v = s.first_order ? r : n + r;
    const std::string& u = setup.unit;
    sink.scalar("excitation_S0", setup.spectral_density);
    sink.scalar("transient.instants", static_cast<double>(setup.transient.size()));
    auto gaussian = [](const mc::TransientMoments& m, Eigen::Index i) -> mc::StationaryMoments {
      const double mean = m.mean(i), variance = m.covariance(i, i);
      const double negative =
          variance > 0.0 ? 0.5 * std::erfc(mean / std::sqrt(2.0 * variance)) : (mean < 0.0 ? 1.0 : 0.0);
      return {mean, variance + mean * mean, negative};
    };
    drillsim::Table table{
        "transient_moments", "the response DOF's moments at the output instants (Gaussian closure)", {}};
    std::vector<double> times, columns[5];
    for (std::size_t k = 0; k < setup.transient.size(); ++k) {
      const mc::TransientMoments& m = setup.transient[k];
      const mc::TransientMoments* exact = setup.exact.empty() ? nullptr : &setup.exact[k];
      const std::string prefix = "transient." + std::to_string(k);
      sink.scalar(prefix + ".time_s", m.time);
      auto put = [&](const std::string& name, Eigen::Index i, const std::string& unit, const std::string& unit2) {
        const double variance = m.covariance(i, i);
        sink.scalar(prefix + "." + name + ".variance_" + unit2, variance);
        const mc::StationaryMoments estimate = gaussian(m, i);
        mc::StationaryMoments exact_moments;
        if (exact != nullptr) {
          exact_moments = gaussian(*exact, i);
          const double exact_variance = exact->covariance(i, i);
          sink.scalar(prefix + "." + name + ".variance_" + unit2 + "_exact", exact_variance);
          if (exact_variance != 0.0)
            sink.scalar(prefix + "." + name + ".variance_relative_error", variance / exact_variance - 1.0);
        }
        mc::write_moments(sink, prefix + "." + name, estimate, unit, unit2,
                          exact != nullptr ? &exact_moments : nullptr);
      };
      if (!s.first_order) put("displacement", x, u, u + "2");
      put("rate", v, u + "_per_s", u + "2_per_s2");
      times.push_back(m.time);
      columns[0].push_back(s.first_order ? NAN : m.mean(x));
      columns[1].push_back(s.first_order ? NAN : m.covariance(x, x));
      columns[2].push_back(m.mean(v));
      columns[3].push_back(m.covariance(v, v));
      columns[4].push_back(s.first_order ? NAN : m.covariance(x, v));
    }
    table.columns = {{"time", "s", times},
                     {"displacement_mean", u, columns[0]},
                     {"displacement_variance", u + "^2", columns[1]},
                     {"rate_mean", u + "/s", columns[2]},
                     {"rate_variance", u + "^2/s^2", columns[3]},
                     {"displacement_rate_covariance", u + "^2/s", columns[4]}};
    sink.table(std::move(table));
    sink.scalar("stationary.exists", setup.has_closure ? 1.0 : 0.0);
    if (setup.has_closure) {
      const mc::ClosureResult& g = setup.closure;
      // A driven model's stationary displacement is relative to the rigid drift (the absolute one grows as w t).
      if (!s.first_order)
        mc::write_moments(sink, s.driven_dofs.empty() ? "stationary.displacement" : "stationary.relative_displacement",
                          gaussian({0.0, g.mean, g.covariance}, x), u, u + "2", nullptr);
      mc::write_moments(sink, "stationary.rate", gaussian({0.0, g.mean, g.covariance}, v), u + "_per_s", u + "2_per_s2",
                        nullptr);
    }
    for (const auto& [name, value] : s.model->derived_quantities()) sink.scalar("model." + name, value);
    return Status::ok();
  }

  double dt_;
  std::string role_, reference_;
  bool transient_;
  double initial_displacement_, initial_rate_;
  double step_ = 0.0;
  std::vector<std::uint64_t> record_steps_ = {};
  mc::ClosureOptions options_ = {};
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(GaussianClosure, "gaussian_closure", "1.0.0",
                       "stationary Gaussian closure (statistical linearisation) of any element model with a "
                       "nonlinear force or friction contacts under white noise")
