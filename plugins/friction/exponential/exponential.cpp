// Friction law `exponential`: velocity weakening from the static to the Coulomb coefficient,
//   mu(v) = mu_c + (mu_s - mu_c) exp(-gamma |v|)      (seed eq 3.8; eq 5.11 with u_s, u_k, gamma_b),
// with the stick tolerance e of eqs 4.10, 4.11. A per-point static coefficient in the request (a random mu1)
// replaces mu_s in the kinetic branch too, so the law stays continuous at v = 0 for every sample.
//
// Speeds are those of the model using the law: the relative angular speed of the bit on the rock in rad/s for
// the torsional models (gamma then in s/rad), or m/s for a sliding contact (gamma in s/m).
// gamma_b is not stated in chapter 3; the default 1 s/rad is chapter 5's value (section 5.5).
#include <cmath>
#include <drillsim/parameter_checks.hpp>
#include <drillsim/sdk.hpp>
#include <stdexcept>
#include <string>

namespace {

using drillsim::law_checks::number;

class Exponential final : public drillsim::FrictionLaw {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("static_coefficient", "1", "mu_s (mu1): coefficient to leave stick and limit at v = 0")
            .at_least(0.0)
            .otherwise(0.3),
        drillsim::real("coulomb_coefficient", "1", "mu_c (mu_cb, u_k): limit at large sliding speed; mu_c <= mu_s")
            .at_least(0.0)
            .otherwise(0.21),
        drillsim::real("decay", "s/rad", "gamma_b: rate of the velocity weakening (eq 3.8); s/m for a sliding contact")
            .at_least(0.0)
            .otherwise(1.0),
        drillsim::real("stick_tolerance", "rad/s",
                       "e: a relative speed |u| <= e counts as stick (eqs 4.10, 4.11); m/s for a sliding contact")
            .above(0.0)
            .otherwise(0.059),
    };
  }

  explicit Exponential(const drillsim::ParameterSet& p)
      : static_(p.real("static_coefficient")),
        coulomb_(p.real("coulomb_coefficient")),
        decay_(p.real("decay")),
        tolerance_(p.real("stick_tolerance")),
        finite_decay_(std::isfinite(decay_)) {
    drillsim::law_checks::enforce_ranges(schema(), p);
    if (coulomb_ > static_)
      throw std::invalid_argument("parameter 'coulomb_coefficient' = " + number(coulomb_) +
                                  " exceeds 'static_coefficient' = " + number(static_) +
                                  " (rule: coulomb_coefficient <= static_coefficient)");
  }

  double static_coefficient() const noexcept override { return static_; }
  double stick_tolerance() const noexcept override { return tolerance_; }

  void kinetic(const drillsim::FrictionRequest& request) const noexcept override {
    for (std::size_t i = 0; i < request.count; ++i) {
      const double mu_s = request.static_coefficient != nullptr ? request.static_coefficient[i] : static_;
      // At v = 0 (a sticking bit's request) exp(-gamma 0) = 1 exactly: skip the libm call, same bits.
      const double speed = std::abs(request.sliding_speed[i]);
      const double decay = speed == 0.0 && finite_decay_ ? 1.0 : std::exp(-decay_ * speed);
      const double weakening = (mu_s - coulomb_) * decay;
      request.coefficient[i] = coulomb_ + weakening;
      if (request.derivative != nullptr) request.derivative[i] = -decay_ * weakening;
    }
  }

 private:
  double static_, coulomb_, decay_, tolerance_;
  bool finite_decay_;  // gamma 0 = 0 (an infinite gamma gives NaN there, as the libm call would)
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(Exponential, "exponential", "1.0.0",
                       "velocity-weakening friction mu_c + (mu_s - mu_c) exp(-gamma |v|) (eqs 3.8, 5.11)")
