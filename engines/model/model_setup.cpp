#include "engines/model/model_setup.hpp"

#include <algorithm>
#include <cmath>

namespace drillsim::model_mc {

bool set_up_model(StudyContext& context, ConfigReport& report, const SetupNeeds& needs, double dt, ModelSetup& out) {
  auto* model = context.get<ElementModel>("model");
  auto* excitation = context.get<RandomInput>("excitation");
  const auto* friction = needs.friction ? context.get<FrictionLaw>("friction") : nullptr;
  if (!require_dof_roles(report, *model, {dof_roles::excitation}, "the [excitation] force")) return false;
  if (!needs.response_role.empty() && model->dof(needs.response_role) < 0) {
    report.error("response_dof", "the model has no DOF of role '" + needs.response_role +
                                     "' (its roles: " + dof_role_list(*model) + ")");
    return false;
  }
  const auto* bit_rock = needs.bit_rock ? context.get<BitRockLaw>("bit_rock") : nullptr;
  if (needs.bit_rock && bit_rock == nullptr)
    for (const ContactPoint& contact : model->contacts())
      if (contact.law == ContactPoint::Law::bit_rock) {
        report.error_at(
            "model", "plugin",
            "this model has a bit-rock contact at DOF " + std::to_string(contact.dof) +
                " and the config has no [bit_rock] table (e.g. plugin = \"harmonic_cutting\"; the chapter-4 "
                "solvers `stick_slip_monte_carlo` and `path_integration` run the same model)");
        return false;
      }
  const Status built = make_system(*model, friction, out.system, bit_rock);
  if (!built) {
    report.failed("model", built);
    return false;
  }
  // A fixed-ground model turning at a top speed needs a drive that carries it: without one the string would stand
  // still, a silent wrong answer. torsional_bar's frame = "real" with a prescribed top is that case: its moving clamped
  // top loads the free DOFs with C Omega 1 + K 1 Omega t, which its chapter solver adds and the contract (static_load,
  // drives) cannot state.
  const OperatingPoint point = model->operating_point();
  if (point.frame == OperatingPoint::Frame::fixed_ground && point.top_speed > 0.0 && model->drives().empty()) {
    report.error_at(
        "model", "plugin",
        "this model turns its top at " + std::to_string(point.top_speed) +
            " rad/s in the fixed-ground frame but declares no boundary drive that carries it (torsional_bar "
            "frame = \"real\": the prescribed top's load C Omega 1 + K 1 Omega t is outside the model "
            "contract); write frame = \"seed\" (the same relative motion) or top_drive = \"controller\"");
    return false;
  }
  if (!needs.controller) {
    const Status uncontrolled = require_no_controller(out.system, needs.solver);
    if (!uncontrolled) {
      report.failed("model", uncontrolled);
      return false;
    }
  }
  out.response = needs.response_role.empty() ? 0 : static_cast<std::size_t>(model->dof(needs.response_role));
  out.unit = coordinate_unit(*model, out.response);
  const auto& driven = out.system.driven_dofs;
  if (!needs.response_role.empty() && std::find(driven.begin(), driven.end(), out.response) != driven.end())
    report.error("response_dof", "'" + needs.response_role + "' is driven at a prescribed speed: nothing to estimate");
  out.spectral_density = white_noise_density(*excitation, dt);
  out.noise_mean = excitation->mean(dt);
  if (needs.white_noise && !std::isfinite(out.spectral_density)) {
    report.error_at("excitation", "plugin", needs.solver + " needs white noise (variance ~ 1/dt)");
    return false;
  }
  return true;
}

void set_up_reference(ConfigReport& report, const std::string& reference, ModelSetup& out) {
  if (reference == "none") return;
  if (!std::isfinite(out.spectral_density))
    return report.error("reference", "\"" + reference + "\" needs a white-noise excitation (e.g. white_noise)");
  const double S0 = out.spectral_density;
  const Status made = reference == "fokker_planck"
                          ? fokker_planck_reference(out.system, S0, out.noise_mean, out.reference)
                          : lyapunov_reference(out.system, out.response, S0, out.noise_mean, out.reference);
  if (!made) report.error("reference", "\"" + reference + "\" does not apply: " + made.message());
  out.has_reference = static_cast<bool>(made);
  if (made && reference == "fokker_planck" && out.response != 0)
    report.error("response_dof", "the Fokker-Planck reference is for the model's one DOF");
}

}  // namespace drillsim::model_mc
