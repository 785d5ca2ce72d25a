#include "field_data.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <drillsim/units.hpp>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace drillsim::friction_calibration {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> split_fields(const std::string& line) {
  const char separator = line.find(',') != std::string::npos ? ',' : line.find(';') != std::string::npos ? ';' : '\t';
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, separator)) fields.push_back(trim(field));
  if (!line.empty() && line.back() == separator) fields.emplace_back();
  return fields;
}

bool parse_number(const std::string& field, double& value) {
  if (field.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && errno != ERANGE && std::isfinite(value);
}

}  // namespace

DragOperation field_operation(const std::string& name) {
  const std::string n = lower(trim(name));
  if (n == "pick_up" || n == "pickup" || n == "pick-up" || n == "hoisting" || n == "pooh" || n == "trip_out")
    return DragOperation::hoisting;
  if (n == "slack_off" || n == "slackoff" || n == "slack-off" || n == "lowering" || n == "rih" || n == "trip_in")
    return DragOperation::lowering;
  if (n == "rotating" || n == "rotating_off_bottom" || n == "rob" || n == "free_rotating")
    return DragOperation::rotating_off_bottom;
  throw std::invalid_argument("operation '" + name +
                              "' is not one of: pick_up (hoisting, pooh), slack_off (lowering, rih), rotating "
                              "(rotating_off_bottom)");
}

FieldData read_field_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the field-data file");
  FieldData data;
  int depth_column = -1, operation_column = -1, hook_column = -1, torque_column = -1;
  bool header = false;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string text = trim(line);
    if (text.empty() || text[0] == '#') continue;
    auto fail = [&](const std::string& why) {
      throw std::invalid_argument(path + ":" + std::to_string(line_number) + ": " + why);
    };
    const std::vector<std::string> fields = split_fields(text);
    if (!header) {
      header = true;
      for (std::size_t c = 0; c < fields.size(); ++c) {
        const units::HeaderField f = units::parse_header(fields[c]);
        const std::string name = lower(f.name);
        auto unit_of = [&](const char* si) {
          if (f.unit.empty()) return std::string();
          try {
            (void)units::to_si(1.0, f.unit, si);
          } catch (const std::invalid_argument& error) {
            fail("column '" + fields[c] + "': " + error.what());
          }
          return f.unit;
        };
        const int column = static_cast<int>(c);
        if (name == "bit_depth" || name == "md" || name == "depth" || name == "bit depth" || name == "measured_depth") {
          depth_column = column;
          data.depth_unit = unit_of("m");
        } else if (name == "operation") {
          operation_column = column;
        } else if (name == "hook_load" || name == "hookload" || name == "hook load") {
          hook_column = column;
          data.hook_load_unit = unit_of("N");
        } else if (name == "torque" || name == "surface_torque") {
          torque_column = column;
          data.torque_unit = unit_of("N m");
        }
      }
      if (depth_column < 0 || operation_column < 0 || hook_column < 0)
        fail(
            "the header must name the columns bit_depth, operation and hook_load (with units, e.g. "
            "'bit_depth [ft], operation, hook_load [klbf]'), found '" +
            text + "'");
      continue;
    }
    const int needed = std::max({depth_column, operation_column, hook_column});
    if (static_cast<int>(fields.size()) <= needed)
      fail("expected at least " + std::to_string(needed + 1) + " columns, found " + std::to_string(fields.size()));
    FieldPoint point;
    point.line = line_number;
    double value = 0.0;
    if (!parse_number(fields[depth_column], value) || value <= 0.0)
      fail("bit depth '" + fields[depth_column] + "' is not a positive number");
    point.bit_depth = data.depth_unit.empty() ? value : units::to_si(value, data.depth_unit, "m");
    try {
      point.operation = field_operation(fields[operation_column]);
    } catch (const std::invalid_argument& error) {
      fail(error.what());
    }
    if (!parse_number(fields[hook_column], value)) fail("hook load '" + fields[hook_column] + "' is not a number");
    point.hook_load = data.hook_load_unit.empty() ? value : units::to_si(value, data.hook_load_unit, "N");
    point.torque = std::nan("");
    if (torque_column >= 0 && torque_column < static_cast<int>(fields.size()) && !fields[torque_column].empty()) {
      if (!parse_number(fields[torque_column], value)) fail("torque '" + fields[torque_column] + "' is not a number");
      point.torque = data.torque_unit.empty() ? value : units::to_si(value, data.torque_unit, "N m");
    }
    data.points.push_back(point);
  }
  if (data.points.empty()) throw std::invalid_argument(path + ": no field-data rows");
  return data;
}

}  // namespace drillsim::friction_calibration
