// [fem] Stick-slip of the torsional FEM string (seed 3.6): stick-slip at 10 rad/s and none at 35 rad/s, the
// seed's frame and the real frame give the same relative motion, the central difference and Newmark agree, the
// single-DOF limit reproduces chapter 4's reference cycle and an independent RK4 integration, vanishing noise
// gives the deterministic instants, results do not depend on the block size, and the density of eqs 3.18/3.19
// is normalised over all samples.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "fem/fem_test_support.hpp"

namespace {

using namespace drillsim::test::fem;
using drillsim::Value;
using drillsim::test::make_plugin;

/// A deterministic run of the seed's string (dt = 2e-4 s, Table 3.2), analysed over its second half.
std::map<std::string, Value> short_run(double duration = 40.0) {
  return {{"samples", std::int64_t{1}},
          {"dt", 2e-4},
          {"duration", duration},
          {"output_interval", 0.01},
          {"analysis_start", duration / 2},
          {"leave_reference_time", 0.75 * duration},
          {"density_start", 0.75 * duration},
          {"density_end", duration}};
}

std::unique_ptr<Context> deterministic(double top_speed, const std::string& integrator = "central_difference",
                                       const std::string& frame = "seed", double duration = 40.0) {
  auto c = seed_context({{"top_speed", top_speed}, {"frame", frame}}, integrator, -1.0);
  run_solver(*c, short_run(duration));
  return c;
}

/// The same run with one sample (a deterministic run when there is no noise).
std::map<std::string, Value> run_one(std::map<std::string, Value> run) {
  run["samples"] = std::int64_t{1};
  return run;
}

}  // namespace

TEST_CASE("regression: the deterministic slip duration at 10 rad/s is 3.0407 s", "[fem][regression]") {
  // A regression pin, not an independent reference: 3.0407 s is this code's own number (docs/torsional-fem.md,
  // measured when the solver was written); the seed gives no slip duration to compare with. It guards against an
  // unnoticed change of the limit cycle; a deliberate change of the numerics updates it and the docs together.
  auto slow = deterministic(10.0);
  CHECK(slow->sink.at("slip_duration_s") == Approx(3.0407).margin(0.002));
}

TEST_CASE("deterministic: stick-slip at 10 rad/s, none at 35 rad/s (seed 3.6.1)", "[fem]") {
  auto slow = deterministic(10.0);
  const Sink& s = slow->sink;
  CAPTURE(s.scalars);
  CHECK(s.at("stick_fraction") > 0.1);
  CHECK(s.at("main_slip_count") == 5.0);  // one main cycle every 3.77 s in the 20 s window
  // The limit cycle (docs/torsional-fem.md): locked to 18 periods of the cutting harmonic, 18 x 2 pi / (N omega).
  CHECK(s.at("period_s") == Approx(18.0 * 2.0 * pi / 30.0).margin(1e-4));
  const auto& sticking = s.column("deterministic_response", "sticking");
  const auto& relative = s.column("deterministic_response", "relative_speed");
  for (std::size_t k = 0; k < sticking.size(); ++k)
    if (sticking[k] != 0.0) REQUIRE(relative[k] == 0.0);  // stuck: the bit turns with the rock (eq 3.7)

  auto fast = deterministic(35.0);
  const Sink& f = fast->sink;
  CAPTURE(f.scalars);
  CHECK(f.at("stick_fraction") == 0.0);
  CHECK(f.at("leave_stick_count") == 0.0);
  CHECK(f.at("main_slip_count") == 0.0);
  CHECK_FALSE(f.has("slip_duration_s"));
  // No horizontal line in the phase plane (Fig 3.4b): the bit never turns with the rock after the start.
  const auto& time35 = f.column("deterministic_response", "time");
  const auto& relative35 = f.column("deterministic_response", "relative_speed");
  double slowest = 1e9;
  for (std::size_t k = 0; k < time35.size(); ++k)
    if (time35[k] >= 20.0) slowest = std::min(slowest, relative35[k]);
  CHECK(slowest > 5.0);
}

TEST_CASE("the seed's frame and the real frame give the same relative motion", "[fem]") {
  for (const std::string integrator : {"central_difference", "newmark"}) {
    CAPTURE(integrator);
    auto seed = deterministic(10.0, integrator, "seed", 20.0);
    auto real = deterministic(10.0, integrator, "real", 20.0);
    const auto& ts = seed->sink.column("deterministic_transitions", "time");
    const auto& tr = real->sink.column("deterministic_transitions", "time");
    REQUIRE(ts.size() == tr.size());
    REQUIRE(ts.size() >= 8);
    for (std::size_t k = 0; k < ts.size(); ++k) CHECK(tr[k] == Approx(ts[k]).margin(1e-8));
    // Bit angle relative to the top and speed relative to the rock at every output (rounding of the real
    // frame's absolute angles, ~200 rad at 20 s, is the only difference).
    double worst_angle = 0.0, worst_speed = 0.0;
    const auto& as = seed->sink.column("deterministic_response", "bit_angle");
    const auto& ar = real->sink.column("deterministic_response", "bit_angle");
    const auto& vs = seed->sink.column("deterministic_response", "relative_speed");
    const auto& vr = real->sink.column("deterministic_response", "relative_speed");
    for (std::size_t k = 0; k < as.size(); ++k) {
      worst_angle = std::max(worst_angle, std::abs(as[k] - ar[k]));
      worst_speed = std::max(worst_speed, std::abs(vs[k] - vr[k]));
    }
    CAPTURE(worst_angle, worst_speed);
    CHECK(worst_angle < 1e-7);
    CHECK(worst_speed < 1e-6);
  }
}

TEST_CASE("central difference and Newmark agree on the limit cycle", "[fem]") {
  // Both at the seed's dt = 2e-4 s; the central difference's instants change by < 0.5 ms from 2e-4 s to 5e-5 s.
  auto cd = deterministic(10.0);
  auto nm = deterministic(10.0, "newmark");
  CHECK(nm->sink.at("period_s") == Approx(cd->sink.at("period_s")).margin(1e-4));
  CHECK(nm->sink.at("slip_duration_s") == Approx(cd->sink.at("slip_duration_s")).margin(0.003));
  CHECK(nm->sink.at("leave_stick_time_s") == Approx(cd->sink.at("leave_stick_time_s")).margin(0.001));
  CHECK(nm->sink.at("stick_fraction") == Approx(cd->sink.at("stick_fraction")).margin(0.003));
}

namespace {

/// The single-DOF stick-slip model of chapter 4 (docs/stick-slip.md) in SI units, integrated by RK4 with
/// events by bisection (independent of the solver's code): J q'' + C q' + K q = T with, in slip,
/// T = a + b sin(W t) + W r_b mu2 sgn(u), u = Omega - q'; in stick q' = Omega until K q + C Omega - a > W r_b mu1;
/// entering when |u| falls to e after exceeding it, if |K q + C Omega - a| <= W r_b mu1.
struct SdofReference {
  double J, C, K, a, b, w_h, slip_friction, capacity, omega, e;
  double leave_time = 0.0, enter_time = 0.0, next_leave = 0.0;
  std::vector<double> leaves = {}, entries = {};
  std::vector<double> entry_acceleration = {};  // q'' at each entry instant, in slip (before the lock)

  void run(double h, double t_end) {
    double t = 0.0, q = 0.0, v = omega;
    bool stick = true, armed = false;
    leaves.clear();
    entries.clear();
    entry_acceleration.clear();
    const auto accel = [&](double time, double x, double y) {
      const double u = omega - y;
      return (a + b * std::sin(w_h * time) + slip_friction * (u >= 0.0 ? 1.0 : -1.0) - C * y - K * x) / J;
    };
    while (t < t_end) {
      if (stick) {
        // Leave when K (q + Omega dt) + C Omega - a reaches the capacity: linear in time.
        const double to_leave = ((capacity + a - C * omega) / K - q) / omega;
        if (to_leave > h) {
          q += omega * h;
          t += h;
          continue;
        }
        t += std::max(to_leave, 0.0);
        q += omega * std::max(to_leave, 0.0);
        leaves.push_back(t);
        stick = false;
        armed = false;
        continue;
      }
      // RK4 step of the slip stage, bisected to the band |u| = e when armed.
      const auto rk4 = [&](double dt, double& x, double& y, double time) {
        const double k1x = y, k1v = accel(time, x, y);
        const double k2x = y + 0.5 * dt * k1v, k2v = accel(time + 0.5 * dt, x + 0.5 * dt * k1x, y + 0.5 * dt * k1v);
        const double k3x = y + 0.5 * dt * k2v, k3v = accel(time + 0.5 * dt, x + 0.5 * dt * k2x, y + 0.5 * dt * k2v);
        const double k4x = y + dt * k3v, k4v = accel(time + dt, x + dt * k3x, y + dt * k3v);
        x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        y += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      };
      double x = q, y = v;
      rk4(h, x, y, t);
      if (armed && std::abs(omega - y) <= e) {
        double lo = 0.0, hi = h;
        for (int i = 0; i < 60; ++i) {
          const double mid = 0.5 * (lo + hi);
          double xm = q, ym = v;
          rk4(mid, xm, ym, t);
          (std::abs(omega - ym) <= e ? hi : lo) = mid;
        }
        double xe = q, ye = v;
        rk4(hi, xe, ye, t);
        t += hi;
        q = xe;
        if (std::abs(K * q + C * omega - a) <= capacity) {
          entries.push_back(t);
          entry_acceleration.push_back(accel(t, q, ye));
          stick = true;
          v = omega;
        } else {
          v = ye;
          armed = false;
        }
        continue;
      }
      q = x;
      v = y;
      t += h;
      if (std::abs(omega - v) > e) armed = true;
    }
    // The last complete cycle: leave, entry, next leave.
    REQUIRE(leaves.size() >= 3);
    next_leave = leaves.back();
    leave_time = leaves[leaves.size() - 2];
    for (double t_e : entries)
      if (t_e > leave_time && t_e < next_leave) enter_time = t_e;
  }
};

/// Chapter 4's base case (docs/stick-slip.md) as one lumped element of the FEM string: J = 137.689 kg m^2,
/// K = 1349.2 N m/rad, alpha = beta = 0.1, W = 2e5 N, r_b = 0.22 m, a = 1e4 N m, b = 2500 N m, N = 3 with
/// omega_1 = N omega~ (revolution rate), mu1 = 0.3, mu2 = 0.21 (Coulomb), e = 0.003 dimensionless, omega~ = 0.4.
struct SingleDof {
  double J = 137.689, K = 1349.2, omega_n = std::sqrt(K / J);
  double omega = 0.4 * 2.0 * pi * omega_n;  // omega~ = (rev/s) / omega_n
  double e = 0.003 * 2.0 * pi * omega_n;
  double C = 0.1 * J + 0.1 * K;  // Rayleigh alpha M + beta K of the one DOF

  /// The string (one element of length L: lumped inertia rho Jp L / 2 at the bit = J, stiffness G Jp / L = K),
  /// with a white bit-torque noise of S0 when S0 >= 0.
  [[nodiscard]] std::unique_ptr<Context> context(double S0 = -1.0) const {
    const double L = 100.0, Jp = polar_moment(0.127, 0.095), G = K * L / Jp, rho = 2.0 * J / (Jp * L);
    auto c = std::make_unique<Context>();
    c->single["model"] = make_plugin<drillsim::ElementModel>(
        "torsional_bar", {{"sections", std::vector<drillsim::ParameterSet>{section(L, 0.127, 0.095, 1, rho, G)}},
                          {"mass", std::string("lumped")},
                          {"rayleigh_alpha", 0.1},
                          {"rayleigh_beta", 0.1},
                          {"top_speed", omega},
                          {"weight_on_bit", 2.0e5}});
    c->single["integrator"] = make_plugin<drillsim::Solver>("central_difference");
    c->single["bit_rock"] = seed_bit_law({{"mean_torque", 1.0e4},
                                          {"harmonic_amplitude", 2500.0},
                                          {"harmonic_frequency", std::string("revolution_rate")}});
    c->single["friction"] = make_plugin<drillsim::FrictionLaw>(
        "coulomb", {{"static_coefficient", 0.3}, {"kinetic_coefficient", 0.21}, {"stick_tolerance", e}});
    if (S0 >= 0.0)
      c->random.emplace_back(
          "bit_torque", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", S0}, {"unit", std::string("N m")}}));
    return c;
  }
  /// The independent RK4 integration of the same model.
  [[nodiscard]] SdofReference reference() const {
    return {J, C, K, 1.0e4, 2500.0, 3.0 * omega / (2.0 * pi), 2.0e5 * 0.22 * 0.21, 2.0e5 * 0.22 * 0.3, omega, e};
  }
};

}  // namespace

TEST_CASE("single-DOF limit: one lumped element with the seed's J reproduces chapter 4's cycle", "[fem]") {
  const SingleDof model;
  const double omega_n = model.omega_n;
  auto c = model.context();
  const double dt = 1e-4;
  run_solver(*c, {{"samples", std::int64_t{1}},
                  {"dt", dt},
                  {"duration", 60.0},
                  {"output_interval", 0.01},
                  {"analysis_start", 30.0},
                  {"leave_reference_time", 55.0},
                  {"stick_cutting_torque", std::string("law")},  // chapter 4's eq 4.7: a alone in stick
                  {"density_start", 50.0},
                  {"density_end", 60.0}});
  const Sink& s = c->sink;
  CAPTURE(s.scalars);
  CHECK(s.at("model.natural_frequency_1_rad_s") == Approx(omega_n).epsilon(1e-12));
  // Chapter 4's reference cycle (docs/stick-slip.md, dimensionless times / omega_n). The transitions switch
  // the stage at the steps of dt = 1e-4 s (omega_n dt = 3e-4): a few dt of timing error per transition.
  const double tolerance = 5.0 * dt;
  CHECK(s.at("period_s") == Approx(5.235988 / omega_n).margin(tolerance));
  CHECK(s.at("slip_duration_s") == Approx(3.796053 / omega_n).margin(tolerance));
  CHECK(s.at("stick_duration_s") == Approx(1.439935 / omega_n).margin(tolerance));
  CHECK(s.at("stick_ratio") == Approx(0.27501).margin(5.0 * dt / (5.235988 / omega_n)));
  // The same cycle from the independent RK4 integration, including its phase (absolute instants).
  SdofReference rk4 = model.reference();
  rk4.run(1e-4, 57.0);
  CHECK(s.at("leave_stick_time_s") == Approx(rk4.leave_time).margin(tolerance));
  CHECK(s.at("enter_stick_time_s") == Approx(rk4.enter_time).margin(tolerance));
}

namespace {

/// The leave instant's scatter of the single-DOF limit under bit-torque noise (test below): the sample's first,
/// second and fourth moments of the shift of the second leave from the deterministic run, and the reference
/// E[dt_L2^2] derived in the test.
struct LeaveScatter {
  double m1 = 0.0, m2 = 0.0, m4 = 0.0, expected = 0.0;
  std::size_t samples = 0;
};

LeaveScatter leave_scatter(double S0, double dt, std::size_t samples) {
  // Noise acts in slip only, and the string starts at rest in stick, so the first leave is deterministic and the
  // second leave's shift comes from the noise of the first slip alone. With the Coulomb law the slip stage is
  // linear, J q'' + C q' + K q = T(t) + xi (eq 4.5 with eq 4.8's constant mu2), so the perturbation of the state
  // at the deterministic entry t_E is dq = int_0^Ts h(s) xi(t_E - s) ds and dq' = int_0^Ts h'(s) xi ds, with the
  // impulse response h(s) = exp(-sigma s) sin(omega_d s) / (J omega_d) and Ts the first slip's duration. In stick
  // (stick_cutting_torque = "law": a alone, eq 4.7) q grows at Omega until K q + C Omega - a reaches W r_b mu1,
  // so t_L2 = t_E + (q_L - q_E) / Omega. The entry moves by dt_E = dq' / u' (u = Omega - q' falls to e), and the
  // bit enters at q_E = q(t_E) + dq + (Omega - e) dt_E, hence
  //   dt_L2 = -(dq + e dq' / q''(t_E)) / Omega,   E[dt_L2^2] = 2 pi S0 / Omega^2 int_0^Ts (h + c h')^2 ds,
  // c = e / q''(t_E), for a white noise of two-sided density S0 (autocorrelation 2 pi S0 delta). Ts, t_E and
  // q''(t_E) come from the independent RK4 integration above, never from the solver.
  const SingleDof model;
  SdofReference rk4 = model.reference();
  rk4.run(1e-4, 6.0);
  REQUIRE(rk4.entries.size() >= 2);
  REQUIRE(rk4.leaves.size() >= 3);
  REQUIRE(rk4.entries[0] > rk4.leaves[0]);
  REQUIRE(rk4.entries[0] < rk4.leaves[1]);
  const double slip = rk4.entries[0] - rk4.leaves[0];
  const double c_entry = model.e / rk4.entry_acceleration[0];
  const double sigma = model.C / (2.0 * model.J), omega_d = std::sqrt(model.K / model.J - sigma * sigma);
  const auto kernel = [&](double s) {  // h + c h'
    const double decay = std::exp(-sigma * s) / (model.J * omega_d);
    return decay *
           (std::sin(omega_d * s) + c_entry * (omega_d * std::cos(omega_d * s) - sigma * std::sin(omega_d * s)));
  };
  const int intervals = 20000;  // composite Simpson: exact to ~1e-15 relative for this smooth integrand
  double integral = kernel(0.0) * kernel(0.0) + kernel(slip) * kernel(slip);
  for (int i = 1; i < intervals; ++i) {
    const double k = kernel(slip * i / intervals);
    integral += (i % 2 == 1 ? 4.0 : 2.0) * k * k;
  }
  integral *= slip / (3.0 * intervals);
  const double expected = 2.0 * pi * S0 * integral / (model.omega * model.omega);

  auto c = model.context(S0);
  // Past the second slip's entry, on the step grid (duration / dt must be whole).
  const double duration = std::ceil((rk4.entries[1] + 0.5 * (rk4.leaves[2] - rk4.entries[1])) / 0.01) * 0.01;
  run_solver(*c, {{"samples", static_cast<std::int64_t>(samples)},
                  {"dt", dt},
                  {"duration", duration},
                  {"output_interval", 0.01},
                  {"analysis_start", 0.0},
                  {"leave_reference_time", rk4.leaves[1]},
                  {"stick_cutting_torque", std::string("law")},
                  {"density_start", duration - 0.5},
                  {"density_end", duration}});
  const Sink& s = c->sink;
  const double deterministic = s.at("deterministic.leave_stick_time_s");
  CAPTURE(deterministic, rk4.leaves[1], slip, c_entry, expected);
  REQUIRE(deterministic == Approx(rk4.leaves[1]).margin(5.0 * dt));  // the second leave, as in the RK4 run
  const auto& leave = s.find_set("leave_stick_time_s").values;
  REQUIRE(leave.size() == samples);
  LeaveScatter out;
  out.samples = samples;
  out.expected = expected;
  for (double t : leave) {
    const double d = t - deterministic;
    out.m1 += d;
    out.m2 += d * d;
    out.m4 += d * d * d * d;
  }
  const double n = static_cast<double>(samples);
  out.m1 /= n;
  out.m2 /= n;
  out.m4 /= n;
  return out;
}

}  // namespace

// A "long:" test (4000 samples: 2 s in Release, 24 s under the sanitizers, which run the same noisy slip step in
// the S0 = 15 test above).
TEST_CASE("long: single-DOF limit under bit-torque noise: the leave instant's scatter is the linear response",
          "[fem][long]") {
  // S0 = 15 (N m)^2 s: an RMS shift of ~1.6 ms (16 steps of 1e-4 s) against torques of 1e4 N m.
  const LeaveScatter r = leave_scatter(15.0, 1e-4, 4000);
  const double n = static_cast<double>(r.samples), m1 = r.m1, m2 = r.m2, expected = r.expected;
  // The mean square shift about the deterministic instant (the reference has mean zero) and its standard error
  // from the sample's own fourth moment.
  const double se = std::sqrt((r.m4 - m2 * m2) / n);
  CAPTURE(m1, std::sqrt(m2), std::sqrt(expected), m2 / expected, se / expected);
  // k = 4 standard errors (SE / E = sqrt(2 / 4000) = 2.2 % for a Gaussian shift) plus a stated model error of
  // 2 % of the variance (the neglected second-order terms: the slip window moves by the shift itself, ~1e-3 of
  // Ts, and the step's O(omega_n dt) discretisation, 3e-4). A noise amplitude 1.1 times too large (variance
  // x 1.21) lies 21 % off and fails.
  CHECK(std::abs(m2 - expected) <= 4.0 * se + 0.02 * expected);
  // The shift is a linear response: mean zero within 4 SE (plus the same second-order allowance).
  CHECK(std::abs(m1) <= 4.0 * std::sqrt(m2 / n) + 0.02 * std::sqrt(expected));
}

TEST_CASE("Monte Carlo: vanishing noise gives the deterministic instants; block size does not matter", "[fem]") {
  auto run = short_run(16.0);
  run["samples"] = std::int64_t{4};
  std::vector<double> first;
  for (std::size_t block : {4, 3, 1}) {
    auto c = seed_context({{"top_speed", 10.0}}, "central_difference", 1e-10);
    c->block = block;
    run_solver(*c, run);
    const auto& leave = c->sink.find_set("leave_stick_time_s").values;
    REQUIRE(leave.size() == 4);
    for (double t : leave) CHECK(t == Approx(c->sink.at("deterministic.leave_stick_time_s")).margin(1e-6));
    if (first.empty())
      first = leave;
    else
      CHECK(leave == first);  // bit-identical
  }
}

TEST_CASE("Monte Carlo at S0 = 15: the same bits at any block size (the integrator's groups of 8 samples)", "[fem]") {
  // central_difference steps a tridiagonal block in interleaved groups of 8 samples, then single groups, then
  // the last 8 again, and one sample at a time below 8: 37 samples in one block take every path, 13 the
  // overlapping remainder, 8 one group, 1 the scalar path. The noise makes every sample's path its own.
  auto run = short_run(8.0);
  run["samples"] = std::int64_t{37};
  std::vector<double> first_leave, first_entry;
  for (std::size_t block : {37, 13, 8, 1}) {
    auto c = seed_context({{"top_speed", 10.0}}, "central_difference", 15.0);
    c->block = block;
    run_solver(*c, run);
    const auto& leave = c->sink.find_set("leave_stick_time_s").values;
    const auto& entry = c->sink.find_set("enter_stick_time_s").values;
    REQUIRE(leave.size() == 37);
    if (first_leave.empty()) {
      first_leave = leave, first_entry = entry;
      // The noise spreads the instants: identical values would mean the samples are not independent.
      CHECK(*std::min_element(leave.begin(), leave.end()) < *std::max_element(leave.begin(), leave.end()));
    } else {
      CHECK(leave == first_leave);  // bit-identical
      CHECK(entry == first_entry);
    }
  }
}

TEST_CASE("Monte Carlo at S0 = 15: densities normalised over all samples (eqs 3.18, 3.19)", "[fem]") {
  // The noise's effect on the instants is checked against a derived reference in the single-DOF limit above; on
  // the seed's string it has none (docs/testing.md, "Known gaps": the shifts do not scale with sqrt(S0)).
  auto run = short_run(20.0);
  run["samples"] = std::int64_t{12};
  run["density_start"] = 15.0;
  run["density_end"] = 19.0;
  auto c = seed_context({{"top_speed", 10.0}}, "central_difference", 15.0);
  run_solver(*c, run);
  const Sink& s = c->sink;
  const auto& leave = s.find_set("leave_stick_time_s").values;
  const auto& enter = s.find_set("enter_stick_time_s").values;
  REQUIRE(leave.size() == 12);
  REQUIRE(enter.size() == 12);
  CHECK(s.at("stick_fraction") > 0.1);
  // Density normalisation at every output: slip cells + stick intervals + outside = 1.
  const auto array = [&](const std::string& name) -> const drillsim::Array& {
    for (const auto& a : s.arrays)
      if (a.name == "density/" + name) return a;
    throw std::out_of_range(name);
  };
  const auto& slip = array("slip");
  const auto& stick = array("stick");
  const auto& angle = array("angle").data;
  const auto& speed = array("speed").data;
  const auto& outside = array("outside").data;
  const auto& mass = array("stick_mass").data;
  const std::size_t nt = slip.shape[0], nv = slip.shape[1], nq = slip.shape[2];
  REQUIRE(nt == 401);
  const double dq = angle[1] - angle[0], dv = speed[1] - speed[0];
  bool some_stick = false, some_slip = false;
  for (std::size_t t = 0; t < nt; ++t) {
    double total = outside[t], stuck = 0.0;
    for (std::size_t c2 = 0; c2 < nv * nq; ++c2) total += slip.data[t * nv * nq + c2] * dq * dv;
    for (std::size_t c2 = 0; c2 < nq; ++c2) stuck += stick.data[t * nq + c2] * dq;
    CHECK(total + stuck == Approx(1.0).epsilon(1e-12));
    CHECK(stuck == Approx(mass[t]).epsilon(1e-12));
    some_stick = some_stick || mass[t] > 0.0;
    some_slip = some_slip || mass[t] < 1.0;
  }
  CHECK(some_stick);
  CHECK(some_slip);
}

TEST_CASE(
    "a random static friction per sample (random.static_friction): each sample is the deterministic run "
    "with its own mu1",
    "[fem]") {
  auto run = short_run(16.0);
  run["samples"] = std::int64_t{4};
  for (const double spread : {0.0, 0.005}) {
    CAPTURE(spread);
    auto c = seed_context({{"top_speed", 10.0}}, "central_difference", -1.0);
    const auto law = make_plugin<drillsim::RandomInput>("gaussian", {{"mean", 0.3}, {"std", spread}});
    c->random.emplace_back("static_friction", law);
    run_solver(*c, run);
    if (spread == 0.0) {  // no variance: one deterministic run, as without the input
      CHECK_FALSE(c->sink.has("leave_stick_time_s.mean"));
      CHECK(c->sink.at("samples") == 1.0);
      CHECK(
          c->sink.at("leave_stick_time_s") ==
          Approx(deterministic(10.0, "central_difference", "seed", 16.0)->sink.at("leave_stick_time_s")).margin(1e-12));
      continue;
    }
    // The independent reference: sample k's mu1 is the k-th draw of its stream (the counter-based key the
    // solver uses: seed, stream of "random.static_friction", sample, step 0), and without noise the sample must
    // be the deterministic run of a friction law whose static coefficient is that mu1. A solver that scaled,
    // shifted or mixed up the per-sample mu1 (or used it in only part of the stick test, eq 3.7) moves the
    // instants by milliseconds (d t_leave / d mu1 is about 1.6 s here), against a tolerance of 1e-9 s.
    std::vector<double> mu1(4, 0.0);
    drillsim::RandomRequest request;
    request.seed = c->seed();
    request.stream = c->stream("random.static_friction");
    request.sample_count = mu1.size();
    request.dt = 2e-4;
    request.values = mu1.data();
    REQUIRE(law->draw(request));
    const auto& leave = c->sink.find_set("leave_stick_time_s").values;
    const auto& enter = c->sink.find_set("enter_stick_time_s").values;
    REQUIRE(leave.size() == 4);
    REQUIRE(enter.size() == 4);
    for (std::size_t k = 0; k < mu1.size(); ++k) {
      CAPTURE(k, mu1[k]);
      auto own = seed_context({{"top_speed", 10.0}}, "central_difference", -1.0);
      own->single["friction"] = make_plugin<drillsim::FrictionLaw>(
          "exponential",
          {{"static_coefficient", mu1[k]}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}, {"stick_tolerance", 0.01}});
      run_solver(*own, run_one(run));
      CHECK(leave[k] == Approx(own->sink.at("leave_stick_time_s")).margin(1e-9));
      CHECK(enter[k] == Approx(own->sink.at("enter_stick_time_s")).margin(1e-9));
    }
    const auto [low, high] = std::minmax_element(leave.begin(), leave.end());
    CHECK(*high - *low > 1e-3);  // the draws differ, so the check above compares different cycles
  }
}
