#include "newmark_step.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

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

}  // namespace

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

bool NewmarkStep::set_update(const StiffnessUpdate& update) {
  update_ = update;
  std::fill(update_solution_.begin(), update_solution_.end(), 0.0);
  update_scale_ = 0.0;
  if (update.entries.empty()) return true;
  for (const auto& [row, value] : update.entries) update_solution_[row] += value;
  effective_.solve(update_solution_.data(), 1);
  const double quarter = 0.25 * dt_ * dt_;
  const double denominator = 1.0 + quarter * update_solution_[update.column];
  if (!(std::abs(denominator) > 1e-14) || !std::isfinite(denominator)) return false;
  update_scale_ = quarter / denominator;
  return true;
}

void NewmarkStep::solve(double* x, std::size_t columns) const noexcept {
  effective_.solve(x, columns);
  if (update_scale_ == 0.0) return;
  // Sherman-Morrison: E_eq^-1 b = z - g (dt^2/4) z_c / (1 + dt^2/4 g_c), z = E0^-1 b. Rows are visited from the
  // last to the pivot row's so the pivot row is read before it changes.
  const std::size_t c = update_.column;
  double* __restrict pivot_row = x + c * columns;
  for (std::size_t i = 0; i < n_; ++i) {
    if (i == c) continue;
    const double g = update_solution_[i] * update_scale_;
    if (g == 0.0) continue;
    double* __restrict row = x + i * columns;
    for (std::size_t k = 0; k < columns; ++k) row[k] -= g * pivot_row[k];
  }
  const double scale = 1.0 - update_solution_[c] * update_scale_;
  for (std::size_t k = 0; k < columns; ++k) pivot_row[k] *= scale;
}

void NewmarkStep::advance(double* q, double* v, std::size_t columns, const double* impulse, const double* bridge,
                          Workspace& work) const {
  const std::size_t size = n_ * columns;
  work.half_step.resize(size);
  work.right_side.resize(size);
  double* __restrict w = work.half_step.data();
  double* __restrict r = work.right_side.data();
  const double half = 0.5 * dt_;
  for (std::size_t k = 0; k < size; ++k) w[k] = q[k] + half * v[k];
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
  if (impulse != nullptr)
    for (std::size_t k = 0; k < size; ++k) r[k] += impulse[k];
  if (bridge != nullptr && columns == 1) {
    const Eigen::Map<const Eigen::VectorXd> b(bridge, static_cast<Eigen::Index>(n_));
    Eigen::Map<Eigen::VectorXd>(r, static_cast<Eigen::Index>(n_)) -= damping_ * b + half * (stiffness_ * b);
    for (const auto& [row, value] : update_.entries) r[row] -= half * value * bridge[update_.column];
  }
  solve(r, columns);  // r = v' - v
  for (std::size_t k = 0; k < size; ++k) {
    q[k] += half * (2.0 * v[k] + r[k]);
    v[k] += r[k];
  }
  if (bridge != nullptr && columns == 1)
    for (std::size_t k = 0; k < n_; ++k) q[k] += bridge[k];
}

}  // namespace drillsim::at
