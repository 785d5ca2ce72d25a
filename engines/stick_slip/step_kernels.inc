// The loop of step_kernels.hpp, written once and included by step_kernels.cpp once per instruction set inside
// that set's namespace and `#pragma GCC target`, with `lanes` doubles per vector (2, 4, 8). GCC vector
// extensions, as in the block normals: GCC 12 does not vectorise the plain loop (it turns the selects back into
// branches). The file is compiled with -ffp-contract=off: no copy fuses a multiply and an add, and each lane does
// the IEEE operations of the scalar tail below in the same order, so the bits do not depend on the level or on
// where a sample falls in the block.

using vector_double = double __attribute__((vector_size(8 * lanes)));
using vector_mask = std::int64_t __attribute__((vector_size(8 * lanes)));

template <class T>
[[gnu::always_inline]] inline T load(const double* p) noexcept {
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}

[[gnu::always_inline]] inline void store(double* p, const vector_double& value) noexcept {
  std::memcpy(p, &value, sizeof value);
}

// One sample (the tail of the block, and the definition every lane follows).
template <bool bridge>
[[gnu::always_inline]] inline bool close_sample(const StepClose& s, std::size_t i, bool no_variance) noexcept {
  const double c = s.c, w = s.stick_speed, half = s.half_step, divisor = s.damping_divisor, e = s.tolerance;
  const bool stuck = s.sticking[i] != 0;
  const double xe = s.x_end[i], te = s.torque[i], ce = s.capacity_end[i];
  // Stick (eq 4.21): holds to the step's end when neither event function r - s nor -r - s turns positive
  // (stick_slip::locate_in_stick).
  const double required_end = xe + c * w - te;
  const bool holds_on = !(required_end - ce > 0.0) && !(-required_end - ce > 0.0);
  // Slip (eq 4.22): the smooth part of the step, then the node's impulse (block_simulation.hpp).
  const double v_smooth = (s.v_half[i] + half * (te - xe)) * divisor;
  const double v_end = v_smooth + half * s.noise_end[i] * divisor;
  const double a_end = te - c * v_end - xe + s.noise_end[i];
  const double d = s.direction[i];
  bool stays = false;
  if constexpr (bridge) {
    // enter_on_path's test on the path points after the impulses (eq 4.39): both ends outside the band and the
    // bridge far from it (exponent above 40, no uniform drawn) means the sample stays in slip.
    const double d0 = d * (w - (s.v[i] + half * s.noise_start[i])) - e;
    const double d1 = d * (w - (v_end + half * s.noise_end[i])) - e;
    stays = d0 > 0.0 && d1 > 0.0 && (no_variance || 2.0 * d0 * d1 > s.bridge_cutoff);
  } else {
    // locate_in_slip for an armed sample: neither the smooth end nor the end after the impulse reaches e.
    stays = d * (w - v_smooth) > e && d * (w - v_end) > e;
  }
  const bool slip_ok = !stuck && s.armed[i] != 0 && stays, stick_ok = stuck && holds_on;
  if (slip_ok) {
    s.x[i] = xe;
    s.v[i] = v_end;
    s.a[i] = a_end;
  } else if (stick_ok) {
    s.x[i] = xe;
    s.required[i] = required_end;
    s.capacity[i] = ce;
  }
  return slip_ok || stick_ok;
}

template <bool bridge>
[[gnu::always_inline]] inline std::size_t close_common_loop(const StepClose& s) noexcept {
  const double c = s.c, w = s.stick_speed, half = s.half_step, divisor = s.damping_divisor, e = s.tolerance;
  const double cw = c * w, cutoff = s.bridge_cutoff;
  const bool no_variance = !(s.variance > 0.0);
  const vector_mask all_no_variance = vector_mask{} - static_cast<std::int64_t>(no_variance);
  const std::size_t count = s.count;  // a local: the byte stores to flags may alias the struct
  std::size_t flagged = 0, i = 0;
  for (; i + lanes <= count; i += lanes) {
    vector_mask stuck, armed;
    vector_double d;
    for (std::size_t k = 0; k < lanes; ++k) {
      stuck[k] = s.sticking[i + k] != 0 ? -1 : 0;
      armed[k] = s.armed[i + k] != 0 ? -1 : 0;
      d[k] = s.direction[i + k];
    }
    const auto xe = load<vector_double>(s.x_end + i), te = load<vector_double>(s.torque + i);
    const auto ce = load<vector_double>(s.capacity_end + i), noise_end = load<vector_double>(s.noise_end + i);
    const auto x = load<vector_double>(s.x + i), v = load<vector_double>(s.v + i);
    const vector_double required_end = xe + cw - te;
    const vector_mask holds_on = ~(required_end - ce > 0.0) & ~(-required_end - ce > 0.0);
    const vector_double v_smooth = (load<vector_double>(s.v_half + i) + half * (te - xe)) * divisor;
    const vector_double v_end = v_smooth + half * noise_end * divisor;
    const vector_double a_end = te - c * v_end - xe + noise_end;
    vector_mask stays;
    if constexpr (bridge) {
      const vector_double d0 = d * (w - (v + half * load<vector_double>(s.noise_start + i))) - e;
      const vector_double d1 = d * (w - (v_end + half * noise_end)) - e;
      stays = (d0 > 0.0) & (d1 > 0.0) & (all_no_variance | (2.0 * d0 * d1 > cutoff));
    } else {
      stays = (d * (w - v_smooth) > e) & (d * (w - v_end) > e);
    }
    const vector_mask slip_ok = ~stuck & armed & stays, stick_ok = stuck & holds_on;
    const vector_mask ok = slip_ok | stick_ok;
    store(s.x + i, ok != 0 ? xe : x);
    store(s.v + i, slip_ok != 0 ? v_end : v);
    store(s.a + i, slip_ok != 0 ? a_end : load<vector_double>(s.a + i));
    store(s.required + i, stick_ok != 0 ? required_end : load<vector_double>(s.required + i));
    store(s.capacity + i, stick_ok != 0 ? ce : load<vector_double>(s.capacity + i));
    for (std::size_t k = 0; k < lanes; ++k) {
      s.flags[i + k] = ok[k] != 0 ? 0 : 1;
      flagged += ok[k] != 0 ? 0 : 1;
    }
  }
  for (; i < count; ++i) {
    const bool ok = close_sample<bridge>(s, i, no_variance);
    s.flags[i] = ok ? 0 : 1;
    flagged += ok ? 0 : 1;
  }
  return flagged;
}

inline std::size_t close_common(const StepClose& step) noexcept {
  return step.bridge ? close_common_loop<true>(step) : close_common_loop<false>(step);
}
