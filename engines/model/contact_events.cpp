#include "contact_events.hpp"

#include <algorithm>
#include <cmath>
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

Status make_stick_rule(const ModelSystem& s, StickRule& rule) {
  rule = StickRule{};
  if (s.contacts.empty()) return Status::ok();
  if (s.friction == nullptr) return Status::invalid("[model] has a friction contact but the config has no [friction]");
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

Status step_with_stick(const ModelSystem& s, const StickRule& rule, Scheme scheme, std::size_t B, double time,
                       double dt, double* q, double* v, const double* xi, const DriveTorque& drive, StickBlock& block,
                       Workspace& w) noexcept {
  try {
    // The drive's torque, held over the step, on its (lumped) DOF: a_d += T / M_dd.
    const double drive_inverse_mass = drive.values != nullptr ? 1.0 / s.mass(static_cast<Eigen::Index>(drive.dof),
                                                                             static_cast<Eigen::Index>(drive.dof))
                                                              : 0.0;
    auto add_drive = [&](double* a) {
      if (drive.values == nullptr) return;
      double* row = a + drive.dof * B;
      for (std::size_t i = 0; i < B; ++i) row[i] += drive.values[i] * drive_inverse_mass;
    };
    const std::size_t values = s.dofs * B, contacts = s.contacts.size();
    const bool second = !s.first_order;
    block.old_v.assign(v, v + values);
    w.a0.resize(values);
    DRILLSIM_TRY(rates(s, B, time, q, v, xi, w.a0.data(), w));
    correct_sample_friction(s, rule, B, v, w.a0.data(), block);
    add_drive(w.a0.data());
    const bool per_sample = !block.capacity.empty();
    auto capacity = [&](std::size_t k, std::size_t i) {
      return per_sample ? block.capacity[k * B + i] : rule.capacity[k];
    };
    // Stick phase: the holding torque at the step's start decides whether the contact still holds (eq 4.23).
    for (std::size_t k = 0; k < contacts; ++k) {
      const ContactPoint& c = s.contacts[k];
      stick_slip::ContactBlock& contact = block.contacts[k];
      double* a = w.a0.data() + c.dof * B;
      double* required = block.required.data() + k * B;
      std::uint8_t* leaving = block.leaving.data() + k * B;
      const bool excited = xi != nullptr && s.excitation_dof == c.dof;
      for (std::size_t i = 0; i < B; ++i) {
        leaving[i] = 0;
        if (!contact.sticking(i)) continue;
        // rates() applied no friction (u = 0, sgn 0): M_cc a_c is the net force the friction must balance.
        const double r = rule.mass[k] * a[i] - (excited ? xi[i] : 0.0);
        const stick_slip::Located at = contact.locate_stick(required[i], r, capacity(k, i), capacity(k, i));
        if (at.event == stick_slip::Event::leave_stick) {
          const double instant = std::max(0.0, time - (1.0 - at.fraction) * dt);
          contact.leave_stick(i, instant, second ? q[c.dof * B + i] : 0.0, at.direction);
          leaving[i] = 1;
          const double start = per_sample ? block.slip_start[k * B + i] : rule.slip_start[k];
          a[i] -= start * at.direction / rule.mass[k];  // friction opposes the new slip (eq 4.8)
        } else {
          a[i] = 0.0;  // held: the reaction is -r
          required[i] = r;
        }
      }
    }
    if (scheme == Scheme::euler_maruyama) {
      for (std::size_t k = 0; k < values; ++k) v[k] += dt * w.a0[k];
      if (second)
        for (std::size_t k = 0; k < values; ++k) q[k] += dt * v[k];
    } else {
      w.v1.resize(values);
      w.a1.resize(values);
      for (std::size_t k = 0; k < values; ++k) w.v1[k] = v[k] + dt * w.a0[k];
      if (second) {
        w.q1.resize(values);
        for (std::size_t k = 0; k < values; ++k) w.q1[k] = q[k] + dt * v[k];
      }
      DRILLSIM_TRY(rates(s, B, time + dt, second ? w.q1.data() : nullptr, w.v1.data(), xi, w.a1.data(), w));
      correct_sample_friction(s, rule, B, w.v1.data(), w.a1.data(), block);
      add_drive(w.a1.data());
      for (std::size_t k = 0; k < contacts; ++k) {
        const std::size_t dof = s.contacts[k].dof;
        for (std::size_t i = 0; i < B; ++i)
          if (block.contacts[k].sticking(i) && block.leaving[k * B + i] == 0) w.a1[dof * B + i] = 0.0;
      }
      if (second)
        for (std::size_t k = 0; k < values; ++k) q[k] += 0.5 * dt * (v[k] + w.v1[k]);
      for (std::size_t k = 0; k < values; ++k) v[k] += 0.5 * dt * (w.a0[k] + w.a1[k]);
    }
    // Slip phase: a sliding speed that reaches the band sticks if the contact can hold it there (eqs 4.10, 4.21).
    bool any_band = false;
    block.scratch_v.assign(v, v + values);
    std::vector<stick_slip::Located> band(contacts * B);
    for (std::size_t k = 0; k < contacts; ++k) {
      const ContactPoint& c = s.contacts[k];
      stick_slip::ContactBlock& contact = block.contacts[k];
      for (std::size_t i = 0; i < B; ++i) {
        if (contact.sticking(i)) continue;
        const double u0 = block.old_v[c.dof * B + i] - c.ground_speed, u1 = v[c.dof * B + i] - c.ground_speed;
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
        if (at.event == stick_slip::Event::reverse) contact.reverse(i);
        contact.track(i, u1);
      }
    }
    if (!any_band) return Status::ok();
    // The holding torque at the step's end with the candidates moved onto the ground speed (no friction, no noise).
    block.scratch_a.resize(values);
    DRILLSIM_TRY(rates(s, B, time + dt, q, block.scratch_v.data(), nullptr, block.scratch_a.data(), w));
    add_drive(block.scratch_a.data());
    for (std::size_t k = 0; k < contacts; ++k) {
      const ContactPoint& c = s.contacts[k];
      stick_slip::ContactBlock& contact = block.contacts[k];
      for (std::size_t i = 0; i < B; ++i) {
        const stick_slip::Located& at = band[k * B + i];
        if (at.event != stick_slip::Event::reach_band) continue;
        const double r = rule.mass[k] * block.scratch_a[c.dof * B + i];
        if (stick_slip::holds(r, capacity(k, i))) {
          contact.enter_stick(i, time + at.fraction * dt, second ? q[c.dof * B + i] : 0.0);
          v[c.dof * B + i] = c.ground_speed;
          block.required[k * B + i] = r;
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
