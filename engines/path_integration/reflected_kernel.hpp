// The slip speed's transition reflected at the stick line where the rock cannot hold the bit, with the speed's
// drift and the reversed friction's pause (seed eqs 4.8, 4.21, 4.22; docs/path-integration.md 6.2, 6.4). In the
// distance y = v_line - v >= 0 to the line, over one step: a Brownian motion from s0 with the drift's share m of
// the mean end (mean end s0 + m) and the end's standard deviation sigma, reflected at y = 0, each touched path
// pushed back by L ending at y = s + L - kappa L (kappa = mu / b, the pause), clipped at the line.
#pragma once

namespace drillsim::path_integration {

/// exp(y^2) erfc(y) for y >= 0 without overflow (the asymptotic series beyond y = 25, relative error < 1e-8).
double erfc_scaled(double y);

struct ReflectedStep {
  double start = 0.0;  // s0 >= 0: the source's distance to the line
  double drift = 0.0;  // m: the mean end is s0 + m (m > 0: the drift carries away from the line)
  double sigma = 0.0;  // the end's standard deviation (the speed's marginal, not a column's conditional one)
  double pause = 0.0;  // kappa in [0, 1): 0 is the pure reflection (b -> infinity)
};

/// The formula holds (finite inputs, s0 >= 0, sigma > 0, 0 <= kappa < 1). Outside it the engine falls back to
/// the mirror image about the line and counts the fallback.
[[nodiscard]] bool reflected_step_valid(const ReflectedStep& r);

/// The reflected transition relative to the free one. In 1-D the reflected end density at y >= 0 is
/// free(y) (1 + D(y)) with
///     D(y) = e^{-2 s0 y / sigma^2} [k - (2 beta / ((1 + kappa) sigma)) sqrt(2 pi) e^{z^2 / 2} Phi(-z)],
/// k = (1 - kappa) / (1 + kappa), beta = m (1 - kappa) / (1 + kappa), z = (s0 + y + beta) / sigma; for m = 0,
/// free(y) D(y) = k free(-y), the kept mirror image. Returns D(y) e^{log_free} (log_free: the log of the free
/// kernel's value at y), in log space so that no factor overflows. The engine multiplies each 2-D column's free
/// kernel by 1 + D of the speed's marginal: the columns then integrate over x to the marginal's exact reflected
/// transition, and no value is negative (1 + D >= 0 as a ratio of densities).
[[nodiscard]] double reflected_correction(const ReflectedStep& r, double y, double log_free);

/// Probability that the free path touches the line within the step (the first passage of the drifted Brownian
/// motion): Phi(-(s0 + m) / sigma) + e^{-2 m s0 / sigma^2} Phi((m - s0) / sigma).
[[nodiscard]] double reflected_touch_probability(const ReflectedStep& r);

/// Probability that ends on the line (the paths whose pause outlasts their push), of the 1-D step.
[[nodiscard]] double reflected_clipped_share(const ReflectedStep& r);

}  // namespace drillsim::path_integration
