// Bit-rock law `drag_bit`: weight and torque on bit of an ideal drag bit, a wear-flat contact (friction) part and
// a cutting part (seed eqs 5.7-5.13, drag_bit_law.hpp), with the friction coefficient u from the wired friction
// law (eq 5.11: the `exponential` plugin with u_s = 0.30, u_k = 0.21, gamma_b = 1 s/rad). Contact is lost when the
// depth of cut is negative (bit bounce); the bit does not turn backwards (section 5.4), see evaluate().
//
// expectation() gives the closed forms of eqs 5.22-5.31 (Appendix B) for a Gaussian depth of cut, with the mean
// friction coefficient E(u) = E[u(|omega|)] over the Gaussian bit speed (section 5.5.1) by quadrature of the
// friction law (a friction plugin has no closed forms of its own): composite Gauss-Legendre over the folded normal
// density of |omega| on [max(0, |m| - 12 s), |m| + 12 s], which is smooth there, so the kink of |omega| at 0 costs
// no accuracy (a Gauss-Hermite rule over omega loses three digits when the mean is within a std of 0). Depth of cut and
// bit speed are independent, as the seed assumes when it writes k2e = r R_b E(u) k1e / 2 (eq 5.24).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <drillsim/gauss_hermite.hpp>
#include <drillsim/parameter_checks.hpp>
#include <drillsim/sdk.hpp>
#include <string>

#include "drag_bit_law.hpp"

namespace {

using drillsim::Status;

drillsim::at::DragBitParameters read(const drillsim::ParameterSet& p) {
  drillsim::at::DragBitParameters out;
  out.bit_radius = p.real("bit_radius");
  out.blades = p.integer("blades");
  out.contact_stiffness = p.real("contact_stiffness");
  out.contact_stress = p.real("contact_stress");
  out.wear_flat_length = p.real("wear_flat_length");
  out.friction_arm_factor = p.real("friction_arm_factor");
  out.specific_energy = p.real("specific_energy");
  out.force_ratio = p.real("force_ratio");
  return out;
}

class DragBit final : public drillsim::BitRockLaw {
 public:
  static drillsim::Schema schema() {
    using drillsim::real;
    return {
        real("bit_radius", "m", "R_b (seed 5.6.1)").above(0.0).otherwise(0.22),
        drillsim::integer("blades", "n: blades of the ideal drag bit (seed 5.6.1)")
            .at_least(1)
            .otherwise(std::int64_t{3}),
        real("contact_stiffness", "N/m", "k_c: rock linear contact stiffness per blade (seed 5.6.1)")
            .above(0.0)
            .otherwise(37.5e6),
        real("contact_stress", "Pa", "sigma: rock contact stress under the wear flats (eq 5.9; not a std)")
            .at_least(0.0)
            .otherwise(45e6),
        real("wear_flat_length", "m", "l: wear flat length (seed 5.6.1: 5 mm)").at_least(0.0).otherwise(0.005),
        real("friction_arm_factor", "1", "r of T_f = r R_b u W_f / 2 (eq 5.10; 1 .. 4/3, seed 1.3)")
            .above(0.0)
            .otherwise(1.3),
        real("specific_energy", "Pa", "eps: intrinsic specific energy of the rock (eqs 5.12, 5.13; seed 45 MPa)")
            .at_least(0.0)
            .otherwise(45e6),
        real("force_ratio", "1", "zeta: vertical to horizontal force of a sharp cutter (eq 5.12; xi of eq 5.26)")
            .at_least(0.0)
            .otherwise(0.8),
        drillsim::integer("friction_quadrature_panels", "8-point Gauss-Legendre panels for E(u) over |bit speed|")
            .within(1, 64)
            .otherwise(std::int64_t{16}),
    };
  }

  explicit DragBit(const drillsim::ParameterSet& p)
      : law_((drillsim::law_checks::enforce_ranges(schema(), p), read(p))),
        rule_(drillsim::quadrature::gauss_legendre(8)),
        panels_(static_cast<std::size_t>(p.integer("friction_quadrature_panels"))) {}

  // Per sample: WOB = W_f + W_c, TOB = T_f + T_c. A negative bit speed means the solver let the bit turn back,
  // which the seed excludes: the friction then opposes the motion and nothing is cut. In stick (sticking = 1)
  // torque_on_bit is the cutting torque and static_torque_capacity the friction r R_b u_s W_f / 2 it can hold,
  // so the largest torque the rock holds is their sum, the slip torque at omega = +0.
  Status evaluate(const drillsim::BitRockRequest& r) const noexcept override {
    if (r.count == 0) return Status::ok();
    if (r.depth_of_cut == nullptr) return Status::invalid("drag_bit: depth_of_cut is null");
    if (r.friction == nullptr)
      return Status::invalid("drag_bit: no friction law wired (u of eq 5.10 comes from a friction plugin)");
    if (r.angular_velocity == nullptr) return Status::invalid("drag_bit: angular_velocity is null (u depends on it)");
    const double arm = law_.friction_torque_arm();
    const double mu_static = r.friction->static_coefficient();
    constexpr std::size_t chunk = 256;
    double speed[chunk], mu[chunk], slope[chunk];
    for (std::size_t begin = 0; begin < r.count; begin += chunk) {
      const std::size_t n = std::min(chunk, r.count - begin);
      for (std::size_t k = 0; k < n; ++k) speed[k] = std::abs(r.angular_velocity[begin + k]);
      r.friction->kinetic({n, speed, r.static_coefficient ? r.static_coefficient + begin : nullptr, mu, slope});
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = begin + k;
        const drillsim::at::DragBitPoint p = law_.at(r.depth_of_cut[i]);
        const bool backwards = r.angular_velocity[i] < 0.0;  // -0.0 counts as forward: no back-rotation
        const bool stuck = r.sticking != nullptr && r.sticking[i] != 0;
        const double direction = backwards ? -1.0 : 1.0;
        const double cutting = backwards ? 0.0 : 1.0;
        if (r.weight_on_bit != nullptr) r.weight_on_bit[i] = p.friction_weight + p.cutting_weight;  // eq 5.7
        if (r.weight_on_bit_slope != nullptr)
          r.weight_on_bit_slope[i] = p.friction_weight_slope + p.cutting_weight_slope;
        if (r.static_torque_capacity != nullptr)
          r.static_torque_capacity[i] =
              arm * (r.static_coefficient ? r.static_coefficient[i] : mu_static) * p.friction_weight;
        if (stuck) {
          if (r.torque_on_bit != nullptr) r.torque_on_bit[i] = p.cutting_torque;
          if (r.torque_on_bit_slope != nullptr) r.torque_on_bit_slope[i] = p.cutting_torque_slope;
          if (r.torque_on_bit_speed_slope != nullptr) r.torque_on_bit_speed_slope[i] = 0.0;
          continue;
        }
        // Eq 5.8 with eqs 5.10, 5.13.
        if (r.torque_on_bit != nullptr)
          r.torque_on_bit[i] = direction * arm * mu[k] * p.friction_weight + cutting * p.cutting_torque;
        if (r.torque_on_bit_slope != nullptr)
          r.torque_on_bit_slope[i] =
              direction * arm * mu[k] * p.friction_weight_slope + cutting * p.cutting_torque_slope;
        if (r.torque_on_bit_speed_slope != nullptr)
          r.torque_on_bit_speed_slope[i] = arm * slope[k] * p.friction_weight;  // d/d omega of direction mu(|omega|)
      }
    }
    return Status::ok();
  }

  Status expectation(const drillsim::GaussianBitState& state, const drillsim::FrictionLaw* friction,
                     drillsim::BitRockExpectation& out) const noexcept override {
    if (friction == nullptr) return Status::invalid("drag_bit: no friction law wired for E(u)");
    if (!(state.depth_of_cut_std >= 0.0) || !(state.angular_velocity_std >= 0.0))
      return Status::invalid("drag_bit: a standard deviation of the Gaussian bit state is negative or NaN");
    // E(u) = E[u(|omega|)], omega ~ N(mean, std^2) (section 5.5.1, eq 5.11).
    const double wm = std::abs(state.angular_velocity_mean), ws = state.angular_velocity_std;
    // With it E[d u(|omega|) / d omega] = E[u'(|omega|) sgn(omega)]: the folded density's two halves enter with
    // opposite signs (u(|omega|) is continuous at 0, so there is no jump to add). It makes the friction torque's
    // equivalent damping at the bit, d TOB / d omega (negative where the law weakens with speed).
    double mean_mu = 0.0, mean_mu_slope = 0.0;
    constexpr std::size_t capacity = 64 * 8;
    double speed[capacity], mu[capacity], mu_slope[capacity], weight[capacity], signed_weight[capacity];
    std::size_t nodes = 0;
    if (ws > 0.0) {
      const double low = std::max(0.0, wm - 12.0 * ws), high = wm + 12.0 * ws, width = (high - low) / panels_;
      for (std::size_t p = 0; p < panels_; ++p)
        for (std::size_t k = 0; k < rule_.nodes.size(); ++k, ++nodes) {
          const double x = low + width * (p + 0.5 + 0.5 * rule_.nodes[k]);
          const double z1 = (x - wm) / ws, z2 = (x + wm) / ws;
          const double forward = std::exp(-0.5 * z1 * z1), backward = std::exp(-0.5 * z2 * z2);
          speed[nodes] = x;
          weight[nodes] = 0.5 * width * rule_.weights[k] * (forward + backward);
          signed_weight[nodes] = 0.5 * width * rule_.weights[k] * (forward - backward);
        }
    } else {
      speed[0] = wm, weight[0] = 1.0, signed_weight[0] = 1.0, nodes = 1;
    }
    friction->kinetic({nodes, speed, nullptr, mu, mu_slope});
    double total = 0.0;
    for (std::size_t j = 0; j < nodes; ++j) {
      mean_mu += weight[j] * mu[j], total += weight[j];
      mean_mu_slope += signed_weight[j] * mu_slope[j];
    }
    mean_mu /= total;  // the folded density's integral over the window: 1 to rounding
    mean_mu_slope /= total;
    if (state.angular_velocity_mean < 0.0) mean_mu_slope = -mean_mu_slope;  // wm is |mean|: mirror back

    const double m = state.depth_of_cut_mean;
    const drillsim::at::DragBitLinearisation e = law_.linearise(m, state.depth_of_cut_std);
    const double arm = law_.friction_torque_arm() * mean_mu;  // r R_b E(u) / 2 of eqs 5.24, 5.25
    const double friction_weight = e.f1 + e.k1 * m;           // E[W_f] (eq 5.20 read backwards)
    out.weight_on_bit = friction_weight + e.f3 + e.k3 * m;
    out.weight_on_bit_slope = e.k1 + e.k3;
    out.torque_on_bit = arm * friction_weight + e.f4 + e.k4 * m;
    out.torque_on_bit_slope = arm * e.k1 + e.k4;
    out.torque_on_bit_speed_slope = law_.friction_torque_arm() * mean_mu_slope * friction_weight;
    out.contact_stiffness_ratio = e.k1 / law_.contact_slope();
    out.cutting_stiffness_ratio = law_.cutting_weight_slope() > 0.0 ? e.k3 / law_.cutting_weight_slope() : 0.0;
    out.friction_coefficient = mean_mu;
    return Status::ok();
  }

 private:
  drillsim::at::DragBitLaw law_;
  drillsim::quadrature::GaussLegendreRule rule_;
  std::size_t panels_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(DragBit, "drag_bit", "1.0.0",
                       "drag bit: wear-flat contact + cutting WOB and TOB with bit bounce (eqs 5.7-5.13, 5.22-5.31)")
