// Stick/slip state machine: see drillsim/stick_slip.hpp for the phases and the transition rules.
#include "drillsim/stick_slip.hpp"

#include <algorithm>
#include <cstring>
#include <drillsim/random_block.hpp>

namespace drillsim::stick_slip {

double refine_crossing(double g0, double g1, double dg0, double dg1, double fraction) noexcept {
  if (!(g0 > 0.0 && g1 <= 0.0)) return fraction;
  const auto value = [&](double t) { return hermite(g0, dg0, g1, dg1, 1.0, t); };
  const auto slope = [&](double t) {
    const double t2 = t * t;
    return (6.0 * t2 - 6.0 * t) * g0 + (3.0 * t2 - 4.0 * t + 1.0) * dg0 + (6.0 * t - 6.0 * t2) * g1 +
           (3.0 * t2 - 2.0 * t) * dg1;
  };
  double lo = 0.0, hi = 1.0, t = std::clamp(fraction, 0.0, 1.0);
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double g = value(t);
    if (g > 0.0)
      lo = t;
    else
      hi = t;
    const double d = slope(t);
    double next = d != 0.0 ? t - g / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // keep the bracket
    if (std::abs(next - t) < 1e-15) return next;
    t = next;
  }
  return t;
}

double hermite(double x0, double v0, double x1, double v1, double h, double fraction) noexcept {
  const double t = fraction, t2 = t * t, t3 = t2 * t;
  return (2.0 * t3 - 3.0 * t2 + 1.0) * x0 + (t3 - 2.0 * t2 + t) * h * v0 + (3.0 * t2 - 2.0 * t3) * x1 +
         (t3 - t2) * h * v1;
}

ContactBlock::ContactBlock(std::size_t samples, double tolerance, std::size_t log_capacity, LogGrowth growth)
    : tolerance_(tolerance),
      capacity_(log_capacity),
      growth_(growth),
      sticking_(samples, 0),
      armed_(samples, 0),
      direction_(samples, 1),
      counts_(samples, 0),
      times_(samples * log_capacity, not_available),
      positions_(samples * log_capacity, not_available),
      kinds_(samples * log_capacity, 0) {}

void ContactBlock::start_in_stick(std::size_t i) noexcept {
  sticking_[i] = 1;
  armed_[i] = 0;
  direction_[i] = 1;
}

void ContactBlock::start_in_slip(std::size_t i, int direction, bool armed) noexcept {
  sticking_[i] = 0;
  armed_[i] = armed ? 1 : 0;
  direction_[i] = direction < 0 ? -1 : 1;
}

void ContactBlock::leave_stick(std::size_t i, double time, double position, int direction) {
  sticking_[i] = 0;
  armed_[i] = 0;
  direction_[i] = direction < 0 ? -1 : 1;
  log(i, time, position, Transition::leave_stick);
}

void ContactBlock::enter_stick(std::size_t i, double time, double position) {
  sticking_[i] = 1;
  armed_[i] = 0;
  log(i, time, position, Transition::enter_stick);
}

void ContactBlock::reverse(std::size_t i) noexcept {
  direction_[i] = static_cast<std::int8_t>(-direction_[i]);
  armed_[i] = 0;
}

std::size_t ContactBlock::logged(std::size_t i) const noexcept { return std::min(counts_[i], capacity_); }

void ContactBlock::grow() {
  const std::size_t samples = size(), wider = std::max<std::size_t>(2 * capacity_, 16);
  std::vector<double> times(samples * wider, not_available), positions(samples * wider, not_available);
  std::vector<std::int8_t> kinds(samples * wider, 0);
  for (std::size_t s = 0; s < samples; ++s) {
    const std::size_t n = logged(s);
    std::copy_n(times_.data() + s * capacity_, n, times.data() + s * wider);
    std::copy_n(positions_.data() + s * capacity_, n, positions.data() + s * wider);
    std::copy_n(kinds_.data() + s * capacity_, n, kinds.data() + s * wider);
  }
  times_ = std::move(times);
  positions_ = std::move(positions);
  kinds_ = std::move(kinds);
  capacity_ = wider;
}

void ContactBlock::log(std::size_t i, double time, double position, Transition kind) {
  if (counts_[i] >= capacity_ && growth_ == LogGrowth::grow) grow();
  const std::size_t k = counts_[i]++;
  if (k >= capacity_) return;
  times_[i * capacity_ + k] = time;
  positions_[i * capacity_ + k] = position;
  kinds_[i * capacity_ + k] = static_cast<std::int8_t>(kind);
}

namespace {
/// Stick time inside [a, b] of a sample whose phase starts as `sticking` at `begin`.
double stick_time_within(const double* times, const std::int8_t* kinds, std::size_t n, bool sticking, double begin,
                         double a, double b) noexcept {
  double total = 0.0, since = begin;
  const auto add = [&](double until) {
    const double lo = std::max(since, a), hi = std::min(until, b);
    if (hi > lo) total += hi - lo;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const bool entering = kinds[k] == static_cast<std::int8_t>(Transition::enter_stick);
    if (sticking && !entering) add(times[k]);
    sticking = entering;
    since = times[k];
  }
  if (sticking) add(b);
  return total;
}
}  // namespace

CycleSummary summarize_cycles(const double* times, const std::int8_t* kinds, std::size_t n, bool initially_sticking,
                              double begin, double end) noexcept {
  CycleSummary out;
  const auto is_leave = [&](std::size_t k) { return kinds[k] == static_cast<std::int8_t>(Transition::leave_stick); };
  double last_leave = not_available, second_leave = not_available;
  for (std::size_t k = 0; k < n; ++k) {
    if (is_leave(k)) {
      ++out.leaves;
      if (out.leaves == 1) out.first_leave = times[k];
      if (std::isfinite(out.first_entry) && !std::isfinite(second_leave)) second_leave = times[k];
      last_leave = times[k];
    } else {
      ++out.entries;
      if (std::isfinite(out.first_leave) && !std::isfinite(out.first_entry)) out.first_entry = times[k];
    }
  }
  if (std::isfinite(out.first_entry)) out.first_slip_duration = out.first_entry - out.first_leave;
  if (std::isfinite(second_leave)) {
    out.first_period = second_leave - out.first_leave;
    out.first_stick_duration = second_leave - out.first_entry;
  }
  out.stick_time = stick_time_within(times, kinds, n, initially_sticking, begin, begin, end);
  if (out.leaves >= 2) {
    out.complete_cycles = out.leaves - 1;
    const double span = last_leave - out.first_leave;
    out.mean_period = span / static_cast<double>(out.complete_cycles);
    out.stick_ratio = stick_time_within(times, kinds, n, initially_sticking, begin, out.first_leave, last_leave) / span;
  } else {
    out.stick_ratio = end > begin ? out.stick_time / (end - begin) : not_available;
  }
  return out;
}

/// (max - min) / (2 mean) over [first_time, last_time], the mean by the trapezoid rule in time.
double SeverityAccumulator::Window::index(double last_time) const noexcept {
  if (!(last_time > first_time)) return not_available;
  const double mean = integral / (last_time - first_time);
  return mean > 0.0 ? (highest - lowest) / (2.0 * mean) : not_available;
}

void SeverityAccumulator::close_cycle(double time, double speed) noexcept {
  if (in_cycle_ && !undefined_) {
    const double cycle = cycle_.index(time);
    if (std::isfinite(cycle)) {
      sum_ += cycle;
      ++cycles_;
    } else {
      undefined_ = true;  // a cycle whose mean speed is not positive: the index is undefined
    }
  }
  cycle_.start(time, speed);
  in_cycle_ = true;
}

Severity SeverityAccumulator::result() const noexcept {
  Severity out;
  if (points_ < 2) return out;
  out.cycles = cycles_;
  if (undefined_) return out;
  out.index = cycles_ > 0 ? sum_ / static_cast<double>(cycles_) : whole_.index(last_time_);
  return out;
}

Severity severity_index(const double* times, const double* speeds, const std::uint8_t* sticking,
                        std::size_t n) noexcept {
  SeverityAccumulator accumulator;
  for (std::size_t k = 0; k < n; ++k) accumulator.add(times[k], speeds[k], sticking[k] != 0);
  return accumulator.result();
}

namespace {  // SeverityBlock's per-step loop, one copy per instruction set, picked by active_simd_level()

/// The block's arrays for one observation (structure of arrays over `count` samples).
struct SeverityLanes {
  std::size_t count = 0;
  double reference = 0.0, span = 0.0;  // the speed is reference - velocity in slip; span: time since the last point
  const std::uint8_t* sticking = nullptr;
  const double* velocity = nullptr;
  double *whole_lowest = nullptr, *whole_highest = nullptr, *whole_integral = nullptr;
  double *cycle_lowest = nullptr, *cycle_highest = nullptr, *cycle_integral = nullptr;
  double* last_speed = nullptr;
};

#define DRILLSIM_ISA_KERNELS "severity_kernels.inc"
#include <drillsim/isa_copies.inc>

void extend_windows(const SeverityLanes& s) noexcept { DRILLSIM_ISA_DISPATCH(extend_windows, s); }

}  // namespace

SeverityBlock::SeverityBlock(std::size_t count)
    : count_(count),
      whole_lowest_(count),
      whole_highest_(count),
      whole_integral_(count),
      cycle_first_time_(count),
      cycle_lowest_(count),
      cycle_highest_(count),
      cycle_integral_(count),
      last_speed_(count),
      sum_(count),
      cycles_(count),
      last_sticking_(count),
      in_cycle_(count),
      undefined_(count) {}

void SeverityBlock::add(double time, double reference, const double* velocity, const std::uint8_t* sticking) noexcept {
  const std::size_t n = count_;
  if (points_ == 0) {
    first_time_ = time;
    for (std::size_t i = 0; i < n; ++i) {
      const double speed = sticking[i] != 0 ? 0.0 : reference - velocity[i];
      whole_lowest_[i] = speed;
      whole_highest_[i] = speed;
      whole_integral_[i] = 0.0;
      last_speed_[i] = speed;
      last_sticking_[i] = sticking[i];
    }
  } else {
    // SeverityAccumulator::add's area and Window::extend with std::min / std::max spelled as their selects. The
    // cycle window is extended for every sample: before a sample's first leave it is never read, and the leave
    // restarts it (close_cycle), so only the values after that count, the same as with the in_cycle_ test.
    const SeverityLanes lanes{n,
                              reference,
                              time - last_time_,
                              sticking,
                              velocity,
                              whole_lowest_.data(),
                              whole_highest_.data(),
                              whole_integral_.data(),
                              cycle_lowest_.data(),
                              cycle_highest_.data(),
                              cycle_integral_.data(),
                              last_speed_.data()};
    extend_windows(lanes);
    const double* __restrict last_speed = last_speed_.data();
    const std::uint8_t* __restrict stuck = sticking;
    std::uint8_t* __restrict last_sticking = last_sticking_.data();
    // A leave (slip after stick) closes the sample's cycle. Eight flags at a time: last & ~now is nonzero in a
    // byte where last is set and now is 0, so a zero word has no leave (a nonzero one may not: each is checked).
    const auto leave = [&](std::size_t i) {
      if (last_sticking[i] != 0 && stuck[i] == 0) close_cycle(i, time, last_speed[i]);
    };
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t last_word = 0, now_word = 0;
      std::memcpy(&last_word, last_sticking + i, 8);
      std::memcpy(&now_word, stuck + i, 8);
      if ((last_word & ~now_word) != 0)
        for (std::size_t k = i; k < i + 8; ++k) leave(k);
      std::memcpy(last_sticking + i, stuck + i, 8);
    }
    for (; i < n; ++i) {
      leave(i);
      last_sticking[i] = stuck[i];
    }
  }
  last_time_ = time;
  ++points_;
}

void SeverityBlock::close_cycle(std::size_t i, double time, double speed) noexcept {
  if (in_cycle_[i] != 0 && undefined_[i] == 0) {
    const SeverityAccumulator::Window cycle{cycle_first_time_[i], cycle_lowest_[i], cycle_highest_[i],
                                            cycle_integral_[i]};
    const double index = cycle.index(time);
    if (std::isfinite(index)) {
      sum_[i] += index;
      ++cycles_[i];
    } else {
      undefined_[i] = 1;  // a cycle whose mean speed is not positive: the index is undefined
    }
  }
  cycle_first_time_[i] = time;
  cycle_lowest_[i] = speed;
  cycle_highest_[i] = speed;
  cycle_integral_[i] = 0.0;
  in_cycle_[i] = 1;
}

Severity SeverityBlock::result(std::size_t i) const noexcept {
  Severity out;
  if (points_ < 2) return out;
  out.cycles = cycles_[i];
  if (undefined_[i] != 0) return out;
  const SeverityAccumulator::Window whole{first_time_, whole_lowest_[i], whole_highest_[i], whole_integral_[i]};
  out.index = cycles_[i] > 0 ? sum_[i] / static_cast<double>(cycles_[i]) : whole.index(last_time_);
  return out;
}

}  // namespace drillsim::stick_slip
