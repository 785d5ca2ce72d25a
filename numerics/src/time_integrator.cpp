// Time-integrator interfaces (drillsim/time_integrator.hpp): out-of-line destructors, the spectrum of the
// assembled system and the shared checks and messages.
#include "drillsim/time_integrator.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "drillsim/banded.hpp"

namespace drillsim {

IntegratorBlock::~IntegratorBlock() = default;
IntegrationPlan::~IntegrationPlan() = default;
TimeIntegrator::~TimeIntegrator() = default;
ForceInstantDisplacement::~ForceInstantDisplacement() = default;
InterfaceStart::~InterfaceStart() = default;
StochasticScheme::~StochasticScheme() = default;
StochasticStepper::~StochasticStepper() = default;

Status euler_maruyama_step(StochasticRates& rates, const StochasticStep& step) noexcept {
  const std::size_t values = step.values;
  double* q = step.displacement;
  double* v = step.velocity;
  const double* a = step.rate;
  const double dt = step.dt;
  DRILLSIM_TRY(rates.rates(0, step.time, q, v, step.rate));
  for (std::size_t k = 0; k < values; ++k) v[k] += dt * a[k];
  if (q != nullptr)
    for (std::size_t k = 0; k < values; ++k) q[k] += dt * v[k];
  return Status::ok();
}

Status stochastic_heun_step(StochasticRates& rates, const StochasticStep& step) noexcept {
  const std::size_t values = step.values;
  double* q = step.displacement;
  double* v = step.velocity;
  double* q1 = step.predicted_displacement;
  double* v1 = step.predicted_velocity;
  const double* a0 = step.rate;
  const double* a1 = step.predicted_rate;
  const double dt = step.dt;
  DRILLSIM_TRY(rates.rates(0, step.time, q, v, step.rate));
  for (std::size_t k = 0; k < values; ++k) v1[k] = v[k] + dt * a0[k];
  if (q != nullptr)
    for (std::size_t k = 0; k < values; ++k) q1[k] = q[k] + dt * v[k];
  DRILLSIM_TRY(rates.rates(1, step.time + dt, q != nullptr ? q1 : nullptr, v1, step.predicted_rate));
  if (q != nullptr)
    for (std::size_t k = 0; k < values; ++k) q[k] += 0.5 * dt * (v[k] + v1[k]);
  for (std::size_t k = 0; k < values; ++k) v[k] += 0.5 * dt * (a0[k] + a1[k]);
  return Status::ok();
}

Spectrum undamped_spectrum(const StructuralSystem& system) {
  const Eigen::MatrixXd& M = system.mass;
  const Eigen::MatrixXd& K = system.stiffness;
  const auto n = M.rows();
  if (n == 0) throw std::invalid_argument("undamped_spectrum: the system has no DOFs");
  const double scale = std::max(M.cwiseAbs().maxCoeff(), K.cwiseAbs().maxCoeff());
  if (!(M - M.transpose()).isZero(1e-12 * scale) || !(K - K.transpose()).isZero(1e-12 * scale))
    throw std::invalid_argument("undamped_spectrum: M and K must be symmetric");
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(K, M, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (solver.info() != Eigen::Success)
    throw std::invalid_argument("undamped_spectrum: the mass matrix is not positive definite");
  Spectrum out;
  out.frequencies.resize(n);
  out.damping_ratios.resize(n);
  const double largest = std::abs(solver.eigenvalues()(n - 1));
  for (Eigen::Index k = 0; k < n; ++k) {
    const double lambda = solver.eigenvalues()(k);
    if (lambda < -1e-10 * largest)
      throw std::invalid_argument("undamped_spectrum: K has a negative eigenvalue (rule: stiffness >= 0)");
    const double omega = std::sqrt(std::max(lambda, 0.0));
    out.frequencies(k) = omega;
    // Eigen normalises the eigenvectors so that phi^T M phi = 1.
    const Eigen::VectorXd phi = solver.eigenvectors().col(k);
    const double modal_damping = phi.dot(system.damping * phi);
    out.damping_ratios(k) = omega > 0.0 ? modal_damping / (2.0 * omega) : std::numeric_limits<double>::infinity();
  }
  return out;
}

std::string step_too_large_message(const std::string& dt_key, double dt, const StabilityReport& report) {
  std::ostringstream out;
  out.precision(6);
  out << "'" << dt_key << "' = " << dt << " s is above the stability limit " << report.dt_limit
      << " s (rule: " << report.rule << "; omega_max = " << report.omega_max << " rad/s";
  if (report.critical_frequency != report.omega_max)
    out << "; limiting mode omega = " << report.critical_frequency << " rad/s";
  out << ", damping ratio " << report.critical_damping_ratio;
  out << "); use a smaller " << dt_key << " or a coarser mesh";
  return out.str();
}

Status check_system(const StructuralSystem& system) {
  const auto n = system.mass.rows();
  const auto square = [n](const Eigen::MatrixXd& a) { return a.rows() == n && a.cols() == n; };
  if (n == 0) return Status::invalid("structural system: no DOFs");
  if (!square(system.mass) || !square(system.damping) || !square(system.stiffness))
    return Status::invalid("structural system: M, C and K must be square and of one size (" + std::to_string(n) + ")");
  std::set<std::size_t> seen;
  for (std::size_t dof : system.interface_dofs) {
    if (dof >= static_cast<std::size_t>(n))
      return Status::invalid("structural system: interface DOF " + std::to_string(dof) + " is outside 0.." +
                             std::to_string(n - 1));
    if (!seen.insert(dof).second)
      return Status::invalid("structural system: interface DOF " + std::to_string(dof) + " is listed twice");
  }
  const auto un = static_cast<std::size_t>(n);
  const std::size_t measured = std::max({banded::measured_half_bandwidth(system.mass.data(), un),
                                         banded::measured_half_bandwidth(system.damping.data(), un),
                                         banded::measured_half_bandwidth(system.stiffness.data(), un)});
  if (measured > system.half_bandwidth)
    return Status::invalid("structural system: the matrices have entries " + std::to_string(measured) +
                           " off the diagonal but the model reports half_bandwidth " +
                           std::to_string(system.half_bandwidth));
  return Status::ok();
}

}  // namespace drillsim
