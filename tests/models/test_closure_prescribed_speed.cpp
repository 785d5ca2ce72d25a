// [models] The Gaussian closure of a model with a DOF at a prescribed speed (engines/model/gaussian_closure.hpp):
// the two-inertia pendulum with its top driven at Omega and a frictionless bit (coulomb with both coefficients 0),
// so the free bit obeys the linear equation
//   J_b x'' + (c + c_b) x' + k x = c Omega + k Omega t - a + xi(t),   x(0) = 0, x'(0) = v0
// (the pipe's spring and damper seen from the top's known angle Omega t and speed Omega: a ramp load). Its exact
// mean and covariance are written here, independently of the engine's Van Loan: the mean in closed form (a ramp
// response), the covariance by the modal solution of the Lyapunov differential equation
//   P(t) = int_0^t e^{A s} Q e^{A^T s} ds = V [ Qm_ij (e^{(l_i + l_j) t} - 1) / (l_i + l_j) ] V^T,
// A = V diag(l) V^-1, Qm = V^-1 Q V^-T (complex eigenpairs). Then the stationary closure in coordinates relative to
// the drift q = t w + y against the same equation's stationary moments, and the refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <drillsim/sdk.hpp>

#include "engines/model/gaussian_closure.hpp"
#include "engines/model/model_system.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;
namespace mc = drillsim::model_mc;
constexpr double drive_pi = 3.141592653589793238462643383279502884;

// The pendulum of every case: J_t = 1, J_b = 2, k = 8, c = 0.2, c_b = 0.2 (C = 0.4: omega = 2, zeta = 0.05),
// Omega = 3 rad/s, cutting torque a = 0.5 N m, S0 = 0.01 N^2 m^2 s.
constexpr double bha_inertia = 2.0, stiffness = 8.0, pipe_damping = 0.2, bha_damping = 0.2, top_speed = 3.0;
constexpr double cutting_torque = 0.5, density = 0.01;

std::shared_ptr<drillsim::ElementModel> driven_pendulum() {
  return make_plugin<drillsim::ElementModel>("two_inertia_pendulum", {{"top_inertia", 1.0},
                                                                      {"bha_inertia", bha_inertia},
                                                                      {"stiffness", stiffness},
                                                                      {"damping", pipe_damping},
                                                                      {"bha_damping", bha_damping},
                                                                      {"top_drive", std::string("speed")},
                                                                      {"top_speed", top_speed},
                                                                      {"weight_on_bit", 1.0},
                                                                      {"bit_radius", 0.2},
                                                                      {"cutting_torque", cutting_torque}});
}

std::shared_ptr<drillsim::FrictionLaw> no_friction() {
  return make_plugin<drillsim::FrictionLaw>("coulomb", {{"static_coefficient", 0.0}, {"kinetic_coefficient", 0.0}});
}

struct Exact {
  double mean_x, mean_v, var_x, cov_xv, var_v;
};

/// The bit's exact moments at t from x(0) = 0, x'(0) = v0 (no spread).
Exact bit_exact(double v0, double t) {
  const double m = bha_inertia, C = pipe_damping + bha_damping, k = stiffness;
  const double w = std::sqrt(k / m), a = C / (2.0 * m), wd = std::sqrt(w * w - a * a);
  // Mean: x = Omega t + beta + e^{-a t} (A cos wd t + B sin wd t), beta = (c Omega - C Omega - a_cut) / k.
  const double beta = ((pipe_damping - C) * top_speed - cutting_torque) / k;
  const double A = -beta, B = (v0 - top_speed + a * A) / wd;
  const double decay = std::exp(-a * t), cs = std::cos(wd * t), sn = std::sin(wd * t);
  Exact e;
  e.mean_x = top_speed * t + beta + decay * (A * cs + B * sn);
  e.mean_v = top_speed + decay * ((-a * A + wd * B) * cs + (-a * B - wd * A) * sn);
  // Covariance: the modal Lyapunov solution with A = [[0, 1], [-k/m, -C/m]], Q = diag(0, 2 pi S0 / m^2).
  using complex = std::complex<double>;
  const complex l[2] = {complex(-a, wd), complex(-a, -wd)};
  // Eigenvectors (1, l_i); V^-1 = [[l_2, -1], [-l_1, 1]] / (l_2 - l_1).
  const complex det = l[1] - l[0];
  const complex Vinv[2][2] = {{l[1] / det, -1.0 / det}, {-l[0] / det, 1.0 / det}};
  const double q = 2.0 * drive_pi * density / (m * m);
  complex P[2][2] = {};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      // Qm_ij = (V^-1 Q V^-T)_ij = q Vinv_i1 Vinv_j1; integrated mode pair ij.
      const complex modal = q * Vinv[i][1] * Vinv[j][1] * (std::exp((l[i] + l[j]) * t) - 1.0) / (l[i] + l[j]);
      const complex V[2][2] = {{1.0, 1.0}, {l[0], l[1]}};
      for (int r = 0; r < 2; ++r)
        for (int s = 0; s < 2; ++s) P[r][s] += V[r][i] * modal * V[s][j];
    }
  e.var_x = P[0][0].real();
  e.cov_xv = P[0][1].real();
  e.var_v = P[1][1].real();
  return e;
}

/// From the bit at rate v0 (no spread), the top at its speed `drive`; RK4 step `step`.
mc::TransientPlan plan_from(double v0, std::vector<std::uint64_t> steps, double step = 2e-3, double drive = top_speed) {
  mc::TransientPlan plan;
  plan.step = step;
  plan.record_steps = std::move(steps);
  plan.start_mean = Eigen::VectorXd::Zero(4);
  plan.start_mean(2) = drive;
  plan.start_mean(3) = v0;
  plan.start_covariance = Eigen::MatrixXd::Zero(4, 4);
  return plan;
}

}  // namespace

TEST_CASE("Prescribed speed: the exact moments of the linear bit written here are the ODE's own", "[models]") {
  // The written solution against a direct check of its equations at t = 1.3 s: the mean's ODE residual by central
  // differences and P' = A P + P A^T + Q, so an error in the closed forms cannot pass as agreement.
  const double t = 1.3, h = 1e-4, m = bha_inertia, C = pipe_damping + bha_damping, k = stiffness;
  const Exact e = bit_exact(0.7, t), before = bit_exact(0.7, t - h), after = bit_exact(0.7, t + h);
  const double accel = (after.mean_x - 2.0 * e.mean_x + before.mean_x) / (h * h);
  CHECK(m * accel + C * e.mean_v + k * e.mean_x ==
        Approx(pipe_damping * top_speed + k * top_speed * t - cutting_torque).epsilon(1e-6));
  CHECK((after.mean_x - before.mean_x) / (2.0 * h) == Approx(e.mean_v).epsilon(1e-8));
  CHECK((after.var_x - before.var_x) / (2.0 * h) == Approx(2.0 * e.cov_xv).epsilon(1e-6));
  CHECK((after.var_v - before.var_v) / (2.0 * h) ==
        Approx(-2.0 * (k * e.cov_xv + C * e.var_v) / m + 2.0 * drive_pi * density / (m * m)).epsilon(1e-6));
  const Exact start = bit_exact(0.7, 0.0);
  CHECK(start.mean_x == Approx(0.0).margin(1e-15));
  CHECK(start.mean_v == Approx(0.7).epsilon(1e-14));
  CHECK(std::abs(start.var_x) + std::abs(start.var_v) < 1e-18);
}

TEST_CASE("Prescribed speed: the transient closure of the linear driven pendulum is its exact transient", "[models]") {
  auto model = driven_pendulum();
  auto friction = no_friction();
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*model, friction.get(), system));
  REQUIRE(system.driven_dofs == std::vector<std::size_t>{0});
  const double v0 = 0.7;
  const mc::TransientPlan plan = plan_from(v0, {150, 500, 1250, 5000, 20000});  // 0.3 s to 40 s (4 decay times)
  std::vector<mc::TransientMoments> out;
  REQUIRE(mc::gaussian_closure_transient(system, density, 0.0, {}, plan, out));
  REQUIRE(out.size() == plan.record_steps.size());
  for (const mc::TransientMoments& moments : out) {
    const double t = moments.time;
    const Exact e = bit_exact(v0, t);
    INFO("t = " << t);
    // RK4 at omega h = 4e-3 (global error ~ (omega h)^4 omega t), far below the bounds.
    CHECK(moments.mean(1) == Approx(e.mean_x).epsilon(1e-9));
    CHECK(moments.mean(3) == Approx(e.mean_v).epsilon(1e-9));
    CHECK(moments.covariance(1, 1) == Approx(e.var_x).epsilon(1e-7));
    CHECK(moments.covariance(3, 3) == Approx(e.var_v).epsilon(1e-7));
    CHECK(moments.covariance(1, 3) == Approx(e.cov_xv).epsilon(1e-6).margin(1e-12 * e.var_x));
    // The driven top: angle Omega t, speed Omega, no spread.
    CHECK(moments.mean(0) == Approx(top_speed * t).epsilon(1e-12));
    CHECK(moments.mean(2) == top_speed);
    CHECK(moments.covariance.row(0).norm() == 0.0);
    CHECK(moments.covariance.row(2).norm() == 0.0);
  }
  // The engine's exact transient (Van Loan with the ramp) agrees with the one written here.
  std::vector<double> times;
  for (const mc::TransientMoments& moments : out) times.push_back(moments.time);
  std::vector<mc::TransientMoments> exact;
  REQUIRE(mc::linear_transient_exact(system, density, 0.0, plan, times, exact));
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const Exact e = bit_exact(v0, times[i]);
    INFO("t = " << times[i]);
    CHECK(exact[i].mean(1) == Approx(e.mean_x).epsilon(1e-11));
    CHECK(exact[i].covariance(1, 1) == Approx(e.var_x).epsilon(1e-9));
    CHECK(exact[i].covariance(3, 3) == Approx(e.var_v).epsilon(1e-9));
  }
}

TEST_CASE("Prescribed speed: the stationary closure in coordinates relative to the drift", "[models]") {
  auto model = driven_pendulum();
  auto friction = no_friction();
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*model, friction.get(), system));
  mc::ClosureResult result;
  REQUIRE(mc::gaussian_closure(system, density, 0.0, {}, result));
  // Linear: the first iteration's Newton step lands on the mean and its Lyapunov solve on P; the second changes
  // nothing.
  CHECK(result.iterations == 2);
  // The drift: the bit turns on average with the top (u = -K_FF^-1 K_FD Omega = Omega).
  CHECK(result.drift_rate(0) == top_speed);
  CHECK(result.drift_rate(1) == Approx(top_speed).epsilon(1e-15));
  // y = x - Omega t: mean beta = -(c_b Omega + a) / k; var pi S0 / (C k), pi S0 / (C m) (the oscillator's).
  const double C = pipe_damping + bha_damping;
  CHECK(result.mean(1) == Approx(-(bha_damping * top_speed + cutting_torque) / stiffness).epsilon(1e-13));
  CHECK(result.mean(3) == Approx(top_speed).epsilon(1e-15));
  CHECK(result.covariance(1, 1) == Approx(drive_pi * density / (C * stiffness)).epsilon(1e-12));
  CHECK(result.covariance(3, 3) == Approx(drive_pi * density / (C * bha_inertia)).epsilon(1e-12));
  CHECK(std::abs(result.covariance(1, 3)) < 1e-14);
  CHECK(result.covariance.row(0).norm() == 0.0);
  // The transient's long-time limit at 120 s: the start's offset from the stationary covariance has decayed as
  // e^{-2 a t} = e^{-24} (a = C / 2 J_b = 0.1 / s), the mean's offset from the drift as e^{-a t} = e^{-12} (6e-6).
  std::vector<mc::TransientMoments> out;
  REQUIRE(mc::gaussian_closure_transient(system, density, 0.0, {}, plan_from(0.0, {12000}, 1e-2), out));
  CHECK(out[0].covariance(1, 1) == Approx(result.covariance(1, 1)).epsilon(1e-8));
  CHECK(out[0].covariance(3, 3) == Approx(result.covariance(3, 3)).epsilon(1e-8));
  CHECK(out[0].mean(1) - top_speed * out[0].time == Approx(result.mean(1)).epsilon(1e-4));
}

TEST_CASE("Prescribed speed: what the closure refuses", "[models]") {
  auto model = driven_pendulum();
  auto friction = no_friction();
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*model, friction.get(), system));
  std::vector<mc::TransientMoments> out;
  SECTION("a start that gives the driven top another speed") {
    mc::TransientPlan plan = plan_from(0.0, {10});
    plan.start_mean(2) = 0.0;
    const drillsim::Status status = mc::gaussian_closure_transient(system, density, 0.0, {}, plan, out);
    CHECK_FALSE(status);
    CHECK_THAT(status.message(), Catch::Contains("prescribed speed"));
  }
  SECTION("a start that gives the driven top a spread") {
    mc::TransientPlan plan = plan_from(0.0, {10});
    plan.start_covariance(0, 0) = 1e-4;
    const drillsim::Status status = mc::gaussian_closure_transient(system, density, 0.0, {}, plan, out);
    CHECK_FALSE(status);
    CHECK_THAT(status.message(), Catch::Contains("spread"));
  }
  SECTION("the exact transient of a model with friction") {
    auto coulomb = make_plugin<drillsim::FrictionLaw>("coulomb", {{"static_coefficient", 0.3}});
    mc::ModelSystem rough;
    REQUIRE(mc::make_system(*model, coulomb.get(), rough));
    CHECK_FALSE(mc::frictionless(rough));
    CHECK(mc::frictionless(system));
    std::vector<mc::TransientMoments> exact;
    CHECK_FALSE(mc::linear_transient_exact(rough, density, 0.0, plan_from(0.0, {10}), {0.01}, exact));
    // The closure itself runs from the bit at rest: sgn(0) mu(0) = 0 at the start, as in monte_carlo.
    CHECK(mc::gaussian_closure_transient(rough, density, 0.0, {}, plan_from(0.0, {10}), out));
  }
}

namespace {

/// A test-only model (no shipped one has a nonlinear force beside a prescribed speed): DOF 0 driven at Omega, DOF 1
/// free, joined by a spring k and damper c, with a cubic spring eps y^3 on the twist y = q1 - q0 (invariant under
/// the drift w = (Omega, Omega)) or on the absolute angle y = q1 (not invariant):
///   J q1'' + c (q1' - Omega) + k (q1 - Omega t) + eps y^3 = xi.
/// On the twist, y obeys J y'' + c y' + k y + eps y^3 = xi: the Duffing oscillator of docs/benchmarks.md, section 1.
class CubicDriven final : public drillsim::ElementModel {
 public:
  explicit CubicDriven(bool on_twist) : on_twist_(on_twist) {}
  std::size_t dof_count() const noexcept override { return 2; }
  std::size_t half_bandwidth() const noexcept override { return 1; }
  drillsim::Status assemble(double* mass, double* damping, double* stiffness) const noexcept override {
    mass[0] = 1.0, mass[1] = 0.0, mass[2] = 0.0, mass[3] = 1.0;  // J = 1
    damping[0] = damping[3] = 0.5, damping[1] = damping[2] = -0.5;
    stiffness[0] = stiffness[3] = 1.0, stiffness[1] = stiffness[2] = -1.0;
    return drillsim::Status::ok();
  }
  std::ptrdiff_t dof(const std::string& role) const noexcept override {
    if (role == "top") return 0;
    return role == "excitation" || role == "response" ? 1 : -1;
  }
  bool has_nonlinear_force() const noexcept override { return true; }
  drillsim::Status nonlinear_force(const drillsim::ForceBlock& b) const noexcept override {
    const std::size_t B = b.samples;
    for (std::size_t s = 0; s < B; ++s) {
      const double y = b.displacement[B + s] - (on_twist_ ? b.displacement[s] : 0.0), f = y * y * y;
      const double slope = 3.0 * y * y;
      b.force[s] = on_twist_ ? -f : 0.0;  // the twist spring's reaction on the top
      b.force[B + s] = f;
      if (b.displacement_jacobian != nullptr) {  // [(i n + j) B + s] = d f_i / d q_j
        b.displacement_jacobian[0 * B + s] = on_twist_ ? slope : 0.0;
        b.displacement_jacobian[1 * B + s] = on_twist_ ? -slope : 0.0;
        b.displacement_jacobian[2 * B + s] = on_twist_ ? -slope : 0.0;
        b.displacement_jacobian[3 * B + s] = slope;
      }
      if (b.velocity_jacobian != nullptr)
        for (std::size_t k = 0; k < 4; ++k) b.velocity_jacobian[k * B + s] = 0.0;
    }
    return drillsim::Status::ok();
  }
  std::vector<drillsim::BoundaryDrive> drives() const override {
    return {{drillsim::BoundaryDrive::Kind::prescribed_speed, 0, 2.0}};
  }

 private:
  bool on_twist_;
};

}  // namespace

TEST_CASE("Prescribed speed: a drift-invariant nonlinear force closes like its undriven twin", "[models]") {
  const CubicDriven model(true);
  mc::ModelSystem system;
  REQUIRE(mc::make_system(model, nullptr, system));
  mc::ClosureResult driven;
  REQUIRE(mc::gaussian_closure(system, 0.08, 0.0, {}, driven));
  // The undriven Duffing oscillator (nonlinear_oscillator, m = k = 1, c = 0.5, eps = 1, S0 = 0.08) through the
  // closure's path without a drive, and its closed form 0.275294 m^2 (docs/benchmarks.md, section 4).
  auto duffing = make_plugin<drillsim::ElementModel>("nonlinear_oscillator",
                                                     {{"stiffness", 1.0}, {"damping", 0.5}, {"cubic_stiffness", 1.0}});
  mc::ModelSystem plain;
  REQUIRE(mc::make_system(*duffing, nullptr, plain));
  mc::ClosureResult reference;
  REQUIRE(mc::gaussian_closure(plain, 0.08, 0.0, {}, reference));
  CHECK(driven.drift_rate(1) == Approx(2.0).epsilon(1e-15));
  CHECK(driven.mean(1) == Approx(0.0).margin(1e-12));  // y's mean: no constant load (c_b = 0)
  CHECK(driven.mean(3) == Approx(2.0).epsilon(1e-15));
  CHECK(driven.covariance(1, 1) == Approx(reference.covariance(0, 0)).epsilon(1e-10));
  CHECK(driven.covariance(3, 3) == Approx(reference.covariance(1, 1)).epsilon(1e-10));
  CHECK(driven.covariance(1, 1) == Approx(0.275294).margin(5e-7));
  CHECK(driven.equivalent_stiffness(1, 1) == Approx(reference.equivalent_stiffness(0, 0)).epsilon(1e-10));
  // The transient from rest reaches it (80 s = 20 decay times 2 J / c), the twist's mean back at 0. RK4's fixed
  // point is the moment equations' own (the rates vanish there), so a coarse step (omega h = 0.02) serves.
  std::vector<mc::TransientMoments> out;
  REQUIRE(mc::gaussian_closure_transient(system, 0.08, 0.0, {}, plan_from(0.0, {4000}, 2e-2, 2.0), out));
  CHECK(out[0].covariance(1, 1) == Approx(driven.covariance(1, 1)).epsilon(1e-7));
  CHECK(out[0].mean(1) - out[0].mean(0) == Approx(0.0).margin(1e-7));
}

TEST_CASE("Prescribed speed: a force on the absolute angle has no stationary closure", "[models]") {
  const CubicDriven model(false);
  mc::ModelSystem system;
  REQUIRE(mc::make_system(model, nullptr, system));
  mc::ClosureResult result;
  const drillsim::Status status = mc::gaussian_closure(system, 0.08, 0.0, {}, result);
  CHECK_FALSE(status);
  CHECK_THAT(status.message(), Catch::Contains("rigid rotation") && Catch::Contains("mode = \"transient\""));
  // The transient closure runs it (a few steps: the cubic on the growing angle stiffens without bound).
  std::vector<mc::TransientMoments> out;
  REQUIRE(mc::gaussian_closure_transient(system, 0.08, 0.0, {}, plan_from(0.0, {100}, 1e-3, 2.0), out));
  CHECK(out[0].mean(0) == Approx(0.2).epsilon(1e-12));
  CHECK(out[0].covariance(3, 3) > 0.0);
}
