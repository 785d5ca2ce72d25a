#include "engines/path_integration/kernel_resolution.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engines/path_integration/grid.hpp"

namespace drillsim::path_integration {

namespace {

constexpr double pi = 3.141592653589793238462643383279502884;

/// S_xx(tau) of dx = v dt, dv = (-a_x x - a_v v) dt + sqrt(G) dW from S(0) = 0 (the step's kernel covariance).
double kernel_variance_x(double G, double tau, double a_x, double a_v) {
  constexpr int substeps = 64;
  const double h = tau / substeps;
  double xx = 0.0, xv = 0.0, vv = 0.0;
  // S' = A S + S A^T + diag(0, G), A = [[0, 1], [-a_x, -a_v]].
  auto rate = [&](double sxx, double sxv, double svv, double& dxx, double& dxv, double& dvv) {
    dxx = 2.0 * sxv;
    dxv = svv - a_x * sxx - a_v * sxv;
    dvv = -2.0 * a_x * sxv - 2.0 * a_v * svv + G;
  };
  for (int k = 0; k < substeps; ++k) {
    double k1[3], k2[3], k3[3], k4[3];
    rate(xx, xv, vv, k1[0], k1[1], k1[2]);
    rate(xx + 0.5 * h * k1[0], xv + 0.5 * h * k1[1], vv + 0.5 * h * k1[2], k2[0], k2[1], k2[2]);
    rate(xx + 0.5 * h * k2[0], xv + 0.5 * h * k2[1], vv + 0.5 * h * k2[2], k3[0], k3[1], k3[2]);
    rate(xx + h * k3[0], xv + h * k3[1], vv + h * k3[2], k4[0], k4[1], k4[2]);
    xx += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
    xv += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
    vv += h / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]);
  }
  return xx;
}

std::string number(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

}  // namespace

KernelResolution x_kernel_resolution(double G, double tau, double a_x, double a_v, const std::vector<double>& x_nodes,
                                     std::size_t order, double cell, double x_range) {
  KernelResolution r;
  r.sigma_x = std::sqrt(std::max(kernel_variance_x(G, tau, a_x, a_v), 0.0));
  // The widest gap within the first two cells (every cell has the same Gauss points; the gap across a cell
  // boundary is among them).
  for (std::size_t k = 0; k + 1 < std::min(x_nodes.size(), 2 * order + 1); ++k)
    r.spacing = std::max(r.spacing, x_nodes[k + 1] - x_nodes[k]);
  r.cell = cell;
  r.ratio = r.spacing > 0.0 ? r.sigma_x / r.spacing : 0.0;
  r.aliasing = 2.0 * std::exp(-2.0 * pi * pi * r.ratio * r.ratio);
  // Leading order sigma_x = sqrt(G tau^3 / 3): the step for sigma_x = warn_ratio h, and the cells for
  // h = sigma_x / warn_ratio (h is a fixed fraction of the cell for a given order).
  const double wanted = warn_ratio * r.spacing;
  r.tau_needed = G > 0.0 ? std::cbrt(3.0 * wanted * wanted / G) : 0.0;
  const double gap_per_cell = cell > 0.0 ? r.spacing / cell : 1.0;
  const double cell_needed = r.sigma_x / (warn_ratio * gap_per_cell);
  r.cells_needed = cell_needed > 0.0 ? static_cast<std::size_t>(std::ceil(x_range / cell_needed)) : 0;
  return r;
}

KernelResolution rate_kernel_resolution(double G, double tau, double decay_rate, std::size_t order, double cell,
                                        double range) {
  KernelResolution r;
  r.axis = "rate";
  r.leading = "sqrt(G tau)";
  const double two_a_tau = 2.0 * decay_rate * tau;
  // G (1 - e^{-2 a tau}) / (2 a), written with expm1 so that a -> 0 gives G tau without cancellation.
  const double variance = std::abs(two_a_tau) > 1e-12 ? -G * std::expm1(-two_a_tau) / (2.0 * decay_rate) : G * tau;
  r.sigma_x = std::sqrt(std::max(variance, 0.0));
  std::vector<double> points, weights;
  gauss_legendre(order, points, weights);
  const double half = 0.5 * cell;
  for (std::size_t k = 0; k + 1 < points.size(); ++k)
    r.spacing = std::max(r.spacing, half * (points[k + 1] - points[k]));
  r.spacing = std::max(r.spacing, cell - half * (points.back() - points.front()));  // across a cell boundary
  r.cell = cell;
  r.ratio = r.spacing > 0.0 ? r.sigma_x / r.spacing : 0.0;
  r.aliasing = 2.0 * std::exp(-2.0 * pi * pi * r.ratio * r.ratio);
  // Leading order sigma = sqrt(G tau): the step for sigma = warn_ratio h, and the cells for h = sigma / warn_ratio.
  const double wanted = warn_ratio * r.spacing;
  r.tau_needed = G > 0.0 ? wanted * wanted / G : 0.0;
  const double gap_per_cell = cell > 0.0 ? r.spacing / cell : 1.0;
  const double cell_needed = r.sigma_x / (warn_ratio * gap_per_cell);
  r.cells_needed = cell_needed > 0.0 ? static_cast<std::size_t>(std::ceil(range / cell_needed)) : 0;
  return r;
}

double partial_step(double time, double start, double tau) {
  const double steps = (time - start) / tau;
  const double within = steps - std::floor(steps);
  return within <= 1e-9 || within >= 1.0 - 1e-9 ? 0.0 : within * tau;
}

std::string describe(const KernelResolution& r, const std::string& tau_key, const std::string& cells_key) {
  return "one step's transition kernel is narrower in " + r.axis + " than the grid resolves: its sd sigma_" + r.axis +
         " = " + number(r.sigma_x) + " (~ " + r.leading + ") is " + number(r.ratio) + " x the widest " + r.axis +
         "-node gap " + number(r.spacing) + " (" + r.axis + " cell " + number(r.cell) +
         "), where the Gauss-Legendre sum over the sources aliases by ~" + number(r.aliasing) + " (rule: sigma_" +
         r.axis + " >= " + number(warn_ratio) + " x the gap; docs/path-integration.md 8.1); " + "a " + tau_key +
         " of at least " + number(r.tau_needed) + " or " + cells_key + " of at least " +
         std::to_string(r.cells_needed) + " would satisfy it";
}

}  // namespace drillsim::path_integration
