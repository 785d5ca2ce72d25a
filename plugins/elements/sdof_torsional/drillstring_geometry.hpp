// Equivalent single-DOF torsional properties of a drill pipe + drill collar string (seed eqs 4.2-4.6, 4.9).
// Pure functions, so Table 4.2 can be checked without loading the plugin.
#pragma once

namespace drillsim::sdof {

struct Section {
  double length = 0.0;          // m
  double outer_diameter = 0.0;  // m
  double inner_diameter = 0.0;  // m
};

struct Material {
  double density = 7850.0;           // kg/m^3
  double shear_modulus = 7.6923e10;  // Pa
};

/// Polar second moment of area pi (D^4 - d^4) / 32 (eqs 4.5, 4.6), m^4.
double polar_moment(const Section& s) noexcept;
/// Cross-section area pi (D^2 - d^2) / 4, m^2.
double area(const Section& s) noexcept;

/// J = rho J0 l0 + rho J1 l1 (eq 4.2), kg m^2.
double equivalent_inertia(const Section& pipe, const Section& collar, const Material& m) noexcept;
/// K = k0 k1 / (k0 + k1) with k = G J / l, the two sections in series (eq 4.3), N m/rad. A section of zero
/// length is rigid (its k is infinite) and drops out.
double equivalent_stiffness(const Section& pipe, const Section& collar, const Material& m) noexcept;
/// Weight in air of a section, rho g A l, N.
double section_weight(const Section& s, const Material& m, double gravity) noexcept;
/// |W| = |F_h - BF (W_p + W_c)| (eq 4.9), N.
double weight_on_bit(double hook_load, double buoyancy_factor, double pipe_weight, double collar_weight) noexcept;

}  // namespace drillsim::sdof
