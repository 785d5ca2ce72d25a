// [models] The model contract of SDK ABI 4 (drillsim/element_model.hpp): the three new element plugins (matrices,
// nonlinear forces, Jacobians by finite differences, drives, contacts, operating points), the four existing ones'
// typed operating points against their derived quantities, and the shared DOF-role check.
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <map>
#include <string>
#include <vector>

#include "support/plugin_fixture.hpp"

namespace {

using Catch::Matchers::Contains;
using drillsim::test::make_plugin;

struct Matrices {
  std::vector<double> M, C, K;
};

Matrices assembled(const drillsim::ElementModel& model) {
  const std::size_t n = model.dof_count();
  Matrices m{std::vector<double>(n * n), std::vector<double>(n * n), std::vector<double>(n * n)};
  REQUIRE(model.assemble(m.M.data(), m.C.data(), m.K.data()));
  return m;
}

double named(const drillsim::ElementModel& model, const std::string& name) {
  for (const auto& [key, value] : model.derived_quantities())
    if (key == name) return value;
  FAIL("model does not report " << name);
  return 0.0;
}

/// Collects what a solver's validate() reports.
class Collect final : public drillsim::ConfigReport {
 public:
  void error_at(const std::string& table, const std::string& key, const std::string& message) override {
    errors.push_back(table + "|" + key + "|" + message);
  }
  void warning_at(const std::string&, const std::string&, const std::string&) override {}
  std::vector<std::string> errors;
};

}  // namespace

TEST_CASE("nonlinear_oscillator: linear part, Duffing and Van der Pol forces, Jacobians by finite differences",
          "[models]") {
  const double eps = 0.7, mu = 0.3, a = 1.5;
  auto model = make_plugin<drillsim::ElementModel>("nonlinear_oscillator", {{"mass", 2.0},
                                                                            {"stiffness", 3.0},
                                                                            {"damping", 0.4},
                                                                            {"cubic_stiffness", eps},
                                                                            {"van_der_pol", mu},
                                                                            {"van_der_pol_amplitude", a}});
  const Matrices m = assembled(*model);
  CHECK(m.M[0] == 2.0);
  CHECK(m.C[0] == 0.4);
  CHECK(m.K[0] == 3.0);
  CHECK(model->has_nonlinear_force());
  CHECK(model->order() == drillsim::ModelOrder::second);
  const auto dofs = model->dofs();
  REQUIRE(dofs.size() == 1);
  CHECK(dofs[0].unit == "m");
  CHECK(model->dof("excitation") == 0);
  CHECK(model->dof("bit_torsional") == -1);

  // A block of three samples, SoA (one DOF: sample s at [s]).
  const std::vector<double> x = {-1.2, 0.4, 2.0}, v = {0.5, -0.8, 1.1};
  std::vector<double> f(3), dfdx(3), dfdv(3);
  drillsim::ForceBlock block;
  block.samples = 3;
  block.displacement = x.data();
  block.velocity = v.data();
  block.force = f.data();
  block.displacement_jacobian = dfdx.data();
  block.velocity_jacobian = dfdv.data();
  REQUIRE(model->nonlinear_force(block));
  auto force = [&](double xs, double vs) {
    double out = 0.0;
    drillsim::ForceBlock one;
    one.samples = 1;
    one.displacement = &xs;
    one.velocity = &vs;
    one.force = &out;
    REQUIRE(model->nonlinear_force(one));
    return out;
  };
  for (std::size_t s = 0; s < 3; ++s) {
    CHECK(f[s] == Approx(eps * x[s] * x[s] * x[s] + mu * (x[s] * x[s] - a * a) * v[s]).epsilon(1e-14));
    const double h = 1e-6;
    CHECK(dfdx[s] == Approx((force(x[s] + h, v[s]) - force(x[s] - h, v[s])) / (2 * h)).epsilon(1e-8));
    CHECK(dfdv[s] == Approx((force(x[s], v[s] + h) - force(x[s], v[s] - h)) / (2 * h)).epsilon(1e-8));
  }

  auto linear = make_plugin<drillsim::ElementModel>("nonlinear_oscillator", {{"stiffness", 1.0}, {"damping", 0.1}});
  CHECK_FALSE(linear->has_nonlinear_force());
}

TEST_CASE("rigid_rotor: a first-order model with an applied torque and a friction contact", "[models]") {
  auto model = make_plugin<drillsim::ElementModel>(
      "rigid_rotor",
      {{"inertia", 3.0}, {"damping", 0.2}, {"applied_torque", 1.5}, {"normal_force", 40.0}, {"contact_radius", 0.1}});
  CHECK(model->order() == drillsim::ModelOrder::first);
  const Matrices m = assembled(*model);
  CHECK(m.M[0] == 3.0);
  CHECK(m.C[0] == 0.2);
  CHECK(m.K[0] == 0.0);
  CHECK_FALSE(model->has_nonlinear_force());
  const auto drives = model->drives();
  REQUIRE(drives.size() == 1);
  CHECK(drives[0].kind == drillsim::BoundaryDrive::Kind::applied_force);
  CHECK(drives[0].value == 1.5);
  const auto contacts = model->contacts();
  REQUIRE(contacts.size() == 1);
  CHECK(contacts[0].law == drillsim::ContactPoint::Law::friction);
  CHECK(contacts[0].slot == "friction");
  CHECK(contacts[0].dof == 0);
  CHECK(contacts[0].normal_force * contacts[0].lever_arm == Approx(4.0));
  CHECK(model->dofs()[0].unit == "rad/s");
  const auto point = model->operating_point();
  CHECK(point.applied_torque == 1.5);
  CHECK(point.normal_force == 40.0);
  CHECK(point.time_scale == Approx(15.0));  // J / c
  CHECK(std::isnan(point.top_speed));
}

TEST_CASE("two_inertia_pendulum: M, C, K of the lumped stick-slip model, the top drive and the bit contact",
          "[models]") {
  const std::map<std::string, drillsim::Value> given = {
      {"top_inertia", 930.0}, {"bha_inertia", 374.0}, {"stiffness", 473.0}, {"damping", 23.0}, {"top_damping", 5.0},
      {"bha_damping", 2.0},   {"weight_on_bit", 1e5}, {"bit_radius", 0.15}, {"top_speed", 5.0}};
  auto model = make_plugin<drillsim::ElementModel>("two_inertia_pendulum", given);
  const Matrices m = assembled(*model);
  CHECK(m.M == std::vector<double>{930.0, 0.0, 0.0, 374.0});
  CHECK(m.C == std::vector<double>{28.0, -23.0, -23.0, 25.0});
  CHECK(m.K == std::vector<double>{473.0, -473.0, -473.0, 473.0});
  // A rigid rotation strains no spring: K [1, 1] = 0.
  CHECK(m.K[0] + m.K[2] == 0.0);
  CHECK(m.K[1] + m.K[3] == 0.0);
  CHECK(model->half_bandwidth() == 1);
  CHECK(model->dof("top") == 0);
  CHECK(model->dof("bit_torsional") == 1);
  const auto drives = model->drives();
  REQUIRE(drives.size() == 1);
  CHECK(drives[0].kind == drillsim::BoundaryDrive::Kind::prescribed_speed);
  CHECK(drives[0].dof == 0);
  CHECK(drives[0].value == 5.0);
  const auto contacts = model->contacts();
  REQUIRE(contacts.size() == 1);
  CHECK(contacts[0].dof == 1);
  CHECK(contacts[0].normal_force == 1e5);
  CHECK(contacts[0].lever_arm == 0.15);
  const auto point = model->operating_point();
  CHECK(point.top_speed == 5.0);
  CHECK(point.weight_on_bit == 1e5);
  CHECK(point.time_scale == Approx(std::sqrt(374.0 / 473.0)));
  CHECK(point.frame == drillsim::OperatingPoint::Frame::fixed_ground);

  auto torque_driven = given;
  torque_driven["top_drive"] = std::string("torque");
  torque_driven["motor_torque"] = 9000.0;
  auto motor = make_plugin<drillsim::ElementModel>("two_inertia_pendulum", torque_driven);
  REQUIRE(motor->drives().size() == 1);
  CHECK(motor->drives()[0].kind == drillsim::BoundaryDrive::Kind::applied_force);
  CHECK(motor->drives()[0].value == 9000.0);
  CHECK(std::isnan(motor->operating_point().top_speed));
}

TEST_CASE("the four chapter models state their operating point as their derived quantities do", "[models]") {
  auto sdof = make_plugin<drillsim::ElementModel>("sdof_torsional", {{"weight_on_bit", 2e5}});
  CHECK(sdof->operating_point().top_speed == named(*sdof, "top_speed_rad_s"));
  CHECK(sdof->operating_point().weight_on_bit == named(*sdof, "weight_on_bit_N"));
  CHECK(sdof->operating_point().time_scale == Approx(1.0 / named(*sdof, "omega_n_rad_s")));
  CHECK(sdof->operating_point().frame == drillsim::OperatingPoint::Frame::rotating_ground);
  CHECK(sdof->dofs()[0].roles == std::vector<std::string>{"bit_torsional", "excitation", "response"});

  for (const std::string frame : {"seed", "real"}) {
    auto bar = make_plugin<drillsim::ElementModel>("torsional_bar", {{"frame", frame}});
    const auto point = bar->operating_point();
    CHECK(point.top_speed == named(*bar, "top_speed_rad_s"));
    CHECK(point.weight_on_bit == named(*bar, "weight_on_bit_N"));
    CHECK((point.frame == drillsim::OperatingPoint::Frame::fixed_ground) == (named(*bar, "real_frame") == 1.0));
    const auto dofs = bar->dofs();
    CHECK(dofs.size() == bar->dof_count());
    CHECK(bar->contacts().at(0).dof == static_cast<std::size_t>(bar->dof("bit_torsional")));
  }

  auto oscillator =
      make_plugin<drillsim::ElementModel>("linear_oscillator", {{"natural_frequency", 4.0}, {"damping_ratio", 0.1}});
  CHECK(oscillator->operating_point().time_scale == 0.25);
  CHECK(std::isnan(oscillator->operating_point().weight_on_bit));
}

TEST_CASE("the axial-torsional bar names every DOF with its unit and the bit roles", "[models]") {
  std::vector<drillsim::ParameterSet> sections(1);
  sections[0].set("name", std::string("pipe"));
  sections[0].set("outer_diameter", 0.127);
  sections[0].set("inner_diameter", 0.1086);
  sections[0].set("length", 900.0);
  sections[0].set("elements", std::int64_t{6});
  std::shared_ptr<drillsim::ElementModel> bar;
  try {
    bar = make_plugin<drillsim::ElementModel>("axial_torsional_bar", {{"sections", sections}, {"weight_on_bit", 5e4}});
  } catch (const std::exception& error) {
    FAIL("axial_torsional_bar: " << error.what());
  }
  const auto dofs = bar->dofs();
  REQUIRE(dofs.size() == bar->dof_count());
  const auto axial = static_cast<std::size_t>(bar->dof("bit_axial"));
  const auto torsional = static_cast<std::size_t>(bar->dof("bit_torsional"));
  CHECK(dofs[axial].unit == "m");
  CHECK(dofs[torsional].unit == "rad");
  CHECK(dofs[0].roles == std::vector<std::string>{"top_axial"});
  CHECK(bar->operating_point().top_speed == named(*bar, "rotary_speed_rad_per_s"));
  CHECK(bar->operating_point().weight_on_bit == named(*bar, "static_weight_on_bit_N"));
}

TEST_CASE("require_dof_roles reports each missing role at the model's plugin key with the roles it has", "[models]") {
  auto oscillator =
      make_plugin<drillsim::ElementModel>("linear_oscillator", {{"natural_frequency", 4.0}, {"damping_ratio", 0.1}});
  Collect report;
  CHECK(drillsim::require_dof_roles(report, *oscillator, {"excitation", "response"}, "a solver"));
  CHECK(report.errors.empty());
  CHECK_FALSE(
      drillsim::require_dof_roles(report, *oscillator, {"bit_axial", "response", "bit_torsional"}, "the bit-rock law"));
  REQUIRE(report.errors.size() == 2);
  CHECK_THAT(report.errors[0], Contains("model|plugin|this model has no DOF of role 'bit_axial', which the "
                                        "bit-rock law needs (the model's roles: excitation, response)"));
  CHECK_THAT(report.errors[1], Contains("'bit_torsional'"));
}
