// Buckling check of a soft-string force profile: where the effective compression exceeds the critical
// sinusoidal and helical loads of the hole the pipe lies in.
//
// Critical loads (E I bending stiffness, w buoyed weight per length, r radial clearance, alpha inclination):
//   vertical hole:  F_sin = 2.55 (E I w^2)^(1/3)   Lubinski (1950), API Drilling and Production Practice
//                   F_hel = 5.55 (E I w^2)^(1/3)   Wu and Juvkam-Wold (1993), SPE Drilling & Completion 8(2)
//   inclined hole:  F_sin = 2 sqrt(E I w sin(alpha) / r)        Dawson and Paslay (1984), JPT 36(10)
//                   F_hel = 2 sqrt(2) sqrt(E I w sin(alpha) / r) Chen, Lin and Cheatham (1990), SPE DE 5(2)
//   curved hole (in-plane curvature kappa): the straight-hole criteria with the lateral contact load of a
//   curved hole, w sin(alpha) + F kappa in a build (compression pushes the pipe onto the low side, where
//   gravity already holds it) and w sin(alpha) - F kappa in a drop; solving F^2 = c E I (w sin(alpha) +- F kappa)
//   / r (c = 4 sinusoidal, 8 helical) for F gives
//                   F = (c E I kappa / (2 r)) [ sqrt(1 + 4 r w sin(alpha) / (c E I kappa^2)) +- 1 ],
//   the form of Mitchell (1999, SPE J 4(4), sinusoidal in constant-curvature holes) and of He and Kyllingstad
//   (1995, SPE Drilling & Completion 10(1), helical in curved holes) as they are usually quoted; as kappa -> 0
//   it tends to Dawson-Paslay / Chen. Lateral (turn) curvature only adds contact load and is ignored
//   (conservative).
// In every hole the larger of the vertical and the inclined/curved value applies (the inclined formulas
// vanish towards the vertical, where Lubinski's self-weight buckling takes over).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace drillsim::buckling {

/// One element of the string as the check needs it (from the bit up, like the force profile).
struct BucklingElement {
  double md_lower = 0.0, md_upper = 0.0;  // m
  double inclination = 0.0;               // rad, mean over the element
  double build_curvature = 0.0;           // rad/m, d(alpha)/d(MD) going down: > 0 build, < 0 drop
  double buoyed_unit_weight = 0.0;        // N/m
  double bending_stiffness = 0.0;         // E I, N m^2
  double radial_clearance = 0.0;          // m, (hole diameter - OD) / 2
};

struct CriticalLoads {
  double sinusoidal = 0.0;  // N, compressive force at onset
  double helical = 0.0;     // N
};

CriticalLoads critical_loads(const BucklingElement& element) noexcept;

enum class BucklingMode { none = 0, sinusoidal = 1, helical = 2 };

/// A measured-depth range over which the compression exceeds a critical load.
struct BuckledRange {
  double md_top = 0.0, md_bottom = 0.0;  // m
  BucklingMode mode = BucklingMode::sinusoidal;
};

struct BucklingReport {
  std::vector<CriticalLoads> critical;                   // per element
  std::vector<BucklingMode> mode;                        // per element, worst along it
  std::vector<BuckledRange> sinusoidal_ranges;           // compression > F_sin (includes the helical parts)
  std::vector<BuckledRange> helical_ranges;              // compression > F_hel
  double sinusoidal_length = 0.0, helical_length = 0.0;  // m
};

/// `force` holds the axial force at the element_count + 1 nodes (node 0 at the bit), tension positive.
/// Within an element the force is taken linear between its nodes, so the ranges end where it crosses the
/// critical load, not at element boundaries.
BucklingReport check_buckling(const std::vector<BucklingElement>& elements, const double* force);

}  // namespace drillsim::buckling
