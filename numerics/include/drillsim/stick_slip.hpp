// Stick/slip state machine of a frictional contact (the bit on the rock), shared by every model that has one:
// the single-DOF model of chapter 4 and the torsional FEM of chapter 3 use this code, not copies of it.
//
// The contact is described by two signed quantities the model computes at the ends of each time step:
//   u  relative (sliding) speed, positive in the drilling direction (the seed's omega_0 - omega_b);
//   r  in stick: the friction torque that would hold the bit stuck (string torque minus cutting torque),
//      bounded by the static capacity s = W r_b mu_1 (eqs 4.8, 4.21).
// Phases and transitions (seed eqs 4.10, 4.11, 4.21-4.23, 3.6, 3.7):
//   stick -> slip   when |r| exceeds s (the bit leaves with the direction of r: +1 lags the ground);
//   slip  -> stick  when |u| falls to the tolerance e after it has exceeded e since the last leave (a
//                   contact that just left stick has |u| < e and must not re-stick at once), and only if the
//                   contact can hold at that instant, |r| <= s; otherwise the bit passes through the band;
//   slip reversal   when u crosses zero (friction changes sign, eq 4.8's sgn).
// Every transition is located inside the step by linear interpolation of its event function between the
// step's end values (error O(dt^2) in time for a smooth event function, the order of the central-difference
// integrator that feeds it), and the instants of leaving and entering stick are logged per sample.
//
// State is kept per sample in structure-of-arrays form, so a solver checks a block of samples in one loop and
// hands only the few samples with an event to its (scalar) sub-step code.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace drillsim::stick_slip {

inline constexpr double not_available = std::numeric_limits<double>::quiet_NaN();

/// What happens to one sample's contact inside one step.
enum class Event : std::uint8_t {
  none = 0,
  leave_stick,  // |r| > s: stick breaks (eq 4.23)
  reach_band,   // |u| fell to e (eq 4.10): the caller checks holds() and calls enter_stick() or pass_band()
  reverse,      // u crossed zero in slip: the friction direction flips
};

/// A located event: `fraction` in [0, 1] of the step at which it happens (1 when there is none);
/// `direction` is the slip direction after a leave_stick (+1 or -1).
struct Located {
  Event event = Event::none;
  double fraction = 1.0;
  int direction = 0;
};

/// Fraction at which a linear function with values g0 (on the "no event" side, > 0) and g1 (<= 0) crosses
/// zero; 0 if it was already across at the start.
[[nodiscard]] inline double crossing_fraction(double g0, double g1) noexcept {
  const double span = g0 - g1;
  if (!(span > 0.0)) return 0.0;
  const double f = g0 / span;
  return f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
}

/// Slip-phase detector. u0, u1: relative speed at the step's start and end; direction: current slip
/// direction (+1, -1); armed: |u| exceeded e since the last leave or reversal. Inline: it runs once per
/// sample and step.
[[nodiscard]] inline Located locate_in_slip(double u0, double u1, int direction, bool armed,
                                            double tolerance) noexcept {
  const double s0 = direction * u0, s1 = direction * u1;  // speeds along the slip direction
  if (armed) {
    // The band is entered where the speed along the direction falls to e; a step that jumps across the whole
    // band still meets that level first.
    if (s1 <= tolerance) return {Event::reach_band, crossing_fraction(s0 - tolerance, s1 - tolerance), direction};
  } else if (s1 < 0.0) {
    return {Event::reverse, crossing_fraction(s0 > 0.0 ? s0 : 0.0, s1), -direction};
  }
  return {};
}

/// Stick-phase detector. r0, r1: required friction at the step's ends; s0, s1: static capacity (>= 0).
[[nodiscard]] inline Located locate_in_stick(double r0, double r1, double s0, double s1) noexcept {
  // Event functions r - s (the string overcomes static friction forwards: the bit lags, u > 0) and -r - s.
  const bool upper = r1 - s1 > 0.0, lower = -r1 - s1 > 0.0;
  if (!upper && !lower) return {};
  const double upper_at = upper ? crossing_fraction(s0 - r0, s1 - r1) : 2.0;
  const double lower_at = lower ? crossing_fraction(s0 + r0, s1 + r1) : 2.0;
  return upper_at <= lower_at ? Located{Event::leave_stick, upper_at, 1} : Located{Event::leave_stick, lower_at, -1};
}

/// Whether the contact can hold the bit: |r| <= s (eq 4.21).
[[nodiscard]] inline bool holds(double required, double capacity) noexcept { return std::abs(required) <= capacity; }

/// Linear interpolation a + fraction (b - a).
[[nodiscard]] inline double lerp(double a, double b, double fraction) noexcept { return a + fraction * (b - a); }

/// Refines a crossing located by linear interpolation with the cubic Hermite through the event function's end
/// values g0 > 0 >= g1 and its rates dg0, dg1 per unit fraction (rate x step length): the error of the located
/// instant drops from O(h^2) to O(h^4), leaving the integrator's own error. Safeguarded Newton in [0, 1].
[[nodiscard]] double refine_crossing(double g0, double g1, double dg0, double dg1, double fraction) noexcept;

/// Cubic Hermite interpolation of a position from its values and rates at both ends of a step of length h
/// (O(h^4) for a smooth path; used for the position at a located instant).
[[nodiscard]] double hermite(double x0, double v0, double x1, double v1, double h, double fraction) noexcept;

/// Kind of a logged transition.
enum class Transition : std::int8_t { enter_stick = -1, leave_stick = 1 };

/// What the transition log does with a sample's transition beyond its capacity.
enum class LogGrowth : std::uint8_t {
  keep_first,  // count it but do not store it: for a caller that keeps only the first cycles and checks
               // transition_count() against logged() itself
  grow,        // double every sample's capacity (amortised O(1) per transition), so nothing is lost
};

/// Stick/slip state and transition log of a block of samples (structure of arrays).
class ContactBlock {
 public:
  /// `tolerance` e > 0 in the unit of the relative speed; `log_capacity` transitions per sample are reserved.
  /// Beyond them, `growth` decides: keep_first counts later transitions without storing them, grow enlarges
  /// the log (the transition functions may then throw std::bad_alloc).
  ContactBlock(std::size_t samples, double tolerance, std::size_t log_capacity,
               LogGrowth growth = LogGrowth::keep_first);

  [[nodiscard]] std::size_t size() const noexcept { return sticking_.size(); }
  [[nodiscard]] double tolerance() const noexcept { return tolerance_; }
  [[nodiscard]] std::size_t log_capacity() const noexcept { return capacity_; }

  /// Initial phase (no transition is logged).
  void start_in_stick(std::size_t i) noexcept;
  void start_in_slip(std::size_t i, int direction, bool armed) noexcept;

  [[nodiscard]] bool sticking(std::size_t i) const noexcept { return sticking_[i] != 0; }
  [[nodiscard]] int direction(std::size_t i) const noexcept { return direction_[i]; }
  [[nodiscard]] bool armed(std::size_t i) const noexcept { return armed_[i] != 0; }
  /// 1 while sticking, per sample: the BitRockRequest::sticking input.
  [[nodiscard]] const std::uint8_t* sticking_flags() const noexcept { return sticking_.data(); }
  /// 1 while armed, and the slip directions, per sample: for kernels that test a whole block at once.
  [[nodiscard]] const std::uint8_t* armed_flags() const noexcept { return armed_.data(); }
  [[nodiscard]] const std::int8_t* directions() const noexcept { return direction_.data(); }

  [[nodiscard]] Located locate_slip(std::size_t i, double u0, double u1) const noexcept {
    return locate_in_slip(u0, u1, direction_[i], armed_[i] != 0, tolerance_);
  }
  [[nodiscard]] Located locate_stick(double r0, double r1, double s0, double s1) const noexcept {
    return locate_in_stick(r0, r1, s0, s1);
  }

  /// Transitions; `time` and `position` (the bit's displacement) are logged. Not noexcept: a growing log
  /// allocates.
  void leave_stick(std::size_t i, double time, double position, int direction);
  void enter_stick(std::size_t i, double time, double position);
  /// Reached the band but cannot hold: stays in slip, disarmed until |u| exceeds e again.
  void pass_band(std::size_t i) noexcept { armed_[i] = 0; }
  /// u crossed zero: the friction direction flips; disarmed until |u| exceeds e.
  void reverse(std::size_t i) noexcept;
  /// End-of-step bookkeeping for a slipping sample: arms once |u| > e.
  void track(std::size_t i, double u) noexcept {
    if (std::abs(u) > tolerance_) armed_[i] = 1;
  }

  /// Log of sample i: transitions in time order (at most log_capacity() stored; the pointers are invalidated
  /// when a growing log grows).
  [[nodiscard]] std::size_t logged(std::size_t i) const noexcept;
  [[nodiscard]] std::size_t transition_count(std::size_t i) const noexcept { return counts_[i]; }
  [[nodiscard]] const double* log_times(std::size_t i) const noexcept { return times_.data() + i * capacity_; }
  [[nodiscard]] const double* log_positions(std::size_t i) const noexcept { return positions_.data() + i * capacity_; }
  [[nodiscard]] const std::int8_t* log_kinds(std::size_t i) const noexcept { return kinds_.data() + i * capacity_; }

 private:
  void log(std::size_t i, double time, double position, Transition kind);
  void grow();

  double tolerance_;
  std::size_t capacity_;
  LogGrowth growth_;
  std::vector<std::uint8_t> sticking_, armed_;
  std::vector<std::int8_t> direction_;
  std::vector<std::size_t> counts_;
  std::vector<double> times_, positions_;
  std::vector<std::int8_t> kinds_;
};

/// Stick-slip cycles read from one sample's log. A cycle is leave_k -> enter_k -> leave_{k+1}:
/// period = leave_{k+1} - leave_k, slip duration (first-passage time) = enter_k - leave_k,
/// stick duration = leave_{k+1} - enter_k, and R = stick duration / period (eq 4.40).
struct CycleSummary {
  std::size_t leaves = 0, entries = 0;
  std::size_t complete_cycles = 0;
  double first_leave = not_available, first_entry = not_available;  // first leave, and the first entry after it
  double first_period = not_available, first_slip_duration = not_available, first_stick_duration = not_available;
  double mean_period = not_available;  // over complete cycles
  /// Stick time / elapsed time over the complete cycles (first to last leave). Without a complete cycle, the
  /// stick fraction of [begin, end] (0 for a sample that never sticks).
  double stick_ratio = not_available;
  double stick_time = 0.0;  // total stick time in [begin, end]
};

/// `times`/`kinds`: the log (n entries, time order); the sample starts at `begin` in stick if
/// `initially_sticking`; `end` is the end of the simulation.
[[nodiscard]] CycleSummary summarize_cycles(const double* times, const std::int8_t* kinds, std::size_t n,
                                            bool initially_sticking, double begin, double end) noexcept;

/// The stick-slip severity index of one sample, SSI = (max - min) / (2 mean) of the bit speed per cycle (the
/// drilling industry's index as issue 17 of this project states it; not from the seed): 0 for a steady bit,
/// a / omega0 for omega0 + a sin(w t), 1 for a speed that swings symmetrically down to zero. `times`, `speeds`,
/// `sticking` (nonzero in stick): a sampled bit-speed history of n >= 2 points. Per cycle, leave_k -> leave_{k+1} as in
/// summarize_cycles (a leave is a sample in slip after one in stick), max and min over the samples and the
/// time mean by the trapezoid rule; the result is the mean over the complete cycles. A history without a
/// complete cycle (steady slip, or a single slip) gives the index of the whole history. NaN when the mean
/// speed is not positive (the index is undefined) or n < 2.
struct Severity {
  double index = not_available;  // mean over the complete cycles, or of the whole history
  std::size_t cycles = 0;        // complete cycles it averages (0: the whole history)
};
[[nodiscard]] Severity severity_index(const double* times, const double* speeds, const std::uint8_t* sticking,
                                      std::size_t n) noexcept;

/// The same index computed point by point, for a solver that cannot keep a sample's whole history (the ch4
/// Monte Carlo advances blocks of samples step by step): add() the sampled (time, speed, sticking) in time order,
/// then result(). severity_index is this accumulator over its arrays, so both give the same bits.
class SeverityAccumulator {
 public:
  /// Inline: the ch4 Monte Carlo calls it once per sample and step.
  void add(double time, double speed, bool sticking) noexcept {
    if (points_ == 0) {
      whole_.start(time, speed);
    } else {
      const double area = 0.5 * (speed + last_speed_) * (time - last_time_);
      whole_.extend(speed, area);
      if (in_cycle_) cycle_.extend(speed, area);
      if (last_sticking_ && !sticking) close_cycle(time, speed);  // a leave: slip after stick
    }
    last_time_ = time;
    last_speed_ = speed;
    last_sticking_ = sticking;
    ++points_;
  }
  [[nodiscard]] Severity result() const noexcept;

 private:
  friend class SeverityBlock;  // the block form shares the window and its index
  /// max, min and the trapezoid integral of the speed over [first_time, last_time].
  struct Window {
    double first_time = 0.0, lowest = 0.0, highest = 0.0, integral = 0.0;
    void start(double time, double speed) noexcept {
      first_time = time, lowest = speed, highest = speed, integral = 0.0;
    }
    void extend(double speed, double area) noexcept {
      lowest = std::min(lowest, speed);
      highest = std::max(highest, speed);
      integral += area;
    }
    [[nodiscard]] double index(double last_time) const noexcept;
  };
  /// At a leave: closes the cycle that began at the previous one and opens the next.
  void close_cycle(double time, double speed) noexcept;
  Window whole_ = {}, cycle_ = {};
  std::size_t points_ = 0, cycles_ = 0;
  double last_time_ = 0.0, last_speed_ = 0.0, sum_ = 0.0;
  bool last_sticking_ = false, in_cycle_ = false, undefined_ = false;
};

/// SeverityAccumulator for a block of samples observed at common instants (the ch4 Monte Carlo's block of samples
/// advanced step by step), as a structure of arrays: add() is one branch-free loop over the block that the
/// compiler packs, a leave (slip after stick) closes that sample's cycle in a scalar pass. Per sample it does the
/// same operations in the same order as SeverityAccumulator, so result(i) has its bits.
class SeverityBlock {
 public:
  explicit SeverityBlock(std::size_t count);
  /// The bit's speed over the rock at `time` for every sample: reference - velocity[i] in slip, 0 where
  /// sticking[i] != 0 (the ch4 solver's u = omega~ - v).
  void add(double time, double reference, const double* velocity, const std::uint8_t* sticking) noexcept;
  [[nodiscard]] Severity result(std::size_t i) const noexcept;

 private:
  void close_cycle(std::size_t i, double time, double speed) noexcept;
  std::size_t count_ = 0, points_ = 0;
  double first_time_ = 0.0, last_time_ = 0.0;  // common to the block: whole-history window start, last instant
  // The whole history's and the current cycle's window (max, min, trapezoid integral), per sample.
  std::vector<double> whole_lowest_ = {}, whole_highest_ = {}, whole_integral_ = {};
  std::vector<double> cycle_first_time_ = {}, cycle_lowest_ = {}, cycle_highest_ = {}, cycle_integral_ = {};
  std::vector<double> last_speed_ = {}, sum_ = {};
  std::vector<std::size_t> cycles_ = {};
  std::vector<std::uint8_t> last_sticking_ = {};  // the flags as given: nonzero in stick
  std::vector<std::uint8_t> in_cycle_ = {}, undefined_ = {};
};

}  // namespace drillsim::stick_slip
