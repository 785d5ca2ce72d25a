// The Monte Carlo run of a chapter-5 study: NewmarkSampler over the host's thread pool (map_samples), values in
// sample order so every statistic is independent of the thread count.
#pragma once

#include <cstdint>
#include <drillsim/sdk.hpp>

#include "study.hpp"

namespace drillsim::at {

Status run_monte_carlo(StudyContext& context, const Study& study, std::uint64_t samples, std::size_t block,
                       MonteCarloResult& out);

/// The stick statistics over the window (analysis_start, duration] (docs/control.md 9a): mc_stick_fraction_1
/// (the mean share of the window's steps a sample ends stuck, with its standard error) and
/// mc_stick_slip_probability_1 (the share of samples that stick at least once in the window, with its binomial
/// standard error); with a controlled top also the controller's gains and the drive's statistics (controller.*),
/// with a warning when the drive was at its limit.
void publish_stick_and_drive(StudyContext& context, const Study& study, const MonteCarloResult& mc);

}  // namespace drillsim::at
