// The short-time Gaussian of a scalar first-order Markov process w' = a(w) + sqrt(G) xi (first_order.hpp): the
// moments every step of the 1-D engines starts from (the stationary solve of first_order.hpp and the transient
// march with a stick point of first_order_transient.hpp), written once.
#pragma once

#include <cstddef>
#include <vector>

#include "first_order.hpp"

namespace drillsim::path_integration {

/// Mean and variance of every source after tau, in place: m holds the sources' start values and becomes the
/// means, s their start variances (0 for a point source) and becomes the variances. RK4 of m' = a(m),
/// s' = 2 a'(m) s + G (the drift linearised along the mean path, as linearised_step() of transition.hpp in two
/// dimensions; seed eqs 4.27-4.29).
void scalar_transition_moments(const ScalarSystem& system, double tau, std::size_t substeps, std::vector<double>& m,
                               std::vector<double>& s);

}  // namespace drillsim::path_integration
