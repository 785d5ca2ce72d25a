// Path integration of a 2-D (x, x') Markov process (seed section 4.5.2, eqs 4.24-4.29, Fig 4.5).
//
// One step maps the density p at the Gauss nodes of the grid to
//     p'(y_i) = sum_j m_j q(y_i | s_j) / Z_j,
// where the sources s_j are the grid nodes (mass m_j = w_j p(s_j), the Gauss-Legendre quadrature of
// eq 4.25) and any point masses (a point start, mass released from the stick line). q is the Gaussian
// transition density (eqs 4.27-4.29) truncated at Mahalanobis radius `truncation` (the seed's +-4 sigma),
// and Z_j is its quadrature over everything the source can reach: the grid nodes below the stick line,
// the part above the line (an exact Gaussian tail per x node, dragged parallel to v onto the line, Fig 4.5)
// and the part leaving the grid. Dividing by Z_j makes the discrete step conserve probability exactly
// (density + line + stick + outflow = 1 to round-off), whatever the quadrature error of the kernel.
//
// Locality: a source only reaches the nodes inside its truncation ellipse, so the step costs
// O(active sources x ellipse nodes) instead of all pairs; nodes outside every ellipse stay exactly zero,
// so only the support of the density is ever visited. A linear system's kernel (mean map and covariance) is
// computed once per step for all sources. Work is split into a fixed number of units whose partial results
// are summed in unit order, so results are bit-identical for any thread count.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "grid.hpp"
#include "system.hpp"
#include "transition.hpp"

namespace drillsim::path_integration {

/// Runs body(begin, end) over sub-ranges of [0, count), possibly concurrently (StudyContext::parallel_for).
using ParallelFor = std::function<void(std::size_t, const std::function<void(std::size_t, std::size_t)>&)>;
/// body(0, count) on the calling thread.
ParallelFor serial_for();

struct Options {
  double truncation = 4.0;                   // Mahalanobis radius of the transition kernel (seed: +-4 sigma)
  std::size_t rk4_substeps = 8;              // RK4 sub-steps of the mean (and linearised covariance) per PI step
  Linearity linearity = Linearity::unknown;  // overrides System::linearity() unless unknown
  std::size_t work_units = 16;               // fixed partition of the sources (results do not depend on threads)
  /// windowed: only the nodes inside each source's truncation ellipse, the linear kernel shared by all sources.
  /// all_pairs: the straightforward implementation of the same method (every source against every node, the
  /// transition recomputed per source), for cross-checks and the benchmark's baseline.
  enum class Kernel { windowed, all_pairs } kernel = Kernel::windowed;
  /// Truncating a Gaussian at Mahalanobis radius R and renormalising shrinks its covariance by the factor
  /// 1 - delta, delta = R^2 e^{-R^2/2} / (2 (1 - e^{-R^2/2})) (0.27 % at R = 4). With moment matching the
  /// kernel's covariance is widened by 1 / (1 - delta) first, so the truncated kernel has the exact covariance.
  bool moment_matched = true;
  /// Stick-line crossings inside a step: a path from a source below the entry velocity v_e (distance
  /// d0 = v_e - v_s > 0) to a node below it (d1 = v_e - v > 0) touched the line in between with the Brownian-bridge
  /// probability exp(-2 d0 d1 / (G tau)) (the drift drops out of a bridge); that share of the transition is moved
  /// onto the line at the node's x. Off: only probability above v_e at the step's end reaches the line (seed
  /// Fig 4.5), which misses the paths that cross and return, an error of order sqrt(tau).
  bool bridge_crossings = false;
  /// With bridge_crossings: the bridge follows the curvature of the noise-free mean path. Over a step the drift
  /// changes along the path (at the end of the chapter-4 slip stage by 0.1-0.2 per step of 0.316), so the path
  /// conditioned on its end values bulges off the chord by delta = m_v(tau/2) - (v_s + m_v(tau)) / 2 at the
  /// step's middle (a Brownian motion with a time-varying deterministic drift: the bridge is the Brownian bridge
  /// plus the mean path's deviation from its chord). The crossing probability is then that of two Brownian
  /// bridges of tau/2 joined at the midpoint value, N((v_s + v) / 2 + delta, G tau / 4), integrated in closed
  /// form (docs/path-integration.md 2.1). Off: the frozen-drift bridge exp(-2 d0 d1 / (G tau)) (delta = 0).
  bool bridge_curvature = true;
  /// Where the line cannot hold the bit (x >= StickLine::release_position: the required friction exceeds the
  /// static capacity, seed eq 4.21), a path that reaches the line does not stick: it slips through into back
  /// rotation, where the friction reverses (eq 4.8, sgn(u)) and pushes it back below the line at once (a drift of
  /// about f_k + (r - f_k) > f_s, against a noise of G). On: such a column's probability above the line is
  /// reflected about it (the method of images: the kernel's value at the mirrored speed is added to each node
  /// below the line) and its bridge share stays where it is, so the path continues in slip from where it is at
  /// the step's end. Off (the seed's Fig 4.5 drag): it is dragged onto the line and re-released from the stick
  /// speed at the next step, which holds it at u = 0 for the rest of the step (docs/path-integration.md 6.1).
  bool reflect_unheld = false;
  /// With reflect_unheld: the pause that a finite reversed friction costs at the line (docs/path-integration.md
  /// 2.2 and 6.2, seed eqs 4.8, 4.21). Returns kappa = mu / b at a column's x and the step's end time: mu the drift
  /// of the slip speed s = v_s - v at s = 0+ (away from the line), b > 0 its drift at s = 0- (back, the reversed
  /// friction). A path pushed back by L spends L / b below the line without its forward drift, so its end is
  /// s + L - kappa L, clipped at the line (the Monte Carlo solver's reflect_at_zero). For the method of images
  /// this keeps (1 - kappa) / (1 + kappa) of the mirror image and puts the rest, 2 kappa / (1 + kappa) of the
  /// kernel's part above the line, onto the line (it slips on from there). Empty, or NaN where b <= 0: the pure
  /// reflection (the limit b -> infinity).
  std::function<double(double x, double time)> reflection_pause;
  /// With reflect_unheld: the reflected kernel takes the speed's drift over the step into account (the exact
  /// transition of the drifted Brownian motion reflected at the line, with the pause; docs/path-integration.md
  /// 6.4, seed eqs 4.8, 4.21, 4.22). Off: the mirror image about the line (exact only without drift).
  bool reflection_drift = true;
};

/// The four grid bounds probability can leave through.
enum class Bound : std::size_t { x_min = 0, x_max = 1, v_min = 2, v_max = 3 };
inline constexpr std::size_t bound_count = 4;
inline constexpr const char* bound_names[bound_count] = {"x_min", "x_max", "v_min", "v_max"};

/// The covariance factor 1 - delta of a 2-D Gaussian truncated at Mahalanobis radius R (see Options).
double truncated_variance_factor(double radius);

/// A point mass that starts its transition `delay` after the beginning of the next step.
struct PointSource {
  double x = 0.0, v = 0.0, mass = 0.0, delay = 0.0;
};

/// Probability stuck on the stick line at position x. It moves with the line and is released when it reaches
/// `release` (NaN: the stick line's release_position), e.g. a per-sample threshold of a random static friction.
struct StuckMass {
  double x = 0.0, mass = 0.0;
  double release = std::numeric_limits<double>::quiet_NaN();
};

struct StepReport {
  double time = 0.0;
  double density_mass = 0.0;                  // integral of the grid density
  double line_mass = 0.0;                     // point masses about to slip (released from the line, or a point start)
  double stick_mass = 0.0;                    // stuck on the line
  double outflow = 0.0;                       // left the grid, cumulative
  double outflow_by_bound[bound_count] = {};  // the part of it that left through each bound (Bound order)
  double unresolved = 0.0;  // the part of it whose kernel fell between the nodes (no node in its ellipse)
  double total = 0.0;       // sum of the four
  double step_error = 0.0;  // |total after - total before| of this step
  std::size_t sources = 0;  // sources the step integrated
  bool linear = false;      // the exact linear kernel was used
  /// Resolution of the (linear) kernel: sigma_x and the conditional sigma_v|x over the largest node spacing.
  /// Below ~1 the Gaussian falls between nodes and the quadrature is poor (NaN for a nonlinear step).
  double sigma_x_per_node = 0.0, sigma_v_per_node = 0.0;
};

class PathIntegrator {
 public:
  /// The system and grid must outlive the integrator. Throws std::invalid_argument for a stick line outside
  /// the grid's v range or a non-positive noise intensity.
  PathIntegrator(const System& system, const Grid& grid, std::optional<StickLine> stick, Options options = {},
                 ParallelFor parallel = serial_for());

  /// A unit point mass at (x, v) at time t (on the stick line, at its velocity, if v >= its entry velocity).
  void start_point(double x, double v, double t);
  /// A Gaussian N(mean_x, std_x) spread along the stick line at time t (seed eq 4.23, Fig 4.4): point masses
  /// at the grid's x nodes with weights w_A N(x_A), normalised to 1. std_x = 0 is the point start.
  /// Throws std::invalid_argument if there is no stick line, std_x < 0, the spread is narrower than the node
  /// spacing, or +-truncation std_x leaves the grid.
  void start_on_line(double mean_x, double std_x, double t);
  /// Probability stuck on the stick line (masses normalised to 1), e.g. the starting field one marked interval
  /// before it leaves stick. Throws without a stick line or with no positive mass.
  void start_stuck(std::vector<StuckMass> stuck, double t);
  /// A density given at the nodes (x-major), normalised to probability 1. Throws if it integrates to <= 0.
  void start_density(const std::vector<double>& nodes, double t);

  /// Point masses (and stuck masses) at time t, e.g. another integrator's state_as_points() from a finer grid:
  /// each point then transitions from its own position, so nothing is interpolated between the grids. `outflow`
  /// is the probability that has already left (it stays counted). Throws if a mass is negative or not finite.
  void start_points(std::vector<PointSource> points, std::vector<StuckMass> stuck, double t, double outflow);
  /// The state as point masses: each grid node's probability w_a w_b p at its node, the line's point masses
  /// (their delays, which are only set inside a step, are 0 between steps). Stuck masses: stuck().
  [[nodiscard]] std::vector<PointSource> state_as_points() const;

  /// Advances by tau > 0 and reports the probability balance after the step.
  StepReport step(double tau);

  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] const Grid& grid() const noexcept { return *grid_; }
  [[nodiscard]] const std::optional<StickLine>& stick_line() const noexcept { return stick_; }
  [[nodiscard]] const std::vector<double>& density() const noexcept { return density_; }
  [[nodiscard]] const std::vector<PointSource>& line_sources() const noexcept { return points_; }
  [[nodiscard]] const std::vector<StuckMass>& stuck() const noexcept { return stuck_; }
  [[nodiscard]] double outflow() const noexcept { return outflow_; }
  /// Cumulative outflow through one bound.
  [[nodiscard]] double outflow(Bound bound) const noexcept {
    return outflow_by_bound_[static_cast<std::size_t>(bound)];
  }
  [[nodiscard]] StepReport balance() const;

  /// Mean and covariance of the grid density alone, normalised by its own mass.
  [[nodiscard]] Gaussian density_moments() const;
  /// Mean and covariance of everything still in the domain: density, line masses and stuck masses (on the line).
  [[nodiscard]] Gaussian total_moments() const;

  /// Probability on the stick line: stuck mass plus point masses sitting on the line about to slip.
  [[nodiscard]] double line_total() const;
  /// Cell-averaged density of the slipping part, shape {v_cells, x_cells} row-major (v-major): the grid
  /// density plus point masses off the line, binned. Normalised by all probability, so it integrates to
  /// 1 - line_total() - outflow().
  [[nodiscard]] std::vector<double> density_map() const;
  /// Probability on the stick line (stuck and about to slip) per x cell, divided by dx.
  [[nodiscard]] std::vector<double> line_marginal() const;
  /// Marginal density of x per cell of everything in the domain (slipping + on the line), and of v of the
  /// slipping part only (the line is a point mass at the stick velocity, left out).
  /// Reflected (source, column) pairs where the drift-aware kernel's formula did not hold (Options::
  /// reflection_drift: a pause kappa >= 1 or a non-finite input) and the mirror image was used, cumulative.
  [[nodiscard]] std::size_t reflection_fallbacks() const noexcept { return reflection_fallbacks_; }

  [[nodiscard]] std::vector<double> x_marginal() const;
  [[nodiscard]] std::vector<double> v_marginal() const;

 private:
  struct Source;
  void transitions(const std::vector<Source>& sources, double tau, std::vector<Gaussian>& out) const;
  /// The noise-free mean speed of each source half-way through its transition (Options::bridge_curvature).
  void midpoint_speeds(const std::vector<Source>& sources, double tau, std::vector<double>& out) const;
  [[nodiscard]] bool linear_now(double t, double tau) const;
  [[nodiscard]] double v_top() const noexcept;
  [[nodiscard]] bool on_line(const PointSource& p) const noexcept;

  const System* system_;
  const Grid* grid_;
  std::optional<StickLine> stick_;
  Options options_;
  ParallelFor parallel_;
  double time_ = 0.0;
  std::vector<double> density_;
  std::vector<PointSource> points_;
  std::vector<StuckMass> stuck_;
  double outflow_ = 0.0;
  double outflow_by_bound_[bound_count] = {};
  double unresolved_ = 0.0;
  std::size_t reflection_fallbacks_ = 0;
  mutable std::optional<LinearFit> fit_;
};

}  // namespace drillsim::path_integration
