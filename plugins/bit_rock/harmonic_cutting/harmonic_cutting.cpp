// Bit-rock law `harmonic_cutting`: torque on bit = cutting part + friction part (seed eqs 3.5-3.9, 4.7, 4.8),
//   cutting   T_c = a + b sin(Omega t) in slip, a alone in stick (eq 4.7);
//   friction  T_f = W r_b mu(|u|) sgn(u) in slip (eq 4.8), with mu from the wired friction law; in stick the
//             friction is a reaction bounded by the static capacity W r_b mu1, which the law reports.
// W is the weight on bit the string applies (eq 4.9, the model's), u the bit's speed relative to the rock.
//
// Omega, the harmonic's angular frequency, is N times the rotary speed omega (eq 3.5: N cutter passes per
// revolution, `harmonic_frequency = "rotary_speed"`). Chapter 4 instead quotes omega_1 = N omega~ = 1.2 with
// omega~ = 0.4 counted in revolutions per unit of dimensionless time (shared seed notes), i.e.
// Omega = N omega / (2 pi): `harmonic_frequency = "revolution_rate"` reproduces chapter 4.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <drillsim/parameter_checks.hpp>
#include <drillsim/sdk.hpp>
#include <string>

namespace {

constexpr double two_pi = 6.283185307179586476925286766559;

class HarmonicCutting final : public drillsim::BitRockLaw {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("mean_torque", "N m", "a: constant cutting torque, the whole cutting torque in stick (eq 4.7)")
            .at_least(0.0)
            .otherwise(1.0e4),
        drillsim::real("harmonic_amplitude", "N m", "b: amplitude of the harmonic cutting torque in slip (eq 4.7)")
            .at_least(0.0)
            .otherwise(2500.0),
        drillsim::integer("cutters", "N: number of cutters on the bit (eqs 3.5, 4.7)")
            .at_least(1)
            .otherwise(std::int64_t{3}),
        drillsim::real("bit_radius", "m", "r_b: arm of the friction torque W r_b mu (eq 4.8)")
            .above(0.0)
            .otherwise(0.22),
        drillsim::choice("harmonic_frequency", {"rotary_speed", "revolution_rate"},
                         "Omega of sin(Omega t): N omega (eq 3.5) or N omega / 2 pi (chapter 4's omega_1 = N omega~)")
            .otherwise(std::string("rotary_speed")),
    };
  }

  explicit HarmonicCutting(const drillsim::ParameterSet& p)
      : mean_(p.real("mean_torque")),
        amplitude_(p.real("harmonic_amplitude")),
        cutters_(p.integer("cutters")),
        radius_(p.real("bit_radius")),
        per_revolution_(p.text("harmonic_frequency") == "revolution_rate") {
    drillsim::law_checks::enforce_ranges(schema(), p);
  }

  drillsim::Status harmonic_torque(double top_speed, drillsim::HarmonicTorque& out) const noexcept override {
    out.mean = mean_;
    out.amplitude = amplitude_;
    out.angular_frequency = frequency(top_speed);
    return drillsim::Status::ok();
  }

  drillsim::Status evaluate(const drillsim::BitRockRequest& r) const noexcept override {
    if (r.count == 0) return drillsim::Status::ok();
    if (r.torque_on_bit == nullptr) return drillsim::Status::invalid("harmonic_cutting: torque_on_bit is null");
    if (r.applied_weight_on_bit == nullptr)
      return drillsim::Status::invalid(
          "harmonic_cutting: applied_weight_on_bit is null (this law takes the weight on bit as given, eq 4.8)");
    if (r.friction == nullptr)
      return drillsim::Status::invalid("harmonic_cutting: no friction law wired (the friction torque of eq 4.8)");
    if (r.angular_velocity == nullptr)
      for (std::size_t i = 0; i < r.count; ++i)
        if (r.sticking == nullptr || r.sticking[i] == 0)
          return drillsim::Status::invalid("harmonic_cutting: angular_velocity is null while the bit slips");
    const double cutting_slip = mean_ + amplitude_ * std::sin(frequency(r.top_speed) * r.time);
    const double static_default = r.friction->static_coefficient();
    std::uint64_t mean_bits = 0;
    std::memcpy(&mean_bits, &mean_, sizeof mean_bits);

    // Chunks with stack buffers: one friction call per chunk and no allocation in a noexcept hot path. Each
    // output is its own branch-free loop over the chunk (the optional pointers are tested once per chunk, the
    // stick/slip choice is a select), so the compiler packs them; every value is the same expression as per
    // sample, so the bits do not change.
    constexpr std::size_t chunk = 256;
    double speed[chunk], mu[chunk], slope[chunk], arm[chunk];
    for (std::size_t begin = 0; begin < r.count; begin += chunk) {
      const std::size_t n = std::min(chunk, r.count - begin);
      const double* velocity = r.angular_velocity != nullptr ? r.angular_velocity + begin : nullptr;
      const std::uint8_t* sticking = r.sticking != nullptr ? r.sticking + begin : nullptr;
      const double* weight = r.applied_weight_on_bit + begin;
      if (velocity != nullptr)
        for (std::size_t k = 0; k < n; ++k) speed[k] = std::abs(velocity[k]);
      else
        std::fill(speed, speed + n, 0.0);
      drillsim::FrictionRequest friction{n, speed, r.static_coefficient ? r.static_coefficient + begin : nullptr, mu,
                                         slope};
      r.friction->kinetic(friction);
      for (std::size_t k = 0; k < n; ++k) arm[k] = weight[k] * radius_;  // W r_b
      if (double* capacity = r.static_torque_capacity; capacity != nullptr) {
        capacity += begin;
        if (r.static_coefficient != nullptr)
          for (std::size_t k = 0; k < n; ++k) capacity[k] = arm[k] * r.static_coefficient[begin + k];
        else
          for (std::size_t k = 0; k < n; ++k) capacity[k] = arm[k] * static_default;
      }
      double* torque = r.torque_on_bit + begin;
      if (velocity == nullptr) {  // every sample sticks (checked above)
        std::fill(torque, torque + n, mean_);
      } else {
        // Sign of the friction from the sign bit, so -0.0 means "about to slip backwards" (bit_rock_law.hpp).
        if (sticking == nullptr) {
          for (std::size_t k = 0; k < n; ++k) torque[k] = cutting_slip + std::copysign(arm[k] * mu[k], velocity[k]);
        } else {
          for (std::size_t k = 0; k < n; ++k)
            torque[k] = stick_select(sticking[k], mean_bits, cutting_slip + std::copysign(arm[k] * mu[k], velocity[k]));
        }
      }
      if (double* out = r.torque_on_bit_speed_slope; out != nullptr) {
        out += begin;
        if (sticking == nullptr)
          for (std::size_t k = 0; k < n; ++k) out[k] = arm[k] * slope[k];
        else
          for (std::size_t k = 0; k < n; ++k) out[k] = stick_select(sticking[k], 0, arm[k] * slope[k]);
      }
      if (r.weight_on_bit != nullptr) std::copy(weight, weight + n, r.weight_on_bit + begin);
      if (r.weight_on_bit_slope != nullptr)
        std::fill(r.weight_on_bit_slope + begin, r.weight_on_bit_slope + begin + n, 0.0);
      if (r.torque_on_bit_slope != nullptr)
        std::fill(r.torque_on_bit_slope + begin, r.torque_on_bit_slope + begin + n, 0.0);
    }
    return drillsim::Status::ok();
  }

 private:
  /// The stick value's bits where the flag is set, `slipping` elsewhere: the `?:` of the definition as a bit
  /// select, because GCC 12 turns that `?:` into a branch and does not vectorise the loop; this one it packs.
  [[gnu::always_inline]] static double stick_select(std::uint8_t stuck, std::uint64_t stick_bits,
                                                    double slipping) noexcept {
    std::uint64_t slip_bits = 0;
    std::memcpy(&slip_bits, &slipping, sizeof slip_bits);
    const std::uint64_t keep = std::uint64_t{0} - static_cast<std::uint64_t>(stuck != 0);
    const std::uint64_t bits = (stick_bits & keep) | (slip_bits & ~keep);
    double out = 0.0;
    std::memcpy(&out, &bits, sizeof out);
    return out;
  }

  double frequency(double top_speed) const noexcept {
    const double n = static_cast<double>(cutters_);
    return per_revolution_ ? n * top_speed / two_pi : n * top_speed;
  }

  double mean_, amplitude_;
  std::int64_t cutters_;
  double radius_;
  bool per_revolution_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(HarmonicCutting, "harmonic_cutting", "1.0.0",
                       "cutting torque a + b sin(N omega t) (a alone in stick) plus friction W r_b mu (eqs 4.7, 4.8)")
