#include "gaussian_closure.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <drillsim/gauss_hermite.hpp>
#include <drillsim/linear_response.hpp>
#include <limits>

namespace drillsim::model_mc {

namespace {

constexpr double pi = 3.141592653589793238462643383279502884;
constexpr std::size_t chunk = 4096;  // quadrature nodes per nonlinear_force() call

/// E[f + h] and E[d(f + h)/dq], E[d(f + h)/dq'] (first order: dq is unused) under N(mean, P).
struct Expectations {
  Eigen::VectorXd force;
  Eigen::MatrixXd dq, dv;
};

/// The state layout: second order z = (q, q'), 2n; first order z = w, n. Speeds start at `speed_offset`.
struct Layout {
  std::size_t n = 0, size = 0, speed_offset = 0;
  bool first_order = false;
};

/// The state layout of a system: second order z = (q, q'), first order z = w.
Layout layout_of(const ModelSystem& s) {
  Layout L;
  L.n = s.dofs;
  L.first_order = s.first_order;
  L.size = s.first_order ? L.n : 2 * L.n;
  L.speed_offset = s.first_order ? 0 : L.n;
  return L;
}

/// Whether state component j belongs to a free DOF (a driven DOF's angle Omega t and speed Omega are known).
bool free_component(const ModelSystem& s, const Layout& L, std::size_t j) {
  const std::size_t dof = j < L.speed_offset ? j : j - L.speed_offset;
  return std::find(s.driven_dofs.begin(), s.driven_dofs.end(), dof) == s.driven_dofs.end();
}

/// The free part of the system. With DOFs at a prescribed speed (the seed's driven top, eq 5.14) the driven
/// angles Omega t and speeds Omega are deterministic: they leave the unknowns, and their coupling
/// -(C_FD Omega + K_FD Omega t) moves to the right-hand side as a known load F(t), which enters the mean equation
/// and not the covariance (the seed's H_n: eq 5.44 carries it, eq 5.42 only through the mean's outer product).
/// The moments are kept in the full state layout, the driven rows of P zero; the equations are those of the free
/// rows, with M, C, K restricted to the free DOFs (M_FD q_D'' = 0 at a constant speed).
struct FreePart {
  std::vector<Eigen::Index> dofs = {}, state = {}, driven = {};  // free DOFs, free state components, driven DOFs
  Eigen::VectorXd driven_speed = {};
  Eigen::MatrixXd mass = {};
  Eigen::Index excitation = 0;  // the excitation DOF's index among the free DOFs
};

FreePart free_part(const ModelSystem& s, const Layout& L) {
  FreePart F;
  for (const std::size_t i : s.free_dofs) F.dofs.push_back(static_cast<Eigen::Index>(i));
  for (const std::size_t i : s.driven_dofs) F.driven.push_back(static_cast<Eigen::Index>(i));
  F.driven_speed = Eigen::Map<const Eigen::VectorXd>(s.driven_speed.data(), static_cast<Eigen::Index>(F.driven.size()));
  for (const Eigen::Index i : F.dofs) F.state.push_back(i);
  if (!L.first_order)
    for (const Eigen::Index i : F.dofs) F.state.push_back(static_cast<Eigen::Index>(L.n) + i);
  F.mass = s.mass(F.dofs, F.dofs);
  const auto at = std::find(F.dofs.begin(), F.dofs.end(), static_cast<Eigen::Index>(s.excitation_dof));
  F.excitation = at - F.dofs.begin();  // make_system refuses an excitation on a driven DOF
  return F;
}

/// Q = 2 pi S0 b b^T of white noise of density S0 at the excitation DOF, b its column of the free state equations.
Eigen::MatrixXd noise_matrix(const ModelSystem& s, const FreePart& F, double S0) {
  if (!s.first_order) return linear::force_noise_intensity(F.mass, F.excitation, S0);
  const Eigen::VectorXd b = s.free_mass_inverse.col(F.excitation);
  return 2.0 * pi * S0 * b * b.transpose();
}

/// The free state's matrix of the equivalent linear system, [[0, I], [-M_FF^-1 (K + K_eq)_FF, -M_FF^-1
/// (C + C_eq)_FF]] (first order -M^-1 (C + C_eq)).
Eigen::MatrixXd free_state_matrix(const ModelSystem& s, const FreePart& F, const Eigen::MatrixXd& K,
                                  const Eigen::MatrixXd& C) {
  if (s.first_order) return -s.free_mass_inverse * C;
  return linear::state_matrix(F.mass, C(F.dofs, F.dofs), K(F.dofs, F.dofs));
}

/// The rigid drift of a driven model: the free DOFs turn on average at u_F = -K_FF^-1 K_FD Omega_D, the rates at
/// which the spring loads of the growing driven angles balance, so q(t) = t w + y(t) with w = (u_F, Omega_D) and
/// the relative coordinates y free of any ramp (K_FF y_F + K_FD y_D with y_D = 0). Zero without a drive.
Status drift_rates(const ModelSystem& s, const FreePart& F, Eigen::VectorXd& w) {
  w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.dofs));
  if (F.driven.empty()) return Status::ok();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(s.stiffness(F.dofs, F.dofs));
  if (!lu.isInvertible())
    return Status::invalid(
        "[model] has a free DOF without a spring path to the driven one (K restricted to the free DOFs is "
        "singular): its angle drifts without bound, so no coordinates relative to the drive are stationary; "
        "use mode = \"transient\"");
  const Eigen::VectorXd u = -lu.solve(s.stiffness(F.dofs, F.driven) * F.driven_speed);
  w(F.dofs) = u;
  w(F.driven) = F.driven_speed;
  return Status::ok();
}

/// The Gauss-Hermite order per dimension: the asked one, lowered until the product rule over `dims` fits
/// options.max_nodes; refused below 3.
Status hermite_order_for(const std::vector<std::size_t>& dims, const ClosureOptions& options, std::size_t& order) {
  order = options.hermite_order;
  if (dims.empty()) return Status::ok();
  const double fit =
      std::floor(std::pow(static_cast<double>(options.max_nodes), 1.0 / static_cast<double>(dims.size())) + 1e-9);
  order = std::min(order, static_cast<std::size_t>(fit));
  if (order < 3)
    return Status::invalid("[model] its nonlinear force depends on " + std::to_string(dims.size()) +
                           " state components: a product Gauss-Hermite rule of order 3 needs more than " +
                           std::to_string(options.max_nodes) + " nodes");
  return Status::ok();
}

/// Evaluates the model's force and Jacobians at `count` states given in SoA (n x count each); q null for first order.
Status evaluate(const ModelSystem& s, const Layout& L, double time, std::size_t count, const double* q, const double* v,
                std::vector<double>& f, std::vector<double>& jq, std::vector<double>& jv) {
  f.assign(L.n * count, 0.0);
  jv.assign(L.n * L.n * count, std::numeric_limits<double>::quiet_NaN());
  jq.assign(L.first_order ? 0 : L.n * L.n * count, std::numeric_limits<double>::quiet_NaN());
  ForceBlock block;
  block.samples = count;
  block.time = time;
  block.displacement = q;
  block.velocity = v;
  block.force = f.data();
  block.displacement_jacobian = L.first_order ? nullptr : jq.data();
  block.velocity_jacobian = jv.data();
  DRILLSIM_TRY(s.model->nonlinear_force(block));
  for (const double value : jv)
    if (!std::isfinite(value))
      return Status::invalid("[model] nonlinear_force() returned no finite Jacobian d f / d q' (the closure needs it)");
  for (const double value : jq)
    if (!std::isfinite(value))
      return Status::invalid("[model] nonlinear_force() returned no finite Jacobian d f / d q (the closure needs it)");
  return Status::ok();
}

/// Refuses (naming the transient mode) a driven model whose nonlinear force changes under the rigid drift
/// q -> q + tau w or with time: then the relative coordinates see a time-varying force and are not stationary.
/// Checked at four probe states over mean +- 2 sd, shifted by tau = 1 s and 100 s.
Status require_drift_invariant(const ModelSystem& s, const Layout& L, const Eigen::VectorXd& w,
                               const Eigen::VectorXd& mean, const Eigen::MatrixXd& P) {
  if (s.driven_dofs.empty() || !s.nonlinear) return Status::ok();
  constexpr std::size_t probes = 4;
  std::vector<double> q(L.n * probes), v(L.n * probes), f0, f1, jq, jv;
  for (std::size_t i = 0; i < L.size; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const double sd = P(ii, ii) > 0.0 ? std::sqrt(P(ii, ii)) : 1.0;
    for (std::size_t k = 0; k < probes; ++k)
      (i < L.n ? q[i * probes + k] : v[(i - L.n) * probes + k]) =
          mean(ii) + 2.0 * sd * std::sin(0.5 + 1.3 * static_cast<double>(i) + 2.9 * static_cast<double>(k));
  }
  DRILLSIM_TRY(evaluate(s, L, 0.0, probes, q.data(), v.data(), f0, jq, jv));
  double scale = 0.0;
  for (const double value : f0) scale = std::max(scale, std::abs(value));
  for (const double tau : {1.0, 100.0}) {
    std::vector<double> shifted = q;
    for (std::size_t i = 0; i < L.n; ++i)
      for (std::size_t k = 0; k < probes; ++k) shifted[i * probes + k] += tau * w(static_cast<Eigen::Index>(i));
    DRILLSIM_TRY(evaluate(s, L, tau, probes, shifted.data(), v.data(), f1, jq, jv));
    for (std::size_t k = 0; k < f0.size(); ++k)
      if (!(std::abs(f1[k] - f0[k]) <= 1e-9 * scale))
        return Status::invalid(
            "[model] drives a DOF at a prescribed speed and its nonlinear force changes under the rigid rotation "
            "at the drive's rates (or with time): the coordinates relative to the drive are not stationary, so "
            "the stationary closure has nothing to converge to; use mode = \"transient\"");
  }
  return Status::ok();
}

/// The state components the model's force depends on: those with a non-zero Jacobian column at any of four
/// probe states spread over mean +- 2 sd (a polynomial term vanishes at no more than a few isolated points).
Status force_dimensions(const ModelSystem& s, const Layout& L, const Eigen::VectorXd& mean, const Eigen::MatrixXd& P,
                        std::vector<std::size_t>& dims) {
  constexpr std::size_t probes = 4;
  std::vector<double> q(L.first_order ? 0 : L.n * probes), v(L.n * probes), f, jq, jv;
  for (std::size_t i = 0; i < L.size; ++i) {
    const double sd = P(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) > 0.0
                          ? std::sqrt(P(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)))
                          : 1.0;
    for (std::size_t k = 0; k < probes; ++k) {
      const double z = mean(static_cast<Eigen::Index>(i)) +
                       2.0 * sd * std::sin(1.0 + 1.7 * static_cast<double>(i) + 2.3 * static_cast<double>(k));
      (i < L.speed_offset ? q[i * probes + k] : v[(i - L.speed_offset) * probes + k]) = z;
    }
  }
  DRILLSIM_TRY(evaluate(s, L, 0.0, probes, L.first_order ? nullptr : q.data(), v.data(), f, jq, jv));
  dims.clear();
  for (std::size_t j = 0; j < L.size; ++j) {
    if (!free_component(s, L, j)) continue;  // a driven DOF's angle and speed are deterministic
    const bool speed = j >= L.speed_offset;
    const std::size_t col = speed ? j - L.speed_offset : j;
    const std::vector<double>& J = speed ? jv : jq;
    bool used = false;
    for (std::size_t i = 0; i < L.n && !used; ++i)
      for (std::size_t k = 0; k < probes && !used; ++k) used = J[(i * L.n + col) * probes + k] != 0.0;
    if (used) dims.push_back(j);
  }
  return Status::ok();
}

/// E[f], E[df/dq], E[df/dq'] by the product Gauss-Hermite rule over `dims`, the other components at their mean.
Status force_expectations(const ModelSystem& s, const Layout& L, double time, const std::vector<std::size_t>& dims,
                          const quadrature::GaussHermiteRule& rule, const Eigen::VectorXd& mean,
                          const Eigen::MatrixXd& P, Expectations& E) {
  const std::size_t d = dims.size(), p = rule.nodes.size();
  if (d == 0) return Status::ok();
  Eigen::MatrixXd Pd(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d));
  for (std::size_t a = 0; a < d; ++a)
    for (std::size_t b = 0; b < d; ++b)
      Pd(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) =
          P(static_cast<Eigen::Index>(dims[a]), static_cast<Eigen::Index>(dims[b]));
  // A square root of P restricted to dims that allows a singular P (a component without noise).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(Pd);
  const Eigen::MatrixXd root = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  std::size_t total = 1;
  for (std::size_t a = 0; a < d; ++a) total *= p;
  std::vector<double> q(L.first_order ? 0 : L.n * chunk), v(L.n * chunk), weight(chunk), f, jq, jv;
  std::vector<std::size_t> index(d, 0);
  Eigen::VectorXd xi(static_cast<Eigen::Index>(d));
  for (std::size_t first = 0; first < total; first += chunk) {
    const std::size_t count = std::min(chunk, total - first);
    for (std::size_t k = 0; k < count; ++k) {
      std::size_t code = first + k;
      double w = 1.0;
      for (std::size_t a = 0; a < d; ++a, code /= p) {
        index[a] = code % p;
        xi(static_cast<Eigen::Index>(a)) = rule.nodes[index[a]];
        w *= rule.weights[index[a]];
      }
      weight[k] = w;
      const Eigen::VectorXd offset = root * xi;
      for (std::size_t i = 0; i < L.size; ++i) {
        double z = mean(static_cast<Eigen::Index>(i));
        const auto at = std::find(dims.begin(), dims.end(), i);
        if (at != dims.end()) z += offset(at - dims.begin());
        (i < L.speed_offset ? q[i * count + k] : v[(i - L.speed_offset) * count + k]) = z;
      }
    }
    DRILLSIM_TRY(evaluate(s, L, time, count, L.first_order ? nullptr : q.data(), v.data(), f, jq, jv));
    for (std::size_t i = 0; i < L.n; ++i)
      for (std::size_t k = 0; k < count; ++k) {
        E.force(static_cast<Eigen::Index>(i)) += weight[k] * f[i * count + k];
        for (std::size_t j = 0; j < L.n; ++j) {
          E.dv(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) += weight[k] * jv[(i * L.n + j) * count + k];
          if (!L.first_order)
            E.dq(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) +=
                weight[k] * jq[(i * L.n + j) * count + k];
        }
      }
  }
  return Status::ok();
}

/// A contact's E[h] and E[dh/du] = E[(u - m) h] / s^2 (Stein's identity: values only, the jump's delta included)
/// for u ~ N(m, s^2), h = F_N r mu(|u|) sgn(u), by Gauss-Legendre on each side of u = 0 over m +- 10 s.
Status contact_expectations(const ModelSystem& s, const ContactPoint& c, const quadrature::GaussLegendreRule& rule,
                            double m, double sd, double& mean_force, double& slope) {
  if (!(sd > 0.0))
    return Status::invalid("[model] the contact DOF " + std::to_string(c.dof) +
                           " has no random speed (its variance is 0): the closure's slope of a jump is undefined");
  constexpr double reach = 10.0;  // the Gaussian beyond 10 sd is below 1e-22
  const double low = m - reach * sd, high = m + reach * sd;
  std::vector<std::pair<double, double>> pieces;
  if (low < 0.0 && high > 0.0)
    pieces = {{low, 0.0}, {0.0, high}};
  else
    pieces = {{low, high}};
  mean_force = 0.0, slope = 0.0;
  const double scale = c.normal_force * c.lever_arm;
  std::vector<double> u(rule.nodes.size()), speed(rule.nodes.size()), mu(rule.nodes.size());
  for (const auto& [a, b] : pieces) {
    const double half = 0.5 * (b - a), centre = 0.5 * (a + b);
    for (std::size_t k = 0; k < u.size(); ++k) {
      u[k] = centre + half * rule.nodes[k];
      speed[k] = std::abs(u[k]);
    }
    FrictionRequest request;
    request.count = u.size();
    request.sliding_speed = speed.data();
    request.coefficient = mu.data();
    s.friction->kinetic(request);
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double t = (u[k] - m) / sd;
      const double w = half * rule.weights[k] * std::exp(-0.5 * t * t) / (sd * std::sqrt(2.0 * pi));
      const double h = scale * mu[k] * (u[k] > 0.0 ? 1.0 : (u[k] < 0.0 ? -1.0 : 0.0));
      mean_force += w * h;
      slope += w * (u[k] - m) * h / (sd * sd);
    }
  }
  return Status::ok();
}

/// A contact's E[h] and E[dh/du] for either closure. The transient one may start the speed without spread: with
/// variance 0, the law's own value and slope at u = m (at m = 0 see below). With variance > 0,
/// contact_expectations. A contact without force (F_N r = 0) adds nothing.
Status contact_moments(const ModelSystem& s, const ContactPoint& c, const quadrature::GaussLegendreRule& rule, double m,
                       double variance, double& mean_force, double& slope) {
  mean_force = 0.0, slope = 0.0;
  const double scale = c.normal_force * c.lever_arm;
  if (scale == 0.0) return Status::ok();
  if (variance > 0.0) return contact_expectations(s, c, rule, m, std::sqrt(variance), mean_force, slope);
  // At the ground speed with no spread (a bit starting at rest): the force is sgn(0) mu(0) = 0, the Monte Carlo's
  // convention (model_system.hpp), and the slope, a delta there, multiplies the speed's covariance column, which is
  // zero with its variance (Cauchy-Schwarz): only the product enters P', so the slope is left 0.
  if (m == 0.0) return Status::ok();
  double speed = std::abs(m), mu = 0.0, derivative = 0.0;
  FrictionRequest request;
  request.count = 1;
  request.sliding_speed = &speed;
  request.coefficient = &mu;
  request.derivative = &derivative;
  s.friction->kinetic(request);
  mean_force = scale * mu * (m > 0.0 ? 1.0 : -1.0);
  slope = scale * derivative;  // d/du [mu(|u|) sgn u] = mu'(|u|)
  return Status::ok();
}

/// E[f + h], E[d(f + h)/dq], E[d(f + h)/dq'] under N(mean, P): the model's force by Gauss-Hermite over `dims`,
/// each contact by contact_moments.
Status expectations(const ModelSystem& s, const Layout& L, double time, const std::vector<std::size_t>& dims,
                    const quadrature::GaussHermiteRule& hermite, const quadrature::GaussLegendreRule& legendre,
                    const Eigen::VectorXd& mean, const Eigen::MatrixXd& P, Expectations& E) {
  const auto n = static_cast<Eigen::Index>(L.n);
  E.force = Eigen::VectorXd::Zero(n);
  E.dq = Eigen::MatrixXd::Zero(n, n);
  E.dv = Eigen::MatrixXd::Zero(n, n);
  DRILLSIM_TRY(force_expectations(s, L, time, dims, hermite, mean, P, E));
  for (const ContactPoint& c : s.contacts) {
    const auto i = static_cast<Eigen::Index>(L.speed_offset + c.dof), d = static_cast<Eigen::Index>(c.dof);
    double force = 0.0, slope = 0.0;
    DRILLSIM_TRY(contact_moments(s, c, legendre, mean(i) - c.ground_speed, P(i, i), force, slope));
    E.force(d) += force;
    E.dv(d, d) += slope;
  }
  return Status::ok();
}

bool stable(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(A, false);
  if (eigen.info() != Eigen::Success) return false;
  return (eigen.eigenvalues().real().array() < 0.0).all();
}

}  // namespace

Status gaussian_closure(const ModelSystem& s, double S0, double noise_mean, const ClosureOptions& options,
                        ClosureResult& out) {
  try {
    out = ClosureResult{};
    if (!(S0 > 0.0)) return Status::invalid("the excitation is not white noise of positive density S0");
    const Layout L = layout_of(s);
    const FreePart F = free_part(s, L);
    const auto n = static_cast<Eigen::Index>(L.n), e = static_cast<Eigen::Index>(s.excitation_dof);
    Eigen::VectorXd load = s.load;
    load(e) += noise_mean;
    const Eigen::MatrixXd Q = noise_matrix(s, F, S0);
    // A prescribed speed: the closure runs in coordinates relative to the rigid drift, q = t w + y (drift_rates);
    // the mean state is taken at t = 0, so the mean angles are y's and the mean rates w's.
    Eigen::VectorXd drift;
    DRILLSIM_TRY(drift_rates(s, F, drift));
    out.drift_rate = drift;

    // Start: the linear part alone, which must be stable (it anchors the first expectations).
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(L.size));
    if (!s.first_order) mean.tail(n) = drift;
    const Eigen::MatrixXd A0 = free_state_matrix(s, F, s.stiffness, s.damping);
    if (!stable(A0))
      return Status::invalid(
          "[model] its linear part (M, C, K) is not asymptotically stable (e.g. no damping, or no spring on a "
          "second-order DOF): the closure needs a stable start");
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(L.size), static_cast<Eigen::Index>(L.size));
    P(F.state, F.state) = linear::stationary_covariance(A0, Q);
    DRILLSIM_TRY(require_drift_invariant(s, L, drift, mean, P));

    std::vector<std::size_t> dims;
    if (s.nonlinear) DRILLSIM_TRY(force_dimensions(s, L, mean, P, dims));
    out.force_dimensions = dims.size();
    std::size_t order = 0;
    DRILLSIM_TRY(hermite_order_for(dims, options, order));
    out.hermite_order = dims.empty() ? 0 : order;
    const auto hermite = quadrature::gauss_hermite(std::max<std::size_t>(order, 1));
    const auto legendre = quadrature::gauss_legendre(options.legendre_order);

    Eigen::MatrixXd Keq = Eigen::MatrixXd::Zero(n, n), Ceq = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t it = 1; it <= options.max_iterations; ++it) {
      Expectations E;
      DRILLSIM_TRY(expectations(s, L, 0.0, dims, hermite, legendre, mean, P, E));
      Keq = E.dq;
      Ceq = E.dv;
      // Newton step on the free rows' mean equations (d E[g] / d mean = E[dg/dz] for a Gaussian); a driven
      // model's drive load -C w (the rigid drift's damping force) is constant in these coordinates.
      Eigen::VectorXd step;
      double mean_scale = 0.0;
      if (s.first_order) {
        const Eigen::VectorXd residual = load - s.damping * mean - E.force;
        step = (s.damping + Ceq).fullPivLu().solve(residual);
        mean += step;
        mean_scale = mean.cwiseAbs().maxCoeff();
      } else {
        const Eigen::VectorXd residual = load - s.stiffness * mean.head(n) - s.damping * drift - E.force;
        step = Eigen::MatrixXd((s.stiffness + Keq)(F.dofs, F.dofs)).fullPivLu().solve(residual(F.dofs));
        mean(F.dofs) += step;
        mean_scale = mean.head(n).cwiseAbs().maxCoeff();
      }
      const Eigen::MatrixXd A = free_state_matrix(s, F, s.stiffness + Keq, s.damping + Ceq);
      if (!stable(A) || !step.allFinite())
        return Status::error(StatusCode::diverged,
                             "the equivalent linear system is unstable at iteration " + std::to_string(it) +
                                 " (K + K_eq or C + C_eq not positive): the Gaussian closure has no stationary "
                                 "solution here (a softening spring, or negative damping stronger than c)");
      Eigen::MatrixXd next = Eigen::MatrixXd::Zero(P.rows(), P.cols());
      next(F.state, F.state) = linear::stationary_covariance(A, Q);
      const double spread = std::sqrt(next.diagonal().maxCoeff());
      const double change = std::max(step.cwiseAbs().maxCoeff() / (mean_scale + spread),
                                     (next - P).cwiseAbs().maxCoeff() / next.cwiseAbs().maxCoeff());
      P = next;
      out.iterations = it;
      out.change = change;
      if (change <= options.tolerance) {
        out.converged = true;
        break;
      }
    }
    out.mean = mean;
    out.covariance = P;
    out.equivalent_stiffness = Keq;
    out.equivalent_damping = Ceq;

    // Where the closure is known to be poor (Roberts & Spanos 1990, ch. 5; docs/benchmarks.md measures it).
    if (!s.contacts.empty())
      out.warnings.push_back(
          "a friction contact's speed has a kinked, skewed stationary density (velocity weakening): the Gaussian "
          "closure's moments can be off by ten percent and more (friction equation benchmark: E[w^2] 12 % low, "
          "docs/benchmarks.md)");
    for (const Eigen::Index i : F.dofs) {
      const double k = s.stiffness(i, i), c = s.damping(i, i);
      if (!s.first_order && Keq(i, i) < 0.0)
        out.warnings.push_back("DOF " + std::to_string(i) +
                               ": the nonlinear force softens the spring (E[df/dq] = " + std::to_string(Keq(i, i)) +
                               " < 0): if its potential has a barrier (a negative cubic), the closure ignores the "
                               "escape over it and may not exist");
      else if (!s.first_order && k > 0.0 && Keq(i, i) > 0.5 * k)
        out.warnings.push_back("DOF " + std::to_string(i) +
                               ": strongly nonlinear (K_eq / K = " + std::to_string(Keq(i, i) / k) +
                               " > 0.5): the closure's error grows with it (Duffing benchmark: -5.3 % in E[x^2] at "
                               "K_eq / K = 0.83)");
      if (!dims.empty() && Ceq(i, i) < 0.0 && s.contacts.empty())
        out.warnings.push_back("DOF " + std::to_string(i) + ": negative equivalent damping (C_eq / C = " +
                               std::to_string(c > 0.0 ? Ceq(i, i) / c : -std::numeric_limits<double>::infinity()) +
                               "; a Van der Pol term): a self-excited response is far from Gaussian");
    }
    if (!out.converged)
      return Status::error(StatusCode::diverged,
                           "the closure did not converge in " + std::to_string(options.max_iterations) +
                               " iterations (last relative change " + std::to_string(out.change) + ")");
    return Status::ok();
  } catch (const std::exception& error) {
    return Status::failure(std::string("gaussian closure: ") + error.what());
  }
}

Status gaussian_closure_transient(const ModelSystem& s, double S0, double noise_mean, const ClosureOptions& options,
                                  const TransientPlan& plan, std::vector<TransientMoments>& out) {
  try {
    out.clear();
    if (!(S0 >= 0.0)) return Status::invalid("the excitation is not white noise of density S0 >= 0");
    if (!(plan.step > 0.0)) return Status::invalid("the transient step is not positive");
    const Layout L = layout_of(s);
    const FreePart F = free_part(s, L);
    const auto n = static_cast<Eigen::Index>(L.n), size = static_cast<Eigen::Index>(L.size);
    const auto e = static_cast<Eigen::Index>(s.excitation_dof);
    if (plan.start_mean.size() != size || plan.start_covariance.rows() != size || plan.start_covariance.cols() != size)
      return Status::invalid("the transient start state has the wrong size (" + std::to_string(L.size) + " expected)");
    // A driven DOF starts at its prescribed speed with no spread (its angle is then q_D(0) + Omega t exactly).
    for (std::size_t k = 0; k < s.driven_dofs.size(); ++k) {
      const auto d = static_cast<Eigen::Index>(s.driven_dofs[k]);
      if (plan.start_mean(n + d) != s.driven_speed[k])
        return Status::invalid("the transient start gives driven DOF " + std::to_string(d) + " the rate " +
                               std::to_string(plan.start_mean(n + d)) + " instead of its prescribed speed " +
                               std::to_string(s.driven_speed[k]));
      if (plan.start_covariance.row(d).cwiseAbs().maxCoeff() != 0.0 ||
          plan.start_covariance.row(n + d).cwiseAbs().maxCoeff() != 0.0)
        return Status::invalid("the transient start gives driven DOF " + std::to_string(d) +
                               " a spread: its angle and speed are prescribed");
    }
    Eigen::VectorXd load = s.load;
    load(e) += noise_mean;
    const Eigen::MatrixXd Q = noise_matrix(s, F, S0);
    std::vector<std::size_t> dims;
    if (s.nonlinear) DRILLSIM_TRY(force_dimensions(s, L, plan.start_mean, plan.start_covariance, dims));
    std::size_t order = 0;
    DRILLSIM_TRY(hermite_order_for(dims, options, order));
    const auto hermite = quadrature::gauss_hermite(std::max<std::size_t>(order, 1));
    const auto legendre = quadrature::gauss_legendre(options.legendre_order);

    // The moment equations of the closure, the continuous-time form of the seed's mean and covariance recursions
    // (eqs 5.44 and 5.42 with the mean's outer product removed) with the equivalent matrices of eqs 5.15-5.21
    // re-evaluated at every stage (Roberts & Spanos 1990, ch. 5), over the free state (FreePart):
    //   mean_F' = E[F(z)]_F,   P_FF' = A_eq P_FF + P_FF A_eq^T + Q,   A_eq = E[dF/dz]_FF under N(mean, P),
    // F the drift, M_FF^-1 (b + mean_xi - C q' - K q - f - h)_F for the free speeds, with the driven angles and
    // speeds at their known values inside C q', K q, f; the driven components march as q_D' = Omega, q_D'' = 0.
    auto rates = [&](double time, const Eigen::VectorXd& mean, const Eigen::MatrixXd& P, Eigen::VectorXd& dmean,
                     Eigen::MatrixXd& dP) -> Status {
      Expectations E;
      DRILLSIM_TRY(expectations(s, L, time, dims, hermite, legendre, mean, P, E));
      dP = Eigen::MatrixXd::Zero(size, size);
      Eigen::MatrixXd A;
      if (s.first_order) {
        dmean = s.free_mass_inverse * (load - s.damping * mean - E.force);
      } else {
        const Eigen::VectorXd rhs = load - s.damping * mean.tail(n) - s.stiffness * mean.head(n) - E.force;
        dmean = Eigen::VectorXd::Zero(size);
        dmean.head(n) = mean.tail(n);
        dmean.tail(n)(F.dofs) = s.free_mass_inverse * rhs(F.dofs);
      }
      A = free_state_matrix(s, F, s.stiffness + E.dq, s.damping + E.dv);
      const Eigen::MatrixXd PF = P(F.state, F.state);
      dP(F.state, F.state) = A * PF + PF * A.transpose() + Q;
      return Status::ok();
    };

    Eigen::VectorXd mean = plan.start_mean;
    Eigen::MatrixXd P = plan.start_covariance;
    const double h = plan.step;
    std::uint64_t done = 0;
    for (const std::uint64_t target : plan.record_steps) {
      if (target < done) return Status::invalid("the transient output instants are not ascending");
      for (; done < target; ++done) {
        // Classical RK4 on (mean, P); P is symmetrised after each step against round-off drift.
        Eigen::VectorXd k1m, k2m, k3m, k4m;
        Eigen::MatrixXd k1p, k2p, k3p, k4p;
        const double t = static_cast<double>(done) * h;
        DRILLSIM_TRY(rates(t, mean, P, k1m, k1p));
        DRILLSIM_TRY(rates(t + 0.5 * h, mean + 0.5 * h * k1m, P + 0.5 * h * k1p, k2m, k2p));
        DRILLSIM_TRY(rates(t + 0.5 * h, mean + 0.5 * h * k2m, P + 0.5 * h * k2p, k3m, k3p));
        DRILLSIM_TRY(rates(t + h, mean + h * k3m, P + h * k3p, k4m, k4p));
        mean += h / 6.0 * (k1m + 2.0 * k2m + 2.0 * k3m + k4m);
        P += h / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
        P = 0.5 * (P + P.transpose()).eval();
        if (!mean.allFinite() || !P.allFinite())
          return Status::error(StatusCode::diverged, "the transient closure diverged at t = " +
                                                         std::to_string(static_cast<double>(done + 1) * h) +
                                                         " s (a non-finite moment): reduce the step");
      }
      TransientMoments m;
      m.time = static_cast<double>(done) * h;
      m.mean = mean;
      m.covariance = P;
      out.push_back(std::move(m));
    }
    return Status::ok();
  } catch (const std::exception& error) {
    return Status::failure(std::string("transient gaussian closure: ") + error.what());
  }
}

bool frictionless(const ModelSystem& s) {
  for (const ContactPoint& c : s.contacts) {
    if (c.normal_force * c.lever_arm == 0.0) continue;
    std::vector<double> speed{0.0, 1e-6, 1e-3, 0.1, 1.0, 10.0, 1e3}, mu(speed.size(), 1.0);
    FrictionRequest request;
    request.count = speed.size();
    request.sliding_speed = speed.data();
    request.coefficient = mu.data();
    s.friction->kinetic(request);
    if (s.friction->static_coefficient() != 0.0) return false;
    for (const double value : mu)
      if (value != 0.0) return false;
  }
  return true;
}

Status linear_transient_exact(const ModelSystem& s, double S0, double noise_mean, const TransientPlan& plan,
                              const std::vector<double>& times, std::vector<TransientMoments>& out) {
  try {
    out.clear();
    if (s.nonlinear || !frictionless(s))
      return Status::invalid(
          "the exact transient is for a linear model only (this one has a nonlinear force or a "
          "friction contact)");
    const Layout L = layout_of(s);
    const FreePart F = free_part(s, L);
    const auto e = static_cast<Eigen::Index>(s.excitation_dof);
    Eigen::VectorXd load = s.load;
    load(e) += noise_mean;
    const Eigen::MatrixXd A = free_state_matrix(s, F, s.stiffness, s.damping), Q = noise_matrix(s, F, S0);
    const auto m = static_cast<Eigen::Index>(F.state.size());
    // z_F' = A z_F + g0 + g1 t: the free rows' load with the drive's -C_FD Omega (constant) and -K_FD (q_D0 +
    // Omega t) (the ramp).
    Eigen::VectorXd g0 = Eigen::VectorXd::Zero(m), g1 = Eigen::VectorXd::Zero(m);
    if (s.first_order) {
      g0 = s.free_mass_inverse * load;
    } else {
      const auto nf = static_cast<Eigen::Index>(F.dofs.size());
      Eigen::VectorXd constant = load(F.dofs), ramp = Eigen::VectorXd::Zero(nf);
      if (!F.driven.empty()) {
        const Eigen::VectorXd start_angle = plan.start_mean(F.driven);
        constant -= s.stiffness(F.dofs, F.driven) * start_angle + s.damping(F.dofs, F.driven) * F.driven_speed;
        ramp = -s.stiffness(F.dofs, F.driven) * F.driven_speed;
      }
      g0.tail(nf) = s.free_mass_inverse * constant;
      g1.tail(nf) = s.free_mass_inverse * ramp;
    }
    // Particular solution p(t) = alpha + beta t: A beta = -g1, A alpha = beta - g0.
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    if (!lu.isInvertible()) return Status::invalid("the linear part's state matrix is singular (no stationary mean)");
    const Eigen::VectorXd beta = -lu.solve(g1), alpha = lu.solve(beta - g0);
    const Eigen::VectorXd z0 = plan.start_mean(F.state);
    const Eigen::MatrixXd P0 = plan.start_covariance(F.state, F.state);
    for (const double t : times) {
      // Van Loan 1978: Phi = e^{A t}, Qd = int_0^t e^{A s} Q e^{A^T s} ds.
      const linear::DiscreteMap map = linear::discrete_covariance_map(A, Q, t);
      TransientMoments exact;
      exact.time = t;
      exact.mean = plan.start_mean;
      exact.mean(F.state) = map.transition * (z0 - alpha) + alpha + beta * t;
      if (!s.first_order)
        for (std::size_t k = 0; k < F.driven.size(); ++k)
          exact.mean(F.driven[k]) = plan.start_mean(F.driven[k]) + F.driven_speed(static_cast<Eigen::Index>(k)) * t;
      exact.covariance = Eigen::MatrixXd::Zero(plan.start_covariance.rows(), plan.start_covariance.cols());
      exact.covariance(F.state, F.state) = map.transition * P0 * map.transition.transpose() + map.noise_covariance;
      out.push_back(std::move(exact));
    }
    return Status::ok();
  } catch (const std::exception& error) {
    return Status::failure(std::string("exact linear transient: ") + error.what());
  }
}

}  // namespace drillsim::model_mc
