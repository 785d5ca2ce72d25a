// What the torque_drag solver builds from its config table before running: the trajectory, the string,
// the elements and the operations, all checked (errors name the key and the value found).
#pragma once

#include <drillsim/drag_model.hpp>
#include <drillsim/parameters.hpp>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "discretisation.hpp"
#include "drillstring.hpp"
#include "section_builder.hpp"
#include "trajectory.hpp"

namespace drillsim::torque_drag {

/// One operation and the summary names of its surface values.
struct OperationInfo {
  DragOperation operation;
  const char* name;          // config spelling, table and plot prefix
  const char* title;         // for plots
  const char* hookload_key;  // summary / SampleSet name of the surface axial force
  const char* torque_key;    // of the surface torque, null when the string does not rotate
};

const OperationInfo& operation_info(DragOperation operation) noexcept;
/// Throws std::invalid_argument naming solver.operations when `name` is not an operation.
DragOperation operation_from(const std::string& name);

/// A hole section with its own friction coefficient, e.g. the cased hole down to the shoe (from the surface
/// down; below the last one the hole has solver.friction).
struct HoleSection {
  std::string label;
  double bottom_md = 0.0;  // m
  double friction = 0.0;   // 1
};

enum class Strategy { deterministic, random_friction, random_contact, random_friction_and_contact };

struct TorqueDragSetup {
  std::unique_ptr<well::Trajectory> trajectory;
  std::unique_ptr<well::Drillstring> string;
  well::Elements elements;
  std::vector<DragOperation> operations;
  Strategy strategy = Strategy::deterministic;
  std::uint64_t samples = 0;
  double friction = 0.0;
  std::vector<HoleSection> hole;                    // solver.hole, surface down; empty: solver.friction everywhere
  std::vector<std::size_t> element_hole;            // per element: index into `hole`, hole.size() below the last one
  std::vector<double> element_friction;             // per element: the deterministic friction coefficient
  double contact_probability[3] = {0.0, 1.0, 1.0};  // by well::ElementKind: vertical, hold, curved
  DragLoadCase load;                                // WOB, TOB and ream speeds (operation set per run)
  double hole_diameter = 0.0, youngs_modulus = 0.0;
  bool buckling = true;
  bool write_survey = false;
  bool profile_statistics = true;
  bool diagnostics = true;
  std::size_t profile_points = 0;
  double hold_length_ratio = std::numeric_limits<double>::quiet_NaN();  // s_well: hold / all other sections
};

/// The solver's schema (one place for the plugin and its tests).
Schema torque_drag_schema();

/// Builds everything; throws std::invalid_argument naming the key ("solver.string[1].inner_diameter").
TorqueDragSetup make_setup(const ParameterSet& parameters);

/// Per element of `elements`: the index of the hole section its midpoint lies in (hole.size() below the last).
std::vector<std::size_t> hole_of_elements(const well::Elements& elements, const std::vector<HoleSection>& hole);

/// Reads the [[solver.well]] / [[solver.string]] sub-tables into specs (labels "solver.well[i]").
std::vector<well::SectionSpec> section_specs(const std::vector<ParameterSet>& tables);
std::vector<well::StringSectionSpec> string_specs(const std::vector<ParameterSet>& tables);

}  // namespace drillsim::torque_drag
