// Time integrator `newmark`: Newmark's method, by default the average-acceleration rule (beta = 1/4,
// gamma = 1/2), used through a solver's [integrator] slot; the implicit alternative to the seed's central
// difference (eqs 3.10-3.16) for the torsional FEM of chapter 3.
//
//   q*  = q_k + dt v_k + (1/2 - beta) dt^2 a_k,    v* = v_k + (1 - gamma) dt a_k
//   (M + gamma dt C + beta dt^2 K) a_{k+1} = f_{k+1} + E g_{k+1} - C v* - K q*
//   q_{k+1} = q* + beta dt^2 a_{k+1},              v_{k+1} = v* + gamma dt a_{k+1}
// The effective matrix is banded and factorised once. Interface forces act at t_{k+1}, where the velocity is
// v_{k+1}: an implicit friction law at the bit is a scalar equation through velocity_gain(), and a stuck bit
// holds v_{k+1} (the lock speed).
//
// Stability: unconditional for 2 beta >= gamma >= 1/2 (only such pairs are accepted). The average-acceleration
// rule has no numerical damping and a period error of (omega dt)^2 / 12; the plan still reports omega_max so a
// solver can show how well the highest modes are resolved.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <drillsim/banded.hpp>
#include <drillsim/random_block.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

using drillsim::Status;
namespace banded = drillsim::banded;

class NewmarkPlan;

// One copy per instruction-set level (newmark_kernels.inc), picked by drillsim/random_block.hpp's
// active_simd_level() (DRILLSIM_ISA forces it).
#define DRILLSIM_ISA_KERNELS "newmark_kernels.inc"
#include <drillsim/isa_copies.inc>

void backward_and_update(const banded::SymmetricBandFactor& factor, double* x, double* a, double* q, double* v,
                         double qa, double va, std::size_t count) noexcept {
  DRILLSIM_ISA_DISPATCH(backward_and_update, factor, x, a, q, v, qa, va, count);
}

class NewmarkBlock final : public drillsim::IntegratorBlock,
                           public drillsim::ForceInstantDisplacement,
                           public drillsim::InterfaceStart {
 public:
  NewmarkBlock(const NewmarkPlan& plan, std::size_t samples);

  std::size_t samples() const noexcept override { return count_; }
  void start(const double* displacement, const double* velocity, const double* load) noexcept override {
    start_with_forces(displacement, velocity, load, nullptr);
  }
  void start_with_forces(const double* displacement, const double* velocity, const double* load,
                         const double* forces) noexcept override;
  void predict(const double* load) noexcept override;
  const double* free_velocity(std::size_t j) const noexcept override { return free_velocity_.data() + j * count_; }
  const double* free_lock_speed(std::size_t j) const noexcept override { return free_velocity(j); }
  const double* free_acceleration(std::size_t j) const noexcept override {
    return free_acceleration_.data() + j * count_;
  }
  void complete(const double* forces) noexcept override;
  void hold(std::size_t j, const std::uint8_t* held) noexcept override;
  std::size_t steps() const noexcept override { return steps_; }
  void displacement(std::size_t dof, double* out) const noexcept override {
    std::copy_n(q_.data() + dof * count_, count_, out);
  }
  void velocity(std::size_t dof, double* out) const noexcept override {
    std::copy_n(v_.data() + dof * count_, count_, out);
  }
  bool finite() const noexcept override;
  // q_{k+1} = q* + beta dt^2 a_{k+1}: the free part from the predictor, beta dt^2 times the acceleration gain.
  const double* free_displacement(std::size_t j) const noexcept override;
  const double* displacement_gain() const noexcept override;

 private:
  const NewmarkPlan& plan_;
  std::size_t n_, m_, count_;
  std::size_t steps_ = 0;
  mutable std::vector<double> free_displacement_ = {};  // filled on request only (the torsional path never asks)
  // q, v, a at t_k; between predict() and complete() q and v hold the predictors q*, v* and x the free
  // acceleration.
  std::vector<double> q_, v_, a_, x_, free_velocity_, free_acceleration_;
};

class NewmarkPlan final : public drillsim::IntegrationPlan {
 public:
  NewmarkPlan(const drillsim::StructuralSystem& system, double dt, double beta, double gamma,
              drillsim::StabilityReport report)
      : dt_(dt),
        beta_(beta),
        gamma_(gamma),
        n_(static_cast<std::size_t>(system.mass.rows())),
        interfaces_(system.interface_dofs),
        report_(std::move(report)) {
    const Eigen::MatrixXd& M = system.mass;
    const Eigen::MatrixXd& C = system.damping;
    const Eigen::MatrixXd& K = system.stiffness;
    const std::size_t p = system.half_bandwidth;
    const Eigen::MatrixXd effective = M + gamma * dt * C + beta * dt * dt * K;
    factor_ = banded::SymmetricBandFactor(effective.data(), n_, p);
    mass_factor_ = banded::SymmetricBandFactor(M.data(), n_, p);
    const Eigen::MatrixXd minus_c = -C, minus_k = -K;
    minus_damping_ = banded::BandMatrix(minus_c.data(), n_, p);
    minus_stiffness_ = banded::BandMatrix(minus_k.data(), n_, p);
    const std::size_t m = interfaces_.size();
    gain_.assign(n_ * m, 0.0);
    std::vector<double> column(n_);
    for (std::size_t k = 0; k < m; ++k) {
      std::fill(column.begin(), column.end(), 0.0);
      column[interfaces_[k]] = 1.0;
      factor_.solve(column.data());
      for (std::size_t i = 0; i < n_; ++i) gain_[i * m + k] = column[i];
    }
    last_dof_only_ = m == 1 && interfaces_[0] + 1 == n_;  // see central_difference.cpp
    velocity_gain_.assign(m * m, 0.0);
    acceleration_gain_.assign(m * m, 0.0);
    displacement_gain_.assign(m * m, 0.0);
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t k = 0; k < m; ++k) {
        acceleration_gain_[j * m + k] = gain_[interfaces_[j] * m + k];
        velocity_gain_[j * m + k] = gamma * dt * gain_[interfaces_[j] * m + k];
        displacement_gain_[j * m + k] = beta * dt * dt * gain_[interfaces_[j] * m + k];
      }
  }

  double dt() const noexcept override { return dt_; }
  std::size_t dof_count() const noexcept override { return n_; }
  std::size_t interface_count() const noexcept override { return interfaces_.size(); }
  double force_instant() const noexcept override { return 1.0; }
  const double* velocity_gain() const noexcept override { return velocity_gain_.data(); }
  const double* lock_gain() const noexcept override { return velocity_gain_.data(); }
  const double* acceleration_gain() const noexcept override { return acceleration_gain_.data(); }
  const drillsim::StabilityReport& stability() const noexcept override { return report_; }
  Status make_block(std::size_t samples, std::unique_ptr<drillsim::IntegratorBlock>& out) const noexcept override {
    try {
      out = std::make_unique<NewmarkBlock>(*this, samples);
      return Status::ok();
    } catch (const std::exception& error) {
      return Status::failure(std::string("newmark: ") + error.what());
    }
  }

  double dt_, beta_, gamma_;
  std::size_t n_;
  std::vector<std::size_t> interfaces_;
  drillsim::StabilityReport report_;
  banded::SymmetricBandFactor factor_, mass_factor_;
  banded::BandMatrix minus_damping_, minus_stiffness_;
  std::vector<double> gain_;  // n x m, row-major: d a_{k+1} / d g
  std::vector<double> velocity_gain_, acceleration_gain_;
  std::vector<double> displacement_gain_ = {};  // beta dt^2 acceleration_gain_ (ForceInstantDisplacement)
  bool last_dof_only_ = false;
};

NewmarkBlock::NewmarkBlock(const NewmarkPlan& plan, std::size_t samples)
    : plan_(plan),
      n_(plan.n_),
      m_(plan.interfaces_.size()),
      count_(samples),
      q_(n_ * samples, 0.0),
      v_(n_ * samples, 0.0),
      a_(n_ * samples, 0.0),
      x_(n_ * samples, 0.0),
      free_velocity_(m_ * samples, 0.0),
      free_acceleration_(m_ * samples, 0.0) {}

void NewmarkBlock::start_with_forces(const double* displacement, const double* velocity, const double* load,
                                     const double* forces) noexcept {
  const std::size_t size = n_ * count_;
  std::copy(displacement, displacement + size, q_.begin());
  std::copy(velocity, velocity + size, v_.begin());
  // M a_0 = f_0 - C v_0 - K q_0.
  banded::combine_forward(plan_.minus_damping_, v_.data(), plan_.minus_stiffness_, q_.data(), load, plan_.mass_factor_,
                          a_.data(), count_);
  plan_.mass_factor_.backward(a_.data(), count_);
  if (forces != nullptr) {
    // + M^-1 E g_0, per sample (at the start only: one solve).
    std::vector<double> push(size, 0.0);
    for (std::size_t k = 0; k < m_; ++k)
      for (std::size_t s = 0; s < count_; ++s) push[plan_.interfaces_[k] * count_ + s] = forces[k * count_ + s];
    plan_.mass_factor_.solve(push.data(), count_);
    for (std::size_t k = 0; k < size; ++k) a_[k] += push[k];
  }
  steps_ = 0;
}

void NewmarkBlock::predict(const double* load) noexcept {
  const double dt = plan_.dt_, beta = plan_.beta_, gamma = plan_.gamma_;
  const double cq = (0.5 - beta) * dt * dt, cv = (1.0 - gamma) * dt;
  const std::size_t size = n_ * count_;
  double* __restrict q = q_.data();
  double* __restrict v = v_.data();
  const double* __restrict a = a_.data();
  for (std::size_t k = 0; k < size; ++k) {
    q[k] += dt * v[k] + cq * a[k];
    v[k] += cv * a[k];
  }
  // x = f - C v* - K q*, then x = A^-1 x (backward half in complete() for an interface at the last DOF).
  banded::combine_forward(plan_.minus_damping_, v_.data(), plan_.minus_stiffness_, q_.data(), load, plan_.factor_,
                          x_.data(), count_);
  if (plan_.last_dof_only_) {
    const std::size_t i = n_ - 1;
    const double pivot_inverse = plan_.factor_.inverse_pivot(i);
    const double* __restrict vi = v_.data() + i * count_;
    const double* __restrict y = x_.data() + i * count_;
    double* __restrict out = free_velocity_.data();
    double* __restrict acceleration = free_acceleration_.data();
    for (std::size_t s = 0; s < count_; ++s) {
      acceleration[s] = y[s] * pivot_inverse;
      out[s] = vi[s] + gamma * dt * acceleration[s];
    }
    return;
  }
  plan_.factor_.backward(x_.data(), count_);
  for (std::size_t j = 0; j < m_; ++j) {
    const std::size_t i = plan_.interfaces_[j];
    const double* __restrict vi = v_.data() + i * count_;
    const double* __restrict xi = x_.data() + i * count_;
    double* __restrict out = free_velocity_.data() + j * count_;
    double* __restrict acceleration = free_acceleration_.data() + j * count_;
    for (std::size_t s = 0; s < count_; ++s) {
      acceleration[s] = xi[s];
      out[s] = vi[s] + gamma * dt * xi[s];
    }
  }
}

void NewmarkBlock::complete(const double* forces) noexcept {
  const double dt = plan_.dt_, qa = plan_.beta_ * dt * dt, va = plan_.gamma_ * dt;
  const auto update = [&](std::size_t i) {
    double* __restrict a = a_.data() + i * count_;
    const double* __restrict x = x_.data() + i * count_;
    double* __restrict q = q_.data() + i * count_;
    double* __restrict v = v_.data() + i * count_;
    for (std::size_t s = 0; s < count_; ++s) {
      a[s] = x[s];
      q[s] += qa * x[s];
      v[s] += va * x[s];
    }
  };
  if (plan_.last_dof_only_) {
    double* __restrict y = x_.data() + (n_ - 1) * count_;
    if (forces != nullptr)
      for (std::size_t s = 0; s < count_; ++s) y[s] += forces[s];
    backward_and_update(plan_.factor_, x_.data(), a_.data(), q_.data(), v_.data(), qa, va, count_);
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

void NewmarkBlock::hold(std::size_t j, const std::uint8_t* held) noexcept {
  double* a = a_.data() + plan_.interfaces_[j] * count_;
  for (std::size_t s = 0; s < count_; ++s)
    if (held[s] != 0) a[s] = 0.0;
}

const double* NewmarkBlock::free_displacement(std::size_t j) const noexcept {
  // Between predict() and complete() q_ holds q* and free_acceleration_ the free a_{k+1} of the interface DOFs.
  free_displacement_.resize(m_ * count_);
  const double qa = plan_.beta_ * plan_.dt_ * plan_.dt_;
  const double* q = q_.data() + plan_.interfaces_[j] * count_;
  const double* a = free_acceleration_.data() + j * count_;
  double* out = free_displacement_.data() + j * count_;
  for (std::size_t s = 0; s < count_; ++s) out[s] = q[s] + qa * a[s];
  return out;
}

const double* NewmarkBlock::displacement_gain() const noexcept { return plan_.displacement_gain_.data(); }

bool NewmarkBlock::finite() const noexcept {
  const auto all_finite = [](const std::vector<double>& x) {
    return std::all_of(x.begin(), x.end(), [](double y) { return std::isfinite(y); });
  };
  return all_finite(q_) && all_finite(v_);
}

std::string number(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

class Newmark final : public drillsim::Solver, public drillsim::TimeIntegrator {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("beta", "1", "Newmark beta; 1/4 with gamma = 1/2 is the average-acceleration rule")
            .within(0.0, 0.5)
            .otherwise(0.25),
        drillsim::real("gamma", "1", "Newmark gamma; above 1/2 adds numerical damping (rule: 2 beta >= gamma >= 1/2)")
            .within(0.5, 1.0)
            .otherwise(0.5),
    };
  }

  explicit Newmark(const drillsim::ParameterSet& p) : beta_(p.real("beta")), gamma_(p.real("gamma")) {
    if (!(gamma_ >= 0.5 && gamma_ <= 1.0))
      throw std::invalid_argument("parameter 'gamma' = " + number(gamma_) +
                                  " is out of range (rule: 0.5 <= gamma <= 1)");
    if (!(2.0 * beta_ >= gamma_))
      throw std::invalid_argument("parameter 'beta' = " + number(beta_) + " with 'gamma' = " + number(gamma_) +
                                  " is only conditionally stable (rule: 2 beta >= gamma, the unconditionally stable "
                                  "Newmark family; use central_difference for an explicit scheme)");
  }

  Status run(drillsim::StudyContext&) noexcept override {
    return Status::invalid(
        "newmark is a time integrator: name it in the [integrator] table of a solver that steps a structural "
        "model (e.g. torsional_monte_carlo), not as [solver]");
  }

  std::string method() const override {
    return beta_ == 0.25 && gamma_ == 0.5 ? "Newmark average acceleration (beta = 1/4, gamma = 1/2)"
                                          : "Newmark (beta = " + number(beta_) + ", gamma = " + number(gamma_) + ")";
  }

  Status plan(const drillsim::StructuralSystem& system, double dt, const std::string& dt_key,
              std::shared_ptr<const drillsim::IntegrationPlan>& out) const noexcept override {
    try {
      DRILLSIM_TRY(drillsim::check_system(system));
      if (!(dt > 0.0) || !std::isfinite(dt))
        return Status::invalid("'" + dt_key + "' = " + number(dt) + " s (rule: dt > 0)");
      const drillsim::Spectrum spectrum = drillsim::undamped_spectrum(system);
      drillsim::StabilityReport report;
      const auto n = spectrum.frequencies.size();
      report.omega_min = spectrum.frequencies(0);
      report.omega_max = spectrum.frequencies(n - 1);
      report.damping_ratio_at_max = spectrum.damping_ratios(n - 1);
      report.critical_frequency = report.omega_max;
      report.critical_damping_ratio = report.damping_ratio_at_max;
      report.rule = "unconditionally stable (2 beta >= gamma >= 1/2)";
      out = std::make_shared<NewmarkPlan>(system, dt, beta_, gamma_, std::move(report));
      return Status::ok();
    } catch (const std::exception& error) {
      return Status::invalid(std::string("newmark: ") + error.what());
    }
  }

 private:
  double beta_, gamma_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(Newmark, "newmark", "1.0.0",
                       "time integrator: Newmark average acceleration, banded, batched; use via [integrator]")
