#include "reflected_kernel.hpp"

#include <cmath>
#include <numbers>

namespace drillsim::path_integration {

namespace {

double normal_below(double a) { return 0.5 * std::erfc(-a / std::numbers::sqrt2); }

/// e^{q^2 / 2} Phi(-q) for any q, as exp(log_factor) times the rest, so that a caller can add its own exponent
/// before exponentiating: returns the multiplier and sets `log_factor`.
double scaled_upper_tail(double q, double& log_factor) {
  if (q >= 0.0) {
    log_factor = 0.0;
    return 0.5 * erfc_scaled(q / std::numbers::sqrt2);
  }
  log_factor = 0.5 * q * q;
  return normal_below(-q);
}

}  // namespace

double erfc_scaled(double y) {
  if (y < 25.0) return std::exp(y * y) * std::erfc(y);
  const double r = 1.0 / (y * y);
  return (1.0 - 0.5 * r + 0.75 * r * r) / (y * std::sqrt(std::numbers::pi));
}

bool reflected_step_valid(const ReflectedStep& r) {
  return std::isfinite(r.start) && std::isfinite(r.drift) && std::isfinite(r.sigma) && std::isfinite(r.pause) &&
         r.start >= 0.0 && r.sigma > 0.0 && r.pause >= 0.0 && r.pause < 1.0;
}

// The touched paths' end density (docs/path-integration.md 6.2, derived and checked against 2,000,000 draws of
// the Monte Carlo's map in tests/pi/reflection_drift_reference.py), with c = 1 + kappa, beta = m (1 - kappa) / c,
// z = (s0 + y + beta) / sigma, phi the N(0, sigma^2) density:
//     touched(y) = (2 / c) E(y) - (2 beta / (c sigma^2)) C(y) Phi(-z),    E(y) = e^{-2 m s0 / sigma^2} phi(y + s0 - m),
// and the untouched ones end with phi(y - s0 - m) - E(y) (the reflection principle; the drift's likelihood ratio
// cancels in the bridge). Relative to the free kernel phi(y - s0 - m): E / free = e^{-2 s0 y / sigma^2} and
// C Phi(-z) / free = sigma sqrt(2 pi) e^{-2 s0 y / sigma^2} e^{z^2 / 2} Phi(-z), so reflected / free =
// 1 + e^{-2 s0 y / sigma^2} [(2 / c - 1) - (2 beta / (c sigma)) sqrt(2 pi) e^{z^2 / 2} Phi(-z)]. With kappa = 0 this
// is the exact
// transition of the reflected Brownian motion with drift (seed eq 4.22 with the drift frozen over the step),
// phi(y - s0 - m) + e^{-2 mu s0 / G} phi(y + s0 - m) - (2 mu / G) e^{2 mu y / G} Phi(-(y + s0 + m) / sigma).
double reflected_correction(const ReflectedStep& r, double y, double log_free) {
  const double s2 = r.sigma * r.sigma;
  const double c = 1.0 + r.pause;
  const double beta = r.drift * (1.0 - r.pause) / c;
  const double z = (r.start + y + beta) / r.sigma;
  double log_factor = 0.0;
  const double tail = scaled_upper_tail(z, log_factor);
  const double kept = (1.0 - r.pause) / c;
  const double pushed = 2.0 * beta / (c * r.sigma) * std::sqrt(2.0 * std::numbers::pi) * tail;
  const double touched = log_free - 2.0 * r.start * y / s2;
  return kept * std::exp(touched) - pushed * std::exp(touched + log_factor);
}

namespace {

/// e^{-2 m s0 / s^2} Phi((m - s0) / s) without overflow: for w = (s0 - m) / s >= 0 the product with e^{-w^2 / 2}
/// is e^{-(s0 + m)^2 / (2 s^2)}; for w < 0, m > s0 >= 0 and the exponential is at most 1.
double image_share(const ReflectedStep& r) {
  const double s = r.sigma, mean = r.start + r.drift, w = (r.start - r.drift) / s;
  return w >= 0.0 ? std::exp(-0.5 * (mean / s) * (mean / s)) * 0.5 * erfc_scaled(w / std::numbers::sqrt2)
                  : std::exp(-2.0 * r.drift * r.start / (s * s)) * normal_below(-w);
}

}  // namespace

double reflected_touch_probability(const ReflectedStep& r) {
  return normal_below(-(r.start + r.drift) / r.sigma) + image_share(r);
}

// The clipped share, touched - (2 / c) A + ((1 - kappa) / c) (A - B) with touched = Phi(-(s0 + m) / sigma) + A (the
// first passage), A = e^{-2 m s0 / sigma^2} Phi((m - s0) / sigma), B = e^{-(s0 + m)^2 / (2 sigma^2)} e^{p^2 / 2}
// Phi(-p), p = (s0 + beta) / sigma (docs/path-integration.md 6.2), each written so that nothing overflows.
double reflected_clipped_share(const ReflectedStep& r) {
  const double s = r.sigma, c = 1.0 + r.pause;
  const double beta = r.drift * (1.0 - r.pause) / c;
  const double mean = r.start + r.drift;
  const double A = image_share(r);
  double log_factor = 0.0;
  const double tail = scaled_upper_tail((r.start + beta) / s, log_factor);
  const double B = std::exp(log_factor - 0.5 * (mean / s) * (mean / s)) * tail;
  return normal_below(-mean / s) + A - 2.0 / c * A + (1.0 - r.pause) / c * (A - B);
}

}  // namespace drillsim::path_integration
