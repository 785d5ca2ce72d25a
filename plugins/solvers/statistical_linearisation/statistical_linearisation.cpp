// Solver `statistical_linearisation`: the axial-torsional string with bit-rock interaction under white noise at
// the bit (seed chapter 5), by statistical linearisation (eqs 5.15-5.31, re-linearised every step from the
// previous step's mean and variance) and the stochastic Newmark scheme of Bernard and Fleury (eqs 5.33-5.44,
// Appendix C), propagating the mean and the full covariance of [q; q']. With monte_carlo_samples > 0 it also runs
// the nonlinear Newmark Monte Carlo of the same study (section 5.5: "so that they can verify each other") and
// reports their agreement. docs/axial-torsional.md describes the equations, outputs and checks.
#include <drillsim/sdk.hpp>

#include "engines/axial_torsional/monte_carlo_study.hpp"
#include "engines/axial_torsional/study.hpp"

namespace {

using drillsim::Status;

class StatisticalLinearisation final : public drillsim::Solver {
 public:
  static drillsim::Schema schema() {
    drillsim::Schema s = drillsim::at::common_schema();
    s.push_back(drillsim::integer("monte_carlo_samples",
                                  "samples of the nonlinear Newmark Monte Carlo run beside it (seed: 2000); 0: none")
                    .at_least(0)
                    .otherwise(std::int64_t{2000}));
    s.push_back(drillsim::integer("monte_carlo_block", "samples advanced together by one Monte Carlo kernel call")
                    .within(1, 4096)
                    .otherwise(std::int64_t{32}));
    s.push_back(drillsim::choice("expectation", {"closed_form", "quadrature"},
                                 "the law's closed forms (eqs 5.22-5.31) or Gauss-Hermite quadrature of its values")
                    .otherwise(std::string("closed_form")));
    s.push_back(drillsim::integer("quadrature_order", "Gauss-Hermite nodes per Gaussian variable for the fallback")
                    .within(2, 200)
                    .otherwise(std::int64_t{48}));
    s.push_back(drillsim::boolean("speed_slope",
                                  "linearise TOB in the bit speed too (E[dTOB/d omega] as a damping at the bit); "
                                  "false: the seed's linearisation in the depth of cut only (eqs 5.20-5.29)")
                    .otherwise(true));
    s.push_back(drillsim::real("validity_threshold", "1",
                               "warn when SL predicts a probability of a stuck or reversing bit, or of bit bounce, "
                               "above this at any recorded instant (the Gaussian closure's validity)")
                    .within(0.0, 1.0)
                    .otherwise(1e-3));
    return s;
  }
  static std::vector<drillsim::Slot> slots() {
    return {{"model", drillsim::PluginKind::element_model, true, false, "the string (axial_torsional_bar)"},
            {"bit_rock", drillsim::PluginKind::bit_rock_law, true, false, "WOB and TOB at the bit (drag_bit)"},
            {"friction", drillsim::PluginKind::friction_law, false, false, "u of the bit-rock law (eq 5.11)"},
            {"excitation", drillsim::PluginKind::random_input, true, false,
             "white-noise force at the bit's axial DOF (eq 5.14; white_noise, S0 in N^2 s)",
             drillsim::RandomNature::process}};
  }

  explicit StatisticalLinearisation(const drillsim::ParameterSet& p)
      : samples_(static_cast<std::uint64_t>(p.integer("monte_carlo_samples"))),
        block_(static_cast<std::size_t>(p.integer("monte_carlo_block"))) {
    options_.force_quadrature = p.text("expectation") == "quadrature";
    validity_threshold_ = p.real("validity_threshold");
    options_.quadrature_order = static_cast<std::size_t>(p.integer("quadrature_order"));
    options_.speed_slope = p.boolean("speed_slope");
    (void)drillsim::at::make_time_grid(p);  // the grid's rules, checked before the run
    if (samples_ == 1)
      throw std::invalid_argument("parameter 'monte_carlo_samples' = 1 (rule: 0 for none, or >= 2 for a spread)");
  }

  Status validate(drillsim::StudyContext& context, drillsim::ConfigReport& report) noexcept override {
    return drillsim::at::validate_study(context, report, samples_, "monte_carlo_samples");
  }

  Status run(drillsim::StudyContext& context) noexcept override {
    try {
      drillsim::at::Study study;
      DRILLSIM_TRY(drillsim::at::make_study(context, study));
      drillsim::at::StochasticNewmarkResult sn;
      DRILLSIM_TRY(drillsim::at::run_stochastic_newmark(context, study, options_, sn));
      drillsim::at::warn_outside_validity(context, study, sn, validity_threshold_);
      drillsim::at::MonteCarloResult mc;
      if (samples_ > 0) DRILLSIM_TRY(drillsim::at::run_monte_carlo(context, study, samples_, block_, mc));
      return drillsim::at::publish(context, study, &sn, samples_ > 0 ? &mc : nullptr);
    } catch (const std::exception& error) {
      return Status::failure(error.what());
    }
  }

 private:
  std::uint64_t samples_;
  std::size_t block_;
  double validity_threshold_ = 1e-3;
  drillsim::at::BitLinearisationOptions options_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(StatisticalLinearisation, "statistical_linearisation", "1.0.0",
                       "axial-torsional string: statistical linearisation + stochastic Newmark (+ MC check), ch 5")
