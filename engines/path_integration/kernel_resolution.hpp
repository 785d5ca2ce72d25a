// Whether one path-integration step's transition kernel is resolved by the grid (docs/path-integration.md,
// section 8.1). With white noise of intensity G into the velocity, a step of tau spreads x only through the
// velocity it integrates: for the drift linearised as v' = -a_x x - a_v v the kernel's covariance solves
// S' = A S + S A^T + diag(0, G) from S(0) = 0, and to leading order S_xx = G tau^3 / 3, S_vv = G tau (the x-width
// grows as tau^1.5, the v-width as tau^0.5: at short steps x is the axis that falls between the nodes).
// The new density at a node is a Gauss-Legendre sum over the sources of a Gaussian of sd sigma_x; by Poisson
// summation the sum over nodes of spacing h of such a Gaussian differs from its integral by the aliasing term
// 2 exp(-2 pi^2 (sigma_x / h)^2) (relative, first harmonic). The measured errors follow it: the ratio
// r = sigma_x / h (h the widest node gap) below `refuse_ratio` gives errors of percents, and between that and
// `warn_ratio` errors well above the step's own O(tau) bias are likely.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace drillsim::path_integration {

/// Measured on the Duffing benchmark (docs/path-integration.md 8.1, E[x^2]'s relative error, whose step bias is
/// +4.7e-4 at tau = 0.2 s): +6.4e-2 at r = 0.31, +1.0e-2 at 0.40, +6.1e-3 at 0.43, +1.6e-3 at 0.52, +7.2e-4 at
/// 0.60, +5.3e-4 at 0.69, +4.7e-4 at 0.78; the cable mass example: +6.9e-2 at r = 0.34.
/// r below refuse_ratio: refused (errors of 0.5 % and more; aliasing term 3.7e-2).
inline constexpr double refuse_ratio = 0.45;
/// r below warn_ratio: a warning (errors of 1e-4 to 5e-3 are likely; aliasing term 1.6e-3 at 0.6).
inline constexpr double warn_ratio = 0.6;

struct KernelResolution {
  std::string axis = "x";                     // the axis the kernel is measured on, for describe()
  std::string leading = "sqrt(G tau^3 / 3)";  // the kernel's sd to leading order in tau, for describe()
  double sigma_x = 0.0;                       // sd of the step's kernel on `axis`, in its units
  double spacing = 0.0;                       // the widest gap between x nodes
  double cell = 0.0;                          // the x cell size
  double ratio = 0.0;                         // sigma_x / spacing
  double aliasing = 0.0;                      // 2 exp(-2 pi^2 ratio^2)
  double tau_needed = 0.0;                    // the shortest step with ratio >= warn_ratio on this grid (leading order)
  std::size_t cells_needed = 0;  // the fewest x cells with ratio >= warn_ratio at this step (on the same range)
};

/// The x-kernel's sd of a step tau for v' = -a_x x - a_v v + sqrt(G) xi (RK4 of the covariance equation, 64 sub-steps),
/// against the grid's x nodes `x_nodes` (order Gauss points per cell, cells of `cell`), x range `x_range`.
KernelResolution x_kernel_resolution(double G, double tau, double a_x, double a_v, const std::vector<double>& x_nodes,
                                     std::size_t order, double cell, double x_range);

/// The same rule for the 1-D first-order engine (first_order.hpp): one step of w' = -a w + sqrt(G) xi spreads w
/// with the variance G (1 - exp(-2 a tau)) / (2 a) (G tau at a = 0), against the widest gap of `order`
/// Gauss-Legendre nodes per cell of `cell` (inside a cell and across a cell boundary), range `range`. The sum over
/// the sources is a Gauss-Legendre sum of a Gaussian of that sd, so the same aliasing term and thresholds apply.
/// `decay_rate` a is the linear part's (damping over inertia): the friction law's slope is left out.
KernelResolution rate_kernel_resolution(double G, double tau, double decay_rate, std::size_t order, double cell,
                                        double range);

/// The partial step an output instant `time` needs when the steps of `tau` start at `start` + k tau: its time
/// after the last step start before it, 0 when it is on the step grid (within 1e-9 tau). Its kernel is narrower
/// than a full step's (~ tau^1.5 in x), so it is held to the same rule; sub-stepping it would only narrow it more.
double partial_step(double time, double start, double tau);

/// One sentence for `check`: the kernel width, the cell size and the step or cell count that would satisfy it.
std::string describe(const KernelResolution& r, const std::string& tau_key, const std::string& cells_key);

}  // namespace drillsim::path_integration
