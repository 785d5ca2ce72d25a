// Time integrators of structural models as solver-side plugins (central difference, Newmark, ...).
//
// An integrator plugin is of kind `solver` and also implements drillsim::TimeIntegrator; a solver that steps
// a structural model declares a slot of kind solver (e.g. `integrator`) and casts the component:
//     auto* integrator = dynamic_cast<drillsim::TimeIntegrator*>(context.component("integrator"));
//
// The system is linear, M q'' + C q' + K q = f(t) + E g, except for forces g at a few interface DOFs (the bit),
// which the solver sets every step from nonlinear laws or constraints (stick). Because the scheme is linear in
// g, every step splits into
//   predict(f)   the response with g = 0: for each interface DOF j the free velocity at the force instant and
//                the free "lock speed" (below), per sample;
//   (solver)     g from the laws, using the constant gains d velocity_j / d g_k and d lock_speed_j / d g_k:
//                an implicit friction law or a stick constraint at the bit is then a scalar equation;
//   complete(g)  the step with those forces.
// The lock speed is the quantity that equals the interface DOF's speed when the solver holds it at a given
// speed through the step (a stuck bit): the mean speed over the step (q_{k+1} - q_k) / dt for the central
// difference, the end velocity for Newmark. Holding it, rather than a velocity the scheme averages over two
// steps, keeps the held DOF free of the two-step (odd-even) oscillation.
//
// Work is batched: an IntegratorBlock holds a block of samples in structure-of-arrays layout (DOF i of
// sample s at [i * samples + s]); one virtual call advances the whole block. The plan (factorisation, gains,
// stability report) is immutable and shared by all threads.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "drillsim/status.hpp"

namespace drillsim {

/// The assembled model: dense M, C, K (ElementModel::assemble), their half bandwidth, and the interface DOFs.
struct StructuralSystem {
  Eigen::MatrixXd mass, damping, stiffness;
  std::size_t half_bandwidth = 0;
  std::vector<std::size_t> interface_dofs;
};

/// Natural frequencies of K phi = omega^2 M phi (generalised symmetric eigenproblem), ascending, and the modal
/// damping ratios zeta_k = phi_k^T C phi_k / (2 omega_k) of the mass-normalised modes (exact for Rayleigh
/// damping, eq 3.4, whose modes are those of the undamped system).
struct Spectrum {
  Eigen::VectorXd frequencies;     // rad/s
  Eigen::VectorXd damping_ratios;  // 1
};

/// Throws std::invalid_argument if M is not positive definite or K not positive semi-definite and symmetric.
[[nodiscard]] Spectrum undamped_spectrum(const StructuralSystem& system);

/// What an integrator found about the step size before running.
struct StabilityReport {
  double omega_min = 0.0, omega_max = 0.0;                    // rad/s: lowest and highest natural frequency
  double damping_ratio_at_max = 0.0;                          // modal damping ratio of the highest mode
  double dt_limit = std::numeric_limits<double>::infinity();  // s: largest stable step (inf: unconditional)
  double critical_frequency = 0.0;                            // rad/s: the mode that sets dt_limit
  double critical_damping_ratio = 0.0;                        // its damping ratio
  std::string rule;  // how dt_limit follows, e.g. "dt < 2 / omega_max (eq 3.12)"
};

/// Samples advanced step by step. All pointers: structure of arrays, `samples()` values per DOF.
class IntegratorBlock {
 public:
  IntegratorBlock() = default;
  IntegratorBlock(const IntegratorBlock&) = delete;
  IntegratorBlock& operator=(const IntegratorBlock&) = delete;
  virtual ~IntegratorBlock();

  [[nodiscard]] virtual std::size_t samples() const noexcept = 0;
  /// Initial displacement and velocity at t = 0 (n x samples each) and the load f(0) (n values, or null for
  /// none). The interface forces at t = 0 are taken as zero in the starting acceleration.
  virtual void start(const double* displacement, const double* velocity, const double* load) noexcept = 0;
  /// Free response of the next step with the load f (n values at the force instant, or null for none).
  virtual void predict(const double* load) noexcept = 0;
  /// After predict: free velocity at the force instant and free lock speed of interface DOF j (per sample).
  [[nodiscard]] virtual const double* free_velocity(std::size_t j) const noexcept = 0;
  [[nodiscard]] virtual const double* free_lock_speed(std::size_t j) const noexcept = 0;
  /// After predict: the free acceleration of interface DOF j over the step (the velocity change per unit time the
  /// step makes: (q_{k+1} - 2 q_k + q_{k-1}) / dt^2 for the central difference, a_{k+1} for Newmark). The force
  /// that makes it zero is the one that holds a DOF already moving at the lock speed, without the impulse that
  /// brings a DOF to that speed: the reaction a stuck bit must get from the rock (eq 3.6).
  [[nodiscard]] virtual const double* free_acceleration(std::size_t j) const noexcept = 0;
  /// Completes the step with the interface forces (m x samples, or null for all zero).
  virtual void complete(const double* forces) noexcept = 0;
  /// After complete(): the samples (flags, 1 = held) whose interface DOF j was held at a constant speed through
  /// the step just completed (a stuck bit, lock speed imposed). An integrator that carries the acceleration as
  /// state sets that DOF's acceleration to zero, its exact value at constant speed, so that the velocity jump of
  /// the step that started the hold does not ring on in the trapezoidal rule's undamped spurious mode (an
  /// alternating acceleration, and with it an alternating holding force). No-op for the central difference.
  virtual void hold(std::size_t j, const std::uint8_t* held) noexcept = 0;
  /// Number of completed steps.
  [[nodiscard]] virtual std::size_t steps() const noexcept = 0;
  /// State at the force instant of the last completed step (t_0 after start()): displacement and velocity of
  /// `dof` for every sample.
  virtual void displacement(std::size_t dof, double* out) const noexcept = 0;
  virtual void velocity(std::size_t dof, double* out) const noexcept = 0;
  /// False once any state value is not finite (checked over the whole block: call it at output times only).
  [[nodiscard]] virtual bool finite() const noexcept = 0;
};

/// An integrator prepared for one system and step: factorised once, shared by all threads.
class IntegrationPlan {
 public:
  IntegrationPlan() = default;
  IntegrationPlan(const IntegrationPlan&) = delete;
  IntegrationPlan& operator=(const IntegrationPlan&) = delete;
  virtual ~IntegrationPlan();

  [[nodiscard]] virtual double dt() const noexcept = 0;
  [[nodiscard]] virtual std::size_t dof_count() const noexcept = 0;
  [[nodiscard]] virtual std::size_t interface_count() const noexcept = 0;
  /// Where in the step the interface forces act and the velocity is known: 0 for the start (central
  /// difference: step k fixes the force and the centred velocity at t_k), 1 for the end (Newmark: t_{k+1}).
  [[nodiscard]] virtual double force_instant() const noexcept = 0;
  /// d velocity_j / d g_k and d lock_speed_j / d g_k, row-major m x m (1/(kg m^2) s for a rotation).
  [[nodiscard]] virtual const double* velocity_gain() const noexcept = 0;
  [[nodiscard]] virtual const double* lock_gain() const noexcept = 0;
  /// d acceleration_j / d g_k, row-major m x m.
  [[nodiscard]] virtual const double* acceleration_gain() const noexcept = 0;
  [[nodiscard]] virtual const StabilityReport& stability() const noexcept = 0;
  virtual Status make_block(std::size_t samples, std::unique_ptr<IntegratorBlock>& out) const noexcept = 0;
};

class TimeIntegrator {
 public:
  TimeIntegrator() = default;
  TimeIntegrator(const TimeIntegrator&) = delete;
  TimeIntegrator& operator=(const TimeIntegrator&) = delete;
  virtual ~TimeIntegrator();  // out of line (time_integrator.cpp): anchors the type_info for dynamic_cast

  /// One line naming the scheme and the seed's equations, for reports.
  [[nodiscard]] virtual std::string method() const = 0;
  /// Computes the spectrum, refuses a step above the stability limit (the message gives dt, the limit and
  /// `dt_key`, the config key the step came from), factorises and returns the plan.
  virtual Status plan(const StructuralSystem& system, double dt, const std::string& dt_key,
                      std::shared_ptr<const IntegrationPlan>& out) const noexcept = 0;
};

/// Optional beside IntegratorBlock (found by dynamic_cast on the block; additive to ABI 4): the displacement at the
/// force instant as a function of the interface forces, for a solver whose interface forces depend on the
/// displacement (a nonlinear spring f(q, q', t) entered through the interface DOFs, e.g. monte_carlo's
/// [integrator] path). After predict(), interface DOF j's displacement at the force instant is
///     free_displacement(j) + sum_k displacement_gain()[j * m + k] g_k
/// (central difference: q_k, gain 0; Newmark: q* + beta dt^2 a_free, gain beta dt^2 d a / d g).
class ForceInstantDisplacement {
 public:
  ForceInstantDisplacement() = default;
  ForceInstantDisplacement(const ForceInstantDisplacement&) = delete;
  ForceInstantDisplacement& operator=(const ForceInstantDisplacement&) = delete;
  virtual ~ForceInstantDisplacement();  // out of line: anchors the type_info for dynamic_cast

  [[nodiscard]] virtual const double* free_displacement(std::size_t j) const noexcept = 0;
  /// Row-major m x m: d displacement_j / d g_k (m/N, or rad/(N m) for a rotation).
  [[nodiscard]] virtual const double* displacement_gain() const noexcept = 0;
};

/// Optional beside IntegratorBlock (found by dynamic_cast on the block; additive to ABI 4): start() with per-sample
/// interface forces g_0 (m x samples) in the starting acceleration, M a_0 = f_0 + E g_0 - C v_0 - K q_0, for a solver
/// whose interface carries a force from t = 0 on (a controller's motor torque held over the first step). Without it
/// the start misses their impulse, g_0 dt / 2 for either scheme: a lasting momentum error where nothing damps it.
class InterfaceStart {
 public:
  InterfaceStart() = default;
  InterfaceStart(const InterfaceStart&) = delete;
  InterfaceStart& operator=(const InterfaceStart&) = delete;
  virtual ~InterfaceStart();  // out of line: anchors the type_info for dynamic_cast

  virtual void start_with_forces(const double* displacement, const double* velocity, const double* load,
                                 const double* forces) noexcept = 0;
};

/// A one-step scheme for systems driven by white noise or of first order (M w' = F(w, t) + e xi), a solver-side
/// plugin of kind `solver` used through monte_carlo's [integrator] slot: `euler_maruyama` and `stochastic_heun`.
/// The plugin steps (StochasticStepper below); the solver supplies the rates of its model (StochasticRates), with
/// whatever it imposes between the stages (a stuck contact's zero acceleration, a drive torque).
enum class StochasticSchemeKind { euler_maruyama, heun };

/// The rates of a block of samples, supplied by the solver to a StochasticStepper: a = q'' (second order) or w'
/// (first order) at (t, q, v), `values` = n x samples each in the solver's layout; q is null for a first-order
/// state. `stage` 0 is the step's start (t_k, the state), 1 a predictor (stochastic Heun's, at t_{k+1}).
class StochasticRates {
 public:
  StochasticRates() = default;
  StochasticRates(const StochasticRates&) = delete;
  StochasticRates& operator=(const StochasticRates&) = delete;

  virtual Status rates(int stage, double time, const double* displacement, const double* velocity,
                       double* rate) noexcept = 0;

 protected:
  ~StochasticRates() = default;
};

/// One step of a block from t to t + dt. The state is updated in place; the scratch arrays (values each, owned by
/// the solver so that a step allocates nothing) receive the rates and the predictor. The random force is held over
/// the step inside the solver's rates (xi dt is the Wiener increment).
struct StochasticStep {
  std::size_t values = 0;          // n x samples
  double time = 0.0, dt = 0.0;     // s
  double* displacement = nullptr;  // q (null: a first-order state)
  double* velocity = nullptr;      // v, or the first-order state w
  double* rate = nullptr;          // scratch: a at the step's start
  double *predicted_rate = nullptr, *predicted_displacement = nullptr, *predicted_velocity = nullptr;  // scratch
};

/// Optional beside StochasticScheme (found by dynamic_cast on the plugin; additive to ABI 4): the scheme's step.
class StochasticStepper {
 public:
  StochasticStepper() = default;
  StochasticStepper(const StochasticStepper&) = delete;
  StochasticStepper& operator=(const StochasticStepper&) = delete;
  virtual ~StochasticStepper();  // out of line: anchors the type_info for dynamic_cast

  virtual Status step(StochasticRates& rates, const StochasticStep& step) const noexcept = 0;
};

/// The two schemes' steps (the plugins' StochasticStepper, and a solver's default without an [integrator]):
///   euler_maruyama, second order: v += dt a(q, v); q += dt v   (semi-implicit: stable for omega dt < 2)
///   euler_maruyama, first order:  w += dt a(w)
///   heun: predictor z~ = z + dt F(z) + G xi dt, corrector z += dt (F(z) + F(z~)) / 2 + G xi dt, the same random
///         force in both (additive noise: weak order 2 for smooth F; Kloeden & Platen 1992, sec. 15.1)
Status euler_maruyama_step(StochasticRates& rates, const StochasticStep& step) noexcept;
Status stochastic_heun_step(StochasticRates& rates, const StochasticStep& step) noexcept;

class StochasticScheme {
 public:
  StochasticScheme() = default;
  StochasticScheme(const StochasticScheme&) = delete;
  StochasticScheme& operator=(const StochasticScheme&) = delete;
  virtual ~StochasticScheme();  // out of line: anchors the type_info for dynamic_cast

  [[nodiscard]] virtual StochasticSchemeKind scheme_kind() const noexcept = 0;
  /// One line naming the scheme and its weak order, for reports.
  [[nodiscard]] virtual std::string method() const = 0;
};

/// The message every integrator gives for a step above its limit (names the key, dt, the limit and the rule).
[[nodiscard]] std::string step_too_large_message(const std::string& dt_key, double dt, const StabilityReport& report);

/// Checks a StructuralSystem's shape: square matrices of one size, interface DOFs in range and distinct, a band
/// no wider than half_bandwidth. Returns an invalid_parameter Status naming the problem.
[[nodiscard]] Status check_system(const StructuralSystem& system);

}  // namespace drillsim
