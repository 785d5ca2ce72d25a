// [fem] The torsional bar element model (eqs 3.1, 3.2, 3.4): natural frequencies against the exact solutions of
// a uniform and a stepped clamped-free bar with their convergence rates, the static twist per section, the
// assembly's structure, and bad input.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/banded.hpp>

#include "fem/fem_test_support.hpp"

namespace {

using namespace drillsim::test::fem;
using drillsim::ElementModel;
using drillsim::test::make_plugin;

Eigen::VectorXd frequencies(const ElementModel& model) {
  const Assembled a = assemble(model);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(a.K, a.M, Eigen::EigenvaluesOnly);
  return solver.eigenvalues().cwiseSqrt();
}

std::shared_ptr<ElementModel> uniform_bar(std::int64_t elements, const std::string& mass) {
  return make_plugin<ElementModel>(
      "torsional_bar",
      {{"sections", std::vector<drillsim::ParameterSet>{section(1200.0, 0.127, 0.095, elements)}}, {"mass", mass}});
}

/// Roots of the stepped clamped-free bar's frequency equation (same material: one wave number k = omega / c):
///   G J1 cos(k L1) cos(k L2) - G J2 sin(k L1) sin(k L2) = 0
/// (twist A sin(k x) in the upper section, B cos(k (L - x)) in the lower one; continuity of twist and torque).
std::vector<double> stepped_bar_frequencies(double L1, double J1, double L2, double J2, double c, std::size_t count) {
  const auto f = [&](double k) {
    return J1 * std::cos(k * L1) * std::cos(k * L2) - J2 * std::sin(k * L1) * std::sin(k * L2);
  };
  std::vector<double> roots;
  const double step = 1e-5;  // rad/m, far below the root spacing (~pi / 1200)
  double k0 = 1e-9, f0 = f(k0);
  while (roots.size() < count) {
    const double k1 = k0 + step, f1 = f(k1);
    if (f0 * f1 < 0.0) {
      double lo = k0, hi = k1;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (f(lo) * f(mid) <= 0.0 ? hi : lo) = mid;
      }
      roots.push_back(0.5 * (lo + hi) * c);
    }
    k0 = k1;
    f0 = f1;
  }
  return roots;
}

}  // namespace

TEST_CASE("uniform clamped-free bar: first five frequencies converge at O(h^2) to (2k-1) pi c / 2L", "[fem]") {
  const double L = 1200.0, c = std::sqrt(7.6923e10 / 7850.0);
  for (const std::string mass : {"consistent", "lumped"}) {
    CAPTURE(mass);
    std::vector<std::array<double, 5>> errors;
    for (std::int64_t n : {20, 40, 80}) {
      const Eigen::VectorXd w = frequencies(*uniform_bar(n, mass));
      std::array<double, 5> e{};
      for (int k = 1; k <= 5; ++k) {
        const double exact = (2 * k - 1) * pi * c / (2.0 * L);
        e[k - 1] = (w(k - 1) - exact) / exact;
        // Consistent mass bounds the frequencies from above (Rayleigh-Ritz), lumped mass from below.
        if (mass == "consistent") CHECK(e[k - 1] > 0.0);
        if (mass == "lumped") CHECK(e[k - 1] < 0.0);
      }
      errors.push_back(e);
    }
    for (int k = 0; k < 5; ++k) {
      // Observed order log2(e_h / e_{h/2}) from 40 to 80 elements.
      const double order = std::log2(errors[1][k] / errors[2][k]);
      CAPTURE(k + 1, errors[2][k], order);
      CHECK(order == Approx(2.0).margin(0.02));
      // The leading error term (k pi h / L)^2 / 24 of both mass matrices (+ consistent, - lumped).
      const double h = L / 80.0, kh = (2 * k + 1) * pi * h / (2.0 * L);
      CHECK(std::abs(errors[2][k]) == Approx(kh * kh / 24.0).epsilon(0.01));
    }
  }
}

TEST_CASE("the seed's pipe + collar string against the exact frequency equation of a stepped bar", "[fem]") {
  const double c = std::sqrt(7.6923e10 / 7850.0);
  const double J1 = polar_moment(0.127, 0.095), J2 = polar_moment(0.2286, 0.0762);
  const std::vector<double> exact = stepped_bar_frequencies(1000.0, J1, 200.0, J2, c, 5);
  // A check of the transcendental roots themselves: the fundamental is close to that of a massless-pipe spring
  // on the collar's inertia corrected by a third of the pipe (Rayleigh), sqrt(K / (J_c + J_p / 3)).
  const double K = 1.0 / (1000.0 / (7.6923e10 * J1) + 200.0 / (7.6923e10 * J2));
  CHECK(exact[0] == Approx(std::sqrt(K / (7850.0 * (J2 * 200.0 + J1 * 1000.0 / 3.0)))).epsilon(0.01));
  std::vector<double> previous;
  for (std::int64_t refine : {1, 2, 4}) {
    auto model = make_plugin<ElementModel>("torsional_bar", {{"sections", seed_sections(refine)}});
    const Eigen::VectorXd w = frequencies(*model);
    std::vector<double> e;
    for (int k = 0; k < 5; ++k) e.push_back((w(k) - exact[k]) / exact[k]);
    CAPTURE(refine, e);
    // Seed mesh: +7.6e-6 on the fundamental, +1.0e-3 on the second mode; a quarter of that per halving.
    CHECK(e[0] > 0.0);
    CHECK(e[0] < 1e-5 / double(refine * refine));
    if (!previous.empty())
      for (int k = 0; k < 5; ++k) CHECK(std::log2(previous[k] / e[k]) == Approx(2.0).margin(0.05));
    previous = e;
  }
  // The seed mesh's fundamental, 1.705 rad/s (0.271 Hz): the stick-slip cycle of 3.6.1 is near its period.
  auto seed = make_plugin<ElementModel>("torsional_bar");
  CHECK(frequencies(*seed)(0) == Approx(exact[0]).epsilon(1e-5));
}

TEST_CASE("a torque at the bit twists each section by exactly T L / (G J)", "[fem]") {
  const double T = 3.8e4;
  for (const std::string mass : {"consistent", "lumped"}) {
    auto model = make_plugin<ElementModel>("torsional_bar", {{"sections", seed_sections()}, {"mass", mass}});
    const Assembled a = assemble(*model);
    const auto n = static_cast<std::size_t>(a.K.rows());
    std::vector<double> q(n, 0.0);
    q[n - 1] = T;
    drillsim::banded::SymmetricBandFactor(a.K.data(), n, 1).solve(q.data());
    const double pipe = T * 1000.0 / (7.6923e10 * polar_moment(0.127, 0.095));
    const double collar = T * 200.0 / (7.6923e10 * polar_moment(0.2286, 0.0762));
    CHECK(q[19] == Approx(pipe).epsilon(1e-12));               // node 20: the pipe-collar joint
    CHECK(q[n - 1] - q[19] == Approx(collar).epsilon(1e-10));  // the bit
    CHECK(q[9] == Approx(pipe / 2.0).epsilon(1e-12));          // linear along a section
    // The banded solve agrees with a dense one.
    Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    b(static_cast<Eigen::Index>(n - 1)) = T;
    const Eigen::VectorXd dense = a.K.ldlt().solve(b);
    for (std::size_t i = 0; i < n; ++i) CHECK(q[i] == Approx(dense(static_cast<Eigen::Index>(i))).epsilon(1e-12));
  }
}

TEST_CASE("assembly: tridiagonal, symmetric, inertia and Rayleigh damping (eqs 3.1, 3.2, 3.4)", "[fem]") {
  auto model = make_plugin<ElementModel>("torsional_bar", {{"rayleigh_alpha", 0.03}, {"rayleigh_beta", 0.03}});
  REQUIRE(model->dof_count() == 30);
  CHECK(model->half_bandwidth() == 1);
  CHECK(model->dof("bit_torsional") == 29);
  CHECK(model->dof("nonsense") == -1);
  const Assembled a = assemble(*model);
  CHECK(drillsim::banded::measured_half_bandwidth(a.M.data(), 30) == 1);
  CHECK((a.M - a.M.transpose()).norm() == 0.0);
  CHECK((a.C - (0.03 * a.M + 0.03 * a.K)).norm() <= 1e-12 * a.C.norm());
  // Consistent mass: the entries of the unconstrained string sum to sum rho J L; clamping the top removes its
  // row and column, rho J l_e (1/3 + 2/6) of the first element.
  const double Jp = polar_moment(0.127, 0.095), Jc = polar_moment(0.2286, 0.0762);
  const double total = 7850.0 * (Jp * 1000.0 + Jc * 200.0);
  CHECK(a.M.sum() == Approx(total - 7850.0 * Jp * 50.0 * 2.0 / 3.0).epsilon(1e-12));
  // Element entries: G J / l_e at the first node (two pipe elements meet there), rho J l_e / 6 off the diagonal.
  CHECK(a.K(0, 0) == Approx(2.0 * 7.6923e10 * Jp / 50.0).epsilon(1e-14));
  CHECK(a.M(0, 1) == Approx(7850.0 * Jp * 50.0 / 6.0).epsilon(1e-14));
  CHECK(a.K(29, 29) == Approx(7.6923e10 * Jc / 20.0).epsilon(1e-14));
  // Stiffness annihilates the rigid rotation except through the clamped top: K 1 = (G J / l_e) e_0.
  const Eigen::VectorXd k1 = a.K * Eigen::VectorXd::Ones(30);
  CHECK(k1(0) == Approx(7.6923e10 * Jp / 50.0).epsilon(1e-12));
  CHECK(k1.tail(29).cwiseAbs().maxCoeff() <= 1e-9 * a.K(0, 0));
}

TEST_CASE("Rayleigh damping with alpha != beta: modal ratios zeta_k = alpha / (2 w_k) + beta w_k / 2 (eq 3.4)",
          "[fem]") {
  // alpha and beta differ by 250x, so a swap, a lost factor or C built from the wrong matrix moves every ratio.
  // The modes and frequencies come from M and K alone (checked above against the exact stepped bar).
  const double alpha = 0.5, beta = 0.002;
  for (const std::string mass : {"consistent", "lumped"}) {
    CAPTURE(mass);
    auto model = make_plugin<ElementModel>("torsional_bar",
                                           {{"rayleigh_alpha", alpha}, {"rayleigh_beta", beta}, {"mass", mass}});
    const Assembled a = assemble(*model);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(a.K, a.M);
    const Eigen::MatrixXd& phi = modes.eigenvectors();  // phi^T M phi = I
    const Eigen::MatrixXd modal = phi.transpose() * a.C * phi;
    double worst_ratio = 0.0, worst_coupling = 0.0;
    for (Eigen::Index k = 0; k < modal.rows(); ++k) {
      const double w = std::sqrt(modes.eigenvalues()(k));
      const double zeta = alpha / (2.0 * w) + beta * w / 2.0;
      worst_ratio = std::max(worst_ratio, std::abs(modal(k, k) / (2.0 * w) / zeta - 1.0));
      for (Eigen::Index j = 0; j < k; ++j)
        worst_coupling = std::max(worst_coupling, std::abs(modal(k, j)) / std::sqrt(modal(k, k) * modal(j, j)));
    }
    CHECK(worst_ratio < 1e-9);
    CHECK(worst_coupling < 1e-9);  // proportional damping keeps the undamped modes uncoupled
  }
}

TEST_CASE("torsional_bar refuses bad sections with messages naming the key", "[fem]") {
  const auto refuses = [](std::vector<drillsim::ParameterSet> sections, const std::string& expected) {
    try {
      make_plugin<ElementModel>("torsional_bar", {{"sections", sections}});
      FAIL("accepted");
    } catch (const std::exception& error) {
      CAPTURE(error.what());
      CHECK_THAT(error.what(), Catch::Contains(expected));
    }
  };
  refuses({section(1000.0, 0.127, 0.095, 0)}, "'sections[0].elements' = 0");
  refuses({section(1000.0, 0.127, 0.095, 20), section(-200.0, 0.2286, 0.0762, 10)}, "'sections[1].length' = -200");
  refuses({section(1000.0, 0.127, 0.095, 20, 7850.0, -7.6e10)}, "'sections[0].shear_modulus' = -7");
  refuses({section(1000.0, 0.127, 0.2, 20)}, "'sections[0].inner_diameter' = 0.2");
  refuses({}, "'sections' is empty");
}
