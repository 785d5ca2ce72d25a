// Friction law `coulomb`: static coefficient mu1 to leave stick, constant kinetic coefficient mu2 in slip
// (seed eq 4.8, Fig 4.3; eqs 3.6, 3.7), with the stick tolerance e of eqs 4.10, 4.11.
//
// Speeds are those of the model using the law: the relative (sliding) angular speed of the bit on the rock in
// rad/s for the torsional models (chapters 3-5), or m/s for a sliding contact. e is in the same unit.
#include <drillsim/parameter_checks.hpp>
#include <drillsim/sdk.hpp>
#include <stdexcept>
#include <string>

namespace {

using drillsim::law_checks::number;

class Coulomb final : public drillsim::FrictionLaw {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("static_coefficient", "1", "mu1: coefficient that must be overcome to leave stick (eq 4.8)")
            .at_least(0.0)
            .otherwise(0.3),
        drillsim::real("kinetic_coefficient", "1", "mu2: constant coefficient in slip (eq 4.8); mu2 <= mu1")
            .at_least(0.0)
            .otherwise(0.21),
        drillsim::real("stick_tolerance", "rad/s",
                       "e: a relative speed |u| <= e counts as stick (eqs 4.10, 4.11); m/s for a sliding contact. "
                       "Default: the seed's dimensionless e = 0.003 of chapter 4 times 2 pi omega_n")
            .above(0.0)
            .otherwise(0.059),
    };
  }

  explicit Coulomb(const drillsim::ParameterSet& p)
      : static_(p.real("static_coefficient")),
        kinetic_(p.real("kinetic_coefficient")),
        tolerance_(p.real("stick_tolerance")) {
    drillsim::law_checks::enforce_ranges(schema(), p);
    // Kinetic friction above static friction would make a sliding bit stick harder than a stuck one.
    if (kinetic_ > static_)
      throw std::invalid_argument("parameter 'kinetic_coefficient' = " + number(kinetic_) +
                                  " exceeds 'static_coefficient' = " + number(static_) +
                                  " (rule: kinetic_coefficient <= static_coefficient)");
  }

  double static_coefficient() const noexcept override { return static_; }
  double stick_tolerance() const noexcept override { return tolerance_; }

  void kinetic(const drillsim::FrictionRequest& request) const noexcept override {
    for (std::size_t i = 0; i < request.count; ++i) request.coefficient[i] = kinetic_;
    if (request.derivative != nullptr)
      for (std::size_t i = 0; i < request.count; ++i) request.derivative[i] = 0.0;
  }

 private:
  double static_, kinetic_, tolerance_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(Coulomb, "coulomb", "1.0.0",
                       "Coulomb friction: static mu1 to leave stick, constant kinetic mu2 in slip (eq 4.8)")
