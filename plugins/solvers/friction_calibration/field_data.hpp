// Field data for the broomstick chart and the friction calibration: a CSV of bit depth, operation, hook
// load and optionally surface torque, as a rig records them.
//
// The first non-comment line is a header naming the columns, each with its unit in brackets or parentheses:
// `bit_depth [ft], operation, hook_load [klbf], torque [kft lbf]` (names: bit_depth / md / depth, operation,
// hook_load / hookload, torque; units from drillsim/units.hpp; a column without a unit is SI). Operations:
// pick_up / hoisting / pooh, slack_off / lowering / rih, rotating / rotating_off_bottom. `#` lines are
// comments; comma, semicolon or tab separated. Errors name the file and line.
#pragma once

#include <drillsim/drag_model.hpp>
#include <string>
#include <vector>

namespace drillsim::friction_calibration {

struct FieldPoint {
  double bit_depth = 0.0;  // m
  DragOperation operation = DragOperation::hoisting;
  double hook_load = 0.0;  // N
  double torque = 0.0;     // N m; NaN when not recorded
  std::size_t line = 0;    // in the file, for messages
};

struct FieldData {
  std::vector<FieldPoint> points;
  std::string depth_unit, hook_load_unit, torque_unit;  // as the header named them ("" = SI)
};

/// Throws std::invalid_argument "<path>:<line>: ..." for a bad row or header.
FieldData read_field_data(const std::string& path);

/// Operation spelled as in field data (see above); throws std::invalid_argument listing the spellings.
DragOperation field_operation(const std::string& name);

}  // namespace drillsim::friction_calibration
