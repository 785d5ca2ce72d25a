// The average-acceleration (gamma = delta = 1/2) Newmark step of Bernard and Fleury's stochastic Newmark scheme
// (seed eqs 5.33, 5.34) for M q'' + C q' + K_eq q = F + B W(t), written in the unknown v' so that one band solve
// with the effective mass E = M + dt/2 C + dt^2/4 K_eq advances a whole block of states:
//   E (v' - v) = -dt [C v + K_eq (q + dt/2 v)] + dt/2 (F_n + F_n+1) + sqrt(dt) B N           (eq 5.33)
//   q' = q + dt/2 (v + v') + M^-1 B dt sqrt(dt) / sqrt(12) P                                  (eq 5.34)
// (substitute eq 5.34 into eq 5.33; the seed's block matrices A1, A2, A3 of eqs 5.38-5.40 are this map).
//
// Statistical linearisation changes only the column of K at the bit's axial DOF (eqs 5.22-5.29: the bit's
// WOB and TOB depend on its axial displacement), so K_eq = K + u e_c^T is a rank-one update, and, where the
// friction law's torque changes with the bit speed, the damping at the bit's torsional DOF, C_eq = C + c e_t e_t^T
// (d TOB / d omega; our addition to the seed, docs/axial-torsional.md). E_eq^-1 comes from the fixed
// factorisation of E0 = M + dt/2 C + dt^2/4 K by Sherman-Morrison-Woodbury (rank one or two), with no new
// factorisation per step (issue 6, performance).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <drillsim/banded.hpp>
#include <utility>
#include <vector>

namespace drillsim::at {

/// Sparse column update: K_eq = K + u e_column^T with u = {(row, value)}.
struct StiffnessUpdate {
  std::size_t column = 0;
  std::vector<std::pair<std::size_t, double>> entries;
};

/// Diagonal damping update: C_eq = C + value e_dof e_dof^T (value 0: none).
struct DampingUpdate {
  std::size_t dof = 0;
  double value = 0.0;
};

/// w = q + dt/2 v over `size` values: the mid-step displacement the stiffness impulse acts on (eq 5.33). Cloned per
/// instruction set (AVX-512F, AVX2, baseline) without contraction: every clone gives the same bits.
void mid_step(const double* q, const double* v, double half, double* w, std::size_t size) noexcept;

class NewmarkStep {
 public:
  /// Throws std::invalid_argument if M or E0 is not positive definite, dt <= 0, or a matrix has entries outside
  /// `half_bandwidth`.
  NewmarkStep(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& damping, const Eigen::MatrixXd& stiffness,
              std::size_t half_bandwidth, double dt);

  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  [[nodiscard]] double dt() const noexcept { return dt_; }
  /// -dt C and -dt K as band matrices (the products of eq 5.33's right side), and the dense C, K.
  [[nodiscard]] const banded::BandMatrix& damping_impulse() const noexcept { return damping_impulse_; }
  [[nodiscard]] const banded::BandMatrix& stiffness_impulse() const noexcept { return stiffness_impulse_; }
  [[nodiscard]] const Eigen::MatrixXd& damping() const noexcept { return damping_; }
  [[nodiscard]] const Eigen::MatrixXd& stiffness() const noexcept { return stiffness_; }
  [[nodiscard]] const banded::SymmetricBandFactor& effective_mass() const noexcept { return effective_; }  // E0
  [[nodiscard]] const banded::SymmetricBandFactor& mass_factor() const noexcept { return mass_factor_; }

  /// K_eq = K + u e_c^T and C_eq = C + c e_t e_t^T; returns false if E_eq is singular (the Woodbury capacitance
  /// matrix, 1 + dt^2/4 e_c^T E0^-1 u for the stiffness alone, is zero to rounding). The damping DOF must differ
  /// from the stiffness column when both are set.
  bool set_update(const StiffnessUpdate& update, const DampingUpdate& damping = {});
  [[nodiscard]] const StiffnessUpdate& update() const noexcept { return update_; }
  [[nodiscard]] const DampingUpdate& damping_update() const noexcept { return damping_update_; }

  /// Scratch for advance() and solve(): resized on demand.
  struct Workspace {
    std::vector<double> half_step, right_side, factor, pivots;
  };

  /// Solves E_eq X = B in place (n x columns, row-major).
  void solve(double* x, std::size_t columns, Workspace& work) const;
  /// One step of a block of states (q, v: n x columns row-major, updated in place). `impulse` (n x columns, or
  /// null) is dt/2 (F_n + F_n+1) plus any noise impulse, added to the right side of eq 5.33; `bridge` (n values,
  /// or null; one column only) is the displacement term M^-1 B dt sqrt(dt)/sqrt(12) P of eq 5.34.
  void advance(double* q, double* v, std::size_t columns, const double* impulse, const double* bridge,
               Workspace& work) const;

  /// The same step for a block of free responses (no impulse, no bridge) with q, v unchanged and the result
  /// written transposed: out (columns x 2n, row-major) gets [q'; v']^T, so that the covariance's A1 P comes out
  /// as (A1 P)^T without a separate transpose. q, v must not overlap out.
  void advance_transposed(const double* q, const double* v, std::size_t columns, double* out, Workspace& work) const;

 private:
  /// advance() without impulse or bridge: the right side and forward sweep in one pass, then the backward sweep,
  /// the Woodbury rows and the close in another; q, v in place (transposed null) or the result into transposed.
  void free_response(double* q, double* v, std::size_t columns, double* transposed, Workspace& work) const;
  /// y = S^-1 (z_c, z_t) per column into work.pivots (y1, then y2): the Woodbury correction's coefficients, from
  /// z = E0^-1 b before any row is corrected.
  void woodbury_coefficients(const double* z, std::size_t columns, Workspace& work) const;

  std::size_t n_ = 0;
  double dt_ = 0.0;
  Eigen::MatrixXd damping_, stiffness_;
  banded::BandMatrix damping_impulse_, stiffness_impulse_;
  banded::SymmetricBandFactor effective_, mass_factor_;
  StiffnessUpdate update_;
  DampingUpdate damping_update_;
  std::vector<double> update_solution_;   // g = E0^-1 u
  std::vector<double> damping_solution_;  // h = E0^-1 e_t, for the damping DOF t it was computed for
  std::size_t damping_solution_dof_ = static_cast<std::size_t>(-1);
  // The Woodbury correction E_eq^-1 b = z - a g y1 - b h y2, y = S^-1 (z_c, z_t), z = E0^-1 b, a = dt^2/4,
  // b = c dt/2, S = [[1 + a g_c, b h_c], [a g_t, 1 + b h_t]]: S^-1 row-major, and a, b.
  double stiffness_weight_ = 0.0, damping_weight_ = 0.0;
  double capacitance_inverse_[4] = {0.0, 0.0, 0.0, 0.0};
};

}  // namespace drillsim::at
