// [fem] The time integrators central_difference and newmark (drillsim/time_integrator.hpp): the stability
// limit (eq 3.12 and its damping correction) found from omega_max and shown to be sharp, agreement of the
// banded increment form with the seed's literal recursion (eqs 3.13-3.16), second-order accuracy against the
// exact modal solution, the interface-force gains, and the static twist under a bit torque.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>

#include "fem/fem_test_support.hpp"

namespace {

using namespace drillsim::test::fem;
using drillsim::IntegrationPlan;
using drillsim::IntegratorBlock;
using drillsim::StructuralSystem;
using drillsim::TimeIntegrator;
using drillsim::test::make_plugin;

std::shared_ptr<drillsim::Solver> integrator_plugin(const std::string& name,
                                                    std::map<std::string, drillsim::Value> p = {}) {
  return make_plugin<drillsim::Solver>(name, p);
}

const TimeIntegrator& as_integrator(const drillsim::Solver& s) { return dynamic_cast<const TimeIntegrator&>(s); }

std::shared_ptr<const IntegrationPlan> plan(const TimeIntegrator& integrator, const StructuralSystem& system,
                                            double dt) {
  std::shared_ptr<const IntegrationPlan> out;
  const drillsim::Status status = integrator.plan(system, dt, "solver.dt", out);
  if (!status) throw std::runtime_error(status.message());
  return out;
}

/// Free vibration from an initial displacement in the highest mode; returns the largest |q| of the bit over the
/// last quarter of the run relative to the start (< 1: the mode decays or stays bounded below its start).
double growth(const TimeIntegrator& integrator, const StructuralSystem& system, double dt, std::size_t steps) {
  auto p = plan(integrator, system, dt);
  std::unique_ptr<IntegratorBlock> block;
  REQUIRE(p->make_block(1, block));
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(system.stiffness, system.mass);
  const Eigen::VectorXd q0 = modes.eigenvectors().col(system.mass.rows() - 1);
  const Eigen::VectorXd v0 = Eigen::VectorXd::Zero(q0.size());
  block->start(q0.data(), v0.data(), nullptr);
  double largest = 0.0;
  std::vector<double> q(1);
  for (std::size_t k = 0; k < steps; ++k) {
    block->predict(nullptr);
    block->complete(nullptr);
    block->displacement(static_cast<std::size_t>(q0.size() - 1), q.data());
    if (4 * k >= 3 * steps) largest = std::max(largest, std::abs(q[0]));
    if (!std::isfinite(largest)) return largest;
  }
  return largest / std::abs(q0(q0.size() - 1));
}

}  // namespace

TEST_CASE("central difference: dt above 2 / omega_max is refused naming solver.dt; the limit is sharp", "[fem]") {
  auto model = make_plugin<drillsim::ElementModel>("torsional_bar", {{"rayleigh_alpha", 0.0}, {"rayleigh_beta", 0.0}});
  const StructuralSystem system = structural_system(*model);
  auto cd = integrator_plugin("central_difference");
  const drillsim::Spectrum spectrum = drillsim::undamped_spectrum(system);
  const double omega_max = spectrum.frequencies(spectrum.frequencies.size() - 1);
  // Collar elements of 20 m, consistent mass: omega_max ~ 2 sqrt(3) c / l_e (the element's own limit, eq 3.12).
  CHECK(omega_max == Approx(2.0 * std::sqrt(3.0) * std::sqrt(7.6923e10 / 7850.0) / 20.0).epsilon(0.01));
  const double limit = 2.0 / omega_max;
  std::shared_ptr<const IntegrationPlan> out;
  const drillsim::Status refused = as_integrator(*cd).plan(system, 1.001 * limit, "solver.dt", out);
  REQUIRE_FALSE(refused);
  CAPTURE(refused.message());
  CHECK_THAT(refused.message(), Catch::Contains("'solver.dt' = 0.0037"));
  CHECK_THAT(refused.message(), Catch::Contains("stability limit 0.0037"));
  CHECK_THAT(refused.message(), Catch::Contains("omega_max = 540"));
  CHECK(plan(as_integrator(*cd), system, 0.999 * limit)->stability().dt_limit == Approx(limit).epsilon(1e-12));
  // Just below the limit the highest mode stays bounded over ~3000 of its periods.
  CHECK(growth(as_integrator(*cd), system, 0.999 * limit, 20000) < 1.01);
}

TEST_CASE("one mode at any damping: the integrators' limits are 2 / w (centred) and (2 / w)(sqrt(1 + z^2) - z)",
          "[fem]") {
  // A single DOF with w = 100 rad/s, so each integrator's planned limit and its free vibration just below the
  // limit are those of the modal recursion (centred: (1 + z w dt) x+ - (2 - w^2 dt^2) x + (1 - z w dt) x- = 0;
  // lagged: x+ - (2 - 2 z w dt - w^2 dt^2) x + (1 - 2 z w dt) x- = 0), whose roots reach the unit circle there.
  const double w = 100.0;
  auto centred = integrator_plugin("central_difference");
  auto lagged = integrator_plugin("central_difference", {{"damping_form", std::string("lagged")}});
  for (double zeta : {0.0, 0.05, 1.0, 4.7}) {
    CAPTURE(zeta);
    StructuralSystem system;
    system.mass = Eigen::MatrixXd::Constant(1, 1, 1.0);
    system.damping = Eigen::MatrixXd::Constant(1, 1, 2.0 * zeta * w);
    system.stiffness = Eigen::MatrixXd::Constant(1, 1, w * w);
    system.half_bandwidth = 0;
    system.interface_dofs = {0};
    const double centred_limit = plan(as_integrator(*centred), system, 1e-5)->stability().dt_limit;
    const double lagged_limit = plan(as_integrator(*lagged), system, 1e-5)->stability().dt_limit;
    CHECK(centred_limit == Approx(2.0 / w).epsilon(1e-12));
    CHECK(lagged_limit == Approx(2.0 / w * (std::sqrt(1.0 + zeta * zeta) - zeta)).epsilon(1e-12));
    // Just below each limit the mode stays bounded (undamped) or decays.
    const double bound = zeta == 0.0 ? 1.01 : 1.0;
    CHECK(growth(as_integrator(*centred), system, 0.995 * centred_limit, 4000) < bound);
    CHECK(growth(as_integrator(*lagged), system, 0.995 * lagged_limit, 4000) < bound);
    std::shared_ptr<const IntegrationPlan> out;
    CHECK_FALSE(as_integrator(*lagged).plan(system, 1.005 * lagged_limit, "solver.dt", out));
    CHECK_FALSE(as_integrator(*centred).plan(system, 1.005 * centred_limit, "solver.dt", out));
  }
}

TEST_CASE("lagged damping: the limit carries the damping correction (2 / omega)(sqrt(1 + zeta^2) - zeta)", "[fem]") {
  auto model = make_plugin<drillsim::ElementModel>("torsional_bar", {{"mass", std::string("lumped")}});
  const StructuralSystem system = structural_system(*model);
  auto lagged = integrator_plugin("central_difference", {{"damping_form", std::string("lagged")}});
  auto centred = integrator_plugin("central_difference");
  const drillsim::Spectrum spectrum = drillsim::undamped_spectrum(system);
  double expected = 1e9;
  for (Eigen::Index k = 0; k < spectrum.frequencies.size(); ++k) {
    const double w = spectrum.frequencies(k), z = spectrum.damping_ratios(k);
    // Rayleigh damping (eq 3.4): zeta = alpha / (2 w) + beta w / 2 exactly.
    CHECK(z == Approx(0.03 / (2.0 * w) + 0.03 * w / 2.0).epsilon(1e-9));
    expected = std::min(expected, 2.0 / w * (std::sqrt(1.0 + z * z) - z));
  }
  const double limit = plan(as_integrator(*lagged), system, 1e-5)->stability().dt_limit;
  CHECK(limit == Approx(expected).epsilon(1e-12));
  // beta = 0.03 s makes the highest modes overdamped (zeta ~ 4.7): the corrected limit is ~10 times shorter
  // than 2 / omega_max, and still above the seed's dt = 2e-4 s.
  const double undamped_limit = plan(as_integrator(*centred), system, 1e-5)->stability().dt_limit;
  CHECK(limit < 0.15 * undamped_limit);
  CHECK(limit > 2e-4);
  std::shared_ptr<const IntegrationPlan> out;
  const drillsim::Status refused = as_integrator(*lagged).plan(system, 1.01 * limit, "solver.dt", out);
  REQUIRE_FALSE(refused);
  CHECK_THAT(refused.message(), Catch::Contains("damping correction"));
  // The limit is sharp: just below it the highest mode decays, just above it (dt from the centred plan, which
  // accepts it) the lagged recursion is unstable. The centred form stays stable at the same step.
  CHECK(growth(as_integrator(*lagged), system, 0.995 * limit, 4000) < 1.0);
  CHECK(growth(as_integrator(*centred), system, 1.005 * limit, 4000) < 1.0);
}

TEST_CASE("the banded increment form equals the seed's recursion q+ = dt^2 N1 T + N2 q + N3 q- (eqs 3.13-3.16)",
          "[fem]") {
  auto model = make_plugin<drillsim::ElementModel>("torsional_bar");
  const StructuralSystem system = structural_system(*model);
  auto cd = integrator_plugin("central_difference");
  const double dt = 2e-4;
  auto p = plan(as_integrator(*cd), system, dt);
  std::unique_ptr<IntegratorBlock> block;
  REQUIRE(p->make_block(3, block));
  const auto n = system.mass.rows();
  // Three samples with different bit torques T_i(t) = T0 + A sin(w t + phase).
  const auto torque = [](std::size_t s, double t) { return 3e4 + 5e3 * std::sin(30.0 * t + static_cast<double>(s)); };
  std::vector<double> q0(n * 3, 0.0), v0(n * 3, 0.0);
  block->start(q0.data(), v0.data(), nullptr);
  // The literal recursion with dense matrices, started from the block's own q_{-1} (its first step's q_0 - d_0).
  const Eigen::MatrixXd N1 = (system.mass + 0.5 * dt * system.damping).inverse();
  const Eigen::MatrixXd N2 = N1 * (2.0 * system.mass - dt * dt * system.stiffness);
  const Eigen::MatrixXd N3 = N1 * (0.5 * dt * system.damping - system.mass);
  std::vector<Eigen::VectorXd> q(3, Eigen::VectorXd::Zero(n)), q_old(3, Eigen::VectorXd::Zero(n));
  std::vector<double> out(3), forces(3);
  double worst = 0.0;
  for (std::size_t k = 0; k < 2000; ++k) {
    const double t = static_cast<double>(k) * dt;
    for (std::size_t s = 0; s < 3; ++s) forces[s] = torque(s, t);
    block->predict(nullptr);
    block->complete(forces.data());
    for (std::size_t s = 0; s < 3; ++s) {
      Eigen::VectorXd T = Eigen::VectorXd::Zero(n);
      T(n - 1) = forces[s];
      const Eigen::VectorXd next = dt * dt * N1 * T + N2 * q[s] + N3 * q_old[s];
      q_old[s] = q[s];
      q[s] = next;
    }
    if (k + 1 < 2000) continue;
    // After the last step the block reports q at t_k (its force instant); q_old holds the same instant here.
    for (std::size_t s = 0; s < 3; ++s) {
      for (Eigen::Index i = 0; i < n; ++i) {
        block->displacement(static_cast<std::size_t>(i), out.data());
        worst = std::max(worst, std::abs(out[s] - q_old[s](i)) / (1.0 + std::abs(q_old[s](i))));
      }
    }
  }
  CHECK(worst < 1e-10);
}

TEST_CASE("second-order accuracy against the exact modal solution, both integrators", "[fem]") {
  // A small damped string; the bit's free vibration from a static twist, compared with the modal solution.
  auto model = make_plugin<drillsim::ElementModel>(
      "torsional_bar", {{"sections", std::vector<drillsim::ParameterSet>{section(1000.0, 0.127, 0.095, 4),
                                                                         section(200.0, 0.2286, 0.0762, 2)}}});
  const StructuralSystem system = structural_system(*model);
  const auto n = system.mass.rows();
  Eigen::VectorXd load = Eigen::VectorXd::Zero(n);
  load(n - 1) = 4e4;
  const Eigen::VectorXd q0 = system.stiffness.ldlt().solve(load);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(system.stiffness, system.mass);
  const Eigen::MatrixXd Phi = modes.eigenvectors();  // Phi^T M Phi = I
  const Eigen::VectorXd eta0 = Phi.transpose() * system.mass * q0;
  const double T = 2.0;
  Eigen::VectorXd exact = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < n; ++k) {  // each mode: eta'' + 2 z w eta' + w^2 eta = 0, eta(0) = eta0, eta'(0) = 0
    const double w = std::sqrt(modes.eigenvalues()(k));
    const double z = 0.03 / (2.0 * w) + 0.03 * w / 2.0;
    double eta = 0.0;
    if (z < 1.0) {
      const double wd = w * std::sqrt(1.0 - z * z);
      eta = std::exp(-z * w * T) * (std::cos(wd * T) + z * w / wd * std::sin(wd * T)) * eta0(k);
    } else {
      const double r = w * std::sqrt(z * z - 1.0), s1 = -z * w + r, s2 = -z * w - r;
      eta = (s2 * std::exp(s1 * T) - s1 * std::exp(s2 * T)) / (s2 - s1) * eta0(k);
    }
    exact += Phi.col(k) * eta;
  }
  for (const std::string name : {"central_difference", "newmark"}) {
    CAPTURE(name);
    auto integrator = integrator_plugin(name);
    std::vector<double> errors;
    for (double dt : {4e-3, 2e-3, 1e-3}) {
      auto p = plan(as_integrator(*integrator), system, dt);
      std::unique_ptr<IntegratorBlock> block;
      REQUIRE(p->make_block(1, block));
      const Eigen::VectorXd v0 = Eigen::VectorXd::Zero(n);
      block->start(q0.data(), v0.data(), nullptr);
      const auto steps = static_cast<std::size_t>(std::llround(T / dt));
      // The force instant is t_k (central difference) or t_{k+1} (Newmark): step until it reaches T.
      const std::size_t needed = p->force_instant() > 0.5 ? steps : steps + 1;
      for (std::size_t k = 0; k < needed; ++k) {
        block->predict(nullptr);
        block->complete(nullptr);
      }
      double q = 0.0;
      block->displacement(static_cast<std::size_t>(n - 1), &q);
      errors.push_back(std::abs(q - exact(n - 1)));
    }
    CAPTURE(errors);
    CHECK(std::log2(errors[1] / errors[2]) == Approx(2.0).margin(0.15));
    CHECK(errors[2] < 1e-3 * std::abs(q0(n - 1)));
  }
}

TEST_CASE("a constant bit torque gives the exact static twist through either integrator", "[fem]") {
  auto model = make_plugin<drillsim::ElementModel>(
      "torsional_bar", {{"sections", std::vector<drillsim::ParameterSet>{section(1000.0, 0.127, 0.095, 10),
                                                                         section(200.0, 0.2286, 0.0762, 5)}},
                        {"rayleigh_alpha", 3.0}});
  const StructuralSystem system = structural_system(*model);
  const double T = 3.8e4;
  const double pipe = T * 1000.0 / (7.6923e10 * polar_moment(0.127, 0.095));
  const double collar = T * 200.0 / (7.6923e10 * polar_moment(0.2286, 0.0762));
  for (const std::string name : {"central_difference", "newmark"}) {
    CAPTURE(name);
    auto integrator = integrator_plugin(name);
    auto p = plan(as_integrator(*integrator), system, 2e-3);
    std::unique_ptr<IntegratorBlock> block;
    REQUIRE(p->make_block(2, block));
    std::vector<double> zero(15 * 2, 0.0), forces{T, T};
    block->start(zero.data(), zero.data(), nullptr);
    for (std::size_t k = 0; k < 20000; ++k) {  // 40 s: e^(-alpha t / 2) = e^-60
      block->predict(nullptr);
      block->complete(forces.data());
    }
    std::vector<double> joint(2), bit(2), speed(2);
    block->displacement(9, joint.data());
    block->displacement(14, bit.data());
    block->velocity(14, speed.data());
    CHECK(joint[1] == Approx(pipe).epsilon(1e-9));
    CHECK(bit[1] - joint[1] == Approx(collar).epsilon(1e-7));
    CHECK(std::abs(speed[0]) < 1e-9);
  }
}

TEST_CASE("interface gains: the free prediction plus gain times force is the completed step", "[fem]") {
  auto model = make_plugin<drillsim::ElementModel>("torsional_bar");
  const StructuralSystem system = structural_system(*model);
  for (const std::string name : {"central_difference", "newmark"}) {
    CAPTURE(name);
    auto integrator = integrator_plugin(name);
    auto p = plan(as_integrator(*integrator), system, 2e-4);
    std::unique_ptr<IntegratorBlock> block;
    REQUIRE(p->make_block(1, block));
    std::vector<double> q(30, 0.1), v(30, 2.0);
    block->start(q.data(), v.data(), nullptr);
    block->predict(nullptr);
    block->complete(nullptr);
    block->predict(nullptr);
    const double free_velocity = block->free_velocity(0)[0], free_lock = block->free_lock_speed(0)[0];
    const double force = 2.5e4;
    block->complete(&force);
    double velocity = 0.0;
    block->velocity(29, &velocity);
    CHECK(velocity == Approx(free_velocity + p->velocity_gain()[0] * force).epsilon(1e-12));
    // The lock speed: the mean speed over the step (central difference) or the end velocity (Newmark).
    block->predict(nullptr);
    const double lock_force = 1e4;
    const double expected_lock = block->free_lock_speed(0)[0] + p->lock_gain()[0] * lock_force;
    block->complete(&lock_force);
    double after = 0.0;
    if (p->force_instant() < 0.5) {
      // Central difference: the lock speed is (q_{k+1} - q_k) / dt; q_k is reported now, q_{k+1} after the next
      // step (which does not change it).
      double before = 0.0;
      block->displacement(29, &before);
      block->predict(nullptr);
      block->complete(nullptr);
      block->displacement(29, &after);
      CHECK((after - before) / 2e-4 == Approx(expected_lock).epsilon(1e-9));
    } else {
      block->velocity(29, &after);  // Newmark: v_{k+1}
      CHECK(after == Approx(expected_lock).epsilon(1e-12));
    }
    CHECK(std::isfinite(free_lock));
  }
}

TEST_CASE("newmark refuses a conditionally stable (beta, gamma) and the integrators refuse to run as solvers",
          "[fem]") {
  CHECK_THROWS_WITH(make_plugin<drillsim::Solver>("newmark", {{"beta", 0.1}, {"gamma", 0.5}}),
                    Catch::Contains("'beta' = 0.1") && Catch::Contains("2 beta >= gamma"));
  Context context;
  for (const std::string name : {"central_difference", "newmark"}) {
    auto solver = make_plugin<drillsim::Solver>(name);
    const drillsim::Status status = solver->run(context);
    CHECK_FALSE(status);
    CHECK_THAT(status.message(), Catch::Contains("[integrator]"));
  }
}
