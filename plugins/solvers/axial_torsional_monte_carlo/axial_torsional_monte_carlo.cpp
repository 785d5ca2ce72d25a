// Solver `axial_torsional_monte_carlo`: Monte Carlo of the nonlinear axial-torsional string with bit-rock
// interaction (seed eq 5.14, section 5.5), each sample integrated by the Newmark scheme of eqs 5.33, 5.34 with
// the true bit forces solved implicitly every step (engine/newmark_sampler.hpp): bit bounce and stick included,
// any random input at the bit (white noise, or a coloured process). Samples are batched through the host's
// thread pool. docs/axial-torsional.md describes the equations and outputs. [controller] drives a top drive
// (axial_torsional_bar top_drive = "controller"): docs/control.md, "Top drive on the axial-torsional string".
#include <cmath>
#include <drillsim/counts.hpp>
#include <drillsim/sdk.hpp>
#include <string>

#include "engines/axial_torsional/monte_carlo_study.hpp"

namespace {

using drillsim::Status;

class AxialTorsionalMonteCarlo final : public drillsim::Solver {
 public:
  static drillsim::Schema schema() {
    drillsim::Schema s = drillsim::at::common_schema();
    s.push_back(
        drillsim::integer("samples", "Monte Carlo samples (seed 5.5: 2000)").at_least(2).otherwise(std::int64_t{2000}));
    s.push_back(drillsim::integer("block", "samples advanced together by one kernel call")
                    .within(1, 4096)
                    .otherwise(std::int64_t{32}));
    s.push_back(drillsim::real("analysis_start", "s",
                               "start of the window [analysis_start, duration] of the stick statistics "
                               "(mc_stick_fraction_1, mc_stick_slip_probability_1); none: not reported")
                    .at_least(0.0)
                    .optional_without_default());
    return s;
  }
  static std::vector<drillsim::Slot> slots() {
    return {{"model", drillsim::PluginKind::element_model, true, false, "the string (axial_torsional_bar)"},
            {"bit_rock", drillsim::PluginKind::bit_rock_law, true, false, "WOB and TOB at the bit (drag_bit)"},
            {"friction", drillsim::PluginKind::friction_law, false, false, "u of the bit-rock law (eq 5.11)"},
            {"excitation", drillsim::PluginKind::random_input, true, false,
             "random force at the bit's axial DOF (N; white_noise for eq 5.14)", drillsim::RandomNature::process},
            {"controller", drillsim::PluginKind::controller, false, false,
             "top-drive controller: the motor torque on the model's top each step (axial_torsional_bar top_drive = "
             "\"controller\")"}};
  }

  explicit AxialTorsionalMonteCarlo(const drillsim::ParameterSet& p)
      : samples_(static_cast<std::uint64_t>(p.integer("samples"))),
        block_(static_cast<std::size_t>(p.integer("block"))) {
    const drillsim::at::TimeGrid grid = drillsim::at::make_time_grid(p);
    if (p.has("analysis_start")) {
      // A whole number of steps before the end, never rounded into the window silently.
      const double start = p.real("analysis_start");
      if (start > 0.0)
        analysis_start_step_ = static_cast<std::size_t>(
            drillsim::whole_count(start, grid.dt, "analysis_start", "'analysis_start' / 'dt'"));
      if (analysis_start_step_ >= grid.steps)
        throw drillsim::ParameterError("analysis_start",
                                       "analysis_start lies at or beyond the duration (rule: "
                                       "0 <= analysis_start < duration)");
      stick_window_ = true;
    }
  }

  Status validate(drillsim::StudyContext& context, drillsim::ConfigReport& report) noexcept override {
    return drillsim::at::validate_study(context, report, samples_, "samples");
  }

  Status run(drillsim::StudyContext& context) noexcept override {
    try {
      drillsim::at::Study study;
      DRILLSIM_TRY(drillsim::at::make_study(context, study));
      study.analysis_start_step = analysis_start_step_;
      drillsim::at::MonteCarloResult mc;
      DRILLSIM_TRY(drillsim::at::run_monte_carlo(context, study, samples_, block_, mc));
      DRILLSIM_TRY(drillsim::at::publish(context, study, nullptr, &mc));
      if (stick_window_ || study.controller != nullptr) drillsim::at::publish_stick_and_drive(context, study, mc);
      return Status::ok();
    } catch (const std::exception& error) {
      return Status::failure(error.what());
    }
  }

 private:
  std::uint64_t samples_;
  std::size_t block_;
  std::size_t analysis_start_step_ = 0;
  bool stick_window_ = false;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(AxialTorsionalMonteCarlo, "axial_torsional_monte_carlo", "1.0.0",
                       "axial-torsional string with bit-rock interaction: nonlinear Newmark Monte Carlo (ch 5)")
