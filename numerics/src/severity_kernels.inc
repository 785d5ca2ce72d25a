// SeverityBlock's per-step loop (stick_slip.cpp), written once and included there once per instruction set inside
// that set's namespace and `#pragma GCC target`, with `lanes` doubles per vector (2, 4, 8). GCC vector extensions:
// GCC 12 turns the plain loop's selects back into branches and does not vectorise it. stick_slip.cpp is compiled
// with -ffp-contract=off, so no copy fuses the area's multiply into the integral's add, and every lane does the
// operations of the scalar tail in the same order: the bits do not depend on the level.

using severity_double = double __attribute__((vector_size(8 * lanes)));
using severity_mask = std::int64_t __attribute__((vector_size(8 * lanes)));
using severity_byte = std::int8_t __attribute__((vector_size(lanes)));

template <class T, class E>
[[gnu::always_inline]] inline T load(const E* p) noexcept {
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}

[[gnu::always_inline]] inline void store(double* p, const severity_double& value) noexcept {
  std::memcpy(p, &value, sizeof value);
}

inline void extend_windows(const SeverityLanes& s) noexcept {
  const std::size_t count = s.count;
  const double reference = s.reference, span = s.span;
  const std::uint8_t* __restrict sticking = s.sticking;
  const double* __restrict velocity = s.velocity;
  double* __restrict whole_lowest = s.whole_lowest;
  double* __restrict whole_highest = s.whole_highest;
  double* __restrict whole_integral = s.whole_integral;
  double* __restrict cycle_lowest = s.cycle_lowest;
  double* __restrict cycle_highest = s.cycle_highest;
  double* __restrict cycle_integral = s.cycle_integral;
  double* __restrict last_speed = s.last_speed;
  std::size_t i = 0;
  for (; i + lanes <= count; i += lanes) {
    const severity_mask stuck = __builtin_convertvector(load<severity_byte>(sticking + i), severity_mask) != 0;
    const severity_double slip = reference - load<severity_double>(velocity + i);
    const severity_double speed = stuck != 0 ? severity_double{} : slip;
    const severity_double area = 0.5 * (speed + load<severity_double>(last_speed + i)) * span;
    const auto low = load<severity_double>(whole_lowest + i), high = load<severity_double>(whole_highest + i);
    const auto cycle_low = load<severity_double>(cycle_lowest + i);
    const auto cycle_high = load<severity_double>(cycle_highest + i);
    store(whole_lowest + i, speed < low ? speed : low);
    store(whole_highest + i, high < speed ? speed : high);
    store(whole_integral + i, load<severity_double>(whole_integral + i) + area);
    store(cycle_lowest + i, speed < cycle_low ? speed : cycle_low);
    store(cycle_highest + i, cycle_high < speed ? speed : cycle_high);
    store(cycle_integral + i, load<severity_double>(cycle_integral + i) + area);
    store(last_speed + i, speed);
  }
  for (; i < count; ++i) {  // SeverityAccumulator::add's area and Window::extend (std::min, std::max as selects)
    const double slip = reference - velocity[i];
    const double speed = sticking[i] != 0 ? 0.0 : slip;
    const double area = 0.5 * (speed + last_speed[i]) * span;
    whole_lowest[i] = speed < whole_lowest[i] ? speed : whole_lowest[i];
    whole_highest[i] = whole_highest[i] < speed ? speed : whole_highest[i];
    whole_integral[i] += area;
    cycle_lowest[i] = speed < cycle_lowest[i] ? speed : cycle_lowest[i];
    cycle_highest[i] = cycle_highest[i] < speed ? speed : cycle_highest[i];
    cycle_integral[i] += area;
    last_speed[i] = speed;
  }
}
