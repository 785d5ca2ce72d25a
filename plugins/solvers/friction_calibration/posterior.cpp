#include "posterior.hpp"

#include <cmath>
#include <drillsim/random.hpp>
#include <limits>
#include <string>

namespace drillsim::friction_calibration {
namespace {

/// log posterior, up to a constant; -inf outside the support.
double log_posterior(const std::vector<double>& theta, const std::vector<double>& predicted,
                     const std::vector<double>& observed, const std::vector<double>& variance_factor) {
  const std::size_t p = theta.size();
  const double s = theta[p - 2], sigma = theta[p - 1];
  for (std::size_t k = 0; k + 2 < p; ++k)
    if (theta[k] < 0.0) return -std::numeric_limits<double>::infinity();
  if (s < 0.0 || !(sigma > 0.0)) return -std::numeric_limits<double>::infinity();
  double log_p = -std::log(sigma);  // Jeffreys prior on the noise
  for (std::size_t j = 0; j < observed.size(); ++j) {
    const double v = s * s * variance_factor[j] + sigma * sigma;
    const double r = observed[j] - predicted[j];
    log_p -= 0.5 * (std::log(v) + r * r / v);
  }
  return log_p;
}

}  // namespace

Status sample_posterior(const MeanModel& mean, const std::vector<double>& observed,
                        const std::vector<double>& variance_factor, const PosteriorSettings& settings,
                        PosteriorChain& chain) {
  const std::size_t p = settings.start.size();
  if (p < 3 || settings.step.size() != p * p || variance_factor.size() != observed.size())
    return Status::invalid("posterior: inconsistent parameter or observation counts");
  if (p > 4) return Status::invalid("posterior: at most two friction means (one Philox call proposes four values)");
  std::vector<double> theta = settings.start, predicted, proposed_prediction;
  DRILLSIM_TRY(mean(std::vector<double>(theta.begin(), theta.end() - 2), predicted));
  double current = log_posterior(theta, predicted, observed, variance_factor);
  if (!std::isfinite(current)) return Status::invalid("posterior: the start lies outside the prior's support");
  chain = PosteriorChain{};
  chain.draws.assign(p, {});
  std::size_t accepted = 0;
  for (std::size_t step = 0; step < settings.steps; ++step) {
    const VariateKey key{settings.seed, settings.stream, step, 0};
    const std::array<double, 4> z = standard_normals(key, 0);
    std::vector<double> proposal = theta;
    for (std::size_t a = 0; a < p; ++a)
      for (std::size_t b = 0; b <= a; ++b) proposal[a] += settings.step[a * p + b] * z[b];
    double candidate = -std::numeric_limits<double>::infinity();
    bool inside = true;
    for (std::size_t k = 0; k + 2 < p; ++k) inside = inside && proposal[k] >= 0.0;
    inside = inside && proposal[p - 2] >= 0.0 && proposal[p - 1] > 0.0;
    if (inside) {
      DRILLSIM_TRY(mean(std::vector<double>(proposal.begin(), proposal.end() - 2), proposed_prediction));
      candidate = log_posterior(proposal, proposed_prediction, observed, variance_factor);
    }
    // Metropolis: the random walk is symmetric, so accept with probability min(1, ratio of posteriors).
    if (std::log(uniforms(key, 1)[0]) < candidate - current) {
      theta = proposal;
      predicted.swap(proposed_prediction);
      current = candidate;
      ++accepted;
    }
    if (step >= settings.burn_in)
      for (std::size_t k = 0; k < p; ++k) chain.draws[k].push_back(theta[k]);
  }
  chain.acceptance = static_cast<double>(accepted) / static_cast<double>(settings.steps);
  return Status::ok();
}

}  // namespace drillsim::friction_calibration
