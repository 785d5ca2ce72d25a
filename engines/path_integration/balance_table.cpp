#include "balance_table.hpp"

namespace drillsim::path_integration {

Table balance_table(const std::string& time_unit) {
  return {"pi/balance",
          "probability balance after every path-integration step",
          {{"step", "1", {}},
           {"t", time_unit, {}},
           {"density", "1", {}},
           {"line", "1", {}},
           {"stick", "1", {}},
           {"outflow", "1", {}},
           {"total", "1", {}},
           {"step_error", "1", {}},
           {"step_outflow", "1", {}},
           {"outflow_x_min", "1", {}},
           {"outflow_x_max", "1", {}},
           {"outflow_v_min", "1", {}},
           {"outflow_v_max", "1", {}}}};
}

void add_balance_row(Table& table, std::size_t step, double time, const StepReport& report, double step_outflow) {
  const double values[] = {static_cast<double>(step),
                           time,
                           report.density_mass,
                           report.line_mass,
                           report.stick_mass,
                           report.outflow,
                           report.total,
                           report.step_error,
                           step_outflow,
                           report.outflow_by_bound[0],
                           report.outflow_by_bound[1],
                           report.outflow_by_bound[2],
                           report.outflow_by_bound[3]};
  for (std::size_t c = 0; c < 13; ++c) table.columns[c].values.push_back(values[c]);
}

}  // namespace drillsim::path_integration
