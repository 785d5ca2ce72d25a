// Exact stationary moments of a ModelSystem under white noise, for the solvers' benchmarks (docs/benchmarks.md):
//   fokker_planck  one DOF with a potential: the exact stationary Fokker-Planck density by quadrature,
//       second order (damping linear, f = f(x)):  p(x, v) ~ exp(-(c / (pi S0)) (m v^2 / 2 + U(x))),
//                                                  U(x) = int_0^x (k s + f(s) - b - mu_xi) ds
//       first order (any drift F(w)):             p(w) ~ exp((M / (pi S0)) int_0^w F(u) du),
//                                                  F = b - c w - f(w) + g(w) + mu_xi
//     for white noise of two-sided density S0 (E[xi(t) xi(t + tau)] = 2 pi S0 delta(tau)) and mean mu_xi;
//   lyapunov  any linear model (no nonlinear force, no contact, no prescribed speed): the mean from the static
//     equations and the covariance from A P + P A^T + Q = 0 (drillsim/linear_response.hpp), Gaussian.
#pragma once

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
Status lyapunov_reference(const ModelSystem& system, std::size_t dof, double spectral_density, double noise_mean,
                          StationaryReference& out);

}  // namespace drillsim::model_mc
