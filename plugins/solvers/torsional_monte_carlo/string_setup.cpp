#include "string_setup.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "engines/control/drive_attachment.hpp"

namespace drillsim::torsional {

namespace {

double required(double value, const std::string& name) {
  if (std::isfinite(value)) return value;
  throw std::invalid_argument("[model] has no " + name +
                              " in its operating point; torsional_monte_carlo needs a torsional string model "
                              "with a rotary speed, a weight on bit and a frame (e.g. torsional_bar)");
}

}  // namespace

bool StringSetup::random() const noexcept {
  return (bit_torque != nullptr && bit_torque->variance(dt) > 0.0) ||
         (static_friction != nullptr && static_friction->variance(dt) > 0.0);
}

void StringSetup::drive(double time, std::vector<double>& load) const noexcept {
  // Real frame: M theta'' + C theta' + K theta = C Omega 1 + K 1 Omega t - E T (docs/torsional-fem.md).
  load.resize(dofs);
  for (std::size_t i = 0; i < dofs; ++i) load[i] = top_speed * (damping_rigid[i] + time * stiffness_rigid[i]);
}

StringSetup make_setup(const ElementModel& model, const BitRockLaw* bit_law, const FrictionLaw* friction,
                       const RandomInput* bit_torque, const RandomInput* static_friction,
                       const TimeIntegrator& integrator, double dt, std::uint64_t seed, bool harmonic_in_stick) {
  StringSetup s;
  s.model = &model;
  s.bit_law = bit_law;
  s.friction = friction;
  s.bit_torque = bit_torque;
  s.static_friction = static_friction;
  s.seed = seed;
  s.dt = dt;
  s.bit_torque_stream = stream_id("random.bit_torque");  // the host's stream of that role (StudyContext::stream)
  s.static_friction_stream = stream_id("random.static_friction");
  if ((bit_law == nullptr) != (friction == nullptr))
    throw std::invalid_argument(bit_law == nullptr ? "[friction] is given without [bit_rock] (rule: both or neither)"
                                                   : "[bit_rock] needs a [friction] law (eqs 3.6-3.8)");
  if (bit_torque != nullptr) {
    if (!bit_torque->is_process())
      throw std::invalid_argument("[random.bit_torque] must be a random process (e.g. white_noise, eq 3.9)");
    if (std::strcmp(bit_torque->unit(), "N m") != 0)
      throw std::invalid_argument(std::string("[random.bit_torque] unit = '") + bit_torque->unit() +
                                  "' (rule: the bit torque xi(t) is in N m; set unit = \"N m\")");
  }
  if (static_friction != nullptr && static_friction->is_process())
    throw std::invalid_argument(
        "[random.static_friction] must be a random variable (e.g. gaussian), one mu1 per sample");
  if (static_friction != nullptr && bit_law == nullptr)
    throw std::invalid_argument("[random.static_friction] needs a [bit_rock] law and a [friction] law");

  const OperatingPoint point = model.operating_point();
  s.top_speed = required(point.top_speed, "top speed");
  s.weight_on_bit = required(point.weight_on_bit, "weight on bit");
  if (point.frame == OperatingPoint::Frame::unspecified)
    throw std::invalid_argument(
        "[model] states no frame in its operating point; torsional_monte_carlo needs the seed's (rock turning) or "
        "the real one (top driven), e.g. torsional_bar");
  s.real_frame = point.frame == OperatingPoint::Frame::fixed_ground;
  s.tolerance = friction != nullptr ? friction->stick_tolerance() : 0.0;
  s.harmonic_in_stick = harmonic_in_stick && bit_law != nullptr;
  if (s.harmonic_in_stick) {
    const Status harmonic = bit_law->harmonic_torque(s.top_speed, s.harmonic);
    if (!harmonic)
      throw std::invalid_argument(
          "'solver.stick_cutting_torque' = \"harmonic\" needs a bit-rock law with a harmonic "
          "cutting torque (eq 3.5): " +
          harmonic.message() + "; use \"law\"");
  }

  s.dofs = model.dof_count();
  const std::ptrdiff_t bit = model.dof("bit_torsional");
  if (bit < 0) throw std::invalid_argument("[model] has no 'bit_torsional' DOF");
  s.bit = static_cast<std::size_t>(bit);
  const auto n = static_cast<Eigen::Index>(s.dofs);
  s.system.mass.setZero(n, n);
  s.system.damping.setZero(n, n);
  s.system.stiffness.setZero(n, n);
  const Status assembled = model.assemble(s.system.mass.data(), s.system.damping.data(), s.system.stiffness.data());
  if (!assembled) throw std::invalid_argument("[model] assemble failed: " + assembled.message());
  s.system.half_bandwidth = model.half_bandwidth();
  s.system.interface_dofs = {s.bit};
  for (const BoundaryDrive& drive : model.drives()) {
    if (drive.kind != BoundaryDrive::Kind::controller_torque)
      throw std::invalid_argument(
          "[model] declares a prescribed speed or applied force drive, which torsional_monte_carlo does not run "
          "(rule: its top is the seed's prescribed top speed or a [controller])");
    if (!s.real_frame)
      throw std::invalid_argument("[model] has a controlled top in the seed's frame (rule: frame = \"real\")");
    s.controlled = true;
    s.top = drive.dof;
    s.system.interface_dofs.push_back(s.top);  // interface 1: the motor torque
  }
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  const Eigen::VectorXd c1 = s.system.damping * ones, k1 = s.system.stiffness * ones;
  s.damping_rigid.assign(c1.data(), c1.data() + n);
  s.stiffness_rigid.assign(k1.data(), k1.data() + n);
  s.spectrum = undamped_spectrum(s.system);

  const Status planned = integrator.plan(s.system, dt, "solver.dt", s.plan);
  if (!planned) throw std::invalid_argument("[integrator] " + planned.message());
  s.integrator_method = integrator.method();
  return s;
}

ControllerSetup controller_setup(const StringSetup& s) {
  if (!s.controlled) {
    ControllerSetup out;
    out.set_speed = s.top_speed;
    out.dt = s.dt;
    return out;
  }
  // The string below the top with the top clamped: the DOFs other than `top` (the nodes 1..n of torsional_bar).
  const auto top = static_cast<Eigen::Index>(s.top), n = static_cast<Eigen::Index>(s.dofs);
  std::vector<Eigen::Index> below;
  for (Eigen::Index i = 0; i < n; ++i)
    if (i != top) below.push_back(i);
  return control::clamped_string_setup(s.system.mass, s.system.stiffness, top, below, static_cast<Eigen::Index>(s.bit),
                                       s.top_speed, s.dt);
}

void attach_controller(StringSetup& s, Controller* controller) {
  if (controller == nullptr) {
    if (s.controlled)
      throw std::invalid_argument(
          "[model] has top_drive = \"controller\" and the config has no [controller] table (e.g. plugin = "
          "\"pi_speed\"); without one the top would run free");
    return;
  }
  if (!s.controlled)
    throw std::invalid_argument(
        "[controller] is given but the model prescribes its top speed (rule: one drive per top; write "
        "top_drive = \"controller\", frame = \"real\" and drive_inertia in [model])");
  const Status configured = controller->configure(controller_setup(s));
  if (!configured) throw std::invalid_argument("[controller] " + configured.message());
  s.controller = controller;
  s.bit_speed_delay_steps = control::measurement_delay_steps(*controller, s.dt);
}

StringSetup make_setup(StudyContext& context, double dt, bool harmonic_in_stick) {
  auto* model = context.get<ElementModel>("model");
  if (model == nullptr) throw std::invalid_argument("[model] is not an element model");
  auto* integrator = dynamic_cast<TimeIntegrator*>(context.component("integrator"));
  if (integrator == nullptr)
    throw std::invalid_argument(
        "[integrator] names a solver that is not a time integrator (rule: central_difference "
        "or newmark)");
  const auto* bit_law = context.get<BitRockLaw>("bit_rock");
  const auto* friction = context.get<FrictionLaw>("friction");
  const RandomInput* bit_torque = nullptr;
  const RandomInput* static_friction = nullptr;
  for (const auto& [name, plugin] : context.components("random")) {
    if (name == "bit_torque")
      bit_torque = dynamic_cast<const RandomInput*>(plugin);
    else if (name == "static_friction")
      static_friction = dynamic_cast<const RandomInput*>(plugin);
    else
      throw std::invalid_argument("[random." + name +
                                  "] is not an input of torsional_monte_carlo (rule: random.bit_torque, the torque "
                                  "xi(t) of eq 3.9, or random.static_friction, mu1 per sample)");
  }
  StringSetup s = make_setup(*model, bit_law, friction, bit_torque, static_friction, *integrator, dt, context.seed(),
                             harmonic_in_stick);
  s.bit_torque_stream = context.stream("random.bit_torque");
  s.static_friction_stream = context.stream("random.static_friction");
  attach_controller(s, context.get<Controller>("controller"));
  return s;
}

}  // namespace drillsim::torsional
