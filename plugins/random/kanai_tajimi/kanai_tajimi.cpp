// Random input `kanai_tajimi`: Kanai-Tajimi filtered white noise, the coloured bit excitation of Chevallier's
// lateral drillstring model (the seed cites it in its review and chapter 3 introduction, once for PDC bits and
// once for tri-cone bits; the model is the same either way). A ground filter of frequency omega_g and damping zeta_g,
//   x'' + 2 zeta_g omega_g x' + omega_g^2 x = -n(t),   E[n(t) n(t+s)] = 2 pi S0 delta(s),
// is driven by white noise n of two-sided density S0; the output is the filter's absolute acceleration
//   y = x'' + n = -(2 zeta_g omega_g x' + omega_g^2 x)   (+ the constant `mean`),
// whose two-sided spectrum is the Kanai-Tajimi spectrum
//   S(w) = S0 (omega_g^4 + 4 zeta_g^2 omega_g^2 w^2) / ((omega_g^2 - w^2)^2 + 4 zeta_g^2 omega_g^2 w^2).
// Choice: y is written through the filter state only, so the raw white noise never enters a sampled value;
// y is a continuous coloured process of finite variance (S(w) ~ 4 zeta^2 omega^2 S0 / w^2 at high w):
//   Var y = 4 zeta^2 w^2 Var x' + w^4 Var x = pi S0 omega_g (1 + 4 zeta_g^2) / (2 zeta_g),
// and its autocovariance at lag k steps is c^T Phi^k P c, c = -(omega_g^2, 2 zeta_g omega_g).
// Sampling is exact (filter_discretisation.hpp): the state starts from the stationary law N(0, P) at step 0
// and moves by the exact transition s_{k+1} = Phi s_k + L U (L L^T = Q), so every step's marginal is the
// stationary one and mean() / variance() do not depend on dt. State: (x, x') per sample.
// Phi and L are recomputed once per draw() call (a few hundred flops, amortised over the block) rather than
// cached: draw() is const and runs concurrently on one object from the host's thread pool.
#include <cmath>
#include <drillsim/parameter_ranges.hpp>
#include <drillsim/sdk.hpp>
#include <string>

#include "filter_discretisation.hpp"

namespace {

constexpr double two_pi = 6.283185307179586476925286766559;
constexpr double pi = 3.141592653589793238462643383280;

class KanaiTajimi final : public drillsim::RandomInput {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("S0", "(unit)^2 s", "two-sided spectral density of the white noise driving the filter")
            .at_least(0.0),
        drillsim::real("omega_g", "rad/s", "natural frequency of the ground filter").above(0.0),
        drillsim::real("zeta_g", "1", "damping ratio of the ground filter").above(0.0),
        drillsim::real("mean", "(unit)", "constant added to the filtered noise").otherwise(0.0),
        drillsim::text("unit", "SI unit of the values (that of the driving noise)").otherwise(std::string("1")),
    };
  }

  explicit KanaiTajimi(const drillsim::ParameterSet& p)
      : spectral_density_(p.real("S0")),
        omega_(p.real("omega_g")),
        zeta_(p.real("zeta_g")),
        mean_(p.real("mean")),
        unit_(p.text("unit")) {
    drillsim::random_inputs::enforce_ranges(schema(), p);
  }

  static constexpr drillsim::RandomNature nature = drillsim::RandomNature::process;
  bool is_process() const noexcept override { return true; }
  std::size_t state_size() const noexcept override { return 2; }
  const char* unit() const noexcept override { return unit_.c_str(); }
  double mean(double) const noexcept override { return mean_; }
  double variance(double) const noexcept override {
    return pi * spectral_density_ * omega_ * (1.0 + 4.0 * zeta_ * zeta_) / (2.0 * zeta_);
  }

  drillsim::Status draw(const drillsim::RandomRequest& request) const noexcept override {
    DRILLSIM_TRY(drillsim::random_inputs::check_request("kanai_tajimi", request, 2, request.step > 0));
    const double intensity = two_pi * spectral_density_;
    const double c_x = -omega_ * omega_, c_v = -2.0 * zeta_ * omega_;
    drillsim::VariateKey key{request.seed, request.stream, request.first_sample, request.step};
    if (request.step == 0) {
      const auto p = drillsim::random_inputs::filter_stationary_covariance(omega_, zeta_, intensity);
      const double sd_x = std::sqrt(p.xx), sd_v = std::sqrt(p.vv);  // P is diagonal
      for (std::size_t i = 0; i < request.sample_count; ++i, ++key.sample) {
        const auto u = drillsim::standard_normals(key);
        double* s = request.state + 2 * i;
        s[0] = sd_x * u[0];
        s[1] = sd_v * u[1];
        request.values[i] = mean_ + c_x * s[0] + c_v * s[1];
      }
      return drillsim::Status::ok();
    }
    const auto step = drillsim::random_inputs::discretise_filter(omega_, zeta_, intensity, request.dt);
    const auto& f = step.transition;
    const auto& l = step.covariance_factor;
    for (std::size_t i = 0; i < request.sample_count; ++i, ++key.sample) {
      const auto u = drillsim::standard_normals(key);
      double* s = request.state + 2 * i;
      const double x = f.xx * s[0] + f.xv * s[1] + l.xx * u[0];
      const double v = f.vx * s[0] + f.vv * s[1] + l.vx * u[0] + l.vv * u[1];
      s[0] = x;
      s[1] = v;
      request.values[i] = mean_ + c_x * x + c_v * v;
    }
    return drillsim::Status::ok();
  }

 private:
  double spectral_density_, omega_, zeta_, mean_;
  std::string unit_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(KanaiTajimi, "kanai_tajimi", "1.0.0",
                       "Kanai-Tajimi filtered white noise (absolute filter acceleration), exact discretisation")
