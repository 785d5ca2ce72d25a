// Johancsik's discrete soft-string model (seed 6.4.1, eqs 6.1-6.3 and 6.7; Johancsik, Friesen and Dawson,
// JPT 36(6), 1984), in 3-D, for a block of samples.
//
// Element i (from the bit up) carries the axial force F_{i-1} at its lower end to F_i at its upper end:
//   F_i = F_{i-1} + w_i dTVD_i + a_i gamma_i mu_i N_i                    (eqs 6.1, 6.2, 6.7)
//   T_i = T_{i-1} + r_i t_i gamma_i mu_i N_i                             (torque, r_i = OD_i / 2)
//   N_i = sqrt((F dphi_i sin abar_i)^2 + (F dalpha_i + w_i l_i sin abar_i)^2)   (eq 6.3 in 3-D)
// with dalpha_i = alpha_upper - alpha_lower (shared notes: in a build section alpha falls going up, so the
// tension term F dalpha < 0 lifts the pipe against its weight; in a drop it adds to it: eq 6.3's "- for
// build-up, + for drop-off"), dphi_i the azimuth change wrapped into (-pi, pi], abar_i the mean inclination,
// and F = F_{i-1} (the seed's explicit choice) or the element's mean force (option). The friction force
// gamma mu N opposes the pipe's velocity relative to the hole: it splits into an axial part a_i (+1 pulling
// out, -1 running in) and a tangential part t_i (torque) by the velocity ratio,
//   a_i = +-v / sqrt(v^2 + (omega r_i)^2),  t_i = omega r_i / sqrt(v^2 + (omega r_i)^2),
// so hoisting is (a, t) = (1, 0), lowering (-1, 0), rotating (0, 1) and reaming in between.
// The weight term w dTVD uses the exact true-vertical-depth change of the minimum-curvature element
// (default), so that without friction the hook load is the buoyed weight over TVD for any trajectory;
// the seed's l cos(abar) (eq 6.2) is an option and differs at second order in the dogleg.
#pragma once

#include <cstddef>
#include <drillsim/drag_model.hpp>
#include <drillsim/status.hpp>
#include <vector>

namespace drillsim::drag {

enum class WeightTerm { arc_tvd, average_inclination };
enum class NormalForceTension { lower_end, element_mean };

struct SoftStringOptions {
  WeightTerm weight_term = WeightTerm::arc_tvd;
  NormalForceTension normal_force_tension = NormalForceTension::lower_end;
};

/// Per-element terms that do not depend on the sample, computed once per call.
struct ElementTerms {
  std::vector<double> axial_weight;    // w dTVD, N
  std::vector<double> lateral;         // dphi sin abar, rad
  std::vector<double> in_plane;        // dalpha = alpha_upper - alpha_lower, rad
  std::vector<double> weight_normal;   // w l sin abar, N
  std::vector<double> axial_share;     // a_i
  std::vector<double> torque_arm;      // r_i t_i, m
  std::vector<double> inverse_length;  // 1 / l, 1/m
};

/// Checks the geometry and load (lengths > 0, finite angles, ream speeds) and fills `terms`.
Status element_terms(const DragGeometry& geometry, const DragLoadCase& load, const SoftStringOptions& options,
                     ElementTerms& terms);

/// The whole model: one call per block of samples (request layout in drillsim/drag_model.hpp).
Status evaluate_soft_string(const DragRequest& request, const SoftStringOptions& options) noexcept;

}  // namespace drillsim::drag
