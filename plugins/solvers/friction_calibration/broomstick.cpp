#include "broomstick.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace drillsim::friction_calibration {
namespace {

/// torque_drag's full parameter set: its defaults, the keys of `p` it knows on top.
ParameterSet torque_drag_parameters(const ParameterSet& p) {
  ParameterSet out;
  for (const ParamSpec& spec : torque_drag::torque_drag_schema()) {
    if (const Value* v = p.find(spec.name))
      out.set(spec.name, *v);
    else if (!spec.required)
      out.set(spec.name, spec.default_value);
  }
  out.set("buckling", false);
  out.set("strategy", std::string("deterministic"));
  return out;
}

}  // namespace

double shortest_bit_depth(const ParameterSet& p) {
  const std::vector<ParameterSet>& string = p.tables("string");
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < string.size(); ++i) length += string[i].real("length");
  return length;
}

Broomstick::Broomstick(const ParameterSet& p, double shoe, const std::vector<double>& bit_depths)
    : depths_(bit_depths), shoe_(shoe) {
  ParameterSet base = torque_drag_parameters(p);
  if (!std::isnan(shoe)) {
    if (!(shoe > 0.0) || !std::isfinite(shoe)) {
      std::ostringstream out;
      out << "solver.casing_shoe_depth = " << shoe << ": the rule is 0 < casing_shoe_depth (m)";
      throw std::invalid_argument(out.str());
    }
    ParameterSet cased;
    cased.set("label", std::string("cased_hole"));
    cased.set("bottom_md", shoe);
    cased.set("friction", 0.0);  // the friction is set per evaluation
    base.set("hole", std::vector<ParameterSet>{cased});
  }
  // The top string section must fill up to the surface: its length comes from the bit depth.
  std::vector<ParameterSet> string = base.tables("string");
  if (!string.empty()) {
    ParameterSet top;
    for (const auto& [name, value] : string.back().entries())
      if (name != "length") top.set(name, value);
    string.back() = top;
    base.set("string", string);
  }
  for (double depth : bit_depths) {
    ParameterSet at = base;
    at.set("bit_depth", depth);
    try {
      stops_.push_back(std::make_unique<torque_drag::TorqueDragSetup>(torque_drag::make_setup(at)));
    } catch (const std::invalid_argument& error) {
      std::ostringstream out;
      out.precision(12);
      out << "bit depth " << depth << " m: " << error.what();
      throw std::invalid_argument(out.str());
    }
  }
}

double Broomstick::well_depth() const noexcept {
  return stops_.empty() ? 0.0 : stops_.front()->trajectory->total_depth();
}

Status Broomstick::surface(const DragModel& model, DragOperation operation, std::size_t k, double cased, double open,
                           double& hook_load, double& torque) const {
  // The shoe is an element end (torque_drag's hole sections), so each element is wholly cased or open.
  std::vector<double> mu(element_count(k));
  for (std::size_t i = 0; i < mu.size(); ++i) mu[i] = element_cased(k, i) ? cased : open;
  return surface(model, operation, k, mu, hook_load, torque);
}

Status Broomstick::surface(const DragModel& model, DragOperation operation, std::size_t k,
                           const std::vector<double>& mu, double& hook_load, double& torque) const {
  const torque_drag::TorqueDragSetup& setup = *stops_[k];
  const well::Elements& e = setup.elements;
  DragGeometry geometry;
  geometry.element_count = e.count;
  geometry.length = e.length.data();
  geometry.inclination_lower = e.inclination_lower.data();
  geometry.inclination_upper = e.inclination_upper.data();
  geometry.azimuth_lower = e.azimuth_lower.data();
  geometry.azimuth_upper = e.azimuth_upper.data();
  geometry.buoyed_unit_weight = e.buoyed_unit_weight.data();
  geometry.outer_diameter = e.outer_diameter.data();
  std::vector<double> tension(e.count + 1), moment(e.count + 1);
  DragRequest request;
  request.geometry = &geometry;
  request.load = setup.load;
  request.load.operation = operation;
  request.sample_count = 1;
  request.friction = mu.data();
  request.tension = tension.data();
  request.torque = moment.data();
  DRILLSIM_TRY(model.evaluate(request));
  hook_load = tension[e.count];
  torque = moment[e.count];
  return Status::ok();
}

}  // namespace drillsim::friction_calibration
