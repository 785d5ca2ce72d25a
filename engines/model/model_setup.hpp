// The set-up every solver over the model contract does before its first step, written once (monte_carlo,
// gaussian_closure, stationary_path_integration, linear_covariance): the wiring of its slots (model, excitation,
// friction) to the model's DOF roles, the system the engines step (make_system), the response DOF and its unit,
// the white-noise density S0 of the excitation, and the exact stationary reference a benchmark compares with. Each
// rule it breaks goes to the ConfigReport at the key that caused it, so `drillsim check` refuses it with file:line
// and `run` refuses it before any sample (the solver's validate() and run() share it through ContractSolver).
#pragma once

#include <cstddef>
#include <drillsim/sdk.hpp>
#include <exception>
#include <limits>
#include <string>

#include "engines/model/model_system.hpp"
#include "engines/model/stationary_reference.hpp"

namespace drillsim::model_mc {

/// What a solver needs of its slots.
struct SetupNeeds {
  std::string solver = {};         // its plugin name, for messages
  std::string response_role = {};  // DOF role whose moments it reports; "" for DOF 0 (one-DOF solvers)
  bool white_noise = true;         // the excitation must be white noise (S0 defined)
  bool controller = false;         // a top driven by a [controller] is accepted (monte_carlo only)
  bool friction = true;            // the optional [friction] slot is read (a contact's law)
  bool bit_rock = false;           // the optional [bit_rock] slot is read (a bit-rock contact's law: monte_carlo)
};

/// The result of the shared set-up; a solver's own Setup derives from it for its extra state.
struct ModelSetup {
  ModelSystem system = {};
  std::size_t response = 0;  // index of the response DOF
  std::string unit = {};     // its coordinate's unit as a key suffix (coordinate_unit)
  double spectral_density = std::numeric_limits<double>::quiet_NaN();  // S0 of white noise, NaN otherwise
  double noise_mean = 0.0;                                             // the excitation's mean at dt, N or N m
  bool has_reference = false;
  StationaryReference reference = {};
};

/// Reads the slots and assembles the system. Returns false when a rule is broken that leaves nothing further to
/// check (the error is in `report`); true otherwise (later errors may still be in `report`).
bool set_up_model(StudyContext& context, ConfigReport& report, const SetupNeeds& needs, double dt, ModelSetup& out);

/// The exact stationary reference named by the solver's `reference` key ("none", "fokker_planck", "lyapunov") into
/// out.reference / out.has_reference; an error at `reference` where it does not apply.
void set_up_reference(ConfigReport& report, const std::string& reference, ModelSetup& out);

/// validate() and run() of a contract solver face from its one rule function: Face has a `Setup` type,
/// `check_rules(context, report, setup)` that fills it (the rules `check` reports) and `run_checked(context,
/// setup)` that runs once no rule is broken. Exceptions become a failed Status (the plugin ABI is noexcept).
template <class Face>
class ContractSolver : public Solver {
 public:
  Status validate(StudyContext& context, ConfigReport& report) noexcept final {
    try {
      typename Face::Setup setup;
      face().check_rules(context, report, setup);
      return Status::ok();
    } catch (const std::exception& error) {
      return Status::failure(error.what());
    }
  }

  Status run(StudyContext& context) noexcept final {
    try {
      RunReport report(context);
      typename Face::Setup setup;
      face().check_rules(context, report, setup);
      DRILLSIM_TRY(report.status());
      return face().run_checked(context, setup);
    } catch (const std::exception& error) {
      return Status::failure(error.what());
    }
  }

 private:
  Face& face() noexcept { return static_cast<Face&>(*this); }
};

}  // namespace drillsim::model_mc
