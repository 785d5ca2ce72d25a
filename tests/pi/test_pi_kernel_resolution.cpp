// [pi] The kernel-resolution rule of one path-integration step (engines/path_integration/kernel_resolution.hpp,
// docs/path-integration.md 8.1): the x-kernel's variance against G tau^3 / 3 (no drift: RK4 of a polynomial is
// exact) and against the matrix exponential (Van Loan) with a drift, the node gap of 4 Gauss points, and the step
// and cell count it proposes actually satisfying the rule.
#include <catch2/catch.hpp>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "engines/path_integration/grid.hpp"
#include "engines/path_integration/kernel_resolution.hpp"

namespace {

namespace pi = drillsim::path_integration;

pi::Grid duffing_grid(std::size_t x_cells) {
  pi::GridSpec spec;
  spec.x_min = -2.5, spec.x_max = 2.5, spec.x_cells = x_cells;
  spec.v_min = -4.2, spec.v_max = 4.2, spec.v_cells = 40;
  spec.order = 4;
  return pi::Grid(spec);
}

}  // namespace

TEST_CASE("kernel resolution: sigma_x of a step and the widest node gap", "[pi]") {
  const pi::Grid grid = duffing_grid(40);
  const double G = 2.0 * 3.141592653589793 * 0.08, tau = 0.1;
  const pi::KernelResolution free = pi::x_kernel_resolution(G, tau, 0.0, 0.0, grid.x(), 4, grid.dx(), 5.0);
  CHECK(free.sigma_x == Approx(std::sqrt(G * tau * tau * tau / 3.0)).epsilon(1e-12));
  // 4 Gauss-Legendre points: the widest gap is between +-0.339981 of the half cell, 0.339981 of a cell.
  CHECK(free.spacing == Approx(0.3399810435848563 * 0.125).epsilon(1e-9));
  CHECK(free.ratio < pi::refuse_ratio);  // the Duffing benchmark at tau = 0.1 s: +6.4 %, refused

  // With the drift x'' + 0.5 x' + x: S(tau) = int_0^tau e^{As} B B^T e^{A^T s} ds by Van Loan's block exponential.
  const pi::KernelResolution drift = pi::x_kernel_resolution(G, 0.2, 1.0, 0.5, grid.x(), 4, grid.dx(), 5.0);
  Eigen::Matrix4d block = Eigen::Matrix4d::Zero();
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -1.0, -0.5;
  block.topLeftCorner<2, 2>() = -A;
  block(1, 3) = G;
  block.bottomRightCorner<2, 2>() = A.transpose();
  const Eigen::Matrix4d F = (block * 0.2).exp();
  const Eigen::Matrix2d S = F.bottomRightCorner<2, 2>().transpose() * F.topRightCorner<2, 2>();
  CHECK(drift.sigma_x * drift.sigma_x == Approx(S(0, 0)).epsilon(1e-9));
  CHECK(drift.ratio > pi::warn_ratio);  // the shipped benchmark: tau = 0.2 s on 40 cells
}

TEST_CASE("kernel resolution: the proposed step and cell count satisfy the rule", "[pi]") {
  const double G = 2.0 * 3.141592653589793 * 0.08;
  const pi::Grid coarse = duffing_grid(40);
  const pi::KernelResolution bad = pi::x_kernel_resolution(G, 0.1, 0.0, 0.0, coarse.x(), 4, coarse.dx(), 5.0);
  const pi::KernelResolution longer =
      pi::x_kernel_resolution(G, bad.tau_needed * (1.0 + 1e-9), 0.0, 0.0, coarse.x(), 4, coarse.dx(), 5.0);
  CHECK(longer.ratio >= pi::warn_ratio);
  const pi::Grid fine = duffing_grid(bad.cells_needed);
  const pi::KernelResolution finer = pi::x_kernel_resolution(G, 0.1, 0.0, 0.0, fine.x(), 4, fine.dx(), 5.0);
  CHECK(finer.ratio >= pi::warn_ratio);
  const pi::Grid one_less = duffing_grid(bad.cells_needed - 1);
  CHECK(pi::x_kernel_resolution(G, 0.1, 0.0, 0.0, one_less.x(), 4, one_less.dx(), 5.0).ratio < pi::warn_ratio);
  CHECK(pi::describe(bad, "tau", "x_cells").find("x_cells of at least " + std::to_string(bad.cells_needed)) !=
        std::string::npos);
}
