// The stochastic Newmark recursion (eqs 5.33-5.44): (1) the band / rank-one implementation against the seed's
// block matrices A1, A2, A3 (eqs 5.38-5.40) and its correlation recursion (eq 5.42) built densely, on a short
// string with the nonlinear drag bit re-linearised every step; (2) on the seed's string at medium load with the
// bit's static stiffness (a linear system) against the exact discrete covariance map (Van Loan), and the nonlinear
// Newmark Monte Carlo against the same exact covariance within its standard errors.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/linear_response.hpp>
#include <drillsim/statistics.hpp>

#include "at/at_test_support.hpp"
#include "engines/axial_torsional/monte_carlo_study.hpp"
#include "engines/axial_torsional/stochastic_newmark.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::at;
using drillsim::at::BitLineariser;
using drillsim::at::EquivalentLinearSystem;
using drillsim::at::GaussianState;
using drillsim::at::RowMatrix;

constexpr double two_pi = 2.0 * pi;

ParameterSet section(double outer, double inner, double length, std::int64_t elements) {
  ParameterSet s;
  s.set("name", std::string("section"));
  s.set("outer_diameter", outer);
  s.set("inner_diameter", inner);
  s.set("length", length);
  s.set("elements", elements);
  return s;
}

GaussianState initial_state(const drillsim::at::Study& study) {
  const auto n = static_cast<Eigen::Index>(study.system.dofs);
  GaussianState s;
  s.mean = Eigen::VectorXd::Zero(2 * n);
  s.mean.head(n) = study.initial.displacement;
  s.covariance = RowMatrix::Zero(2 * n, 2 * n);
  return s;
}

TEST_CASE("band + Sherman-Morrison stochastic Newmark equals the seed's dense eqs 5.38-5.42", "[at]") {
  // 100 m of pipe in 3 elements over 50 m of collar in 2 (11 DOFs), 8 kN on the bit and S0 = 4e5: the bit
  // bounces, so k_e and the offsets change every step (eqs 5.22-5.31).
  const std::vector<ParameterSet> sections{section(0.127, 0.095, 100.0, 3), section(0.2286, 0.0762, 50.0, 2)};
  SeedStudy s = make_seed_study({{"sections", sections}, {"weight_on_bit", 8e3}}, 4e5,
                                {{"duration", 0.06}, {"report_time", 0.06}});
  REQUIRE(s.status.is_ok());
  const auto& study = s.study;
  const auto n = static_cast<Eigen::Index>(study.system.dofs);
  REQUIRE(n == 11);
  const double dt = study.grid.dt, S0 = 4e5;
  BitLineariser lineariser(study.system, study.system.load, {});
  drillsim::at::StochasticNewmark scheme(*s.study.step, {study.noise_dof, S0});

  GaussianState band = initial_state(study), dense = initial_state(study);
  Eigen::MatrixXd R = dense.mean * dense.mean.transpose();  // correlation matrix, eq 5.43
  const Eigen::MatrixXd& M = study.system.mass;
  const Eigen::MatrixXd& C = study.system.damping;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  B(study.noise_dof, study.noise_dof) = std::sqrt(two_pi * S0);  // eq A4
  double worst_cov = 0.0, worst_mean = 0.0, k_first = 0.0, k_last = 0.0, worst_speed_slope = 0.0;
  for (int step = 0; step < 300; ++step) {
    EquivalentLinearSystem eq_band, eq_dense;
    REQUIRE(lineariser(band, 0, eq_band));
    REQUIRE(scheme.advance(band, eq_band));
    REQUIRE(lineariser(dense, 0, eq_dense));
    if (step == 0) k_first = lineariser.expectation().weight_on_bit_slope;
    k_last = lineariser.expectation().weight_on_bit_slope;
    Eigen::MatrixXd K = study.system.stiffness, C_eq = C;
    for (const auto& [row, value] : eq_dense.stiffness.entries) K(row, eq_dense.stiffness.column) += value;
    // TOB's slope with the bit speed, a damping at the bit (our addition; rank two with the stiffness column),
    // and the load of eq 5.20 with its speed term, written here from the law's expectations rather than taken from
    // the lineariser: a wrong sign or DOF there makes the band scheme leave this reference.
    const BitRockExpectation& x = lineariser.expectation();
    const auto a_dof = static_cast<Eigen::Index>(study.system.bit_axial);
    const auto t_dof = static_cast<Eigen::Index>(study.system.bit_torsional);
    C_eq(t_dof, t_dof) += x.torque_on_bit_speed_slope;
    worst_speed_slope = std::max(worst_speed_slope, std::abs(x.torque_on_bit_speed_slope));
    Eigen::VectorXd load = study.system.load;
    load(a_dof) -= x.weight_on_bit - x.weight_on_bit_slope * dense.mean(a_dof);
    load(t_dof) -= x.torque_on_bit - x.torque_on_bit_slope * dense.mean(a_dof) -
                   x.torque_on_bit_speed_slope * dense.mean(n + t_dof);
    Eigen::MatrixXd L(2 * n, 2 * n), Rm(2 * n, 2 * n), Z2 = Eigen::MatrixXd::Zero(2 * n, 2 * n),
                                                       Z3 = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    L << C_eq + 0.5 * dt * K, M, M, -0.5 * dt * M;  // eq 5.38, left factor
    Rm << C_eq - 0.5 * dt * K, M, M, 0.5 * dt * M;
    Z2.topLeftCorner(n, n) = 0.5 * dt * I;  // eq 5.39
    Z2.topRightCorner(n, n) = 0.5 * dt * I;
    Z3.topLeftCorner(n, n) = std::sqrt(dt) * B;  // eq 5.40 with the shared notes' sqrt(12)
    Z3.bottomRightCorner(n, n) = B * dt * std::sqrt(dt) / std::sqrt(12.0);
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(L);
    const Eigen::MatrixXd A1 = lu.solve(Rm), A2 = lu.solve(Z2), A3 = lu.solve(Z3);
    Eigen::VectorXd H(2 * n);
    H << load, load;  // F_n = F_n+1: the offsets of the previous step's moments
    const Eigen::VectorXd m = dense.mean;
    const Eigen::VectorXd a2h = A2 * H;
    R = A1 * R * A1.transpose() + a2h * a2h.transpose() + A3 * A3.transpose() + A1 * m * a2h.transpose() +
        a2h * m.transpose() * A1.transpose();  // eq 5.42
    dense.mean = A1 * m + a2h;                 // eq 5.44
    dense.covariance = R - dense.mean * dense.mean.transpose();
    const double scale = band.covariance.cwiseAbs().maxCoeff();
    worst_cov =
        std::max(worst_cov, (dense.covariance - Eigen::MatrixXd(band.covariance)).cwiseAbs().maxCoeff() / scale);
    worst_mean = std::max(worst_mean, (dense.mean - band.mean).cwiseAbs().maxCoeff() / band.mean.cwiseAbs().maxCoeff());
  }
  const auto a = static_cast<Eigen::Index>(study.system.bit_axial);
  CHECK(k_last < 0.95 * k_first);  // the linearisation moved: bounce probability grew from 0
  CHECK(worst_speed_slope > 0.0);  // the damping update was exercised (the law weakens with speed)
  CHECK(worst_mean < 1e-11);
  // Eq 5.42 subtracts two numbers of size mean^2 (the static twist, ~1 rad) to get the covariance, so the dense
  // correlation form loses ~mean^2 / cov_max digits; 1e-6 of the largest covariance entry is within that.
  CHECK(worst_cov < 1e-6);
  CHECK(band.covariance(a, a) == Approx(dense.covariance(a, a)).epsilon(1e-8));
}

/// The seed's string at medium load with the bit's static slopes: K_eq fixed, a linear system.
struct LinearSeed {
  SeedStudy seed;
  EquivalentLinearSystem system;
  Eigen::MatrixXd stiffness;
};
LinearSeed linear_seed(double duration) {
  LinearSeed out{
      make_seed_study(model_parameters(0.807), 1e5, {{"duration", duration}, {"report_time", duration}}), {}, {}};
  REQUIRE(out.seed.status.is_ok());
  const auto& st = out.seed.study;
  const auto& f = st.initial.bit;
  const double d0 = st.initial.depth_of_cut;
  out.system.stiffness.column = st.system.bit_axial;
  out.system.stiffness.entries = {{st.system.bit_axial, f.weight_slope}, {st.system.bit_torsional, f.torque_slope}};
  out.system.load = st.system.load;
  out.system.load(static_cast<Eigen::Index>(st.system.bit_axial)) -= f.weight_on_bit - f.weight_slope * d0;
  out.system.load(static_cast<Eigen::Index>(st.system.bit_torsional)) -= f.torque_on_bit - f.torque_slope * d0;
  out.stiffness = st.system.stiffness;
  out.stiffness(st.system.bit_axial, st.system.bit_axial) += f.weight_slope;
  out.stiffness(st.system.bit_torsional, st.system.bit_axial) += f.torque_slope;
  return out;
}

/// Exact covariance after `steps` (a power of two) steps of dt from a deterministic start: the one-step map
/// P <- Phi P Phi^T + Qd (Van Loan) composed with itself by doubling. The map is taken over one step: Van Loan's
/// block exponential holds exp(-A T), which overflows for the string's fast, heavily damped modes
/// (beta omega_max^2 = 8e4 /s) when T is long, but is e^16 at most over dt = 2e-4 s.
Eigen::MatrixXd exact_covariance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, double dt, std::size_t steps) {
  REQUIRE((steps & (steps - 1)) == 0);
  linear::DiscreteMap map = linear::discrete_covariance_map(A, Q, dt);
  REQUIRE(map.noise_covariance.allFinite());
  for (std::size_t k = 1; k < steps; k *= 2) {
    map.noise_covariance = map.transition * map.noise_covariance * map.transition.transpose() + map.noise_covariance;
    map.transition = map.transition * map.transition;
  }
  return map.noise_covariance;
}

TEST_CASE("linear system (medium load): stochastic Newmark covariance vs the exact Van Loan map", "[at]") {
  const double duration = 1024 * 2e-4;
  LinearSeed lin = linear_seed(duration);
  auto& study = lin.seed.study;
  const std::size_t steps = study.grid.steps;
  drillsim::at::StochasticNewmark scheme(*study.step, {study.noise_dof, 1e5});
  GaussianState state = initial_state(study);
  auto fixed = [&](const GaussianState&, std::size_t, EquivalentLinearSystem& out) {
    out = lin.system;
    return Status::ok();
  };
  REQUIRE(scheme.run(state, steps, fixed, [](std::size_t, const GaussianState&) { return Status::ok(); }));
  const Eigen::MatrixXd A = linear::state_matrix(study.system.mass, study.system.damping, lin.stiffness);
  const Eigen::MatrixXd Q = linear::force_noise_intensity(study.system.mass, study.noise_dof, 1e5);
  const Eigen::MatrixXd exact = exact_covariance(A, Q, study.grid.dt, steps);
  const auto n = static_cast<Eigen::Index>(study.system.dofs);
  const auto a = static_cast<Eigen::Index>(study.system.bit_axial),
             t = static_cast<Eigen::Index>(study.system.bit_torsional);
  // The mean stays at the static state (the load balances the linearised bit forces there).
  CHECK((state.mean.head(n) - study.initial.displacement).cwiseAbs().maxCoeff() < 1e-12);
  // Trapezoidal rule vs exact: O((omega dt)^2) on the resolved modes; measured 1e-5 relative on these entries.
  CHECK(state.covariance(a, a) == Approx(exact(a, a)).epsilon(2e-4));
  CHECK(state.covariance(n + t, n + t) == Approx(exact(n + t, n + t)).epsilon(2e-4));
  CHECK(state.covariance(t, a) == Approx(exact(t, a)).epsilon(2e-4));
  CHECK(state.covariance(n + t, a) == Approx(exact(n + t, a)).epsilon(1e-3));
  // The displacement block and the torsional velocities, relative to each block's largest entry.
  const double q = exact.topLeftCorner(n, n).cwiseAbs().maxCoeff();
  CHECK((Eigen::MatrixXd(state.covariance.topLeftCorner(n, n)) - exact.topLeftCorner(n, n)).cwiseAbs().maxCoeff() <
        1e-3 * q);
  double torsional_error = 0.0, torsional_scale = 0.0;
  for (Eigen::Index i = n + 2; i < 2 * n; i += 2)
    for (Eigen::Index j = n + 2; j < 2 * n; j += 2) {
      torsional_error = std::max(torsional_error, std::abs(state.covariance(i, j) - exact(i, j)));
      torsional_scale = std::max(torsional_scale, std::abs(exact(i, j)));
    }
  CHECK(torsional_error < 1e-3 * torsional_scale);
  // The same from the statistical linearisation of the real law: at medium load it is linear to 1e-4.
  drillsim::at::StochasticNewmarkResult sl;
  REQUIRE(drillsim::at::run_stochastic_newmark(*lin.seed.context, study, {}, sl));
  CHECK(sl.records.back().state.depth_of_cut_std == Approx(std::sqrt(exact(a, a))).epsilon(1e-3));
  CHECK(sl.records.back().state.angular_velocity_std == Approx(std::sqrt(exact(n + t, n + t))).epsilon(1e-3));
}

TEST_CASE("regression: the bit's axial velocity variance from stochastic Newmark is 2.2 x exact at dt = 2e-4",
          "[at][regression]") {
  // A regression pin, not an independent reference: 2.2 is this scheme's own number, measured when the SN solver
  // was written (docs/axial-torsional.md), and explained there. The bit's axial velocity is the one quantity
  // dt = 2e-4 does not resolve: beta K makes modes decaying at up to beta omega_max^2 = 8e4 /s, which the
  // trapezoidal rule (A- but not L-stable) damps with factor -0.78 per step instead of e^-16, and the DOF the
  // noise hits sees them. The ratio converges as dt^2 (1.08 at dt = 5e-5, 1.005 at 1.25e-5).
  const double duration = 1024 * 2e-4;
  LinearSeed lin = linear_seed(duration);
  auto& study = lin.seed.study;
  drillsim::at::StochasticNewmark scheme(*study.step, {study.noise_dof, 1e5});
  GaussianState state = initial_state(study);
  auto fixed = [&](const GaussianState&, std::size_t, EquivalentLinearSystem& out) {
    out = lin.system;
    return Status::ok();
  };
  REQUIRE(scheme.run(state, study.grid.steps, fixed, [](std::size_t, const GaussianState&) { return Status::ok(); }));
  const Eigen::MatrixXd A = linear::state_matrix(study.system.mass, study.system.damping, lin.stiffness);
  const Eigen::MatrixXd Q = linear::force_noise_intensity(study.system.mass, study.noise_dof, 1e5);
  const Eigen::MatrixXd exact = exact_covariance(A, Q, study.grid.dt, study.grid.steps);
  const auto n = static_cast<Eigen::Index>(study.system.dofs), a = static_cast<Eigen::Index>(study.system.bit_axial);
  CHECK(state.covariance(n + a, n + a) / exact(n + a, n + a) == Approx(2.2).epsilon(0.1));
}

namespace {

/// The nonlinear Newmark Monte Carlo of the linearised system against the exact covariance (Van Loan), within
/// k = 4 standard errors; `resolution` is the largest relative standard error of the stds the sample size allows.
void mc_against_exact_covariance(std::uint64_t samples, double resolution) {
  const double duration = 1024 * 2e-4;
  LinearSeed lin = linear_seed(duration);
  const auto& study = lin.seed.study;
  const Eigen::MatrixXd A = linear::state_matrix(study.system.mass, study.system.damping, lin.stiffness);
  const Eigen::MatrixXd Q = linear::force_noise_intensity(study.system.mass, study.noise_dof, 1e5);
  const Eigen::MatrixXd exact = exact_covariance(A, Q, study.grid.dt, study.grid.steps);
  drillsim::at::MonteCarloResult mc;
  REQUIRE(drillsim::at::run_monte_carlo(*lin.seed.context, study, samples, 32, mc));
  const std::size_t records = study.grid.record_steps.size(), last = records - 1;
  std::vector<double> d(samples), w(samples);
  for (std::size_t s = 0; s < samples; ++s) {
    d[s] = mc.values[s * mc.stride + last];
    w[s] = mc.values[s * mc.stride + records + last];
  }
  const auto md = stats::moments(d.data(), samples), mw = stats::moments(w.data(), samples);
  const auto n = static_cast<Eigen::Index>(study.system.dofs);
  const auto a = static_cast<Eigen::Index>(study.system.bit_axial),
             t = static_cast<Eigen::Index>(study.system.bit_torsional);
  CAPTURE(samples, md.std, std::sqrt(exact(a, a)), md.std_stderr, mw.std, std::sqrt(exact(n + t, n + t)));
  // Means within 4 standard errors of the static state; stds within 4 of theirs (delta method, moments()).
  CHECK(std::abs(md.mean - study.initial.depth_of_cut) < 4.0 * md.mean_stderr);
  CHECK(std::abs(mw.mean - study.system.top_speed) < 4.0 * mw.mean_stderr);
  CHECK(std::abs(md.std - std::sqrt(exact(a, a))) < 4.0 * md.std_stderr);
  CHECK(std::abs(mw.std - std::sqrt(exact(n + t, n + t))) < 4.0 * mw.std_stderr);
  // And not trivially: the standard errors resolve the stated fraction of the std.
  CHECK(md.std_stderr < resolution * md.std);
  CHECK(mw.std_stderr < resolution * mw.std);
}

}  // namespace

TEST_CASE("linear system (medium load): nonlinear Newmark Monte Carlo within its bounds of the exact covariance",
          "[at]") {
  // 600 samples: standard errors of about 3 % of the stds (the sanitizer build's twin of the test below).
  mc_against_exact_covariance(600, 0.035);
}

TEST_CASE("long: linear system (medium load): Newmark Monte Carlo stds resolve a 5 % error (8000 samples)",
          "[at][long]") {
  // 8000 samples: standard errors of 0.8 % of the stds, so the k = 4 bound is 3.2 % and a 5 % error in the
  // noise amplitude or the structure (6 standard errors) fails. About 5 s in a Release build.
  mc_against_exact_covariance(8000, 0.0085);
}

}  // namespace
