#include "contact_events.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace drillsim::model_mc {

Status check_lumped(const ModelSystem& s, std::size_t dof, const std::string& what) {
  const auto i = static_cast<Eigen::Index>(dof);
  for (Eigen::Index j = 0; j < s.mass.cols(); ++j)
    if (j != i && (s.mass(i, j) != 0.0 || s.mass(j, i) != 0.0))
      return Status::invalid("[model] couples " + what + " (DOF " + std::to_string(dof) + ") to DOF " +
                             std::to_string(j) + " through M (rule: a lumped DOF, M diagonal in its row)");
  return Status::ok();
}

SlipPhases slip_phases(const double* times, const std::int8_t* kinds, std::size_t n, bool sticking_at_start) noexcept {
  SlipPhases out;
  const double none = std::numeric_limits<double>::quiet_NaN();
  out.first = none;
  double total = 0.0;
  bool slipping = !sticking_at_start;
  double leave = none;  // NaN: the phase began before the window
  for (std::size_t j = 0; j < n; ++j) {
    if (kinds[j] == static_cast<std::int8_t>(stick_slip::Transition::leave_stick)) {
      slipping = true;
      leave = times[j];
    } else if (slipping) {
      if (std::isnan(leave)) {
        ++out.cut;
      } else {
        const double duration = times[j] - leave;
        if (out.complete == 0) out.first = duration;
        total += duration;
        ++out.complete;
      }
      slipping = false;
      leave = none;
    }
  }
  if (slipping) ++out.cut;  // still slipping at the window's end (or through the whole window)
  out.mean = out.complete > 0 ? total / static_cast<double>(out.complete) : none;
  return out;
}

Status make_stick_rule(const ModelSystem& s, StickRule& rule) {
  rule = StickRule{};
  if (s.contacts.empty()) return Status::ok();
  if (s.friction == nullptr) return Status::invalid("[model] has a friction contact but the config has no [friction]");
  // A bit-rock contact's friction part is a friction contact of scale W r_b (make_system), so the rule below is eq
  // 4.8's: capacity W r_b mu1, leaving with W r_b mu2; its cutting torque is in rates() (a in stick).
  rule.tolerance = s.friction->stick_tolerance();
  if (!(rule.tolerance > 0.0)) return Status::invalid("[friction] has no positive stick tolerance");
  double zero = 0.0, mu0 = 0.0;
  FrictionRequest request;
  request.count = 1;
  request.sliding_speed = &zero;
  request.coefficient = &mu0;
  s.friction->kinetic(request);  // mu_k(0+): the kinetic branch as the DOF leaves stick (eq 4.8)
  const double mu_s = s.friction->static_coefficient();
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    const ContactPoint& c = s.contacts[k];
    for (std::size_t j = 0; j < k; ++j)
      if (s.contacts[j].dof == c.dof)
        return Status::invalid("[model] has two friction contacts on DOF " + std::to_string(c.dof) +
                               " (rule: one stick state per DOF)");
    DRILLSIM_TRY(check_lumped(s, c.dof, "its friction-contact DOF"));
    const auto i = static_cast<Eigen::Index>(c.dof);
    const double scale = c.normal_force * c.lever_arm;
    rule.capacity.push_back(scale * mu_s);  // eq 4.21: the most static friction can hold
    rule.mass.push_back(s.mass(i, i));
    rule.slip_start.push_back(scale * mu0);
  }
  return Status::ok();
}

std::size_t set_stick_line_crossings(const ModelSystem& s, double spectral_density, std::uint64_t seed,
                                     std::uint64_t stream, StickRule& rule) {
  constexpr double two_pi = 6.283185307179586476925286766559;
  // The diffusion of the sliding speed in slip. The contact DOF is lumped (make_stick_rule), so in slip its equation
  // is the seed's eq 4.22 in dimensional form, M_cc u' = (the DOF's net force, friction included) + xi(t), with the
  // white noise xi of spectral density S0, E[xi(t) xi(t + s)] = 2 pi S0 delta(s): du = a dt + sqrt(2 pi S0) / M_cc dB,
  // G = 2 pi S0 / M_cc^2 (eq 4.35's G = 2 pi S0 with M = 1). The stochastic schemes hold xi = sqrt(2 pi S0 / dt) U
  // over the step, so the speed's noise increment over a step has variance G dt exactly. In stick (eq 4.21) the
  // static friction takes the noise up: the bridge applies to slip only. A noise on another DOF reaches the contact
  // through K and C only: its speed is then continuously differentiable, G = 0, and the step ends find its crossings.
  rule.crossing_diffusion.assign(s.contacts.size(), 0.0);
  rule.crossing_seed = seed;
  rule.crossing_stream = stream;
  std::size_t active = 0;
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    if (s.contacts[k].dof != s.excitation_dof || !(spectral_density > 0.0)) continue;
    rule.crossing_diffusion[k] = two_pi * spectral_density / (rule.mass[k] * rule.mass[k]);
    ++active;
  }
  return active;
}

double kinetic_at(const FrictionLaw& law, double u, const double* static_coefficient, double* slope) {
  double speed = std::abs(u), mu = 0.0;
  FrictionRequest request;
  request.count = 1;
  request.sliding_speed = &speed;
  request.static_coefficient = static_coefficient;
  request.coefficient = &mu;
  request.derivative = slope;
  law.kinetic(request);
  return mu;
}

double law_kinetic_coefficient(const FrictionLaw& law) { return kinetic_at(law, 1e9 * law.stick_tolerance()); }

std::string affine_kinetic_branch(const FrictionLaw& law, bool own_kinetic) {
  const double e = law.stick_tolerance(), mu_k = law_kinetic_coefficient(law);
  // Two static coefficients away from mu_k: mu(u; s) - mu_k must scale with s - mu_k at every speed.
  const double s1 = std::max(law.static_coefficient(), mu_k) + 0.1, s2 = s1 + 0.1;
  const double speeds[] = {0.0, e, 10.0 * e, 100.0 * e, 1e9 * e};
  for (double u : speeds) {
    const double mu1 = kinetic_at(law, u, &s1), mu2 = kinetic_at(law, u, &s2);
    if (own_kinetic && u == speeds[4] && !(mu1 == mu_k && mu2 == mu_k))
      return "its kinetic branch far from stick follows the static coefficient (it has no kinetic coefficient of its "
             "own, e.g. a velocity weakening with no decay)";
    const double phi1 = (mu1 - mu_k) / (s1 - mu_k), phi2 = (mu2 - mu_k) / (s2 - mu_k);
    if (!(std::abs(phi1 - phi2) <= 1e-12 * std::max(1.0, std::abs(phi1))))
      return "its kinetic coefficient at sliding speed " + std::to_string(u) +
             " is not of the form mu_k + (mu_s - mu_k) phi(u) with a kinetic coefficient mu_k of its own (it has none "
             "a random kinetic coefficient could replace)";
  }
  return "";
}

void set_sample_friction(const ModelSystem& s, std::size_t samples, const double* static_coefficient,
                         const double* kinetic_shift, StickBlock& block) {
  const double mu_s = s.friction->static_coefficient();
  block.static_coefficient.resize(samples);
  block.kinetic_shift.resize(samples);
  for (std::size_t i = 0; i < samples; ++i) {
    block.static_coefficient[i] = static_coefficient != nullptr ? static_coefficient[i] : mu_s;
    block.kinetic_shift[i] = kinetic_shift != nullptr ? kinetic_shift[i] : 0.0;
  }
  // mu_i(0+), the kinetic branch as the DOF leaves stick (eq 4.8), through the shifted law.
  std::vector<double> zero(samples, 0.0), shifted(samples), mu0(samples);
  for (std::size_t i = 0; i < samples; ++i) shifted[i] = block.static_coefficient[i] - block.kinetic_shift[i];
  FrictionRequest request;
  request.count = samples;
  request.sliding_speed = zero.data();
  request.static_coefficient = shifted.data();
  request.coefficient = mu0.data();
  s.friction->kinetic(request);
  block.capacity.resize(s.contacts.size() * samples);
  block.slip_start.resize(s.contacts.size() * samples);
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    const double scale = s.contacts[k].normal_force * s.contacts[k].lever_arm;
    for (std::size_t i = 0; i < samples; ++i) {
      block.capacity[k * samples + i] = scale * block.static_coefficient[i];  // eq 4.21 with mu1 of the sample
      block.slip_start[k * samples + i] = scale * (mu0[i] + block.kinetic_shift[i]);
    }
  }
}

namespace {

/// rates() applied the law's own friction to every slipping contact; with per-sample coefficients the
/// acceleration of the (lumped) contact DOF gains F_N r (mu(|u|) - mu_i(|u|)) sgn(u) / M_cc.
void correct_sample_friction(const ModelSystem& s, const StickRule& rule, std::size_t B, const double* v, double* a,
                             StickBlock& block) {
  if (block.static_coefficient.empty()) return;
  block.magnitude.resize(B);
  block.nominal_mu.resize(B);
  block.sample_mu.resize(B);
  block.shifted_static.resize(B);
  for (std::size_t i = 0; i < B; ++i) block.shifted_static[i] = block.static_coefficient[i] - block.kinetic_shift[i];
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    const ContactPoint& c = s.contacts[k];
    const double* u = v + c.dof * B;
    for (std::size_t i = 0; i < B; ++i) block.magnitude[i] = std::abs(u[i] - c.ground_speed);
    FrictionRequest request;
    request.count = B;
    request.sliding_speed = block.magnitude.data();
    request.coefficient = block.nominal_mu.data();
    s.friction->kinetic(request);
    request.static_coefficient = block.shifted_static.data();
    request.coefficient = block.sample_mu.data();
    s.friction->kinetic(request);
    const double scale = c.normal_force * c.lever_arm / rule.mass[k];
    double* row = a + c.dof * B;
    for (std::size_t i = 0; i < B; ++i) {
      const double relative = u[i] - c.ground_speed;
      if (relative == 0.0) continue;  // rates() applied no friction at u = 0 (sgn 0)
      const double sign = relative > 0.0 ? 1.0 : -1.0;
      row[i] += scale * (block.nominal_mu[i] - (block.sample_mu[i] + block.kinetic_shift[i])) * sign;
    }
  }
}

}  // namespace

void start_stick(const ModelSystem& s, const StickRule& rule, std::size_t samples, const double* v,
                 std::size_t log_capacity, StickBlock& block) {
  block.contacts.clear();
  block.required.assign(s.contacts.size() * samples, 0.0);
  block.leaving.assign(s.contacts.size() * samples, 0);
  block.crossing_entries.assign(s.contacts.size() * samples, 0);
  block.bridged.assign(s.contacts.size() * samples, 0);
  block.leave_lag.assign(s.contacts.size() * samples, 0.0);
  block.leave_rate.assign(s.contacts.size() * samples, 0.0);
  block.previous_xi.assign(samples, 0.0);
  for (const ContactPoint& c : s.contacts) {
    block.contacts.emplace_back(samples, rule.tolerance, log_capacity, stick_slip::LogGrowth::grow);
    stick_slip::ContactBlock& contact = block.contacts.back();
    for (std::size_t i = 0; i < samples; ++i) {
      const double u = v[c.dof * samples + i] - c.ground_speed;
      if (u == 0.0)
        contact.start_in_stick(i);
      else
        contact.start_in_slip(i, u > 0.0 ? 1 : -1, std::abs(u) > rule.tolerance);
    }
  }
}

namespace {

/// Whether an armed slipping contact whose sliding speed is beyond the band at both ends of the step (u0, u1 along its
/// slip direction) touched the band inside it (docs/path-integration.md section 2.1). Conditioned on its end values
/// the speed's path over the step is a Brownian bridge of variance G dt whatever its (frozen) drift, so by the
/// reflection principle P(touch | d0, d1) = exp(-2 d0 d1 / (G dt)), d0, d1 the distances to the band |u| = e (eq
/// 4.10). One uniform of (seed, stream, sample, step) decides: the draw depends on nothing else, so the result is the
/// same for any thread count or block size. Beyond exponent 40 (probability 4e-18) nothing is drawn.
bool touched_band(const StickRule& rule, std::size_t k, const stick_slip::ContactBlock& contact, std::size_t i,
                  double u0, double u1, double dt, std::uint64_t sample, std::uint64_t step) noexcept {
  if (rule.crossing_diffusion.empty() || !contact.armed(i)) return false;
  const double variance = rule.crossing_diffusion[k] * dt;
  if (!(variance > 0.0)) return false;
  const double d = contact.direction(i);
  const double d0 = d * u0 - rule.tolerance, d1 = d * u1 - rule.tolerance;
  if (!(d0 > 0.0 && d1 > 0.0)) return false;
  const double exponent = 2.0 * d0 * d1 / variance;
  if (exponent > 40.0) return false;
  const double u = uniforms({rule.crossing_seed, rule.crossing_stream, sample, step})[0];
  return u < std::exp(-exponent);
}

/// Whether an unarmed slipping contact (just left stick, or passed the band because the contact could not hold it)
/// with speeds s0 = max(0, d u0), s1 = d u1 along its slip direction d is a candidate for the reflection at u = 0
/// (docs/path-integration.md section 2.2): the bridge from s0 to s1 may reach 0 (exponent 2 s0 s1 / (G dt) <= 40).
bool may_reach_zero(const StickRule& rule, std::size_t k, const stick_slip::ContactBlock& contact, std::size_t i,
                    double u0, double u1, double dt) noexcept {
  if (rule.crossing_diffusion.empty() || contact.armed(i)) return false;
  const double variance = rule.crossing_diffusion[k] * dt;
  if (!(variance > 0.0)) return false;
  const double d = contact.direction(i);
  const double s0 = std::max(0.0, d * u0), s1 = d * u1;
  return !(s1 > 0.0 && 2.0 * s0 * s1 > 40.0 * variance);
}

/// The rates step_with_stick hands the stepper: the model's, corrected for per-sample friction, with the drive torque,
/// and the stick rule between the stages: at the step's start (stage 0) the holding torque decides whether each
/// sticking contact still holds (eq 4.23; held: a_c = 0, leaving: the kinetic friction at 0+ in the new direction),
/// at a predictor (stage 1) a held contact keeps a_c = 0.
class StickRates final : public StochasticRates {
 public:
  StickRates(const ModelSystem& s, const StickRule& rule, std::size_t samples, double dt, const double* xi,
             const DriveTorque& drive, StickBlock& block, Workspace& work)
      : s_(s), rule_(rule), B_(samples), dt_(dt), xi_(xi), drive_(drive), block_(block), w_(work) {
    // The drive's torque, held over the step, on its (lumped) DOF: a_d += T / M_dd.
    drive_inverse_mass_ = drive.values != nullptr
                              ? 1.0 / s.mass(static_cast<Eigen::Index>(drive.dof), static_cast<Eigen::Index>(drive.dof))
                              : 0.0;
  }

  void add_drive(double* a) const noexcept {
    if (drive_.values == nullptr) return;
    double* row = a + drive_.dof * B_;
    for (std::size_t i = 0; i < B_; ++i) row[i] += drive_.values[i] * drive_inverse_mass_;
  }

  Status rates(int stage, double time, const double* q, const double* v, double* a) noexcept override {
    try {
      DRILLSIM_TRY(model_mc::rates(s_, B_, time, q, v, xi_, a, w_));
      correct_sample_friction(s_, rule_, B_, v, a, block_);
      add_drive(a);
      if (stage == 0) {
        hold_or_leave(time, q, a);
      } else {
        for (std::size_t k = 0; k < s_.contacts.size(); ++k) {
          const std::size_t dof = s_.contacts[k].dof;
          for (std::size_t i = 0; i < B_; ++i)
            if (block_.contacts[k].sticking(i) && block_.leaving[k * B_ + i] == 0) a[dof * B_ + i] = 0.0;
          unreverse_predictor(k, v, a);
        }
      }
      return Status::ok();
    } catch (const std::exception& error) {
      return Status::failure(std::string("monte_carlo stick events: ") + error.what());
    }
  }

 private:
  // A predictor (stage 1) whose sliding speed has crossed u = 0 against the slip direction d: rates() gave it the
  // reversed friction (eq 4.8 with sgn u = -d), which the corrector then averages in. But the path reaches the band
  // before u = 0 (an armed contact: it sticks there if it can hold, eqs 4.10, 4.21) or is reflected at u = 0 where it
  // cannot hold (an unarmed one with the crossings on, docs/path-integration.md 2.2): either way it never sees the
  // reversed friction inside the step, and with it the step's end bounced back off the line (at 6 ms a slip step from
  // just outside the band to 5 bands beyond it, an entry missed) or overshot the reflection's free end. So the
  // predictor keeps the friction of its slip direction, -F_N r mu_i(|u|) d; the step's end then shows the crossing
  // and step_with_stick locates it. An unarmed contact without the crossings reverses for real: left as it is.
  void unreverse_predictor(std::size_t k, const double* v, double* rate) const {
    const ContactPoint& c = s_.contacts[k];
    const stick_slip::ContactBlock& contact = block_.contacts[k];
    const bool per_sample = !block_.static_coefficient.empty();
    const double scale = c.normal_force * c.lever_arm / rule_.mass[k];
    for (std::size_t i = 0; i < B_; ++i) {
      if (contact.sticking(i)) continue;
      const double d = contact.direction(i), u = v[c.dof * B_ + i] - c.ground_speed;
      if (!(d * u < 0.0) || !(contact.armed(i) || !rule_.crossing_diffusion.empty())) continue;
      double mu = 0.0;
      if (per_sample) {
        const double shifted = block_.static_coefficient[i] - block_.kinetic_shift[i];
        mu = kinetic_at(*s_.friction, u, &shifted) + block_.kinetic_shift[i];
      } else {
        mu = kinetic_at(*s_.friction, u);
      }
      rate[c.dof * B_ + i] -= 2.0 * d * scale * mu;  // from +F_N r mu d / M (reversed) to -F_N r mu d / M
    }
  }

  // Stick phase: the holding torque at the step's start decides whether the contact still holds (eq 4.23).
  void hold_or_leave(double time, const double* q, double* rate) {
    const bool per_sample = !block_.capacity.empty();
    for (std::size_t k = 0; k < s_.contacts.size(); ++k) {
      const ContactPoint& c = s_.contacts[k];
      stick_slip::ContactBlock& contact = block_.contacts[k];
      double* a = rate + c.dof * B_;
      double* required = block_.required.data() + k * B_;
      std::uint8_t* leaving = block_.leaving.data() + k * B_;
      const bool excited = xi_ != nullptr && s_.excitation_dof == c.dof;
      const double leave_cutting = c.law == ContactPoint::Law::bit_rock
                                       ? cutting_torque(s_, c, time, false) - cutting_torque(s_, c, time, true)
                                       : 0.0;  // eq 4.7: a + b sin(omega_1 t) in slip, a in stick
      for (std::size_t i = 0; i < B_; ++i) {
        leaving[i] = 0;
        if (!contact.sticking(i)) continue;
        const double capacity = per_sample ? block_.capacity[k * B_ + i] : rule_.capacity[k];
        // rates() applied no friction (u = 0, sgn 0): M_cc a_c is the net force the friction must balance.
        const double r = rule_.mass[k] * a[i] - (excited ? xi_[i] : 0.0);
        const stick_slip::Located at = contact.locate_stick(required[i], r, capacity, capacity);
        if (at.event == stick_slip::Event::leave_stick) {
          // Located linearly in r inside the previous step (eq 4.23): the contact has slipped for the lag since.
          const double lag = std::min(dt_, (1.0 - at.fraction) * dt_);
          const double instant = std::max(0.0, time - lag);
          contact.leave_stick(i, instant, q != nullptr ? q[c.dof * B_ + i] : 0.0, at.direction);
          leaving[i] = 1;
          const double start = per_sample ? block_.slip_start[k * B_ + i] : rule_.slip_start[k];
          a[i] -= start * at.direction / rule_.mass[k];  // friction opposes the new slip (eq 4.8)
          a[i] += leave_cutting / rule_.mass[k];         // a bit's cutting torque from its stick to its slip value
          block_.leave_lag[k * B_ + i] = time > 0.0 ? lag : 0.0;
          block_.leave_rate[k * B_ + i] = a[i] - (excited ? xi_[i] / rule_.mass[k] : 0.0);
        } else {
          a[i] = 0.0;  // held: the reaction is -r
          required[i] = r;
        }
      }
    }
  }

  const ModelSystem& s_;
  const StickRule& rule_;
  std::size_t B_;
  double dt_;
  const double* xi_;
  const DriveTorque& drive_;
  StickBlock& block_;
  Workspace& w_;
  double drive_inverse_mass_ = 0.0;
};

/// The reversal at u = 0 where the contact cannot hold (docs/path-integration.md section 2.2, the chapter solver's
/// reflect_at_zero). For each candidate of may_reach_zero, `block.scratch_a` holding the rates at the step's end with
/// the candidates on the ground speed: if the contact cannot hold there (|r| > s, eq 4.21) and the friction reversed
/// below u = 0 (eq 4.8) pushes the path back (drift b of s = d u below the line > 0), then b >> sqrt(G / dt) at the
/// step's scale and u = 0 reflects: testing the sign at the step's ends only misses the excursions inside it, an
/// O(sqrt(dt)) error. The step becomes the Skorokhod reflection of the Brownian bridge from s0 to s1 (frozen drift,
/// as in touched_band): the bridge's minimum m, drawn exactly from P(m < y) = exp(-2 (s0 - y)(s1 - y) / (G dt)) by
/// the second uniform of the crossing key (seed, stream, sample, step) (the first is the band draw of an armed
/// contact), gives the push L = max(0, -m) and the end s1 + L. The finite b delivers L below the line in a time
/// L / b during which the forward drift mu of s is missing (a pause at the line): the end is s1 + L - mu L / b.
/// The displacement keeps the stepper's end: x' = ground speed at the line either way, so the pause and the push
/// move it by O(L dt) on these steps only. Where the contact can hold, or b <= 0 (the reversed friction does not
/// push back: a real back rotation), the step is as without crossings (the located reversal at the step's end).
Status reflect_at_zero(const ModelSystem& s, const StickRule& rule, std::size_t B, double time, double dt,
                       const double* q, double* v, const StickRates& rates, const std::vector<std::uint8_t>& reflect,
                       StickBlock& block, Workspace& w, std::uint64_t step) {
  const std::size_t values = s.dofs * B;
  // The drifts of the sliding speed just off the line on either side (eq 4.22 without the noise): forward, friction
  // against the slip direction d; reversed, friction along it.
  std::vector<double> forward_v(block.scratch_v), reversed_v(block.scratch_v), forward_a(values), reversed_a(values);
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    const ContactPoint& c = s.contacts[k];
    const double just_off_line = 1e-12 * (1.0 + std::abs(c.ground_speed));
    for (std::size_t i = 0; i < B; ++i) {
      if (reflect[k * B + i] == 0) continue;
      const double d = block.contacts[k].direction(i);
      forward_v[c.dof * B + i] = c.ground_speed + d * just_off_line;
      reversed_v[c.dof * B + i] = c.ground_speed - d * just_off_line;
    }
  }
  DRILLSIM_TRY(model_mc::rates(s, B, time + dt, q, forward_v.data(), nullptr, forward_a.data(), w));
  correct_sample_friction(s, rule, B, forward_v.data(), forward_a.data(), block);
  rates.add_drive(forward_a.data());
  DRILLSIM_TRY(model_mc::rates(s, B, time + dt, q, reversed_v.data(), nullptr, reversed_a.data(), w));
  correct_sample_friction(s, rule, B, reversed_v.data(), reversed_a.data(), block);
  rates.add_drive(reversed_a.data());
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    const ContactPoint& c = s.contacts[k];
    stick_slip::ContactBlock& contact = block.contacts[k];
    for (std::size_t i = 0; i < B; ++i) {
      if (reflect[k * B + i] == 0) continue;
      const std::size_t at = c.dof * B + i;
      const double d = contact.direction(i);
      const double u0 = block.old_v[at] - c.ground_speed, u1 = v[at] - c.ground_speed;
      const double capacity = !block.capacity.empty() ? block.capacity[k * B + i] : rule.capacity[k];
      const double r = rule.mass[k] * block.scratch_a[at];
      const double mu = d * forward_a[at], b = d * reversed_a[at];
      if (stick_slip::holds(r, capacity) || !(b > 0.0)) {  // as without the crossings
        if (block.leaving[k * B + i] == 0 && contact.locate_slip(i, u0, u1).event == stick_slip::Event::reverse)
          contact.reverse(i);
        contact.track(i, u1);
        continue;
      }
      const double s0 = std::max(0.0, d * u0), s1 = d * u1;  // s0 clamped: a contact that has just left starts on 0
      // The bridge spans the part of the step in slip: after a leave located in the previous step, its lag too.
      const double lag = block.leaving[k * B + i] != 0 ? block.leave_lag[k * B + i] : 0.0;
      const double variance = rule.crossing_diffusion[k] * (dt + lag);
      const double uniform = uniforms({rule.crossing_seed, rule.crossing_stream, block.first_sample + i, step})[1];
      const double minimum = 0.5 * (s0 + s1 - std::sqrt((s1 - s0) * (s1 - s0) - 2.0 * variance * std::log(uniform)));
      if (minimum < 0.0) {
        const double push = -minimum;  // L (Skorokhod)
        const double s_end = std::max(0.0, s1 + push - mu * push / b);
        v[at] = c.ground_speed + d * s_end;
      }  // else the bridge stayed above 0: the free end, whatever the sign of its smooth part
      contact.track(i, v[at] - c.ground_speed);
    }
  }
  return Status::ok();
}

}  // namespace

Status step_with_stick(const ModelSystem& s, const StickRule& rule, const StochasticStepper& stepper, std::size_t B,
                       double time, double dt, double* q, double* v, const double* xi, const DriveTorque& drive,
                       StickBlock& block, Workspace& w, std::uint64_t step) noexcept {
  try {
    const std::size_t values = s.dofs * B, contacts = s.contacts.size();
    const bool second = !s.first_order;
    const auto capacity = [&](std::size_t k, std::size_t i) {
      return !block.capacity.empty() ? block.capacity[k * B + i] : rule.capacity[k];
    };
    block.old_v.assign(v, v + values);
    if (second) block.old_q.assign(q, q + values);
    StickRates rates(s, rule, B, dt, xi, drive, block, w);
    DRILLSIM_TRY(stepper.step(rates, stochastic_step(s, B, time, dt, q, v, w)));
    // A leave located inside the previous step (hold_or_leave, eq 4.23) slipped for the lag (1 - f) dt before this
    // step began: its speed at this step's start was the rate at u = 0+ (eq 4.8) plus the previous step's held noise
    // (eq 4.22) times the lag, and its position that times half the lag. Carried over the step to first order.
    for (std::size_t k = 0; k < contacts; ++k) {
      const ContactPoint& c = s.contacts[k];
      const bool excited = xi != nullptr && s.excitation_dof == c.dof;
      for (std::size_t i = 0; i < B; ++i) {
        if (block.leaving[k * B + i] == 0) continue;
        const double lag = block.leave_lag[k * B + i];
        const double noise = excited ? block.previous_xi[i] / rule.mass[k] : 0.0;
        const double gained = (block.leave_rate[k * B + i] + noise) * lag;
        v[c.dof * B + i] += gained;
        if (second) q[c.dof * B + i] += gained * (dt + 0.5 * lag);
      }
    }
    if (xi != nullptr) block.previous_xi.assign(xi, xi + B);
    // Slip phase: a sliding speed that reaches the band sticks if the contact can hold it there (eqs 4.10, 4.21).
    bool any_band = false;
    block.scratch_v.assign(v, v + values);
    std::vector<stick_slip::Located> band(contacts * B);
    std::vector<std::uint8_t> reflect(contacts * B, 0);  // the reflection at u = 0 may apply (section 2.2)
    bool any_reflect = false;
    std::fill(block.bridged.begin(), block.bridged.end(), std::uint8_t{0});
    for (std::size_t k = 0; k < contacts; ++k) {
      const ContactPoint& c = s.contacts[k];
      stick_slip::ContactBlock& contact = block.contacts[k];
      for (std::size_t i = 0; i < B; ++i) {
        if (contact.sticking(i)) continue;
        const double u0 = block.old_v[c.dof * B + i] - c.ground_speed, u1 = v[c.dof * B + i] - c.ground_speed;
        const double slipped = dt + (block.leaving[k * B + i] != 0 ? block.leave_lag[k * B + i] : 0.0);
        if (xi != nullptr && may_reach_zero(rule, k, contact, i, u0, u1, slipped)) {
          // Decided below, once the holding torque and the drifts at u = 0 are known.
          reflect[k * B + i] = 1;
          block.scratch_v[c.dof * B + i] = c.ground_speed;
          any_reflect = true;
          continue;
        }
        if (block.leaving[k * B + i] != 0) {
          contact.track(i, u1);
          continue;
        }
        const stick_slip::Located at = contact.locate_slip(i, u0, u1);
        if (at.event == stick_slip::Event::reach_band) {
          band[k * B + i] = at;
          block.scratch_v[c.dof * B + i] = c.ground_speed;
          any_band = true;
          continue;
        }
        if (at.event == stick_slip::Event::none && xi != nullptr &&
            touched_band(rule, k, contact, i, u0, u1, dt, block.first_sample + i, step)) {
          // Touched the band inside the step and came back: a band candidate at the step's end, like one the step
          // ends show; the touching instant is unknown, the step's middle is its mean to the order kept here.
          band[k * B + i] = stick_slip::Located{stick_slip::Event::reach_band, 0.5, 0};
          block.bridged[k * B + i] = 1;
          block.scratch_v[c.dof * B + i] = c.ground_speed;
          any_band = true;
          continue;
        }
        if (at.event == stick_slip::Event::reverse) contact.reverse(i);
        contact.track(i, u1);
      }
    }
    if (!any_band && !any_reflect) return Status::ok();
    // A band candidate that holds entered stick at the located fraction f of the step (linear in u, locate_slip; the
    // step's middle for a crossing drawn by the bridge) and moved with the ground for the rest of it (eq 4.21): its
    // position is the Hermite interpolant of the step's ends at f plus Omega (1 - f) dt, as the chapter solver's.
    if (second) {
      block.scratch_q.assign(q, q + values);
      for (std::size_t k = 0; k < contacts; ++k) {
        const ContactPoint& c = s.contacts[k];
        for (std::size_t i = 0; i < B; ++i) {
          const stick_slip::Located& at = band[k * B + i];
          if (at.event != stick_slip::Event::reach_band) continue;
          const std::size_t j = c.dof * B + i;
          const double f = std::clamp(at.fraction, 0.0, 1.0);
          block.scratch_q[j] =
              stick_slip::hermite(block.old_q[j], block.old_v[j], q[j], v[j], dt, f) + c.ground_speed * (1.0 - f) * dt;
        }
      }
    }
    const double* q_held = second ? block.scratch_q.data() : q;
    // The holding torque at the step's end with the candidates moved onto the ground speed (no friction, no noise).
    block.scratch_a.resize(values);
    DRILLSIM_TRY(model_mc::rates(s, B, time + dt, q_held, block.scratch_v.data(), nullptr, block.scratch_a.data(), w));
    rates.add_drive(block.scratch_a.data());
    if (any_reflect) DRILLSIM_TRY(reflect_at_zero(s, rule, B, time, dt, q, v, rates, reflect, block, w, step));
    for (std::size_t k = 0; k < contacts; ++k) {
      const ContactPoint& c = s.contacts[k];
      stick_slip::ContactBlock& contact = block.contacts[k];
      for (std::size_t i = 0; i < B; ++i) {
        const stick_slip::Located& at = band[k * B + i];
        if (at.event != stick_slip::Event::reach_band) continue;
        const double r = rule.mass[k] * block.scratch_a[c.dof * B + i];
        if (stick_slip::holds(r, capacity(k, i))) {
          const double f = std::clamp(at.fraction, 0.0, 1.0);
          const double entered_at = second ? q_held[c.dof * B + i] - c.ground_speed * (1.0 - f) * dt : 0.0;
          contact.enter_stick(i, time + f * dt, entered_at);
          if (second) q[c.dof * B + i] = q_held[c.dof * B + i];
          v[c.dof * B + i] = c.ground_speed;
          block.required[k * B + i] = r;
          if (block.bridged[k * B + i] != 0) ++block.crossing_entries[k * B + i];
        } else {
          contact.pass_band(i);
        }
      }
    }
    return Status::ok();
  } catch (const std::exception& error) {
    return Status::failure(std::string("monte_carlo stick events: ") + error.what());
  }
}

}  // namespace drillsim::model_mc
