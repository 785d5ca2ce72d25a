#include "newmark_step.hpp"

#include <cmath>
#include <drillsim/random_block.hpp>
#include <stdexcept>
#include <string>

#include "right_side_sweep.hpp"

namespace drillsim::at {

namespace {

banded::BandMatrix band(const Eigen::MatrixXd& dense, std::size_t half_bandwidth, const char* what) {
  const std::size_t n = static_cast<std::size_t>(dense.rows());
  const std::size_t measured = banded::measured_half_bandwidth(dense.data(), n);
  if (measured > half_bandwidth)
    throw std::invalid_argument(std::string("NewmarkStep: the ") + what + " matrix has half bandwidth " +
                                std::to_string(measured) + ", above the model's " + std::to_string(half_bandwidth));
  return banded::BandMatrix(dense.data(), n, half_bandwidth);
}

/// What the backward sweep of a block of free responses needs to finish the step (see backward_and_close).
struct CloseTerms {
  const double* g = nullptr;  // E0^-1 u with its weight dt^2/4 (null: no stiffness update)
  double g_weight = 0.0;
  const double* h = nullptr;  // E0^-1 e_t with its weight c dt/2 (null: no damping update)
  double h_weight = 0.0;
  std::size_t column = 0, dof = 0;      // c and t
  const double* capacitance = nullptr;  // S^-1, row-major 2 x 2
  double* y1 = nullptr;                 // scratch, one value per column each
  double* y2 = nullptr;
  double* transposed = nullptr;  // null: q, v in place; else [q'; v']^T, columns x 2n
};

// The block passes, one copy per instruction-set level (newmark_step_kernels.inc), picked by
// drillsim/random_block.hpp's active_simd_level() (DRILLSIM_ISA forces it).
#define DRILLSIM_ISA_KERNELS "newmark_step_kernels.inc"
#include <drillsim/isa_copies.inc>

void close_step(double* q, double* v, const double* r, double half, std::size_t size) noexcept {
  DRILLSIM_ISA_DISPATCH(close_step, q, v, r, half, size);
}

void woodbury_row(double* row, double g, double h, const double* y1, const double* y2, std::size_t columns) noexcept {
  DRILLSIM_ISA_DISPATCH(woodbury_row, row, g, h, y1, y2, columns);
}

void right_side_forward_updated(const banded::BandMatrix& damping, const banded::BandMatrix& stiffness,
                                const banded::SymmetricBandFactor& factor, const double* q, const double* v,
                                double half, double dt, const StiffnessUpdate& update,
                                const DampingUpdate& damping_update, double* r, std::size_t columns) noexcept {
  DRILLSIM_ISA_DISPATCH(right_side_forward_updated, damping, stiffness, factor, q, v, half, dt, update, damping_update,
                        r, columns);
}

void backward_and_close(const banded::SymmetricBandFactor& factor, double* q, double* v, double* r,
                        const CloseTerms& terms, double half, std::size_t columns) noexcept {
  DRILLSIM_ISA_DISPATCH(backward_and_close, factor, q, v, r, terms, half, columns);
}

}  // namespace

void mid_step(const double* q, const double* v, double half, double* w, std::size_t size) noexcept {
  DRILLSIM_ISA_DISPATCH(mid_step, q, v, half, w, size);
}

NewmarkStep::NewmarkStep(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& damping, const Eigen::MatrixXd& stiffness,
                         std::size_t half_bandwidth, double dt)
    : n_(static_cast<std::size_t>(mass.rows())), dt_(dt), damping_(damping), stiffness_(stiffness) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("NewmarkStep: dt must be > 0 and finite");
  (void)band(mass, half_bandwidth, "mass");
  damping_impulse_ = band(-dt * damping, half_bandwidth, "damping");
  stiffness_impulse_ = band(-dt * stiffness, half_bandwidth, "stiffness");
  mass_factor_ = banded::SymmetricBandFactor(mass.data(), n_, half_bandwidth);
  const Eigen::MatrixXd effective = mass + 0.5 * dt * damping + 0.25 * dt * dt * stiffness;
  (void)band(effective, half_bandwidth, "effective mass");
  effective_ = banded::SymmetricBandFactor(effective.data(), n_, half_bandwidth);
  update_solution_.assign(n_, 0.0);
}

bool NewmarkStep::set_update(const StiffnessUpdate& update, const DampingUpdate& damping) {
  update_ = update;
  damping_update_ = damping;
  std::fill(update_solution_.begin(), update_solution_.end(), 0.0);
  stiffness_weight_ = 0.0, damping_weight_ = 0.0;
  const bool stiffness = !update.entries.empty(), damped = damping.value != 0.0;
  if (stiffness && damped && damping.dof == update.column)
    throw std::invalid_argument("NewmarkStep: the damping update's DOF is the stiffness update's column");
  if (stiffness) {
    for (const auto& [row, value] : update.entries) update_solution_[row] += value;
    effective_.solve(update_solution_.data(), 1);
    stiffness_weight_ = 0.25 * dt_ * dt_;
  }
  if (damped) {
    if (damping_solution_dof_ != damping.dof) {  // E0^-1 e_t does not change from step to step
      damping_solution_.assign(n_, 0.0);
      damping_solution_[damping.dof] = 1.0;
      effective_.solve(damping_solution_.data(), 1);
      damping_solution_dof_ = damping.dof;
    }
    damping_weight_ = 0.5 * dt_ * damping.value;
  }
  if (!stiffness && !damped) return true;
  const std::size_t c = update.column, t = damping.dof;
  const double a = stiffness_weight_, b = damping_weight_;
  // S = I + V^T G with V = [e_c, e_t], G = [a g, b h]; a part that is absent keeps its identity row and column.
  const double s11 = stiffness ? 1.0 + a * update_solution_[c] : 1.0;
  const double s12 = stiffness && damped ? b * damping_solution_[c] : 0.0;
  const double s21 = stiffness && damped ? a * update_solution_[t] : 0.0;
  const double s22 = damped ? 1.0 + b * damping_solution_[t] : 1.0;
  const double determinant = s11 * s22 - s12 * s21;
  if (!(std::abs(determinant) > 1e-14) || !std::isfinite(determinant)) return false;
  capacitance_inverse_[0] = s22 / determinant, capacitance_inverse_[1] = -s12 / determinant;
  capacitance_inverse_[2] = -s21 / determinant, capacitance_inverse_[3] = s11 / determinant;
  return true;
}

void NewmarkStep::advance_transposed(const double* q, const double* v, std::size_t columns, double* out,
                                     Workspace& work) const {
  // free_response reads q and v and, given an output, writes only that.
  free_response(const_cast<double*>(q), const_cast<double*>(v), columns, out, work);
}

void NewmarkStep::free_response(double* q, double* v, std::size_t columns, double* transposed, Workspace& work) const {
  work.right_side.resize(n_ * columns);
  work.pivots.resize(2 * columns);
  double* r = work.right_side.data();
  right_side_forward_updated(damping_impulse_, stiffness_impulse_, effective_, q, v, 0.5 * dt_, dt_, update_,
                             damping_update_, r, columns);
  CloseTerms terms;
  if (stiffness_weight_ != 0.0) terms.g = update_solution_.data(), terms.g_weight = stiffness_weight_;
  if (damping_weight_ != 0.0) terms.h = damping_solution_.data(), terms.h_weight = damping_weight_;
  terms.column = update_.column, terms.dof = damping_update_.dof;
  terms.capacitance = capacitance_inverse_;
  terms.y1 = work.pivots.data(), terms.y2 = terms.y1 + columns;
  terms.transposed = transposed;
  backward_and_close(effective_, q, v, r, terms, 0.5 * dt_, columns);
}

void NewmarkStep::woodbury_coefficients(const double* z, std::size_t columns, Workspace& work) const {
  const bool stiffness = stiffness_weight_ != 0.0, damped = damping_weight_ != 0.0;
  work.pivots.resize(2 * columns);
  double* __restrict y1 = work.pivots.data();
  double* __restrict y2 = y1 + columns;
  const double* zc = z + update_.column * columns;
  const double* zt = z + damping_update_.dof * columns;
  for (std::size_t k = 0; k < columns; ++k) {
    const double first = stiffness ? zc[k] : 0.0, second = damped ? zt[k] : 0.0;
    y1[k] = capacitance_inverse_[0] * first + capacitance_inverse_[1] * second;
    y2[k] = capacitance_inverse_[2] * first + capacitance_inverse_[3] * second;
  }
}

void NewmarkStep::solve(double* x, std::size_t columns, Workspace& work) const {
  effective_.solve(x, columns);
  const bool stiffness = stiffness_weight_ != 0.0, damped = damping_weight_ != 0.0;
  if (!stiffness && !damped) return;
  // Woodbury: E_eq^-1 b = z - a g y1 - b h y2 with y = S^-1 (z_c, z_t) per column, computed before any row changes.
  woodbury_coefficients(x, columns, work);
  const double* __restrict y1 = work.pivots.data();
  const double* __restrict y2 = y1 + columns;
  for (std::size_t i = 0; i < n_; ++i) {
    const double g = stiffness ? stiffness_weight_ * update_solution_[i] : 0.0;
    const double h = damped ? damping_weight_ * damping_solution_[i] : 0.0;
    if (g == 0.0 && h == 0.0) continue;
    woodbury_row(x + i * columns, g, h, y1, y2, columns);
  }
}

void NewmarkStep::advance(double* q, double* v, std::size_t columns, const double* impulse, const double* bridge,
                          Workspace& work) const {
  const std::size_t size = n_ * columns;
  if (impulse == nullptr && bridge == nullptr) {  // a block of free responses (the covariance's columns)
    free_response(q, v, columns, nullptr, work);
    return;
  }
  work.half_step.resize(size);
  work.right_side.resize(size);
  double* __restrict w = work.half_step.data();
  double* __restrict r = work.right_side.data();
  const double half = 0.5 * dt_;
  mid_step(q, v, half, w, size);
  // r = -dt [C v + K_eq (q + dt/2 v)] (+ impulse) (- (C + dt/2 K_eq) bridge)
  damping_impulse_.multiply(v, r, columns);
  stiffness_impulse_.multiply_add(w, r, columns);
  if (!update_.entries.empty()) {
    const double* __restrict source = w + update_.column * columns;
    for (const auto& [row, value] : update_.entries) {
      double* __restrict target = r + row * columns;
      const double a = -dt_ * value;
      for (std::size_t k = 0; k < columns; ++k) target[k] += a * source[k];
    }
  }
  if (damping_update_.value != 0.0) {  // -dt c v_t at the damped DOF
    const double* __restrict source = v + damping_update_.dof * columns;
    double* __restrict target = r + damping_update_.dof * columns;
    const double a = -dt_ * damping_update_.value;
    for (std::size_t k = 0; k < columns; ++k) target[k] += a * source[k];
  }
  if (impulse != nullptr)
    for (std::size_t k = 0; k < size; ++k) r[k] += impulse[k];
  if (bridge != nullptr && columns == 1) {
    const Eigen::Map<const Eigen::VectorXd> b(bridge, static_cast<Eigen::Index>(n_));
    Eigen::Map<Eigen::VectorXd>(r, static_cast<Eigen::Index>(n_)) -= damping_ * b + half * (stiffness_ * b);
    for (const auto& [row, value] : update_.entries) r[row] -= half * value * bridge[update_.column];
    r[damping_update_.dof] -= damping_update_.value * bridge[damping_update_.dof];
  }
  solve(r, columns, work);  // r = v' - v
  close_step(q, v, r, half, size);
  if (bridge != nullptr && columns == 1)
    for (std::size_t k = 0; k < n_; ++k) q[k] += bridge[k];
}

}  // namespace drillsim::at
