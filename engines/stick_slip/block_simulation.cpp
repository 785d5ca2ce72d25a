#include "block_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <drillsim/random.hpp>
#include <limits>

#include "step_kernels.hpp"

namespace drillsim::sdof {

namespace {
constexpr double not_set = std::numeric_limits<double>::quiet_NaN();
}

BlockSimulation::BlockSimulation(const SdofSystem& system, const NoiseSource& noise, std::uint64_t first_sample,
                                 std::size_t count, const double* static_coefficients, double dt, double t_start,
                                 std::size_t log_capacity)
    : system_(system),
      noise_(noise),
      first_sample_(first_sample),
      static_(static_coefficients),
      dt_(dt),
      t_start_(t_start),
      contact_(count, system.tolerance, log_capacity),
      x_(count, 0.0),
      v_(count, system.stick_speed),
      a_(count, 0.0),
      required_(count, 0.0),
      capacity_(count, 0.0),
      x_end_(count),
      v_half_(count),
      speed_(count),
      torque_(count),
      capacity_end_(count),
      noise_values_(count, 0.0),
      noise_previous_(count, 0.0),
      flags_(count, 0) {
  if (noise_.process != nullptr) noise_state_.assign(count * noise_.process->state_size(), 0.0);
  bridge_cutoff_ = 40.0 * (noise_.intensity * dt_) * (1.0 + 1e-12);
}

void BlockSimulation::start_in_stick(std::size_t i, double x) {
  x_[i] = x;
  v_[i] = system_.stick_speed;
  contact_.start_in_stick(i);
}

void BlockSimulation::start_in_slip(std::size_t i, double x, double v, int direction, bool armed) {
  x_[i] = x;
  v_[i] = v;
  contact_.start_in_slip(i, direction, armed);
}

Status BlockSimulation::draw_noise(std::uint64_t step, bool all) {
  if (noise_.process == nullptr) return Status::ok();
  RandomRequest request;
  request.seed = noise_.seed;
  request.stream = noise_.stream;
  request.step = step;
  request.dt = noise_.draw_step;
  const std::size_t n = size();
  const auto draw = [&](std::size_t begin, std::size_t end) -> Status {
    request.first_sample = first_sample_ + begin;
    request.sample_count = end - begin;
    request.state = noise_state_.empty() ? nullptr : noise_state_.data() + begin * noise_.process->state_size();
    request.values = noise_values_.data() + begin;
    DRILLSIM_TRY(noise_.process->draw(request));
    if (noise_.scale != 1.0)
      for (std::size_t i = begin; i < end; ++i) noise_values_[i] *= noise_.scale;
    return Status::ok();
  };
  // Noise acts in slip only (eq 4.22), so a memoryless input is drawn for runs of slipping samples. A gap of
  // fewer than `merged_gap` stuck samples is drawn with its neighbours: one call costs about as much as that
  // many normals, and a stuck sample's value is the one noise_one() would draw if it leaves (every value is a
  // pure function of sample and step), so nothing changes but the count of calls.
  constexpr std::size_t merged_gap = 32;
  if (all || !noise_state_.empty()) return draw(0, n);
  for (std::size_t begin = 0; begin < n;) {
    while (begin < n && contact_.sticking(begin)) ++begin;
    std::size_t end = begin;
    for (std::size_t gap_end = begin; gap_end < n;) {
      while (gap_end < n && !contact_.sticking(gap_end)) ++gap_end;
      end = gap_end;  // end of a slipping run
      while (gap_end < n && contact_.sticking(gap_end)) ++gap_end;
      if (gap_end == n || gap_end - end >= merged_gap) break;
    }
    if (end > begin) DRILLSIM_TRY(draw(begin, end));
    begin = end;
  }
  return Status::ok();
}

Status BlockSimulation::noise_one(std::size_t i, std::uint64_t step, double& value) {
  value = 0.0;
  if (noise_.process == nullptr) return Status::ok();
  if (!noise_state_.empty()) {  // a process with state was drawn for every sample
    value = step == step_ ? noise_previous_[i] : noise_values_[i];
    return Status::ok();
  }
  RandomRequest request;
  request.seed = noise_.seed;
  request.stream = noise_.stream;
  request.first_sample = first_sample_ + i;
  request.sample_count = 1;
  request.step = step;
  request.dt = noise_.draw_step;
  request.values = &value;
  DRILLSIM_TRY(noise_.process->draw(request));
  value *= noise_.scale;
  return Status::ok();
}

Status BlockSimulation::initialise() {
  const std::size_t n = size();
  DRILLSIM_TRY(draw_noise(0, true));
  for (std::size_t i = 0; i < n; ++i)
    speed_[i] = contact_.sticking(i) ? 0.0 : speed_along(i, system_.stick_speed - v_[i]);
  DRILLSIM_TRY(system_.torque(
      {n, t_start_, speed_.data(), contact_.sticking_flags(), static_, torque_.data(), capacity_end_.data()},
      scratch_));
  const double c = system_.c, w = system_.stick_speed;
  for (std::size_t i = 0; i < n; ++i) {
    if (contact_.sticking(i)) {
      required_[i] = x_[i] + c * w - torque_[i];  // eq 4.21: friction that holds the bit
      capacity_[i] = capacity_end_[i];
      a_[i] = not_set;
    } else {
      a_[i] = torque_[i] - c * v_[i] - x_[i] + noise_values_[i];
    }
  }
  return Status::ok();
}

Status BlockSimulation::torque_one(std::size_t i, double time, double speed, bool stuck, double& torque,
                                   double* capacity) {
  const std::uint8_t flag = stuck ? 1 : 0;
  return system_.torque({1, time, &speed, &flag, static_ != nullptr ? static_ + i : nullptr, &torque, capacity},
                        scratch_);
}

Status BlockSimulation::advance(std::uint64_t steps) {
  const std::size_t n = size();
  const double c = system_.c, w = system_.stick_speed, dt = dt_, half = 0.5 * dt;
  // The block's arrays (stable: none is resized after construction) and the step's constants, for the kernels
  // of step_kernels.hpp; only the noise buffers move, with each step's swap.
  StepBlock step_block{.count = n,
                       .sticking = contact_.sticking_flags(),
                       .armed = contact_.armed_flags(),
                       .direction = contact_.directions(),
                       .x_end = x_end_.data(),
                       .v_half = v_half_.data(),
                       .speed = speed_.data(),
                       .torque = torque_.data(),
                       .capacity_end = capacity_end_.data(),
                       .x = x_.data(),
                       .v = v_.data(),
                       .a = a_.data(),
                       .required = required_.data(),
                       .capacity = capacity_.data(),
                       .flags = flags_.data(),
                       .c = c,
                       .stick_speed = w,
                       .step = dt,
                       .half_step = half,
                       .damping_divisor = 1.0 / (1.0 + c * half),
                       .tolerance = system_.tolerance,
                       .speed_scale = system_.speed_scale,
                       .torque_inverse = 1.0 / system_.torque_scale,
                       .bridge = noise_.bridge,
                       .variance = noise_.intensity * dt,
                       .bridge_cutoff = bridge_cutoff_};
  for (std::uint64_t s = 0; s < steps; ++s) {
    const double t0 = time();
    const double t1 = t_start_ + static_cast<double>(step_ + 1) * dt;
    // Predict every sample to the step's end in its current stage: both stages' values, then a select, so the
    // loop has no branch and packs (a stuck sample's a_ is NaN: its slip values are computed and dropped;
    // v_half_ is read only for slipping samples).
    predict_all(step_block);
    noise_previous_.swap(noise_values_);
    DRILLSIM_TRY(draw_noise(step_ + 1, false));
    // In the law's units: predict_all wrote the speeds in rad/s and close_common scales the torques to f.
    DRILLSIM_TRY(system_.law_torque(
        {n, t1, speed_.data(), contact_.sticking_flags(), static_, torque_.data(), capacity_end_.data()}, scratch_));
    // Close the step: the samples that stay in their stage without an event in one sample-inner loop, the
    // others (transitions, reflections, bridge draws: 0.45 % of the base case's sample-steps at dt~ = 1e-3) one by
    // one from their unchanged state.
    step_block.noise_start = noise_previous_.data();  // the vectors were swapped: their buffers moved
    step_block.noise_end = noise_values_.data();
    if (close_common(step_block) > 0)
      for (std::size_t i = 0; i < n; ++i) {
        if (flags_[i] == 0) continue;
        bool unresolved = false;
        DRILLSIM_TRY(close_one(i, t0, t1, unresolved));
        if (unresolved) DRILLSIM_TRY(resolve(i, t0, noise_previous_[i], noise_values_[i]));
      }
    ++step_;
  }
  return Status::ok();
}

// One sample's close from its state at the step's start, as the scalar form of close_common() with the events
// handled; `unresolved` asks for resolve(), which locates the transitions inside the step.
Status BlockSimulation::close_one(std::size_t i, double t0, double t1, bool& unresolved) {
  const double c = system_.c, w = system_.stick_speed, dt = dt_, half = 0.5 * dt;
  const double damping_divisor = 1.0 / (1.0 + c * half);
  if (contact_.sticking(i)) {
    const double required = x_end_[i] + c * w - torque_[i];
    const stick_slip::Located at = contact_.locate_stick(required_[i], required, capacity_[i], capacity_end_[i]);
    if (at.event == stick_slip::Event::none) {
      x_[i] = x_end_[i];
      required_[i] = required;
      capacity_[i] = capacity_end_[i];
    } else {
      unresolved = true;
    }
  } else {
    // The smooth part of the step, then the node's noise impulse at t1: a transition in either is resolved.
    const double v_smooth = (v_half_[i] + half * (torque_[i] - x_end_[i])) * damping_divisor;
    const double v_end = v_smooth + half * noise_values_[i] * damping_divisor;
    if (noise_.bridge && !contact_.armed(i)) {
      bool reflected = false;
      double v_reflected = 0.0;
      // On the path points after the node impulses at t0 and t1 (eq 4.39), as enter_on_path.
      DRILLSIM_TRY(reflect_at_zero(i, t1, dt, v_[i] + half * noise_previous_[i], v_end, half * noise_values_[i],
                                   x_end_[i], reflected, v_reflected));
      if (reflected) {
        DRILLSIM_TRY(commit_slip(i, t1, x_end_[i], v_reflected, noise_values_[i], half * noise_values_[i]));
        return Status::ok();
      }
    }
    if (noise_.bridge && contact_.armed(i)) {
      PathEntry outcome = PathEntry::cannot_hold;
      DRILLSIM_TRY(enter_on_path(i, t0, noise_previous_[i], v_end, noise_values_[i], outcome));
      if (outcome == PathEntry::entered) {
        return Status::ok();
      }
      if (outcome == PathEntry::stays_in_slip) {
        x_[i] = x_end_[i];
        v_[i] = v_end;
        a_[i] = torque_[i] - c * v_end - x_end_[i] + noise_values_[i];
        contact_.track(i, w - v_end);
        return Status::ok();
      }
    }
    if (contact_.locate_slip(i, w - v_[i], w - v_smooth).event == stick_slip::Event::none &&
        contact_.locate_slip(i, w - v_smooth, w - v_end).event == stick_slip::Event::none) {
      if (bridge_crossed(i, v_end)) {
        // Touched the band inside the step and came back: placed at the step's end, like a crossing the node
        // impulse causes (eqs 4.10, 4.21).
        double cutting = 0.0, capacity_end = 0.0;
        DRILLSIM_TRY(torque_one(i, t1, 0.0, true, cutting, &capacity_end));
        const double required_end = x_end_[i] + c * w - cutting;
        if (stick_slip::holds(required_end, capacity_end)) {
          contact_.enter_stick(i, t1, x_end_[i]);
          ++bridge_entries_;
          x_[i] = x_end_[i];
          v_[i] = w;
          a_[i] = not_set;
          required_[i] = required_end;
          capacity_[i] = capacity_end;
          return Status::ok();
        }
        contact_.pass_band(i);  // cannot hold: passes through the band, as a located reach_band would
      }
      x_[i] = x_end_[i];
      v_[i] = v_end;
      a_[i] = torque_[i] - c * v_end - x_end_[i] + noise_values_[i];
      contact_.track(i, w - v_end);
    } else {
      unresolved = true;
    }
  }
  return Status::ok();
}

bool BlockSimulation::bridge_crossed(std::size_t i, double v_end) const noexcept {
  if (!noise_.bridge || !contact_.armed(i)) return false;
  const double w = system_.stick_speed, e = system_.tolerance, d = contact_.direction(i);
  const double d0 = d * (w - v_[i]) - e, d1 = d * (w - v_end) - e;  // distances to the band, > 0 in slip
  if (!(d0 > 0.0 && d1 > 0.0)) return false;
  // Brownian bridge of the speed between its end values (docs/path-integration.md section 2.1): the drift
  // drops out of a bridge; the variance of the speed increment over the step is G dt to leading order.
  // e^-40 = 4e-18: far from the line, no uniform is drawn. The product test skips the division for most
  // samples; its margin (1e-12 relative, far above rounding) makes it imply the quotient test, so the
  // decisions (and bits) are those of the quotient alone.
  if (2.0 * d0 * d1 > bridge_cutoff_) return false;
  const double exponent = 2.0 * d0 * d1 / (noise_.intensity * dt_);
  if (exponent > 40.0) return false;
  const double u = uniforms({noise_.seed, noise_.bridge_stream, first_sample_ + i, step_ + 1})[0];
  return u < std::exp(-exponent);
}

Status BlockSimulation::enter_on_path(std::size_t i, double t0, double noise_start, double v_end, double noise_end,
                                      PathEntry& outcome) {
  const double w = system_.stick_speed, c = system_.c, e = system_.tolerance, d = contact_.direction(i), dt = dt_;
  // The central-difference step's noise is an impulse dt W_n at each node, half before and half after it (eq
  // 4.39): the points on the speed's Brownian path are the values right after an impulse, v_n + dt/2 W_n, and
  // between two of them the path is a Brownian bridge of variance G dt (frozen drift). The node value v_n is the
  // mean of the values before and after the impulse and the smooth part's end v_n+1 - dt/2 W_n+1 carries the
  // step's drift without its noise: neither lies on the path, and testing the band at them (with a bridge between
  // node values) gave the stick mass an error that is not first order in the step (docs/path-integration.md
  // section 6.1). So an armed sample enters the band (eq 4.10) where the path points after the impulses at t0
  // and t1 reach it, or where the bridge between them touches it.
  const double d0 = d * (w - (v_[i] + 0.5 * dt * noise_start)) - e;
  const double d1 = d * (w - (v_end + 0.5 * dt * noise_end)) - e;
  double fraction = 1.0;
  bool by_bridge = false;
  if (d0 <= 0.0) {
    fraction = 0.0;
  } else if (d1 <= 0.0) {
    fraction = d0 / (d0 - d1);
  } else {
    outcome = PathEntry::stays_in_slip;
    const double variance = noise_.intensity * dt;
    if (!(variance > 0.0) || 2.0 * d0 * d1 > bridge_cutoff_) return Status::ok();
    const double exponent = 2.0 * d0 * d1 / variance;
    if (exponent > 40.0) return Status::ok();
    if (!(uniforms({noise_.seed, noise_.bridge_stream, first_sample_ + i, step_ + 1})[0] < std::exp(-exponent)))
      return Status::ok();
    // Touched the band inside the step and came back: the touching time is not known; the step's middle is
    // the mean of a bridge's first passage to the order kept here.
    fraction = 0.5;
    by_bridge = true;
  }
  const double t_entry = t0 + fraction * dt;
  const double x_entry = stick_slip::hermite(x_[i], v_[i], x_end_[i], v_end, dt, fraction);
  double cutting = 0.0, capacity = 0.0;
  DRILLSIM_TRY(torque_one(i, t_entry, 0.0, true, cutting, &capacity));
  if (!stick_slip::holds(x_entry + c * w - cutting, capacity)) {  // eq 4.21: cannot hold, passes the band
    outcome = PathEntry::cannot_hold;
    return Status::ok();
  }
  contact_.enter_stick(i, t_entry, x_entry);
  if (by_bridge) ++bridge_entries_;
  // The rest of the step in stick (eq 4.21): x moves with the ground.
  const double t1 = t0 + dt;
  double cutting_end = 0.0, capacity_end = 0.0;
  DRILLSIM_TRY(torque_one(i, t1, 0.0, true, cutting_end, &capacity_end));
  x_[i] = x_entry + w * (t1 - t_entry);
  v_[i] = w;
  a_[i] = not_set;
  required_[i] = x_[i] + c * w - cutting_end;
  capacity_[i] = capacity_end;
  outcome = PathEntry::entered;
  return Status::ok();
}

Status BlockSimulation::commit_slip(std::size_t i, double t_end, double x_end, double v_end, double node_noise,
                                    double closing_impulse) {
  const double w = system_.stick_speed;
  double torque = 0.0;
  DRILLSIM_TRY(torque_one(i, t_end, speed_along(i, w - v_end), false, torque, nullptr));
  x_[i] = x_end;
  v_[i] = v_end;
  a_[i] = torque - system_.c * v_end - x_end + node_noise;  // eq 4.22 at the node, its noise included
  // Armed (eq 4.10) where the path point, not the node value before the impulse's second half, leaves the band.
  contact_.track(i, w - (v_end + closing_impulse));
  return Status::ok();
}

Status BlockSimulation::reflect_at_zero(std::size_t i, double t_end, double span, double v_start, double v_free,
                                        double closing_impulse, double x_end, bool& applied, double& v_out) {
  const double w = system_.stick_speed, c = system_.c, d = contact_.direction(i);
  // Speeds along the slip direction, s = d u, on the path points after the node impulses (eq 4.39; as in
  // enter_on_path): s0 at the start (clamped: a sample that has just left stick starts on the line), s1 the free
  // end after the second half of the impulse at t_end, without any reversal. The node values are not on the
  // speed's Brownian path (the mean of the values before and after an impulse), and testing u = 0 on them, with
  // a bridge between node values, left the exponential law's t2 moments and t13 stick mass moving with the step
  // (docs/path-integration.md section 6.1).
  const double s0 = std::max(0.0, d * (w - v_start)), s1 = d * (w - (v_free + closing_impulse));
  const double variance = noise_.intensity * span;  // G h: the speed's diffusion over the step (eq 4.35)
  if (!(variance > 0.0)) return Status::ok();
  if (s1 > 0.0 && 2.0 * s0 * s1 > 40.0 * variance) return Status::ok();  // e^-40: the bridge stays above 0
  double cutting = 0.0, capacity = 0.0;
  DRILLSIM_TRY(torque_one(i, t_end, 0.0, true, cutting, &capacity));
  const double required = x_end + c * w - cutting;
  if (stick_slip::holds(required, capacity)) return Status::ok();  // the rock can hold: a real reversal (eq 4.21)
  // Where the rock cannot hold the bit (|r| > f_s, eq 4.21) the friction reversed at u < 0 (eq 4.8) pushes the
  // path back with the drift b = mu + 2 f_k(0) >> sqrt(G / h): at the step's scale u = 0 reflects. Testing the
  // sign at the step ends only (and restarting a path from u = 0) misses the excursions inside a step: an
  // O(sqrt(h)) error (docs/path-integration.md section 2.2). Instead the step is the Skorokhod reflection of the
  // Brownian bridge from s0 to s1 (frozen drift, as in bridge_crossed): with the bridge's minimum m, drawn
  // exactly from P(m < y) = exp(-2 (s0 - y)(s1 - y) / (G h)) by one uniform, the push is L = max(0, -m) and the
  // reflected end s1 + L.
  // The finite reversed friction delivers that push below u = 0 in a time L / b (to leading order in 1 / b),
  // during which the forward drift mu of s is absent: a pause at the line. Its effect on the end speed is
  // -mu L / b (on x it is second order: v = omega~ there either way). The drifts are the torques at u = 0 on
  // either side (eq 4.22): s' = -d (T - c omega~ - x).
  double forward = 0.0, reversed = 0.0;
  constexpr double just_off_line = 1e-12;
  DRILLSIM_TRY(torque_one(i, t_end, speed_along(i, just_off_line), false, forward, nullptr));
  DRILLSIM_TRY(torque_one(i, t_end, -speed_along(i, just_off_line), false, reversed, nullptr));
  const double mu = -d * (forward - c * w - x_end), b = -d * (reversed - c * w - x_end);
  if (!(b > 0.0)) return Status::ok();  // the reversed friction does not push the path back: a real reversal
  const double u = uniforms({noise_.seed, noise_.bridge_stream, first_sample_ + i, step_ + 1})[1];
  const double minimum = 0.5 * (s0 + s1 - std::sqrt((s1 - s0) * (s1 - s0) - 2.0 * variance * std::log(u)));
  if (!(minimum < 0.0)) {  // did not reach u = 0: the bridge decides, not the sign of the smooth part's end
    v_out = v_free;        // the node value: the path point less the impulse's second half
    applied = true;
    return Status::ok();
  }
  const double push = -minimum;
  const double pause = push / b;
  const double s_end = std::max(0.0, s1 + push - mu * pause);
  v_out = w - d * s_end - closing_impulse;  // back to the node value; the next kick adds the impulse's second half
  applied = true;
  ++reflections_;
  return Status::ok();
}

// One step of one sample from its node state at t0, with transitions located and handled in order.
Status BlockSimulation::resolve(std::size_t i, double t0, double noise_start, double noise_end) {
  const double c = system_.c, w = system_.stick_speed, dt = dt_;
  const double t1 = t0 + dt;
  double tau = t0, x = x_[i], v = v_[i], a = a_[i], required = required_[i], capacity = capacity_[i];
  double closing_weight = 0.5 * dt;  // of the node impulse at t1 in the closing kick
  // The part of node t0's impulse that comes after the node: v + it is the path point (eq 4.39). Zero once the
  // sub-step starts inside the step (the speed there already carries it) or for a sample stuck at t0.
  double opening_impulse = contact_.sticking(i) ? 0.0 : 0.5 * dt * noise_start;
  for (int events = 0;; ++events) {
    const bool may_switch = events < max_events_per_step;
    if (!may_switch) ++event_limit_hits_;
    const double h = t1 - tau;
    if (contact_.sticking(i)) {
      // Stick: x moves with the ground; the required friction is linear in time, so the leave is exact.
      const double x_end = x + w * h;
      double cutting = 0.0, capacity_end = 0.0;
      DRILLSIM_TRY(torque_one(i, t1, 0.0, true, cutting, &capacity_end));
      const double required_end = x_end + c * w - cutting;
      const stick_slip::Located at =
          may_switch ? contact_.locate_stick(required, required_end, capacity, capacity_end) : stick_slip::Located{};
      if (at.event == stick_slip::Event::none) {
        x_[i] = x_end;
        v_[i] = w;
        a_[i] = not_set;
        required_[i] = required_end;
        capacity_[i] = capacity_end;
        return Status::ok();
      }
      const double t_leave = tau + at.fraction * h;
      x += w * (t_leave - tau);
      contact_.leave_stick(i, t_leave, x, at.direction);  // eq 4.23
      if (tau == t0) {                                    // stuck at the node: its node noise was not drawn
        DRILLSIM_TRY(noise_one(i, step_, noise_start));
        DRILLSIM_TRY(noise_one(i, step_ + 1, noise_end));
        noise_values_[i] = noise_end;  // the next step's node-start noise
      }
      // Noise acts in slip only (eq 4.22): now, the rest of node t0's window [t0, t0 + dt/2] after the leave;
      // at t1, only the part of its half-window [t1 - dt/2, t1] after the leave.
      v = w + std::max(0.0, t0 + 0.5 * dt - t_leave) * noise_start;
      closing_weight = std::min(0.5 * dt, t1 - t_leave);
      double torque = 0.0;
      DRILLSIM_TRY(torque_one(i, t_leave, speed_along(i, w - v), false, torque, nullptr));
      a = torque - c * v - x;
      tau = t_leave;
      opening_impulse = 0.0;
      continue;
    }
    // Slip sub-step of length h, first without the node's noise impulse at t1 (the smooth path), so that a
    // transition is located on a smooth path; the impulse (weight dt/2 whatever h is, less after a leave) comes
    // at t1 itself.
    const double divisor = 1.0 / (1.0 + 0.5 * c * h);
    const double v_half = v + 0.5 * h * a;
    const double x_end = x + h * v_half;
    double torque_end = 0.0;
    DRILLSIM_TRY(torque_one(i, t1, speed_along(i, w - (v + h * a)), false, torque_end, nullptr));
    const double v_smooth = (v_half + 0.5 * h * (torque_end - x_end)) * divisor;
    const double a_smooth = torque_end - c * v_smooth - x_end;
    if (noise_.bridge && !contact_.armed(i) && may_switch) {  // e.g. the rest of the step after a leave
      bool reflected = false;
      double v_reflected = 0.0;
      const double v_free = v_smooth + closing_weight * noise_end * divisor;
      DRILLSIM_TRY(
          reflect_at_zero(i, t1, h, v + opening_impulse, v_free, 0.5 * dt * noise_end, x_end, reflected, v_reflected));
      if (reflected) return commit_slip(i, t1, x_end, v_reflected, noise_end, 0.5 * dt * noise_end);
    }
    stick_slip::Located at = may_switch ? contact_.locate_slip(i, w - v, w - v_smooth) : stick_slip::Located{};
    // The speed along the slip direction, d u, has rate -d a: refine the linear location with the cubic
    // through both ends' speeds and accelerations (O(h^4) location; the integrator's O(h^2) remains).
    const double d = contact_.direction(i);
    const auto refine = [&](double level) {
      at.fraction = stick_slip::refine_crossing(d * (w - v) - level, d * (w - v_smooth) - level, -d * a * h,
                                                -d * a_smooth * h, at.fraction);
    };
    if (at.event == stick_slip::Event::reach_band) {
      refine(system_.tolerance);
      const double t_band = tau + at.fraction * h;
      const double x_band = stick_slip::hermite(x, v, x_end, v_smooth, h, at.fraction);
      double cutting = 0.0, capacity_band = 0.0;
      DRILLSIM_TRY(torque_one(i, t_band, 0.0, true, cutting, &capacity_band));
      const double required_band = x_band + c * w - cutting;
      if (stick_slip::holds(required_band, capacity_band)) {  // eqs 4.10, 4.21
        contact_.enter_stick(i, t_band, x_band);
        x = x_band;
        v = w;
        required = required_band;
        capacity = capacity_band;
        tau = t_band;
        opening_impulse = 0.0;
        continue;
      }
      contact_.pass_band(i);
      at = contact_.locate_slip(i, w - v, w - v_smooth);  // disarmed: does u also cross zero in this step?
    }
    if (at.event == stick_slip::Event::reverse) {
      refine(0.0);
      const double t_zero = tau + at.fraction * h;
      x = stick_slip::hermite(x, v, x_end, v_smooth, h, at.fraction);
      v = stick_slip::lerp(v, v_smooth, at.fraction);
      contact_.reverse(i);  // the friction changes sign (eq 4.8)
      double torque = 0.0;
      DRILLSIM_TRY(torque_one(i, t_zero, speed_along(i, w - v), false, torque, nullptr));
      a = torque - c * v - x;
      tau = t_zero;
      opening_impulse = 0.0;
      continue;
    }
    // The node's noise impulse; a transition it causes happens at t1 exactly.
    const double v_end = v_smooth + closing_weight * noise_end * divisor;
    at = may_switch ? contact_.locate_slip(i, w - v_smooth, w - v_end) : stick_slip::Located{};
    if (at.event == stick_slip::Event::reach_band) {
      double cutting = 0.0, capacity_end = 0.0;
      DRILLSIM_TRY(torque_one(i, t1, 0.0, true, cutting, &capacity_end));
      const double required_end = x_end + c * w - cutting;
      if (stick_slip::holds(required_end, capacity_end)) {
        contact_.enter_stick(i, t1, x_end);
        x_[i] = x_end;
        v_[i] = w;
        a_[i] = not_set;
        required_[i] = required_end;
        capacity_[i] = capacity_end;
        return Status::ok();
      }
      contact_.pass_band(i);
      at = contact_.locate_slip(i, w - v_smooth, w - v_end);
    }
    if (at.event == stick_slip::Event::reverse) {
      contact_.reverse(i);
      DRILLSIM_TRY(torque_one(i, t1, speed_along(i, w - v_end), false, torque_end, nullptr));
    }
    x_[i] = x_end;
    v_[i] = v_end;
    a_[i] = torque_end - c * v_end - x_end + noise_end;
    contact_.track(i, w - v_end);
    return Status::ok();
  }
}

}  // namespace drillsim::sdof
