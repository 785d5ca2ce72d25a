// Time integrator `central_difference` (seed eqs 3.10-3.16), used through a solver's [integrator] slot.
//
// The seed's recursion q_{i+1} = dt^2 N1 T_i + N2 q_i + N3 q_{i-1}, N1 = (M + dt C / 2)^-1 (eqs 3.13-3.16),
// is solved in its increment form, algebraically the same and free of the cancellation q_{i+1} - q_i of two
// large angles (the top of a string driven in the real frame turns by ~2000 rad in a run):
//     (M + dt C / 2) (d_{i+1} - d_i) = -dt C d_i + dt^2 (T_i - K q_i),   d_i = q_i - q_{i-1},  q_{i+1} = q_i + d_{i+1}
// with the centred velocity q'_i = (d_{i+1} + d_i) / (2 dt) (eq 3.10). M + dt C / 2 is banded (tridiagonal for a
// string of bar elements) and factorised once; each step is one banded sweep down and up per block of samples.
//
// damping_form = "lagged" uses the half-step velocity d_i / dt in the damping term instead, so only M is
// factorised (diagonal for a lumped mass: a purely explicit step).
//
// Stability (modal analysis of the recursion, Jury's criterion on (1 + zeta w dt) z^2 - (2 - w^2 dt^2) z +
// (1 - zeta w dt) for the centred form and z^2 - (2 - 2 zeta w dt - w^2 dt^2) z + (1 - 2 zeta w dt) for the
// lagged one):
//   centred: w dt < 2 for every mode, whatever its damping: dt < 2 / omega_max (eq 3.12);
//   lagged:  w dt < 2 (sqrt(1 + zeta^2) - zeta) (the damping correction), minimised over the modes.
// Interface forces act at t_i with the centred velocity at t_i: the friction law at the bit is evaluated at the
// velocity of eq 3.10, which the solver can satisfy implicitly through velocity_gain().
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <drillsim/banded.hpp>
#include <drillsim/random_block.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <memory>
#include <string>
#include <vector>

namespace {

using drillsim::Status;
namespace banded = drillsim::banded;

enum class DampingForm { centred, lagged };

/// The coefficients of the tridiagonal step, row-major: a = -dt C and b = -dt^2 K (three per row, columns
/// i - 1 .. i + 1), lower[i] = L(i, i - 1), inverse_pivot[i] = 1 / D_ii.
struct TridiagonalStep {
  const double* a = nullptr;
  const double* b = nullptr;
  const double* lower = nullptr;
  const double* inverse_pivot = nullptr;
  std::size_t n = 0, count = 0;
  double dt = 0.0;
};

// The kernels, one copy per instruction-set level (central_difference_kernels.inc), picked by
// drillsim/random_block.hpp's active_simd_level() (DRILLSIM_ISA forces it).
#define DRILLSIM_ISA_KERNELS "central_difference_kernels.inc"
#include <drillsim/isa_copies.inc>

void backward_and_update(const banded::SymmetricBandFactor& factor, double* x, const double* d_old, double* d,
                         double* q, std::size_t count) noexcept {
  DRILLSIM_ISA_DISPATCH(backward_and_update, factor, x, d_old, d, q, count);
}

void tridiagonal_predict(const TridiagonalStep& t, const double* f, const double* d, const double* q, double* x,
                         double* velocity, double* lock, double* acceleration) noexcept {
  DRILLSIM_ISA_DISPATCH(tridiagonal_predict_all, t, f, d, q, x, velocity, lock, acceleration);
}

void tridiagonal_complete(const TridiagonalStep& t, const double* forces, const double* x, const double* d_old,
                          double* d, const double* q, double* q_next) noexcept {
  DRILLSIM_ISA_DISPATCH(tridiagonal_complete_all, t, forces, x, d_old, d, q, q_next);
}

class CentralDifferencePlan;

class CentralDifferenceBlock final : public drillsim::IntegratorBlock,
                                     public drillsim::ForceInstantDisplacement,
                                     public drillsim::InterfaceStart {
 public:
  CentralDifferenceBlock(const CentralDifferencePlan& plan, std::size_t samples);

  std::size_t samples() const noexcept override { return count_; }
  void start(const double* displacement, const double* velocity, const double* load) noexcept override {
    start_with_forces(displacement, velocity, load, nullptr);
  }
  void start_with_forces(const double* displacement, const double* velocity, const double* load,
                         const double* forces) noexcept override;
  void predict(const double* load) noexcept override;
  const double* free_velocity(std::size_t j) const noexcept override { return free_velocity_.data() + j * count_; }
  const double* free_lock_speed(std::size_t j) const noexcept override { return free_lock_.data() + j * count_; }
  const double* free_acceleration(std::size_t j) const noexcept override {
    return free_acceleration_.data() + j * count_;
  }
  void complete(const double* forces) noexcept override;
  void hold(std::size_t, const std::uint8_t*) noexcept override {}  // the held increment is already exact
  std::size_t steps() const noexcept override { return steps_; }
  void displacement(std::size_t dof, double* out) const noexcept override;
  void velocity(std::size_t dof, double* out) const noexcept override;
  bool finite() const noexcept override;
  // The force instant is t_k, where the displacement q_k is known before the step: no dependence on g.
  const double* free_displacement(std::size_t j) const noexcept override;
  const double* displacement_gain() const noexcept override;

 private:
  const CentralDifferencePlan& plan_;
  std::size_t n_, m_, count_;
  std::size_t steps_ = 0;
  // q: q_{k+1} after step k (q_0 before any); d: d_{k+1} = q_{k+1} - q_k; d_old: d_k; x: the step's increment
  // d_{k+1} - d_k without interface forces.
  std::vector<double> q_, d_, d_old_, x_, free_velocity_, free_lock_, free_acceleration_;
  std::vector<double> scaled_load_;  // dt^2 f
  std::vector<double> q_next_ = {};  // the tridiagonal step's q_{k+1}, swapped with q_ after complete()
};

class CentralDifferencePlan final : public drillsim::IntegrationPlan {
 public:
  CentralDifferencePlan(const drillsim::StructuralSystem& system, double dt, DampingForm form,
                        drillsim::StabilityReport report)
      : dt_(dt),
        n_(static_cast<std::size_t>(system.mass.rows())),
        interfaces_(system.interface_dofs),
        report_(std::move(report)) {
    const Eigen::MatrixXd& M = system.mass;
    const Eigen::MatrixXd& C = system.damping;
    const Eigen::MatrixXd& K = system.stiffness;
    const std::size_t p = system.half_bandwidth;
    const Eigen::MatrixXd step_matrix = form == DampingForm::centred ? Eigen::MatrixXd(M + 0.5 * dt * C) : M;
    factor_ = banded::SymmetricBandFactor(step_matrix.data(), n_, p);
    mass_factor_ = banded::SymmetricBandFactor(M.data(), n_, p);
    const Eigen::MatrixXd minus_dt_c = -dt * C, minus_dt2_k = -dt * dt * K;
    damping_term_ = banded::BandMatrix(minus_dt_c.data(), n_, p);
    stiffness_term_ = banded::BandMatrix(minus_dt2_k.data(), n_, p);
    damping_ = banded::BandMatrix(C.data(), n_, p);
    stiffness_ = banded::BandMatrix(K.data(), n_, p);
    // Gain of the increment on the interface forces: x += G g, G = dt^2 A^-1 E.
    const std::size_t m = interfaces_.size();
    gain_.assign(n_ * m, 0.0);
    std::vector<double> column(n_);
    for (std::size_t k = 0; k < m; ++k) {
      std::fill(column.begin(), column.end(), 0.0);
      column[interfaces_[k]] = dt * dt;
      factor_.solve(column.data());
      for (std::size_t i = 0; i < n_; ++i) gain_[i * m + k] = column[i];
    }
    // The usual case, one interface at the last DOF (the bit at the bottom of the string): a force there changes
    // only the last row of the forward sweep, so predict() stops after the forward sweep and complete() runs
    // the backward sweep once, fused with the update.
    last_dof_only_ = m == 1 && interfaces_[0] + 1 == n_;
    if (last_dof_only_ && p == 1 && n_ >= 2) {
      tridiagonal_ = true;
      for (std::size_t i = 0; i < n_; ++i) {
        tridiagonal_a_.insert(tridiagonal_a_.end(), damping_term_.row(i), damping_term_.row(i) + 3);
        tridiagonal_b_.insert(tridiagonal_b_.end(), stiffness_term_.row(i), stiffness_term_.row(i) + 3);
        tridiagonal_lower_.push_back(factor_.lower_row(i)[0]);
        tridiagonal_inverse_pivot_.push_back(factor_.inverse_pivot(i));
      }
    }
    displacement_gain_.assign(m * m, 0.0);
    velocity_gain_.assign(m * m, 0.0);
    lock_gain_.assign(m * m, 0.0);
    acceleration_gain_.assign(m * m, 0.0);
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t k = 0; k < m; ++k) {
        const double g = gain_[interfaces_[j] * m + k];
        velocity_gain_[j * m + k] = g / (2.0 * dt);     // q'_i = (2 d_i + x) / 2 dt
        lock_gain_[j * m + k] = g / dt;                 // (q_{i+1} - q_i) / dt = (d_i + x) / dt
        acceleration_gain_[j * m + k] = g / (dt * dt);  // (d_{i+1} - d_i) / dt^2 = x / dt^2
      }
  }

  double dt() const noexcept override { return dt_; }
  std::size_t dof_count() const noexcept override { return n_; }
  std::size_t interface_count() const noexcept override { return interfaces_.size(); }
  double force_instant() const noexcept override { return 0.0; }
  const double* velocity_gain() const noexcept override { return velocity_gain_.data(); }
  const double* lock_gain() const noexcept override { return lock_gain_.data(); }
  const double* acceleration_gain() const noexcept override { return acceleration_gain_.data(); }
  const drillsim::StabilityReport& stability() const noexcept override { return report_; }
  Status make_block(std::size_t samples, std::unique_ptr<drillsim::IntegratorBlock>& out) const noexcept override {
    try {
      out = std::make_unique<CentralDifferenceBlock>(*this, samples);
      return Status::ok();
    } catch (const std::exception& error) {
      return Status::failure(std::string("central_difference: ") + error.what());
    }
  }

  double dt_;
  std::size_t n_;
  std::vector<std::size_t> interfaces_;
  drillsim::StabilityReport report_;
  banded::SymmetricBandFactor factor_, mass_factor_;
  banded::BandMatrix damping_term_, stiffness_term_, damping_, stiffness_;
  std::vector<double> gain_;  // n x m, row-major
  std::vector<double> velocity_gain_, lock_gain_, acceleration_gain_;
  std::vector<double> displacement_gain_ = {};  // m x m zeros (ForceInstantDisplacement)
  bool last_dof_only_ = false;
  // The tridiagonal case of last_dof_only_ (a string of bar elements): the register sweeps above.
  bool tridiagonal_ = false;
  std::vector<double> tridiagonal_a_ = {}, tridiagonal_b_ = {}, tridiagonal_lower_ = {},
                      tridiagonal_inverse_pivot_ = {};
  TridiagonalStep tridiagonal_step(std::size_t count) const noexcept {
    return {tridiagonal_a_.data(),
            tridiagonal_b_.data(),
            tridiagonal_lower_.data(),
            tridiagonal_inverse_pivot_.data(),
            n_,
            count,
            dt_};
  }
};

CentralDifferenceBlock::CentralDifferenceBlock(const CentralDifferencePlan& plan, std::size_t samples)
    : plan_(plan),
      n_(plan.n_),
      m_(plan.interfaces_.size()),
      count_(samples),
      q_(n_ * samples, 0.0),
      d_(n_ * samples, 0.0),
      d_old_(n_ * samples, 0.0),
      x_(n_ * samples, 0.0),
      free_velocity_(m_ * samples, 0.0),
      free_lock_(m_ * samples, 0.0),
      free_acceleration_(m_ * samples, 0.0),
      scaled_load_(n_, 0.0) {
  if (plan.tridiagonal_) q_next_.assign(n_ * samples, 0.0);
}

void CentralDifferenceBlock::start_with_forces(const double* displacement, const double* velocity, const double* load,
                                               const double* forces) noexcept {
  const std::size_t size = n_ * count_;
  std::copy(displacement, displacement + size, q_.begin());
  // Starting acceleration M a_0 = f_0 - C v_0 - K q_0, and d_0 = q_0 - q_{-1} = dt v_0 - dt^2 a_0 / 2 (Taylor),
  // so that the first centred difference reproduces v_0 and a_0 to second order.
  std::vector<double>& a = x_;
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t s = 0; s < count_; ++s) a[i * count_ + s] = load != nullptr ? load[i] : 0.0;
  std::vector<double> minus_v(velocity, velocity + size), minus_q(displacement, displacement + size);
  for (double& v : minus_v) v = -v;
  for (double& v : minus_q) v = -v;
  plan_.damping_.multiply_add(minus_v.data(), a.data(), count_);
  plan_.stiffness_.multiply_add(minus_q.data(), a.data(), count_);
  if (forces != nullptr)
    for (std::size_t k = 0; k < m_; ++k)
      for (std::size_t s = 0; s < count_; ++s) a[plan_.interfaces_[k] * count_ + s] += forces[k * count_ + s];
  plan_.mass_factor_.solve(a.data(), count_);
  const double dt = plan_.dt_;
  for (std::size_t k = 0; k < size; ++k) {
    d_[k] = dt * velocity[k] - 0.5 * dt * dt * a[k];
    d_old_[k] = 2.0 * dt * velocity[k] - d_[k];  // so that velocity() reports v_0 before the first step
  }
  steps_ = 0;
}

void CentralDifferenceBlock::predict(const double* load) noexcept {
  const double dt = plan_.dt_;
  const double* f = nullptr;
  if (load != nullptr) {
    for (std::size_t i = 0; i < n_; ++i) scaled_load_[i] = dt * dt * load[i];
    f = scaled_load_.data();
  }
  if (plan_.tridiagonal_) {
    tridiagonal_predict(plan_.tridiagonal_step(count_), f, d_.data(), q_.data(), x_.data(), free_velocity_.data(),
                        free_lock_.data(), free_acceleration_.data());
    return;
  }
  // x = -dt C d_k - dt^2 K q_k + dt^2 f, then x = A^-1 x (the backward half waits for complete() when the
  // interface is the last DOF, whose free value is already known after the forward half).
  banded::combine_forward(plan_.damping_term_, d_.data(), plan_.stiffness_term_, q_.data(), f, plan_.factor_, x_.data(),
                          count_);
  const double half_inverse = 0.5 / dt, inverse = 1.0 / dt;
  if (plan_.last_dof_only_) {
    const std::size_t i = n_ - 1;
    const double pivot_inverse = plan_.factor_.inverse_pivot(i);
    const double* __restrict d = d_.data() + i * count_;
    const double* __restrict y = x_.data() + i * count_;
    double* __restrict v = free_velocity_.data();
    double* __restrict lock = free_lock_.data();
    double* __restrict acceleration = free_acceleration_.data();
    for (std::size_t s = 0; s < count_; ++s) {
      const double x = y[s] * pivot_inverse;
      v[s] = (2.0 * d[s] + x) * half_inverse;
      lock[s] = (d[s] + x) * inverse;
      acceleration[s] = x * inverse * inverse;
    }
    return;
  }
  plan_.factor_.backward(x_.data(), count_);
  for (std::size_t j = 0; j < m_; ++j) {
    const std::size_t i = plan_.interfaces_[j];
    const double* __restrict d = d_.data() + i * count_;
    const double* __restrict x = x_.data() + i * count_;
    double* __restrict v = free_velocity_.data() + j * count_;
    double* __restrict lock = free_lock_.data() + j * count_;
    double* __restrict acceleration = free_acceleration_.data() + j * count_;
    for (std::size_t s = 0; s < count_; ++s) {
      v[s] = (2.0 * d[s] + x[s]) * half_inverse;
      lock[s] = (d[s] + x[s]) * inverse;
      acceleration[s] = x[s] * inverse * inverse;
    }
  }
}

void CentralDifferenceBlock::complete(const double* forces) noexcept {
  d_old_.swap(d_);  // d_old = d_k; d_ receives d_{k+1}
  const auto update = [this](std::size_t i) {
    const double* __restrict old = d_old_.data() + i * count_;
    const double* __restrict x = x_.data() + i * count_;
    double* __restrict d = d_.data() + i * count_;
    double* __restrict q = q_.data() + i * count_;
    for (std::size_t s = 0; s < count_; ++s) {
      d[s] = old[s] + x[s];
      q[s] += d[s];
    }
  };
  if (plan_.tridiagonal_) {
    tridiagonal_complete(plan_.tridiagonal_step(count_), forces, x_.data(), d_old_.data(), d_.data(), q_.data(),
                         q_next_.data());
    q_.swap(q_next_);
  } else if (plan_.last_dof_only_) {
    // The force enters the last row of the forward sweep as dt^2 g; then the backward sweep, fused with the update.
    double* __restrict y = x_.data() + (n_ - 1) * count_;
    const double dt2 = plan_.dt_ * plan_.dt_;
    if (forces != nullptr)
      for (std::size_t s = 0; s < count_; ++s) y[s] += dt2 * forces[s];
    backward_and_update(plan_.factor_, x_.data(), d_old_.data(), d_.data(), q_.data(), count_);
  } else {
    if (forces != nullptr)
      for (std::size_t i = 0; i < n_; ++i)
        for (std::size_t k = 0; k < m_; ++k) {
          const double g = plan_.gain_[i * m_ + k];
          double* __restrict x = x_.data() + i * count_;
          const double* __restrict force = forces + k * count_;
          for (std::size_t s = 0; s < count_; ++s) x[s] += g * force[s];
        }
    for (std::size_t i = 0; i < n_; ++i) update(i);
  }
  ++steps_;
}

void CentralDifferenceBlock::displacement(std::size_t dof, double* out) const noexcept {
  const double* q = q_.data() + dof * count_;
  const double* d = d_.data() + dof * count_;
  for (std::size_t s = 0; s < count_; ++s) out[s] = steps_ == 0 ? q[s] : q[s] - d[s];  // q_k = q_{k+1} - d_{k+1}
}

void CentralDifferenceBlock::velocity(std::size_t dof, double* out) const noexcept {
  const double* d = d_.data() + dof * count_;
  const double* old = d_old_.data() + dof * count_;
  const double half_inverse = 0.5 / plan_.dt_;
  for (std::size_t s = 0; s < count_; ++s) out[s] = (d[s] + old[s]) * half_inverse;  // eq 3.10
}

const double* CentralDifferenceBlock::free_displacement(std::size_t j) const noexcept {
  return q_.data() + plan_.interfaces_[j] * count_;  // q_k: q_ holds it until complete()
}

const double* CentralDifferenceBlock::displacement_gain() const noexcept { return plan_.displacement_gain_.data(); }

bool CentralDifferenceBlock::finite() const noexcept {
  const auto all_finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  return all_finite(q_) && all_finite(d_);
}

class CentralDifference final : public drillsim::Solver, public drillsim::TimeIntegrator {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::choice("damping_form", {"centred", "lagged"},
                         "velocity in the damping term: centred (q_{i+1} - q_{i-1}) / 2 dt as in eqs 3.13-3.16, "
                         "stable for dt < 2 / omega_max; lagged (q_i - q_{i-1}) / dt, explicit for a lumped mass, "
                         "stable for dt < min (2 / omega)(sqrt(1 + zeta^2) - zeta)")
            .otherwise(std::string("centred")),
    };
  }

  explicit CentralDifference(const drillsim::ParameterSet& p)
      : form_(p.text("damping_form") == "lagged" ? DampingForm::lagged : DampingForm::centred) {}

  Status run(drillsim::StudyContext&) noexcept override {
    return Status::invalid(
        "central_difference is a time integrator: name it in the [integrator] table of a solver that steps a "
        "structural model (e.g. torsional_monte_carlo), not as [solver]");
  }

  std::string method() const override {
    return form_ == DampingForm::centred ? "central difference, centred damping (eqs 3.10-3.16)"
                                         : "central difference, lagged damping (eqs 3.10, 3.11)";
  }

  Status plan(const drillsim::StructuralSystem& system, double dt, const std::string& dt_key,
              std::shared_ptr<const drillsim::IntegrationPlan>& out) const noexcept override {
    try {
      DRILLSIM_TRY(drillsim::check_system(system));
      if (!(dt > 0.0) || !std::isfinite(dt))
        return Status::invalid("'" + dt_key + "' = " + std::to_string(dt) + " s (rule: dt > 0)");
      const drillsim::Spectrum spectrum = drillsim::undamped_spectrum(system);
      drillsim::StabilityReport report;
      const auto n = spectrum.frequencies.size();
      report.omega_min = spectrum.frequencies(0);
      report.omega_max = spectrum.frequencies(n - 1);
      report.damping_ratio_at_max = spectrum.damping_ratios(n - 1);
      if (form_ == DampingForm::centred) {
        report.dt_limit = report.omega_max > 0.0 ? 2.0 / report.omega_max : std::numeric_limits<double>::infinity();
        report.critical_frequency = report.omega_max;
        report.critical_damping_ratio = report.damping_ratio_at_max;
        report.rule = "dt < 2 / omega_max (eq 3.12); the centred damping term does not lower the limit";
      } else {
        report.rule =
            "dt < min over modes of (2 / omega)(sqrt(1 + zeta^2) - zeta) (eq 3.12 with the damping correction)";
        for (Eigen::Index k = 0; k < n; ++k) {
          const double w = spectrum.frequencies(k), z = spectrum.damping_ratios(k);
          if (!(w > 0.0)) continue;
          const double limit = 2.0 / w * (std::sqrt(1.0 + z * z) - z);
          if (limit < report.dt_limit) {
            report.dt_limit = limit;
            report.critical_frequency = w;
            report.critical_damping_ratio = z;
          }
        }
      }
      if (!(dt < report.dt_limit)) return Status::invalid(drillsim::step_too_large_message(dt_key, dt, report));
      out = std::make_shared<CentralDifferencePlan>(system, dt, form_, std::move(report));
      return Status::ok();
    } catch (const std::exception& error) {
      return Status::invalid(std::string("central_difference: ") + error.what());
    }
  }

 private:
  DampingForm form_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(CentralDifference, "central_difference", "1.0.0",
                       "time integrator: central difference (eqs 3.10-3.16), banded, batched; use via [integrator]")
