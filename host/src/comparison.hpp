// [[compare]]: two cases' result tables set side by side after the run. The host does it, not a solver, so
// any two methods that write tables on the same abscissa (path integration vs Monte Carlo, statistical
// linearisation vs Monte Carlo, Coulomb vs exponential friction) are compared by editing the config.
#pragma once

#include <vector>

#include "drillsim/results.hpp"
#include "json_writer.hpp"
#include "study_config.hpp"

namespace drillsim::host {

/// Appends the comparison's tables (named comparisons/<name>/...) to `store` and its scalars to `summary`
/// (an object). Throws RunError naming the comparison and the missing table or column when the cases did
/// not write what it asks for.
void compare_cases(const Comparison& comparison, ResultStore& store, Json& summary);

}  // namespace drillsim::host
