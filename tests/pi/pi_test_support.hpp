// Systems with known answers for the [pi] tests of the path-integration engine.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numbers>
#include <thread>
#include <vector>

#include "engines/path_integration/path_integrator.hpp"
#include "engines/path_integration/system.hpp"

namespace drillsim::test::pi {

namespace engine = drillsim::path_integration;

/// x'' + 2 xi w x' + w^2 x = f + sqrt(G) xi(t).
class LinearOscillator final : public engine::System {
 public:
  LinearOscillator(double xi, double w, double G, double force = 0.0) : xi_(xi), w_(w), G_(G), force_(force) {}
  void drift(const engine::DriftBlock& b) const override {
    for (std::size_t i = 0; i < b.count; ++i) {
      b.acceleration[i] = force_ - w_ * w_ * b.x[i] - 2.0 * xi_ * w_ * b.v[i];
      if (b.d_dx != nullptr) b.d_dx[i] = -w_ * w_;
      if (b.d_dv != nullptr) b.d_dv[i] = -2.0 * xi_ * w_;
    }
  }
  double noise_intensity() const override { return G_; }

  /// Deterministic response from (x0, v0) at t = 0 (free vibration about the static offset f / w^2).
  void mean(double x0, double v0, double t, double& x, double& v) const {
    const double offset = force_ / (w_ * w_), wd = w_ * std::sqrt(1.0 - xi_ * xi_), s = xi_ * w_;
    const double a = x0 - offset, b = (v0 + s * a) / wd;
    const double e = std::exp(-s * t), c = std::cos(wd * t), n = std::sin(wd * t);
    x = offset + e * (a * c + b * n);
    v = e * (-s * (a * c + b * n) + (-a * wd * n + b * wd * c));
  }

 private:
  double xi_, w_, G_, force_;
};

/// Duffing oscillator x'' + c x' + k x + eps x^3 = sqrt(G) xi(t) (m = 1). Stationary density (shared notes):
/// p ~ exp(-(c / (pi S0)) (v^2 / 2 + k x^2 / 2 + eps x^4 / 4)) with pi S0 = G / 2.
class Duffing final : public engine::System {
 public:
  Duffing(double c, double k, double eps, double G) : c_(c), k_(k), eps_(eps), G_(G) {}
  void drift(const engine::DriftBlock& b) const override {
    for (std::size_t i = 0; i < b.count; ++i) {
      const double x = b.x[i];
      b.acceleration[i] = -c_ * b.v[i] - k_ * x - eps_ * x * x * x;
      if (b.d_dx != nullptr) b.d_dx[i] = -k_ - 3.0 * eps_ * x * x;
      if (b.d_dv != nullptr) b.d_dv[i] = -c_;
    }
  }
  double noise_intensity() const override { return G_; }
  /// Unnormalised stationary density.
  double stationary(double x, double v) const {
    const double beta = 2.0 * c_ / G_;  // c / (pi S0)
    return std::exp(-beta * (0.5 * v * v + 0.5 * k_ * x * x + 0.25 * eps_ * x * x * x * x));
  }

 private:
  double c_, k_, eps_, G_;
};

/// x'' = a + sqrt(G) xi(t): constant deterministic acceleration, so the velocity is a Brownian motion with drift.
class ConstantAcceleration final : public engine::System {
 public:
  ConstantAcceleration(double a, double G) : a_(a), G_(G) {}
  void drift(const engine::DriftBlock& b) const override {
    for (std::size_t i = 0; i < b.count; ++i) {
      b.acceleration[i] = a_;
      if (b.d_dx != nullptr) b.d_dx[i] = 0.0;
      if (b.d_dv != nullptr) b.d_dv[i] = 0.0;
    }
  }
  double noise_intensity() const override { return G_; }

 private:
  double a_, G_;
};

/// The slip stage of the seed's chapter-4 base case (eq 4.22, docs/stick-slip.md section 2):
/// x'' + c x' + x = f2 + f0 sin(omega_1 t) + W(t), with the stick line at omega~ (entered at omega~ - e~) and the
/// leave point x0 = f1 - c omega~ (eq 4.23).
struct BaseCase {
  static constexpr double c = 0.344977, f1 = 2.736729, f2 = 2.269598, f0 = 0.294906, omega_1 = 1.2;
  static constexpr double stick_speed = 0.4, tolerance = 0.003, S0 = 2e-4;
  static constexpr double leave_x = f1 - c * stick_speed;          // 2.598738
  static constexpr double leave_time = 3.570113 / omega_1;         // harmonic phase at leave / omega_1
  static constexpr double slip_duration = 3.796053;                // docs/stick-slip.md section 4
  static double G() { return 2.0 * 3.14159265358979323846 * S0; }  // eq 4.35
  static engine::StickLine stick_line() {
    engine::StickLine line;
    line.velocity = stick_speed;
    line.entry_velocity = stick_speed - tolerance;
    line.release_position = leave_x;
    return line;
  }
};

class BaseCaseSlip final : public engine::System {
 public:
  /// With `back_rotation`, the drift above the stick speed is that of a bit overtaking the ground: the kinetic
  /// friction f_k = 1.089973 reverses (eq 4.8's sgn). The slip law is then linear only below the line, as with
  /// the real Coulomb law, and the engine must take the linear kernel from that region.
  explicit BaseCaseSlip(bool back_rotation = false) : back_rotation_(back_rotation) {}
  void drift(const engine::DriftBlock& b) const override {
    const double force = BaseCase::f2 + BaseCase::f0 * std::sin(BaseCase::omega_1 * b.time);
    for (std::size_t i = 0; i < b.count; ++i) {
      const double reversal = back_rotation_ && b.v[i] > BaseCase::stick_speed ? -2.0 * 1.089973 : 0.0;
      b.acceleration[i] = force + reversal - b.x[i] - BaseCase::c * b.v[i];
      if (b.d_dx != nullptr) b.d_dx[i] = -1.0;
      if (b.d_dv != nullptr) b.d_dv[i] = -BaseCase::c;
    }
  }
  double noise_intensity() const override { return BaseCase::G(); }

 private:
  bool back_rotation_;
};

/// A ParallelFor on `threads` std::threads, splitting [0, count) into contiguous chunks.
inline engine::ParallelFor thread_for(std::size_t threads) {
  return [threads](std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) {
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t) {
      const std::size_t begin = count * t / threads, end = count * (t + 1) / threads;
      if (begin < end) pool.emplace_back([&body, begin, end] { body(begin, end); });
    }
    for (std::thread& thread : pool) thread.join();
  };
}

/// Standard normal CDF.
inline double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// x'' = a0 + a1 t + sqrt(G) xi: a drift that changes along the step, so the mean path of the speed is curved.
class RampAcceleration final : public engine::System {
 public:
  RampAcceleration(double a0, double a1, double G) : a0_(a0), a1_(a1), G_(G) {}
  void drift(const engine::DriftBlock& b) const override {
    for (std::size_t i = 0; i < b.count; ++i) {
      b.acceleration[i] = a0_ + a1_ * b.time;
      if (b.d_dx != nullptr) b.d_dx[i] = 0.0;
      if (b.d_dv != nullptr) b.d_dv[i] = 0.0;
    }
  }
  double noise_intensity() const override { return G_; }

 private:
  double a0_, a1_, G_;
};

/// Independent reference: P(max over [0, tau] of v >= 0), v(0) = -d0, dv = (a0 + a1 t) dt + sqrt(G) dB, by a 1-D
/// path integration of the speed alone with `substeps` exact Gaussian transitions, the frozen-drift bridge
/// exp(-2 d0 d1 / (G h)) in each (its curvature error is O(h) per unit time, 1/n of a single step's) and the
/// trapezoidal rule on `nodes` speeds below the line.
inline double ramp_first_passage(double a0, double a1, double G, double tau, double d0, std::size_t substeps,
                                 std::size_t nodes) {
  const double h = tau / static_cast<double>(substeps), s = std::sqrt(G * h);
  const double low = -d0 + std::min(0.0, a0 * tau + 0.5 * a1 * tau * tau) - 10.0 * std::sqrt(G * tau);
  const double dv = -low / static_cast<double>(nodes);
  std::vector<double> p(nodes, 0.0), next(nodes);
  double hit = 0.0;
  // The first substep from the point start, analytically: density of v(h) times the survival factor.
  auto transition = [&](double from, double to, double drift) {
    const double z = (to - from - drift) / s;
    return std::exp(-0.5 * z * z) / (s * std::sqrt(2.0 * std::numbers::pi));
  };
  for (std::size_t k = 0; k < substeps; ++k) {
    const double t = static_cast<double>(k) * h, drift = a0 * h + a1 * (t * h + 0.5 * h * h);
    std::fill(next.begin(), next.end(), 0.0);
    auto scatter = [&](double from, double mass) {
      double kept = 0.0;
      // Only the nodes within 12 sigma of the transition's mean (beyond, q < e^-72).
      const double centre = (from + drift - low) / dv - 0.5, reach = 12.0 * s / dv;
      const auto first = static_cast<std::size_t>(std::clamp(centre - reach, 0.0, static_cast<double>(nodes)));
      const auto last = static_cast<std::size_t>(std::clamp(centre + reach + 1.0, 0.0, static_cast<double>(nodes)));
      for (std::size_t i = first; i < last; ++i) {
        const double to = low + (static_cast<double>(i) + 0.5) * dv;  // cell centres below the line at 0
        const double q = transition(from, to, drift) * dv * (1.0 - std::exp(-2.0 * from * to / (G * h)));
        next[i] += mass * q;
        kept += q;
      }
      hit += mass * (1.0 - kept);  // crossed and returned, or above the line at the substep's end
    };
    if (k == 0) {
      scatter(-d0, 1.0);
    } else {
      for (std::size_t j = 0; j < nodes; ++j)
        if (p[j] > 1e-300) scatter(low + (static_cast<double>(j) + 0.5) * dv, p[j]);
    }
    p.swap(next);
  }
  return hit;
}

}  // namespace drillsim::test::pi
