// [models] A bit-rock contact in the stationary solvers (engines/model/stationary_reference.hpp,
// time_invariant_bit_rock): sdof_torsional + harmonic_cutting with a constant cutting torque (b = 0, eq 4.7) must give
// the same Gaussian closure and the same stationary path-integration density as the same system written as a friction
// contact of scale W r_b (eq 4.8) plus an applied torque a - same physics, so equal to rounding - and a periodic
// cutting torque (b > 0) is refused at [bit_rock] harmonic_amplitude, naming the solvers that run it.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

#include "engines/model/gaussian_closure.hpp"
#include "engines/model/model_path_integration.hpp"
#include "engines/model/model_system.hpp"
#include "engines/model/stationary_reference.hpp"
#include "engines/path_integration/grid.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;
namespace mc = drillsim::model_mc;

constexpr double ground_speed = 2.0 * 3.141592653589793238462643383279502884 * 3.0 / 60.0;  // 3 rev/min, rad/s
constexpr double cutting = 0.1;                                                             // a, N m

/// configs/benchmarks/bit_rock_constant_cutting_path_integration.toml's model, law and friction.
struct BitRockCase {
  std::shared_ptr<drillsim::ElementModel> model =
      make_plugin<drillsim::ElementModel>("sdof_torsional", {{"inertia", 1.0},
                                                             {"stiffness", 1.0},
                                                             {"damping_coefficient", 0.5},
                                                             {"weight_on_bit", 1.0},
                                                             {"top_speed_rpm", 3.0}});
  std::shared_ptr<drillsim::FrictionLaw> friction = make_plugin<drillsim::FrictionLaw>(
      "exponential", {{"static_coefficient", 0.3}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}});
  std::shared_ptr<drillsim::BitRockLaw> law(double amplitude) const {
    return make_plugin<drillsim::BitRockLaw>(
        "harmonic_cutting", {{"mean_torque", cutting}, {"harmonic_amplitude", amplitude}, {"bit_radius", 1.0}});
  }
  std::shared_ptr<drillsim::BitRockLaw> wired = {};  // the assembled system's law (it points to it)
  mc::ModelSystem assemble(double amplitude) {
    wired = law(amplitude);
    mc::ModelSystem system;
    REQUIRE(mc::make_system(*model, friction.get(), system, wired.get()));
    return system;
  }
};

/// The same DOF as a friction contact (F_N r = W r_b = 1 N m) plus the cutting torque as an applied torque.
class FrictionPlusTorque final : public drillsim::ElementModel {
 public:
  std::size_t dof_count() const noexcept override { return 1; }
  std::size_t half_bandwidth() const noexcept override { return 0; }
  drillsim::Status assemble(double* mass, double* damping, double* stiffness) const noexcept override {
    mass[0] = 1.0, damping[0] = 0.5, stiffness[0] = 1.0;
    return drillsim::Status::ok();
  }
  std::ptrdiff_t dof(const std::string& role) const noexcept override {
    return role == "excitation" || role == "response" ? 0 : -1;
  }
  std::vector<drillsim::BoundaryDrive> drives() const override {
    return {{drillsim::BoundaryDrive::Kind::applied_force, 0, cutting}};
  }
  std::vector<drillsim::ContactPoint> contacts() const override {
    drillsim::ContactPoint contact;
    contact.law = drillsim::ContactPoint::Law::friction;
    contact.slot = "friction";
    contact.normal_force = 1.0;
    contact.lever_arm = 1.0;
    contact.ground_speed = ground_speed;
    return {contact};
  }
};

struct Recorder final : drillsim::ConfigReport {
  std::vector<std::array<std::string, 3>> errors;
  void error_at(const std::string& table, const std::string& key, const std::string& message) override {
    errors.push_back({table, key, message});
  }
  void warning_at(const std::string&, const std::string&, const std::string&) override {}
};

}  // namespace

TEST_CASE("bit-rock stationary: a constant cutting torque is the friction contact plus an applied torque", "[models]") {
  BitRockCase c;
  mc::ModelSystem bit = c.assemble(0.0);
  Recorder report;
  REQUIRE(mc::time_invariant_bit_rock(report, "gaussian_closure", bit));
  CHECK(report.errors.empty());
  REQUIRE(bit.contacts.size() == 1);
  CHECK(bit.contacts.front().law == drillsim::ContactPoint::Law::friction);
  CHECK(bit.load(0) == Approx(cutting).epsilon(1e-14));
  CHECK(bit.contacts.front().lever_arm == Approx(1.0).epsilon(1e-14));

  const FrictionPlusTorque plain_model;
  mc::ModelSystem plain;
  REQUIRE(mc::make_system(plain_model, c.friction.get(), plain));
  CHECK(plain.contacts.front().ground_speed == Approx(bit.contacts.front().ground_speed).epsilon(1e-15));

  constexpr double S0 = 0.01;  // N^2 m^2 s, the benchmark's
  mc::ClosureResult closure_bit, closure_plain;
  REQUIRE(mc::gaussian_closure(bit, S0, 0.0, {}, closure_bit));
  REQUIRE(mc::gaussian_closure(plain, S0, 0.0, {}, closure_plain));
  for (Eigen::Index i = 0; i < 2; ++i) {
    CHECK(closure_bit.mean(i) == Approx(closure_plain.mean(i)).epsilon(1e-12).margin(1e-14));
    for (Eigen::Index j = 0; j < 2; ++j)
      CHECK(closure_bit.covariance(i, j) == Approx(closure_plain.covariance(i, j)).epsilon(1e-12).margin(1e-14));
  }

  // A coarse grid and few steps: the two densities must agree step by step, not converge.
  drillsim::path_integration::GridSpec grid;
  grid.x_min = -1.5, grid.x_max = 2.5, grid.x_cells = 20;
  grid.v_min = -1.5, grid.v_max = 1.5, grid.v_cells = 24;
  grid.order = 3;
  const double mean[2] = {closure_plain.mean(0), closure_plain.mean(1)};
  const double covariance[3] = {closure_plain.covariance(0, 0), closure_plain.covariance(0, 1),
                                closure_plain.covariance(1, 1)};
  mc::SecondOrderRun run_bit, run_plain;
  REQUIRE(mc::path_integrate_second_order(bit, S0, 0.0, grid, 0.1, 10, mean, covariance, run_bit));
  REQUIRE(mc::path_integrate_second_order(plain, S0, 0.0, grid, 0.1, 10, mean, covariance, run_plain));
  CHECK(run_bit.mean_x == Approx(run_plain.mean_x).epsilon(1e-12));
  CHECK(run_bit.second_moment_x == Approx(run_plain.second_moment_x).epsilon(1e-12));
  CHECK(run_bit.mean_v == Approx(run_plain.mean_v).epsilon(1e-10).margin(1e-14));
  CHECK(run_bit.second_moment_v == Approx(run_plain.second_moment_v).epsilon(1e-12));
  CHECK(run_bit.negative_v == Approx(run_plain.negative_v).epsilon(1e-12));
}

TEST_CASE("bit-rock stationary: the closure is exact where the contact never changes sign", "[models]") {
  // At 75 rev/min the ground speed g = 7.87 rad/s is 24 sd of the rate away: u = q' - g < 0 always, so with the
  // Coulomb law the contact is the constant torque +W r_b mu_k and the system linear: mean x = (a + W r_b mu_k) / K,
  // var x = pi S0 / (C K), var v = pi S0 / (C J) (Lyapunov), which the closure must give.
  BitRockCase c;
  const auto model = make_plugin<drillsim::ElementModel>("sdof_torsional", {{"inertia", 1.0},
                                                                            {"stiffness", 1.0},
                                                                            {"damping_coefficient", 0.5},
                                                                            {"weight_on_bit", 1.0},
                                                                            {"top_speed_rpm", 75.0}});
  const auto coulomb =
      make_plugin<drillsim::FrictionLaw>("coulomb", {{"static_coefficient", 0.3}, {"kinetic_coefficient", 0.21}});
  const auto law = c.law(0.0);
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*model, coulomb.get(), system, law.get()));
  Recorder report;
  REQUIRE(mc::time_invariant_bit_rock(report, "gaussian_closure", system));
  constexpr double S0 = 0.01, pi = 3.141592653589793238462643383279502884;
  mc::ClosureResult g;
  REQUIRE(mc::gaussian_closure(system, S0, 0.0, {}, g));
  CHECK(g.mean(0) == Approx(cutting + 0.21).epsilon(1e-9));
  CHECK(g.mean(1) == Approx(0.0).margin(1e-12));
  CHECK(g.covariance(0, 0) == Approx(pi * S0 / 0.5).epsilon(1e-9));
  CHECK(g.covariance(1, 1) == Approx(pi * S0 / 0.5).epsilon(1e-9));
}

TEST_CASE("bit-rock stationary: a periodic cutting torque is refused at [bit_rock] harmonic_amplitude", "[models]") {
  BitRockCase c;
  mc::ModelSystem bit = c.assemble(0.05);
  Recorder report;
  CHECK_FALSE(mc::time_invariant_bit_rock(report, "stationary_path_integration", bit));
  REQUIRE(report.errors.size() == 1);
  CHECK(report.errors[0][0] == "bit_rock");
  CHECK(report.errors[0][1] == "harmonic_amplitude");
  CHECK_THAT(report.errors[0][2], Catch::Matchers::Contains("no stationary state for stationary_path_integration"));
  CHECK_THAT(report.errors[0][2], Catch::Matchers::Contains("monte_carlo"));
  CHECK_THAT(report.errors[0][2], Catch::Matchers::Contains("model_path_integration"));
  CHECK(bit.contacts.front().law == drillsim::ContactPoint::Law::bit_rock);  // left as it was
}
