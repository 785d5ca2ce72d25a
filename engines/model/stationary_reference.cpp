#include "stationary_reference.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <drillsim/linear_response.hpp>
#include <drillsim/parameter_checks.hpp>
#include <functional>
#include <vector>

namespace drillsim::model_mc {

namespace {

constexpr double pi = 3.141592653589793238462643383279502884;
constexpr double two_pi = 2.0 * pi;  // white noise: E[xi(t) xi(t + tau)] = 2 pi S0 delta(tau)

/// Moments of the density exp(log_density(x)) on the real line, where log_density is built from a drift by a
/// cumulative trapezoid rule on a grid with a node at 0 (a friction drift jumps there). The range doubles until
/// the density at both ends is below e^-46 (1e-20) of its largest value on the grid.
StationaryMoments moments_of(const std::function<double(double)>& drift, double weight, double scale) {
  constexpr std::size_t cells = 40000;  // per side; error O(h^2) ~ 1e-10 relative (tests: N vs 2N)
  constexpr double cutoff = 46.0;
  double range = scale;
  std::vector<double> x, log_p;
  for (int attempt = 0; attempt < 80; ++attempt, range *= 2.0) {
    const double h = range / static_cast<double>(cells);
    x.assign(2 * cells + 1, 0.0);
    log_p.assign(2 * cells + 1, 0.0);
    for (std::size_t i = 0; i <= 2 * cells; ++i) x[i] = (static_cast<double>(i) - static_cast<double>(cells)) * h;
    // Integrate outwards from 0 on each side, the drift evaluated on that side's limit at 0.
    double potential = 0.0, previous = drift(std::nextafter(0.0, 1.0));
    for (std::size_t i = cells + 1; i <= 2 * cells; ++i) {
      const double f = drift(x[i]);
      potential += 0.5 * h * (previous + f);
      log_p[i] = weight * potential;
      previous = f;
    }
    previous = drift(std::nextafter(0.0, -1.0));
    potential = 0.0;
    for (std::size_t i = cells; i-- > 0;) {
      const double f = drift(x[i]);
      potential -= 0.5 * h * (previous + f);
      log_p[i] = weight * potential;
      previous = f;
    }
    const double top = *std::max_element(log_p.begin(), log_p.end());
    if (log_p.front() < top - cutoff && log_p.back() < top - cutoff) break;
  }
  const double top = *std::max_element(log_p.begin(), log_p.end());
  const double h = x[1] - x[0];
  // Simpson's rule on [-L, 0] and [0, L] separately (an even number of cells each): the density has a kink at 0
  // where a friction drift jumps, and a rule across it would lose its order there.
  double mass = 0.0, first = 0.0, second = 0.0, negative = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::size_t j = i % cells;  // position inside its side; the node at 0 ends one side and starts the other
    const double simpson = (i == 0 || i + 1 == x.size()) ? 1.0 : (i == cells ? 2.0 : (j % 2 == 1 ? 4.0 : 2.0));
    const double w = simpson * h / 3.0 * std::exp(log_p[i] - top);
    mass += w;
    first += w * x[i];
    second += w * x[i] * x[i];
    // P(x < 0): the left side's Simpson sum, in which the node at 0 has weight 1.
    if (i < cells) negative += w;
    if (i == cells) negative += 0.5 * w;
  }
  return {first / mass, second / mass, negative / mass};
}

}  // namespace

Status fokker_planck_reference(const ModelSystem& s, double S0, double noise_mean, StationaryReference& out) {
  if (s.dofs != 1 || !s.driven_dofs.empty())
    return Status::not_provided("the exact Fokker-Planck density is implemented for one free DOF (this model has " +
                                std::to_string(s.dofs) + " DOFs, " + std::to_string(s.driven_dofs.size()) + " driven)");
  if (!(S0 > 0.0)) return Status::not_provided("the excitation is not white noise of positive density S0");
  const double m = s.mass(0, 0), c = s.damping(0, 0), k = s.stiffness(0, 0), b = s.load(0);
  auto nonlinear = [&](double x, double v) {
    if (!s.nonlinear) return 0.0;
    double force = 0.0;
    ForceBlock block;
    block.samples = 1;
    block.displacement = s.first_order ? nullptr : &x;
    block.velocity = &v;
    block.force = &force;
    return s.model->nonlinear_force(block) ? force : std::nan("");
  };
  auto friction = [&](double v) {
    double total = 0.0;
    for (const ContactPoint& contact : s.contacts) {
      const double u = v - contact.ground_speed, speed = std::abs(u);
      double mu = 0.0;
      FrictionRequest request;
      request.count = 1;
      request.sliding_speed = &speed;
      request.coefficient = &mu;
      s.friction->kinetic(request);
      total -= contact.normal_force * contact.lever_arm * mu * (u > 0.0 ? 1.0 : (u < 0.0 ? -1.0 : 0.0));
    }
    return total;
  };
  if (s.first_order) {
    auto drift = [&](double w) { return b - c * w - nonlinear(0.0, w) + friction(w) + noise_mean; };
    const double scale = c > 0.0 ? std::sqrt(pi * S0 / (m * c)) : std::sqrt(pi * S0 / m);
    out = {};
    out.rate = moments_of(drift, m / (pi * S0), scale);
    out.method = "exact stationary Fokker-Planck density p(w) ~ exp((M / (pi S0)) int F), by quadrature";
    return Status::ok();
  }
  if (!s.contacts.empty())
    return Status::not_provided("a friction contact on a second-order DOF has no potential (the drift depends on v)");
  if (!(c > 0.0)) return Status::not_provided("the stationary density needs a positive linear damping c");
  // A potential system: f must not depend on the velocity (a Van der Pol term does).
  for (const double x : {-2.0, -0.5, 0.3, 1.7})
    for (const double v : {-1.3, 0.9}) {
      const double f0 = nonlinear(x, 0.0), f1 = nonlinear(x, v);
      if (!(std::abs(f1 - f0) <= 1e-12 * (1.0 + std::abs(f0))))
        return Status::not_provided(
            "the model's nonlinear force depends on the velocity (e.g. a Van der Pol term): no exact potential "
            "density");
    }
  auto restoring = [&](double x) { return -(k * x + nonlinear(x, 0.0) - b - noise_mean); };
  const double scale = k > 0.0 ? std::sqrt(pi * S0 / (c * k)) : 1.0;
  out = {};
  out.has_displacement = true;
  out.displacement = moments_of(restoring, c / (pi * S0), scale);
  const double velocity_variance = pi * S0 / (c * m);  // the Maxwell factor exp(-(c / (pi S0)) m v^2 / 2)
  out.rate = {0.0, velocity_variance, 0.5};
  out.method = "exact stationary Fokker-Planck density p ~ exp(-(c / (pi S0)) (m v^2 / 2 + U(x))), by quadrature";
  return Status::ok();
}

bool time_invariant_bit_rock(ConfigReport& report, const std::string& solver, ModelSystem& s) {
  for (ContactPoint& contact : s.contacts) {
    if (contact.law != ContactPoint::Law::bit_rock) continue;
    // Slip values only: white noise on the contact DOF leaves u = 0 on a set of zero measure (model_system.hpp).
    const double torque = cutting_torque(s, contact, 0.0, false);
    bool constant = std::isfinite(torque);
    // Instants unrelated to any harmonic's period: a sine of non-zero amplitude vanishes at all of them only by
    // accident; the law's own harmonic amplitude (where it reports one) is checked as well.
    for (const double t : {0.37, 1.9, 7.3, 13.1, 29.7, 101.3})
      constant = constant &&
                 std::abs(cutting_torque(s, contact, t, false) - torque) <= 1e-12 * std::max(1.0, std::abs(torque));
    HarmonicTorque harmonic;
    const bool reported = s.bit_rock != nullptr && s.bit_rock->harmonic_torque(s.bit_top_speed, harmonic);
    if (reported && harmonic.amplitude != 0.0) constant = false;
    if (!constant) {
      report.error_at(
          "bit_rock", reported ? "harmonic_amplitude" : "plugin",
          "the cutting torque varies in time (a + b sin(omega_1 t) in slip, eq 4.7" +
              (reported ? ": b = " + law_checks::number(harmonic.amplitude) + " N m" : std::string()) +
              "): under a periodic cutting torque there is no stationary state for " + solver +
              " to find. Use monte_carlo (its long-run statistics over [statistics_start, duration]) or "
              "model_path_integration (the transient density), or a constant cutting torque (harmonic_amplitude = "
              "0)");
      return false;
    }
    // Eqs 4.7-4.8: TOB = T_cut + W r_b mu(|u|) sgn(u), the cutting part a constant torque on the DOF.
    s.load(static_cast<Eigen::Index>(contact.dof)) += torque;
    contact.law = ContactPoint::Law::friction;
  }
  return true;
}

Status lyapunov_reference(const ModelSystem& s, std::size_t dof, double S0, double noise_mean,
                          StationaryReference& out) {
  if (s.nonlinear || !s.contacts.empty() || !s.driven_dofs.empty())
    return Status::not_provided(
        "the Lyapunov reference needs a linear model (no nonlinear force, no contact, no prescribed speed)");
  const auto n = static_cast<Eigen::Index>(s.dofs), e = static_cast<Eigen::Index>(s.excitation_dof),
             r = static_cast<Eigen::Index>(dof);
  Eigen::VectorXd force = s.load;
  force(e) += noise_mean;
  auto gaussian = [](double mean, double variance) {
    const double sd = std::sqrt(variance);
    return StationaryMoments{mean, variance + mean * mean, 0.5 * std::erfc(mean / (sd * std::sqrt(2.0)))};
  };
  out = {};
  if (s.first_order) {
    const Eigen::MatrixXd Minv = s.mass.inverse();
    const Eigen::MatrixXd A = -Minv * s.damping;
    const Eigen::VectorXd bvec = Minv.col(e);
    const Eigen::MatrixXd Q = two_pi * S0 * bvec * bvec.transpose();
    const Eigen::MatrixXd P = linear::stationary_covariance(A, Q);
    const Eigen::VectorXd mean = s.damping.fullPivLu().solve(force);
    out.rate = gaussian(mean(r), P(r, r));
  } else {
    const Eigen::MatrixXd A = linear::state_matrix(s.mass, s.damping, s.stiffness);
    const Eigen::MatrixXd Q = linear::force_noise_intensity(s.mass, e, S0);
    const Eigen::MatrixXd P = linear::stationary_covariance(A, Q);
    const Eigen::VectorXd mean = s.stiffness.fullPivLu().solve(force);
    out.has_displacement = true;
    out.displacement = gaussian(mean(r), P(r, r));
    out.rate = gaussian(0.0, P(n + r, n + r));
  }
  out.method = "exact stationary covariance A P + P A^T + Q = 0 (Lyapunov), Gaussian";
  return Status::ok();
}

}  // namespace drillsim::model_mc
