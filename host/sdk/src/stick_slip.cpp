// Stick/slip state machine: see drillsim/stick_slip.hpp for the phases and the transition rules.
#include "drillsim/stick_slip.hpp"

#include <algorithm>

namespace drillsim::stick_slip {

namespace {
/// Fraction at which a linear function with values g0 (before the event, on the "no event" side) and g1
/// (after it) crosses zero; 0 if it was already across at the start.
double crossing(double g0, double g1) noexcept {
  const double span = g0 - g1;
  if (!(span > 0.0)) return 0.0;
  return std::clamp(g0 / span, 0.0, 1.0);
}
}  // namespace

Located locate_in_slip(double u0, double u1, int direction, bool armed, double tolerance) noexcept {
  const double s0 = direction * u0, s1 = direction * u1;  // speeds along the slip direction
  if (armed) {
    // The band is entered where the speed along the direction falls to e; a step that jumps across the whole
    // band still meets that level first.
    if (s1 <= tolerance) return {Event::reach_band, crossing(s0 - tolerance, s1 - tolerance), direction};
  } else if (s1 < 0.0) {
    return {Event::reverse, crossing(std::max(s0, 0.0), s1), -direction};
  }
  return {};
}

Located locate_in_stick(double r0, double r1, double s0, double s1) noexcept {
  // Event functions r - s (the string overcomes static friction forwards: the bit lags, u > 0) and -r - s.
  const bool upper = r1 - s1 > 0.0, lower = -r1 - s1 > 0.0;
  if (!upper && !lower) return {};
  const double upper_at = upper ? crossing(s0 - r0, s1 - r1) : 2.0;
  const double lower_at = lower ? crossing(s0 + r0, s1 + r1) : 2.0;
  return upper_at <= lower_at ? Located{Event::leave_stick, upper_at, 1} : Located{Event::leave_stick, lower_at, -1};
}

double hermite(double x0, double v0, double x1, double v1, double h, double fraction) noexcept {
  const double t = fraction, t2 = t * t, t3 = t2 * t;
  return (2.0 * t3 - 3.0 * t2 + 1.0) * x0 + (t3 - 2.0 * t2 + t) * h * v0 + (3.0 * t2 - 2.0 * t3) * x1 +
         (t3 - t2) * h * v1;
}

ContactBlock::ContactBlock(std::size_t samples, double tolerance, std::size_t log_capacity)
    : tolerance_(tolerance),
      capacity_(log_capacity),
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

void ContactBlock::leave_stick(std::size_t i, double time, double position, int direction) noexcept {
  sticking_[i] = 0;
  armed_[i] = 0;
  direction_[i] = direction < 0 ? -1 : 1;
  log(i, time, position, Transition::leave_stick);
}

void ContactBlock::enter_stick(std::size_t i, double time, double position) noexcept {
  sticking_[i] = 1;
  armed_[i] = 0;
  log(i, time, position, Transition::enter_stick);
}

void ContactBlock::reverse(std::size_t i) noexcept {
  direction_[i] = static_cast<std::int8_t>(-direction_[i]);
  armed_[i] = 0;
}

std::size_t ContactBlock::logged(std::size_t i) const noexcept { return std::min(counts_[i], capacity_); }

void ContactBlock::log(std::size_t i, double time, double position, Transition kind) noexcept {
  const std::size_t k = counts_[i]++;
  if (k >= capacity_) return;
  times_[i * capacity_ + k] = time;
  positions_[i * capacity_ + k] = position;
  kinds_[i * capacity_ + k] = static_cast<std::int8_t>(kind);
}

namespace {
/// Stick time inside [a, b] of a sample whose phase starts as `sticking` at `begin`.
double stick_time_within(const double* times, const std::int8_t* kinds, std::size_t n, bool sticking,
                         double begin, double a, double b) noexcept {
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
    out.stick_ratio =
        stick_time_within(times, kinds, n, initially_sticking, begin, out.first_leave, last_leave) / span;
  } else {
    out.stick_ratio = end > begin ? out.stick_time / (end - begin) : not_available;
  }
  return out;
}

}  // namespace drillsim::stick_slip
