// Posterior of the friction factors under the seed's random-friction model (strategy 1, eqs 6.4-6.5):
// every element's friction is N(m, s^2), m the cased- or open-hole mean; a recorded hook load is one draw of
// the random hook load plus measurement noise sigma. By the delta method (the seed's Fig 6.9: the spread of
// the hook load is linear in s; tests/drag checks it to 0.2 %) the hook load is Gaussian with mean F(m) and
// variance s^2 V + sigma^2, V = sum_i (dF/dmu_i)^2. A random-walk Metropolis chain samples (m_cased, m_open,
// s, sigma): priors flat on m >= 0 and s >= 0, 1/sigma for the noise; its proposals and acceptance draws come
// from the counter-based streams (drillsim/random.hpp), keyed by the step, so a chain is reproducible bit for
// bit. Metropolis rather than a Laplace approximation: s and sigma trade off, and the posterior of s piles up
// against s = 0 whenever the data do not resolve it; a Gaussian at the mode misstates exactly that.
#pragma once

#include <cstdint>
#include <drillsim/status.hpp>
#include <functional>
#include <vector>

namespace drillsim::friction_calibration {

struct PosteriorSettings {
  std::uint64_t seed = 0, stream = 0;
  std::size_t steps = 20000, burn_in = 2000;
  std::vector<double> start;  // m_cased, m_open (or m), s, sigma
  std::vector<double> step;   // p x p lower-triangular, row-major: a proposal is theta + step z, z ~ N(0, I)
};

struct PosteriorChain {
  std::vector<std::vector<double>> draws;  // per parameter, the steps after burn-in
  double acceptance = 0.0;
};

/// mean(theta_m, out): F(m) of every observation, theta_m = the friction means.
using MeanModel = std::function<Status(const std::vector<double>& means, std::vector<double>& out)>;

/// `variance_factor` is V per observation; the last two parameters are s and sigma.
Status sample_posterior(const MeanModel& mean, const std::vector<double>& observed,
                        const std::vector<double>& variance_factor, const PosteriorSettings& settings,
                        PosteriorChain& chain);

}  // namespace drillsim::friction_calibration
