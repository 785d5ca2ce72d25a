#include "path_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fast_exp.hpp"
#include "reflected_kernel.hpp"

namespace drillsim::path_integration {

ParallelFor serial_for() {
  return [](std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) {
    if (count > 0) body(0, count);
  };
}

namespace {

constexpr double inv_sqrt_2pi = 0.39894228040143267794;

/// Standard normal probability between a and b (a <= b), accurate in both tails.
double normal_between(double a, double b) {
  if (b <= a) return 0.0;
  if (a >= 0.0) return 0.5 * (std::erfc(a / std::sqrt(2.0)) - std::erfc(b / std::sqrt(2.0)));
  if (b <= 0.0) return 0.5 * (std::erfc(-b / std::sqrt(2.0)) - std::erfc(-a / std::sqrt(2.0)));
  return 1.0 - 0.5 * (std::erfc(-a / std::sqrt(2.0)) + std::erfc(b / std::sqrt(2.0)));
}

double normal_below(double a) { return 0.5 * std::erfc(-a / std::sqrt(2.0)); }

/// Largest gap between neighbouring nodes of an axis (the pattern repeats every cell).
double widest_spacing(const std::vector<double>& nodes, std::size_t order) {
  double widest = 0.0;
  for (std::size_t k = 0; k + 1 < std::min(nodes.size(), 2 * order + 1); ++k)
    widest = std::max(widest, nodes[k + 1] - nodes[k]);
  return widest > 0.0 ? widest : 1.0;
}

/// The truncated Gaussian kernel of one source, factored as q(x, v) = fx(x) g(v | x): the x marginal and the
/// conditional density of v given x (mean mu(x) = mean_v + beta (x - mean_x), std s).
struct KernelShape {
  double mean_x, mean_v, sx, beta, s, radius;
  double fx_norm, g_norm, inv_two_s2;
};

KernelShape shape_of(const Gaussian& given, double radius, double widen) {
  Gaussian g = given;
  g.var_x *= widen;
  g.cov_xv *= widen;
  g.var_v *= widen;
  if (!(g.var_x > 0.0) || !(g.var_v > 0.0) || !std::isfinite(g.var_x) || !std::isfinite(g.var_v)) {
    std::ostringstream message;
    message << "path integration: degenerate transition covariance (var_x = " << g.var_x << ", var_v = " << g.var_v
            << "); the step is too short or the noise intensity is zero";
    throw std::runtime_error(message.str());
  }
  KernelShape k;
  k.mean_x = g.mean_x;
  k.mean_v = g.mean_v;
  k.sx = std::sqrt(g.var_x);
  k.beta = g.cov_xv / g.var_x;
  // A short step makes x and v almost perfectly correlated; keep the conditional variance positive.
  const double conditional = std::max(g.var_v - g.cov_xv * k.beta, 1e-14 * g.var_v);
  k.s = std::sqrt(conditional);
  k.radius = radius;
  k.fx_norm = inv_sqrt_2pi / k.sx;
  k.g_norm = inv_sqrt_2pi / k.s;
  k.inv_two_s2 = 0.5 / conditional;
  return k;
}

/// What one x node column of a source's ellipse contributes, before normalisation.
struct Column {
  double z2;          // ((x_A - mean_x) / sx)^2
  double half_chord;  // sqrt(radius^2 - z2): the ellipse's half chord in units of s
  double mu, low, high;
  double fx;
};

bool column_of(const KernelShape& k, double x, Column& c) {
  const double z = (x - k.mean_x) / k.sx;
  const double r2 = k.radius * k.radius - z * z;
  if (r2 < 0.0) return false;
  c.z2 = z * z;
  c.half_chord = std::sqrt(r2);
  c.mu = k.mean_v + k.beta * (x - k.mean_x);
  c.low = c.mu - c.half_chord * k.s;
  c.high = c.mu + c.half_chord * k.s;
  c.fx = k.fx_norm * std::exp(-0.5 * c.z2);
  return true;
}

/// Probability of the column's chord above `top` and below `bottom` (in conditional-v units).
void column_tails(const KernelShape& k, const Column& c, double bottom, double top, double& above, double& below) {
  above = c.high > top ? normal_between(std::max((top - c.mu) / k.s, -c.half_chord), c.half_chord) : 0.0;
  below = c.low < bottom ? normal_between(-c.half_chord, std::min((bottom - c.mu) / k.s, c.half_chord)) : 0.0;
}

/// Mass of N(mean, sx) below x_min and above x_max: it leaves the grid sideways.
double outflow_below(const KernelShape& k, double x_min) { return normal_below((x_min - k.mean_x) / k.sx); }
double outflow_above(const KernelShape& k, double x_max) { return normal_below(-(x_max - k.mean_x) / k.sx); }

/// E[e^{-lambda D}; D > 0] for D ~ N(mu, s^2), lambda >= 0: e^{-lambda mu + lambda^2 s^2 / 2} Phi(mu / s - lambda s),
/// written with q = lambda s - mu / s as e^{-mu^2 / (2 s^2)} e^{q^2 / 2} Phi(-q) so that no factor overflows.
double truncated_laplace(double lambda, double mu, double s) {
  const double q = lambda * s - mu / s;
  if (q <= 0.0) return std::exp(lambda * (0.5 * lambda * s * s - mu)) * 0.5 * std::erfc(q / std::sqrt(2.0));
  return std::exp(-0.5 * (mu / s) * (mu / s)) * 0.5 * erfc_scaled(q / std::sqrt(2.0));
}

/// Probability that a path from distance d0 > 0 below the line to distance d1 > 0 touched it within a step of
/// diffusion `spread` = G tau, when the conditioned path's mean bulges `bulge` towards the line at mid-step
/// (Options::bridge_curvature). Two Brownian bridges of tau/2 joined at the midpoint distance D ~ N((d0 + d1) / 2
/// - bulge, G tau / 4) (exact for a piecewise-linear mean path; the reflection principle on each half):
///     P(no touch) = E[(1 - e^{-4 d0 D / (G tau)}) (1 - e^{-4 D d1 / (G tau)}); D > 0],
/// in closed form by truncated_laplace. With bulge = 0 it equals exp(-2 d0 d1 / (G tau)) (the bridge is Markov).
double curved_bridge_crossing(double d0, double d1, double spread, double bulge) {
  const double mu = 0.5 * (d0 + d1) - bulge, s = 0.5 * std::sqrt(spread);
  const double alpha = 4.0 * d0 / spread, beta = 4.0 * d1 / spread;
  const double p = normal_below(-mu / s) + truncated_laplace(alpha, mu, s) + truncated_laplace(beta, mu, s) -
                   truncated_laplace(alpha + beta, mu, s);
  return std::clamp(p, 0.0, 1.0);  // round-off only: each term is a probability-weighted mean in [0, 1]
}

/// Bridge crossing of the line v = top inside a step (Options::bridge_crossings): moves the share p_b of each
/// node value g[b] off the nodes and returns the moved column mass sum_b wv[b] g[b] p_b, with
/// p_b = exp(-2 d0 (top - v_b) / (G tau)) (bulge = 0) or curved_bridge_crossing (bulge != 0). `spread` = G tau;
/// nodes are ascending in v and below `top`, so p_b falls as b falls.
double bridge_column(double* g, const double* vn, const double* wv, std::size_t count, double top, double d0,
                     double spread, double bulge) {
  double moved = 0.0;
  const double inv_spread = 2.0 * d0 / spread;
  constexpr double negligible = 4.2e-18;  // e^-40: the nodes further from the line keep everything
  for (std::size_t b = count; b-- > 0;) {
    const double d1 = top - vn[b];
    const double p = bulge == 0.0 ? std::exp(-inv_spread * d1) : curved_bridge_crossing(d0, d1, spread, bulge);
    if (p < negligible) break;
    moved += wv[b] * g[b] * p;
    g[b] *= 1.0 - p;
  }
  return moved;
}

}  // namespace

struct PathIntegrator::Source {
  double x, v, mass, delay;
};

PathIntegrator::PathIntegrator(const System& system, const Grid& grid, std::optional<StickLine> stick, Options options,
                               ParallelFor parallel)
    : system_(&system), grid_(&grid), stick_(stick), options_(options), parallel_(std::move(parallel)) {
  const GridSpec& spec = grid.spec();
  if (stick_ && !(stick_->velocity > spec.v_min && stick_->velocity <= spec.v_max && stick_->entry() > spec.v_min &&
                  stick_->entry() <= stick_->velocity)) {
    std::ostringstream message;
    message << "path integration: the stick line v = " << stick_->velocity << " (entered at v = " << stick_->entry()
            << ") must lie in the grid's v range (" << spec.v_min << ", " << spec.v_max
            << "] with the entry velocity not above the line";
    throw std::invalid_argument(message.str());
  }
  if (!(system.noise_intensity() > 0.0) || !std::isfinite(system.noise_intensity())) {
    throw std::invalid_argument("path integration needs a positive noise intensity G = 2 pi S0, got " +
                                std::to_string(system.noise_intensity()));
  }
  if (!(options_.truncation >= 1.0 && options_.truncation <= 10.0))
    throw std::invalid_argument("path integration: truncation must be in [1, 10] sigma, got " +
                                std::to_string(options_.truncation));
  if (options_.work_units == 0) options_.work_units = 1;
  if (options_.rk4_substeps == 0) options_.rk4_substeps = 1;
  density_.assign(grid.node_count(), 0.0);
}

double PathIntegrator::v_top() const noexcept { return stick_ ? stick_->entry() : grid_->spec().v_max; }

// Points on the line sit exactly at its velocity (start_point, releases); a point in the band below it slips.
bool PathIntegrator::on_line(const PointSource& p) const noexcept { return stick_ && p.v >= stick_->velocity; }

double truncated_variance_factor(double radius) {
  const double tail = std::exp(-0.5 * radius * radius);
  return 1.0 - radius * radius * tail / (2.0 * (1.0 - tail));
}

void PathIntegrator::start_point(double x, double v, double t) {
  time_ = t;
  std::fill(density_.begin(), density_.end(), 0.0);
  stuck_.clear();
  outflow_ = 0.0;
  std::fill(std::begin(outflow_by_bound_), std::end(outflow_by_bound_), 0.0);
  unresolved_ = 0.0;
  if (stick_ && v >= stick_->entry()) v = stick_->velocity;
  points_.assign(1, PointSource{x, v, 1.0, 0.0});
}

void PathIntegrator::start_on_line(double mean_x, double std_x, double t) {
  if (!stick_) throw std::invalid_argument("path integration: a start on the stick line needs a stick line");
  if (!(std_x >= 0.0) || !std::isfinite(std_x))
    throw std::invalid_argument("path integration: the start's std must be >= 0, got " + std::to_string(std_x));
  if (std_x == 0.0) {
    start_point(mean_x, stick_->velocity, t);
    return;
  }
  const GridSpec& spec = grid_->spec();
  const double reach = options_.truncation * std_x;
  if (mean_x - reach < spec.x_min || mean_x + reach > spec.x_max) {
    std::ostringstream message;
    message << "path integration: the starting spread " << mean_x << " +- " << options_.truncation << " x " << std_x
            << " leaves the grid's x range [" << spec.x_min << ", " << spec.x_max << "]";
    throw std::invalid_argument(message.str());
  }
  const double spacing = grid_->dx() / static_cast<double>(grid_->order());
  if (std_x < spacing) {
    std::ostringstream message;
    message << "path integration: the starting spread std " << std_x << " is below the x node spacing " << spacing
            << "; refine the grid or start from a point (std = 0)";
    throw std::invalid_argument(message.str());
  }
  time_ = t;
  std::fill(density_.begin(), density_.end(), 0.0);
  stuck_.clear();
  outflow_ = 0.0;
  std::fill(std::begin(outflow_by_bound_), std::end(outflow_by_bound_), 0.0);
  unresolved_ = 0.0;
  points_.clear();
  double total = 0.0;
  for (std::size_t a = 0; a < grid_->x_nodes(); ++a) {
    const double z = (grid_->x()[a] - mean_x) / std_x;
    if (std::abs(z) > options_.truncation) continue;
    const double mass = grid_->wx()[a] * std::exp(-0.5 * z * z);
    points_.push_back(PointSource{grid_->x()[a], stick_->velocity, mass, 0.0});
    total += mass;
  }
  for (PointSource& p : points_) p.mass /= total;
}

void PathIntegrator::start_stuck(std::vector<StuckMass> stuck, double t) {
  if (!stick_) throw std::invalid_argument("path integration: a stuck start needs a stick line");
  double total = 0.0;
  for (const StuckMass& s : stuck) {
    if (!(s.mass >= 0.0) || !std::isfinite(s.x))
      throw std::invalid_argument("path integration: stuck masses must be >= 0 at finite positions");
    total += s.mass;
  }
  if (!(total > 0.0)) throw std::invalid_argument("path integration: the stuck start has no positive mass");
  for (StuckMass& s : stuck) s.mass /= total;
  time_ = t;
  std::fill(density_.begin(), density_.end(), 0.0);
  points_.clear();
  outflow_ = 0.0;
  std::fill(std::begin(outflow_by_bound_), std::end(outflow_by_bound_), 0.0);
  unresolved_ = 0.0;
  stuck_ = std::move(stuck);
}

void PathIntegrator::start_density(const std::vector<double>& nodes, double t) {
  if (nodes.size() != grid_->node_count())
    throw std::invalid_argument("path integration: start density has " + std::to_string(nodes.size()) +
                                " nodes, the grid has " + std::to_string(grid_->node_count()));
  density_ = nodes;
  const std::size_t nv = grid_->v_nodes();
  const std::size_t top = grid_->first_v_node_at_or_above(v_top());
  for (std::size_t a = 0; a < grid_->x_nodes(); ++a)
    for (std::size_t b = top; b < nv; ++b) density_[a * nv + b] = 0.0;
  const double total = grid_->integral(density_);
  if (!(total > 0.0) || !std::isfinite(total))
    throw std::invalid_argument("path integration: the start density must integrate to a positive finite value");
  for (double& p : density_) p /= total;
  time_ = t;
  points_.clear();
  stuck_.clear();
  outflow_ = 0.0;
  std::fill(std::begin(outflow_by_bound_), std::end(outflow_by_bound_), 0.0);
  unresolved_ = 0.0;
}

void PathIntegrator::start_points(std::vector<PointSource> points, std::vector<StuckMass> stuck, double t,
                                  double outflow) {
  for (const PointSource& p : points)
    if (!(p.mass >= 0.0) || !std::isfinite(p.x) || !std::isfinite(p.v))
      throw std::invalid_argument("path integration: point masses must be >= 0 at finite positions");
  for (const StuckMass& s : stuck)
    if (!(s.mass >= 0.0) || !std::isfinite(s.x))
      throw std::invalid_argument("path integration: stuck masses must be >= 0 at finite positions");
  time_ = t;
  std::fill(density_.begin(), density_.end(), 0.0);
  points_ = std::move(points);
  for (PointSource& p : points_) {
    p.delay = 0.0;
    if (stick_ && p.v >= stick_->velocity) p.v = stick_->velocity;  // on the line
  }
  stuck_ = std::move(stuck);
  outflow_ = outflow;
  std::fill(std::begin(outflow_by_bound_), std::end(outflow_by_bound_), 0.0);
  unresolved_ = 0.0;
}

std::vector<PointSource> PathIntegrator::state_as_points() const {
  std::vector<PointSource> out;
  const Grid& grid = *grid_;
  const std::size_t nx = grid.x_nodes(), nv = grid.v_nodes();
  for (std::size_t a = 0; a < nx; ++a)
    for (std::size_t b = 0; b < nv; ++b) {
      const double p = density_[a * nv + b];
      if (p != 0.0) out.push_back(PointSource{grid.x()[a], grid.v()[b], grid.wx()[a] * grid.wv()[b] * p, 0.0});
    }
  for (const PointSource& p : points_) out.push_back(PointSource{p.x, p.v, p.mass, 0.0});
  return out;
}

bool PathIntegrator::linear_now(double t, double tau) const {
  Linearity mode = options_.linearity != Linearity::unknown ? options_.linearity : system_->linearity();
  if (mode == Linearity::nonlinear) return false;
  const GridSpec& spec = grid_->spec();
  fit_ = detect_linearity(*system_, spec.x_min, spec.x_max, spec.v_min, v_top(), t, t + tau);
  if (mode == Linearity::linear && !fit_->linear) {
    std::ostringstream message;
    message << "path integration: the system was declared linear but its drift is not (relative deviation "
            << fit_->worst_mismatch << " over the slip region)";
    throw std::runtime_error(message.str());
  }
  return fit_->linear;
}

void PathIntegrator::transitions(const std::vector<Source>& sources, double tau, std::vector<Gaussian>& out) const {
  out.resize(sources.size());
  const bool linear = fit_ && fit_->linear;
  const std::size_t n = sources.size();
  if (linear && options_.kernel == Options::Kernel::windowed) {
    const AffineStep shared = linear_step(*system_, *fit_, time_, tau, options_.rk4_substeps);
    for (std::size_t j = 0; j < n; ++j) {
      const Source& s = sources[j];
      const AffineStep own = s.delay > 0.0
                                 ? linear_step(*system_, *fit_, time_ + s.delay, tau - s.delay, options_.rk4_substeps)
                                 : AffineStep{};
      const AffineStep& step = s.delay > 0.0 ? own : shared;
      Gaussian& g = out[j];
      g.mean_x = step.M(0, 0) * s.x + step.M(0, 1) * s.v + step.offset(0);
      g.mean_v = step.M(1, 0) * s.x + step.M(1, 1) * s.v + step.offset(1);
      g.var_x = step.covariance(0, 0);
      g.cov_xv = step.covariance(0, 1);
      g.var_v = step.covariance(1, 1);
    }
    return;
  }
  if (linear) {
    // Straightforward: the exact transition of every source on its own.
    for (std::size_t j = 0; j < n; ++j) {
      const Source& s = sources[j];
      const AffineStep step = linear_step(*system_, *fit_, time_ + s.delay, tau - s.delay, options_.rk4_substeps);
      Gaussian& g = out[j];
      g.mean_x = step.M(0, 0) * s.x + step.M(0, 1) * s.v + step.offset(0);
      g.mean_v = step.M(1, 0) * s.x + step.M(1, 1) * s.v + step.offset(1);
      g.var_x = step.covariance(0, 0);
      g.cov_xv = step.covariance(0, 1);
      g.var_v = step.covariance(1, 1);
    }
    return;
  }
  // Nonlinear: undelayed sources in blocks (one drift call per block and RK4 stage), delayed ones alone.
  std::vector<std::size_t> plain;
  for (std::size_t j = 0; j < n; ++j) {
    if (sources[j].delay > 0.0) {
      const Source& s = sources[j];
      linearised_step(*system_, 1, &s.x, &s.v, time_ + s.delay, tau - s.delay, options_.rk4_substeps, &out[j]);
    } else {
      plain.push_back(j);
    }
  }
  constexpr std::size_t block = 512;
  const std::size_t blocks = (plain.size() + block - 1) / block;
  parallel_(blocks, [&](std::size_t begin, std::size_t end) {
    std::vector<double> x, v;
    std::vector<Gaussian> g;
    for (std::size_t b = begin; b < end; ++b) {
      const std::size_t first = b * block, last = std::min(plain.size(), first + block);
      x.clear();
      v.clear();
      for (std::size_t k = first; k < last; ++k) {
        x.push_back(sources[plain[k]].x);
        v.push_back(sources[plain[k]].v);
      }
      g.resize(x.size());
      linearised_step(*system_, x.size(), x.data(), v.data(), time_, tau, options_.rk4_substeps, g.data());
      for (std::size_t k = first; k < last; ++k) out[plain[k]] = g[k - first];
    }
  });
}

void PathIntegrator::midpoint_speeds(const std::vector<Source>& sources, double tau, std::vector<double>& out) const {
  out.resize(sources.size());
  if (fit_ && fit_->linear) {
    const AffineStep shared = linear_step(*system_, *fit_, time_, 0.5 * tau, options_.rk4_substeps);
    for (std::size_t j = 0; j < sources.size(); ++j) {
      const Source& s = sources[j];
      const AffineStep own =
          s.delay > 0.0 ? linear_step(*system_, *fit_, time_ + s.delay, 0.5 * (tau - s.delay), options_.rk4_substeps)
                        : AffineStep{};
      const AffineStep& half = s.delay > 0.0 ? own : shared;
      out[j] = half.M(1, 0) * s.x + half.M(1, 1) * s.v + half.offset(1);
    }
    return;
  }
  std::vector<double> x, v;
  std::vector<std::size_t> plain;
  for (std::size_t j = 0; j < sources.size(); ++j) {
    double xj = sources[j].x, vj = sources[j].v;
    if (sources[j].delay > 0.0) {
      rk4_mean(*system_, 1, &xj, &vj, time_ + sources[j].delay, 0.5 * (tau - sources[j].delay), options_.rk4_substeps);
      out[j] = vj;
    } else {
      plain.push_back(j);
      x.push_back(xj);
      v.push_back(vj);
    }
  }
  rk4_mean(*system_, x.size(), x.data(), v.data(), time_, 0.5 * tau, options_.rk4_substeps);
  for (std::size_t k = 0; k < plain.size(); ++k) out[plain[k]] = v[k];
}

StepReport PathIntegrator::step(double tau) {
  if (!(tau > 0.0) || !std::isfinite(tau))
    throw std::invalid_argument("path integration: step must be > 0, got " + std::to_string(tau));
  const StepReport before = balance();
  const Grid& grid = *grid_;
  const GridSpec& spec = grid.spec();
  const std::size_t nx = grid.x_nodes(), nv = grid.v_nodes();
  const double top = v_top();
  const double dv = grid.dv();
  const std::size_t order = grid.order();
  const std::size_t b_top = grid.first_v_node_at_or_above(top);
  // Options::reflect_unheld: where the line cannot hold the bit (eq 4.21) the band [entry, line) is slip like any
  // other speed (the Monte Carlo solver's unarmed or unheld sample crosses it and reverses at u = 0, eq 4.8), so
  // those columns keep nodes up to the line itself and reflect about it.
  const double line_v = stick_ ? stick_->velocity : top;
  const std::size_t b_line = grid.first_v_node_at_or_above(line_v);
  const auto reflects = [&](double x) { return stick_ && options_.reflect_unheld && x >= stick_->release_position; };
  const bool linear = linear_now(time_, tau);
  // Options::reflection_pause: the share of each reflected column's mirror image that stays a mirror image,
  // (1 - kappa) / (1 + kappa); the rest goes onto the line. For the Brownian motion from s0 reflected with the push
  // L and the end s + L - kappa L (the pause L / b of the finite reversed friction, eqs 4.8, 4.21): the free end s
  // and the push l have the joint density 2 z phi(z) / sigma^2, z = s0 + s + 2 l, phi the N(0, sigma^2) density, so
  // the touched paths end at y = s + (1 - kappa) l > 0 with the density 2 phi(s0 + y) / (1 + kappa) (without the
  // pause 2 phi(s0 + y), the image), and 2 kappa / (1 + kappa) of the free kernel's part beyond the line ends below
  // y = 0, clipped onto the line (docs/path-integration.md 6.2).
  std::vector<double> mirror_kept(nx, 1.0), column_pause(nx, 0.0);
  if (stick_ && options_.reflect_unheld && options_.reflection_pause)
    for (std::size_t a = 0; a < nx; ++a) {
      if (!reflects(grid.x()[a])) continue;
      const double kappa = options_.reflection_pause(grid.x()[a], time_ + tau);
      if (std::isinf(kappa)) throw std::runtime_error("path integration: the reflection pause mu / b is infinite");
      // NaN: the reversed friction does not push back. kappa <= 0 (the forward drift points at the line) is left a
      // pure reflection: there the pause shortens the touched paths' ends only below y = -kappa l, which is not
      // an image (docs/path-integration.md 7).
      if (!(kappa > 0.0)) continue;
      mirror_kept[a] = (1.0 - kappa) / (1.0 + kappa);
      column_pause[a] = kappa;
    }

  // 1. Sources: the grid nodes carrying probability, then the point masses, then stuck mass released in
  //    this step (it slips from the release position for the rest of the step).
  std::vector<Source> sources;
  for (std::size_t a = 0; a < nx; ++a)
    for (std::size_t b = 0, b_end = reflects(grid.x()[a]) ? b_line : b_top; b < b_end; ++b) {
      const double p = density_[a * nv + b];
      if (p != 0.0) sources.push_back(Source{grid.x()[a], grid.v()[b], grid.wx()[a] * grid.wv()[b] * p, 0.0});
    }
  std::vector<PointSource> carried;  // released so late in the step that they have not moved
  for (const PointSource& p : points_) sources.push_back(Source{p.x, p.v, p.mass, p.delay});
  if (stick_) {
    std::vector<StuckMass> still;
    const double vs = stick_->velocity;
    for (const StuckMass& s : stuck_) {
      const double release = s.release == s.release ? s.release : stick_->release_position;
      const double moved = s.x + vs * tau;
      // A start placed exactly one step before its release must not miss it by a rounding error.
      const double slack = 1e-12 * std::max(1.0, std::abs(release));
      if (s.x >= release) {
        sources.push_back(Source{s.x, vs, s.mass, 0.0});
      } else if (moved >= release - slack) {
        const double delay = std::min(tau, (release - s.x) / vs);
        // A release within rounding of the step's end (a start one marked interval before its release, reached
        // after `substeps` additions of vs tau) is carried to the next step: a transition of 1e-13 tau would
        // be a kernel far narrower than any node spacing, its mass lost between the nodes.
        if (tau - delay > 1e-9 * tau)
          sources.push_back(Source{release, vs, s.mass, delay});
        else
          carried.push_back(PointSource{release, vs, s.mass, 0.0});
      } else {
        still.push_back(StuckMass{moved, s.mass, s.release});
      }
    }
    stuck_ = std::move(still);
  }

  // 2. Transition Gaussians.
  std::vector<Gaussian> gauss;
  transitions(sources, tau, gauss);
  std::vector<double> midpoint;  // mean speed at mid-step, for the curved bridge
  if (stick_ && options_.bridge_crossings && options_.bridge_curvature) midpoint_speeds(sources, tau, midpoint);

  // 3. Scatter each source's normalised kernel, in fixed work units.
  const std::size_t units = options_.kernel == Options::Kernel::windowed
                                ? std::min<std::size_t>(options_.work_units, std::max<std::size_t>(sources.size(), 1))
                                : 1;
  struct Unit {
    std::size_t a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    std::vector<double> density, line;
    double outflow = 0.0;
    double out[bound_count] = {};
    double unresolved = 0.0;
    std::size_t fallbacks = 0;
  };
  std::vector<Unit> parts(units);
  const double radius = options_.truncation;
  const double widen = options_.moment_matched ? 1.0 / truncated_variance_factor(radius) : 1.0;
  const double margin = 1e-9;
  auto unit_body = [&](std::size_t begin, std::size_t end) {
    std::vector<double> scratch;
    struct Col {
      std::size_t a, b0, b1;
      double fx, above, below, bridged;
    };
    std::vector<Col> cols;
    for (std::size_t u = begin; u < end; ++u) {
      Unit& unit = parts[u];
      const std::size_t first = sources.size() * u / units, last = sources.size() * (u + 1) / units;
      // Bounding box of the unit's ellipses (in node indices).
      std::size_t a0 = nx, a1 = 0, b0 = nv, b1 = 0;
      const bool all = options_.kernel == Options::Kernel::all_pairs;
      for (std::size_t j = first; j < last; ++j) {
        const KernelShape k = shape_of(gauss[j], radius, widen);
        const double hv = radius * std::sqrt(gauss[j].var_v * widen);
        const std::size_t lo = all ? 0 : grid.first_x_node_at_or_above(k.mean_x - radius * k.sx * (1.0 + margin));
        const std::size_t hi = all ? nx : grid.first_x_node_at_or_above(k.mean_x + radius * k.sx * (1.0 + margin));
        // With reflection a column may hold the mirror image of its part above the line, down to 2 top - high.
        const bool may_reflect = options_.reflect_unheld && stick_;
        const double reach_low = may_reflect ? std::min(k.mean_v, 2.0 * line_v - k.mean_v) : k.mean_v;
        const std::size_t b_reach = may_reflect ? b_line : b_top;
        const std::size_t blo = all ? 0 : grid.first_v_node_at_or_above(reach_low - hv * (1.0 + margin));
        const std::size_t bhi =
            all ? b_reach : std::min(b_reach, grid.first_v_node_at_or_above(k.mean_v + hv * (1.0 + margin)));
        if (lo < hi) {
          a0 = std::min(a0, lo);
          a1 = std::max(a1, hi);
        }
        if (blo < bhi) {
          b0 = std::min(b0, blo);
          b1 = std::max(b1, bhi);
        }
      }
      if (a0 >= a1) a0 = a1 = 0;
      if (b0 >= b1) b0 = b1 = 0;
      unit.a0 = a0;
      unit.a1 = a1;
      unit.b0 = b0;
      unit.b1 = b1;
      const std::size_t width = b1 - b0;
      unit.density.assign((a1 - a0) * width, 0.0);
      unit.line.assign(a1 - a0, 0.0);
      unit.outflow = 0.0;
      for (std::size_t j = first; j < last; ++j) {
        const Source& source = sources[j];
        const KernelShape k = shape_of(gauss[j], radius, widen);
        const double curvature = std::exp(-2.0 * dv * dv * k.inv_two_s2);
        const double out_low = outflow_below(k, spec.x_min), out_high = outflow_above(k, spec.x_max);
        const double out_x = out_low + out_high;
        // Bridge crossings: only a source below the line (an armed path, docs/path-integration.md 2.1).
        const double d0 = top - source.v;
        const bool bridged = stick_ && options_.bridge_crossings && d0 > 0.0;
        const double spread = system_->noise_intensity() * (tau - source.delay);
        // The mean path's bulge off its chord at mid-step (Options::bridge_curvature; 0 for a constant drift).
        const double bulge = bridged && !midpoint.empty() ? midpoint[j] - 0.5 * (source.v + gauss[j].mean_v) : 0.0;
        // Options::reflection_drift: the speed's marginal over the step, a Brownian motion from the source's
        // distance s0 to the line whose mean end the drift moves by m (from the system's torques, through the
        // transition's mean), reflected at the line with the pause (docs/path-integration.md 6.4). Each
        // reflected column's free kernel is multiplied by the marginal's 1 + D(y) (reflected_correction) in
        // place of its mirror image, so that the columns integrate over x to the marginal's exact reflected
        // transition; the reflected paths end at the free kernel's x given their end speed.
        const bool drift_aware = stick_ && options_.reflect_unheld && options_.reflection_drift;
        ReflectedStep marginal;
        double touch = 0.0;
        if (drift_aware) {
          marginal.start = line_v - source.v;
          marginal.drift = source.v - k.mean_v;
          marginal.sigma = std::sqrt(gauss[j].var_v * widen);
          if (reflected_step_valid(marginal)) touch = reflected_touch_probability(marginal);
        }
        // A path from near the line touches it even where the column's chord stays below it (a source on the
        // line: always); below the kernel's own truncation level the image is left out as the kernel's tails are.
        const bool touches = touch >= normal_below(-radius);
        // The column's reflected step (the marginal with the column's pause); false where the formula does not
        // hold: the mirror image about the line is used and counted.
        auto column_step = [&](std::size_t a, ReflectedStep& r) {
          r = marginal;
          r.pause = column_pause[a];
          if (reflected_step_valid(r)) return true;
          ++unit.fallbacks;
          return false;
        };
        // The marginal's clipped share over its free part beyond the line: each reflected column puts this share
        // of its own free part beyond the line onto the line (for m = 0, 2 kappa / (1 + kappa) as before).
        const double marginal_beyond = normal_below(-(marginal.start + marginal.drift) / marginal.sigma);
        // (max: the share is -(1 - kappa) B / c, of order e^{-(s0 + m)^2 / (2 sigma^2)}, where nothing reaches
        // the line, and may round below zero.)
        auto clipped_ratio = [&](const ReflectedStep& r) {
          return marginal_beyond > 0.0 ? std::max(0.0, reflected_clipped_share(r)) / marginal_beyond : 0.0;
        };
        const std::size_t lo = all ? 0 : grid.first_x_node_at_or_above(k.mean_x - radius * k.sx * (1.0 + margin));
        const std::size_t hi = all ? nx : grid.first_x_node_at_or_above(k.mean_x + radius * k.sx * (1.0 + margin));
        scratch.clear();
        cols.clear();
        double Z = 0.0;
        if (all) {
          // Straightforward: every node below the line against this source, the Mahalanobis distance
          // d^T S^-1 d of each pair and std::exp for the pairs inside the truncation ellipse. The values are
          // stored as the windowed kernel stores them (divided by the column's x marginal fx).
          const double var_x = k.sx * k.sx, cov = k.beta * var_x, var_v = k.s * k.s + cov * k.beta;
          const double det = var_x * var_v - cov * cov;
          const double pxx = var_v / det, pxv = -cov / det, pvv = var_x / det;
          const double norm = inv_sqrt_2pi * inv_sqrt_2pi / std::sqrt(det);
          for (std::size_t a = 0; a < nx; ++a) {
            const double ddx = grid.x()[a] - k.mean_x;
            const bool reflect = reflects(grid.x()[a]);
            const double col_top = reflect ? line_v : top;
            const std::size_t col_end = reflect ? b_line : b_top;
            Column c;
            if (!column_of(k, grid.x()[a], c)) continue;  // the column's chord (for the tails) is empty
            ReflectedStep step;
            const bool drifted = drift_aware && reflect && (c.high > col_top || touches) && column_step(a, step);
            const double clipped_per_free_above = drifted ? clipped_ratio(step) : 0.0;
            auto distance_at = [&](double v) {
              const double ddv = v - k.mean_v;
              return pxx * ddx * ddx + 2.0 * pxv * ddx * ddv + pvv * ddv * ddv;
            };
            auto value = [&](std::size_t b) {  // the kernel, plus its mirror image about the line if reflected
              const double direct = distance_at(grid.v()[b]), mirror = distance_at(2.0 * col_top - grid.v()[b]);
              const bool inside = direct <= radius * radius, mirrored = mirror <= radius * radius;
              double g = inside ? norm * std::exp(-0.5 * direct) : 0.0;
              if (reflect && !drifted && mirrored) g += mirror_kept[a] * norm * std::exp(-0.5 * mirror);
              if (drifted && inside)
                g += reflected_correction(step, col_top - grid.v()[b], std::log(norm) - 0.5 * direct);
              return g;
            };
            std::size_t c0 = col_end, c1 = col_end;
            for (std::size_t b = 0; b < col_end; ++b)
              if (value(b) != 0.0) {
                if (c0 == col_end) c0 = b;
                c1 = b + 1;
              }
            if (c0 == col_end) c0 = c1 = 0;
            double above, below;
            column_tails(k, c, spec.v_min, col_top, above, below);
            const double free_above = above;
            if (reflect) above *= 1.0 - mirror_kept[a];  // the rest is carried by the mirror image in `column`
            double column = 0.0;
            const std::size_t offset = scratch.size();
            for (std::size_t b = c0; b < c1; ++b) {
              scratch.push_back(value(b) / c.fx);
              column += grid.wv()[b] * scratch.back();
            }
            if (drifted) above = free_above * clipped_per_free_above;
            const double moved = bridged && !reflect
                                     ? bridge_column(scratch.data() + offset, grid.v().data() + c0,
                                                     grid.wv().data() + c0, c1 - c0, top, d0, spread, bulge)
                                     : 0.0;
            Z += grid.wx()[a] * c.fx * (column + above + below);
            cols.push_back(Col{a, c0, c1, c.fx, above, below, moved});
          }
        }
        // A reflected column's values: the kernel inside its chord plus the kept mirror image inside the mirrored
        // chord.
        auto fill_reflected = [&](double* out, const double* vn, std::size_t count, const Column& c, double col_top,
                                  double kept) {
          const double reach = c.half_chord * k.s, mu = c.mu, inv = k.inv_two_s2, norm = k.g_norm;
          for (std::size_t b = 0; b < count; ++b) {
            const double d = vn[b] - mu, m = 2.0 * col_top - vn[b] - mu;
            out[b] = (std::abs(d) <= reach ? norm * std::exp(-d * d * inv) : 0.0) +
                     (std::abs(m) <= reach ? kept * norm * std::exp(-m * m * inv) : 0.0);
          }
        };
        for (std::size_t a = lo; a < hi && !all; ++a) {
          Column c;
          if (!column_of(k, grid.x()[a], c)) continue;
          // A reflected column that reaches above the line also holds the mirror image of that part, which
          // reaches down to 2 top - high.
          const bool unheld = reflects(grid.x()[a]);
          const double col_top = unheld ? line_v : top;
          ReflectedStep step;
          const bool drifted = drift_aware && unheld && (c.high > col_top || touches) && column_step(a, step);
          const bool reflect = drifted || (unheld && c.high > col_top);
          const double low = reflect ? std::min(c.low, 2.0 * col_top - c.high) : c.low;
          const std::size_t c0 = grid.first_v_node_at_or_above(std::max(low, spec.v_min));
          const std::size_t c1 = std::max(c0, std::min(unheld ? b_line : b_top, grid.first_v_node_above(c.high)));
          const std::size_t offset = scratch.size();
          scratch.resize(offset + (c1 - c0));
          double* __restrict g = scratch.data() + offset;
          const double* __restrict vn = grid.v().data() + c0;
          const double* __restrict wv = grid.wv().data() + c0;
          const std::size_t count = c1 - c0;
          const double mu = c.mu, inv = k.inv_two_s2, norm = k.g_norm;
          if (reflect) {
            // Few columns (those near the leave point that reach the line): each value directly, the kernel inside
            // its chord plus the mirror image inside the mirrored chord.
            // With Options::reflection_drift the free kernel inside its chord also gets the drift's correction.
            fill_reflected(g, vn, count, c, col_top, drifted ? 0.0 : mirror_kept[a]);
            if (drifted) {
              const double reach = c.half_chord * k.s;
              const double log_norm = std::log(norm);
              for (std::size_t b = 0; b < count; ++b) {
                const double d = vn[b] - mu;
                if (std::abs(d) > reach) continue;
                g[b] += reflected_correction(step, col_top - vn[b], log_norm - d * d * inv);
              }
            }
          } else if (count <= 2 * order) {
            for (std::size_t b = 0; b < count; ++b) {
              const double d = vn[b] - mu;
              g[b] = norm * exp_nonpositive(-d * d * inv);
            }
          } else {
            // Nodes `order` apart are exactly dv apart, so along each of the `order` sub-lattices the Gaussian
            // is a geometric-times-Gaussian sequence: g(b + order) = g(b) r_b, r_{b + order} = r_b C with
            // C = e^{-2 dv^2 / (2 s^2)}. Two multiplications per node instead of an exponential.
            // The first two nodes of each sub-lattice directly (inside the chord the exponent is >= -R^2 / 2,
            // so no value underflows and the first ratio is a plain quotient).
            for (std::size_t b = 0; b < 2 * order; ++b) {
              const double d = vn[b] - mu;
              g[b] = norm * exp_nonpositive(-d * d * inv);
            }
            double ratio[8];
            for (std::size_t l = 0; l < order; ++l) ratio[l] = g[l + order] / g[l] * curvature;
            for (std::size_t j = 2 * order; j < count; j += order) {
              const std::size_t n = std::min(order, count - j);
              for (std::size_t l = 0; l < n; ++l) {
                g[j + l] = g[j + l - order] * ratio[l];
                ratio[l] *= curvature;
              }
            }
          }
          double column = 0.0;
          for (std::size_t b = 0; b < count; ++b) column += wv[b] * g[b];
          const double moved = bridged && !unheld ? bridge_column(g, vn, wv, count, top, d0, spread, bulge) : 0.0;
          double above, below;
          column_tails(k, c, spec.v_min, col_top, above, below);
          if (drifted)
            above *= clipped_ratio(step);
          else if (reflect)
            above *= 1.0 - mirror_kept[a];  // the rest is carried by the mirror image in g
          Z += grid.wx()[a] * c.fx * (column + above + below);
          cols.push_back(Col{a, c0, c1, c.fx, above, below, moved});
        }
        if (!(Z > 0.0)) {
          // No node inside the kernel's ellipse: off the grid (charged to the bound its mean is beyond), or,
          // with the mean inside, a kernel narrower than the node spacing that falls between the nodes.
          unit.outflow += source.mass;
          if (k.mean_x >= spec.x_min && k.mean_x <= spec.x_max && k.mean_v >= spec.v_min && k.mean_v <= spec.v_max) {
            unit.unresolved += source.mass;
          } else {
            const Bound side = k.mean_x < spec.x_min   ? Bound::x_min
                               : k.mean_x > spec.x_max ? Bound::x_max
                               : k.mean_v < spec.v_min ? Bound::v_min
                                                       : Bound::v_max;
            unit.out[static_cast<std::size_t>(side)] += source.mass;
          }
          continue;
        }
        const double scale = source.mass * (1.0 - out_x) / Z;
        unit.outflow += source.mass * out_x;
        unit.out[static_cast<std::size_t>(Bound::x_min)] += source.mass * out_low;
        unit.out[static_cast<std::size_t>(Bound::x_max)] += source.mass * out_high;
        std::size_t offset = 0;
        for (const Col& c : cols) {
          const double f = scale * c.fx;
          double* column = unit.density.data() + (c.a - a0) * width;
          const double* __restrict g = scratch.data() + offset;
          double* __restrict target = column + (c.b0 - b0);
          for (std::size_t b = 0; b < c.b1 - c.b0; ++b) target[b] += f * g[b];
          offset += c.b1 - c.b0;
          const double w = f * grid.wx()[c.a];
          if (stick_) {
            unit.line[c.a - a0] += w * (c.above + c.bridged);
          } else {
            unit.outflow += w * c.above;
            unit.out[static_cast<std::size_t>(Bound::v_max)] += w * c.above;
          }
          unit.outflow += w * c.below;
          unit.out[static_cast<std::size_t>(Bound::v_min)] += w * c.below;
        }
      }
    }
  };
  parallel_(units, unit_body);

  // 4. Sum the units in order.
  std::fill(density_.begin(), density_.end(), 0.0);
  std::vector<double> line(nx, 0.0);
  for (const Unit& unit : parts) {
    const std::size_t width = unit.b1 - unit.b0;
    for (std::size_t a = unit.a0; a < unit.a1; ++a) {
      const double* column = unit.density.data() + (a - unit.a0) * width;
      double* target = density_.data() + a * nv;
      for (std::size_t b = unit.b0; b < unit.b1; ++b) target[b] += column[b - unit.b0];
      line[a] += unit.line[a - unit.a0];
    }
    outflow_ += unit.outflow;
    for (std::size_t side = 0; side < bound_count; ++side) outflow_by_bound_[side] += unit.out[side];
    unresolved_ += unit.unresolved;
    reflection_fallbacks_ += unit.fallbacks;
  }

  // 5. Mass dragged onto the stick line either slips on (released) or sticks.
  points_ = std::move(carried);
  if (stick_) {
    for (std::size_t a = 0; a < nx; ++a) {
      if (line[a] == 0.0) continue;
      if (grid.x()[a] >= stick_->release_position)
        points_.push_back(PointSource{grid.x()[a], stick_->velocity, line[a], 0.0});
      else
        stuck_.push_back(StuckMass{grid.x()[a], line[a], std::numeric_limits<double>::quiet_NaN()});
    }
  }
  time_ += tau;

  StepReport report = balance();
  report.step_error = std::abs(report.total - before.total);
  report.sources = sources.size();
  report.linear = linear;
  report.sigma_x_per_node = std::numeric_limits<double>::quiet_NaN();
  report.sigma_v_per_node = std::numeric_limits<double>::quiet_NaN();
  if (linear) {
    const AffineStep shared = linear_step(*system_, *fit_, time_ - tau, tau, options_.rk4_substeps);
    const double var_x = shared.covariance(0, 0), cov = shared.covariance(0, 1), var_v = shared.covariance(1, 1);
    report.sigma_x_per_node = std::sqrt(var_x) / widest_spacing(grid.x(), grid.order());
    report.sigma_v_per_node =
        std::sqrt(std::max(var_v - cov * cov / var_x, 0.0)) / widest_spacing(grid.v(), grid.order());
  }
  return report;
}

StepReport PathIntegrator::balance() const {
  StepReport r;
  r.time = time_;
  r.density_mass = grid_->integral(density_);
  for (const PointSource& p : points_) r.line_mass += p.mass;
  for (const StuckMass& s : stuck_) r.stick_mass += s.mass;
  r.outflow = outflow_;
  for (std::size_t side = 0; side < bound_count; ++side) r.outflow_by_bound[side] = outflow_by_bound_[side];
  r.unresolved = unresolved_;
  r.total = r.density_mass + r.line_mass + r.stick_mass + r.outflow;
  return r;
}

namespace {
struct MomentSums {
  double m = 0.0, x = 0.0, v = 0.0, xx = 0.0, xv = 0.0, vv = 0.0;
  void add(double mass, double px, double pv) {
    m += mass;
    x += mass * px;
    v += mass * pv;
    xx += mass * px * px;
    xv += mass * px * pv;
    vv += mass * pv * pv;
  }
  [[nodiscard]] Gaussian result() const {
    Gaussian g;
    if (!(m > 0.0)) {
      g.mean_x = g.mean_v = g.var_x = g.cov_xv = g.var_v = std::numeric_limits<double>::quiet_NaN();
      return g;
    }
    g.mean_x = x / m;
    g.mean_v = v / m;
    g.var_x = xx / m - g.mean_x * g.mean_x;
    g.cov_xv = xv / m - g.mean_x * g.mean_v;
    g.var_v = vv / m - g.mean_v * g.mean_v;
    return g;
  }
};
}  // namespace

Gaussian PathIntegrator::density_moments() const {
  // Central moments about a fixed centre keep the cancellation in var = E[x^2] - E[x]^2 small.
  const Grid& grid = *grid_;
  const std::size_t nx = grid.x_nodes(), nv = grid.v_nodes();
  MomentSums first;
  for (std::size_t a = 0; a < nx; ++a)
    for (std::size_t b = 0; b < nv; ++b) {
      const double p = density_[a * nv + b];
      if (p != 0.0) first.add(grid.wx()[a] * grid.wv()[b] * p, grid.x()[a], grid.v()[b]);
    }
  const Gaussian rough = first.result();
  if (!std::isfinite(rough.mean_x)) return rough;
  MomentSums centred;
  for (std::size_t a = 0; a < nx; ++a)
    for (std::size_t b = 0; b < nv; ++b) {
      const double p = density_[a * nv + b];
      if (p != 0.0)
        centred.add(grid.wx()[a] * grid.wv()[b] * p, grid.x()[a] - rough.mean_x, grid.v()[b] - rough.mean_v);
    }
  Gaussian g = centred.result();
  g.mean_x += rough.mean_x;
  g.mean_v += rough.mean_v;
  return g;
}

Gaussian PathIntegrator::total_moments() const {
  const Grid& grid = *grid_;
  const std::size_t nx = grid.x_nodes(), nv = grid.v_nodes();
  const double vs = stick_ ? stick_->velocity : 0.0;
  auto accumulate = [&](double cx, double cv) {
    MomentSums sums;
    for (std::size_t a = 0; a < nx; ++a)
      for (std::size_t b = 0; b < nv; ++b) {
        const double p = density_[a * nv + b];
        if (p != 0.0) sums.add(grid.wx()[a] * grid.wv()[b] * p, grid.x()[a] - cx, grid.v()[b] - cv);
      }
    for (const PointSource& p : points_) sums.add(p.mass, p.x - cx, p.v - cv);
    for (const StuckMass& s : stuck_) sums.add(s.mass, s.x - cx, vs - cv);
    return sums.result();
  };
  const Gaussian rough = accumulate(0.0, 0.0);
  if (!std::isfinite(rough.mean_x)) return rough;
  Gaussian g = accumulate(rough.mean_x, rough.mean_v);
  g.mean_x += rough.mean_x;
  g.mean_v += rough.mean_v;
  return g;
}

double PathIntegrator::line_total() const {
  double total = 0.0;
  for (const PointSource& p : points_)
    if (on_line(p)) total += p.mass;
  for (const StuckMass& s : stuck_) total += s.mass;
  return total;
}

std::vector<double> PathIntegrator::density_map() const {
  const Grid& grid = *grid_;
  std::vector<double> map = grid.cell_averages(density_);
  const double area = grid.dx() * grid.dv();
  const std::size_t x_cells = grid.spec().x_cells;
  for (const PointSource& p : points_) {
    if (on_line(p)) continue;
    const long a = grid.x_cell_of(p.x), b = grid.v_cell_of(p.v);
    if (a >= 0 && b >= 0) map[static_cast<std::size_t>(b) * x_cells + static_cast<std::size_t>(a)] += p.mass / area;
  }
  return map;
}

std::vector<double> PathIntegrator::line_marginal() const {
  const Grid& grid = *grid_;
  std::vector<double> out(grid.spec().x_cells, 0.0);
  auto add = [&](double x, double mass) {
    const long a = grid.x_cell_of(x);
    if (a >= 0) out[static_cast<std::size_t>(a)] += mass / grid.dx();
  };
  for (const PointSource& p : points_)
    if (on_line(p)) add(p.x, p.mass);
  for (const StuckMass& s : stuck_) add(s.x, s.mass);
  return out;
}

std::vector<double> PathIntegrator::x_marginal() const {
  const Grid& grid = *grid_;
  std::vector<double> out = grid.x_marginal(density_);
  for (const PointSource& p : points_) {
    if (on_line(p)) continue;
    const long a = grid.x_cell_of(p.x);
    if (a >= 0) out[static_cast<std::size_t>(a)] += p.mass / grid.dx();
  }
  const std::vector<double> line = line_marginal();
  for (std::size_t a = 0; a < out.size(); ++a) out[a] += line[a];
  return out;
}

std::vector<double> PathIntegrator::v_marginal() const {
  const Grid& grid = *grid_;
  std::vector<double> out = grid.v_marginal(density_);
  for (const PointSource& p : points_) {
    if (on_line(p)) continue;
    const long b = grid.v_cell_of(p.v);
    if (b >= 0) out[static_cast<std::size_t>(b)] += p.mass / grid.dv();
  }
  return out;
}

}  // namespace drillsim::path_integration
