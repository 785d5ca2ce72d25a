// The Monte Carlo run of a chapter-5 study: NewmarkSampler over the host's thread pool (map_samples), values in
// sample order so every statistic is independent of the thread count.
#pragma once

#include <cstdint>
#include <drillsim/sdk.hpp>

#include "study.hpp"

namespace drillsim::at {

Status run_monte_carlo(StudyContext& context, const Study& study, std::uint64_t samples, std::size_t block,
                       MonteCarloResult& out);

}  // namespace drillsim::at
