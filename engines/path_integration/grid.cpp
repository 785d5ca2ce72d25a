#include "grid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace drillsim::path_integration {

void gauss_legendre(std::size_t order, std::vector<double>& points, std::vector<double>& weights) {
  if (order < 1 || order > 8) throw std::invalid_argument("gauss order must be 1..8, got " + std::to_string(order));
  points.assign(order, 0.0);
  weights.assign(order, 0.0);
  const double pi = 3.14159265358979323846;
  const double n = static_cast<double>(order);
  for (std::size_t i = 0; i < order; ++i) {
    // Chebyshev-like start, then Newton on P_n (Golub-Welsch would do too; n <= 8 converges in a few steps).
    double z = std::cos(pi * (static_cast<double>(i) + 0.75) / (n + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = z;
      for (std::size_t k = 2; k <= order; ++k) {
        const double kk = static_cast<double>(k);
        const double p2 = ((2.0 * kk - 1.0) * z * p1 - (kk - 1.0) * p0) / kk;
        p0 = p1;
        p1 = p2;
      }
      derivative = n * (z * p1 - p0) / (z * z - 1.0);
      const double step = p1 / derivative;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    points[order - 1 - i] = z;  // ascending
    weights[order - 1 - i] = 2.0 / ((1.0 - z * z) * derivative * derivative);
  }
}

namespace {
void check_axis(const char* axis, double low, double high, std::size_t cells) {
  if (!(std::isfinite(low) && std::isfinite(high) && high > low)) {
    std::ostringstream message;
    message << "grid: " << axis << "_max must exceed " << axis << "_min (got " << axis << "_min = " << low << ", "
            << axis << "_max = " << high << ")";
    throw std::invalid_argument(message.str());
  }
  if (cells < 1) throw std::invalid_argument(std::string("grid: ") + axis + "_cells must be >= 1, got 0");
}

void axis_nodes(double low, double width, std::size_t cells, const std::vector<double>& points,
                const std::vector<double>& weights, std::vector<double>& nodes, std::vector<double>& node_weights) {
  nodes.clear();
  node_weights.clear();
  for (std::size_t c = 0; c < cells; ++c) {
    const double centre = low + (static_cast<double>(c) + 0.5) * width;
    for (std::size_t k = 0; k < points.size(); ++k) {
      nodes.push_back(centre + 0.5 * width * points[k]);
      node_weights.push_back(0.5 * width * weights[k]);
    }
  }
}
}  // namespace

Grid::Grid(const GridSpec& spec) : spec_(spec) {
  check_axis("x", spec.x_min, spec.x_max, spec.x_cells);
  check_axis("v", spec.v_min, spec.v_max, spec.v_cells);
  std::vector<double> points, weights;
  gauss_legendre(spec.order, points, weights);
  dx_ = (spec.x_max - spec.x_min) / static_cast<double>(spec.x_cells);
  dv_ = (spec.v_max - spec.v_min) / static_cast<double>(spec.v_cells);
  inverse_dx_ = 1.0 / dx_;
  inverse_dv_ = 1.0 / dv_;
  axis_nodes(spec.x_min, dx_, spec.x_cells, points, weights, x_, wx_);
  axis_nodes(spec.v_min, dv_, spec.v_cells, points, weights, v_, wv_);
}

std::vector<double> Grid::x_centres() const {
  std::vector<double> out(spec_.x_cells);
  for (std::size_t c = 0; c < out.size(); ++c) out[c] = spec_.x_min + (static_cast<double>(c) + 0.5) * dx_;
  return out;
}

std::vector<double> Grid::v_centres() const {
  std::vector<double> out(spec_.v_cells);
  for (std::size_t c = 0; c < out.size(); ++c) out[c] = spec_.v_min + (static_cast<double>(c) + 0.5) * dv_;
  return out;
}

std::vector<double> Grid::cell_averages(const std::vector<double>& nodes) const {
  const std::size_t n = spec_.order, nv = v_.size();
  std::vector<double> out(spec_.x_cells * spec_.v_cells, 0.0);
  const double area = dx_ * dv_;
  for (std::size_t a = 0; a < x_.size(); ++a)
    for (std::size_t b = 0; b < nv; ++b) out[(b / n) * spec_.x_cells + a / n] += wx_[a] * wv_[b] * nodes[a * nv + b];
  for (double& value : out) value /= area;
  return out;
}

std::vector<double> Grid::x_marginal(const std::vector<double>& nodes) const {
  const std::size_t n = spec_.order, nv = v_.size();
  std::vector<double> out(spec_.x_cells, 0.0);
  for (std::size_t a = 0; a < x_.size(); ++a) {
    double column = 0.0;
    for (std::size_t b = 0; b < nv; ++b) column += wv_[b] * nodes[a * nv + b];
    out[a / n] += wx_[a] * column;
  }
  for (double& value : out) value /= dx_;
  return out;
}

std::vector<double> Grid::v_marginal(const std::vector<double>& nodes) const {
  const std::size_t n = spec_.order, nv = v_.size();
  std::vector<double> out(spec_.v_cells, 0.0);
  for (std::size_t a = 0; a < x_.size(); ++a)
    for (std::size_t b = 0; b < nv; ++b) out[b / n] += wx_[a] * wv_[b] * nodes[a * nv + b];
  for (double& value : out) value /= dv_;
  return out;
}

double Grid::integral(const std::vector<double>& nodes) const {
  const std::size_t nv = v_.size();
  double total = 0.0;
  for (std::size_t a = 0; a < x_.size(); ++a) {
    double column = 0.0;
    for (std::size_t b = 0; b < nv; ++b) column += wv_[b] * nodes[a * nv + b];
    total += wx_[a] * column;
  }
  return total;
}

long Grid::x_cell_of(double x) const noexcept {
  if (!(x >= spec_.x_min && x < spec_.x_max)) return -1;
  return std::min(static_cast<long>((x - spec_.x_min) / dx_), static_cast<long>(spec_.x_cells) - 1);
}

long Grid::v_cell_of(double v) const noexcept {
  if (!(v >= spec_.v_min && v < spec_.v_max)) return -1;
  return std::min(static_cast<long>((v - spec_.v_min) / dv_), static_cast<long>(spec_.v_cells) - 1);
}

double l1_distance(const std::vector<double>& p, const std::vector<double>& q, double width) {
  if (p.size() != q.size()) {
    throw std::invalid_argument("l1_distance: the marginals have different lengths (" + std::to_string(p.size()) +
                                " and " + std::to_string(q.size()) + "); they must be on the same cells");
  }
  if (!(width > 0.0)) throw std::invalid_argument("l1_distance: cell width must be > 0, got " + std::to_string(width));
  double sum = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) sum += std::abs(p[k] - q[k]);
  return sum * width;
}

}  // namespace drillsim::path_integration
