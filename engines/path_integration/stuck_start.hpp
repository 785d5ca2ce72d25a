// The starting field of a random static friction coefficient (seed eq 4.23, Fig 4.4): every sample is stuck on the
// stick line and leaves it at its own twist at capacity x0(mu1), which is linear in mu1, so a Gaussian mu1 is a
// Gaussian leave point N(x0, sd_x0) along the line. One rule for both path-integration solvers: the chapter-4
// `path_integration` and the general `model_path_integration` ([static_friction], docs/path-integration.md 9).
#pragma once

#include <vector>

#include "grid.hpp"
#include "path_integrator.hpp"

namespace drillsim::path_integration {

/// Stuck masses at the grid's x nodes x_A within +-truncation leave_sd of leave_mean, of weight
/// w_A exp(-(x_A - leave_mean)^2 / (2 leave_sd^2)) (PathIntegrator::start_stuck normalises them), each placed `lead`
/// behind its leave point on the line (at x_A - lead) and released at x_A (StuckMass::release), so that all of them
/// leave together, lead / line speed after the start. leave_sd > 0.
std::vector<StuckMass> gaussian_stuck_start(const Grid& grid, double leave_mean, double leave_sd, double truncation,
                                            double lead);

}  // namespace drillsim::path_integration
