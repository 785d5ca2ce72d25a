// The (x, v) grid of a path integration: equal rectangular cells, each with a tensor product of
// Gauss-Legendre points (seed section 4.5.2: "Gauss-Legendre quadrature technique with four Gauss points").
//
// The density is carried at the Gauss points ("nodes") of every cell; the quadrature weight of node (A, B) is
// wx[A] * wv[B], so a density p integrates to sum_A sum_B wx[A] wv[B] p(A, B). Nodes are numbered per axis:
// node A of the x axis lies in cell A / order at Gauss point A % order. Node arrays are x-major
// (index A * v_nodes + B) so that a column of constant x is contiguous.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace drillsim::path_integration {

struct GridSpec {
  double x_min = 0.0, x_max = 1.0;
  std::size_t x_cells = 1;
  double v_min = 0.0, v_max = 1.0;
  std::size_t v_cells = 1;
  std::size_t order = 4;  // Gauss-Legendre points per cell and axis (1..8)
};

/// Gauss-Legendre points and weights on [-1, 1] (Newton iteration on P_n, accurate to round-off).
void gauss_legendre(std::size_t order, std::vector<double>& points, std::vector<double>& weights);

class Grid {
 public:
  /// Throws std::invalid_argument naming the field for an empty or reversed range, zero cells or bad order.
  explicit Grid(const GridSpec& spec);

  [[nodiscard]] const GridSpec& spec() const noexcept { return spec_; }
  [[nodiscard]] std::size_t order() const noexcept { return spec_.order; }
  [[nodiscard]] double dx() const noexcept { return dx_; }
  [[nodiscard]] double dv() const noexcept { return dv_; }
  [[nodiscard]] std::size_t x_nodes() const noexcept { return x_.size(); }
  [[nodiscard]] std::size_t v_nodes() const noexcept { return v_.size(); }
  [[nodiscard]] std::size_t node_count() const noexcept { return x_.size() * v_.size(); }
  [[nodiscard]] const std::vector<double>& x() const noexcept { return x_; }
  [[nodiscard]] const std::vector<double>& v() const noexcept { return v_; }
  [[nodiscard]] const std::vector<double>& wx() const noexcept { return wx_; }
  [[nodiscard]] const std::vector<double>& wv() const noexcept { return wv_; }
  [[nodiscard]] std::size_t index(std::size_t a, std::size_t b) const noexcept { return a * v_.size() + b; }

  /// Cell centres of each axis (for output coordinates).
  [[nodiscard]] std::vector<double> x_centres() const;
  [[nodiscard]] std::vector<double> v_centres() const;

  /// First x node with x >= value (x_nodes() if none), and likewise for v (std::lower_bound).
  [[nodiscard]] std::size_t first_x_node_at_or_above(double value) const noexcept {
    return count_below<false>(x_, spec_.x_min, inverse_dx_, value);
  }
  [[nodiscard]] std::size_t first_v_node_at_or_above(double value) const noexcept {
    return count_below<false>(v_, spec_.v_min, inverse_dv_, value);
  }
  /// First v node with v > value (std::upper_bound).
  [[nodiscard]] std::size_t first_v_node_above(double value) const noexcept {
    return count_below<true>(v_, spec_.v_min, inverse_dv_, value);
  }

  /// Cell averages of a node field: out has v_cells x x_cells entries, row-major (v-major), i.e. shape
  /// {v_cells, x_cells} as the result arrays use.
  [[nodiscard]] std::vector<double> cell_averages(const std::vector<double>& nodes) const;
  /// Probability per x cell divided by dx (a piecewise constant marginal density of x), and per v cell / dv.
  [[nodiscard]] std::vector<double> x_marginal(const std::vector<double>& nodes) const;
  [[nodiscard]] std::vector<double> v_marginal(const std::vector<double>& nodes) const;
  /// Integral of a node field.
  [[nodiscard]] double integral(const std::vector<double>& nodes) const;
  /// Cell index of a position on an axis, or -1 outside [min, max).
  [[nodiscard]] long x_cell_of(double x) const noexcept;
  [[nodiscard]] long v_cell_of(double v) const noexcept;

 private:
  /// lower_bound (strict = false) or upper_bound (strict = true) without a search: Gauss nodes lie strictly
  /// inside their cells, so counting the nodes below the value in its computed cell is exact even when rounding
  /// puts a value on a cell boundary into the neighbouring cell.
  template <bool strict>
  std::size_t count_below(const std::vector<double>& nodes, double low, double inverse_width,
                          double value) const noexcept {
    const std::size_t n = nodes.size(), order = spec_.order;
    if (strict ? !(value >= nodes.front()) : !(value > nodes.front())) return 0;
    if (strict ? value >= nodes.back() : value > nodes.back()) return n;
    const double cell = (value - low) * inverse_width;  // > 0 here
    const std::size_t c = std::min(n / order - 1, static_cast<std::size_t>(cell));
    const std::size_t base = c * order;
    std::size_t k = base;
    for (std::size_t i = 0; i < order; ++i) k += strict ? (nodes[base + i] <= value) : (nodes[base + i] < value);
    return k;
  }

  GridSpec spec_;
  double dx_, dv_, inverse_dx_, inverse_dv_;
  std::vector<double> x_, v_, wx_, wv_;
};

/// L1 distance sum_k |p_k - q_k| * width of two piecewise constant densities on the same cells (each entry a
/// density, i.e. probability / width). For two probability densities it lies in [0, 2]. Throws
/// std::invalid_argument if the sizes differ or width <= 0.
double l1_distance(const std::vector<double>& p, const std::vector<double>& q, double width);

}  // namespace drillsim::path_integration
