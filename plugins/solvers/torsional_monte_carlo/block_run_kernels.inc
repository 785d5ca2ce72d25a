// The per-sample passes of BlockSimulation::step (block_run.cpp), compiled there once per instruction-set level
// (drillsim/isa_copies.inc); the file is compiled without contraction, so every level gives the same bits.

/// predicted = u_free - h T_previous, and the law's speed: 0 in stick, |predicted| along the slip direction in
/// slip. Through local pointers and with the stick/slip choice as a select, so that the loop is packed; the same
/// expression per value.
void predict_law_speeds(std::size_t count, double h, const std::uint8_t* sticking, const std::int8_t* direction,
                        const double* free, const double* previous, double* predicted, double* law_speed) noexcept {
  for (std::size_t s = 0; s < count; ++s) {
    const double value = free[s] - h * previous[s];
    const double slipping = std::copysign(std::abs(value), static_cast<double>(direction[s]));
    predicted[s] = value;
    law_speed[s] = sticking[s] != 0 ? 0.0 : slipping;
  }
}

/// The step's torque and speed of every sample (held in stick, implicit in slip), and the samples whose step
/// has an event (flags 1: stick breaks, with its fraction in work and direction; 2: an event in slip), counted.
/// Through local pointers: the int8 stores (flags, directions) may alias anything, so the struct's pointers
/// would be reloaded after each of them.
std::size_t close_samples(const CloseLanes& c) noexcept {
  const std::size_t count = c.count;
  const double h = c.h, h_lock = c.h_lock, harmonic_cutting = c.harmonic_cutting, tolerance = c.tolerance;
  const bool harmonic_in_stick = c.harmonic_in_stick, noise_in_stick = c.noise_in_stick;
  const std::uint8_t* sticking = c.sticking;
  const std::uint8_t* armed = c.armed;
  const std::int8_t* slip_direction = c.slip_direction;
  const double *free_speed = c.free_speed, *free_lock_speed = c.free_lock_speed;
  const double *predicted = c.predicted, *noise = c.noise, *speed_previous = c.speed_previous;
  const double *law_torque = c.law_torque, *law_slope = c.law_slope;
  const double* law_capacity = c.law_capacity;
  double *torque = c.torque, *speed = c.speed, *work = c.work;
  double *required_previous = c.required_previous, *capacity_previous = c.capacity_previous;
  std::uint8_t* flags = c.flags;
  std::int8_t* directions = c.directions;
  std::size_t flagged = 0;
  for (std::size_t s = 0; s < count; ++s) {
    flags[s] = 0;
    if (sticking[s] != 0) {
      const double held = free_lock_speed[s] / h_lock;  // the torque that keeps u_lock = 0
      // The friction the rock must transmit: the holding torque less the cutting torque (and less the noise
      // when it acts in stick: the friction then holds against it too).
      const double cutting = harmonic_in_stick ? harmonic_cutting : law_torque[s];
      const double required = held - cutting - (noise_in_stick ? noise[s] : 0.0);
      const double r0 = std::isnan(required_previous[s]) ? required : required_previous[s];
      const double c0 = std::isnan(capacity_previous[s]) ? law_capacity[s] : capacity_previous[s];
      const ss::Located at = ss::locate_in_stick(r0, required, c0, law_capacity[s]);
      torque[s] = held;
      speed[s] = 0.0;
      required_previous[s] = required;
      capacity_previous[s] = law_capacity[s];
      if (at.event != ss::Event::none) {
        flags[s] = 1;
        work[s] = at.fraction;
        directions[s] = static_cast<std::int8_t>(at.direction);
        ++flagged;
      }
    } else {
      const double slope = law_slope[s];
      const double denominator = 1.0 + slope * h;
      const double linear = law_torque[s] + noise[s] + slope * (free_speed[s] - predicted[s]);
      torque[s] = denominator > 0.0 ? linear / denominator : law_torque[s] + noise[s];
      speed[s] = free_speed[s] - h * torque[s];
      const ss::Located at =
          ss::locate_in_slip(speed_previous[s], speed[s], slip_direction[s], armed[s] != 0, tolerance);
      if (at.event != ss::Event::none) {
        flags[s] = 2;
        ++flagged;
      }
    }
  }
  return flagged;
}

/// A linear string: the bit torque is the random input alone, and u = u_free - h T.
void linear_torques(std::size_t count, double h, const double* __restrict noise, const double* __restrict free_speed,
                    double* __restrict torque, double* __restrict speed) noexcept {
  for (std::size_t s = 0; s < count; ++s) {
    torque[s] = noise[s];
    speed[s] = free_speed[s] - h * torque[s];
  }
}

/// out = value - in (a speed or angle relative to the rotating frame).
void subtract_from(std::size_t count, double value, const double* __restrict in, double* __restrict out) noexcept {
  for (std::size_t s = 0; s < count; ++s) out[s] = value - in[s];
}

/// out = factor in.
void scale(std::size_t count, double factor, const double* __restrict in, double* __restrict out) noexcept {
  for (std::size_t s = 0; s < count; ++s) out[s] = factor * in[s];
}
