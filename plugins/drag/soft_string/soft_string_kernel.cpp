#include "soft_string_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <sstream>

namespace drillsim::drag {
namespace {

constexpr double pi = 3.14159265358979323846;

double wrap_angle(double d) noexcept {
  d = std::remainder(d, 2.0 * pi);
  return d <= -pi ? d + 2.0 * pi : d;
}

/// TVD change over a minimum-curvature element, (l / 2)(cos a1 + cos a2) RF (exact for the arc).
double arc_tvd(double length, double a1, double p1, double a2, double p2) noexcept {
  const double s1 = std::sin(a1), s2 = std::sin(a2);
  const double dx = s2 * std::cos(p2) - s1 * std::cos(p1), dy = s2 * std::sin(p2) - s1 * std::sin(p1);
  const double dz = std::cos(a2) - std::cos(a1);
  const double beta = 2.0 * std::asin(std::min(1.0, 0.5 * std::sqrt(dx * dx + dy * dy + dz * dz)));
  const double rf = beta < 1e-4 ? 1.0 + beta * beta / 12.0 : 2.0 / beta * std::tan(0.5 * beta);
  return 0.5 * length * (std::cos(a1) + std::cos(a2)) * rf;
}

// Samples advanced together through the element loop: the recursion along the string is a serial chain
// (F feeds N feeds F), so interleaving independent samples hides the latency of the square root. Full tiles
// of `wide` samples, then the remainder one at a time (a single deterministic profile wastes nothing).
constexpr std::size_t wide = 8;

template <std::size_t tile, bool with_torque, bool with_normal, bool with_contact, bool mean_tension>
void run_tiles(const DragRequest& r, const ElementTerms& t, std::size_t begin, std::size_t end, double initial_force,
               double initial_torque) noexcept {
  const std::size_t n_el = r.geometry->element_count, n_node = n_el + 1;
  const double* aw = t.axial_weight.data();
  const double* lat = t.lateral.data();
  const double* inp = t.in_plane.data();
  const double* wn = t.weight_normal.data();
  const double* as = t.axial_share.data();
  const double* arm = t.torque_arm.data();
  const double* il = t.inverse_length.data();
  for (std::size_t s0 = begin; s0 + tile <= end; s0 += tile) {
    double force[tile], torque[tile];
    for (std::size_t j = 0; j < tile; ++j) {
      force[j] = initial_force;
      torque[j] = initial_torque;
      r.tension[(s0 + j) * n_node] = initial_force;
      if constexpr (with_torque) r.torque[(s0 + j) * n_node] = initial_torque;
    }
    for (std::size_t e = 0; e < n_el; ++e) {
      double normal[tile];
      for (std::size_t j = 0; j < tile; ++j) {
        const double mu = r.friction[(s0 + j) * n_el + e];
        const double gamma = with_contact ? r.contact[(s0 + j) * n_el + e] : 1.0;
        const double f = force[j];
        const double b = f * lat[e], c = f * inp[e] + wn[e];
        normal[j] = std::sqrt(b * b + c * c);  // eq 6.3, 3-D
        if constexpr (mean_tension) {
          // Fixed point on the element's mean force; it contracts by about mu dogleg / 2 per pass.
          for (int pass = 0; pass < 6; ++pass) {
            const double upper = f + aw[e] + as[e] * gamma * mu * normal[j];
            const double fm = 0.5 * (f + upper);
            const double bm = fm * lat[e], cm = fm * inp[e] + wn[e];
            normal[j] = std::sqrt(bm * bm + cm * cm);
          }
        }
        const double friction_force = gamma * mu * normal[j];  // eq 6.7: gamma mu N
        force[j] = f + aw[e] + as[e] * friction_force;         // eqs 6.1, 6.2
        if constexpr (with_torque) torque[j] += arm[e] * friction_force;
        if constexpr (with_normal) normal[j] *= gamma * il[e];
      }
      for (std::size_t j = 0; j < tile; ++j) {
        r.tension[(s0 + j) * n_node + e + 1] = force[j];
        if constexpr (with_torque) r.torque[(s0 + j) * n_node + e + 1] = torque[j];
        if constexpr (with_normal) r.normal_force_per_length[(s0 + j) * n_el + e] = normal[j];
      }
    }
  }
}

template <bool with_torque, bool with_normal, bool with_contact, bool mean_tension>
void run_block(const DragRequest& r, const ElementTerms& t, double initial_force, double initial_torque) noexcept {
  const std::size_t full = r.sample_count / wide * wide;
  run_tiles<wide, with_torque, with_normal, with_contact, mean_tension>(r, t, 0, full, initial_force, initial_torque);
  run_tiles<1, with_torque, with_normal, with_contact, mean_tension>(r, t, full, r.sample_count, initial_force,
                                                                     initial_torque);
}

template <bool with_torque, bool with_normal, bool with_contact>
void dispatch_tension(const DragRequest& r, const ElementTerms& t, const SoftStringOptions& o, double f0, double t0) {
  if (o.normal_force_tension == NormalForceTension::element_mean)
    run_block<with_torque, with_normal, with_contact, true>(r, t, f0, t0);
  else
    run_block<with_torque, with_normal, with_contact, false>(r, t, f0, t0);
}

template <bool with_torque, bool with_normal>
void dispatch_contact(const DragRequest& r, const ElementTerms& t, const SoftStringOptions& o, double f0, double t0) {
  if (r.contact != nullptr)
    dispatch_tension<with_torque, with_normal, true>(r, t, o, f0, t0);
  else
    dispatch_tension<with_torque, with_normal, false>(r, t, o, f0, t0);
}

}  // namespace

Status element_terms(const DragGeometry& g, const DragLoadCase& load, const SoftStringOptions& options,
                     ElementTerms& t) {
  const std::size_t n = g.element_count;
  if (n == 0) return Status::invalid("soft_string: the geometry has no elements");
  if (!g.length || !g.inclination_lower || !g.inclination_upper || !g.azimuth_lower || !g.azimuth_upper ||
      !g.buoyed_unit_weight || !g.outer_diameter)
    return Status::invalid("soft_string: a DragGeometry array is null");
  double axial = 0.0, tangential = 0.0;  // velocity components; radius enters per element
  switch (load.operation) {
    case DragOperation::hoisting: axial = 1.0; break;
    case DragOperation::lowering: axial = -1.0; break;
    case DragOperation::rotating_off_bottom:
    case DragOperation::rotating_on_bottom: tangential = 1.0; break;
    case DragOperation::ream_out:
    case DragOperation::ream_in: {
      if (!(load.axial_speed >= 0.0) || !(load.rotary_speed >= 0.0) ||
          !(load.axial_speed > 0.0 || load.rotary_speed > 0.0)) {
        std::ostringstream out;
        out << "soft_string: reaming needs axial_speed >= 0 and rotary_speed >= 0, not both 0 (found "
            << load.axial_speed << " m/s, " << load.rotary_speed << " rad/s)";
        return Status::invalid(out.str());
      }
      axial = (load.operation == DragOperation::ream_out ? 1.0 : -1.0) * load.axial_speed;
      tangential = load.rotary_speed;  // times r below
      break;
    }
  }
  const bool reaming = load.operation == DragOperation::ream_out || load.operation == DragOperation::ream_in;
  for (auto* v :
       {&t.axial_weight, &t.lateral, &t.in_plane, &t.weight_normal, &t.axial_share, &t.torque_arm, &t.inverse_length})
    v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double l = g.length[i], a1 = g.inclination_lower[i], a2 = g.inclination_upper[i];
    const double p1 = g.azimuth_lower[i], p2 = g.azimuth_upper[i], w = g.buoyed_unit_weight[i];
    const double radius = 0.5 * g.outer_diameter[i];
    if (!(l > 0.0) || !std::isfinite(l) || !std::isfinite(a1) || !std::isfinite(a2) || !std::isfinite(p1) ||
        !std::isfinite(p2) || !std::isfinite(w) || !(radius > 0.0)) {
      std::ostringstream out;
      out << "soft_string: element " << i << " has an invalid length, angle, weight or diameter (length " << l
          << " m, OD " << g.outer_diameter[i] << " m)";
      return Status::invalid(out.str());
    }
    const double mean_inclination = 0.5 * (a1 + a2), s = std::sin(mean_inclination);
    t.axial_weight[i] =
        w * (options.weight_term == WeightTerm::arc_tvd ? arc_tvd(l, a1, p1, a2, p2) : l * std::cos(mean_inclination));
    t.lateral[i] = wrap_angle(p2 - p1) * s;
    t.in_plane[i] = a2 - a1;
    t.weight_normal[i] = w * l * s;
    t.inverse_length[i] = 1.0 / l;
    if (reaming) {
      const double tangential_speed = tangential * radius;
      const double speed = std::hypot(axial, tangential_speed);
      t.axial_share[i] = axial / speed;
      t.torque_arm[i] = radius * tangential_speed / speed;
    } else {
      t.axial_share[i] = axial;
      t.torque_arm[i] = radius * tangential;
    }
  }
  return Status::ok();
}

Status evaluate_soft_string(const DragRequest& r, const SoftStringOptions& options) noexcept {
  try {
    if (r.geometry == nullptr) return Status::invalid("soft_string: DragRequest.geometry is null");
    if (r.sample_count == 0) return Status::ok();
    if (r.friction == nullptr || r.tension == nullptr)
      return Status::invalid("soft_string: DragRequest.friction and .tension are required");
    ElementTerms terms;
    DRILLSIM_TRY(element_terms(*r.geometry, r.load, options, terms));
    const bool on_bottom = r.load.operation == DragOperation::rotating_on_bottom;
    if (on_bottom && !(r.load.weight_on_bit >= 0.0 && std::isfinite(r.load.torque_on_bit)))
      return Status::invalid("soft_string: rotating on bottom needs weight_on_bit >= 0 and a finite torque_on_bit");
    const double f0 = on_bottom ? -r.load.weight_on_bit : 0.0;  // the bit pushes on the rock: compression
    const double t0 = on_bottom ? r.load.torque_on_bit : 0.0;
    const bool torque = r.torque != nullptr, normal = r.normal_force_per_length != nullptr;
    if (torque && normal)
      dispatch_contact<true, true>(r, terms, options, f0, t0);
    else if (torque)
      dispatch_contact<true, false>(r, terms, options, f0, t0);
    else if (normal)
      dispatch_contact<false, true>(r, terms, options, f0, t0);
    else
      dispatch_contact<false, false>(r, terms, options, f0, t0);
    return Status::ok();
  } catch (const std::bad_alloc&) {
    return Status::failure("soft_string: out of memory");
  }
}

}  // namespace drillsim::drag
