#include "first_order.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "grid.hpp"
#include "kernel_resolution.hpp"
#include "scalar_transition.hpp"

namespace drillsim::path_integration {

ScalarStationary stationary_first_order(const ScalarSystem& system, const ScalarGridSpec& spec, double tau,
                                        const ScalarOptions& options) {
  if (!(spec.high > spec.low)) throw std::invalid_argument("grid: high must exceed low");
  if (spec.cells < 2) throw std::invalid_argument("grid: at least 2 cells");
  if (!(tau > 0.0)) throw std::invalid_argument("tau must be positive");
  if (options.rk4_substeps < 1) throw std::invalid_argument("rk4_substeps must be at least 1");
  const double width = (spec.high - spec.low) / static_cast<double>(spec.cells);
  if (std::isfinite(spec.break_point)) {
    const double at = (spec.break_point - spec.low) / width;
    if (!(spec.break_point > spec.low && spec.break_point < spec.high) || std::abs(at - std::round(at)) > 1e-9)
      throw std::invalid_argument("grid: the break point " + std::to_string(spec.break_point) +
                                  " is not on an inner cell boundary (low + k (high - low) / cells)");
  }
  std::vector<double> points, point_weights;
  gauss_legendre(spec.order, points, point_weights);
  ScalarStationary out;
  const std::size_t n = spec.cells * spec.order;
  out.nodes.resize(n);
  out.weights.resize(n);
  for (std::size_t c = 0; c < spec.cells; ++c)
    for (std::size_t k = 0; k < spec.order; ++k) {
      const double centre = spec.low + (static_cast<double>(c) + 0.5) * width;
      out.nodes[c * spec.order + k] = centre + 0.5 * width * points[k];
      out.weights[c * spec.order + k] = 0.5 * width * point_weights[k];
    }
  double spacing = 0.0;
  for (std::size_t i = 1; i < n; ++i) spacing = std::max(spacing, out.nodes[i] - out.nodes[i - 1]);

  std::vector<double> mean = out.nodes, variance(n, 0.0);
  scalar_transition_moments(system, tau, options.rk4_substeps, mean, variance);

  // The step matrix T (p' = T p), column j the kernel of source j times its weight W_j.
  std::vector<Eigen::Triplet<double>> entries;
  double sigma_min = std::numeric_limits<double>::infinity();
  std::vector<double> column;
  for (std::size_t j = 0; j < n; ++j) {
    if (!(variance[j] > 0.0) || !std::isfinite(mean[j]))
      throw std::runtime_error("the transition from w = " + std::to_string(out.nodes[j]) +
                               " has no positive variance or a non-finite mean (tau too long for the drift?)");
    const double sd = std::sqrt(variance[j]);
    sigma_min = std::min(sigma_min, sd);
    const auto first = static_cast<std::size_t>(
        std::lower_bound(out.nodes.begin(), out.nodes.end(), mean[j] - options.truncation * sd) - out.nodes.begin());
    const auto last = static_cast<std::size_t>(
        std::upper_bound(out.nodes.begin(), out.nodes.end(), mean[j] + options.truncation * sd) - out.nodes.begin());
    if (first >= last)
      throw std::runtime_error("the kernel from w = " + std::to_string(out.nodes[j]) +
                               " falls between the nodes or off the grid: more cells, a longer tau or a wider grid");
    column.assign(last - first, 0.0);
    double total = 0.0;
    for (std::size_t i = first; i < last; ++i) {
      const double t = (out.nodes[i] - mean[j]) / sd;
      column[i - first] = std::exp(-0.5 * t * t);
      total += out.weights[i] * column[i - first];
    }
    for (std::size_t i = first; i < last; ++i)
      if (i + 1 != n) entries.emplace_back(i, j, column[i - first] / total * out.weights[j]);
  }
  out.sigma_per_node = sigma_min / spacing;
  out.nonzeros = entries.size();
  // The kernel-resolution rule of the 2-D engine (kernel_resolution.hpp, docs/path-integration.md 8.1) on the
  // actual kernels: below refuse_ratio the Gauss-Legendre sum over the sources aliases by percents, silently.
  if (out.sigma_per_node < refuse_ratio)
    throw std::invalid_argument("one step's transition kernel is narrower than the grid resolves: its smallest sd " +
                                std::to_string(sigma_min) + " is " + std::to_string(out.sigma_per_node) +
                                " x the widest node gap " + std::to_string(spacing) + " (rule: at least " +
                                std::to_string(refuse_ratio) +
                                "; docs/path-integration.md 8.1): lengthen tau or use more cells");

  // (T - I) p = 0 with the last equation replaced by sum_j W_j p_j = 1.
  const auto N = static_cast<Eigen::Index>(n);
  for (std::size_t i = 0; i + 1 < n; ++i) entries.emplace_back(i, i, -1.0);
  for (std::size_t j = 0; j < n; ++j) entries.emplace_back(n - 1, j, out.weights[j]);
  Eigen::SparseMatrix<double> A(N, N);
  A.setFromTriplets(entries.begin(), entries.end());
  A.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) throw std::runtime_error("the stationary path-integration solve failed (LU)");
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(N);
  rhs(N - 1) = 1.0;
  const Eigen::VectorXd p = lu.solve(rhs);
  if (lu.info() != Eigen::Success || !p.allFinite())
    throw std::runtime_error("the stationary path-integration solve failed");
  out.density.assign(p.data(), p.data() + n);

  // Residual of the fixed point, with the full step (the last row restored).
  const Eigen::VectorXd stepped = A * p;  // rows 0..n-2: (T - I) p
  double peak = p.cwiseAbs().maxCoeff(), residual = 0.0;
  for (Eigen::Index i = 0; i + 1 < N; ++i) residual = std::max(residual, std::abs(stepped(i)));
  out.residual = residual / peak;
  out.edge_density = std::max(std::abs(p(0)), std::abs(p(N - 1))) / peak;

  double below = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double mass = out.weights[i] * out.density[i];
    out.mean += mass * out.nodes[i];
    out.second_moment += mass * out.nodes[i] * out.nodes[i];
    if (out.nodes[i] < spec.break_point) below += mass;
  }
  if (std::isfinite(spec.break_point)) out.below_break = below;
  return out;
}

}  // namespace drillsim::path_integration
