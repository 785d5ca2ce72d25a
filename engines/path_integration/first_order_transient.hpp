// Transient path integration of a scalar first-order Markov process with a stick point, the 1-D sibling of the
// chapter-4 stick line (path_integrator.hpp, seed section 4.5, Figs 4.4, 4.5):
//     w' = a(w) + sqrt(G) xi(t)   in slip,         w = w_s (held)   in stick,
// where w_s is the ground speed of a friction contact (u = w - w_s = 0). Slip ends when |u| falls to the law's
// tolerance e (seed eq 4.10) if the contact can hold the DOF there (|r| <= F_N r mu_s, eq 4.21: `holds`); the
// probability that does so is held on the stick point as a point mass and does not diffuse (the static friction
// takes up the noise, as in eq 4.22 where W(t) acts in slip only). Where the contact cannot hold (|r| above the
// capacity), paths pass through u = 0 and the stuck mass, if any, is released at once in the direction of r
// (eq 4.23: it slips on from u = 0 with the kinetic friction at 0+).
//
// One step of tau maps the density at the Gauss-Legendre nodes of equal cells (first_order.hpp) and the stuck
// mass by the short-time Gaussian of every source (scalar_transition.hpp, seed eqs 4.24-4.29). With a holding
// contact a source on one side of the band never reaches the other side: its kernel's exact tail beyond the band
// edge w_s +- e goes onto the stick point (seed Fig 4.5's drag, in one dimension), and of the part that ends on
// its own side the Brownian-bridge share exp(-2 d0 d1 / (G tau)) crossed the edge inside the step and is moved
// there too (d0, d1 the start's and the end's distance to the edge: path_integrator.hpp's bridge_crossings with
// the drift frozen). The part of the kernel beyond the grid's ends is its exact tail (outflow); what stays on the
// grid is normalised to the rest, so density + stick + outflow = 1 to round-off at every step.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "first_order.hpp"

namespace drillsim::path_integration {

/// The stick point of a friction contact on the one rate w.
struct StickPoint {
  double velocity = 0.0;      // w_s, the ground speed (on a cell boundary of the grid: the drift jumps there)
  double tolerance = 0.0;     // e: slip ends at |w - w_s| <= e (eq 4.10)
  bool holds = true;          // |r| <= the static capacity at u = 0 (eq 4.21); the drift is autonomous, so it is fixed
  int release_direction = 0;  // sgn r: where stuck mass slips when the contact cannot hold it (+1, -1)
};

struct ScalarTransientReport {
  double time = 0.0;
  double density_mass = 0.0;  // integral of the grid density
  double stick_mass = 0.0;    // held on the stick point
  double outflow = 0.0;       // left the grid, cumulative
  double unresolved = 0.0;    // the part of outflow whose kernel fell between the nodes (none with the rule kept)
  double mean = 0.0, second_moment = 0.0;  // E[w], E[w^2] of everything in the domain (stuck mass at w_s), / mass
  double below_stick = 0.0;                // P(w < w_s - e) of the slipping part (NaN without a stick point)
  double sigma_per_node = 0.0;             // smallest kernel sd of the last step over the widest node gap
};

class ScalarTransient {
 public:
  /// The system must outlive the integrator. Throws std::invalid_argument for a bad grid (first_order.hpp's
  /// rules; without a stick point break_point is only reported), a stick point off a cell boundary, a negative
  /// tolerance or a holding contact without a release direction.
  ScalarTransient(const ScalarSystem& system, const ScalarGridSpec& grid, std::optional<StickPoint> stick,
                  ScalarOptions options = {});

  /// N(mean, sd^2) at time 0: a density at the nodes (sd > 0, normalised by the quadrature, at least one node
  /// spacing wide) or a point mass (sd = 0; held on the stick point if mean is within its band and it holds).
  /// Throws std::invalid_argument for a start outside the grid or narrower than the nodes.
  void start_gaussian(double mean, double sd);

  /// Advances by tau > 0. Throws std::invalid_argument when a kernel is narrower than the resolution rule
  /// (kernel_resolution.hpp: refuse_ratio) allows, std::runtime_error if the system throws.
  ScalarTransientReport step(double tau);

  [[nodiscard]] ScalarTransientReport report() const;
  [[nodiscard]] const std::vector<double>& nodes() const noexcept { return nodes_; }
  [[nodiscard]] const std::vector<double>& weights() const noexcept { return weights_; }
  [[nodiscard]] const std::vector<double>& density() const noexcept { return density_; }

 private:
  struct Point {
    double w = 0.0, mass = 0.0;
  };
  const ScalarSystem* system_;
  ScalarGridSpec spec_;
  std::optional<StickPoint> stick_;
  ScalarOptions options_;
  std::vector<double> nodes_, weights_, density_;
  std::vector<Point> points_;  // point masses in slip (a point start)
  double stuck_ = 0.0, outflow_ = 0.0, unresolved_ = 0.0, time_ = 0.0, spacing_ = 0.0, sigma_per_node_ = 0.0;
};

}  // namespace drillsim::path_integration
