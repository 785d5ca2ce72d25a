// Element model `axial_torsional_bar`: the drillstring of seed chapter 5 as two-DOF bar elements (axial and
// torsional per node, Fig 5.2), from sections top to bottom (seed 5.6.1: 1000 m of pipe in 20 elements over
// 200 m of collar in 10). Top: constant hook load f0 = F_h W_d axially (free, eqs 5.5, 5.6) and constant rotary
// speed torsionally (prescribed, removed: the torsional DOFs are rotations relative to the top). Body loads:
// buoyant weight (eq 5.3) and drilling-fluid axial force (eq 5.4) per node; Rayleigh damping (eq 5.2).
// The bit-rock forces are not part of the model: solvers add WOB and TOB at the 'bit_axial' and 'bit_torsional'
// DOFs from a bit-rock law. See axial_torsional_string.hpp for the frame and DOF order, docs/axial-torsional.md.
// Top drive (beyond the seed, docs/control.md section 9a): top_drive = "speed" is the seed's prescribed rotary
// speed above; top_drive = "controller" keeps the top torsional DOF free (role "top") with the drive inertia on it,
// driven by the solver's [controller] (BoundaryDrive::Kind::controller_torque) with rotary_speed the set speed. The
// axial top keeps its hook load either way.
#include <cmath>
#include <cstdint>
#include <drillsim/parameter_checks.hpp>
#include <drillsim/sdk.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "axial_torsional_string.hpp"

namespace {

using drillsim::ParameterSet;

drillsim::Schema section_fields() {
  using drillsim::real;
  return {
      drillsim::text("name", "label of the section (drill_pipe, drill_collar, ...)").otherwise(std::string("section")),
      real("outer_diameter", "m", "D_o of the section").above(0.0),
      real("inner_diameter", "m", "D_i of the section; below D_o").at_least(0.0),
      real("length", "m", "length of the section").above(0.0),
      drillsim::integer("elements", "number of equal finite elements in the section").at_least(1),
  };
}

ParameterSet section(const std::string& name, double outer, double inner, double length, std::int64_t elements) {
  ParameterSet s;
  s.set("name", name);
  s.set("outer_diameter", outer);
  s.set("inner_diameter", inner);
  s.set("length", length);
  s.set("elements", elements);
  return s;
}

class AxialTorsionalBar final : public drillsim::ElementModel {
 public:
  static drillsim::Schema schema() {
    using drillsim::real;
    return {
        drillsim::tables("sections", section_fields(),
                         "string sections from the top down (seed 5.6.1: pipe 1000 m / 20 el, collar 200 m / 10 el)")
            .otherwise(std::vector<ParameterSet>{section("drill_pipe", 0.127, 0.095, 1000.0, 20),
                                                 section("drill_collar", 0.2286, 0.0762, 200.0, 10)}),
        real("density", "kg/m^3", "rho: steel density (seed 5.6.1)").above(0.0).otherwise(7850.0),
        real("youngs_modulus", "Pa", "E (seed 5.6.1)").above(0.0).otherwise(210e9),
        real("shear_modulus", "Pa", "G (seed 5.6.1)").above(0.0).otherwise(7.6923e10),
        real("mud_density", "kg/m^3", "rho_1: drilling-fluid density (seed 5.6.1)").at_least(0.0).otherwise(1310.0),
        real("gravity", "m/s^2", "g (not stated in the seed)").above(0.0).otherwise(9.81),
        real("fluid_friction_coefficient", "1", "C_f: viscous coefficient of the annular flow (eq 5.4, seed 5.6.1)")
            .at_least(0.0)
            .otherwise(0.0125),
        real("annulus_velocity", "m/s", "U_o: upward drilling-fluid velocity outside the string (eq 5.4, seed 5.6.1)")
            .at_least(0.0)
            .otherwise(1.5),
        real("rayleigh_alpha", "1/s", "alpha of C = alpha M + beta K (eq 5.2, seed 5.6.1)")
            .at_least(0.0)
            .otherwise(0.1),
        real("rayleigh_beta", "s", "beta of C = alpha M + beta K (eq 5.2, seed 5.6.1)").at_least(0.0).otherwise(0.1),
        real("rotary_speed", "rad/s",
             "Omega: constant rotary speed imposed at the top (not stated in the seed for Figs 5.5-5.13; 2 for 5.14)")
            .at_least(0.0)
            .otherwise(10.0),
        drillsim::choice("mass_matrix", {"consistent", "lumped"}, "element mass matrix of Fig 5.2")
            .otherwise(std::string("consistent")),
        drillsim::choice("top_drive", {"speed", "controller"},
                         "speed: the top turns at rotary_speed (the seed); controller: the top torsional DOF is free "
                         "with the drive inertia, driven by the solver's [controller] (axial top unchanged)")
            .otherwise(std::string("speed")),
        real("drive_inertia", "kg m^2", "J_t, the top drive's inertia on the top node (top_drive = controller)")
            .above(0.0)
            .optional_without_default(),
        real("hook_load_factor", "1", "F_h: hook load f0 = F_h W_d (eq 5.5); give this or weight_on_bit")
            .at_least(0.0)
            .optional_without_default(),
        real("weight_on_bit", "N", "static WOB the hook load must leave, f0 = W_d + sum f_d - WOB; or hook_load_factor")
            .above(0.0)
            .optional_without_default(),
        drillsim::choice("hook_load_factor_basis", {"weight_on_bit", "hook_load"},
                         "weight_on_bit: WOB = (1 - F_h) W_d as the seed quotes it (160/14/192 kN), the fluid drag "
                         "lightens the hook; hook_load: f0 = F_h W_d literally (eq 5.5), the drag lightens the bit")
            .otherwise(std::string("weight_on_bit")),
    };
  }

  explicit AxialTorsionalBar(const ParameterSet& p) : string_(build(p)) {}

  std::size_t dof_count() const noexcept override { return string_.dof_count(); }
  std::size_t half_bandwidth() const noexcept override { return 2; }

  drillsim::Status assemble(double* mass, double* damping, double* stiffness) const noexcept override {
    const auto n = static_cast<Eigen::Index>(string_.dof_count());
    Eigen::Map<Eigen::MatrixXd>(mass, n, n) = string_.mass();
    Eigen::Map<Eigen::MatrixXd>(damping, n, n) = string_.damping();
    Eigen::Map<Eigen::MatrixXd>(stiffness, n, n) = string_.stiffness();
    return drillsim::Status::ok();
  }

  drillsim::Status static_load(double* force) const noexcept override {
    Eigen::Map<Eigen::VectorXd>(force, static_cast<Eigen::Index>(string_.dof_count())) = string_.constant_load();
    return drillsim::Status::ok();
  }

  std::ptrdiff_t dof(const std::string& role) const noexcept override {
    if (role == "bit_axial" || role == "excitation" || role == "response") return string_.bit_axial_dof();
    if (role == "bit_torsional") return string_.bit_torsional_dof();
    if (role == "top_axial") return 0;
    if (role == "top" && string_.controlled()) return string_.torsional_dof(0);
    return -1;
  }

  std::vector<drillsim::DofInfo> dofs() const override {
    // [a_0, a_1, t_1, ..., a_N, t_N]: axial displacements (m, downwards) and rotations relative to the driven
    // top (rad), node 0 at the hook (axial_torsional_string.hpp); a controlled top adds t_0 as DOF 1, rotations
    // then relative to the rigid rotation at the set speed.
    std::vector<drillsim::DofInfo> out(string_.dof_count());
    for (std::size_t node = 0; node < string_.node_count(); ++node) {
      const std::string name = "node_" + std::to_string(node);
      out[static_cast<std::size_t>(string_.axial_dof(node))] = {name + "_axial", "m", {}};
      if (string_.torsional_dof(node) >= 0)
        out[static_cast<std::size_t>(string_.torsional_dof(node))] = {name + "_rotation", "rad", {}};
    }
    out[0].roles = {"top_axial"};
    if (string_.controlled()) out[static_cast<std::size_t>(string_.torsional_dof(0))].roles = {"top"};
    out[static_cast<std::size_t>(string_.bit_axial_dof())].roles = {"bit_axial", "excitation", "response"};
    out[static_cast<std::size_t>(string_.bit_torsional_dof())].roles = {"bit_torsional"};
    return out;
  }

  std::vector<drillsim::BoundaryDrive> drives() const override {
    if (!string_.controlled()) return {};  // the seed's prescribed top is the frame itself (no DOF)
    return {{drillsim::BoundaryDrive::Kind::controller_torque, static_cast<std::size_t>(string_.torsional_dof(0)),
             string_.rotary_speed()}};
  }

  // One bit-rock law at the bit: the weight on bit at its axial DOF, the torque at its torsional DOF.
  std::vector<drillsim::ContactPoint> contacts() const override {
    drillsim::ContactPoint bit;
    bit.law = drillsim::ContactPoint::Law::bit_rock;
    bit.dof = static_cast<std::size_t>(string_.bit_torsional_dof());
    bit.slot = "bit_rock";
    bit.normal_force = string_.static_weight_on_bit();
    bit.ground_speed = 0.0;  // rotations relative to the driven top; the law receives the bit speed (eq 5.12)
    return {bit};
  }

  drillsim::OperatingPoint operating_point() const noexcept override {
    drillsim::OperatingPoint point;
    point.top_speed = string_.rotary_speed();              // Omega, rad/s
    point.weight_on_bit = string_.static_weight_on_bit();  // N, eq 5.45's static state
    // Frame unspecified: rotations are relative to the driven top with the sign of the drilling direction,
    // neither of the torsional bar's two frames.
    return point;
  }

  std::vector<drillsim::NamedValue> derived_quantities() const override {
    std::vector<drillsim::NamedValue> out{{"nodes_1", static_cast<double>(string_.node_count())},
                                          {"dof_count_1", static_cast<double>(string_.dof_count())},
                                          {"buoyant_weight_N", string_.buoyant_weight()},
                                          {"hook_load_N", string_.hook_load()},
                                          {"hook_load_factor_1", string_.hook_load_factor()},
                                          {"fluid_axial_force_N", string_.fluid_axial_force()},
                                          {"static_weight_on_bit_N", string_.static_weight_on_bit()},
                                          {"rotary_speed_rad_per_s", string_.rotary_speed()},
                                          {"rotation_drag_torque_Nm", string_.rotation_drag_torque()},
                                          {"string_mass_kg", string_.total_mass()},
                                          {"polar_inertia_kg_m2", string_.total_polar_inertia()}};
    if (string_.controlled()) out.push_back({"drive_inertia_kg_m2", string_.drive_inertia()});  // old outputs kept
    return out;
  }

 private:
  static drillsim::at::AxialTorsionalString build(const ParameterSet& p) {
    drillsim::law_checks::enforce_ranges(schema(), p);
    std::vector<drillsim::at::StringSection> sections;
    const auto& tables = p.tables("sections");
    for (std::size_t i = 0; i < tables.size(); ++i) {
      const ParameterSet& t = tables[i];
      drillsim::at::StringSection s;
      s.name = t.text("name");
      s.outer_diameter = t.real("outer_diameter");
      s.inner_diameter = t.real("inner_diameter");
      s.length = t.real("length");
      const std::int64_t elements = t.integer("elements");
      if (!(s.outer_diameter > 0.0) || !(s.length > 0.0) || !(s.inner_diameter >= 0.0) || elements < 1)
        throw std::invalid_argument("parameter 'sections[" + std::to_string(i) +
                                    "]': outer_diameter and length must be > 0, inner_diameter >= 0, elements >= 1");
      s.elements = static_cast<std::size_t>(elements);
      sections.push_back(s);
    }
    drillsim::at::StringMaterial material;
    material.density = p.real("density");
    material.youngs_modulus = p.real("youngs_modulus");
    material.shear_modulus = p.real("shear_modulus");
    material.mud_density = p.real("mud_density");
    material.gravity = p.real("gravity");
    material.fluid_friction = p.real("fluid_friction_coefficient");
    material.annulus_velocity = p.real("annulus_velocity");
    drillsim::at::StringLoading loading;
    loading.rayleigh_alpha = p.real("rayleigh_alpha");
    loading.rayleigh_beta = p.real("rayleigh_beta");
    loading.rotary_speed = p.real("rotary_speed");
    loading.lumped_mass = p.text("mass_matrix") == "lumped";
    const bool factor = p.has("hook_load_factor"), weight = p.has("weight_on_bit");
    if (factor == weight)
      throw std::invalid_argument(std::string("parameters 'hook_load_factor' and 'weight_on_bit': ") +
                                  (factor ? "both are given" : "neither is given") +
                                  " (rule: give exactly one, the hook load factor F_h of eq 5.5 or the static WOB)");
    if (factor) loading.hook_load_factor = p.real("hook_load_factor");
    if (weight) loading.weight_on_bit = p.real("weight_on_bit");
    loading.factor_sets_weight_on_bit = p.text("hook_load_factor_basis") == "weight_on_bit";
    loading.controlled_top = p.text("top_drive") == "controller";
    if (loading.controlled_top && !p.has("drive_inertia"))
      throw std::invalid_argument(
          "parameter 'drive_inertia' is missing (rule: top_drive = \"controller\" needs the top drive's inertia "
          "J_t > 0, kg m^2)");
    if (!loading.controlled_top && p.has("drive_inertia"))
      throw std::invalid_argument(
          "parameter 'drive_inertia' is written but top_drive = \"speed\" prescribes the top (rule: write "
          "top_drive = \"controller\" to use it)");
    if (loading.controlled_top) loading.drive_inertia = p.real("drive_inertia");
    return drillsim::at::AxialTorsionalString(std::move(sections), material, loading);
  }

  drillsim::at::AxialTorsionalString string_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(
    AxialTorsionalBar, "axial_torsional_bar", "1.0.0",
    "axial-torsional FEM drillstring: hook load on top, driven rotation, buoyancy, fluid drag (ch 5)")
