// Time integrator `stochastic_heun`: the stochastic Heun (predictor-corrector) scheme for a model driven by white
// noise or of first order, used through monte_carlo's [integrator] slot (drillsim/time_integrator.hpp,
// StochasticScheme). With the state z = (q, v) or w and the noise held over the step (additive noise, one value
// xi_k in predictor and corrector):
//   z~      = z_k + dt F(z_k, t_k) + G xi_k dt
//   z_{k+1} = z_k + dt (F(z_k, t_k) + F(z~, t_{k+1})) / 2 + G xi_k dt
// Weak order 2 for smooth F and additive noise (Kloeden & Platen 1992, Numerical Solution of SDEs, sec. 15.1):
// a stationary moment carries a bias of order (omega dt)^2 (docs/benchmarks.md). The step (StochasticStepper) is
// drillsim::stochastic_heun_step of the integrator SDK, over the rates the solver supplies (monte_carlo: its model's,
// with the stick events between the stages); monte_carlo's default without an [integrator] is the same function.
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <string>

namespace {

class StochasticHeun final : public drillsim::Solver,
                             public drillsim::StochasticScheme,
                             public drillsim::StochasticStepper {
 public:
  static drillsim::Schema schema() { return {}; }
  explicit StochasticHeun(const drillsim::ParameterSet&) {}

  drillsim::Status run(drillsim::StudyContext&) noexcept override {
    return drillsim::Status::invalid(
        "stochastic_heun is a time integrator: name it in the [integrator] table of monte_carlo, not as [solver]");
  }
  drillsim::StochasticSchemeKind scheme_kind() const noexcept override { return drillsim::StochasticSchemeKind::heun; }
  std::string method() const override { return "stochastic Heun (predictor-corrector, additive noise: weak order 2)"; }
  drillsim::Status step(drillsim::StochasticRates& rates,
                        const drillsim::StochasticStep& step) const noexcept override {
    return drillsim::stochastic_heun_step(rates, step);
  }
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(StochasticHeun, "stochastic_heun", "1.0.0",
                       "time integrator: stochastic Heun (weak order 2, additive noise) for monte_carlo's [integrator]")
