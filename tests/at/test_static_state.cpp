// The axial-torsional string (Fig 5.2, eqs 5.2-5.6, Appendix A) and its static state (eq 5.45) against the
// seed's quoted WOB and hand calculations from section 5.6.1; the bad inputs of issue 6 (static solve, hook load).
#include <catch2/catch.hpp>
#include <cmath>

#include "at/at_test_support.hpp"
#include "plugins/elements/axial_torsional_bar/axial_torsional_string.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::at;
using Catch::Matchers::Contains;
using drillsim::test::make_plugin;

TEST_CASE("the seed's string: 31 nodes, 61 free DOFs, matrices of Fig 5.2, loads of Appendix A", "[at]") {
  const auto model = make_plugin<ElementModel>("axial_torsional_bar", model_parameters(0.807));
  REQUIRE(model->dof_count() == 61);     // the seed's 62 minus the driven top rotation
  CHECK(model->dof("bit_axial") == 59);  // second-to-last entry (Appendix A)
  CHECK(model->dof("bit_torsional") == 60);
  CHECK(model->dof("excitation") == 59);
  const Eigen::Index n = 61;
  Eigen::MatrixXd M(n, n), C(n, n), K(n, n);
  REQUIRE(model->assemble(M.data(), C.data(), K.data()));
  // Axial mass: 1^T M_axial 1 = the string's mass; the stiffness has the rigid translation as null space.
  Eigen::VectorXd axial = Eigen::VectorXd::Zero(n), torsional = Eigen::VectorXd::Zero(n);
  axial(0) = 1.0;
  for (Eigen::Index i = 1; i < n; i += 2) axial(i) = 1.0;
  for (Eigen::Index i = 2; i < n; i += 2) torsional(i) = 1.0;
  const double mass = rho * (ring_area(0.127, 0.095) * 1000.0 + ring_area(0.2286, 0.0762) * 200.0);
  CHECK(axial.dot(M * axial) == Approx(mass).epsilon(1e-13));
  CHECK((K * axial).cwiseAbs().maxCoeff() < 1e-6);
  // Torsional mass (consistent, Fig 5.2): 1^T M_t 1 = rho sum J L, less the driven top node's share
  // of the first pipe element, rho J l (1/3 + 2/6) with l = 50 m.
  const double Jp = pi / 32.0 * (std::pow(0.127, 4) - std::pow(0.095, 4));
  const double Jc = pi / 32.0 * (std::pow(0.2286, 4) - std::pow(0.0762, 4));
  CHECK(torsional.dot(M * torsional) ==
        Approx(rho * (Jp * 1000.0 + Jc * 200.0 - Jp * 50.0 * 2.0 / 3.0)).epsilon(1e-12));
  CHECK((C - 0.1 * M - 0.1 * K).cwiseAbs().maxCoeff() == 0.0);  // eq 5.2, alpha = beta = 0.1
  CHECK(axial.dot(M * torsional) == 0.0);                       // the fields do not couple
  CHECK(axial.dot(K * torsional) == 0.0);
  // Pipe element axial stiffness EA/l (50 m elements) and collar torsional GJ/l (20 m).
  CHECK(K(0, 0) == Approx(210e9 * ring_area(0.127, 0.095) / 50.0).epsilon(1e-14));
  CHECK(K(60, 60) == Approx(7.6923e10 * pi / 32.0 * (std::pow(0.2286, 4) - std::pow(0.0762, 4)) / 20.0).epsilon(1e-13));
  std::map<std::string, double> derived;
  for (const auto& [k, v] : model->derived_quantities()) derived[k] = v;
  CHECK(derived.at("buoyant_weight_N") == Approx(seed_buoyant_weight()).epsilon(1e-13));
  CHECK(derived.at("buoyant_weight_N") == Approx(826.1e3).epsilon(5e-4));
  CHECK(derived.at("fluid_axial_force_N") == Approx(seed_fluid_force()).epsilon(1e-13));
  // The load sums to everything but the bit forces: W_d + sum f_d - f0 axially, the rotation's drag torsionally.
  Eigen::VectorXd F(n);
  REQUIRE(model->static_load(F.data()));
  CHECK(axial.dot(F) == Approx(derived.at("static_weight_on_bit_N")).epsilon(1e-11));
  // The drag of the rigid rotation, alpha Omega M 1_t, on the free rows: their block plus node 1's coupling to
  // the driven top (rho J l / 6 of the first pipe element).
  const double first_coupling = rho * pi / 32.0 * (std::pow(0.127, 4) - std::pow(0.095, 4)) * 50.0 / 6.0;
  CHECK(-torsional.dot(F) == Approx(0.1 * 10.0 * (torsional.dot(M * torsional) + first_coupling)).epsilon(1e-12));
  CHECK(derived.at("rotation_drag_torque_Nm") == Approx(0.1 * 10.0 * derived.at("polar_inertia_kg_m2")).epsilon(1e-12));
}

TEST_CASE("static WOB of the three seed cases is W_d (1 - F_h): 160, 14 and 192 kN (section 5.6.2)", "[at]") {
  const double quoted[] = {160e3, 14e3, 192e3}, factors[] = {0.807, 0.983, 0.768};
  for (int c = 0; c < 3; ++c) {
    CAPTURE(factors[c]);
    const SeedStudy s = make_seed_study(model_parameters(factors[c]), 1e5);
    REQUIRE(s.status.is_ok());
    const double wob = s.study.initial.bit.weight_on_bit;
    CHECK(wob == Approx(seed_buoyant_weight() * (1.0 - factors[c])).epsilon(1e-9));
    CHECK(std::abs(wob - quoted[c]) / quoted[c] < 0.005);  // the seed rounds to kN: 159.4, 14.0, 191.7
    // Eqs 5.9-5.13 by hand: the depth of cut that carries this WOB, and the torque it makes at u(Omega = 10).
    const double d = hand_depth_of_cut(seed_buoyant_weight() * (1.0 - factors[c]));
    CHECK(s.study.initial.depth_of_cut == Approx(d).epsilon(1e-9));
    const double mu = 0.21 + 0.09 * std::exp(-10.0);
    const double wear_flat = d < critical_depth ? k1 * d : saturated_wear_flat_force;
    CHECK(s.study.initial.bit.torque_on_bit == Approx(1.3 * 0.22 / 2.0 * mu * wear_flat + k4 * d).epsilon(1e-9));
    CHECK(s.study.initial.residual <= 1e-10);
    CHECK(s.study.critical_depth == Approx(critical_depth).epsilon(1e-9));  // the law's slope break is d*
  }
  // Depths by hand for the record: 1.170 mm, 0.103 mm (below d* = 1.32 mm), 1.818 mm (beyond it).
  CHECK(hand_depth_of_cut(seed_buoyant_weight() * 0.193) == Approx(1.1701e-3).epsilon(1e-3));
  CHECK(hand_depth_of_cut(seed_buoyant_weight() * 0.017) == Approx(1.0306e-4).epsilon(1e-3));
  CHECK(hand_depth_of_cut(seed_buoyant_weight() * 0.232) == Approx(1.8164e-3).epsilon(1e-3));
}

TEST_CASE("eq 5.5 read literally: the fluid drag lightens the bit by sum f_d", "[at]") {
  const SeedStudy s =
      make_seed_study(model_parameters(0.807, {{"hook_load_factor_basis", std::string("hook_load")}}), 1e5);
  REQUIRE(s.status.is_ok());
  CHECK(s.study.initial.bit.weight_on_bit ==
        Approx(seed_buoyant_weight() * (1.0 - 0.807) + seed_fluid_force()).epsilon(1e-9));
  CHECK(seed_fluid_force() == Approx(-3182.0).epsilon(1e-3));
  // A WOB given directly sets the hook load.
  const SeedStudy w = make_seed_study({{"weight_on_bit", 177e3}}, 1e5);
  REQUIRE(w.status.is_ok());
  CHECK(w.study.initial.bit.weight_on_bit == Approx(177e3).epsilon(1e-9));
}

TEST_CASE("the static state is an equilibrium of the dynamic equations: torque in the top element", "[at]") {
  // Summing the free torsional rows of K theta = F_t - TOB e_bit (column sums of K vanish): the top element
  // carries TOB plus the drag alpha Omega M 1_t of every free node, -GJ/l theta_1 = TOB + drag.
  const SeedStudy s = make_seed_study(model_parameters(0.807), 1e5);
  REQUIRE(s.status.is_ok());
  const Eigen::MatrixXd& M = s.study.system.mass;
  double drag = 0.0;
  for (Eigen::Index i = 2; i < 61; i += 2)
    for (Eigen::Index j = 2; j < 61; j += 2) drag += 0.1 * 10.0 * M(i, j);
  drag += 0.1 * 10.0 * rho * pi / 32.0 * (std::pow(0.127, 4) - std::pow(0.095, 4)) * 50.0 / 6.0;  // M(t1, t0)
  const double top_element = 7.6923e10 * pi / 32.0 * (std::pow(0.127, 4) - std::pow(0.095, 4)) / 50.0;
  const double theta1 = s.study.initial.displacement(2);
  CHECK(-top_element * theta1 == Approx(s.study.initial.bit.torque_on_bit + drag).epsilon(1e-9));
  // Axially the top element carries the hook load: EA/l (u_0 - u_1) = -f0 + (f_b + f_d) of node 0.
  std::map<std::string, double> derived;
  for (const auto& [k, v] : s.study.system.model->derived_quantities()) derived[k] = v;
  const double top_axial = 210e9 * ring_area(0.127, 0.095) / 50.0;
  const Eigen::VectorXd& q = s.study.initial.displacement;
  CHECK(top_axial * (q(0) - q(1)) == Approx(s.study.system.load(0)).epsilon(1e-9));
  const double node0 = 0.5 * rho * g * ring_area(0.127, 0.095) * 50.0 * (1.0 - rho1 / rho) -
                       0.25 * 0.0125 * rho1 * 50.0 * 0.127 * 1.5 * 1.5;  // eqs 5.3, 5.4 of the first element
  CHECK(s.study.system.load(0) == Approx(-derived.at("hook_load_N") + node0).epsilon(1e-13));
}

TEST_CASE("bad input: no weight on the bit, non-converging static solve, d* <= 0, S0 < 0, too large dt", "[at]") {
  SECTION("a hook load carrying the whole string") {
    CHECK_THROWS_WITH(make_plugin<ElementModel>("axial_torsional_bar", model_parameters(1.0)),
                      Contains("hook_load_factor") && Contains("no weight is left on the bit"));
    CHECK_THROWS_WITH(
        make_plugin<ElementModel>("axial_torsional_bar",
                                  model_parameters(0.997, {{"hook_load_factor_basis", std::string("hook_load")}})),
        Contains("hook_load_factor") && Contains("rule: hook_load_factor < 0.996"));
    CHECK_THROWS_WITH(make_plugin<ElementModel>("axial_torsional_bar", {{"weight_on_bit", 9e5}}),
                      Contains("weight_on_bit"));
    CHECK_THROWS_WITH(make_plugin<ElementModel>("axial_torsional_bar", {}), Contains("neither is given"));
  }
  SECTION("a static solve that does not converge names its keys") {
    const SeedStudy s = make_seed_study(model_parameters(0.768), 1e5, {{"static_max_iterations", std::int64_t{1}}});
    REQUIRE(s.status.code() == StatusCode::not_converged);
    CHECK_THAT(s.status.message(), Contains("static_max_iterations = 1") && Contains("static_tolerance"));
    // No equilibrium at all: without cutting, the wear flats saturate at 148.5 kN below the 191.7 kN to carry.
    const SeedStudy t = make_seed_study(model_parameters(0.768), 1e5, {}, {{"specific_energy", 0.0}});
    REQUIRE(t.status.code() == StatusCode::not_converged);
    CHECK_THAT(t.status.message(), Contains("eq 5.45") && Contains("singular"));
  }
  SECTION("d* <= 0") {
    CHECK_THROWS_WITH(make_plugin<BitRockLaw>("drag_bit", {{"wear_flat_length", 0.0}}),
                      Contains("wear_flat_length") && Contains("d* > 0"));
    CHECK_THROWS_WITH(make_plugin<BitRockLaw>("drag_bit", {{"contact_stress", 0.0}}), Contains("contact_stress"));
  }
  SECTION("S0 < 0") {
    CHECK_THROWS_WITH(make_plugin<RandomInput>("white_noise", {{"S0", -1.0}}), Contains("S0") && Contains("-1"));
  }
  SECTION("dt beyond the resolution of the fastest mode") {
    const SeedStudy s =
        make_seed_study(model_parameters(0.807), 1e5, {{"dt", 0.01}, {"duration", 1.0}, {"report_time", 1.0}});
    REQUIRE(s.status.code() == StatusCode::invalid_parameter);
    CHECK_THAT(s.status.message(), Contains("[solver] dt = 0.01") && Contains("max_frequency_step"));
    const SeedStudy t = make_seed_study(model_parameters(0.807), 1e5, {{"duration", 1.00001}, {"report_time", 1.0}});
    CHECK_THAT(t.status.message(), Contains("duration") && Contains("is not a whole number"));
    const SeedStudy u = make_seed_study(model_parameters(0.807), 1e5, {{"duration", 1.0}, {"report_time", 2.0}});
    CHECK_THAT(u.status.message(), Contains("report_time"));
  }
}

}  // namespace
