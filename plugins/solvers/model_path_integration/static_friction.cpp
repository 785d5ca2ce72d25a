#include "static_friction.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <drillsim/random.hpp>
#include <drillsim/random_block.hpp>
#include <vector>

#include "engines/model/contact_events.hpp"

namespace drillsim::model_pi {

bool untruncated_gaussian(const RandomInput& input) {
  if (input.is_process()) return false;
  const double mean = input.mean(0.0), sd = std::sqrt(input.variance(0.0));
  if (!std::isfinite(mean) || !(sd >= 0.0) || !std::isfinite(sd)) return false;
  // 64 draws at arbitrary fixed keys; any other law differs at the first of them.
  constexpr std::size_t count = 64;
  const VariateKey key{20261225, 0x7374617469635fULL, 0, 0};
  std::vector<double> drawn(count, 0.0), scalar(count, 0.0), block(count, 0.0);
  RandomRequest request;
  request.seed = key.seed;
  request.stream = key.stream;
  request.first_sample = key.sample;
  request.sample_count = count;
  request.step = key.step;
  request.dt = 1.0;
  request.values = drawn.data();
  if (!input.draw(request)) return false;
  fill_standard_normals(key, count, block.data());
  bool as_scalar = true, as_block = true;
  for (std::size_t i = 0; i < count; ++i) {
    VariateKey k = key;
    k.sample += i;
    const double tolerance = 1e-12 * (std::abs(mean) + sd);
    as_scalar = as_scalar && std::abs(drawn[i] - (mean + sd * standard_normal(k))) <= tolerance;
    as_block = as_block && std::abs(drawn[i] - (mean + sd * block[i])) <= tolerance;
  }
  return as_scalar || as_block;
}

std::string kinetic_follows_static(const FrictionLaw& law, double mean, double sd) {
  const double e = law.stick_tolerance();
  const double low = mean - 4.0 * sd, high = mean + 4.0 * sd;
  for (double u : {0.0, e, 10.0 * e, 100.0 * e, 1e9 * e}) {
    const double own = model_mc::kinetic_at(law, u);
    const double at_low = model_mc::kinetic_at(law, u, &low), at_high = model_mc::kinetic_at(law, u, &high);
    if (!(at_low == own && at_high == own))
      return "at sliding speed " + std::to_string(u) + ": " + std::to_string(at_low) +
             " for mu_s = " + std::to_string(low) + ", " + std::to_string(at_high) +
             " for mu_s = " + std::to_string(high);
  }
  return "";
}

}  // namespace drillsim::model_pi
