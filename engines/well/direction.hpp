// Wellbore directions as unit tangent vectors and the minimum-curvature arc between two of them.
//
// Frame: x north, y east, z down (true vertical depth). Inclination alpha from the downward vertical,
// azimuth phi clockwise from north: t = (sin a cos p, sin a sin p, cos a). Working with tangent vectors
// rather than angle differences makes every azimuth change wrap correctly (359 deg -> 1 deg is a 2 deg turn)
// and keeps the vertical, where the azimuth is undefined, regular.
#pragma once

#include <array>
#include <cmath>

namespace drillsim::well {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double degree = pi / 180.0;

using Vector3 = std::array<double, 3>;

inline Vector3 tangent(double inclination, double azimuth) noexcept {
  const double s = std::sin(inclination);
  return {s * std::cos(azimuth), s * std::sin(azimuth), std::cos(inclination)};
}

inline double dot(const Vector3& a, const Vector3& b) noexcept { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

inline double norm(const Vector3& a) noexcept { return std::sqrt(dot(a, a)); }

/// Dogleg angle between two unit tangents, 2 asin(|t2 - t1| / 2): accurate for tiny and large angles alike
/// (acos of the dot product loses half the digits near 0).
inline double dogleg(const Vector3& t1, const Vector3& t2) noexcept {
  const Vector3 d{t2[0] - t1[0], t2[1] - t1[1], t2[2] - t1[2]};
  const double chord = norm(d);
  return 2.0 * std::asin(chord > 2.0 ? 1.0 : 0.5 * chord);
}

/// Minimum-curvature ratio factor RF = (2 / beta) tan(beta / 2), its series below 1e-4 rad.
inline double ratio_factor(double beta) noexcept {
  if (beta < 1e-4) return 1.0 + beta * beta / 12.0;
  return 2.0 / beta * std::tan(0.5 * beta);
}

/// Inclination of a unit tangent in [0, pi].
inline double inclination_of(const Vector3& t) noexcept { return std::atan2(std::hypot(t[0], t[1]), t[2]); }

/// Azimuth of a unit tangent in [0, 2 pi); `fallback` when the tangent is vertical (azimuth undefined).
inline double azimuth_of(const Vector3& t, double fallback) noexcept {
  if (std::hypot(t[0], t[1]) < 1e-15) return fallback;
  double a = std::atan2(t[1], t[0]);
  if (a < 0.0) a += 2.0 * pi;
  return a;
}

/// Wraps an azimuth difference into (-pi, pi]: the short way round, across north if need be.
inline double wrap_angle(double d) noexcept {
  d = std::remainder(d, 2.0 * pi);
  return d <= -pi ? d + 2.0 * pi : d;
}

/// Tangent at fraction s in [0, 1] of the circular arc from t1 to t2 with dogleg beta (spherical
/// interpolation: the minimum-curvature path between two stations is exactly this arc).
inline Vector3 arc_tangent(const Vector3& t1, const Vector3& t2, double beta, double s) noexcept {
  if (beta < 1e-12) return t1;
  const double sb = std::sin(beta);
  const double c1 = std::sin((1.0 - s) * beta) / sb, c2 = std::sin(s * beta) / sb;
  Vector3 t{c1 * t1[0] + c2 * t2[0], c1 * t1[1] + c2 * t2[1], c1 * t1[2] + c2 * t2[2]};
  const double n = norm(t);
  return {t[0] / n, t[1] / n, t[2] / n};
}

/// Displacement along a minimum-curvature arc of length `length` from t1 to t2: (L / 2)(t1 + t2) RF.
inline Vector3 arc_displacement(const Vector3& t1, const Vector3& t2, double length) noexcept {
  const double f = 0.5 * length * ratio_factor(dogleg(t1, t2));
  return {f * (t1[0] + t2[0]), f * (t1[1] + t2[1]), f * (t1[2] + t2[2])};
}

}  // namespace drillsim::well
