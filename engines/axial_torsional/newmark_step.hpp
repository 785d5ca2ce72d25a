// The average-acceleration (gamma = delta = 1/2) Newmark step of Bernard and Fleury's stochastic Newmark scheme
// (seed eqs 5.33, 5.34) for M q'' + C q' + K_eq q = F + B W(t), written in the unknown v' so that one band solve
// with the effective mass E = M + dt/2 C + dt^2/4 K_eq advances a whole block of states:
//   E (v' - v) = -dt [C v + K_eq (q + dt/2 v)] + dt/2 (F_n + F_n+1) + sqrt(dt) B N           (eq 5.33)
//   q' = q + dt/2 (v + v') + M^-1 B dt sqrt(dt) / sqrt(12) P                                  (eq 5.34)
// (substitute eq 5.34 into eq 5.33; the seed's block matrices A1, A2, A3 of eqs 5.38-5.40 are this map).
//
// Statistical linearisation changes only the column of K at the bit's axial DOF (eqs 5.22-5.29: the bit's
// WOB and TOB depend on its axial displacement only), so K_eq = K + u e_c^T is a rank-one update: E_eq^-1 comes
// from the fixed factorisation of E0 = M + dt/2 C + dt^2/4 K by Sherman-Morrison, with no new factorisation per
// step (issue 6, performance).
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

  /// K_eq = K + u e_c^T; returns false if E_eq is singular (1 + dt^2/4 e_c^T E0^-1 u = 0).
  bool set_update(const StiffnessUpdate& update);
  [[nodiscard]] const StiffnessUpdate& update() const noexcept { return update_; }

  /// Solves E_eq X = B in place (n x columns, row-major).
  void solve(double* x, std::size_t columns) const noexcept;

  /// Scratch for advance(): resized on demand.
  struct Workspace {
    std::vector<double> half_step, right_side, factor;
  };
  /// One step of a block of states (q, v: n x columns row-major, updated in place). `impulse` (n x columns, or
  /// null) is dt/2 (F_n + F_n+1) plus any noise impulse, added to the right side of eq 5.33; `bridge` (n values,
  /// or null; one column only) is the displacement term M^-1 B dt sqrt(dt)/sqrt(12) P of eq 5.34.
  void advance(double* q, double* v, std::size_t columns, const double* impulse, const double* bridge,
               Workspace& work) const;

 private:
  std::size_t n_ = 0;
  double dt_ = 0.0;
  Eigen::MatrixXd damping_, stiffness_;
  banded::BandMatrix damping_impulse_, stiffness_impulse_;
  banded::SymmetricBandFactor effective_, mass_factor_;
  StiffnessUpdate update_;
  std::vector<double> update_solution_;  // g = E0^-1 u
  double update_scale_ = 0.0;            // (dt^2/4) / (1 + dt^2/4 g_c)
};

}  // namespace drillsim::at
