// model_path_integration's [static_friction]: the rules that decide whether a random static friction coefficient
// mu_s reaches the path integration only through its starting field along the stick line (seed eq 4.23, Fig 4.4),
// as the chapter-4 path_integration carries its [random.static_friction] (docs/path-integration.md 9).
#pragma once

#include <drillsim/sdk.hpp>
#include <string>

namespace drillsim::model_pi {

/// Whether `input` is an untruncated Gaussian: its draws at fixed keys are mean + sd z with z the SDK's normal of
/// the same keys (standard_normal, or fill_standard_normals: the gaussian plugin's two generators) for the input's
/// own mean and variance. A truncated Gaussian (inverse CDF of a uniform), a uniform, lognormal or any other law
/// draws other values. The host does not tell a solver which plugin fills a slot, so the draws are the test.
bool untruncated_gaussian(const RandomInput& input);

/// "" when the law's kinetic coefficient does not move with its static one over mean +- 4 sd (probed at sliding
/// speeds 0 to 1e9 stick tolerances, against the law's own mu_s), else where it moves.
std::string kinetic_follows_static(const FrictionLaw& law, double mean, double sd);

}  // namespace drillsim::model_pi
