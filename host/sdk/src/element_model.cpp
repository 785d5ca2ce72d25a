// Defaults of the model contract (ElementModel, SDK ABI 4) and the shared DOF-role check of the solvers.
#include "drillsim/element_model.hpp"

#include <algorithm>

#include "drillsim/solver.hpp"

namespace drillsim {

std::vector<DofInfo> ElementModel::dofs() const {
  std::vector<DofInfo> out(dof_count());
  for (std::size_t i = 0; i < out.size(); ++i) out[i].name = "q" + std::to_string(i);
  for (const char* role : dof_roles::standard) {
    const std::ptrdiff_t i = dof(role);
    if (i >= 0 && static_cast<std::size_t>(i) < out.size()) out[static_cast<std::size_t>(i)].roles.emplace_back(role);
  }
  return out;
}

Status ElementModel::nonlinear_force(const ForceBlock& block) const noexcept {
  const std::size_t n = dof_count(), values = n * block.samples;
  std::fill(block.force, block.force + values, 0.0);
  if (block.displacement_jacobian != nullptr)
    std::fill(block.displacement_jacobian, block.displacement_jacobian + n * values, 0.0);
  if (block.velocity_jacobian != nullptr) std::fill(block.velocity_jacobian, block.velocity_jacobian + n * values, 0.0);
  return Status::ok();
}

std::string dof_role_list(const ElementModel& model) {
  std::vector<std::string> roles;
  for (const DofInfo& info : model.dofs())
    for (const std::string& role : info.roles)
      if (std::find(roles.begin(), roles.end(), role) == roles.end()) roles.push_back(role);
  std::string out;
  for (const std::string& role : roles) out += (out.empty() ? "" : ", ") + role;
  return out.empty() ? "none" : out;
}

bool require_dof_roles(ConfigReport& report, const ElementModel& model, const std::vector<std::string>& roles,
                       const std::string& needed_by, const std::string& table) {
  bool all = true;
  for (const std::string& role : roles) {
    if (model.dof(role) >= 0) continue;
    all = false;
    report.error_at(table, "plugin",
                    "this model has no DOF of role '" + role + "', which " + needed_by +
                        " needs (the model's roles: " + dof_role_list(model) + ")");
  }
  return all;
}

}  // namespace drillsim
