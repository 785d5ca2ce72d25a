// The broomstick: surface hook load and torque of a string tripped to a series of bit depths, with the
// friction of the cased hole (above the casing shoe) and of the open hole below it (seed chapter 6 soft
// string, eqs 6.1-6.3, at every bit depth).
#pragma once

#include <drillsim/drag_model.hpp>
#include <drillsim/parameters.hpp>
#include <drillsim/status.hpp>
#include <limits>
#include <memory>
#include <vector>

#include "engines/well/torque_drag_setup.hpp"

namespace drillsim::friction_calibration {

class Broomstick {
 public:
  /// `p` holds torque_drag keys (well, string, fluids, element layout; missing ones take torque_drag's
  /// defaults). `shoe` is the casing shoe's measured depth (NaN: no casing, one friction everywhere). The
  /// string's top section fills up to the surface at every bit depth. Throws std::invalid_argument naming the
  /// bit depth and the key when a bit depth does not fit the string.
  Broomstick(const ParameterSet& p, double shoe, const std::vector<double>& bit_depths);

  [[nodiscard]] std::size_t depth_count() const noexcept { return stops_.size(); }
  [[nodiscard]] double bit_depth(std::size_t k) const noexcept { return depths_[k]; }
  [[nodiscard]] double well_depth() const noexcept;
  [[nodiscard]] double shoe() const noexcept { return shoe_; }

  /// Surface hook load (N) and torque (N m) at bit depth k for `operation`, friction `cased` above the shoe
  /// and `open` below.
  Status surface(const DragModel& model, DragOperation operation, std::size_t k, double cased, double open,
                 double& hook_load, double& torque) const;

  /// The same with one friction coefficient per element of bit depth k (element 0 at the bit).
  Status surface(const DragModel& model, DragOperation operation, std::size_t k, const std::vector<double>& mu,
                 double& hook_load, double& torque) const;
  [[nodiscard]] std::size_t element_count(std::size_t k) const noexcept { return stops_[k]->elements.count; }
  [[nodiscard]] bool element_cased(std::size_t k, std::size_t element) const noexcept {
    return stops_[k]->element_hole[element] < stops_[k]->hole.size();
  }

 private:
  std::vector<std::unique_ptr<torque_drag::TorqueDragSetup>> stops_;
  std::vector<double> depths_;
  double shoe_ = std::numeric_limits<double>::quiet_NaN();
};

/// The smallest bit depth the string reaches: the length of every section but the top one.
double shortest_bit_depth(const ParameterSet& p);

}  // namespace drillsim::friction_calibration
