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

/// Q = 2 pi S0 b b^T of white noise of density S0 at the excitation DOF, b its column of the state equations.
Eigen::MatrixXd noise_matrix(const ModelSystem& s, double S0) {
  const auto e = static_cast<Eigen::Index>(s.excitation_dof);
  if (!s.first_order) return linear::force_noise_intensity(s.mass, e, S0);
  const Eigen::VectorXd b = s.free_mass_inverse.col(e);
  return 2.0 * pi * S0 * b * b.transpose();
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
Status evaluate(const ModelSystem& s, const Layout& L, std::size_t count, const double* q, const double* v,
                std::vector<double>& f, std::vector<double>& jq, std::vector<double>& jv) {
  f.assign(L.n * count, 0.0);
  jv.assign(L.n * L.n * count, std::numeric_limits<double>::quiet_NaN());
  jq.assign(L.first_order ? 0 : L.n * L.n * count, std::numeric_limits<double>::quiet_NaN());
  ForceBlock block;
  block.samples = count;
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
  DRILLSIM_TRY(evaluate(s, L, probes, L.first_order ? nullptr : q.data(), v.data(), f, jq, jv));
  dims.clear();
  for (std::size_t j = 0; j < L.size; ++j) {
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
Status force_expectations(const ModelSystem& s, const Layout& L, const std::vector<std::size_t>& dims,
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
    DRILLSIM_TRY(evaluate(s, L, count, L.first_order ? nullptr : q.data(), v.data(), f, jq, jv));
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
/// variance 0, the law's own value and slope at u = m (for m != 0; at m = 0 the jump's slope is a delta, so it is
/// refused). With variance > 0, contact_expectations. A contact without force (F_N r = 0) adds nothing.
Status contact_moments(const ModelSystem& s, const ContactPoint& c, const quadrature::GaussLegendreRule& rule, double m,
                       double variance, double& mean_force, double& slope) {
  mean_force = 0.0, slope = 0.0;
  const double scale = c.normal_force * c.lever_arm;
  if (scale == 0.0) return Status::ok();
  if (variance > 0.0) return contact_expectations(s, c, rule, m, std::sqrt(variance), mean_force, slope);
  if (m == 0.0)
    return Status::invalid("[model] the contact DOF " + std::to_string(c.dof) +
                           " starts at its ground speed without spread: the closure's slope of the law's jump there "
                           "is a delta (give the initial rate a value off the ground speed)");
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
Status expectations(const ModelSystem& s, const Layout& L, const std::vector<std::size_t>& dims,
                    const quadrature::GaussHermiteRule& hermite, const quadrature::GaussLegendreRule& legendre,
                    const Eigen::VectorXd& mean, const Eigen::MatrixXd& P, Expectations& E) {
  const auto n = static_cast<Eigen::Index>(L.n);
  E.force = Eigen::VectorXd::Zero(n);
  E.dq = Eigen::MatrixXd::Zero(n, n);
  E.dv = Eigen::MatrixXd::Zero(n, n);
  DRILLSIM_TRY(force_expectations(s, L, dims, hermite, mean, P, E));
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
    if (!s.driven_dofs.empty())
      return Status::invalid(
          "[model] drives a DOF at a prescribed speed: its angle grows as Omega t, so there is no stationary "
          "state in the model's coordinates for the stationary closure");
    if (!(S0 > 0.0)) return Status::invalid("the excitation is not white noise of positive density S0");
    const Layout L = layout_of(s);
    const auto n = static_cast<Eigen::Index>(L.n), e = static_cast<Eigen::Index>(s.excitation_dof);
    Eigen::VectorXd load = s.load;
    load(e) += noise_mean;
    const Eigen::MatrixXd Q = noise_matrix(s, S0);
    auto state_matrix = [&](const Eigen::MatrixXd& K, const Eigen::MatrixXd& C) -> Eigen::MatrixXd {
      return s.first_order ? Eigen::MatrixXd(-s.free_mass_inverse * C) : linear::state_matrix(s.mass, C, K);
    };

    // Start: the linear part alone, which must be stable (it anchors the first expectations).
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(L.size));
    const Eigen::MatrixXd A0 = state_matrix(s.stiffness, s.damping);
    if (!stable(A0))
      return Status::invalid(
          "[model] its linear part (M, C, K) is not asymptotically stable (e.g. no damping, or no spring on a "
          "second-order DOF): the closure needs a stable start");
    Eigen::MatrixXd P = linear::stationary_covariance(A0, Q);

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
      DRILLSIM_TRY(expectations(s, L, dims, hermite, legendre, mean, P, E));
      Keq = E.dq;
      Ceq = E.dv;
      // Newton step on the mean equations (d E[g] / d mean = E[dg/dz] for a Gaussian).
      Eigen::VectorXd step;
      if (s.first_order) {
        const Eigen::VectorXd residual = load - s.damping * mean - E.force;
        step = (s.damping + Ceq).fullPivLu().solve(residual);
        mean += step;
      } else {
        const Eigen::VectorXd residual = load - s.stiffness * mean.head(n) - E.force;
        step = (s.stiffness + Keq).fullPivLu().solve(residual);
        mean.head(n) += step;
      }
      const Eigen::MatrixXd A = state_matrix(s.stiffness + Keq, s.damping + Ceq);
      if (!stable(A) || !step.allFinite())
        return Status::error(StatusCode::diverged,
                             "the equivalent linear system is unstable at iteration " + std::to_string(it) +
                                 " (K + K_eq or C + C_eq not positive): the Gaussian closure has no stationary "
                                 "solution here (a softening spring, or negative damping stronger than c)");
      const Eigen::MatrixXd next = linear::stationary_covariance(A, Q);
      const double spread = std::sqrt(next.diagonal().maxCoeff());
      const double change = std::max(step.cwiseAbs().maxCoeff() / (mean.cwiseAbs().maxCoeff() + spread),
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
    for (Eigen::Index i = 0; i < n; ++i) {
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
    if (!s.driven_dofs.empty())
      return Status::invalid(
          "[model] drives a DOF at a prescribed speed: the transient closure marches the free model only");
    if (!(S0 >= 0.0)) return Status::invalid("the excitation is not white noise of density S0 >= 0");
    if (!(plan.step > 0.0)) return Status::invalid("the transient step is not positive");
    const Layout L = layout_of(s);
    const auto n = static_cast<Eigen::Index>(L.n), size = static_cast<Eigen::Index>(L.size);
    const auto e = static_cast<Eigen::Index>(s.excitation_dof);
    if (plan.start_mean.size() != size || plan.start_covariance.rows() != size || plan.start_covariance.cols() != size)
      return Status::invalid("the transient start state has the wrong size (" + std::to_string(L.size) + " expected)");
    Eigen::VectorXd load = s.load;
    load(e) += noise_mean;
    const Eigen::MatrixXd& mass_inverse = s.free_mass_inverse;  // every DOF is free (no prescribed speed)
    const Eigen::MatrixXd Q = noise_matrix(s, S0);
    std::vector<std::size_t> dims;
    if (s.nonlinear) DRILLSIM_TRY(force_dimensions(s, L, plan.start_mean, plan.start_covariance, dims));
    std::size_t order = 0;
    DRILLSIM_TRY(hermite_order_for(dims, options, order));
    const auto hermite = quadrature::gauss_hermite(std::max<std::size_t>(order, 1));
    const auto legendre = quadrature::gauss_legendre(options.legendre_order);

    // The moment equations of the closure (Roberts & Spanos 1990, ch. 5; seed eqs 5.19-5.21 in time):
    //   mean' = E[F(z)],   P' = A_eq P + P A_eq^T + Q,   A_eq = E[dF/dz] under N(mean, P).
    auto rates = [&](const Eigen::VectorXd& mean, const Eigen::MatrixXd& P, Eigen::VectorXd& dmean,
                     Eigen::MatrixXd& dP) -> Status {
      Expectations E;
      DRILLSIM_TRY(expectations(s, L, dims, hermite, legendre, mean, P, E));
      Eigen::MatrixXd A;
      if (s.first_order) {
        dmean = mass_inverse * (load - s.damping * mean - E.force);
        A = -mass_inverse * (s.damping + E.dv);
      } else {
        dmean.resize(size);
        dmean.head(n) = mean.tail(n);
        dmean.tail(n) = mass_inverse * (load - s.damping * mean.tail(n) - s.stiffness * mean.head(n) - E.force);
        A = linear::state_matrix(s.mass, s.damping + E.dv, s.stiffness + E.dq);
      }
      dP = A * P + P * A.transpose() + Q;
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
        DRILLSIM_TRY(rates(mean, P, k1m, k1p));
        DRILLSIM_TRY(rates(mean + 0.5 * h * k1m, P + 0.5 * h * k1p, k2m, k2p));
        DRILLSIM_TRY(rates(mean + 0.5 * h * k2m, P + 0.5 * h * k2p, k3m, k3p));
        DRILLSIM_TRY(rates(mean + h * k3m, P + h * k3p, k4m, k4p));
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

}  // namespace drillsim::model_mc
