// Drag model `soft_string`: Johancsik's discrete soft-string torque and drag model in 3-D (seed 6.4.1);
// the equations are in soft_string_kernel.hpp.
#include <drillsim/sdk.hpp>
#include <string>

#include "soft_string_kernel.hpp"

namespace {

class SoftString final : public drillsim::DragModel {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::choice("weight_term", {"arc_tvd", "average_inclination"},
                         "axial weight of an element: w times its exact TVD change (arc_tvd), or the seed's "
                         "w l cos(mean inclination) (eq 6.2)")
            .otherwise(std::string("arc_tvd")),
        drillsim::choice("normal_force_tension", {"lower_end", "element_mean"},
                         "force in the normal-force term: at the element's lower end, F_{i-1} (seed eq 6.3), or the "
                         "element's mean force (solved by fixed point; second-order in the element length)")
            .otherwise(std::string("lower_end")),
    };
  }

  explicit SoftString(const drillsim::ParameterSet& p) {
    options_.weight_term = p.text("weight_term") == "average_inclination"
                               ? drillsim::drag::WeightTerm::average_inclination
                               : drillsim::drag::WeightTerm::arc_tvd;
    options_.normal_force_tension = p.text("normal_force_tension") == "element_mean"
                                        ? drillsim::drag::NormalForceTension::element_mean
                                        : drillsim::drag::NormalForceTension::lower_end;
  }

  drillsim::Status evaluate(const drillsim::DragRequest& request) const noexcept override {
    return drillsim::drag::evaluate_soft_string(request, options_);
  }

 private:
  drillsim::drag::SoftStringOptions options_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(SoftString, "soft_string", "1.0.0",
                       "Johancsik's discrete soft-string torque and drag model with the 3-D normal force")
