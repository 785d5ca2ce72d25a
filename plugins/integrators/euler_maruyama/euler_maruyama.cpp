// Time integrator `euler_maruyama`: the semi-implicit Euler-Maruyama scheme for a model driven by white noise or of
// first order, used through monte_carlo's [integrator] slot (drillsim/time_integrator.hpp, StochasticScheme).
//   second order: v_{k+1} = v_k + dt a(q_k, v_k, t_k) + dt xi_k / m,  q_{k+1} = q_k + dt v_{k+1}
//                 (velocity first: the symplectic Euler step, stable for omega dt < 2 on an undamped mode)
//   first order:  w_{k+1} = w_k + dt a(w_k, t_k) + dt xi_k / m
// xi_k is the white-noise value held over the step, sqrt(2 pi S0 / dt) N(0, 1), so xi_k dt is the Wiener
// increment (Kloeden & Platen 1992, Numerical Solution of SDEs, ch. 9 and 10). Weak order 1: a stationary
// moment carries a bias of order omega dt (docs/benchmarks.md). The step (StochasticStepper) is
// drillsim::euler_maruyama_step of the integrator SDK, over the rates the solver supplies (monte_carlo: its model's,
// with the stick events).
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <string>

namespace {

class EulerMaruyama final : public drillsim::Solver,
                            public drillsim::StochasticScheme,
                            public drillsim::StochasticStepper {
 public:
  static drillsim::Schema schema() { return {}; }
  explicit EulerMaruyama(const drillsim::ParameterSet&) {}

  drillsim::Status run(drillsim::StudyContext&) noexcept override {
    return drillsim::Status::invalid(
        "euler_maruyama is a time integrator: name it in the [integrator] table of monte_carlo, not as [solver]");
  }
  drillsim::StochasticSchemeKind scheme_kind() const noexcept override {
    return drillsim::StochasticSchemeKind::euler_maruyama;
  }
  std::string method() const override { return "Euler-Maruyama, semi-implicit for second order (weak order 1)"; }
  drillsim::Status step(drillsim::StochasticRates& rates,
                        const drillsim::StochasticStep& step) const noexcept override {
    return drillsim::euler_maruyama_step(rates, step);
  }
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(EulerMaruyama, "euler_maruyama", "1.0.0",
                       "time integrator: semi-implicit Euler-Maruyama (weak order 1) for monte_carlo's [integrator]")
