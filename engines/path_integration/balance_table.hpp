// The table pi/balance of both path-integration solvers (the chapter-4 `path_integration` and the general
// `model_path_integration`, docs/path-integration.md 4, 9): one row per step of the march, its probability balance.
#pragma once

#include <cstddef>
#include <drillsim/results.hpp>
#include <string>

#include "path_integrator.hpp"

namespace drillsim::path_integration {

/// The empty table: step, t (in `time_unit`), density, line, stick, outflow, total, step_error, step_outflow and the
/// outflow through each bound (cumulative).
Table balance_table(const std::string& time_unit);

/// Appends step `step`'s row (1 the first): `report` after it, its time `time` in the table's unit, `step_outflow`
/// the probability that left in this step.
void add_balance_row(Table& table, std::size_t step, double time, const StepReport& report, double step_outflow);

}  // namespace drillsim::path_integration
