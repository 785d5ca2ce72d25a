// Plugin kind: structural model of the drillstring (single DOF, torsional bar, axial-torsional bar, ...).
//
// Matrices are assembled once, before the time loop, so they are exchanged dense (column-major, n x n)
// through caller-owned buffers; solvers read `half_bandwidth()` and switch to banded storage for the
// hot loop. Constrained DOFs (e.g. a clamped or driven top) are already removed.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "drillsim/plugin.hpp"

namespace drillsim {

/// A derived quantity a model reports (e.g. {"J_kg_m2", 137.86}); the key carries its SI unit suffix.
using NamedValue = std::pair<std::string, double>;

class ElementModel : public Plugin {
 public:
  static constexpr PluginKind kind = PluginKind::element_model;
  ~ElementModel() override;

  [[nodiscard]] virtual std::size_t dof_count() const noexcept = 0;
  /// Largest |i - j| with a non-zero entry in M, C or K.
  [[nodiscard]] virtual std::size_t half_bandwidth() const noexcept = 0;

  /// Mass, damping and stiffness, each dof_count() x dof_count(), column-major, SI.
  virtual Status assemble(double* mass, double* damping, double* stiffness) const noexcept = 0;

  /// Constant generalised force (body loads such as buoyant weight, hook load); dof_count() entries.
  virtual Status static_load(double* force) const noexcept;

  /// Index of a named DOF ("bit_torsional", "bit_axial", "excitation", ...), or -1 if the model has none.
  [[nodiscard]] virtual std::ptrdiff_t dof(const std::string& role) const noexcept = 0;

  /// Derived parameters for summary.json (J, K, omega_n, C, dimensionless groups, ...).
  [[nodiscard]] virtual std::vector<NamedValue> derived_quantities() const { return {}; }
};

}  // namespace drillsim
