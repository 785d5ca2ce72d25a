// Element model `rigid_rotor`: one rotating inertia without a spring, driven by an applied torque and braked by a
// friction contact and viscous damping, with the speed w as its state (a first-order model):
//   J w' = T0 - c w - F_N r mu(|w|) sgn(w) + xi(t)
// the first-order friction equation (Caughey & Dienes 1961, J. Appl. Phys. 32, a first-order system with a
// signum nonlinearity under white noise; the friction law is the bit's, seed eqs 3.6-3.8, e.g. the exponential
// velocity weakening of eq 3.8). In stick (|w| <= the law's tolerance) the contact holds any torque up to
// F_N r mu_s. Under white noise of two-sided density S0 its stationary density is
//   p(w) ~ exp((J / (pi S0)) (T0 w - c w^2 / 2 - F_N r int_0^w mu(|u|) sgn(u) du))     (docs/benchmarks.md).
// The linear part is M = J, C = c, K = 0; T0 is an applied drive, the friction a contact on the one DOF.
#include <drillsim/sdk.hpp>

namespace {

class RigidRotor final : public drillsim::ElementModel {
 public:
  static drillsim::Schema schema() {
    using drillsim::real;
    return {
        real("inertia", "kg m^2", "J (1 with unit torque and radius: the friction equation v' = T0 - c v - ...)")
            .above(0.0)
            .otherwise(1.0),
        real("damping", "N m s/rad", "c, viscous damping to the ground").at_least(0.0),
        real("applied_torque", "N m", "T0, the constant driving torque").otherwise(0.0),
        real("normal_force", "N", "F_N, the normal load of the friction contact").at_least(0.0),
        real("contact_radius", "m", "r, the lever arm of the friction force (1: the force is a torque)")
            .above(0.0)
            .otherwise(1.0),
    };
  }

  explicit RigidRotor(const drillsim::ParameterSet& p)
      : inertia_(p.real("inertia")),
        damping_(p.real("damping")),
        torque_(p.real("applied_torque")),
        normal_force_(p.real("normal_force")),
        radius_(p.real("contact_radius")) {}

  std::size_t dof_count() const noexcept override { return 1; }
  std::size_t half_bandwidth() const noexcept override { return 0; }
  drillsim::ModelOrder order() const noexcept override { return drillsim::ModelOrder::first; }

  drillsim::Status assemble(double* mass, double* damping, double* stiffness) const noexcept override {
    mass[0] = inertia_;
    damping[0] = damping_;
    stiffness[0] = 0.0;  // no spring: the state is the speed alone
    return drillsim::Status::ok();
  }

  std::ptrdiff_t dof(const std::string& role) const noexcept override {
    return role == "excitation" || role == "response" ? 0 : -1;
  }
  std::vector<drillsim::DofInfo> dofs() const override { return {{"speed", "rad/s", {"excitation", "response"}}}; }

  std::vector<drillsim::BoundaryDrive> drives() const override {
    return {{drillsim::BoundaryDrive::Kind::applied_force, 0, torque_}};
  }

  std::vector<drillsim::ContactPoint> contacts() const override {
    drillsim::ContactPoint contact;
    contact.law = drillsim::ContactPoint::Law::friction;
    contact.slot = "friction";
    contact.normal_force = normal_force_;
    contact.lever_arm = radius_;
    return {contact};
  }

  drillsim::OperatingPoint operating_point() const noexcept override {
    drillsim::OperatingPoint point;
    point.normal_force = normal_force_;
    point.applied_torque = torque_;
    if (damping_ > 0.0) point.time_scale = inertia_ / damping_;  // s, the viscous decay time
    point.frame = drillsim::OperatingPoint::Frame::fixed_ground;
    return point;
  }

  std::vector<drillsim::NamedValue> derived_quantities() const override {
    return {{"friction_torque_scale_N_m", normal_force_ * radius_}};
  }

 private:
  double inertia_, damping_, torque_, normal_force_, radius_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(RigidRotor, "rigid_rotor", "1.0.0",
                       "rigid rotor J w' = T0 - c w - F_N r mu(w) sgn(w): the first-order friction equation")
