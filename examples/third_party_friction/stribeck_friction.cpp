// Friction law `stribeck`: mu(v) = mu_c + (mu_s - mu_c) exp(-(v / v_s)^2), the Gaussian Stribeck curve.
// The whole plugin: one class, one schema, one export line.
#include <cmath>
#include <drillsim/sdk.hpp>

class StribeckFriction final : public drillsim::FrictionLaw {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("static_coefficient", "1", "mu_s, to leave stick").above(0.0),
        drillsim::real("coulomb_coefficient", "1", "mu_c, at high sliding speed").above(0.0),
        drillsim::real("stribeck_speed", "rad/s", "v_s, width of the Stribeck dip").above(0.0),
        drillsim::real("stick_tolerance", "rad/s", "e: slower than this counts as stick").above(0.0),
    };
  }

  explicit StribeckFriction(const drillsim::ParameterSet& p)
      : mu_s_(p.real("static_coefficient")),
        mu_c_(p.real("coulomb_coefficient")),
        v_s_(p.real("stribeck_speed")),
        e_(p.real("stick_tolerance")) {
    if (mu_c_ > mu_s_) throw std::invalid_argument("coulomb_coefficient must not exceed static_coefficient");
  }

  double static_coefficient() const noexcept override { return mu_s_; }
  double stick_tolerance() const noexcept override { return e_; }

  void kinetic(const drillsim::FrictionRequest& r) const noexcept override {
    for (std::size_t i = 0; i < r.count; ++i) {
      const double mu_s = r.static_coefficient ? r.static_coefficient[i] : mu_s_;
      const double x = r.sliding_speed[i] / v_s_, g = std::exp(-x * x);
      r.coefficient[i] = mu_c_ + (mu_s - mu_c_) * g;
      if (r.derivative) r.derivative[i] = -2.0 * x / v_s_ * (mu_s - mu_c_) * g;
    }
  }

 private:
  double mu_s_, mu_c_, v_s_, e_;
};

DRILLSIM_EXPORT_PLUGIN(StribeckFriction, "stribeck", "1.0.0", "Gaussian Stribeck friction (third-party example)")
