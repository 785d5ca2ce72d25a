// Element model `two_inertia_pendulum`: the standard lumped model of torsional stick-slip, a top drive (or rotary
// table) inertia J_t and a BHA inertia J_b joined by the drill pipe as a torsional spring k and damper c
// (Jansen & van den Steen 1995, J. Sound Vib. 179; Navarro-Lopez & Cortes 2007, J. Sound Vib. 307, their
// lumped two-inertia model with the top drive's electric part left out), absolute rotations theta_t, theta_b, rock
// fixed:
//   J_t theta_t'' + c_t theta_t' + c (theta_t' - theta_b') + k (theta_t - theta_b) = T_m
//   J_b theta_b'' + c_b theta_b' + c (theta_b' - theta_t') + k (theta_b - theta_t) = -T_f(theta_b') - a
// with T_f = W r_b mu(|theta_b'|) sgn(theta_b') the bit's friction torque (a friction contact at the bit DOF,
// slot [friction], normal load the weight on bit W, lever arm the bit radius r_b) and a the constant cutting torque
// (seed eq 4.7 without its harmonic: it acts in stick and slip alike; 0 by default). The top is either driven at
// the prescribed speed Omega (top_drive = "speed": its equation is replaced by theta_t' = Omega, the motor
// supplying whatever torque that takes), by the constant motor torque T_m (top_drive = "torque"), or by a top-drive
// controller (top_drive = "controller": the model declares no drive, the solver's [controller] sets T_m each step
// from the measured top speed and surface torque, aiming at the set speed top_speed; docs/control.md).
// M = diag(J_t, J_b), C = c [1 -1; -1 1] + diag(c_t, c_b), K = k [1 -1; -1 1].
#include <cmath>
#include <drillsim/sdk.hpp>

namespace {

class TwoInertiaPendulum final : public drillsim::ElementModel {
 public:
  static drillsim::Schema schema() {
    using drillsim::real;
    return {
        real("top_inertia", "kg m^2", "J_t, top drive or rotary table").above(0.0),
        real("bha_inertia", "kg m^2", "J_b, bottom-hole assembly").above(0.0),
        real("stiffness", "N m/rad", "k, torsional stiffness of the drill pipe").above(0.0),
        real("damping", "N m s/rad", "c, damping of the drill pipe").at_least(0.0),
        real("top_damping", "N m s/rad", "c_t, viscous damping of the top to the ground").at_least(0.0).otherwise(0.0),
        real("bha_damping", "N m s/rad", "c_b, viscous damping of the BHA (mud)").at_least(0.0).otherwise(0.0),
        drillsim::choice("top_drive", {"speed", "torque", "controller"},
                         "speed: the top turns at top_speed; torque: the motor applies motor_torque; controller: the "
                         "solver's [controller] drives the top towards top_speed")
            .otherwise(std::string("speed")),
        real("top_speed", "rad/s", "Omega, the prescribed top speed (speed) or the set speed (controller)")
            .above(0.0)
            .otherwise(10.0),
        real("motor_torque", "N m", "T_m, the motor torque (top_drive = torque)").otherwise(0.0),
        real("weight_on_bit", "N", "W, the normal load of the bit's friction contact").above(0.0),
        real("bit_radius", "m", "r_b, the lever arm of the bit friction").above(0.0),
        real("cutting_torque", "N m", "a, a constant cutting torque resisting the bit's rotation (seed eq 4.7)")
            .at_least(0.0)
            .otherwise(0.0),
    };
  }

  explicit TwoInertiaPendulum(const drillsim::ParameterSet& p)
      : top_inertia_(p.real("top_inertia")),
        bha_inertia_(p.real("bha_inertia")),
        stiffness_(p.real("stiffness")),
        damping_(p.real("damping")),
        top_damping_(p.real("top_damping")),
        bha_damping_(p.real("bha_damping")),
        speed_driven_(p.text("top_drive") == "speed"),
        controlled_(p.text("top_drive") == "controller"),
        top_speed_(p.real("top_speed")),
        motor_torque_(p.real("motor_torque")),
        weight_on_bit_(p.real("weight_on_bit")),
        bit_radius_(p.real("bit_radius")),
        cutting_torque_(p.real("cutting_torque")) {}

  std::size_t dof_count() const noexcept override { return 2; }
  std::size_t half_bandwidth() const noexcept override { return 1; }

  drillsim::Status assemble(double* mass, double* damping, double* stiffness) const noexcept override {
    // Column-major 2 x 2: [0] = (0,0), [1] = (1,0), [2] = (0,1), [3] = (1,1).
    mass[0] = top_inertia_, mass[1] = 0.0, mass[2] = 0.0, mass[3] = bha_inertia_;
    damping[0] = damping_ + top_damping_, damping[1] = -damping_, damping[2] = -damping_;
    damping[3] = damping_ + bha_damping_;
    stiffness[0] = stiffness_, stiffness[1] = -stiffness_, stiffness[2] = -stiffness_, stiffness[3] = stiffness_;
    return drillsim::Status::ok();
  }

  std::ptrdiff_t dof(const std::string& role) const noexcept override {
    if (role == "top") return 0;
    if (role == "bit_torsional" || role == "excitation" || role == "response") return 1;
    return -1;
  }
  std::vector<drillsim::DofInfo> dofs() const override {
    return {{"top_rotation", "rad", {"top"}}, {"bit_rotation", "rad", {"bit_torsional", "excitation", "response"}}};
  }

  std::vector<drillsim::BoundaryDrive> drives() const override {
    using Kind = drillsim::BoundaryDrive::Kind;
    std::vector<drillsim::BoundaryDrive> out;
    if (speed_driven_)
      out.push_back({Kind::prescribed_speed, 0, top_speed_});
    else if (controlled_)  // the solver's [controller] sets the motor torque step by step
      out.push_back({Kind::controller_torque, 0, top_speed_});
    else
      out.push_back({Kind::applied_force, 0, motor_torque_});
    if (cutting_torque_ != 0.0) out.push_back({Kind::applied_force, 1, -cutting_torque_});
    return out;
  }

  std::vector<drillsim::ContactPoint> contacts() const override {
    drillsim::ContactPoint bit;
    bit.law = drillsim::ContactPoint::Law::friction;
    bit.dof = 1;
    bit.slot = "friction";
    bit.normal_force = weight_on_bit_;
    bit.lever_arm = bit_radius_;
    return {bit};
  }

  drillsim::OperatingPoint operating_point() const noexcept override {
    drillsim::OperatingPoint point;
    if (speed_driven_ || controlled_)
      point.top_speed = top_speed_;
    else
      point.applied_torque = motor_torque_;
    point.weight_on_bit = weight_on_bit_;
    point.time_scale = std::sqrt(bha_inertia_ / stiffness_);  // 1 / omega of the BHA on the pipe spring
    point.frame = drillsim::OperatingPoint::Frame::fixed_ground;
    return point;
  }

  std::vector<drillsim::NamedValue> derived_quantities() const override {
    return {{"bha_natural_frequency_rad_s", std::sqrt(stiffness_ / bha_inertia_)},
            {"bit_friction_torque_scale_N_m", weight_on_bit_ * bit_radius_}};
  }

 private:
  double top_inertia_, bha_inertia_, stiffness_, damping_, top_damping_, bha_damping_;
  bool speed_driven_, controlled_;
  double top_speed_, motor_torque_, weight_on_bit_, bit_radius_, cutting_torque_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(TwoInertiaPendulum, "two_inertia_pendulum", "1.0.0",
                       "two-inertia torsional pendulum (top drive + BHA): the lumped stick-slip model")
