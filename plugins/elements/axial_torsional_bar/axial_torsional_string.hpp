// The axial-torsional finite-element drillstring of seed chapter 5 (section 5.4, Fig 5.2, Appendix A), as pure
// code so that tests and benchmarks can build it without loading the plugin.
//
// Nodes run from the top (node 0, at the hook) to the bit (last node). Each node has an axial DOF (displacement,
// positive downwards, m) and a torsional DOF (rotation, positive in the drilling direction, rad). The top is
// driven at the constant rotary speed Omega (prescribed), so the torsional unknowns are the rotations relative to
// the top, theta_i = phi_i - Omega t, and the top torsional DOF is removed: the free DOFs are
//   [a_0, a_1, t_1, a_2, t_2, ..., a_N, t_N]      (2 N + 1 DOFs for N elements; the seed's 62 minus the driven one)
// so the bit's axial DOF is the second-to-last entry and its torsional DOF the last, as in Appendix A.
//
// In that frame the equations are those of the seed with two constant terms made explicit:
//  - the rigid rotation Omega t costs no strain energy (K 1_t = 0), so it drops out of K q;
//  - the damping of the rigid rotation, C (Omega 1_t) = alpha Omega M 1_t (Rayleigh damping eq 5.2; K 1_t = 0),
//    is a constant drag torque along the string and is part of the constant load.
// The bit's depth of cut is the bit's axial displacement (eqs 5.9-5.13 and 5.30-5.31: the rock face sits at the
// bit's unstrained position), so the static state (eq 5.45) fixes where the string hangs.
//
// A controlled top (beyond the seed, docs/control.md section 9a): the top torsional DOF stays, a free DOF loaded by
// the solver's motor torque and carrying the drive inertia J_t on the top node, so the DOFs are
//   [a_0, t_0, a_1, t_1, ..., a_N, t_N]           (2 N + 2 DOFs; t_0 the top, the bit still last)
// still relative to the rigid rotation Omega t at the set speed (J_t d^2(Omega t)/dt^2 = 0, so the frame adds no
// load). The Rayleigh damping (eq 5.2) stays the string's, C = alpha M_string + beta K, and the drag of the rigid
// rotation alpha Omega M_string 1_t now has a top-node entry too, which the drive must supply.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace drillsim::at {

struct StringSection {
  std::string name;
  double outer_diameter = 0.0;  // m
  double inner_diameter = 0.0;  // m
  double length = 0.0;          // m
  std::size_t elements = 1;
};

struct StringMaterial {
  double density = 7850.0;           // rho, kg/m^3
  double youngs_modulus = 210e9;     // E, Pa
  double shear_modulus = 7.6923e10;  // G, Pa
  double mud_density = 1310.0;       // rho_1, kg/m^3
  double gravity = 9.81;             // g, m/s^2
  double fluid_friction = 0.0125;    // C_f of eq 5.4
  double annulus_velocity = 1.5;     // U_o of eq 5.4, m/s (upwards)
};

struct StringLoading {
  double rayleigh_alpha = 0.1;  // 1/s, eq 5.2
  double rayleigh_beta = 0.1;   // s, eq 5.2
  double rotary_speed = 10.0;   // Omega, rad/s, imposed at the top
  bool lumped_mass = false;     // false: consistent element mass (Fig 5.2)
  // The hook load: either the factor F_h of eq 5.5 or the static weight on bit it must leave (exactly one is set).
  double hook_load_factor = -1.0;
  double weight_on_bit = -1.0;
  // How F_h is read when the drilling fluid drags the string (eq 5.4): true, as the seed evaluates eqs 5.5-5.6,
  // the bit carries (1 - F_h) W_d and the hook load is F_h W_d + sum f_d; false, eq 5.5 literally, the hook carries
  // F_h W_d and the bit W_d (1 - F_h) + sum f_d. Without fluid drag the two coincide.
  bool factor_sets_weight_on_bit = true;
  // The top drive: false, the top turns at rotary_speed (the seed); true, the top torsional DOF is free with the
  // drive inertia (kg m^2) on it and rotary_speed is the set speed.
  bool controlled_top = false;
  double drive_inertia = 0.0;
};

struct FiniteElement {
  double length = 0.0, area = 0.0, inner_area = 0.0, polar_moment = 0.0, outer_diameter = 0.0;
};

class AxialTorsionalString {
 public:
  /// Throws std::invalid_argument naming the parameter for geometry that cannot be built or a hook load that
  /// leaves no weight on the bit.
  AxialTorsionalString(std::vector<StringSection> sections, const StringMaterial& material,
                       const StringLoading& loading);

  [[nodiscard]] std::size_t element_count() const noexcept { return elements_.size(); }
  [[nodiscard]] std::size_t node_count() const noexcept { return elements_.size() + 1; }
  [[nodiscard]] std::size_t dof_count() const noexcept { return 2 * elements_.size() + (controlled() ? 2 : 1); }
  [[nodiscard]] bool controlled() const noexcept { return loading_.controlled_top; }
  /// Index of node i's axial / torsional DOF (torsional of node 0 is the driven one: -1, unless the top is
  /// controlled: then it is DOF 1 and the nodes below keep both DOFs, 2 i and 2 i + 1).
  [[nodiscard]] std::ptrdiff_t axial_dof(std::size_t node) const noexcept {
    if (controlled()) return static_cast<std::ptrdiff_t>(2 * node);
    return node == 0 ? 0 : static_cast<std::ptrdiff_t>(2 * node - 1);
  }
  [[nodiscard]] std::ptrdiff_t torsional_dof(std::size_t node) const noexcept {
    if (controlled()) return static_cast<std::ptrdiff_t>(2 * node + 1);
    return node == 0 ? -1 : static_cast<std::ptrdiff_t>(2 * node);
  }
  [[nodiscard]] double drive_inertia() const noexcept { return loading_.drive_inertia; }
  [[nodiscard]] std::ptrdiff_t bit_axial_dof() const noexcept { return axial_dof(elements_.size()); }
  [[nodiscard]] std::ptrdiff_t bit_torsional_dof() const noexcept { return torsional_dof(elements_.size()); }

  /// M, C = alpha M + beta K, K of the free DOFs (dense, dof_count() square).
  [[nodiscard]] const Eigen::MatrixXd& mass() const noexcept { return mass_; }
  [[nodiscard]] const Eigen::MatrixXd& damping() const noexcept { return damping_; }
  [[nodiscard]] const Eigen::MatrixXd& stiffness() const noexcept { return stiffness_; }
  /// The constant load of Appendix A (eq A2) without WOB and TOB, plus the drag of the rigid rotation.
  [[nodiscard]] const Eigen::VectorXd& constant_load() const noexcept { return load_; }

  [[nodiscard]] const std::vector<FiniteElement>& elements() const noexcept { return elements_; }
  [[nodiscard]] double buoyant_weight() const noexcept { return buoyant_weight_; }      // W_d, eq 5.6, N
  [[nodiscard]] double hook_load() const noexcept { return hook_load_; }                // f0, eq 5.5, N
  [[nodiscard]] double hook_load_factor() const noexcept { return hook_load_factor_; }  // F_h
  [[nodiscard]] double fluid_axial_force() const noexcept { return fluid_force_; }      // sum of eq 5.4, N (<0 up)
  [[nodiscard]] double rotation_drag_torque() const noexcept { return drag_torque_; }   // alpha Omega J_total, N m
  /// What the string leaves on the bit in equilibrium: W_d + sum f_d - f0 (N).
  [[nodiscard]] double static_weight_on_bit() const noexcept { return buoyant_weight_ + fluid_force_ - hook_load_; }
  [[nodiscard]] double rotary_speed() const noexcept { return loading_.rotary_speed; }
  [[nodiscard]] double total_mass() const noexcept { return total_mass_; }
  [[nodiscard]] double total_polar_inertia() const noexcept { return total_inertia_; }

 private:
  std::vector<FiniteElement> elements_;
  StringMaterial material_;
  StringLoading loading_;
  Eigen::MatrixXd mass_, damping_, stiffness_;
  Eigen::VectorXd load_;
  double buoyant_weight_ = 0.0, hook_load_ = 0.0, hook_load_factor_ = 0.0, fluid_force_ = 0.0, drag_torque_ = 0.0;
  double total_mass_ = 0.0, total_inertia_ = 0.0;
};

}  // namespace drillsim::at
