#include "first_order_transient.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "grid.hpp"
#include "kernel_resolution.hpp"
#include "scalar_transition.hpp"

namespace drillsim::path_integration {

namespace {

/// P(Z <= z) of a standard normal.
double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

ScalarTransient::ScalarTransient(const ScalarSystem& system, const ScalarGridSpec& spec,
                                 std::optional<StickPoint> stick, ScalarOptions options)
    : system_(&system), spec_(spec), stick_(stick), options_(options) {
  if (!(spec.high > spec.low)) throw std::invalid_argument("grid: high must exceed low");
  if (spec.cells < 2) throw std::invalid_argument("grid: at least 2 cells");
  if (options.rk4_substeps < 1) throw std::invalid_argument("rk4_substeps must be at least 1");
  const double width = (spec.high - spec.low) / static_cast<double>(spec.cells);
  if (stick_) {
    const double at = (stick_->velocity - spec.low) / width;
    if (!(stick_->velocity > spec.low && stick_->velocity < spec.high) || std::abs(at - std::round(at)) > 1e-9)
      throw std::invalid_argument("grid: the stick point " + std::to_string(stick_->velocity) +
                                  " is not on an inner cell boundary (low + k (high - low) / cells)");
    if (!(stick_->tolerance >= 0.0)) throw std::invalid_argument("the stick tolerance must be >= 0");
    if (!stick_->holds && stick_->release_direction != 1 && stick_->release_direction != -1)
      throw std::invalid_argument("a contact that cannot hold needs a release direction (+1 or -1)");
    spec_.break_point = stick_->velocity;
  }
  std::vector<double> points, point_weights;
  gauss_legendre(spec.order, points, point_weights);
  const std::size_t n = spec.cells * spec.order;
  nodes_.resize(n);
  weights_.resize(n);
  for (std::size_t c = 0; c < spec.cells; ++c)
    for (std::size_t k = 0; k < spec.order; ++k) {
      const double centre = spec.low + (static_cast<double>(c) + 0.5) * width;
      nodes_[c * spec.order + k] = centre + 0.5 * width * points[k];
      weights_[c * spec.order + k] = 0.5 * width * point_weights[k];
    }
  for (std::size_t i = 1; i < n; ++i) spacing_ = std::max(spacing_, nodes_[i] - nodes_[i - 1]);
  density_.assign(n, 0.0);
}

void ScalarTransient::start_gaussian(double mean, double sd) {
  if (!(mean > spec_.low && mean < spec_.high))
    throw std::invalid_argument("the start " + std::to_string(mean) + " is outside the grid");
  if (!(sd >= 0.0)) throw std::invalid_argument("the start's sd must be >= 0");
  std::fill(density_.begin(), density_.end(), 0.0);
  points_.clear();
  stuck_ = outflow_ = unresolved_ = time_ = 0.0;
  if (sd == 0.0) {
    if (stick_ && stick_->holds && std::abs(mean - stick_->velocity) <= stick_->tolerance)
      stuck_ = 1.0;
    else
      points_.push_back({mean, 1.0});
    return;
  }
  if (sd < spacing_)
    throw std::invalid_argument("the start's sd " + std::to_string(sd) + " is below the node spacing " +
                                std::to_string(spacing_) + ": give sd = 0 (a point) or more cells");
  if (mean - options_.truncation * sd < spec_.low || mean + options_.truncation * sd > spec_.high)
    throw std::invalid_argument("the start N(mean, sd^2) reaches beyond the grid at " +
                                std::to_string(options_.truncation) + " sd: widen the grid");
  double total = 0.0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const double z = (nodes_[i] - mean) / sd;
    density_[i] = std::exp(-0.5 * z * z);
    total += weights_[i] * density_[i];
  }
  for (double& p : density_) p /= total;
}

ScalarTransientReport ScalarTransient::step(double tau) {
  if (!(tau > 0.0)) throw std::invalid_argument("tau must be positive");
  const double G = system_->noise_intensity();
  // The sources: the nodes that carry probability, the slipping point masses and the stuck mass a contact that
  // cannot hold releases (just off u = 0 on the side of r, so the drift sees the kinetic friction at 0+).
  std::vector<double> start, mass;
  for (std::size_t j = 0; j < nodes_.size(); ++j)
    if (density_[j] != 0.0) start.push_back(nodes_[j]), mass.push_back(weights_[j] * density_[j]);
  for (const Point& p : points_) start.push_back(p.w), mass.push_back(p.mass);
  points_.clear();
  if (stick_ && !stick_->holds && stuck_ > 0.0) {
    const double off = 1e-12 * std::max(1.0, std::abs(stick_->velocity));
    start.push_back(stick_->velocity + stick_->release_direction * off), mass.push_back(stuck_);
    stuck_ = 0.0;
  }
  std::vector<double> mean = start, variance(start.size(), 0.0);
  scalar_transition_moments(*system_, tau, options_.rk4_substeps, mean, variance);

  std::vector<double> next(nodes_.size(), 0.0);
  const bool absorbing = stick_ && stick_->holds;
  double sigma_min = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < start.size(); ++j) {
    if (!(variance[j] > 0.0) || !std::isfinite(mean[j]))
      throw std::runtime_error("the transition from w = " + std::to_string(start[j]) +
                               " has no positive variance or a non-finite mean (tau too long for the drift?)");
    const double sd = std::sqrt(variance[j]), m = mean[j];
    sigma_min = std::min(sigma_min, sd);
    // The part of the line the source can reach without meeting the stick band, and the band edge beyond it.
    double low = spec_.low, high = spec_.high, edge = NAN;
    int side = 0;
    if (absorbing) {
      const double u = start[j] - stick_->velocity;
      if (std::abs(u) <= stick_->tolerance) {  // already in the band (a start inside it): held at once
        stuck_ += mass[j];
        continue;
      }
      side = u > 0.0 ? 1 : -1;
      edge = stick_->velocity + side * stick_->tolerance;
      (side > 0 ? low : high) = edge;
    }
    // Exact Gaussian tails: beyond the band edge (onto the stick point) and beyond the grid's ends (outflow).
    const double below = normal_cdf((low - m) / sd), above = 1.0 - normal_cdf((high - m) / sd);
    const double to_stick = side > 0 ? below : (side < 0 ? above : 0.0);
    const double to_out = side > 0 ? above : (side < 0 ? below : below + above);
    const double inside = std::max(0.0, 1.0 - below - above);
    const auto first = static_cast<std::size_t>(
        std::lower_bound(nodes_.begin(), nodes_.end(), std::max(low, m - options_.truncation * sd)) - nodes_.begin());
    const auto last = static_cast<std::size_t>(
        std::upper_bound(nodes_.begin(), nodes_.end(), std::min(high, m + options_.truncation * sd)) - nodes_.begin());
    double quadrature = 0.0;
    for (std::size_t i = first; i < last; ++i) {
      const double z = (nodes_[i] - m) / sd;
      quadrature += weights_[i] * std::exp(-0.5 * z * z);
    }
    stuck_ += mass[j] * to_stick;
    outflow_ += mass[j] * to_out;
    if (!(quadrature > 0.0)) {
      // No node within the truncation on the source's side: a kernel whose mean lies beyond the band edge keeps only
      // its far tail (below 1e-9) there, which reaches the band first; any other kernel fell between the nodes and
      // is lost, and counted as such.
      if (side != 0 && side * (m - edge) < 0.0) {
        stuck_ += mass[j] * inside;
        continue;
      }
      outflow_ += mass[j] * inside;
      unresolved_ += mass[j] * inside;
      continue;
    }
    const double scale = mass[j] * inside / quadrature;
    const double d0 = side != 0 ? std::abs(start[j] - edge) : 0.0;
    for (std::size_t i = first; i < last; ++i) {
      const double z = (nodes_[i] - m) / sd;
      double value = scale * std::exp(-0.5 * z * z);
      if (side != 0) {
        // Brownian bridge: the share of the paths from start to this end that met the band edge in between.
        const double crossed = value * std::exp(-2.0 * d0 * std::abs(nodes_[i] - edge) / (G * tau));
        stuck_ += weights_[i] * crossed;
        value -= crossed;
      }
      next[i] += value;
    }
  }
  sigma_per_node_ = sigma_min / spacing_;
  // The kernel-resolution rule on the actual kernels (kernel_resolution.hpp, docs/path-integration.md 8.1).
  if (start.size() > 0 && sigma_per_node_ < refuse_ratio)
    throw std::invalid_argument("one step's transition kernel is narrower than the grid resolves: its smallest sd " +
                                std::to_string(sigma_min) + " is " + std::to_string(sigma_per_node_) +
                                " x the widest node gap " + std::to_string(spacing_) + " (rule: at least " +
                                std::to_string(refuse_ratio) +
                                "; docs/path-integration.md 8.1): lengthen tau or use more cells");
  density_.swap(next);
  time_ += tau;
  return report();
}

ScalarTransientReport ScalarTransient::report() const {
  ScalarTransientReport r;
  r.time = time_;
  r.stick_mass = stuck_;
  r.outflow = outflow_;
  r.unresolved = unresolved_;
  r.sigma_per_node = sigma_per_node_;
  const double w_s = stick_ ? stick_->velocity : 0.0;
  double first = stuck_ * w_s, second = stuck_ * w_s * w_s, below = 0.0;
  const double edge = stick_ ? stick_->velocity - stick_->tolerance : 0.0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const double p = weights_[i] * density_[i];
    r.density_mass += p;
    first += p * nodes_[i];
    second += p * nodes_[i] * nodes_[i];
    if (nodes_[i] < edge) below += p;
  }
  for (const Point& p : points_) {
    r.density_mass += p.mass;
    first += p.mass * p.w;
    second += p.mass * p.w * p.w;
    if (p.w < edge) below += p.mass;
  }
  const double total = r.density_mass + stuck_;
  r.mean = total > 0.0 ? first / total : NAN;
  r.second_moment = total > 0.0 ? second / total : NAN;
  r.below_stick = stick_ ? below / total : NAN;
  return r;
}

}  // namespace drillsim::path_integration
