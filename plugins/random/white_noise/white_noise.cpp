// Random input `white_noise`: band-unlimited Gaussian white noise xi(t) of two-sided spectral density S0,
// E[xi(t) xi(t + tau)] = 2 pi S0 delta(tau), the random bit torque of eq 3.9 and the kinetic-friction noise
// W(t) of eq 4.22. Sampled as the seed does (eqs 3.17, 4.39):
//   xi(t_i) = mean + sqrt(2 pi S0 / dt) U_i,   U_i standard normal, independent between steps,
// so that the step average over dt carries the white noise's impulse variance 2 pi S0 dt / dt^2.
// Solvers that already integrate the noise over a step (stochastic Newmark, Appendix A: G = 2 pi S0) take S0
// from the parameters instead of drawing these values.
#include <cmath>
#include <drillsim/parameter_ranges.hpp>
#include <drillsim/random_block.hpp>
#include <drillsim/sdk.hpp>
#include <limits>
#include <string>

namespace {

constexpr double two_pi = 6.283185307179586476925286766559;

class WhiteNoise final : public drillsim::RandomInput {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("S0", "(unit)^2 s", "two-sided spectral density: E[xi(t) xi(t+tau)] = 2 pi S0 delta(tau)")
            .at_least(0.0),
        drillsim::real("mean", "(unit)", "constant added to the noise").otherwise(0.0),
        drillsim::text("unit", "SI unit of the noise values (e.g. N m for a bit torque)").otherwise(std::string("1")),
    };
  }

  explicit WhiteNoise(const drillsim::ParameterSet& p)
      : spectral_density_(p.real("S0")), mean_(p.real("mean")), unit_(p.text("unit")) {
    drillsim::random_inputs::enforce_ranges(schema(), p);
  }

  static constexpr drillsim::RandomNature nature = drillsim::RandomNature::process;
  bool is_process() const noexcept override { return true; }
  const char* unit() const noexcept override { return unit_.c_str(); }
  double mean(double) const noexcept override { return mean_; }
  // Eq 3.17: the variance of one sampled value grows as the step shrinks.
  double variance(double dt) const noexcept override {
    return dt > 0.0 ? two_pi * spectral_density_ / dt : std::numeric_limits<double>::quiet_NaN();
  }

  drillsim::Status draw(const drillsim::RandomRequest& request) const noexcept override {
    DRILLSIM_TRY(drillsim::random_inputs::check_request("white_noise", request, 0, true));
    const double scale = std::sqrt(two_pi * spectral_density_ / request.dt);
    // The draw at every step of every slipping sample is the hot path of the stick-slip and FEM Monte Carlo:
    // the vectorised Philox4x32 and Box-Muller of drillsim/random_block.hpp, a block of samples per call.
    drillsim::fill_standard_normals({request.seed, request.stream, request.first_sample, request.step},
                                    request.sample_count, request.values);
    for (std::size_t i = 0; i < request.sample_count; ++i) request.values[i] = mean_ + scale * request.values[i];
    return drillsim::Status::ok();
  }

 private:
  double spectral_density_, mean_;
  std::string unit_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(WhiteNoise, "white_noise", "1.0.0",
                       "Gaussian white noise of two-sided density S0, sampled as sqrt(2 pi S0 / dt) U (eq 3.17)")
