// What both chapter-5 solver plugins share: the time grid and its checks, the setup from the study's components
// (model, bit-rock law, friction, white noise, static state), the stochastic Newmark run, and the tables, plots
// and summary scalars of Figs 5.5-5.14 for whichever of the two methods ran.
#pragma once

#include <cstddef>
#include <drillsim/sdk.hpp>
#include <memory>
#include <string>
#include <vector>

#include "bit_linearisation.hpp"
#include "bit_system.hpp"
#include "newmark_step.hpp"

namespace drillsim::at {

/// Parameters both solvers take (dt, duration, output, report time, probe times, static solve).
Schema common_schema();

struct TimeGrid {
  double dt = 0.0;
  std::size_t steps = 0;
  std::vector<std::size_t> record_steps;  // ascending, unique: outputs, report, probes
  std::vector<std::size_t> output_steps;
  std::size_t report_step = 0;
  std::vector<std::size_t> probe_steps;
  /// Index of `step` in record_steps.
  [[nodiscard]] std::size_t record_index(std::size_t step) const;
};
/// Throws std::invalid_argument naming the [solver] key (duration not a multiple of dt, report time beyond the
/// duration, ...).
TimeGrid make_time_grid(const ParameterSet& p);

/// Everything set up from the components, the static state solved.
struct Study {
  BitSystem system;
  NoiseIntensity noise;
  const RandomInput* excitation = nullptr;
  std::size_t noise_dof = 0;
  StaticState initial;
  TimeGrid grid;
  std::unique_ptr<NewmarkStep> step;
  double critical_depth = 0.0;     // first depth > 0 where the law's WOB slope drops (d* of the drag bit); NaN if none
  double fastest_frequency = 0.0;  // rad/s, of M and K with the bit's static contact slope
  // A controlled top (system.controlled): the [controller], configured from the string, and its delay in steps.
  Controller* controller = nullptr;
  std::size_t bit_speed_delay_steps = 0;
  std::size_t analysis_start_step = 0;  // the Monte Carlo's window (analysis_start_step, steps] of the summary
};
/// A model with a controlled top needs the context's "controller" (refused without one: the top would run free),
/// and a "controller" needs a controlled top (one drive per top).
Status make_study(StudyContext& context, Study& out);

/// The stochastic Newmark moments of the bit at every record step.
struct BitMoments {
  GaussianBitState state;
  BitRockExpectation expectation;
};
struct StochasticNewmarkResult {
  std::vector<BitMoments> records;  // one per TimeGrid::record_steps
  bool closed_form = true;
  double seconds = 0.0;
};
Status run_stochastic_newmark(StudyContext& context, Study& study, const BitLinearisationOptions& options,
                              StochasticNewmarkResult& out);

/// Monte Carlo values: per sample, depth of cut then bit speed at every record step.
struct MonteCarloResult {
  std::size_t samples = 0;
  std::size_t stride = 0;  // values per sample: 2 x records, then NewmarkSampler's SamplerSummary
  std::vector<double> values;
  double seconds = 0.0;
};

/// The fastest growth rate (1/s, the largest real part of the eigenvalues) of the string linearised about its
/// operating point: M, C plus the bit's torque-speed slope d TOB / d omega at the bit's torsional DOF, K plus the
/// WOB slope at its axial DOF. Positive when the friction weakens with speed faster than the damping holds the
/// string (eqs 5.11, 3.8): the steady rotation is unstable and stick-slip grows.
double operating_point_growth_rate(const Study& study);

/// Warns (stderr, run.json; an error under --strict) where the Gaussian closure of statistical linearisation is
/// outside its validity: an unstable operating point (velocity weakening), or a predicted probability of a negative
/// bit speed (the bit sticks or reverses) or of a negative depth of cut (the bit bounces off the rock) above
/// `threshold` at any recorded instant. SL cannot represent either; the Monte Carlo solver can.
void warn_outside_validity(StudyContext& context, const Study& study, const StochasticNewmarkResult& sn,
                           double threshold);

/// The checks of validate() for both chapter-5 solvers: the set-up of make_study, and the memory `samples` Monte
/// Carlo samples need (reported at `samples_key`).
Status validate_study(StudyContext& context, ConfigReport& report, std::uint64_t samples,
                      const std::string& samples_key) noexcept;

/// Tables, plots and summary scalars (see docs/axial-torsional.md, "Outputs").
Status publish(StudyContext& context, const Study& study, const StochasticNewmarkResult* sn,
               const MonteCarloResult* mc);

}  // namespace drillsim::at
