// Solver `friction_calibration`: the broomstick chart and the friction factors that fit field data (issue
// 17, item 2). Docs: docs/torque-and-drag.md, section "Broomstick chart and friction calibration".
//
// The string is tripped to a series of bit depths; at each, the soft-string model (seed ch 6, eqs 6.1-6.3,
// plugin in [model]) gives the surface hook load of pick-up and slack-off and the hook load and torque of
// rotating off bottom, for every open-hole friction factor in solver.frictions with the cased hole (above
// solver.casing_shoe_depth) at solver.cased_hole_friction: the broomstick. With solver.field_data (a CSV of
// bit depth, operation, hook load, optionally torque, units in the header), the recorded points are overlaid
// and the cased- and open-hole friction factors are fitted to the hook loads by least squares (Gauss-Newton)
// with Wald confidence intervals from the Jacobian's covariance.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "broomstick.hpp"
#include "field_data.hpp"
#include "least_squares.hpp"
#include "posterior.hpp"

namespace {

using drillsim::Column;
using drillsim::DragOperation;
using drillsim::Plot;
using drillsim::SeriesStyle;
using drillsim::Status;
using drillsim::Table;
namespace fc = drillsim::friction_calibration;

std::string number(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

const char* label_of(DragOperation op) {
  switch (op) {
    case DragOperation::hoisting: return "pick-up";
    case DragOperation::lowering: return "slack-off";
    case DragOperation::rotating_off_bottom: return "rotating off bottom";
    default: return "other";
  }
}

class FrictionCalibration final : public drillsim::Solver {
 public:
  static drillsim::Schema schema() {
    drillsim::Schema schema;
    // The well, string, fluids and element layout as torque_drag reads them; its per-run keys do not apply.
    for (drillsim::ParamSpec spec : drillsim::torque_drag::torque_drag_schema()) {
      static const char* const unused[] = {"samples",
                                           "strategy",
                                           "contact_probability_curved",
                                           "contact_probability_hold",
                                           "contact_probability_vertical",
                                           "operations",
                                           "weight_on_bit",
                                           "torque_on_bit",
                                           "ream_axial_speed",
                                           "ream_rotary_speed",
                                           "bit_depth",
                                           "hole",
                                           "buckling",
                                           "hole_diameter",
                                           "youngs_modulus",
                                           "profile_points",
                                           "profile_statistics",
                                           "diagnostics",
                                           "write_survey"};
      if (std::find_if(std::begin(unused), std::end(unused), [&](const char* n) { return spec.name == n; }) !=
          std::end(unused))
        continue;
      if (spec.name == "friction")
        spec.doc = "open-hole friction coefficient: the start of the fit and the reference broomstick line";
      schema.push_back(spec);
    }
    schema.push_back(drillsim::real("casing_shoe_depth", "m",
                                    "measured depth of the casing shoe: cased hole above, open hole below "
                                    "(omit: one friction factor everywhere)")
                         .optional_without_default());
    schema.push_back(drillsim::real("cased_hole_friction", "1",
                                    "cased-hole friction of the broomstick lines and the start of the fit "
                                    "(default: solver.friction)")
                         .optional_without_default());
    schema.push_back(drillsim::reals("frictions", "1", "open-hole friction factors of the broomstick lines")
                         .otherwise(std::vector<double>{0.1, 0.2, 0.3, 0.4}));
    schema.push_back(
        drillsim::real("bit_depth_step", "m", "spacing of the broomstick's bit depths").above(0.0).otherwise(100.0));
    schema.push_back(drillsim::real("bit_depth_from", "m",
                                    "shallowest bit depth (default: the first multiple of the step the string "
                                    "reaches, below its bottom-hole assembly)")
                         .optional_without_default());
    schema.push_back(drillsim::real("bit_depth_to", "m", "deepest bit depth (default: the well's total depth)")
                         .optional_without_default());
    schema.push_back(drillsim::file("field_data",
                                    "CSV of bit depth, operation, hook load (and torque), units in the header, "
                                    "e.g. 'bit_depth [ft],operation,hook_load [klbf]'; relative to the config")
                         .optional_without_default());
    schema.push_back(
        drillsim::boolean("calibrate", "fit the friction factors to the field data's hook loads").otherwise(true));
    schema.push_back(
        drillsim::real("confidence", "1", "level of the confidence intervals").above(0.0).below(1.0).otherwise(0.95));
    schema.push_back(drillsim::integer("samples",
                                       "posterior samples: Metropolis steps under the random-friction model "
                                       "(friction N(m, s^2) per element); 0: no posterior")
                         .at_least(0)
                         .otherwise(std::int64_t{0}));
    schema.push_back(
        drillsim::integer("posterior_burn_in", "Metropolis steps discarded at the start (0: a tenth of solver.samples)")
            .at_least(0)
            .otherwise(std::int64_t{0}));
    return schema;
  }

  static std::vector<drillsim::Slot> slots() {
    return {{"model", drillsim::PluginKind::drag_model, true, false, "torque and drag model, e.g. soft_string"}};
  }

  explicit FrictionCalibration(const drillsim::ParameterSet& p)
      : shoe_(p.has("casing_shoe_depth") ? p.real("casing_shoe_depth") : std::nan("")),
        open_(p.real("friction")),
        cased_(p.has("cased_hole_friction") ? p.real("cased_hole_friction") : p.real("friction")),
        frictions_(p.reals("frictions")),
        calibrate_(p.boolean("calibrate")),
        confidence_(p.real("confidence")),
        posterior_steps_(static_cast<std::size_t>(p.integer("samples"))),
        burn_in_(p.integer("posterior_burn_in") > 0 ? static_cast<std::size_t>(p.integer("posterior_burn_in"))
                                                    : posterior_steps_ / 10) {
    if (posterior_steps_ > 0 && burn_in_ >= posterior_steps_)
      throw std::invalid_argument("solver.posterior_burn_in = " + std::to_string(burn_in_) +
                                  ": the rule is < solver.samples (" + std::to_string(posterior_steps_) + ")");
    for (double f : frictions_)
      if (!(f >= 0.0) || !std::isfinite(f))
        throw std::invalid_argument("solver.frictions: " + number(f) + ": the rule is a finite value >= 0");
    for (double f : {open_, cased_})
      if (!(f >= 0.0) || !std::isfinite(f))
        throw std::invalid_argument("solver.friction / solver.cased_hole_friction = " + number(f) +
                                    ": the rule is a finite value >= 0");
    if (p.has("field_data")) field_ = fc::read_field_data(p.text("field_data"));
    // Bit depths: the broomstick's grid and every depth the field data were recorded at (computed exactly).
    const double step = p.real("bit_depth_step");
    const double shortest = fc::shortest_bit_depth(p);
    const double well = drillsim::torque_drag::make_setup(probe_parameters(p)).trajectory->total_depth();
    const double from = p.has("bit_depth_from") ? p.real("bit_depth_from") : step * (std::floor(shortest / step) + 1);
    const double to = p.has("bit_depth_to") ? p.real("bit_depth_to") : well;
    if (!(from > shortest) || !(to >= from) || to > well)
      throw std::invalid_argument(
          "solver.bit_depth_from = " + number(from) + ", bit_depth_to = " + number(to) + ": the rule is " +
          number(shortest) + " m (the string below its top section) < from <= to <= " + number(well) + " m (the well)");
    for (std::size_t k = 0;; ++k) {
      const double d = from + step * static_cast<double>(k);
      if (d > to * (1.0 + 1e-12)) break;
      grid_.push_back(d);
    }
    if (grid_.back() < to * (1.0 - 1e-12)) grid_.push_back(to);
    std::vector<double> depths = grid_;
    for (fc::FieldPoint& point : field_.points) {
      // A reading at TD written in a rounded field unit may lie a fraction of an inch beyond it.
      if (point.bit_depth > well && point.bit_depth < well + 0.01) point.bit_depth = well;
      if (!(point.bit_depth > shortest) || point.bit_depth > well)
        throw std::invalid_argument("solver.field_data: line " + std::to_string(point.line) + ": bit depth " +
                                    number(point.bit_depth) + " m is outside the string's reach (" + number(shortest) +
                                    " to " + number(well) + " m)");
      depths.push_back(point.bit_depth);
    }
    std::sort(depths.begin(), depths.end());
    depths.erase(std::unique(depths.begin(), depths.end()), depths.end());
    broomstick_ = std::make_unique<fc::Broomstick>(p, shoe_, depths);
  }

  Status run(drillsim::StudyContext& context) noexcept override {
    try {
      return run_study(context);
    } catch (const std::exception& error) {
      return Status::failure(std::string("friction_calibration: ") + error.what());
    }
  }

 private:
  static drillsim::ParameterSet probe_parameters(const drillsim::ParameterSet& p) {
    drillsim::ParameterSet out;
    for (const drillsim::ParamSpec& spec : drillsim::torque_drag::torque_drag_schema()) {
      if (const drillsim::Value* v = p.find(spec.name))
        out.set(spec.name, *v);
      else if (!spec.required)
        out.set(spec.name, spec.default_value);
    }
    out.set("strategy", std::string("deterministic"));
    out.set("buckling", false);
    return out;
  }

  std::size_t depth_index(double depth) const {
    for (std::size_t k = 0; k < broomstick_->depth_count(); ++k)
      if (broomstick_->bit_depth(k) == depth) return k;
    return 0;  // unreachable: every depth asked for is in the broomstick
  }

  bool cased() const { return !std::isnan(shoe_); }

  /// Hook loads (N) of the field points at theta = {cased, open} (or {mu} without a shoe).
  Status predict(const drillsim::DragModel& model, const std::vector<double>& theta, std::vector<double>& out) const {
    out.clear();
    const double c = theta[0], o = cased() ? theta[1] : theta[0];
    for (const fc::FieldPoint& point : field_.points) {
      double hook = 0.0, torque = 0.0;
      DRILLSIM_TRY(broomstick_->surface(model, point.operation, depth_index(point.bit_depth), c, o, hook, torque));
      out.push_back(hook);
    }
    return Status::ok();
  }

  Status run_study(drillsim::StudyContext& context) const {
    const auto* model = context.get<drillsim::DragModel>("model");
    if (model == nullptr)
      return Status::invalid("[model]: a drag_model plugin is required (e.g. plugin = \"soft_string\")");
    drillsim::ResultSink& sink = context.results();
    const DragOperation ops[] = {DragOperation::hoisting, DragOperation::lowering, DragOperation::rotating_off_bottom};

    // --- the fit ---------------------------------------------------------------------------------------
    fc::LeastSquaresFit fit;
    const bool fitting = calibrate_ && !field_.points.empty();
    if (!field_.points.empty() && !calibrate_) context.warn("solver.calibrate = false: field data shown, not fitted");
    if (fitting) {
      std::vector<double> observed;
      for (const fc::FieldPoint& point : field_.points) observed.push_back(point.hook_load);
      const fc::Model m = [&](const std::vector<double>& theta, std::vector<double>& out) {
        return predict(*model, theta, out);
      };
      std::vector<double> start = cased() ? std::vector<double>{cased_, open_} : std::vector<double>{open_};
      DRILLSIM_TRY(fc::fit_least_squares(m, observed, start, 0.0, confidence_, 1e-5, fit));
      if (!fit.converged) context.warn("friction calibration: Gauss-Newton did not converge in 100 iterations");
      const std::vector<std::string> names = cased()
                                                 ? std::vector<std::string>{"cased_hole_friction", "open_hole_friction"}
                                                 : std::vector<std::string>{"friction"};
      for (std::size_t k = 0; k < names.size(); ++k) {
        const std::string key = "calibration." + names[k];
        sink.scalar(key + "_1", fit.estimate[k]);
        sink.scalar(key + ".standard_error_1", fit.standard_error[k]);
        sink.scalar(key + ".low_1", fit.low[k]);
        sink.scalar(key + ".high_1", fit.high[k]);
      }
      if (cased())
        sink.scalar("calibration.correlation_1", fit.covariance[1] / std::sqrt(fit.covariance[0] * fit.covariance[3]));
      sink.scalar("calibration.hookload_residual_std_N", fit.residual_std);
      sink.scalar("calibration.points_1", static_cast<double>(field_.points.size()));
      sink.scalar("calibration.iterations_1", static_cast<double>(fit.iterations));
      sink.scalar("calibration.confidence_1", confidence_);
      if (posterior_steps_ > 0) DRILLSIM_TRY(write_posterior(context, *model, fit, observed));
    }

    // --- broomstick table ------------------------------------------------------------------------------
    Table t;
    t.name = "broomstick";
    t.doc = "surface hook load and torque against bit depth for each open-hole friction factor (cased hole at " +
            number(cased_) + ")" + (fitting ? ", and at the fitted friction factors" : "") + "; kN, kN m";
    Column depth{"bit_depth", "m", grid_};
    t.columns.push_back(depth);
    struct Line {
      std::string column, label;
      DragOperation op;
      bool torque;
    };
    std::vector<Line> lines;
    std::vector<std::pair<double, double>> settings;  // (cased, open) per friction set
    std::vector<std::string> set_labels;
    for (double f : frictions_) {
      settings.emplace_back(cased() ? cased_ : f, f);
      set_labels.push_back(cased() ? "open hole " + number(f) : "friction " + number(f));
    }
    if (fitting) {
      settings.emplace_back(fit.estimate[0], cased() ? fit.estimate[1] : fit.estimate[0]);
      set_labels.push_back(cased() ? "fit: cased " + number(fit.estimate[0]) + ", open " + number(fit.estimate[1])
                                   : "fit: friction " + number(fit.estimate[0]));
    }
    for (std::size_t s = 0; s < settings.size(); ++s) {
      const bool fitted = fitting && s + 1 == settings.size();
      const std::string suffix = fitted ? "_fitted" : "_ff" + std::to_string(s);
      for (DragOperation op : ops) {
        const char* name = drillsim::torque_drag::operation_info(op).name;
        Column hook{std::string("hook_load_") + name + suffix, "kN", {}};
        Column torque{std::string("torque_") + name + suffix, "kN m", {}};
        for (double d : grid_) {
          double h = 0.0, m = 0.0;
          DRILLSIM_TRY(broomstick_->surface(*model, op, depth_index(d), settings[s].first, settings[s].second, h, m));
          hook.values.push_back(h / 1e3);
          torque.values.push_back(m / 1e3);
        }
        const std::string label = std::string(label_of(op)) + ", " + set_labels[s];
        t.columns.push_back(hook);
        // Rotating off bottom has no axial drag: its hook load is the same for every friction factor, one
        // line (the first set's) says so on the chart; its torque differs per set.
        if (op != DragOperation::rotating_off_bottom)
          lines.push_back({hook.name, label, op, false});
        else if (s == 0)
          lines.push_back({hook.name, "rotating off bottom (no axial drag: any friction)", op, false});
        if (op == DragOperation::rotating_off_bottom) {
          t.columns.push_back(torque);
          lines.push_back({torque.name, label, op, true});
        }
      }
    }
    sink.table(t);

    // --- field data, one table per operation -----------------------------------------------------------
    std::vector<double> fitted;
    if (fitting) DRILLSIM_TRY(predict(*model, fit.estimate, fitted));
    std::vector<std::pair<std::string, std::string>> field_tables;  // (table, label) with hook loads
    std::vector<std::pair<std::string, std::string>> torque_tables;
    for (DragOperation op : ops) {
      Table f;
      f.name = std::string("field_data_") + drillsim::torque_drag::operation_info(op).name;
      f.doc = std::string("field data (") + label_of(op) + ") in SI-derived units" +
              (fitting ? ", with the fitted model's hook load and the residual" : "");
      Column d{"bit_depth", "m", {}}, h{"hook_load", "kN", {}}, q{"torque", "kN m", {}},
          fh{"model_hook_load", "kN", {}}, res{"residual", "kN", {}};
      for (std::size_t j = 0; j < field_.points.size(); ++j) {
        const fc::FieldPoint& point = field_.points[j];
        if (point.operation != op) continue;
        d.values.push_back(point.bit_depth);
        h.values.push_back(point.hook_load / 1e3);
        q.values.push_back(point.torque / 1e3);
        if (fitting) {
          fh.values.push_back(fitted[j] / 1e3);
          res.values.push_back((point.hook_load - fitted[j]) / 1e3);
        }
      }
      if (d.values.empty()) continue;
      const bool any_torque = std::any_of(q.values.begin(), q.values.end(), [](double v) { return std::isfinite(v); });
      f.columns = {d, h};
      if (any_torque) f.columns.push_back(q);
      if (fitting) {
        f.columns.push_back(fh);
        f.columns.push_back(res);
      }
      sink.table(f);
      field_tables.emplace_back(f.name, std::string("field data, ") + label_of(op));
      if (any_torque) torque_tables.emplace_back(f.name, std::string("field data, ") + label_of(op));
    }

    // --- the charts --------------------------------------------------------------------------------------
    const std::string shoe_note = cased() ? "casing shoe at " + number(shoe_) + " m MD" : "no casing shoe";
    auto chart = [&](bool torque) {
      Plot plot;
      plot.name = torque ? "broomstick_torque" : "broomstick_hookload";
      plot.title = torque ? "Broomstick: surface torque rotating off bottom" : "Broomstick: surface hook load";
      plot.x_label = torque ? "surface torque (kN m)" : "hook load (kN)";
      plot.y_label = "bit depth (m)";
      for (const Line& line : lines)
        if (line.torque == torque)
          plot.series.push_back({t.name, line.column, "bit_depth", "", line.label, SeriesStyle::line});
      for (const auto& [table, label] : torque ? torque_tables : field_tables)
        plot.series.push_back({table, torque ? "torque" : "hook_load", "bit_depth", "", label, SeriesStyle::points});
      plot.notes.push_back(shoe_note);
      if (fitting) {
        for (std::size_t k = 0; k < fit.estimate.size(); ++k)
          plot.notes.push_back(std::string(cased() ? (k == 0 ? "cased" : "open") : "friction") + " = " +
                               number(fit.estimate[k]) + " (" + number(100 * confidence_) +
                               " %: " + number(fit.low[k]) + " to " + number(fit.high[k]) + ")");
      }
      sink.plot(plot);
    };
    chart(false);
    chart(true);
    return Status::ok();
  }

  /// V_j = sum_i (dF_j / dmu_i)^2 at the friction means `theta`, by central differences per element.
  Status variance_factors(const drillsim::DragModel& model, const std::vector<double>& theta,
                          std::vector<double>& out) const {
    out.clear();
    const double c = theta[0], o = cased() ? theta[1] : theta[0], h = 1e-5;
    for (const fc::FieldPoint& point : field_.points) {
      const std::size_t k = depth_index(point.bit_depth);
      std::vector<double> mu(broomstick_->element_count(k));
      for (std::size_t i = 0; i < mu.size(); ++i) mu[i] = broomstick_->element_cased(k, i) ? c : o;
      double v = 0.0;
      for (std::size_t i = 0; i < mu.size(); ++i) {
        double up = 0.0, down = 0.0, torque = 0.0;
        const double keep = mu[i];
        mu[i] = keep + h;
        DRILLSIM_TRY(broomstick_->surface(model, point.operation, k, mu, up, torque));
        mu[i] = keep - h;
        DRILLSIM_TRY(broomstick_->surface(model, point.operation, k, mu, down, torque));
        mu[i] = keep;
        v += ((up - down) / (2.0 * h)) * ((up - down) / (2.0 * h));
      }
      out.push_back(v);
    }
    return Status::ok();
  }

  Status write_posterior(drillsim::StudyContext& context, const drillsim::DragModel& model,
                         const fc::LeastSquaresFit& fit, const std::vector<double>& observed) const {
    std::vector<double> v;
    DRILLSIM_TRY(variance_factors(model, fit.estimate, v));
    double mean_v = 0.0;
    for (double x : v) mean_v += x / static_cast<double>(v.size());
    fc::PosteriorSettings settings;
    settings.seed = context.seed();
    settings.stream = context.stream("solver.posterior");
    settings.steps = posterior_steps_;
    settings.burn_in = burn_in_;
    // Start at the least-squares fit with a small spread; steps of about the fit's standard errors, and for
    // s the spread that alone would explain the residual scatter.
    settings.start = fit.estimate;
    const double s_scale = fit.residual_std / std::sqrt(std::max(mean_v, 1e-300));
    settings.start.push_back(0.1 * s_scale);
    settings.start.push_back(fit.residual_std);
    // The friction means are strongly correlated (the cased hole's friction acts on every deeper reading too):
    // their steps follow the least-squares covariance (its Cholesky factor, x 2.38 / sqrt(4), the random-walk
    // scaling of Gelman, Roberts and Gilks 1996), the spread and the noise step on their own.
    const std::size_t m = fit.estimate.size(), p = m + 2;
    Eigen::MatrixXd covariance(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = 0; b < m; ++b)
        covariance(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = fit.covariance[a * m + b];
    const Eigen::MatrixXd l = covariance.llt().matrixL();
    const double jump = 2.38 / std::sqrt(static_cast<double>(p));
    settings.step.assign(p * p, 0.0);
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = 0; b <= a; ++b)
        settings.step[a * p + b] = jump * l(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
    settings.step[(m)*p + m] = 0.25 * s_scale;
    settings.step[(m + 1) * p + m + 1] = 0.1 * fit.residual_std;
    const fc::MeanModel mean = [&](const std::vector<double>& means, std::vector<double>& out) {
      return predict(model, means, out);
    };
    fc::PosteriorChain chain;
    DRILLSIM_TRY(fc::sample_posterior(mean, observed, v, settings, chain));
    drillsim::ResultSink& sink = context.results();
    sink.scalar("posterior.acceptance_1", chain.acceptance);
    const std::vector<std::pair<std::string, std::string>> names =
        cased() ? std::vector<std::pair<std::string, std::string>>{{"cased_hole_friction_1", "1"},
                                                                   {"open_hole_friction_1", "1"},
                                                                   {"friction_spread_1", "1"},
                                                                   {"noise_std_N", "N"}}
                : std::vector<std::pair<std::string, std::string>>{
                      {"friction_1", "1"}, {"friction_spread_1", "1"}, {"noise_std_N", "N"}};
    for (std::size_t k = 0; k < names.size(); ++k) {
      drillsim::SampleSet set;
      set.name = "posterior." + names[k].first;
      set.unit = names[k].second;
      set.doc =
          "Metropolis draws (after burn-in, correlated: standard errors that assume independent draws are "
          "too small)";
      set.values = chain.draws[k];
      sink.samples(std::move(set));
    }
    return Status::ok();
  }

  double shoe_, open_, cased_;
  std::vector<double> frictions_;
  bool calibrate_;
  double confidence_;
  std::size_t posterior_steps_, burn_in_;
  fc::FieldData field_;
  std::vector<double> grid_;
  std::unique_ptr<fc::Broomstick> broomstick_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(FrictionCalibration, "friction_calibration", "1.0.0",
                       "broomstick chart and cased/open-hole friction factors fitted to field hook loads")
