// Element model `sdof_torsional`: the drillstring as one torsional DOF (seed section 4.4, Fig 4.1b),
//   J phi'' + C phi' + K phi = T_o      (eq 4.1; top fixed, ground rotating at the rotary speed)
// with J, K from the pipe and collar geometry (eqs 4.2-4.6) or given directly, Rayleigh damping
// C = alpha J + beta K (eq 4.4) and the weight on bit given or from the hook load (eq 4.9).
//
// The dimensionless form (eqs 4.12-4.16): x = phi / 2 pi, omega_n = sqrt(K / J), t~ = omega_n t,
// c = C / (J omega_n), and the ground speed in x units omega~ = (rev/s) / omega_n = (RPM / 60) / omega_n
// (shared seed notes: x counts revolutions). The torque groups f1, f2, f0 and omega_1 (eqs 4.17-4.19) need the
// bit-rock and friction laws, so the stick-slip solvers report them.
//
// Reference values (seed section 4.6, shared notes): the text's J = 137.689 kg m^2, K = 1349.2 N m/rad with
// alpha = beta = 0.1 give C = 148.69 N m s/rad and c = 0.345; Table 4.1's geometry gives J = 137.86,
// K = 1342.71 (Table 4.2, group 4).
#include <cmath>
#include <drillsim/parameter_checks.hpp>
#include <drillsim/sdk.hpp>
#include <stdexcept>
#include <string>

#include "drillstring_geometry.hpp"

namespace {

using drillsim::law_checks::number;
namespace sdof = drillsim::sdof;

constexpr double two_pi = 6.283185307179586476925286766559;

class SdofTorsional final : public drillsim::ElementModel {
 public:
  static drillsim::Schema schema() {
    using drillsim::real;
    return {
        real("pipe_length", "m", "l0: drill pipe length (Table 4.1)").above(0.0).otherwise(850.0),
        real("pipe_outer_diameter", "m", "D_po (Table 4.1)").above(0.0).otherwise(0.127),
        real("pipe_inner_diameter", "m", "D_pi (Table 4.1); below D_po").at_least(0.0).otherwise(0.1016),
        real("collar_length", "m", "l1: drill collar length (Table 4.1); 0 for none").at_least(0.0).otherwise(66.0),
        real("collar_outer_diameter", "m", "D_co (Table 4.1)").above(0.0).otherwise(0.1651),
        real("collar_inner_diameter", "m", "D_ci (Table 4.1); below D_co").at_least(0.0).otherwise(0.0572),
        real("density", "kg/m^3", "rho: drillstring material density (Table 4.1)").above(0.0).otherwise(7850.0),
        real("shear_modulus", "Pa", "G (Table 4.1)").above(0.0).otherwise(7.6923e10),
        real("inertia", "kg m^2", "J given directly instead of eq 4.2 (the text uses 137.689); with stiffness")
            .above(0.0)
            .optional_without_default(),
        real("stiffness", "N m/rad", "K given directly instead of eq 4.3 (the text uses 1349.2); with inertia")
            .above(0.0)
            .optional_without_default(),
        real("rayleigh_alpha", "1/s", "alpha of C = alpha J + beta K (eq 4.4)").at_least(0.0).otherwise(0.1),
        real("rayleigh_beta", "s", "beta of eq 4.4; 0.1 reproduces C0 = 148.69 and c = 0.345 (shared notes)")
            .at_least(0.0)
            .otherwise(0.1),
        real("damping_coefficient", "N m s/rad", "C given directly instead of eq 4.4")
            .at_least(0.0)
            .optional_without_default(),
        real("damping_factor", "1", "multiplies C (the damping study 0.2c-1.9c, Fig 4.14)")
            .at_least(0.0)
            .otherwise(1.0),
        real("weight_on_bit", "N", "W given directly (the text uses 2e5) instead of eq 4.9")
            .above(0.0)
            .optional_without_default(),
        real("hook_load", "N", "F_h of eq 4.9 (Table 4.1)").at_least(0.0).otherwise(129.0e3),
        real("buoyancy_factor", "1", "BF of eq 4.9 (Table 4.1)").within(0.0, 1.0).otherwise(0.83),
        real("gravity", "m/s^2", "g for the section weights of eq 4.9").above(0.0).otherwise(9.80665),
        // The upper bound is physical (rigs turn the string at up to ~300 rev/min); above it the slip phase is
        // so long against the step that check's deterministic cycle search would run for minutes.
        real("top_speed_rpm", "rev/min", "rotary speed at surface (omega~ = (RPM / 60) / omega_n, shared notes)")
            .above(0.0)
            .at_most(1000.0)
            .otherwise(75.0),
    };
  }

  explicit SdofTorsional(const drillsim::ParameterSet& p) {
    drillsim::law_checks::enforce_ranges(schema(), p);
    pipe_ = {p.real("pipe_length"), p.real("pipe_outer_diameter"), p.real("pipe_inner_diameter")};
    collar_ = {p.real("collar_length"), p.real("collar_outer_diameter"), p.real("collar_inner_diameter")};
    material_ = {p.real("density"), p.real("shear_modulus")};
    check_tube("pipe", pipe_);
    check_tube("collar", collar_);
    if (p.has("inertia") != p.has("stiffness"))
      throw std::invalid_argument(std::string("parameter '") + (p.has("inertia") ? "inertia" : "stiffness") +
                                  "' is given without '" + (p.has("inertia") ? "stiffness" : "inertia") +
                                  "' (rule: give both or neither; J and K from geometry otherwise)");
    geometry_inertia_ = sdof::equivalent_inertia(pipe_, collar_, material_);
    geometry_stiffness_ = sdof::equivalent_stiffness(pipe_, collar_, material_);
    inertia_ = p.has("inertia") ? p.real("inertia") : geometry_inertia_;
    stiffness_ = p.has("stiffness") ? p.real("stiffness") : geometry_stiffness_;
    const double rayleigh = p.real("rayleigh_alpha") * inertia_ + p.real("rayleigh_beta") * stiffness_;
    damping_ = p.real("damping_factor") * (p.has("damping_coefficient") ? p.real("damping_coefficient") : rayleigh);

    const double gravity = p.real("gravity");
    pipe_weight_ = sdof::section_weight(pipe_, material_, gravity);
    collar_weight_ = sdof::section_weight(collar_, material_, gravity);
    hook_load_weight_ =
        sdof::weight_on_bit(p.real("hook_load"), p.real("buoyancy_factor"), pipe_weight_, collar_weight_);
    weight_on_bit_ = p.has("weight_on_bit") ? p.real("weight_on_bit") : hook_load_weight_;
    if (!(weight_on_bit_ > 0.0))
      throw std::invalid_argument(
          "eq 4.9 gives a zero weight on bit from 'hook_load' = " + number(p.real("hook_load")) +
          " N (rule: the weight on bit must be positive; give 'weight_on_bit' or a smaller "
          "hook load)");
    rpm_ = p.real("top_speed_rpm");
  }

  std::size_t dof_count() const noexcept override { return 1; }
  std::size_t half_bandwidth() const noexcept override { return 0; }

  drillsim::Status assemble(double* mass, double* damping, double* stiffness) const noexcept override {
    mass[0] = inertia_;
    damping[0] = damping_;
    stiffness[0] = stiffness_;
    return drillsim::Status::ok();
  }

  std::ptrdiff_t dof(const std::string& role) const noexcept override {
    return role == "bit_torsional" || role == "excitation" || role == "response" ? 0 : -1;
  }

  std::vector<drillsim::DofInfo> dofs() const override {
    // phi: the bit's rotation relative to the fixed top, the ground turning at the rotary speed (eq 4.1).
    return {{"bit_rotation", "rad", {"bit_torsional", "excitation", "response"}}};
  }

  // The bit-rock law acts on the one DOF at the weight on bit; the rock turns at the rotary speed (seed frame).
  std::vector<drillsim::ContactPoint> contacts() const override {
    drillsim::ContactPoint bit;
    bit.law = drillsim::ContactPoint::Law::bit_rock;
    bit.slot = "bit_rock";
    bit.normal_force = weight_on_bit_;
    bit.ground_speed = two_pi * rpm_ / 60.0;
    return {bit};
  }

  drillsim::OperatingPoint operating_point() const noexcept override {
    drillsim::OperatingPoint point;
    point.top_speed = two_pi * rpm_ / 60.0;                     // rad/s
    point.weight_on_bit = weight_on_bit_;                       // N
    point.time_scale = 1.0 / std::sqrt(stiffness_ / inertia_);  // 1 / omega_n (eq 4.13)
    point.frame = drillsim::OperatingPoint::Frame::rotating_ground;
    return point;
  }

  std::vector<drillsim::NamedValue> derived_quantities() const override {
    const double omega_n = std::sqrt(stiffness_ / inertia_);  // eq 4.13
    const double top_speed = two_pi * rpm_ / 60.0;            // rad/s
    return {
        {"J_kg_m2", inertia_},
        {"K_N_m_per_rad", stiffness_},
        {"omega_n_rad_s", omega_n},
        {"C_N_m_s_per_rad", damping_},
        {"c", damping_ / (inertia_ * omega_n)},           // eq 4.15
        {"omega_tilde", top_speed / (two_pi * omega_n)},  // eq 4.16 in x = phi / 2 pi units
        {"top_speed_rad_s", top_speed},
        {"weight_on_bit_N", weight_on_bit_},
        {"weight_on_bit_from_hook_load_N", hook_load_weight_},  // eq 4.9, for reference
        {"pipe_weight_N", pipe_weight_},
        {"collar_weight_N", collar_weight_},
        {"J_from_geometry_kg_m2", geometry_inertia_},          // eq 4.2
        {"K_from_geometry_N_m_per_rad", geometry_stiffness_},  // eq 4.3
    };
  }

 private:
  static void check_tube(const std::string& name, const sdof::Section& s) {
    if (!(s.inner_diameter < s.outer_diameter))
      throw std::invalid_argument("parameter '" + name + "_inner_diameter' = " + number(s.inner_diameter) +
                                  " m is not below '" + name + "_outer_diameter' = " + number(s.outer_diameter) +
                                  " m (rule: inner < outer)");
  }

  sdof::Section pipe_, collar_;
  sdof::Material material_;
  double geometry_inertia_ = 0.0, geometry_stiffness_ = 0.0;
  double inertia_ = 0.0, stiffness_ = 0.0, damping_ = 0.0;
  double pipe_weight_ = 0.0, collar_weight_ = 0.0, hook_load_weight_ = 0.0, weight_on_bit_ = 0.0;
  double rpm_ = 0.0;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(SdofTorsional, "sdof_torsional", "1.0.0",
                       "single torsional DOF of a pipe + collar string: J, K (eqs 4.2-4.6), Rayleigh C, WOB (eq 4.9)")
