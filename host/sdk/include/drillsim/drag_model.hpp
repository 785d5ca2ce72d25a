// Plugin kind: torque-and-drag model of a drillstring lying in a wellbore (seed chapter 6).
//
// The host-side well library turns a trajectory and a string into elements, listed from the bit up; the
// model computes the axial force and torque at every node for a block of samples whose friction and
// contact factor may differ per element (random strategies, seed 6.4.2).
#pragma once

#include <cstddef>

#include "drillsim/plugin.hpp"

namespace drillsim {

enum class DragOperation { hoisting, lowering, rotating_off_bottom, rotating_on_bottom, ream_out, ream_in };

/// Element geometry (structure of arrays, element 0 at the bit). Angles in rad, lengths in m.
struct DragGeometry {
  std::size_t element_count = 0;
  const double* length = nullptr;              // m
  const double* inclination_lower = nullptr;   // rad, at the element's lower (bit-side) node
  const double* inclination_upper = nullptr;   // rad
  const double* azimuth_lower = nullptr;       // rad
  const double* azimuth_upper = nullptr;       // rad
  const double* buoyed_unit_weight = nullptr;  // N/m
  const double* outer_diameter = nullptr;      // m (torque arm = OD / 2)
};

struct DragLoadCase {
  DragOperation operation = DragOperation::hoisting;
  double weight_on_bit = 0.0;  // N, rotating on bottom
  double torque_on_bit = 0.0;  // N m, rotating on bottom
  double axial_speed = 0.0;    // m/s, ream-out / ream-in (magnitude)
  double rotary_speed = 0.0;   // rad/s, ream-out / ream-in
};

struct DragRequest {
  const DragGeometry* geometry = nullptr;
  DragLoadCase load;
  std::size_t sample_count = 0;
  const double* friction = nullptr;           // 1, sample_count x element_count, sample-major
  const double* contact = nullptr;            // 1, same layout, optional (null: full contact)
  double* tension = nullptr;                  // N, out, sample_count x (element_count + 1); node 0 at the bit
  double* torque = nullptr;                   // N m, out, same layout, optional
  double* normal_force_per_length = nullptr;  // N/m, out, sample_count x element_count, optional
};

class DragModel : public Plugin {
 public:
  static constexpr PluginKind kind = PluginKind::drag_model;
  ~DragModel() override;

  virtual Status evaluate(const DragRequest& request) const noexcept = 0;
};

}  // namespace drillsim
