// The stick-slip severity index (max - min) / (2 mean) of the bit speed per cycle (issue 17, item 5), against
// closed forms: a steady sinusoid and a periodic stick / half-sine slip history.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "drillsim/stick_slip.hpp"

namespace {
constexpr double severity_pi = 3.14159265358979323846;
}

TEST_CASE("severity of omega0 + a sin(w t) without stick is a / omega0", "[post][severity]") {
  // Whole periods sampled finely: no leave, so the index of the whole history. Trapezoid mean over whole
  // periods is exact for a sine; max and min are hit to O(dt^2).
  const double omega0 = 12.0, a = 3.0, w = 2.0 * severity_pi / 1.5;
  std::vector<double> t, v;
  std::vector<std::uint8_t> stick;
  for (int k = 0; k <= 6000; ++k) {
    t.push_back(k * 4.5 / 6000.0);
    v.push_back(omega0 + a * std::sin(w * t.back()));
    stick.push_back(0);
  }
  const auto s = drillsim::stick_slip::severity_index(t.data(), v.data(), stick.data(), t.size());
  CHECK(s.cycles == 0);
  CHECK(s.index == Approx(a / omega0).epsilon(1e-6));
}

TEST_CASE("severity of a stick / half-sine slip cycle is pi T / (4 T_slip)", "[post][severity]") {
  // Period T: stick (speed 0) for T - Ts, then slip A sin(pi (t - t_leave) / Ts). Per cycle max = A, min = 0,
  // mean = 2 A Ts / (pi T): SSI = A / (2 mean) = pi T / (4 Ts), whatever A. Five periods, four complete cycles.
  const double T = 2.0, Ts = 0.8, A = 7.0;
  std::vector<double> t, v;
  std::vector<std::uint8_t> stick;
  const int per_period = 4000;
  for (int k = 0; k <= 5 * per_period; ++k) {
    const double time = k * T / per_period, phase = std::fmod(time, T);
    const bool slipping = phase > T - Ts;
    t.push_back(time);
    v.push_back(slipping ? A * std::sin(severity_pi * (phase - (T - Ts)) / Ts) : 0.0);
    stick.push_back(slipping ? 0 : 1);
  }
  const auto s = drillsim::stick_slip::severity_index(t.data(), v.data(), stick.data(), t.size());
  CHECK(s.cycles == 4);
  CHECK(s.index == Approx(severity_pi * T / (4.0 * Ts)).epsilon(1e-5));  // 1.9635; sampling error O(1e-7)
}

TEST_CASE("severity is undefined for a non-positive mean speed or too short a history", "[post][severity]") {
  const std::vector<double> t = {0.0, 1.0, 2.0}, v = {-1.0, 0.0, -1.0};
  const std::vector<std::uint8_t> stick = {0, 0, 0};
  CHECK(std::isnan(drillsim::stick_slip::severity_index(t.data(), v.data(), stick.data(), 3).index));
  CHECK(std::isnan(drillsim::stick_slip::severity_index(t.data(), v.data(), stick.data(), 1).index));
}

TEST_CASE("severity of a prescribed a + b sin(w t) sampled at its peaks is b / a to round-off", "[post][severity]") {
  // The independent reference of the per-sample index the ch4 Monte Carlo computes point by point: 8 nodes per
  // period put the maximum a + b and the minimum a - b on nodes, and the trapezoid rule sums a sine over whole
  // periods to zero, so (max - min) / (2 mean) = 2 b / (2 a) = b / a exactly, up to round-off.
  const double a = 2.5, b = 0.75, period = 3.0;
  std::vector<double> t, v;
  std::vector<std::uint8_t> stick;
  drillsim::stick_slip::SeverityAccumulator accumulator;
  for (int k = 0; k <= 8 * 40; ++k) {
    t.push_back(k * period / 8.0);
    v.push_back(a + b * std::sin(2.0 * severity_pi * t.back() / period));
    stick.push_back(0);
    accumulator.add(t.back(), v.back(), false);
  }
  const auto direct = drillsim::stick_slip::severity_index(t.data(), v.data(), stick.data(), t.size());
  CHECK(direct.index == Approx(b / a).epsilon(1e-13));
  CHECK(accumulator.result().index == direct.index);  // one definition: the same bits
  CHECK(accumulator.result().cycles == 0);
}

TEST_CASE("the point-by-point severity accumulator gives severity_index's bits on stick-slip histories",
          "[post][severity]") {
  // Periodic stick / slip with a cycle-to-cycle varying slip amplitude, a history starting in slip, and one
  // whose second cycle has a non-positive mean (undefined): accumulator and array function agree exactly.
  for (int variant = 0; variant < 3; ++variant) {
    std::vector<double> t, v;
    std::vector<std::uint8_t> stick;
    drillsim::stick_slip::SeverityAccumulator accumulator;
    const double T = 2.0, Ts = 0.8;
    for (int k = 0; k <= 5 * 1000 + 300; ++k) {
      const double time = k * T / 1000.0 + (variant == 1 ? 1.5 : 0.0), phase = std::fmod(time, T);
      const bool slipping = phase > T - Ts;
      const int cycle = static_cast<int>(time / T);
      double amplitude = 7.0 + cycle;
      if (variant == 2 && cycle == 2) amplitude = -3.0;
      t.push_back(time);
      v.push_back(slipping ? amplitude * std::sin(severity_pi * (phase - (T - Ts)) / Ts) : 0.0);
      stick.push_back(slipping ? 0 : 1);
      accumulator.add(t.back(), v.back(), !slipping);
    }
    const auto direct = drillsim::stick_slip::severity_index(t.data(), v.data(), stick.data(), t.size());
    const auto online = accumulator.result();
    CHECK(online.cycles == direct.cycles);
    if (variant == 2) {
      CHECK(std::isnan(direct.index));
      CHECK(std::isnan(online.index));
    } else {
      CHECK(direct.cycles >= 4);
      CHECK(online.index == direct.index);
    }
  }
}

TEST_CASE("the block severity accumulator gives each sample SeverityAccumulator's bits", "[post][severity]") {
  // Six samples observed at common instants, as the ch4 Monte Carlo does: periodic stick-slip with phase
  // offsets (some start in slip), one with an undefined (negative-mean) cycle, one always slipping (no leave,
  // the whole-history index) and one always stuck (mean 0: undefined). Speeds are reference - v in slip.
  const std::size_t n = 6;
  const double reference = 9.0, T = 2.0, Ts = 0.8;
  drillsim::stick_slip::SeverityBlock block(n);
  std::vector<drillsim::stick_slip::SeverityAccumulator> single(n);
  std::vector<double> v(n);
  std::vector<std::uint8_t> stuck(n);
  for (int k = 0; k <= 5 * 1000 + 300; ++k) {
    const double time = k * T / 1000.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double shifted = time + 0.37 * static_cast<double>(i), phase = std::fmod(shifted, T);
      const int cycle = static_cast<int>(shifted / T);
      bool slipping = phase > T - Ts;
      double speed = (7.0 + cycle) * std::sin(severity_pi * (phase - (T - Ts)) / Ts);
      if (i == 3 && cycle == 2) speed = -3.0 * std::sin(severity_pi * (phase - (T - Ts)) / Ts);
      if (i == 4) slipping = true, speed = 5.0 + std::sin(3.0 * time);
      if (i == 5) slipping = false;
      stuck[i] = slipping ? 0 : 1;
      v[i] = slipping ? reference - speed : 0.25 * static_cast<double>(k % 7);  // v in stick is not read
      single[i].add(time, slipping ? reference - v[i] : 0.0, !slipping);
    }
    block.add(time, reference, v.data(), stuck.data());
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto expected = single[i].result(), got = block.result(i);
    CHECK(got.cycles == expected.cycles);
    if (i == 3 || i == 5) {
      CHECK(std::isnan(expected.index));
      CHECK(std::isnan(got.index));
    } else {
      CHECK(std::isfinite(expected.index));
      CHECK(std::memcmp(&got.index, &expected.index, sizeof(double)) == 0);  // the same bits
    }
  }
  CHECK(single[0].result().cycles >= 4);
  CHECK(single[4].result().cycles == 0);
}
