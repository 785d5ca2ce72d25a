// Solver `linear_covariance`: the exact stationary moments of any linear ElementModel (second or first order: no
// nonlinear force, no contact, no prescribed speed) under white noise at its `excitation` DOF, with no sampling:
// the mean from the static equations and the covariance from the Lyapunov equation A P + P A^T + Q = 0,
// Q = 2 pi S0 b b^T (drillsim/linear_response.hpp; the covariance equation of linear random vibration, e.g. Lin & Cai
// 1995). For a one-DOF model it also gives the closed forms var(x) = pi S0 / (c k), var(v) = pi S0 / (c m) (second
// order) or var(w) = pi S0 / (c M) (first order) and the Lyapunov value's relative error against them: the
// linear-oscillator benchmark (docs/benchmarks.md). The response is Gaussian, so P(x < 0) = Phi(-mean / sd).
#include <cmath>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

#include "engines/model/model_setup.hpp"
#include "engines/model/model_system.hpp"
#include "engines/model/stationary_reference.hpp"

namespace {

using drillsim::Status;
namespace mc = drillsim::model_mc;

constexpr double pi = 3.141592653589793238462643383279502884;

class LinearCovariance final : public mc::ContractSolver<LinearCovariance> {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("dt", "s", "step at which the white-noise input is read to find its density S0").above(0.0),
        drillsim::text("response_dof", "DOF role whose moments are reported").otherwise(std::string("response")),
    };
  }
  static std::vector<drillsim::Slot> slots() {
    return {{"model", drillsim::PluginKind::element_model, true, false, "a linear element model"},
            {"excitation", drillsim::PluginKind::random_input, true, false,
             "white noise at the model's 'excitation' DOF", drillsim::RandomNature::process}};
  }

  explicit LinearCovariance(const drillsim::ParameterSet& p) : dt_(p.real("dt")), role_(p.text("response_dof")) {}

  friend class mc::ContractSolver<LinearCovariance>;

 private:
  using Setup = mc::ModelSetup;

  void check_rules(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    const mc::SetupNeeds needs{"linear_covariance", role_, true, false, false};
    if (!mc::set_up_model(context, report, needs, dt_, setup)) return;
    setup.has_reference = true;
    const Status exact =
        mc::lyapunov_reference(setup.system, setup.response, setup.spectral_density, setup.noise_mean, setup.reference);
    if (!exact) return report.error_at("model", "plugin", exact.message());
  }

  static Status run_checked(drillsim::StudyContext& context, const Setup& setup) {
    auto& sink = context.results();
    const mc::ModelSystem& s = setup.system;
    const double S0 = setup.spectral_density;
    sink.scalar("excitation_S0", S0);
    auto put = [&](const std::string& prefix, const mc::StationaryMoments& m, const std::string& unit,
                   const std::string& unit2, double closed_form_variance) {
      const double variance = m.second_moment - m.mean * m.mean;
      sink.scalar(prefix + ".mean_" + unit, m.mean);
      sink.scalar(prefix + ".variance_" + unit2, variance);
      sink.scalar(prefix + ".second_moment_" + unit2, m.second_moment);
      sink.scalar(prefix + ".negative_probability", m.negative_probability);
      if (std::isfinite(closed_form_variance)) {
        sink.scalar(prefix + ".variance_closed_form_" + unit2, closed_form_variance);
        sink.scalar(prefix + ".variance_relative_error", variance / closed_form_variance - 1.0);
      }
    };
    const bool one = s.dofs == 1;
    const double m = s.mass(0, 0), c = s.damping(0, 0), k = s.stiffness(0, 0);
    const std::string& u = setup.unit;
    if (setup.reference.has_displacement)
      put("displacement", setup.reference.displacement, u, u + "2", one ? pi * S0 / (c * k) : NAN);
    put("rate", setup.reference.rate, u + "_per_s", u + "2_per_s2", one ? pi * S0 / (c * m) : NAN);
    for (const auto& [name, value] : s.model->derived_quantities()) sink.scalar("model." + name, value);
    return Status::ok();
  }

  double dt_;
  std::string role_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(LinearCovariance, "linear_covariance", "1.0.0",
                       "exact stationary moments of a linear model under white noise (Lyapunov equation)")
