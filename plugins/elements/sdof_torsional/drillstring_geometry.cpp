#include "drillstring_geometry.hpp"

#include <cmath>
#include <limits>

namespace drillsim::sdof {

namespace {
constexpr double pi = 3.141592653589793238462643383279502884;
}

double polar_moment(const Section& s) noexcept {
  return pi / 32.0 * (std::pow(s.outer_diameter, 4) - std::pow(s.inner_diameter, 4));
}

double area(const Section& s) noexcept {
  return pi / 4.0 * (s.outer_diameter * s.outer_diameter - s.inner_diameter * s.inner_diameter);
}

double equivalent_inertia(const Section& pipe, const Section& collar, const Material& m) noexcept {
  return m.density * (polar_moment(pipe) * pipe.length + polar_moment(collar) * collar.length);
}

double equivalent_stiffness(const Section& pipe, const Section& collar, const Material& m) noexcept {
  // Compliances add in series: 1/K = l0 / (G J0) + l1 / (G J1), the same as eq 4.3's product over sum.
  const double compliance = pipe.length / (m.shear_modulus * polar_moment(pipe)) +
                            (collar.length > 0.0 ? collar.length / (m.shear_modulus * polar_moment(collar)) : 0.0);
  return compliance > 0.0 ? 1.0 / compliance : std::numeric_limits<double>::infinity();
}

double section_weight(const Section& s, const Material& m, double gravity) noexcept {
  return m.density * gravity * area(s) * s.length;
}

double weight_on_bit(double hook_load, double buoyancy_factor, double pipe_weight, double collar_weight) noexcept {
  return std::abs(hook_load - buoyancy_factor * (pipe_weight + collar_weight));
}

}  // namespace drillsim::sdof
