// Exact stationary moments of a ModelSystem under white noise, for the solvers' benchmarks (docs/benchmarks.md):
//   fokker_planck  one DOF with a potential: the exact stationary Fokker-Planck density by quadrature,
//       second order (damping linear, f = f(x)):  p(x, v) ~ exp(-(c / (pi S0)) (m v^2 / 2 + U(x))),
//                                                  U(x) = int_0^x (k s + f(s) - b - mu_xi) ds
//       first order (any drift F(w)):             p(w) ~ exp((M / (pi S0)) int_0^w F(u) du),
//                                                  F = b - c w - f(w) + g(w) + mu_xi
//     for white noise of two-sided density S0 (E[xi(t) xi(t + tau)] = 2 pi S0 delta(tau)) and mean mu_xi;
//   lyapunov  any linear model (no nonlinear force, no contact, no prescribed speed): the mean from the static
//     equations and the covariance from A P + P A^T + Q = 0 (drillsim/linear_response.hpp), Gaussian.
//
// A bit-rock contact (make_system's cutting torque plus friction, eqs 4.7-4.8) has a stationary state only when its
// cutting torque does not vary in time: then it is the friction contact plus a constant applied torque, and the
// stationary solvers run it as that (time_invariant_bit_rock below).
#pragma once

#include <drillsim/sdk.hpp>
#include <string>

#include "engines/model/model_system.hpp"

namespace drillsim::model_mc {

/// Mean, second moment and P(< 0) of one stationary variable.
struct StationaryMoments {
  double mean = 0.0, second_moment = 0.0, negative_probability = 0.0;
};

struct StationaryReference {
  bool has_displacement = false;  // second-order models: the response DOF's displacement
  StationaryMoments displacement = {}, rate = {};
  std::string method = {};
};

/// Refuses (not_provided, saying why) a system outside the method's assumptions. `dof` is the response DOF.
Status fokker_planck_reference(const ModelSystem& system, double spectral_density, double noise_mean,
                               StationaryReference& out);
/// The stationary solvers' form of a bit-rock contact: when the cutting torque T_cut of every bit-rock contact is
/// one constant (harmonic_cutting with b = 0: a, eq 4.7), adds it to the load of its DOF and makes the contact a
/// friction contact of scale W r_b (eq 4.8), the same physics (model_system.hpp's rates). A cutting torque that varies
/// in time (a + b sin(omega_1 t)) has no stationary state: refused in `report` at [bit_rock] (its harmonic_amplitude
/// where the law reports one, else its plugin), naming `solver` and the solvers that do run it; returns false then.
bool time_invariant_bit_rock(ConfigReport& report, const std::string& solver, ModelSystem& system);

Status lyapunov_reference(const ModelSystem& system, std::size_t dof, double spectral_density, double noise_mean,
                          StationaryReference& out);

}  // namespace drillsim::model_mc
