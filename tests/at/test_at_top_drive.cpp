// [at][control] The axial-torsional string of chapter 5 with a top drive (axial_torsional_bar top_drive =
// "controller", docs/control.md section 9a), each against a reference that does not come from the solver:
//   (a) the first torsional natural frequency of string + drive inertia against the bar with a lumped end inertia,
//       tan(beta) = -mu beta (written below);
//   (b) a zero-gain drive (a constant motor torque) without bit torque: the angular momentum 1_t' M (Omega 1_t + v)
//       grows by exactly the applied torque's impulse T_m t;
//   (c) a stiff pi_speed loop reproduces the prescribed top speed within the bound derived below;
//   and the controlled Monte Carlo gives the same bits for any blocking of the samples.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>

#include "at/at_test_support.hpp"
#include "engines/axial_torsional/monte_carlo_study.hpp"
#include "engines/axial_torsional/newmark_sampler.hpp"
#include "support/end_inertia_mode.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::at;
using drillsim::test::make_plugin;

/// A drive whose torque ignores every measurement (zero gains): T_m = `torque`, constant.
class ConstantTorque final : public Controller {
 public:
  explicit ConstantTorque(double torque) : torque_(torque) {}
  Status configure(const ControllerSetup& setup) noexcept override {
    setup_ = setup;
    return Status::ok();
  }
  [[nodiscard]] std::size_t state_size() const noexcept override { return 0; }
  Status initialise(std::size_t, const double*, double*) const noexcept override { return Status::ok(); }
  Status control(const ControllerBlock& b) const noexcept override {
    for (std::size_t s = 0; s < b.samples; ++s) b.motor_torque[s] = torque_;
    return Status::ok();
  }
  ControllerSetup setup_;

 private:
  double torque_;
};

/// A bit that carries weight like a spring (WOB = k d) and no torque: the string's torsion is then loaded by the
/// drive alone.
class TorqueFreeBit final : public BitRockLaw {
 public:
  static constexpr double stiffness = 1e8;  // N/m
  Status evaluate(const BitRockRequest& r) const noexcept override {
    for (std::size_t s = 0; s < r.count; ++s) {
      if (r.weight_on_bit != nullptr) r.weight_on_bit[s] = stiffness * r.depth_of_cut[s];
      r.torque_on_bit[s] = 0.0;
      if (r.weight_on_bit_slope != nullptr) r.weight_on_bit_slope[s] = stiffness;
      if (r.torque_on_bit_slope != nullptr) r.torque_on_bit_slope[s] = 0.0;
      if (r.torque_on_bit_speed_slope != nullptr) r.torque_on_bit_speed_slope[s] = 0.0;
    }
    return Status::ok();
  }
};

std::map<std::string, Value> controlled(std::map<std::string, Value> more = {}) {
  std::map<std::string, Value> p{{"weight_on_bit", 177e3},
                                 {"rotary_speed", 2.0},
                                 {"top_drive", std::string("controller")},
                                 {"drive_inertia", 500.0}};
  for (auto& [k, v] : more) p[k] = v;
  return p;
}

std::map<std::string, Value> span(double duration) {
  return {{"duration", duration}, {"report_time", duration}, {"output_interval", 0.01}};
}

struct Controlled {
  std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> parts;
  std::unique_ptr<FakeStudyContext> context;
  drillsim::at::Study study;
  drillsim::at::MonteCarloResult mc;
};

/// make_study and the Monte Carlo with explicit components (the law and the controller may be the tests' own).
void run_controlled(Controlled& c, const std::map<std::string, Value>& model, std::shared_ptr<Plugin> law,
                    std::shared_ptr<Plugin> controller, const std::map<std::string, Value>& solver, double S0,
                    std::uint64_t samples, std::size_t block = 32) {
  c.parts = {{"model", make_plugin<ElementModel>("axial_torsional_bar", model)},
             {"bit_rock", std::move(law)},
             {"friction", seed_friction()},
             {"excitation", white_noise(S0)}};
  if (controller) c.parts.emplace_back("controller", std::move(controller));
  c.context = std::make_unique<FakeStudyContext>(solver_parameters(drillsim::at::common_schema(), solver), c.parts);
  REQUIRE(drillsim::at::make_study(*c.context, c.study));
  REQUIRE(drillsim::at::run_monte_carlo(*c.context, c.study, samples, block, c.mc));
}

double summary(const Controlled& c, std::size_t sample, drillsim::at::SamplerSummary which) {
  return c.mc.values[sample * c.mc.stride + 2 * c.study.grid.record_steps.size() + which];
}

}  // namespace

TEST_CASE("at top drive (a): first torsional mode of a bar with a lumped end inertia, tan(beta) = -mu beta",
          "[at][control]") {
  // Uniform bar of length L, free at the bit, inertia J_t at the top. theta = cos(k (L - x)) is free at x = L; the
  // top's equation J_t theta'' = G I_p theta_x at x = 0 gives -J_t omega^2 cos(kL) = G I_p k sin(kL), i.e. with
  // omega = c k, c^2 = G / rho, beta = kL and mu = J_t / (rho I_p L): tan(beta) = -mu beta, first root in
  // (pi/2, pi). The torsional block of the axial-torsional string (the DOFs in rad) with the drive inertia is that
  // bar discretised; its lowest nonzero eigenvalue (the zero one is the free string's rigid rotation) is omega^2.
  const double L = 1000.0, D = 0.127, d = 0.095, G = 7.6923e10;
  const double Ip = pi / 32.0 * (std::pow(D, 4) - std::pow(d, 4)), J_bar = rho * Ip * L;
  const std::size_t elements = 200;
  for (const double mu : {0.5, 2.0}) {
    const double beta = drillsim::test::end_inertia_first_root(mu), exact = beta * std::sqrt(G / rho) / L;
    for (const char* mass : {"consistent", "lumped"}) {
      ParameterSet section;
      section.set("name", std::string("pipe"));
      section.set("outer_diameter", D);
      section.set("inner_diameter", d);
      section.set("length", L);
      section.set("elements", static_cast<std::int64_t>(elements));
      const auto model = make_plugin<ElementModel>("axial_torsional_bar",
                                                   controlled({{"drive_inertia", mu * J_bar},
                                                               {"mass_matrix", std::string(mass)},
                                                               {"shear_modulus", G},
                                                               {"sections", std::vector<ParameterSet>{section}}}));
      const auto* m = dynamic_cast<const ElementModel*>(model.get());
      const auto n = static_cast<Eigen::Index>(m->dof_count());
      Eigen::MatrixXd M(n, n), C(n, n), K(n, n);
      REQUIRE(m->assemble(M.data(), C.data(), K.data()));
      std::vector<Eigen::Index> rotations;
      const auto dofs = m->dofs();
      for (std::size_t i = 0; i < dofs.size(); ++i)
        if (dofs[i].unit == "rad") rotations.push_back(static_cast<Eigen::Index>(i));
      REQUIRE(rotations.size() == elements + 1);
      REQUIRE(m->dof("top") == rotations.front());
      const auto r = static_cast<Eigen::Index>(rotations.size());
      Eigen::MatrixXd Mt(r, r), Kt(r, r);
      for (Eigen::Index i = 0; i < r; ++i)
        for (Eigen::Index j = 0; j < r; ++j) {
          Mt(i, j) = M(rotations[static_cast<std::size_t>(i)], rotations[static_cast<std::size_t>(j)]);
          Kt(i, j) = K(rotations[static_cast<std::size_t>(i)], rotations[static_cast<std::size_t>(j)]);
        }
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(Kt, Mt, Eigen::EigenvaluesOnly);
      REQUIRE(modes.info() == Eigen::Success);
      CHECK(std::abs(modes.eigenvalues()(0)) < 1e-9 * modes.eigenvalues()(1));  // the rigid rotation
      const double omega = std::sqrt(modes.eigenvalues()(1));
      // Linear elements: consistent mass above the root, lumped below, each within (k h)^2 / 12 relative.
      const double kh = beta / static_cast<double>(elements);
      INFO("mu = " << mu << ", " << mass << ": exact " << exact << ", FEM " << omega);
      CHECK(std::abs(omega / exact - 1.0) <= kh * kh / 12.0);
      if (std::string(mass) == "consistent")
        CHECK(omega > exact);
      else
        CHECK(omega < exact);
    }
  }
}

TEST_CASE("at top drive (b): a constant motor torque without bit torque grows 1_t' M (Omega 1_t + v) by T_m t",
          "[at][control]") {
  // With alpha = 0 the Rayleigh damping is beta K, and K 1_t = 0 (the free torsional string): 1_t' C = 1_t' K = 0,
  // the axial loads have no torsional part and the bit carries no torque, so eq 5.33 multiplied by 1_t' leaves
  // 1_t' M (v' - v) = dt T_m for the held torque (the trapezoidal rule is exact for it): L(t) = L(0) + T_m t.
  const double duration = 2.0, omega = 2.0;
  for (const double torque : {0.0, 3000.0}) {
    Controlled c;
    run_controlled(c, controlled({{"rayleigh_alpha", 0.0}}), std::make_shared<TorqueFreeBit>(),
                   std::make_shared<ConstantTorque>(torque), span(duration), 0.0, 2);
    REQUIRE(c.study.system.controlled);
    const Eigen::MatrixXd& M = c.study.system.mass;
    double rotation_inertia = 0.0;  // 1_t' M 1_t
    const auto dofs = c.study.system.model->dofs();
    for (std::size_t i = 0; i < dofs.size(); ++i)
      for (std::size_t j = 0; j < dofs.size(); ++j)
        if (dofs[i].unit == "rad" && dofs[j].unit == "rad")
          rotation_inertia += M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    const double expected = rotation_inertia * omega + torque * duration;
    const double measured = summary(c, 0, drillsim::at::angular_momentum_end);
    INFO("T_m = " << torque << ": L(end) " << measured << ", expected " << expected);
    // Rounding only: 1e-10 of J Omega, which is 2e-7 of the impulse T_m t.
    CHECK(std::abs(measured - expected) <= 1e-10 * rotation_inertia * omega);
    CHECK(summary(c, 0, drillsim::at::stuck_steps) == 0.0);
    if (torque == 0.0) {  // no torque anywhere: the string turns rigidly at the set speed
      const std::size_t records = c.study.grid.record_steps.size();
      for (std::size_t j = 0; j < records; ++j) CHECK(std::abs(c.mc.values[records + j] - omega) < 1e-9);
    }
  }
}

TEST_CASE("at top drive (c): a stiff pi_speed loop reproduces the prescribed top speed within the derived bound",
          "[at][control]") {
  // Lumped mass (the top's row of M is M_tt alone), PI gains kp = 2 a M_tt, ki = a^2 M_tt. The drive's equation
  // M_tt e' = T_m - T_s with T_m = -kp e + I, I' = -ki e, I(0) = T_s(0) gives e = -(1/M_tt) s / (s + a)^2 [T_s -
  // T_s(0)] for the speed error e = Omega_t - Omega; the impulse response (1 - a t) e^(-a t) has L1 norm 2 / (e a), so
  //   |e| <= 2 max|T_s - T_s(0)| / (e a M_tt),  and the angle lag |theta_e| <= max|T_s - T_s(0)| / (a^2 M_tt).
  // The string below the top feels the top's deviation as the force k_1 theta_e + beta k_1 e on node 1 (the top
  // element's spring and its Rayleigh beta part). The axial motion does not depend on the torsion (the drag bit's
  // WOB is a function of the depth of cut), so with the same noise it is the same in both runs, and at 10 rad/s the
  // bit never sticks and the exponential friction's slope (e^-10 of its static part) is nil: the bit speed's
  // difference is that force through the linear clamped string, |d omega_b| <= ||h||_1 (k_1 theta_max + beta k_1
  // e_max) with h the bit speed's impulse response to a unit torque on node 1 (integrated below by Newmark).
  const double a = 200.0, omega = 10.0, duration = 4.0;
  const std::map<std::string, Value> shared{
      {"weight_on_bit", 177e3}, {"rotary_speed", omega}, {"mass_matrix", std::string("lumped")}};
  Controlled prescribed;
  run_controlled(prescribed, shared, make_plugin<BitRockLaw>("drag_bit"), nullptr, span(duration), 1e5, 2);
  // The gains from M_tt: the controlled model's top entry.
  std::map<std::string, Value> drive = shared;
  drive["top_drive"] = std::string("controller");
  drive["drive_inertia"] = 500.0;
  const auto probe = make_plugin<ElementModel>("axial_torsional_bar", drive);
  const auto* m = dynamic_cast<const ElementModel*>(probe.get());
  const auto n = static_cast<Eigen::Index>(m->dof_count());
  Eigen::MatrixXd M(n, n), C(n, n), K(n, n);
  REQUIRE(m->assemble(M.data(), C.data(), K.data()));
  const Eigen::Index top = m->dof("top");
  const double Mtt = M(top, top);
  Controlled loop;
  run_controlled(loop, drive, make_plugin<BitRockLaw>("drag_bit"),
                 make_plugin<Controller>("pi_speed", {{"max_torque", 1e6},
                                                      {"max_power", 1e9},
                                                      {"tuning", std::string("given")},
                                                      {"speed_gain", 2.0 * a * Mtt},
                                                      {"integral_gain", a * a * Mtt}}),
                 span(duration), 1e5, 2);
  const double dT = summary(loop, 0, drillsim::at::surface_torque_change);
  const double e_bound = 2.0 * dT / (std::exp(1.0) * a * Mtt), theta_bound = dT / (a * a * Mtt);
  CHECK(summary(loop, 0, drillsim::at::saturated_steps) == 0.0);
  CHECK(summary(loop, 0, drillsim::at::top_speed_error_max) <= e_bound);

  // ||h||_1: the clamped string's rotation DOFs below the top (lumped M, C = alpha M + beta K), a unit torque
  // impulse on node 1, the bit speed's |response| integrated over 40 s (the first mode's decay time is ~5 s).
  std::vector<Eigen::Index> below;
  const auto dofs = m->dofs();
  for (std::size_t i = 0; i < dofs.size(); ++i)
    if (dofs[i].unit == "rad" && static_cast<Eigen::Index>(i) != top) below.push_back(static_cast<Eigen::Index>(i));
  const auto r = static_cast<Eigen::Index>(below.size());
  Eigen::MatrixXd Mr(r, r), Cr(r, r), Kr(r, r);
  for (Eigen::Index i = 0; i < r; ++i)
    for (Eigen::Index j = 0; j < r; ++j) {
      const auto bi = below[static_cast<std::size_t>(i)], bj = below[static_cast<std::size_t>(j)];
      Mr(i, j) = M(bi, bj), Cr(i, j) = C(bi, bj), Kr(i, j) = K(bi, bj);
    }
  const double k1 = -K(top, below.front()), beta = 0.1;  // the top element's G J / l, the model's default beta
  const double h = 1e-3;
  const Eigen::MatrixXd E = Mr + 0.5 * h * Cr + 0.25 * h * h * Kr;
  const Eigen::LDLT<Eigen::MatrixXd> solver(E);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(r), v = Mr.ldlt().solve(Eigen::VectorXd::Unit(r, 0));  // unit impulse
  double l1 = 0.0;
  for (int step = 0; step < 40000; ++step) {
    const Eigen::VectorXd dv = solver.solve(-h * (Cr * v + Kr * (q + 0.5 * h * v)));
    const double before = std::abs(v(r - 1));
    q += h * (v + 0.5 * dv);
    v += dv;
    l1 += 0.5 * h * (before + std::abs(v(r - 1)));
  }
  const double bit_bound = l1 * (k1 * theta_bound + beta * k1 * e_bound);

  const std::size_t records = loop.study.grid.record_steps.size();
  double depth_difference = 0.0, speed_difference = 0.0;
  for (std::size_t s = 0; s < 2; ++s)
    for (std::size_t j = 0; j < records; ++j) {
      depth_difference = std::max(depth_difference, std::abs(loop.mc.values[s * loop.mc.stride + j] -
                                                             prescribed.mc.values[s * prescribed.mc.stride + j]));
      speed_difference =
          std::max(speed_difference, std::abs(loop.mc.values[s * loop.mc.stride + records + j] -
                                              prescribed.mc.values[s * prescribed.mc.stride + records + j]));
    }
  INFO("max|dT_s| " << dT << " N m, |e| " << summary(loop, 0, drillsim::at::top_speed_error_max) << " <= " << e_bound
                    << ", ||h||_1 " << l1 << ", bit speed difference " << speed_difference << " <= " << bit_bound
                    << ", depth difference " << depth_difference);
  CHECK(summary(loop, 0, drillsim::at::stuck_steps) == 0.0);
  CHECK(summary(prescribed, 0, drillsim::at::stuck_steps) == 0.0);
  CHECK(depth_difference <= 1e-12);  // the axial motion is the torsion's input only
  CHECK(speed_difference <= bit_bound);
  CHECK(speed_difference > 0.0);  // the drive does move: the comparison is not of one run with itself
}

TEST_CASE("at top drive: the controlled Monte Carlo gives the same bits for any blocking of the samples",
          "[at][control]") {
  std::vector<std::vector<double>> runs;
  for (const std::size_t block : {std::size_t{1}, std::size_t{3}, std::size_t{7}}) {
    Controlled c;
    run_controlled(c, controlled(), make_plugin<BitRockLaw>("drag_bit"),
                   make_plugin<Controller>("soft_torque", {{"max_torque", 1e5}, {"max_power", 1.5e6}}), span(0.3), 1e5,
                   7, block);
    runs.push_back(c.mc.values);
  }
  REQUIRE(runs[0].size() == runs[1].size());
  CHECK(runs[0] == runs[1]);
  CHECK(runs[0] == runs[2]);
}
