#include "reference_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <drillsim/stick_slip.hpp>
#include <stdexcept>

#include "block_simulation.hpp"

namespace drillsim::sdof {

namespace {
constexpr double two_pi = 6.283185307179586476925286766559;

double circular_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), two_pi);
  return std::min(d, two_pi - d);
}

void check(const Status& status) {
  if (!status) throw std::runtime_error("deterministic reference cycle: " + status.message());
}
}  // namespace

ReferenceCycle find_reference_cycle(const SdofSystem& system, const CycleSearch& search) {
  ReferenceCycle out;
  const double dt = search.dt, period = system.forcing_period();
  const std::size_t capacity = 8 * search.max_periods + 16;
  BlockSimulation run(system, NoiseSource{}, 0, 1, nullptr, dt, 0.0, capacity);
  run.start_in_slip(0, system.leave_position(system.f_s), system.stick_speed, 1, false);
  check(run.initialise());
  // A numerical period-p orbit repeats up to the O(dt^2) jitter of locating events on a fixed grid.
  const double tolerance = std::max(1e-6, 20.0 * dt * dt);
  std::vector<double> strobe_x, strobe_v;
  const auto& contact = run.contact();

  std::size_t k = 0;
  for (k = 1; k <= search.max_periods; ++k) {
    const auto target = static_cast<std::uint64_t>(std::llround(static_cast<double>(k) * period / dt));
    check(run.advance(target - run.step()));
    if (k < search.min_periods) continue;
    // Leaves and the entry that follows each.
    const std::size_t n = contact.logged(0);
    const double* times = contact.log_times(0);
    const double* positions = contact.log_positions(0);
    const std::int8_t* kinds = contact.log_kinds(0);
    std::vector<double> phases, entries;
    for (std::size_t j = 0; j + 1 < n; ++j)
      if (kinds[j] == static_cast<std::int8_t>(stick_slip::Transition::leave_stick) &&
          kinds[j + 1] == static_cast<std::int8_t>(stick_slip::Transition::enter_stick)) {
        phases.push_back(system.has_harmonic ? std::fmod(system.omega_1 * times[j], two_pi) : 0.0);
        entries.push_back(positions[j + 1]);
      }
    const std::size_t m = phases.size();
    bool converged = false;
    for (int p = 1; p <= 4 && !converged; ++p) {
      if (m < static_cast<std::size_t>(2 * p + 2)) break;
      converged = true;
      for (std::size_t j = m - 2; j < m; ++j)
        converged = converged && circular_distance(phases[j], phases[j - p]) < tolerance &&
                    std::abs(entries[j] - entries[j - p]) < tolerance;
      if (converged) out.multiplicity = p;
    }
    if (converged) break;
    // No transition at all over the last min_periods forcing periods: pure slip.
    const double quiet_since = run.time() - static_cast<double>(search.min_periods) * period;
    if (n == 0 || times[n - 1] < quiet_since) break;
  }
  out.simulated_periods = std::min(k, search.max_periods);
  // The settled motion: bifurcation_points more forcing periods, sampled stroboscopically, with their entries.
  const double window_start = run.time();
  for (std::size_t j = 1; j <= search.bifurcation_points; ++j) {
    // The instant k T between two nodes: Hermite for x, linear for v (a stick entry inside that one step is
    // rare and moves the point by at most omega~ dt).
    const double instant = static_cast<double>(out.simulated_periods + j) * period;
    const auto before = static_cast<std::uint64_t>(std::floor(instant / dt));
    check(run.advance(before - run.step()));
    const double x0 = run.x(0), v0 = run.v(0), fraction = instant / dt - static_cast<double>(before);
    check(run.advance(1));
    strobe_x.push_back(stick_slip::hermite(x0, v0, run.x(0), run.v(0), dt, fraction));
    strobe_v.push_back(stick_slip::lerp(v0, run.v(0), fraction));
  }
  out.end_time = run.time();
  out.end_x = run.x(0);
  out.end_v = run.v(0);
  out.end_sticking = run.sticking(0);
  out.end_direction = contact.direction(0);

  const std::size_t n = contact.logged(0);
  const double* times = contact.log_times(0);
  const double* positions = contact.log_positions(0);
  const std::int8_t* kinds = contact.log_kinds(0);
  const auto is_leave = [&](std::size_t j) {
    return kinds[j] == static_cast<std::int8_t>(stick_slip::Transition::leave_stick);
  };
  // Stick-slip persists if the settled window holds at least two leaves; its R over that window's whole
  // cycles (or its stick fraction) is the deterministic R of Figs 4.17, 4.19, 4.21, 4.23.
  std::vector<double> window_times;
  std::vector<std::int8_t> window_kinds;
  bool sticking_at_window = false;
  std::size_t window_leaves = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (times[j] < window_start) {
      sticking_at_window = !is_leave(j);
    } else {
      window_times.push_back(times[j]);
      window_kinds.push_back(kinds[j]);
      window_leaves += is_leave(j) ? 1 : 0;
    }
  }
  if (n > 0 && times[n - 1] < window_start) sticking_at_window = !is_leave(n - 1);
  out.has_stick = window_leaves >= 2;
  out.long_run_stick_ratio = stick_slip::summarize_cycles(window_times.data(), window_kinds.data(), window_times.size(),
                                                          sticking_at_window, window_start, out.end_time)
                                 .stick_ratio;
  if (out.has_stick) {
    // The last complete cycle leave -> entry -> leave.
    std::size_t last = n;
    for (std::size_t j = n; j-- > 0;)
      if (is_leave(j)) {
        last = j;
        break;
      }
    std::size_t previous = last;
    for (std::size_t j = last; j-- > 0;)
      if (is_leave(j)) {
        previous = j;
        break;
      }
    out.leave_time = times[previous];
    out.leave_x = positions[previous];
    out.entry_time = times[previous + 1];
    out.entry_x = positions[previous + 1];
    out.next_leave_time = times[last];
    out.slip_duration = out.entry_time - out.leave_time;
    out.stick_duration = out.next_leave_time - out.entry_time;
    out.period = out.next_leave_time - out.leave_time;
    out.stick_ratio = out.stick_duration / out.period;  // eq 4.40
    out.leave_phase = system.has_harmonic ? std::fmod(system.omega_1 * out.leave_time, two_pi) : 0.0;
    for (std::size_t j = 0; j < n; ++j)
      if (!is_leave(j) && times[j] >= window_start) out.entry_positions.push_back(positions[j]);
  }
  out.strobe_x = std::move(strobe_x);
  out.strobe_v = std::move(strobe_v);
  return out;
}

Trace trace_cycle(const SdofSystem& system, const ReferenceCycle& cycle, double dt, std::size_t max_points) {
  Trace out;
  if (!cycle.has_stick) return out;
  BlockSimulation run(system, NoiseSource{}, 0, 1, nullptr, dt, cycle.leave_time, 16);
  run.start_in_slip(0, cycle.leave_x, system.stick_speed, 1, false);
  check(run.initialise());
  const auto steps = static_cast<std::uint64_t>(std::ceil(cycle.period / dt));
  const std::uint64_t stride = std::max<std::uint64_t>(1, steps / std::max<std::size_t>(1, max_points));
  for (std::uint64_t s = 0; s <= steps; s += stride) {
    out.time.push_back(run.time());
    out.x.push_back(run.x(0));
    out.v.push_back(run.v(0));
    out.sticking.push_back(run.sticking(0) ? 1.0 : 0.0);
    check(run.advance(stride));
  }
  return out;
}

}  // namespace drillsim::sdof
