// The loop of step_kernels.hpp, written once and included by step_kernels.cpp once per instruction set inside
// that set's namespace and `#pragma GCC target`, with `lanes` doubles per vector (2, 4, 8). GCC vector
// extensions, as in the block normals: GCC 12 does not vectorise the plain loop (it turns the selects back into
// branches). The file is compiled with -ffp-contract=off: no copy fuses a multiply and an add, and each lane does
// the IEEE operations of the scalar tail below in the same order, so the bits do not depend on the level or on
// where a sample falls in the block.

using vector_double = double __attribute__((vector_size(8 * lanes)));
using vector_mask = std::int64_t __attribute__((vector_size(8 * lanes)));

using vector_int = std::int32_t __attribute__((vector_size(4 * lanes)));
using vector_byte = std::int8_t __attribute__((vector_size(lanes)));

template <class T, class E>
[[gnu::always_inline]] inline T load(const E* p) noexcept {
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}

[[gnu::always_inline]] inline void store(double* p, const vector_double& value) noexcept {
  std::memcpy(p, &value, sizeof value);
}

// One sample (the tail of the block, and the definition every lane follows).
template <bool bridge>
[[gnu::always_inline]] inline bool close_sample(const StepBlock& s, std::size_t i, bool no_variance) noexcept {
  const double c = s.c, w = s.stick_speed, half = s.half_step, divisor = s.damping_divisor, e = s.tolerance;
  const bool stuck = s.sticking[i] != 0;
  const double xe = s.x_end[i], te = s.torque[i] * s.torque_inverse, ce = s.capacity_end[i] * s.torque_inverse;
  s.torque[i] = te;  // f, for the scalar pass
  s.capacity_end[i] = ce;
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
[[gnu::always_inline]] inline std::size_t close_common_loop(const StepBlock& s) noexcept {
  const double c = s.c, w = s.stick_speed, half = s.half_step, divisor = s.damping_divisor, e = s.tolerance;
  const double cw = c * w, cutoff = s.bridge_cutoff;
  const bool no_variance = !(s.variance > 0.0);
  const vector_mask all_no_variance = vector_mask{} - static_cast<std::int64_t>(no_variance);
  const std::size_t count = s.count;  // a local: the byte stores to flags may alias the struct
  std::size_t flagged = 0, i = 0;
  const std::uint8_t* __restrict sticking = s.sticking;
  const std::uint8_t* __restrict armed_flags = s.armed;
  const std::int8_t* __restrict direction = s.direction;
  const double* __restrict x_end = s.x_end;
  const double* __restrict v_half = s.v_half;
  double* __restrict torque = s.torque;
  double* __restrict capacity_end = s.capacity_end;
  const double inverse = s.torque_inverse;
  const double* __restrict noise_start = s.noise_start;
  const double* __restrict noise_end_values = s.noise_end;
  double* __restrict x_values = s.x;
  double* __restrict v_values = s.v;
  double* __restrict a_values = s.a;
  double* __restrict required_values = s.required;
  double* __restrict capacity_values = s.capacity;
  std::uint8_t* __restrict flags = s.flags;
  vector_mask flagged_lanes{};
  for (; i + lanes <= count; i += lanes) {
    // The byte flags widened to 64-bit lanes, the directions to doubles (exact: +1 or -1).
    const vector_mask stuck = __builtin_convertvector(load<vector_byte>(sticking + i), vector_mask) != 0;
    const vector_mask armed = __builtin_convertvector(load<vector_byte>(armed_flags + i), vector_mask) != 0;
    const vector_double d =
        __builtin_convertvector(__builtin_convertvector(load<vector_byte>(direction + i), vector_int), vector_double);
    // The law's N m to f (SdofSystem::torque's scaling, folded in), kept for the scalar pass.
    const vector_double te = load<vector_double>(torque + i) * inverse;
    const vector_double ce = load<vector_double>(capacity_end + i) * inverse;
    store(torque + i, te);
    store(capacity_end + i, ce);
    const auto xe = load<vector_double>(x_end + i), noise_end = load<vector_double>(noise_end_values + i);
    const auto x = load<vector_double>(x_values + i), v = load<vector_double>(v_values + i);
    const vector_double required_end = xe + cw - te;
    const vector_mask holds_on = ~(required_end - ce > 0.0) & ~(-required_end - ce > 0.0);
    const vector_double v_smooth = (load<vector_double>(v_half + i) + half * (te - xe)) * divisor;
    const vector_double v_end = v_smooth + half * noise_end * divisor;
    const vector_double a_end = te - c * v_end - xe + noise_end;
    vector_mask stays;
    if constexpr (bridge) {
      const vector_double d0 = d * (w - (v + half * load<vector_double>(noise_start + i))) - e;
      const vector_double d1 = d * (w - (v_end + half * noise_end)) - e;
      stays = (d0 > 0.0) & (d1 > 0.0) & (all_no_variance | (2.0 * d0 * d1 > cutoff));
    } else {
      stays = (d * (w - v_smooth) > e) & (d * (w - v_end) > e);
    }
    const vector_mask slip_ok = ~stuck & armed & stays, stick_ok = stuck & holds_on;
    const vector_mask ok = slip_ok | stick_ok;
    store(x_values + i, ok != 0 ? xe : x);
    store(v_values + i, slip_ok != 0 ? v_end : v);
    store(a_values + i, slip_ok != 0 ? a_end : load<vector_double>(a_values + i));
    store(required_values + i, stick_ok != 0 ? required_end : load<vector_double>(required_values + i));
    store(capacity_values + i, stick_ok != 0 ? ce : load<vector_double>(capacity_values + i));
    const vector_mask flag = ok + 1;  // 0 where committed, 1 where flagged
    flagged_lanes += flag;
    const vector_byte flag_bytes = __builtin_convertvector(flag, vector_byte);
    std::memcpy(flags + i, &flag_bytes, sizeof flag_bytes);
  }
  for (std::size_t k = 0; k < lanes; ++k) flagged += static_cast<std::size_t>(flagged_lanes[k]);
  for (; i < count; ++i) {
    const bool ok = close_sample<bridge>(s, i, no_variance);
    s.flags[i] = ok ? 0 : 1;
    flagged += ok ? 0 : 1;
  }
  return flagged;
}

inline void predict_all(const StepBlock& s) noexcept {
  const double w = s.stick_speed, dt = s.step, half = 0.5 * dt, stick_advance = w * dt, scale = s.speed_scale;
  const std::size_t count = s.count;
  const std::uint8_t* __restrict sticking = s.sticking;
  const std::int8_t* __restrict direction = s.direction;
  const double* __restrict x_values = s.x;
  const double* __restrict v_values = s.v;
  const double* __restrict a_values = s.a;
  double* __restrict v_half_out = s.v_half;
  double* __restrict x_end_out = s.x_end;
  double* __restrict speed_out = s.speed;
  std::size_t i = 0;
  const vector_mask sign = vector_mask{} + std::numeric_limits<std::int64_t>::min();
  for (; i + lanes <= count; i += lanes) {
    const vector_mask stuck = __builtin_convertvector(load<vector_byte>(sticking + i), vector_mask) != 0;
    const vector_double d =
        __builtin_convertvector(__builtin_convertvector(load<vector_byte>(direction + i), vector_int), vector_double);
    const auto x = load<vector_double>(x_values + i), v = load<vector_double>(v_values + i);
    const auto a = load<vector_double>(a_values + i);
    const vector_double v_half = v + half * a;
    const vector_double x_slip = x + dt * v_half;
    // copysign(|u|, d), as BlockSimulation::speed_along: the magnitude's bits with the direction's sign bit.
    // copysign(|u|, d), as BlockSimulation::speed_along: the magnitude's bits with the direction's sign bit (a
    // C-style cast between GCC vectors of one size reinterprets the bits).
    const vector_double u = w - (v + dt * a);
    const vector_double speed_slip = (vector_double)(((vector_mask)u & ~sign) | ((vector_mask)d & sign));
    const vector_double x_stick = x + stick_advance;
    store(v_half_out + i, v_half);
    store(x_end_out + i, stuck != 0 ? x_stick : x_slip);
    store(speed_out + i, stuck != 0 ? vector_double{} : speed_slip * scale);  // rad/s, as SdofSystem::torque
  }
  for (; i < count; ++i) {
    const double v_half = v_values[i] + half * a_values[i];
    const double x_slip = x_values[i] + dt * v_half;
    const double speed_slip =
        std::copysign(std::abs(w - (v_values[i] + dt * a_values[i])), static_cast<double>(direction[i]));
    v_half_out[i] = v_half;
    x_end_out[i] = sticking[i] != 0 ? x_values[i] + stick_advance : x_slip;
    speed_out[i] = sticking[i] != 0 ? 0.0 : speed_slip * scale;
  }
}

inline std::size_t close_common(const StepBlock& step) noexcept {
  return step.bridge ? close_common_loop<true>(step) : close_common_loop<false>(step);
}
