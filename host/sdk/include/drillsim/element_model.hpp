// Plugin kind: structural model of the drillstring (single DOF, torsional bar, axial-torsional bar, ...).
//
// The model contract (SDK ABI 4; docs/plugins.md, "Write an element model"):
//   M q'' + C q' + K q + f(q, q', t) = b + drives + contact forces + excitation     (second-order models)
//   M w'       + C w   + f(w, t)     = b + drives + contact forces + excitation     (first-order models)
// where q are the DOFs (SI: m or rad; w are rates, m/s or rad/s, for a first-order model, whose K is zero),
// M, C, K the linear part, f an optional nonlinear internal force, b the static load, the drives the boundary
// conditions the model declares (a prescribed speed, an applied torque), the contact forces those of the
// friction or bit-rock laws wired to the DOFs the model names, and the excitation the random input at the DOF
// of role `excitation`.
//
// Matrices are assembled once, before the time loop, so they are exchanged dense (column-major, n x n)
// through caller-owned buffers; solvers read `half_bandwidth()` and switch to banded storage for the
// hot loop. Constrained DOFs (e.g. a clamped top) are already removed; a DOF driven at a prescribed speed stays
// (its equation is then replaced by the drive).
//
// The nonlinear force is evaluated for a block of samples in structure-of-arrays layout (DOF i of sample s at
// [i * samples + s]), the layout of the integrators, so a Monte Carlo solver makes one virtual call per step for
// the whole block.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "drillsim/plugin.hpp"

namespace drillsim {

class ConfigReport;

/// A derived quantity a model reports (e.g. {"J_kg_m2", 137.86}); the key carries its SI unit suffix. For
/// summary.json only: solvers read the typed operating_point() instead.
using NamedValue = std::pair<std::string, double>;

/// DOF roles the solvers look for (a model may give a DOF several roles, and use others of its own).
namespace dof_roles {
inline constexpr const char* bit_torsional = "bit_torsional";  // rotation of the bit (rad), rate rad/s
inline constexpr const char* bit_axial = "bit_axial";          // axial displacement of the bit (m), rate m/s
inline constexpr const char* top = "top";                      // the top of the string (rotary table, top drive)
inline constexpr const char* excitation = "excitation";        // where the random force acts
inline constexpr const char* response = "response";            // the DOF whose statistics a solver reports
/// The roles the default ElementModel::dofs() probes through dof().
inline constexpr const char* standard[] = {bit_torsional, bit_axial, top, excitation, response};
}  // namespace dof_roles

/// One DOF: its name, the SI unit of its coordinate (for a first-order model: of its rate) and its roles.
struct DofInfo {
  std::string name = {};
  std::string unit = {};
  std::vector<std::string> roles = {};
};

/// Second-order (q, q') or first-order (w only: a rigid rotor whose state is its speed, the friction equation).
enum class ModelOrder : std::uint8_t { second = 2, first = 1 };

/// A boundary condition on one DOF. A prescribed speed replaces that DOF's equation: the solver holds
/// q' = value (rad/s or m/s) and the DOF's coordinate follows as value * t. An applied force (N, or N m on a
/// rotation) is added to the right-hand side of that DOF, constant in time. A controller torque is a torque the
/// solver's [controller] sets each step (value: the set speed, rad/s); a solver that has no controller refuses a
/// model that declares one, so a top drive left without its controller never runs as a free top.
struct BoundaryDrive {
  enum class Kind : std::uint8_t { prescribed_speed, applied_force, controller_torque };
  Kind kind = Kind::applied_force;
  std::size_t dof = 0;
  double value = 0.0;
};

/// A DOF that carries a friction contact or a bit-rock law, named by the solver slot that wires the law.
/// The contact force on the DOF is -normal_force * lever_arm * mu(|u|) sgn(u), with u = q' - ground_speed the
/// sliding speed (the friction law receives |u|: speeds are magnitudes). In stick (|u| below the law's
/// tolerance) the contact holds any force up to normal_force * lever_arm * mu_s: that reaction is the
/// solver's, not the law's.
struct ContactPoint {
  enum class Law : std::uint8_t { friction, bit_rock };
  Law law = Law::friction;
  std::size_t dof = 0;
  std::string slot = "friction";  // the config table of the law: [friction], [bit_rock]
  double normal_force = 0.0;      // N: the normal load of the contact (the weight on bit for a bit)
  double lever_arm = 1.0;         // m for a rotation (the bit radius), 1 for a sliding contact
  double ground_speed = 0.0;      // rad/s or m/s: the speed of the surface the DOF slides on
};

/// The operating point a solver needs to build its non-dimensional groups and frames. NaN: the model has none.
struct OperatingPoint {
  static constexpr double none = std::numeric_limits<double>::quiet_NaN();
  /// Reference frame of the rotations: the seed's (top fixed, rock turning at top_speed: q is the rotation
  /// relative to the top) or the real one (rock fixed, top driven at top_speed).
  enum class Frame : std::uint8_t { unspecified, rotating_ground, fixed_ground };
  double top_speed = none;       // rad/s, the rotary speed imposed at the top (a magnitude)
  double weight_on_bit = none;   // N, the static weight on bit
  double normal_force = none;    // N, the normal load of a friction contact other than the bit
  double applied_torque = none;  // N m (or N), a constant applied drive
  double time_scale = none;      // s, the model's own time unit (1 / omega_n for an oscillator)
  Frame frame = Frame::unspecified;
};

/// A block of samples for the nonlinear internal force, structure of arrays: DOF i of sample s at
/// [i * samples + s]. Jacobians (optional outputs, null when not wanted): d f_i / d q_j and d f_i / d q'_j at
/// [(i * n + j) * samples + s]. For a first-order model `displacement` is null and `velocity` holds w;
/// displacement_jacobian is then not requested.
struct ForceBlock {
  std::size_t samples = 0;
  double time = 0.0;                        // s
  const double* displacement = nullptr;     // n x samples
  const double* velocity = nullptr;         // n x samples
  double* force = nullptr;                  // out, n x samples: f(q, q', t), on the left-hand side
  double* displacement_jacobian = nullptr;  // out, optional, n x n x samples
  double* velocity_jacobian = nullptr;      // out, optional, n x n x samples
};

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

  /// Index of a DOF with this role ("bit_torsional", "bit_axial", "excitation", ...), or -1 if the model has none.
  [[nodiscard]] virtual std::ptrdiff_t dof(const std::string& role) const noexcept = 0;

  /// Every DOF with its name, unit and roles. The default names them q0, q1, ... without a unit and takes the
  /// roles of dof_roles::standard that dof() answers.
  [[nodiscard]] virtual std::vector<DofInfo> dofs() const;

  [[nodiscard]] virtual ModelOrder order() const noexcept { return ModelOrder::second; }

  /// Whether nonlinear_force() adds anything (the default: a linear model).
  [[nodiscard]] virtual bool has_nonlinear_force() const noexcept { return false; }
  /// f(q, q', t) and its Jacobians for a block of samples; the default writes zeros (a linear model).
  virtual Status nonlinear_force(const ForceBlock& block) const noexcept;

  /// Boundary drives (prescribed speeds, applied forces); the default has none.
  [[nodiscard]] virtual std::vector<BoundaryDrive> drives() const { return {}; }
  /// DOFs carrying a friction contact or a bit-rock law; the default has none.
  [[nodiscard]] virtual std::vector<ContactPoint> contacts() const { return {}; }

  /// Typed operating point for solvers; the default has none (all NaN).
  [[nodiscard]] virtual OperatingPoint operating_point() const noexcept { return {}; }

  /// Derived parameters for summary.json (J, K, omega_n, C, dimensionless groups, ...).
  [[nodiscard]] virtual std::vector<NamedValue> derived_quantities() const { return {}; }
};

/// The one check every solver runs for the DOF roles it needs: for each role the model lacks, an error at the
/// model table's `plugin` key (file:line in `drillsim check`, exit 2) naming the role, what needs it, and the
/// roles the model has. Returns true when every role is present.
bool require_dof_roles(ConfigReport& report, const ElementModel& model, const std::vector<std::string>& roles,
                       const std::string& needed_by, const std::string& table = "model");

/// Roles of the model's DOFs, comma separated ("bit_torsional, excitation, response"), for messages.
[[nodiscard]] std::string dof_role_list(const ElementModel& model);

}  // namespace drillsim
