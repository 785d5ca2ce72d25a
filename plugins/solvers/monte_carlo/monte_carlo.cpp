// Solver `monte_carlo`: Monte Carlo of any ElementModel (its linear part, nonlinear force, drives and friction
// contacts, drillsim/element_model.hpp) under any random input at its `excitation` DOF, stepped by a stochastic
// scheme chosen in the config (engines/model/model_system.hpp: semi-implicit Euler-Maruyama or stochastic Heun), a
// block of samples at a time in structure-of-arrays layout. It reports the stationary moments of the response DOF -
// mean, E[x^2] and P(x < 0) of the displacement (second-order models) and of the rate - as averages over the
// window [statistics_start, duration] of each sample, with standard errors over the independent samples. With
// `reference`, it compares them with an exact value (engines/model/stationary_reference.hpp) and writes the z-scores:
// the benchmarks of configs/benchmarks/ (docs/benchmarks.md).
#include <algorithm>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <string>
#include <vector>

#include "engines/model/model_system.hpp"
#include "engines/model/stationary_reference.hpp"

namespace {

using drillsim::Status;
namespace mc = drillsim::model_mc;

constexpr std::size_t window_values = 6;  // x, x^2, 1{x<0}, v, v^2, 1{v<0}, averaged over the window
constexpr std::size_t values_per_sample = window_values + 2;  // and the final x, v

class MonteCarlo final : public drillsim::Solver {
 public:
  static drillsim::Schema schema() {
    using drillsim::real;
    return {
        drillsim::integer("samples", "independent samples").at_least(2).otherwise(std::int64_t{1000}),
        real("dt", "s", "time step").above(0.0),
        real("duration", "s", "simulated time span of each sample").above(0.0),
        real("statistics_start", "s", "start of the averaging window (the transient from rest is left out)")
            .at_least(0.0),
        drillsim::integer("record_every", "steps between the values the window averages")
            .at_least(1)
            .otherwise(std::int64_t{1}),
        drillsim::choice("scheme", {"heun", "euler_maruyama"},
                         "stochastic Heun (weak order 2 for additive noise) or semi-implicit Euler-Maruyama (order 1)")
            .otherwise(std::string("heun")),
        drillsim::text("response_dof", "DOF role whose statistics are reported").otherwise(std::string("response")),
        drillsim::choice("reference", {"none", "fokker_planck", "lyapunov"},
                         "exact stationary moments to compare with: the Fokker-Planck density of a one-DOF "
                         "system with a potential, or the Lyapunov covariance of a linear model (white noise)")
            .otherwise(std::string("none")),
    };
  }
  static std::vector<drillsim::Slot> slots() {
    return {{"model", drillsim::PluginKind::element_model, true, false, "any element model (ABI 4 contract)"},
            {"excitation", drillsim::PluginKind::random_input, true, false,
             "random force at the model's 'excitation' DOF (N, or N m on a rotation)"},
            {"friction", drillsim::PluginKind::friction_law, false, false,
             "the law of the model's friction contacts (required when the model has one)"}};
  }

  explicit MonteCarlo(const drillsim::ParameterSet& p)
      : samples_(static_cast<std::uint64_t>(p.integer("samples"))),
        dt_(p.real("dt")),
        duration_(p.real("duration")),
        start_(p.real("statistics_start")),
        record_every_(static_cast<std::uint64_t>(p.integer("record_every"))),
        scheme_(p.text("scheme") == "heun" ? mc::Scheme::heun : mc::Scheme::euler_maruyama),
        response_role_(p.text("response_dof")),
        reference_(p.text("reference")) {
    steps_ = drillsim::whole_count(duration_, dt_, "dt", "the number of steps duration / dt");
    if (!(start_ < duration_))
      throw drillsim::ParameterError("statistics_start", "statistics_start = " + std::to_string(start_) +
                                                             " s is not below duration = " + std::to_string(duration_) +
                                                             " s (rule: a window)");
    first_recorded_ = static_cast<std::uint64_t>(std::ceil(start_ / dt_ - 1e-9));
    if (first_recorded_ == 0) first_recorded_ = record_every_;
    first_recorded_ = (first_recorded_ + record_every_ - 1) / record_every_ * record_every_;
    if (first_recorded_ > steps_)
      throw drillsim::ParameterError("record_every",
                                     "no recorded step falls inside the window (rule: record_every "
                                     "<= the steps from statistics_start to duration)");
  }

  Status validate(drillsim::StudyContext& context, drillsim::ConfigReport& report) noexcept override {
    try {
      Setup setup;
      check_rules(context, report, setup);
      return Status::ok();
    } catch (const std::exception& error) {
      return Status::failure(error.what());
    }
  }

  Status run(drillsim::StudyContext& context) noexcept override {
    try {
      drillsim::RunReport report(context);
      Setup setup;
      check_rules(context, report, setup);
      DRILLSIM_TRY(report.status());
      return run_checked(context, setup);
    } catch (const std::exception& error) {
      return Status::failure(error.what());
    }
  }

 private:
  struct Setup {
    mc::ModelSystem system = {};
    std::size_t response = 0;
    std::string unit = {};
    bool has_reference = false;
    mc::StationaryReference reference = {};
  };

  /// Every rule run_checked() relies on, before any sample is drawn.
  void check_rules(drillsim::StudyContext& context, drillsim::ConfigReport& report, Setup& setup) const {
    auto* model = context.get<drillsim::ElementModel>("model");
    auto* excitation = context.get<drillsim::RandomInput>("excitation");
    const auto* friction = context.get<drillsim::FrictionLaw>("friction");
    if (!drillsim::require_dof_roles(report, *model, {drillsim::dof_roles::excitation}, "the [excitation] force"))
      return;
    if (model->dof(response_role_) < 0) {
      report.error("response_dof", "the model has no DOF of role '" + response_role_ +
                                       "' (its roles: " + drillsim::dof_role_list(*model) + ")");
      return;
    }
    const Status built = mc::make_system(*model, friction, setup.system);
    if (!built) return report.failed("model", built);
    setup.response = static_cast<std::size_t>(model->dof(response_role_));
    setup.unit = mc::coordinate_unit(*model, setup.response);
    if (std::find(setup.system.driven_dofs.begin(), setup.system.driven_dofs.end(), setup.response) !=
        setup.system.driven_dofs.end())
      report.error("response_dof", "'" + response_role_ + "' is driven at a prescribed speed: nothing to estimate");

    // The contacts are slip forces without a stick state (engines/model/model_system.hpp): right only while white
    // noise acts on each contact DOF, which leaves no stick phase of finite length. Anything else is refused.
    const bool white = std::isfinite(mc::white_noise_density(*excitation, dt_));
    for (const drillsim::ContactPoint& contact : setup.system.contacts)
      if (!white || contact.dof != setup.system.excitation_dof)
        report.error_at("model", "plugin",
                        "this model has a friction contact at DOF " + std::to_string(contact.dof) +
                            "; monte_carlo runs a contact only with white noise acting on that DOF (no stick phase "
                            "of finite length: docs/benchmarks.md); stick-slip under other inputs runs with the "
                            "chapter solvers");
    const double radius = mc::step_map_radius(setup.system, scheme_, dt_);
    if (radius > 1.0 + 1e-12)
      report.error("dt", "dt = " + std::to_string(dt_) + " s is above the " + mc::to_string(scheme_) +
                             " stability limit of the model's linear part, " +
                             std::to_string(mc::largest_stable_step(setup.system, scheme_, dt_)) +
                             " s (the one-step map's spectral radius is " + std::to_string(radius) + " > 1)");
    const double mean = excitation->mean(dt_), variance = excitation->variance(dt_);
    if (!std::isfinite(mean) || !std::isfinite(variance))
      report.error_at("excitation", "",
                      "its mean or variance at dt = " + std::to_string(dt_) + " s is not a finite number");
    if (reference_ != "none") {
      const double S0 = mc::white_noise_density(*excitation, dt_);
      if (!std::isfinite(S0)) {
        report.error("reference", "\"" + reference_ + "\" needs a white-noise excitation (e.g. white_noise)");
      } else {
        const Status made = reference_ == "fokker_planck"
                                ? mc::fokker_planck_reference(setup.system, S0, mean, setup.reference)
                                : mc::lyapunov_reference(setup.system, setup.response, S0, mean, setup.reference);
        if (!made) report.error("reference", "\"" + reference_ + "\" does not apply: " + made.message());
        setup.has_reference = static_cast<bool>(made);
        if (made && reference_ == "fokker_planck" && setup.response != 0)
          report.error("response_dof", "the Fokker-Planck reference is for the model's one DOF");
      }
    }
    drillsim::require_memory(report, "samples", 8.0 * static_cast<double>(samples_) * values_per_sample,
                             std::to_string(samples_) + " samples x " + std::to_string(values_per_sample) + " values");
  }

  Status run_checked(drillsim::StudyContext& context, const Setup& setup) {
    auto* excitation = context.get<drillsim::RandomInput>("excitation");
    const mc::ModelSystem& system = setup.system;
    const std::size_t n = system.dofs, response = setup.response, state_size = excitation->state_size();
    const bool process = excitation->is_process(), second = !system.first_order;
    const std::uint64_t seed = context.seed(), stream = context.stream("excitation");
    const std::uint64_t recorded = (steps_ - first_recorded_) / record_every_ + 1;

    auto kernel = [&](std::uint64_t first, std::size_t count, double* out) -> Status {
      std::vector<double> q(second ? n * count : 0), v(n * count), xi(count), state(count * state_size, 0.0);
      std::vector<double> sums(window_values * count, 0.0);
      mc::Workspace work;
      mc::start_at_rest(system, count, second ? q.data() : nullptr, v.data());
      drillsim::RandomRequest request;
      request.seed = seed;
      request.stream = stream;
      request.first_sample = first;
      request.sample_count = count;
      request.dt = dt_;
      request.state = state.data();
      request.values = xi.data();
      if (!process) DRILLSIM_TRY(excitation->draw(request));  // a random variable: one value per sample, held
      for (std::uint64_t k = 0; k < steps_; ++k) {
        if (process) {
          request.step = k;
          DRILLSIM_TRY(excitation->draw(request));
        }
        DRILLSIM_TRY(mc::step(system, scheme_, count, static_cast<double>(k) * dt_, dt_, second ? q.data() : nullptr,
                              v.data(), xi.data(), work));
        const std::uint64_t done = k + 1;
        if (done < first_recorded_ || (done - first_recorded_) % record_every_ != 0) continue;
        const double* x = second ? q.data() + response * count : nullptr;
        const double* w = v.data() + response * count;
        for (std::size_t s = 0; s < count; ++s) {
          if (second) {
            sums[s] += x[s];
            sums[count + s] += x[s] * x[s];
            sums[2 * count + s] += x[s] < 0.0 ? 1.0 : 0.0;
          }
          sums[3 * count + s] += w[s];
          sums[4 * count + s] += w[s] * w[s];
          sums[5 * count + s] += w[s] < 0.0 ? 1.0 : 0.0;
        }
        if (context.stop_requested()) return Status::error(drillsim::StatusCode::cancelled, "interrupted");
      }
      for (std::size_t s = 0; s < count; ++s) {
        double* row = out + s * values_per_sample;
        for (std::size_t j = 0; j < window_values; ++j) row[j] = sums[j * count + s] / static_cast<double>(recorded);
        row[window_values] = second ? q[response * count + s] : 0.0;
        row[window_values + 1] = v[response * count + s];
        for (std::size_t j = 0; j < values_per_sample; ++j)
          if (!std::isfinite(row[j]))
            return Status::error(drillsim::StatusCode::diverged, "sample " + std::to_string(first + s) +
                                                                     " diverged (a non-finite state at t = " +
                                                                     std::to_string(duration_) + " s): reduce dt");
      }
      return Status::ok();
    };
    std::vector<double> results;
    DRILLSIM_TRY(context.map_samples(samples_, values_per_sample, kernel, results));

    auto& sink = context.results();
    sink.scalar("samples", static_cast<double>(samples_));
    sink.scalar("dt_s", dt_);
    sink.scalar("window_s", duration_ - static_cast<double>(first_recorded_) * dt_);
    sink.scalar("stability_limit_dt_s", mc::largest_stable_step(system, scheme_, dt_));
    std::vector<double> column(samples_);
    auto estimate = [&](std::size_t j) {
      for (std::uint64_t s = 0; s < samples_; ++s) column[s] = results[s * values_per_sample + j];
      return drillsim::stats::moments(column.data(), column.size());
    };
    auto report = [&](const std::string& prefix, std::size_t first_column, const std::string& unit,
                      const std::string& unit2, const mc::StationaryMoments* exact) {
      const char* names[] = {"mean_", "second_moment_", "negative_probability"};
      const std::string units[] = {unit, unit2, ""};
      const double exact_values[] = {exact ? exact->mean : 0.0, exact ? exact->second_moment : 0.0,
                                     exact ? exact->negative_probability : 0.0};
      for (std::size_t i = 0; i < 3; ++i) {
        const auto m = estimate(first_column + i);
        const std::string key = prefix + "." + names[i] + units[i];
        sink.scalar(key, m.mean);
        sink.scalar(key + "_stderr", m.mean_stderr);
        if (exact == nullptr) continue;
        sink.scalar(key + "_exact", exact_values[i]);
        // A zero standard error (every sample on one side of 0) leaves no z-score: the relative error instead.
        if (m.mean_stderr > 0.0) sink.scalar(key + "_z", (m.mean - exact_values[i]) / m.mean_stderr);
        if (exact_values[i] != 0.0) sink.scalar(key + "_relative_error", m.mean / exact_values[i] - 1.0);
      }
    };
    const std::string& u = setup.unit;
    const mc::StationaryReference* ref = setup.has_reference ? &setup.reference : nullptr;
    if (second) report("displacement", 0, u, u + "2", ref ? &ref->displacement : nullptr);
    report("rate", 3, u + "_per_s", u + "2_per_s2", ref ? &ref->rate : nullptr);
    for (const auto& [name, value] : system.model->derived_quantities()) sink.scalar("model." + name, value);

    drillsim::SampleSet final_rate;
    final_rate.name = "rate_final";
    final_rate.unit = u + "/s";
    final_rate.doc = "the response DOF's rate at the final time, one value per sample";
    for (std::uint64_t s = 0; s < samples_; ++s)
      final_rate.values.push_back(results[s * values_per_sample + window_values + 1]);
    sink.samples(std::move(final_rate));
    return Status::ok();
  }

  std::uint64_t samples_;
  double dt_, duration_, start_;
  std::uint64_t record_every_, steps_ = 0, first_recorded_ = 0;
  mc::Scheme scheme_;
  std::string response_role_, reference_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(MonteCarlo, "monte_carlo", "1.0.0",
                       "Monte Carlo of any element model (nonlinear force, drives, friction contacts) under a random "
                       "force: stationary moments, with exact references")
