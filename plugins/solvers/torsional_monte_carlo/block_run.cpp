#include "block_run.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <drillsim/random_block.hpp>
#include <drillsim/stick_slip.hpp>
#include <limits>
#include <memory>
#include <string>

namespace drillsim::torsional {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// Samples stepped together (bench/bench_torsional_fem.cpp: BM_integrator_only/32 against /100).
constexpr std::size_t sub_block_samples = 32;
// Steps a sub-block runs before the next one takes over (run_block).
constexpr std::size_t time_tile = 256;
namespace ss = stick_slip;

/// A transition decided inside a step; logged after the step, when the bit angle at its end is known.
struct Pending {
  std::size_t sample;
  ss::Transition kind;
  double time, fraction;
  int direction;
};

/// What close_samples() reads and writes: the step's gains, the per-step flags and the per-sample arrays.
struct CloseLanes {
  std::size_t count = 0;
  double h = 0.0, h_lock = 0.0, harmonic_cutting = 0.0, tolerance = 0.0;
  bool harmonic_in_stick = false, noise_in_stick = false;
  const std::uint8_t* sticking = nullptr;
  const std::uint8_t* armed = nullptr;
  const std::int8_t* slip_direction = nullptr;
  const double *free_speed = nullptr, *free_lock_speed = nullptr, *predicted = nullptr, *noise = nullptr;
  const double *speed_previous = nullptr, *law_torque = nullptr, *law_slope = nullptr, *law_capacity = nullptr;
  double *torque = nullptr, *speed = nullptr, *work = nullptr, *required_previous = nullptr;
  double* capacity_previous = nullptr;
  std::uint8_t* flags = nullptr;
  std::int8_t* directions = nullptr;
};

// The per-sample passes of a step, one copy per instruction-set level (block_run_kernels.inc), picked by
// drillsim/random_block.hpp's active_simd_level() (DRILLSIM_ISA forces it).
#define DRILLSIM_ISA_KERNELS "block_run_kernels.inc"
#include <drillsim/isa_copies.inc>

void predict_law_speeds(std::size_t count, double h, const std::uint8_t* sticking, const std::int8_t* direction,
                        const double* free, const double* previous, double* predicted, double* law_speed) noexcept {
  DRILLSIM_ISA_DISPATCH(predict_law_speeds, count, h, sticking, direction, free, previous, predicted, law_speed);
}

std::size_t close_samples(const CloseLanes& lanes) noexcept { DRILLSIM_ISA_DISPATCH(close_samples, lanes); }

void linear_torques(std::size_t count, double h, const double* noise, const double* free_speed, double* torque,
                    double* speed) noexcept {
  DRILLSIM_ISA_DISPATCH(linear_torques, count, h, noise, free_speed, torque, speed);
}

void subtract_from(std::size_t count, double value, const double* in, double* out) noexcept {
  DRILLSIM_ISA_DISPATCH(subtract_from, count, value, in, out);
}

void scale(std::size_t count, double factor, const double* in, double* out) noexcept {
  DRILLSIM_ISA_DISPATCH(scale, count, factor, in, out);
}

class BlockSimulation {
 public:
  BlockSimulation(const StringSetup& setup, const RunOptions& options, std::uint64_t first_sample, std::size_t count,
                  bool with_noise)
      : setup_(setup),
        options_(options),
        first_(first_sample),
        count_(count),
        with_noise_(with_noise),
        // A sample logs at most one transition a step, so a run of N steps never needs more than N + 1 entries;
        // the log still grows past the reserve (nothing is dropped).
        contact_(count, setup.tolerance > 0.0 ? setup.tolerance : 1.0,
                 std::min(options.log_capacity, options.steps + 1), ss::LogGrowth::grow),
        torque_(count, 0.0),
        torque_previous_(count, 0.0),
        speed_(count, 0.0),
        speed_previous_(count, 0.0),
        required_previous_(count, nan),
        capacity_previous_(count, nan),
        angle_(count, 0.0),
        angle_previous_(count, 0.0),
        free_speed_(count),
        free_lock_(count),
        predicted_(count),
        law_speed_(count),
        law_torque_(count),
        law_slope_(count),
        law_capacity_(count),
        noise_(count, 0.0),
        weight_(count, setup.weight_on_bit),
        forces_(count),
        flags_(count, 0),
        directions_(count, 1),
        work_(count) {
    if (setup.bit_torque != nullptr) noise_state_.assign(count * setup.bit_torque->state_size(), 0.0);
    forces_.assign(count * setup.system.interface_dofs.size(), 0.0);
    if (setup.controlled) {
      motor_torque_.assign(count, 0.0);
      measured_speed_.assign(count, 0.0);
      surface_torque_.assign(count, 0.0);
      surface_torque_start_.assign(count, 0.0);
      saturation_.assign(count, 0);
      top_error_max_.assign(count, 0.0);
      torque_change_max_.assign(count, 0.0);
      control_state_.assign(count * setup.controller->state_size(), 0.0);
      // The top's row of K and C within the band: the string's torque on the drive.
      const auto top = static_cast<Eigen::Index>(setup.top);
      for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(setup.dofs); ++j)
        if (setup.system.stiffness(top, j) != 0.0 || setup.system.damping(top, j) != 0.0)
          top_row_.push_back(
              {static_cast<std::size_t>(j), setup.system.stiffness(top, j), setup.system.damping(top, j)});
    }
  }

  Status start();
  /// Steps [begin, end) of the force instants, recording the outputs that fall in them; `harmonic[j - begin]` is
  /// the full harmonic cutting torque a + b sin(N omega t_j) of eq 3.5 (shared by every sub-block of a block).
  Status advance(std::size_t begin, std::size_t end, const double* harmonic, double* out);
  Status finish(double* out);
  void copy_log(std::vector<TransitionRecord>& log) const {
    log.clear();
    for (std::size_t k = 0; k < contact_.logged(0); ++k)
      log.push_back({contact_.log_times(0)[k], contact_.log_positions(0)[k],
                     contact_.log_kinds(0)[k] == static_cast<std::int8_t>(ss::Transition::leave_stick)});
  }

 private:
  Status step(std::size_t j, double tau, double harmonic_cutting);
  Status draw_noise();  // the noise of step noise_step_, once per step
  Status evaluate_one(std::size_t s, double tau, double speed, bool stuck, double& torque, double& slope,
                      double& capacity) const noexcept;
  Status solve_slip(std::size_t s, double tau, int direction);
  void measure(double time);    // top speed and surface torque of the last completed step
  Status control(double time);  // the motor torque of this step
  void correct_free(double* speed, const double* gain_row) const;  // + gain(bit, top) T_m
  void record(std::size_t output, double* out) const;
  void summarise(double* out) const;

  const StringSetup& setup_;
  const RunOptions& options_;
  std::uint64_t first_;
  std::size_t count_;
  bool with_noise_;
  std::unique_ptr<IntegratorBlock> block_;
  ss::ContactBlock contact_;
  bool initially_sticking_ = true;
  // Per sample: bit torque T (seed sign) and relative speed u at the current / previous force instant, the
  // required friction and static capacity at the previous instant (stick), the bit angle (seed frame).
  std::vector<double> torque_, torque_previous_, speed_, speed_previous_, required_previous_, capacity_previous_;
  std::vector<double> angle_, angle_previous_;
  // Per-step work arrays.
  std::vector<double> free_speed_, free_lock_, predicted_, law_speed_, law_torque_, law_slope_, law_capacity_;
  std::vector<double> noise_, noise_state_, weight_, forces_, static_coefficient_;
  std::vector<std::uint8_t> flags_;
  std::vector<std::int8_t> directions_;
  std::vector<double> work_, load_;
  std::vector<Pending> pending_;
  std::size_t noise_step_ = 0;
  bool noise_drawn_ = false;
  // A controlled top: the controller's state and what it reads and sets, per sample.
  struct RowEntry {
    std::size_t dof;
    double stiffness, damping;
  };
  std::vector<RowEntry> top_row_;
  std::vector<double> motor_torque_, measured_speed_, surface_torque_, surface_torque_start_, control_state_;
  std::vector<double> top_error_max_, torque_change_max_, measured_angle_, measured_rate_;
  std::vector<std::uint64_t> saturation_;
  std::vector<double> momentum_;
  DelayLine bit_speed_line_;
};

void BlockSimulation::measure(double time) {
  const double omega = setup_.top_speed;
  measured_angle_.resize(count_);
  measured_rate_.resize(count_);
  std::fill(surface_torque_.begin(), surface_torque_.end(), 0.0);
  for (const RowEntry& e : top_row_) {
    block_->displacement(e.dof, measured_angle_.data());
    block_->velocity(e.dof, measured_rate_.data());
    for (std::size_t s = 0; s < count_; ++s)
      surface_torque_[s] += e.stiffness * (measured_angle_[s] - omega * time) + e.damping * (measured_rate_[s] - omega);
  }
  block_->velocity(setup_.top, measured_speed_.data());
}

Status BlockSimulation::control(double time) {
  measure(time);
  ControllerBlock b;
  b.samples = count_;
  b.time = time;
  b.dt = setup_.dt;
  b.top_speed = measured_speed_.data();
  b.surface_torque = surface_torque_.data();
  // The bit's speed u (the real frame's absolute speed) at the same instant, through the delay line.
  if (setup_.controller->uses_bit_speed()) b.bit_speed = bit_speed_line_.push(speed_.data());
  b.state = control_state_.data();
  b.motor_torque = motor_torque_.data();
  b.saturation_steps = saturation_.data();
  DRILLSIM_TRY(setup_.controller->control(b));
  const bool in_window = time >= options_.analysis_start;  // the top's speed error after the start-up
  for (std::size_t s = 0; s < count_; ++s) {
    if (in_window) top_error_max_[s] = std::max(top_error_max_[s], std::abs(measured_speed_[s] - setup_.top_speed));
    torque_change_max_[s] = std::max(torque_change_max_[s], std::abs(surface_torque_[s] - surface_torque_start_[s]));
  }
  return Status::ok();
}

void BlockSimulation::correct_free(double* speed, const double* gain_row) const {
  const double gain = gain_row[1];  // row-major 2 x 2: d (bit quantity) / d T_m
  for (std::size_t s = 0; s < count_; ++s) speed[s] += gain * motor_torque_[s];
}

Status BlockSimulation::draw_noise() {
  if (noise_drawn_) return Status::ok();
  noise_drawn_ = true;
  if (setup_.bit_torque == nullptr) return Status::ok();
  if (!with_noise_) {
    std::fill(noise_.begin(), noise_.end(), setup_.bit_torque->mean(setup_.dt));
    return Status::ok();
  }
  RandomRequest request;
  request.seed = setup_.seed;
  request.stream = setup_.bit_torque_stream;
  request.first_sample = first_;
  request.sample_count = count_;
  request.step = noise_step_;
  request.dt = setup_.dt;
  request.state = noise_state_.empty() ? nullptr : noise_state_.data();
  request.values = noise_.data();
  return setup_.bit_torque->draw(request);
}

Status BlockSimulation::evaluate_one(std::size_t s, double tau, double speed, bool stuck, double& torque, double& slope,
                                     double& capacity) const noexcept {
  const std::uint8_t flag = stuck ? 1 : 0;
  BitRockRequest r;
  r.count = 1;
  r.time = tau;
  r.top_speed = setup_.top_speed;
  r.angular_velocity = &speed;
  r.sticking = &flag;
  r.friction = setup_.friction;
  r.static_coefficient = static_coefficient_.empty() ? nullptr : static_coefficient_.data() + s;
  r.applied_weight_on_bit = weight_.data() + s;
  r.torque_on_bit = &torque;
  r.torque_on_bit_speed_slope = &slope;
  r.static_torque_capacity = &capacity;
  return setup_.bit_law->evaluate(r);
}

// The slip torque of one sample in `direction`, solved implicitly with the step (see block_run.hpp).
Status BlockSimulation::solve_slip(std::size_t s, double tau, int direction) {
  const double h = setup_.plan->velocity_gain()[0];
  const double predicted = free_speed_[s] - h * torque_previous_[s];
  double torque = 0.0, slope = 0.0, capacity = 0.0;
  DRILLSIM_TRY(evaluate_one(s, tau, std::copysign(std::abs(predicted), static_cast<double>(direction)), false, torque,
                            slope, capacity));
  const double denominator = 1.0 + slope * h;
  const double linear = torque + noise_[s] - slope * predicted;  // T_law(u*) - slope u* + xi
  torque_[s] = denominator > 0.0 ? (linear + slope * free_speed_[s]) / denominator : torque + noise_[s];
  speed_[s] = free_speed_[s] - h * torque_[s];
  return Status::ok();
}

Status BlockSimulation::start() {
  const IntegrationPlan& plan = *setup_.plan;
  DRILLSIM_TRY(plan.make_block(count_, block_));
  const std::size_t n = setup_.dofs, bit = setup_.bit;
  const double omega = setup_.top_speed;
  std::vector<double> y(n * count_, 0.0), v(n * count_, 0.0);

  const bool stuck = options_.initial == InitialState::rest && setup_.bit_law != nullptr;
  initially_sticking_ = stuck;
  double start_torque = 0.0, start_speed = 0.0;
  if (options_.initial == InitialState::rest) {
    // At rest in the real frame: theta = 0, theta' = 0; in the seed's frame q = Omega t - theta, q' = Omega.
    if (!setup_.real_frame) std::fill(v.begin(), v.end(), omega);
    // A controlled top starts as the seed's prescribed one: the drive at the set speed, the string at rest.
    if (setup_.controlled) std::fill(v.begin() + setup_.top * count_, v.begin() + (setup_.top + 1) * count_, omega);
    start_speed = 0.0;
  } else {
    // Static twist under the slip torque at u = Omega (the cutting torque at t = 0 plus the kinetic friction),
    // K q = T0 e_bit, rotating rigidly at Omega.
    if (setup_.bit_law != nullptr) {
      double slope = 0.0, capacity = 0.0;
      DRILLSIM_TRY(evaluate_one(0, 0.0, omega, false, start_torque, slope, capacity));
    } else if (setup_.bit_torque != nullptr) {
      start_torque = setup_.bit_torque->mean(setup_.dt);
    }
    Eigen::VectorXd load = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    load(static_cast<Eigen::Index>(bit)) = start_torque;
    Eigen::VectorXd twist;
    if (setup_.controlled) {
      // A free top makes K singular (the rigid rotation): the twist with the top held at 0, K_rr q_r = T0 e_bit.
      const auto top = static_cast<Eigen::Index>(setup_.top), size = static_cast<Eigen::Index>(n);
      Eigen::MatrixXd reduced(size - 1, size - 1);
      Eigen::VectorXd reduced_load(size - 1);
      const auto full = [top](Eigen::Index i) { return i < top ? i : i + 1; };
      for (Eigen::Index i = 0; i + 1 < size; ++i) {
        reduced_load(i) = load(full(i));
        for (Eigen::Index k = 0; k + 1 < size; ++k) reduced(i, k) = setup_.system.stiffness(full(i), full(k));
      }
      const Eigen::VectorXd solved = reduced.ldlt().solve(reduced_load);
      twist = Eigen::VectorXd::Zero(size);
      for (Eigen::Index i = 0; i + 1 < size; ++i) twist(full(i)) = solved(i);
    } else {
      twist = setup_.system.stiffness.ldlt().solve(load);
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t s = 0; s < count_; ++s) {
        y[i * count_ + s] =
            setup_.real_frame ? -twist(static_cast<Eigen::Index>(i)) : twist(static_cast<Eigen::Index>(i));
        v[i * count_ + s] = setup_.real_frame ? omega : 0.0;
      }
    start_speed = omega;
  }
  // mu1 per sample (after the initial state, which uses the law's nominal mu1).
  if (setup_.static_friction != nullptr) {
    static_coefficient_.assign(count_, 0.0);
    RandomRequest request;
    request.seed = setup_.seed;
    request.stream = setup_.static_friction_stream;
    request.first_sample = first_;
    request.sample_count = count_;
    request.step = 0;
    request.dt = setup_.dt;
    request.values = static_coefficient_.data();
    if (with_noise_) {
      DRILLSIM_TRY(setup_.static_friction->draw(request));
    } else {
      std::fill(static_coefficient_.begin(), static_coefficient_.end(), setup_.static_friction->mean(setup_.dt));
    }
  }

  if (setup_.real_frame) setup_.drive(0.0, load_);
  block_->start(y.data(), v.data(), setup_.real_frame ? load_.data() : nullptr);
  for (std::size_t s = 0; s < count_; ++s) {
    if (stuck)
      contact_.start_in_stick(s);
    else
      contact_.start_in_slip(s, 1, start_speed > contact_.tolerance());
    speed_[s] = speed_previous_[s] = start_speed;
    torque_[s] = torque_previous_[s] = start_torque;
    angle_[s] = angle_previous_[s] = setup_.seed_angle(y[bit * count_ + s], 0.0);
  }
  if (setup_.controlled) {
    measure(0.0);
    surface_torque_start_ = surface_torque_;
    // From rest there is no torque to hold yet; in steady slip the drive holds the string's torque T_s(0) = T0.
    const std::vector<double> held =
        options_.initial == InitialState::rest ? std::vector<double>(count_, 0.0) : surface_torque_;
    DRILLSIM_TRY(setup_.controller->initialise(count_, held.data(), control_state_.data()));
    if (setup_.controller->uses_bit_speed())
      bit_speed_line_ = DelayLine(count_, setup_.bit_speed_delay_steps, speed_.data());
  }
  return Status::ok();
}

Status BlockSimulation::step(std::size_t j, double tau, double harmonic_cutting) {
  const IntegrationPlan& plan = *setup_.plan;
  const double dt = setup_.dt, h = plan.velocity_gain()[0], h_lock = plan.lock_gain()[0];
  const double sign = setup_.sign();
  const double* load = nullptr;
  if (setup_.real_frame) {
    setup_.drive(tau, load_);
    load = load_.data();
  }
  if (setup_.controlled) DRILLSIM_TRY(control(j == 0 ? 0.0 : tau - dt));
  block_->predict(load);
  const double* free_velocity = block_->free_velocity(0);
  const double* free_lock = block_->free_lock_speed(0);

  // The noise acts in slip only (unless noise_in_stick); a memoryless input need not be drawn at a step where
  // every sample sticks (its values are keyed by step, so the other steps' values do not change), unless a
  // sample leaves stick in it (draw_noise() is then called from the event pass).
  noise_step_ = j;
  noise_drawn_ = false;
  bool any_slip = setup_.bit_law == nullptr || options_.noise_in_stick || !noise_state_.empty();
  for (std::size_t s = 0; s < count_ && !any_slip; ++s) any_slip = !contact_.sticking(s);
  if (any_slip) DRILLSIM_TRY(draw_noise());

  {
    // u = u_free - h T and u_lock = u_lock_free - h_lock T, relative to the rock (StringSetup::relative_speed)
    // with the frame tested once, not per sample.
    double* speed = free_speed_.data();
    double* lock = free_lock_.data();
    if (setup_.real_frame) {
      std::copy(free_velocity, free_velocity + count_, speed);
      std::copy(free_lock, free_lock + count_, lock);
    } else {
      subtract_from(count_, setup_.top_speed, free_velocity, speed);
      subtract_from(count_, setup_.top_speed, free_lock, lock);
    }
  }
  if (setup_.controlled) {  // the real frame: u is the bit's absolute speed, shifted by this step's T_m
    correct_free(free_speed_.data(), plan.velocity_gain());
    correct_free(free_lock_.data(), plan.lock_gain());
  }

  pending_.clear();
  if (setup_.bit_law == nullptr) {
    // A linear string: the bit torque is the random input alone.
    linear_torques(count_, h, noise_.data(), free_speed_.data(), torque_.data(), speed_.data());
  } else {
    predict_law_speeds(count_, h, contact_.sticking_flags(), contact_.directions(), free_speed_.data(),
                       torque_previous_.data(), predicted_.data(), law_speed_.data());
    BitRockRequest r;
    r.count = count_;
    r.time = tau;
    r.top_speed = setup_.top_speed;
    r.angular_velocity = law_speed_.data();
    r.sticking = contact_.sticking_flags();
    r.friction = setup_.friction;
    r.static_coefficient = static_coefficient_.empty() ? nullptr : static_coefficient_.data();
    r.applied_weight_on_bit = weight_.data();
    r.torque_on_bit = law_torque_.data();
    r.torque_on_bit_speed_slope = law_slope_.data();
    r.static_torque_capacity = law_capacity_.data();
    DRILLSIM_TRY(setup_.bit_law->evaluate(r));

    // The full harmonic cutting torque in stick (eq 3.5), `harmonic_cutting`, is the same for every sample at
    // tau: one sin per step for the whole block (run_block), not one per sticking sample or per sub-block.
    const std::size_t flagged = close_samples({count_,
                                               h,
                                               h_lock,
                                               harmonic_cutting,
                                               contact_.tolerance(),
                                               setup_.harmonic_in_stick,
                                               options_.noise_in_stick,
                                               contact_.sticking_flags(),
                                               contact_.armed_flags(),
                                               contact_.directions(),
                                               free_speed_.data(),
                                               free_lock_.data(),
                                               predicted_.data(),
                                               noise_.data(),
                                               speed_previous_.data(),
                                               law_torque_.data(),
                                               law_slope_.data(),
                                               law_capacity_.data(),
                                               torque_.data(),
                                               speed_.data(),
                                               work_.data(),
                                               required_previous_.data(),
                                               capacity_previous_.data(),
                                               flags_.data(),
                                               directions_.data()});

    if (flagged > 0) {
      for (std::size_t s = 0; s < count_; ++s) {
        if (flags_[s] == 1) {
          // Stick breaks (eq 3.6: the friction needed exceeds W r_b mu1): slip from this step on.
          const int direction = directions_[s];
          DRILLSIM_TRY(draw_noise());
          pending_.push_back({s, ss::Transition::leave_stick, tau - dt + work_[s] * dt, work_[s], direction});
          DRILLSIM_TRY(solve_slip(s, tau, direction));
          required_previous_[s] = capacity_previous_[s] = nan;
        } else if (flags_[s] == 2) {
          ss::Located at = contact_.locate_slip(s, speed_previous_[s], speed_[s]);
          if (at.event == ss::Event::reach_band) {
            double cutting = 0.0, slope = 0.0, capacity = 0.0;
            DRILLSIM_TRY(evaluate_one(s, tau, 0.0, true, cutting, slope, capacity));
            // Whether the rock can hold the bit: the torque that keeps the bit at a constant speed (zero
            // acceleration), not the impulse of this step that takes up the remaining |u| <= e.
            const double free_acceleration = block_->free_acceleration(0)[s] +
                                             (setup_.controlled ? plan.acceleration_gain()[1] * motor_torque_[s] : 0.0);
            const double sustained = -sign * free_acceleration / plan.acceleration_gain()[0];
            const double required = sustained - (setup_.harmonic_in_stick ? harmonic_cutting : cutting) -
                                    (options_.noise_in_stick ? noise_[s] : 0.0);
            if (ss::holds(required, capacity)) {  // eqs 3.7, 4.21: the band is reached and the rock holds the bit
              pending_.push_back({s, ss::Transition::enter_stick, tau - dt + at.fraction * dt, at.fraction, 0});
              torque_[s] = free_lock_[s] / h_lock;  // locks the bit (with the impulse)
              speed_[s] = 0.0;
              required_previous_[s] = required;
              capacity_previous_[s] = capacity;
              continue;
            }
            contact_.pass_band(s);
            at = contact_.locate_slip(s, speed_previous_[s], speed_[s]);
          }
          if (at.event == ss::Event::reverse) {
            contact_.reverse(s);  // the friction changes sign with u (eq 4.8's sgn)
            DRILLSIM_TRY(solve_slip(s, tau, contact_.direction(s)));
          }
        }
      }
    }
  }

  scale(count_, sign, torque_.data(), forces_.data());
  if (setup_.controlled) std::copy(motor_torque_.begin(), motor_torque_.end(), forces_.begin() + count_);
  block_->complete(forces_.data());
  block_->displacement(setup_.bit, work_.data());
  {
    // The bit angle in the seed's frame (StringSetup::seed_angle), the frame tested once.
    const double* y = work_.data();
    double* angle = angle_.data();
    std::copy(angle, angle + count_, angle_previous_.data());
    if (setup_.real_frame) {
      subtract_from(count_, setup_.top_speed * tau, y, angle);
    } else {
      std::copy(y, y + count_, angle);
    }
  }
  for (const Pending& p : pending_) {
    const double position = ss::lerp(angle_previous_[p.sample], angle_[p.sample], p.fraction);
    if (p.kind == ss::Transition::leave_stick)
      contact_.leave_stick(p.sample, p.time, position, p.direction);
    else
      contact_.enter_stick(p.sample, p.time, position);
  }
  if (setup_.bit_law != nullptr) block_->hold(0, contact_.sticking_flags());  // held through this step
  for (std::size_t s = 0; s < count_; ++s)
    if (!contact_.sticking(s)) contact_.track(s, speed_[s]);
  std::copy(speed_.begin(), speed_.end(), speed_previous_.begin());
  std::copy(torque_.begin(), torque_.end(), torque_previous_.begin());
  return Status::ok();
}

void BlockSimulation::record(std::size_t output, double* out) const {
  const std::size_t values = values_per_sample(options_), points = options_.output_count;
  for (std::size_t s = 0; s < count_; ++s) {
    double* row = out + s * values;
    row[output] = angle_[s];
    row[points + output] = setup_.top_speed - speed_[s];  // q'_b in the seed's frame
    row[2 * points + output] = contact_.sticking(s) ? 1.0 : 0.0;
  }
}

void BlockSimulation::summarise(double* out) const {
  const std::size_t values = values_per_sample(options_), points = options_.output_count;
  const double end = static_cast<double>(options_.steps) * setup_.dt;
  const double begin = options_.analysis_start;
  for (std::size_t s = 0; s < count_; ++s) {
    double* summary = out + s * values + 3 * points;
    std::fill(summary, summary + summary_size, nan);
    const std::size_t n = contact_.logged(s);
    const double* times = contact_.log_times(s);
    const std::int8_t* kinds = contact_.log_kinds(s);
    const auto is_leave = [&](std::size_t k) {
      return kinds[k] == static_cast<std::int8_t>(ss::Transition::leave_stick);
    };
    // Phase at the start of the window, then the cycles inside it (the shared cycle reader).
    std::size_t first = 0;
    bool sticking = initially_sticking_;
    while (first < n && times[first] < begin) sticking = !is_leave(first++);
    const ss::CycleSummary cycles = ss::summarize_cycles(times + first, kinds + first, n - first, sticking, begin, end);
    summary[stick_time] = cycles.stick_time;
    summary[stick_fraction] = end > begin ? cycles.stick_time / (end - begin) : nan;
    summary[stick_ratio] = cycles.complete_cycles > 0 ? cycles.stick_ratio : nan;
    summary[leaves] = static_cast<double>(cycles.leaves);
    summary[entries] = static_cast<double>(cycles.entries);
    summary[lost_transitions] = static_cast<double>(contact_.transition_count(s) - n);
    if (setup_.controlled) {
      summary[saturated_steps] = static_cast<double>(saturation_[s]);
      summary[top_speed_error_max] = top_error_max_[s];
      summary[surface_torque_change] = torque_change_max_[s];
      summary[angular_momentum_end] = momentum_[s];
    }
    // Slips: a leave followed by an entry, and a last leave whose slip is still running at the end (open: it can
    // mark the end of a period, never a representative slip).
    std::vector<std::size_t> leave_at;
    std::vector<double> slip;
    double longest = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!is_leave(k)) continue;
      const bool closed = k + 1 < n;  // a leave is followed by an entry or nothing
      leave_at.push_back(k);
      slip.push_back((closed ? times[k + 1] : end) - times[k]);
      if (closed && times[k] >= begin) longest = std::max(longest, slip.back());
    }
    const auto is_open = [&](std::size_t c) { return leave_at[c] + 1 >= n; };
    summary[longest_slip] = longest > 0.0 ? longest : nan;
    const double threshold =
        options_.minimum_slip >= 0.0 ? options_.minimum_slip : options_.representative_fraction * longest;
    std::size_t main = 0;
    for (std::size_t c = 0; c < leave_at.size(); ++c)
      if (times[leave_at[c]] >= begin && slip[c] >= threshold && slip[c] > 0.0) ++main;
    summary[main_slips] = static_cast<double>(main);
    std::size_t best = leave_at.size();
    for (std::size_t c = 0; c < leave_at.size(); ++c) {
      if (is_open(c) || times[leave_at[c]] < begin || !(slip[c] >= threshold) || !(slip[c] > 0.0)) continue;
      if (best == leave_at.size() || std::abs(times[leave_at[c]] - options_.leave_reference) <
                                         std::abs(times[leave_at[best]] - options_.leave_reference))
        best = c;
    }
    if (best < leave_at.size()) {
      const std::size_t k = leave_at[best];
      summary[leave_near] = times[k];
      summary[enter_near] = times[k + 1];
      summary[slip_duration] = slip[best];
      for (std::size_t c = best + 1; c < leave_at.size(); ++c)
        if (slip[c] >= threshold) {
          summary[period] = times[leave_at[c]] - times[k];
          summary[stick_duration] = times[leave_at[c]] - times[k + 1];
          break;
        }
    }
  }
}

Status BlockSimulation::advance(std::size_t begin, std::size_t end, const double* harmonic, double* out) {
  const double dt = setup_.dt;
  const std::size_t first_step = setup_.plan->force_instant() > 0.5 ? 1 : 0;
  const std::size_t stride = options_.output_stride;
  for (std::size_t j = begin; j < end; ++j) {
    const double tau = static_cast<double>(j) * dt;
    if (j >= first_step) DRILLSIM_TRY(step(j, tau, harmonic[j - begin]));
    if (j % stride == 0 && j >= options_.output_first) {
      const std::size_t output = (j - options_.output_first) / stride;
      if (output < options_.output_count) {
        if (!block_->finite())
          return Status::error(StatusCode::diverged, "the response is not finite at t = " + std::to_string(tau) +
                                                         " s (samples " + std::to_string(first_) + ".." +
                                                         std::to_string(first_ + count_ - 1) + ")");
        record(output, out);
      }
    }
    if ((j & 4095) == 0 && options_.context != nullptr && options_.context->stop_requested())
      return Status::error(StatusCode::cancelled, "interrupted");
  }
  return Status::ok();
}

Status BlockSimulation::finish(double* out) {
  if (setup_.controlled) {
    // 1' M q' at the end: the angular momentum of string and drive, for the momentum balance (tests/fem).
    const auto n = static_cast<Eigen::Index>(setup_.dofs);
    std::vector<double> rates(count_);
    momentum_.assign(count_, 0.0);
    const Eigen::VectorXd column_sums = setup_.system.mass.colwise().sum().transpose();
    for (Eigen::Index j = 0; j < n; ++j) {
      block_->velocity(static_cast<std::size_t>(j), rates.data());
      for (std::size_t s = 0; s < count_; ++s) momentum_[s] += column_sums(j) * rates[s];
    }
  }
  summarise(out);
  return Status::ok();
}

}  // namespace

Status run_block(const StringSetup& setup, const RunOptions& options, std::uint64_t first_sample, std::size_t count,
                 bool with_noise, double* out, std::vector<TransitionRecord>* log) noexcept {
  if (setup.controlled && setup.controller == nullptr)  // make_setup() without attach_controller()
    return Status::invalid("torsional_monte_carlo: the model's top is controlled and no controller is attached");
  try {
    // The block runs as sub-blocks of sub_block_samples (the last one takes the remainder): a sub-block's
    // integrator state (q, q_next, d, d_old, x: 5 x 30 DOFs x 32 samples x 8 B = 38 KiB for the seed's string)
    // stays in L1 through a step, a block of 100 does not. Every sample is a pure function of its own keys, so
    // the split changes no bit (tests/fem: block sizes).
    // The sub-blocks advance together in tiles of time_tile steps, each through the whole tile in turn (its state
    // stays in L1 through a tile), so that the harmonic cutting torque (one sin) is evaluated once a step for the
    // block, not once per sub-block.
    const std::size_t values = values_per_sample(options);
    const std::size_t parts = std::max<std::size_t>(1, count / sub_block_samples);
    std::vector<std::unique_ptr<BlockSimulation>> simulations;
    for (std::size_t part = 0; part < parts; ++part) {
      const std::size_t begin = part * sub_block_samples;
      const std::size_t size = part + 1 < parts ? sub_block_samples : count - begin;
      simulations.push_back(std::make_unique<BlockSimulation>(setup, options, first_sample + begin, size, with_noise));
      DRILLSIM_TRY(simulations.back()->start());
    }
    std::vector<double> harmonic(time_tile, 0.0);
    for (std::size_t begin = 0; begin <= options.steps; begin += time_tile) {
      const std::size_t end = std::min(begin + time_tile, options.steps + 1);
      if (setup.harmonic_in_stick)
        for (std::size_t j = begin; j < end; ++j)
          harmonic[j - begin] = setup.stick_cutting(static_cast<double>(j) * setup.dt, 0.0);
      for (std::size_t part = 0; part < parts; ++part)
        DRILLSIM_TRY(simulations[part]->advance(begin, end, harmonic.data(), out + part * sub_block_samples * values));
    }
    for (std::size_t part = 0; part < parts; ++part) {
      DRILLSIM_TRY(simulations[part]->finish(out + part * sub_block_samples * values));
      if (log != nullptr && part == 0 && count > 0) simulations[part]->copy_log(*log);
    }
    return Status::ok();
  } catch (const std::exception& error) {
    return Status::failure(std::string("torsional_monte_carlo: ") + error.what());
  }
}

}  // namespace drillsim::torsional
