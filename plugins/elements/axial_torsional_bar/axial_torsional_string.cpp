#include "axial_torsional_string.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace drillsim::at {

namespace {

constexpr double pi = 3.141592653589793238462643383279502884;

std::string number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

}  // namespace

AxialTorsionalString::AxialTorsionalString(std::vector<StringSection> sections, const StringMaterial& material,
                                           const StringLoading& loading)
    : material_(material), loading_(loading) {
  if (sections.empty()) throw std::invalid_argument("parameter 'sections' is empty (rule: at least one section)");
  for (std::size_t s = 0; s < sections.size(); ++s) {
    const StringSection& section = sections[s];
    const std::string key = "sections[" + std::to_string(s) + "]";
    if (!(section.inner_diameter < section.outer_diameter))
      throw std::invalid_argument("parameter '" + key + ".inner_diameter' = " + number(section.inner_diameter) +
                                  " m is not below its outer_diameter = " + number(section.outer_diameter) +
                                  " m (rule: 0 <= inner_diameter < outer_diameter)");
    if (section.elements == 0) throw std::invalid_argument("parameter '" + key + ".elements' = 0 (rule: >= 1)");
    FiniteElement element;
    element.length = section.length / static_cast<double>(section.elements);
    element.outer_diameter = section.outer_diameter;
    element.inner_area = pi / 4.0 * section.inner_diameter * section.inner_diameter;
    element.area = pi / 4.0 * section.outer_diameter * section.outer_diameter - element.inner_area;
    element.polar_moment =
        pi / 32.0 * (std::pow(section.outer_diameter, 4) - std::pow(section.inner_diameter, 4));  // J of Fig 5.2
    for (std::size_t e = 0; e < section.elements; ++e) elements_.push_back(element);
  }

  const double rho = material_.density, g = material_.gravity, rho1 = material_.mud_density;
  const double buoyancy = 1.0 - rho1 / rho;
  const std::size_t nodes = node_count();
  const auto full = static_cast<Eigen::Index>(2 * nodes);  // [a_0, t_0, a_1, t_1, ...] before removing t_0
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(full, full), K = Eigen::MatrixXd::Zero(full, full);
  Eigen::VectorXd F = Eigen::VectorXd::Zero(full);

  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const FiniteElement& el = elements_[e];
    const double l = el.length;
    // Fig 5.2: bar element stiffness EA/l, GJ/l and mass rho A l, rho J l (consistent: /6 [2 1; 1 2]).
    const double ka = material_.youngs_modulus * el.area / l, kt = material_.shear_modulus * el.polar_moment / l;
    const double ma = rho * el.area * l, mt = rho * el.polar_moment * l;
    const Eigen::Index a0 = static_cast<Eigen::Index>(2 * e), a1 = a0 + 2;
    const Eigen::Index t0 = a0 + 1, t1 = a0 + 3;
    K(a0, a0) += ka, K(a1, a1) += ka, K(a0, a1) -= ka, K(a1, a0) -= ka;
    K(t0, t0) += kt, K(t1, t1) += kt, K(t0, t1) -= kt, K(t1, t0) -= kt;
    if (loading_.lumped_mass) {
      M(a0, a0) += ma / 2.0, M(a1, a1) += ma / 2.0;
      M(t0, t0) += mt / 2.0, M(t1, t1) += mt / 2.0;
    } else {
      M(a0, a0) += ma / 3.0, M(a1, a1) += ma / 3.0, M(a0, a1) += ma / 6.0, M(a1, a0) += ma / 6.0;
      M(t0, t0) += mt / 3.0, M(t1, t1) += mt / 3.0, M(t0, t1) += mt / 6.0, M(t1, t0) += mt / 6.0;
    }
    // Eq 5.3: buoyant weight, half to each node.
    const double buoyant = 0.5 * rho * g * el.area * l * buoyancy;
    // Eq 5.4 with M_f = rho_1 A_i (shared notes): the weight of the inner fluid and its buoyancy cancel, leaving
    // the viscous drag of the annular flow, upwards (negative) on each node.
    const double fluid = -0.25 * material_.fluid_friction * rho1 * l * el.outer_diameter * material_.annulus_velocity *
                         material_.annulus_velocity;
    F(a0) += buoyant + fluid, F(a1) += buoyant + fluid;
    buoyant_weight_ += 2.0 * buoyant;  // eq 5.6 summed element by element
    fluid_force_ += 2.0 * fluid;
    total_mass_ += ma;
    total_inertia_ += mt;
  }

  // Eq 5.5: the hook load on the top node, from F_h or from the weight on bit it must leave.
  if (loading_.hook_load_factor >= 0.0) {
    hook_load_factor_ = loading_.hook_load_factor;
    const bool by_weight = loading_.factor_sets_weight_on_bit;
    hook_load_ = hook_load_factor_ * buoyant_weight_ + (by_weight ? fluid_force_ : 0.0);
    if (!(static_weight_on_bit() > 0.0))
      throw std::invalid_argument("parameter 'hook_load_factor' = " + number(hook_load_factor_) +
                                  " gives a hook load of " + number(hook_load_) +
                                  " N that carries the whole string (buoyant weight W_d = " + number(buoyant_weight_) +
                                  " N, drilling-fluid force " + number(fluid_force_) +
                                  " N): no weight is left on the bit (rule: hook_load_factor < " +
                                  number(by_weight ? 1.0 : (buoyant_weight_ + fluid_force_) / buoyant_weight_) + ")");
    if (hook_load_ < 0.0)
      throw std::invalid_argument("parameter 'hook_load_factor' = " + number(hook_load_factor_) +
                                  " needs a negative hook load " + number(hook_load_) +
                                  " N (the string pushed down from the top; rule: hook load >= 0)");
  } else {
    hook_load_ = buoyant_weight_ + fluid_force_ - loading_.weight_on_bit;
    hook_load_factor_ = hook_load_ / buoyant_weight_;
    if (hook_load_ < 0.0)
      throw std::invalid_argument("parameter 'weight_on_bit' = " + number(loading_.weight_on_bit) +
                                  " N exceeds what the string can put on the bit, W_d + sum f_d = " +
                                  number(buoyant_weight_ + fluid_force_) + " N (rule: the hook load must be >= 0)");
  }
  F(0) -= hook_load_;

  // Damping of the rigid rotation Omega t (the relative frame, see the header), C 1_t Omega = alpha Omega M 1_t.
  Eigen::VectorXd rigid = Eigen::VectorXd::Zero(full);
  for (std::size_t i = 0; i < nodes; ++i) rigid(static_cast<Eigen::Index>(2 * i + 1)) = 1.0;
  const Eigen::VectorXd drag = loading_.rayleigh_alpha * loading_.rotary_speed * (M * rigid);
  drag_torque_ = drag.sum();
  F -= drag;

  // Remove the driven top torsional DOF (full index 1); a controlled top keeps it.
  const auto n = static_cast<Eigen::Index>(dof_count());
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < full; ++i)
    if (i != 1 || controlled()) keep.push_back(i);
  mass_.resize(n, n), stiffness_.resize(n, n), load_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    load_(i) = F(keep[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < n; ++j) {
      mass_(i, j) = M(keep[static_cast<std::size_t>(i)], keep[static_cast<std::size_t>(j)]);
      stiffness_(i, j) = K(keep[static_cast<std::size_t>(i)], keep[static_cast<std::size_t>(j)]);
    }
  }
  damping_ = loading_.rayleigh_alpha * mass_ + loading_.rayleigh_beta * stiffness_;  // eq 5.2, the string's only
  if (controlled()) {
    if (!(loading_.drive_inertia > 0.0) || !std::isfinite(loading_.drive_inertia))
      throw std::invalid_argument("parameter 'drive_inertia' = " + number(loading_.drive_inertia) +
                                  " kg m^2 (rule: a finite J_t > 0 with top_drive = \"controller\")");
    mass_(1, 1) += loading_.drive_inertia;  // the drive's inertia on the top node: no Rayleigh damping (its losses
                                            // are the motor's)
  }
}

}  // namespace drillsim::at
