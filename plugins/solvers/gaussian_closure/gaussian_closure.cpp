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
// A plugin of its own rather than a branch of `statistical_linearisation`: that one is the chapter-5 solver, whose
// schema (hook load, bit laws, output times) and summary keys belong to the axial-torsional bar; one plugin with
// two disjoint schemas would accept keys that mean nothing for the other model.
#include "engines/model/gaussian_closure.hpp"

#include <cmath>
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
                         "exact stationary moments to compare with: the Fokker-Planck density of a one-DOF "
                         "system with a potential, or the Lyapunov covariance of a linear model")
            .otherwise(std::string("none")),
    };
  }
  static std::vector<drillsim::Slot> slots() {
    return {{"model", drillsim::PluginKind::element_model, true, false, "any element model (ABI 4 contract)"},
            {"excitation", drillsim::PluginKind::random_input, true, false,
             "white noise at the model's 'excitation' DOF", drillsim::RandomNature::process},
            {"friction", drillsim::PluginKind::friction_law, false, false,
             "the law of the model's friction contacts (required when the model has one)"}};
  }

  explicit GaussianClosure(const drillsim::ParameterSet& p)
      : dt_(p.real("dt")), role_(p.text("response_dof")), reference_(p.text("reference")) {
    options_.tolerance = p.real("tolerance");
    options_.max_iterations = static_cast<std::size_t>(p.integer("max_iterations"));
    options_.hermite_order = static_cast<std::size_t>(p.integer("quadrature_order"));
  }

  friend class mc::ContractSolver<GaussianClosure>;

 private:
  struct Setup : mc::ModelSetup {
    mc::ClosureResult closure = {};
  };

  /// Runs the closure itself (it is cheap): a closure without a stationary solution is a config error.
  void check_rules(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    if (!mc::set_up_model(context, report, {"gaussian_closure", role_}, dt_, setup)) return;
    const Status closed =
        mc::gaussian_closure(setup.system, setup.spectral_density, setup.noise_mean, options_, setup.closure);
    if (!closed) return report.error_at("model", "plugin", closed.message());
    for (const std::string& warning : setup.closure.warnings) report.warning_at("model", "plugin", warning);
    mc::set_up_reference(report, reference_, setup);
  }

  static Status run_checked(drillsim::StudyContext& context, const Setup& setup) {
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

  double dt_;
  std::string role_, reference_;
  mc::ClosureOptions options_ = {};
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(GaussianClosure, "gaussian_closure", "1.0.0",
                       "stationary Gaussian closure (statistical linearisation) of any element model with a "
                       "nonlinear force or friction contacts under white noise")
