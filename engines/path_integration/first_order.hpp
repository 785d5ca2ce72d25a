// Path integration of a scalar first-order Markov process, the one-dimensional sibling of path_integrator.hpp:
//     w' = a(w) + sqrt(G) xi(t),    E[xi(t) xi(t + s)] = delta(s)
// (the friction equation J w' = T0 - c w - F_N r mu(|w|) sgn(w) + xi of docs/benchmarks.md, with a = F / J and
// G = 2 pi S0 / J^2). The density is carried at the Gauss-Legendre nodes of equal cells (gauss_legendre() of
// grid.hpp, seed section 4.5.2), and one step of length tau maps it by
//     p'(y_i) = sum_j W_j p(y_j) q(y_i | y_j) / Z_j                                      (seed eqs 4.24-4.29)
// with q the short-time Gaussian: mean by RK4 of the drift, variance by s' = 2 a'(m) s + G along the mean path,
// truncated at `truncation` sd, and Z_j its quadrature over the grid, so every step conserves probability. For an
// autonomous drift the step is one sparse matrix; the stationary density is its fixed point, solved directly
// (sparse LU with the normalisation sum W p = 1 in place of one equation) instead of by stepping.
//
// A drift that jumps (a friction law's sgn at u = 0) should have the jump on a cell boundary (`break_point`), so
// that each side's Gauss-Legendre rule integrates a smooth piece of the kinked density.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace drillsim::path_integration {

/// A block of states: the drift a(w) and its slope da/dw (the slope away from any jump; null when not needed).
struct ScalarDriftBlock {
  std::size_t count = 0;
  const double* w = nullptr;
  double* drift = nullptr;
  double* slope = nullptr;
};

class ScalarSystem {
 public:
  ScalarSystem() = default;
  ScalarSystem(const ScalarSystem&) = delete;
  ScalarSystem& operator=(const ScalarSystem&) = delete;
  virtual ~ScalarSystem() = default;
  /// May throw std::runtime_error.
  virtual void drift(const ScalarDriftBlock& block) const = 0;
  /// G: the variance of the increment of w per unit time.
  [[nodiscard]] virtual double noise_intensity() const = 0;
};

struct ScalarGridSpec {
  double low = -1.0, high = 1.0;  // the grid's range; (high - low) / cells must put break_point on a cell boundary
  std::size_t cells = 100;
  std::size_t order = 4;     // Gauss-Legendre nodes per cell (1..8)
  double break_point = 0.0;  // the jump of the drift (P(w < break_point) is reported), NaN: none
};

struct ScalarOptions {
  double truncation = 6.0;       // sd of the kernel kept (the rest, below 2e-9 of a source, is renormalised)
  std::size_t rk4_substeps = 8;  // RK4 sub-steps of the mean and variance per step
};

struct ScalarStationary {
  std::vector<double> nodes, weights, density;  // the density at the nodes, integrating to 1 with the weights
  double mean = 0.0, second_moment = 0.0;
  double below_break = std::numeric_limits<double>::quiet_NaN();  // P(w < break_point)
  double edge_density = 0.0;    // max of the density at the two outermost nodes over its peak (range check)
  double sigma_per_node = 0.0;  // smallest kernel sd over the node spacing (resolution check: >= 1 wanted)
  double residual = 0.0;        // max |p - step(p)| / max p of the solved density
  std::size_t nonzeros = 0;     // of the step matrix
};

/// Throws std::invalid_argument for a bad grid (empty range, break_point off a cell boundary, order outside 1..8)
/// or tau <= 0, std::runtime_error if the system throws or the solve fails.
ScalarStationary stationary_first_order(const ScalarSystem& system, const ScalarGridSpec& grid, double tau,
                                        const ScalarOptions& options = {});

}  // namespace drillsim::path_integration
