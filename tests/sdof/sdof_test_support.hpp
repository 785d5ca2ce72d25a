// The seed's chapter-4 base case as plugins, and an independent RK4 integration of the same stick-slip model
// (docs/stick-slip.md) with events located by bisection, for the [sdof] tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engines/stick_slip/sdof_system.hpp"
#include "support/plugin_fixture.hpp"

namespace drillsim::test::sdof {

inline constexpr double two_pi = 6.283185307179586476925286766559;
/// The text's J and K (section 4.6) and omega~ = 0.4 in revolutions per unit t~.
inline constexpr double text_inertia = 137.689, text_stiffness = 1349.2;
inline double text_omega_n() { return std::sqrt(text_stiffness / text_inertia); }
inline double rpm_for(double omega_tilde, double omega_n) { return omega_tilde * 60.0 * omega_n; }
/// e = 0.003 in dimensionless speed, as rad/s.
inline double tolerance_rad_s(double e, double omega_n) { return e * two_pi * omega_n; }

struct Components {
  std::shared_ptr<ElementModel> model;
  std::shared_ptr<BitRockLaw> bit;
  std::shared_ptr<FrictionLaw> friction;
  std::unique_ptr<drillsim::sdof::SdofSystem> system;
};

/// Base case; `model`/`bit`/`friction` override individual parameters.
inline Components base_case(std::map<std::string, Value> model = {}, std::map<std::string, Value> bit = {},
                            std::map<std::string, Value> friction = {}) {
  const double omega_n = text_omega_n();
  std::map<std::string, Value> m{{"inertia", text_inertia},
                                 {"stiffness", text_stiffness},
                                 {"weight_on_bit", 2.0e5},
                                 {"top_speed_rpm", rpm_for(0.4, omega_n)}};
  for (auto& [k, v] : model) m[k] = v;
  std::map<std::string, Value> b{{"harmonic_frequency", std::string("revolution_rate")}};
  for (auto& [k, v] : bit) b[k] = v;
  std::map<std::string, Value> f{{"stick_tolerance", tolerance_rad_s(0.003, omega_n)}};
  for (auto& [k, v] : friction) f[k] = v;
  Components c;
  c.model = make_plugin<ElementModel>("sdof_torsional", m);
  c.bit = make_plugin<BitRockLaw>("harmonic_cutting", b);
  c.friction = make_plugin<FrictionLaw>(friction.count("plugin") ? "exponential" : "coulomb", f);
  c.system = std::make_unique<drillsim::sdof::SdofSystem>(*c.model, *c.bit, *c.friction,
                                                          std::numeric_limits<double>::quiet_NaN());
  return c;
}

/// Transition found by the reference integrator.
struct Event {
  double time;
  double x;
  bool entering;
};

/// RK4 with step h for the Coulomb stick-slip model written out from docs/stick-slip.md (independent of the
/// solver's code): slip v' = f_a + f0 sin(w1 t) + d f_k - c v - x; stick x' = w; leave at x + c w - f_a = f_s;
/// enter when |w - v| falls to e (after exceeding it), if |x + c w - f_a| <= f_s. Events by bisection on the
/// RK4 step length to 1e-14.
struct Rk4Reference {
  double c, w, f_a, f_s, f_k, f0, w1, e;

  void rhs(double t, double x, double v, int d, double& dx, double& dv) const {
    dx = v;
    dv = f_a + f0 * std::sin(w1 * t) + d * f_k - c * v - x;
  }
  void step(double t, double& x, double& v, int d, double h) const {
    double k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
    rhs(t, x, v, d, k1x, k1v);
    rhs(t + h / 2, x + h / 2 * k1x, v + h / 2 * k1v, d, k2x, k2v);
    rhs(t + h / 2, x + h / 2 * k2x, v + h / 2 * k2v, d, k3x, k3v);
    rhs(t + h, x + h * k3x, v + h * k3v, d, k4x, k4v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }

  /// Events from a leave at (t, x0) until t_end (the bit starts slipping forward, d = +1).
  std::vector<Event> run(double t, double t_end, double h) const {
    std::vector<Event> events;
    double x = f_a + f_s - c * w, v = w;
    bool sticking = false, armed = false;
    while (t < t_end) {
      if (sticking) {
        const double t_leave = t + (f_a + f_s - c * w - x) / w;  // stick is x' = w exactly
        x = f_a + f_s - c * w;
        t = t_leave;
        v = w;
        sticking = false;
        armed = false;
        events.push_back({t, x, false});
        continue;
      }
      double xn = x, vn = v;
      step(t, xn, vn, 1, h);
      if (armed && w - vn <= e) {
        double lo = 0.0, hi = h;
        while (hi - lo > 1e-14) {
          const double mid = 0.5 * (lo + hi);
          double xm = x, vm = v;
          step(t, xm, vm, 1, mid);
          (w - vm <= e ? hi : lo) = mid;
        }
        step(t, x, v, 1, hi);
        t += hi;
        if (std::abs(x + c * w - f_a) <= f_s) {
          events.push_back({t, x, true});
          sticking = true;
          v = w;
        }
        continue;
      }
      if (w - vn > e) armed = true;
      t += h;
      x = xn;
      v = vn;
    }
    return events;
  }
};

inline Rk4Reference reference_for(const drillsim::sdof::SdofSystem& s) {
  return {s.c, s.stick_speed, s.f_a, s.f_s, s.f_k0, s.f0, s.omega_1, s.tolerance};
}

}  // namespace drillsim::test::sdof
