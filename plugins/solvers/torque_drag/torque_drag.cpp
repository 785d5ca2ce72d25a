// Solver `torque_drag`: soft-string torque and drag of a drillstring in a 3-D well, deterministic and from a
// random viewpoint (seed chapter 6). Docs: docs/torque-and-drag.md.
//
// Per case it computes, for every configured operation, the deterministic profile (friction = solver.friction,
// full contact) and, for a random strategy, `samples` Monte Carlo profiles with friction and/or contact drawn
// per element (seed 6.4.2, 6.4.3):
//   strategy 1, random_friction: mu_i from [random.friction] at step i (gaussian: i.i.d. N(mu, sigma) per
//     element, eqs 6.4-6.5; ornstein_uhlenbeck: a field along MD, exponentially correlated over
//     correlation_time metres, stepped with dt = the distance between element midpoints);
//   strategy 2, random_contact: gamma_i = [u_i <= p(kind_i)] with u_i from [random.contact] (uniform on (0, 1))
//     and p = contact_probability_{curved, hold, vertical} (seed: p, 1, 0), multiplying the friction term
//     (eq 6.7); the seed's gamma = (N(m, 1) > 0) of eq 6.8 is the same Bernoulli(p) variable;
//   both at once.
// Outputs: profile tables with the Monte Carlo mean, min/max envelope and P5/P50/P95 beside the deterministic
// line; SampleSets of the surface hook load and torque for the moments / percentiles / histogram
// post-processors; a buckling check of compressive operations. Optionally the Monte Carlo stops adaptively
// (drillsim/adaptive_sampling.hpp) on the surface hook loads and torques.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <drillsim/adaptive_sampling.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "engines/well/buckling.hpp"
#include "engines/well/torque_drag_setup.hpp"

namespace {

using drillsim::Column;
using drillsim::DragOperation;
using drillsim::Plot;
using drillsim::PlotSeries;
using drillsim::SeriesStyle;
using drillsim::Status;
using drillsim::Table;
using drillsim::torque_drag::OperationInfo;
using drillsim::torque_drag::Strategy;
using drillsim::torque_drag::TorqueDragSetup;
namespace well = drillsim::well;

constexpr double degree = 3.14159265358979323846 / 180.0;

std::string number(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

bool rotates(DragOperation op) { return op != DragOperation::hoisting && op != DragOperation::lowering; }

/// Per-sample diagnostics appended to each Monte Carlo record: sum of mu, sum of mu^2, contacts per kind.
constexpr std::size_t diagnostic_count = 5;

class TorqueDragSolver final : public drillsim::Solver {
 public:
  static drillsim::Schema schema() {
    drillsim::Schema schema = drillsim::torque_drag::torque_drag_schema();
    drillsim::adaptive::add_parameters(schema);
    return schema;
  }

  static std::vector<drillsim::Slot> slots() {
    return {
        {"model", drillsim::PluginKind::drag_model, true, false, "torque and drag model, e.g. soft_string"},
        {"random",
         drillsim::PluginKind::random_input,
         false,
         true,
         "random.friction: friction coefficient per element (gaussian, or ornstein_uhlenbeck for a field along MD); "
         "random.contact: uniform on (0, 1) per element, contact where it is <= the section kind's probability",
         drillsim::RandomNature::any,
         {{"friction", drillsim::RandomNature::any, false,
           "friction per element: a variable per element (gaussian) or a field along MD (ornstein_uhlenbeck)"},
          {"contact", drillsim::RandomNature::variable, false, "uniform on (0, 1) per element (uniform)"}}},
    };
  }

  explicit TorqueDragSolver(const drillsim::ParameterSet& p) : setup_(drillsim::torque_drag::make_setup(p)) {
    const well::Elements& e = setup_.elements;
    geometry_.element_count = e.count;
    geometry_.length = e.length.data();
    geometry_.inclination_lower = e.inclination_lower.data();
    geometry_.inclination_upper = e.inclination_upper.data();
    geometry_.azimuth_lower = e.azimuth_lower.data();
    geometry_.azimuth_upper = e.azimuth_upper.data();
    geometry_.buoyed_unit_weight = e.buoyed_unit_weight.data();
    geometry_.outer_diameter = e.outer_diameter.data();
    adaptive_ = drillsim::adaptive::read_settings(p, setup_.samples, quantity_names());
  }

  // The wiring of the random inputs, at `check` too: a missing input a strategy needs is refused there, and the
  // host refuses an input the strategy leaves unread (wire() consults only the ones it uses).
  Status validate(drillsim::StudyContext& context, drillsim::ConfigReport&) noexcept override {
    try {
      Inputs in;
      return wire(context, in);
    } catch (const std::exception& error) {
      return Status::failure(std::string("torque_drag: ") + error.what());
    }
  }

  Status run(drillsim::StudyContext& context) noexcept override {
    try {
      return run_study(context);
    } catch (const std::exception& error) {
      return Status::failure(std::string("torque_drag: ") + error.what());
    }
  }

 private:
  /// Deterministic profile of one operation: force and torque at the nodes, normal force per element.
  struct OperationResult {
    std::vector<double> force, torque, normal;
  };

  struct Inputs {
    const drillsim::DragModel* model = nullptr;
    const drillsim::RandomInput* friction = nullptr;
    const drillsim::RandomInput* contact = nullptr;
    std::uint64_t friction_stream = 0, contact_stream = 0;
  };

  drillsim::DragLoadCase load_for(DragOperation op) const {
    drillsim::DragLoadCase load = setup_.load;
    load.operation = op;
    return load;
  }

  Status wire(drillsim::StudyContext& context, Inputs& in) const {
    in.model = context.get<drillsim::DragModel>("model");
    if (in.model == nullptr)
      return Status::invalid("[model]: a drag_model plugin is required (e.g. plugin = \"soft_string\")");
    for (const auto& [name, plugin] : context.components("random")) {
      auto* input = dynamic_cast<drillsim::RandomInput*>(plugin);
      if (name == "friction") {
        in.friction = input;
        in.friction_stream = context.stream("random.friction");
      } else if (name == "contact") {
        in.contact = input;
        in.contact_stream = context.stream("random.contact");
      } else {
        return Status::invalid("[random." + name + "]: torque_drag reads only [random.friction] and [random.contact]");
      }
    }
    const bool want_friction =
        setup_.strategy == Strategy::random_friction || setup_.strategy == Strategy::random_friction_and_contact;
    const bool want_contact =
        setup_.strategy == Strategy::random_contact || setup_.strategy == Strategy::random_friction_and_contact;
    const std::string strategy = context.parameters().text("strategy");
    if (want_friction && in.friction == nullptr)
      return Status::invalid(
          "solver.strategy = \"" + strategy +
          "\" needs a [random.friction] table (e.g. plugin = \"gaussian\", mean = 0.22, std = 0.02)");
    if (want_contact && in.contact == nullptr)
      return Status::invalid("solver.strategy = \"" + strategy +
                             "\" needs a [random.contact] table (plugin = \"uniform\", lower = 0, upper = 1)");
    if (!want_friction && in.friction != nullptr) {
      context.warn("[random.friction] is given but solver.strategy = \"" + strategy + "\" does not use it");
      in.friction = nullptr;
    }
    if (!want_contact && in.contact != nullptr) {
      context.warn("[random.contact] is given but solver.strategy = \"" + strategy + "\" does not use it");
      in.contact = nullptr;
    }
    if (in.contact != nullptr) {
      // Thresholding needs U(0, 1): P(u <= p) = p only then.
      const double m = in.contact->mean(1.0), v = in.contact->variance(1.0);
      if (in.contact->is_process() || std::fabs(m - 0.5) > 1e-12 || std::fabs(v - 1.0 / 12.0) > 1e-12)
        return Status::invalid(
            "[random.contact]: must be uniform on (0, 1) (plugin = \"uniform\", lower = 0, upper = 1), "
            "found mean " +
            number(m) + " and variance " + number(v) +
            "; the contact probability per section kind is set by solver.contact_probability_*");
    }
    if (in.friction != nullptr) {
      const double m = in.friction->mean(setup_.elements.length[0]);
      if (std::fabs(m - setup_.friction) > 1e-9 * (1.0 + setup_.friction))
        context.warn("random.friction has mean " + number(m) +
                     " but the deterministic reference uses solver.friction = " + number(setup_.friction));
    }
    return Status::ok();
  }

  /// Deterministic profile of one operation: friction solver.friction, full contact.
  /// `mu` per element: the deterministic values (solver.friction, or the hole section's), or 0 (static).
  Status reference_profile(const Inputs& in, DragOperation op, const std::vector<double>& mu,
                           std::vector<double>& force, std::vector<double>& torque, std::vector<double>& normal) const {
    const std::size_t n = setup_.elements.count;
    force.assign(n + 1, 0.0);
    torque.assign(n + 1, 0.0);
    normal.assign(n, 0.0);
    drillsim::DragRequest request;
    request.geometry = &geometry_;
    request.load = load_for(op);
    request.sample_count = 1;
    request.friction = mu.data();
    request.tension = force.data();
    request.torque = torque.data();
    request.normal_force_per_length = normal.data();
    return in.model->evaluate(request);
  }

  /// The per-sample quantities of adaptive stopping: the surface hook load and torque of each operation, under
  /// the names of their sample sets.
  std::vector<std::string> quantity_names() const {
    std::vector<std::string> names;
    for (DragOperation op : setup_.operations) {
      const OperationInfo& info = drillsim::torque_drag::operation_info(op);
      names.emplace_back(info.hookload_key);
      if (rotates(op)) names.emplace_back(info.torque_key);
    }
    return names;
  }

  /// The same quantities read from a Monte Carlo record: the last of each operation's `points` nodes is the
  /// surface, where add_envelope() reads its sample sets.
  std::vector<drillsim::adaptive::Quantity> quantities(std::size_t points) const {
    const std::vector<std::string> names = quantity_names();
    std::vector<drillsim::adaptive::Quantity> out;
    for (std::size_t q = 0; q < names.size(); ++q)
      out.push_back(drillsim::adaptive::column(names[q], q * points + points - 1));
    return out;
  }

  std::vector<std::size_t> profile_nodes(bool monte_carlo) const {
    const std::size_t nodes = setup_.elements.count + 1;
    std::vector<std::size_t> out;
    if (!monte_carlo || nodes <= setup_.profile_points) {
      for (std::size_t i = 0; i < nodes; ++i) out.push_back(i);
      return out;
    }
    const std::size_t stride = (nodes - 1 + setup_.profile_points - 2) / (setup_.profile_points - 1);
    for (std::size_t i = 0; i < nodes - 1; i += stride) out.push_back(i);
    out.push_back(nodes - 1);
    return out;
  }

  Status run_study(drillsim::StudyContext& context) const {
    Inputs in;
    DRILLSIM_TRY(wire(context, in));
    const well::Elements& el = setup_.elements;
    const std::size_t n_el = el.count;
    const bool monte_carlo = setup_.strategy != Strategy::deterministic;
    drillsim::ResultSink& sink = context.results();
    const bool envelopes = monte_carlo && setup_.profile_statistics;
    const std::vector<std::size_t> nodes = profile_nodes(envelopes);  // rows of the profile tables
    const std::size_t points = nodes.size();
    // Nodes kept per Monte Carlo sample: the table's, or the surface alone.
    const std::vector<std::size_t> mc_nodes = envelopes ? nodes : std::vector<std::size_t>{n_el};
    const std::size_t mc_points = mc_nodes.size();

    // --- deterministic reference profiles ----------------------------------------------------------------
    std::vector<OperationResult> reference(setup_.operations.size());
    for (std::size_t k = 0; k < setup_.operations.size(); ++k) {
      Status s = reference_profile(in, setup_.operations[k], setup_.element_friction, reference[k].force,
                                   reference[k].torque, reference[k].normal);
      if (!s) return Status::error(s.code(), std::string("[model]: ") + s.message());
    }
    std::vector<double> static_force, unused_torque, unused_normal;
    DRILLSIM_TRY(reference_profile(in, DragOperation::hoisting, std::vector<double>(n_el, 0.0), static_force,
                                   unused_torque, unused_normal));

    const std::string prefix = monte_carlo ? "reference." : "";
    for (std::size_t k = 0; k < setup_.operations.size(); ++k) {
      const OperationInfo& info = drillsim::torque_drag::operation_info(setup_.operations[k]);
      sink.scalar(prefix + info.hookload_key, reference[k].force[n_el]);
      if (info.torque_key != nullptr) sink.scalar(prefix + info.torque_key, reference[k].torque[n_el]);
    }
    sink.scalar("static_hookload_surface_N", static_force[n_el]);
    if (setup_.diagnostics) {
      sink.scalar("buoyancy_factor_1", setup_.string->buoyancy_factor());
      sink.scalar("bit_depth_m", setup_.string->bit_depth());
      sink.scalar("well_depth_m", setup_.trajectory->total_depth());
      sink.scalar("elements_1", static_cast<double>(n_el));
    }
    if (!std::isnan(setup_.hold_length_ratio)) sink.scalar("s_well.hold_length_ratio_1", setup_.hold_length_ratio);

    // --- Monte Carlo -----------------------------------------------------------------------------------
    std::size_t values_per_sample = diagnostic_count;
    for (DragOperation op : setup_.operations) values_per_sample += mc_points * (rotates(op) ? 2 : 1);
    std::vector<double> mc;
    std::uint64_t samples = 0;
    if (!monte_carlo && adaptive_.enabled())
      context.warn("adaptive stopping is off: solver.strategy = \"deterministic\" runs no Monte Carlo");
    if (monte_carlo) {
      samples = setup_.samples;
      // Adaptive stopping may run up to max_samples: the memory check takes the most it can need.
      const std::uint64_t most = adaptive_.enabled() ? adaptive_.max_samples : samples;
      if (static_cast<double>(most) * static_cast<double>(values_per_sample) > 4e8)
        return Status::invalid(
            std::string(adaptive_.enabled() ? "solver.max_samples" : "solver.samples") + " x profile nodes needs " +
            number(8.0 * static_cast<double>(most) * static_cast<double>(values_per_sample) / 1e9) + " GB; lower " +
            (adaptive_.enabled() ? "solver.max_samples" : "solver.samples") + " or solver.profile_points");
      const drillsim::SampleKernel kernel = [&](std::uint64_t first, std::size_t count, double* out) -> Status {
        return sample_block(context, in, mc_nodes, values_per_sample, first, count, out);
      };
      drillsim::adaptive::Outcome outcome;
      DRILLSIM_TRY(drillsim::adaptive::map_samples(context, adaptive_, samples, values_per_sample, kernel,
                                                   quantities(mc_points), mc, outcome));
      drillsim::adaptive::report(context, outcome);
      samples = outcome.samples;
    }

    // --- per-operation results -------------------------------------------------------------------------
    std::vector<std::vector<drillsim::buckling::BuckledRange>> buckled(setup_.operations.size());
    std::size_t offset = 0;
    for (std::size_t k = 0; k < setup_.operations.size(); ++k) {
      const DragOperation op = setup_.operations[k];
      const OperationInfo& info = drillsim::torque_drag::operation_info(op);
      Table table;
      table.name = std::string(info.name) + "_profile";
      table.doc =
          std::string(info.title) + ": axial force (tension > 0) and torque along the string, node 0 at the surface";
      std::vector<double> md(points), tvd(points), ref_force(points), ref_torque(points);
      for (std::size_t j = 0; j < points; ++j) {
        const std::size_t node = nodes[points - 1 - j];  // surface first
        md[j] = node == 0 ? el.md_lower[0] : el.md_upper[node - 1];
        tvd[j] = node == 0 ? el.tvd_lower[0] : el.tvd_upper[node - 1];
        ref_force[j] = reference[k].force[node];
        ref_torque[j] = reference[k].torque[node];
      }
      table.columns.push_back({"measured_depth", "m", md});
      table.columns.push_back({"true_vertical_depth", "m", tvd});
      table.columns.push_back({"axial_force_deterministic", "N", ref_force});
      if (rotates(op)) table.columns.push_back({"torque_deterministic", "N m", ref_torque});

      auto add_envelope = [&](const std::string& what, const char* unit, std::size_t at, const char* set_name) {
        std::vector<double> surface(static_cast<std::size_t>(samples));
        for (std::size_t s = 0; s < samples; ++s) surface[s] = mc[s * values_per_sample + at + mc_points - 1];
        if (envelopes) {
          std::vector<double> data(static_cast<std::size_t>(samples) * points);
          for (std::size_t s = 0; s < samples; ++s) {
            const double* record = mc.data() + s * values_per_sample + at;
            for (std::size_t j = 0; j < points; ++j) data[s * points + j] = record[points - 1 - j];  // surface first
          }
          const drillsim::stats::ProfileEnvelope env = drillsim::stats::envelope(data.data(), samples, points);
          table.columns.push_back({what + "_mean", unit, env.mean});
          table.columns.push_back({what + "_min", unit, env.minimum});
          table.columns.push_back({what + "_max", unit, env.maximum});
          table.columns.push_back({what + "_p05", unit, env.p5});
          table.columns.push_back({what + "_p50", unit, env.p50});
          table.columns.push_back({what + "_p95", unit, env.p95});
        }
        drillsim::SampleSet set;
        set.name = set_name;
        set.unit = unit;
        set.doc = std::string(info.title) + (what == "torque" ? ": surface torque" : ": surface hook load");
        set.values = std::move(surface);
        sink.samples(std::move(set));
      };
      if (monte_carlo) {
        add_envelope("axial_force", "N", offset, info.hookload_key);
        offset += mc_points;
        if (rotates(op)) {
          add_envelope("torque", "N m", offset, info.torque_key);
          offset += mc_points;
        }
      }
      sink.table(table);
      sink.plot(profile_plot(table.name, info, "axial_force", "axial force, tension > 0 (N)", envelopes));
      const bool any_torque = std::any_of(ref_torque.begin(), ref_torque.end(), [](double t) { return t != 0.0; });
      if (rotates(op) && (envelopes || any_torque))
        sink.plot(profile_plot(table.name, info, "torque", "torque (N m)", envelopes));

      if (setup_.buckling) write_buckling(sink, info, reference[k].force, buckled[k]);
    }
    if (monte_carlo && setup_.diagnostics) write_diagnostics(sink, in, mc, samples, values_per_sample);
    write_elements(sink, reference);
    write_chart(sink, reference, buckled);
    write_trajectory(sink, static_force);
    return Status::ok();
  }

  /// One block of Monte Carlo samples: draw friction and contact per element, run every operation.
  Status sample_block(drillsim::StudyContext& context, const Inputs& in, const std::vector<std::size_t>& nodes,
                      std::size_t values_per_sample, std::uint64_t first, std::size_t count, double* out) const {
    const well::Elements& el = setup_.elements;
    const std::size_t n_el = el.count, n_node = n_el + 1, points = nodes.size();
    std::vector<double> mu(count * n_el), gamma, values(count);
    for (std::size_t i = 0; i < count; ++i)
      std::copy(setup_.element_friction.begin(), setup_.element_friction.end(), mu.begin() + i * n_el);
    if (in.friction != nullptr) {
      std::vector<double> state(count * in.friction->state_size(), 0.0);
      drillsim::RandomRequest request;
      request.seed = context.seed();
      request.stream = in.friction_stream;
      request.first_sample = first;
      request.sample_count = count;
      request.state = state.empty() ? nullptr : state.data();
      request.values = values.data();
      for (std::size_t e = 0; e < n_el; ++e) {
        request.step = e;
        // Along MD the value of element e sits at its midpoint: the step is the distance between midpoints.
        request.dt = e == 0 ? el.length[0] : 0.5 * (el.length[e - 1] + el.length[e]);
        const Status s = in.friction->draw(request);
        if (!s) return Status::error(s.code(), "[random.friction]: " + s.message());
        for (std::size_t i = 0; i < count; ++i) mu[i * n_el + e] = values[i];
      }
    }
    if (in.contact != nullptr) {
      gamma.assign(count * n_el, 1.0);
      drillsim::RandomRequest request;
      request.seed = context.seed();
      request.stream = in.contact_stream;
      request.first_sample = first;
      request.sample_count = count;
      request.values = values.data();
      for (std::size_t e = 0; e < n_el; ++e) {
        request.step = e;
        request.dt = el.length[e];
        const Status s = in.contact->draw(request);
        if (!s) return Status::error(s.code(), "[random.contact]: " + s.message());
        const double p = setup_.contact_probability[static_cast<int>(el.kind[e])];
        for (std::size_t i = 0; i < count; ++i) gamma[i * n_el + e] = values[i] <= p ? 1.0 : 0.0;
      }
    }
    std::vector<double> force(count * n_node), torque(count * n_node);
    std::size_t offset = 0;
    for (DragOperation op : setup_.operations) {
      drillsim::DragRequest request;
      request.geometry = &geometry_;
      request.load = load_for(op);
      request.sample_count = count;
      request.friction = mu.data();
      request.contact = gamma.empty() ? nullptr : gamma.data();
      request.tension = force.data();
      request.torque = rotates(op) ? torque.data() : nullptr;
      const Status s = in.model->evaluate(request);
      if (!s) return Status::error(s.code(), std::string("[model]: ") + s.message());
      for (std::size_t i = 0; i < count; ++i) {
        double* record = out + i * values_per_sample + offset;
        for (std::size_t j = 0; j < points; ++j) record[j] = force[i * n_node + nodes[j]];
        if (rotates(op))
          for (std::size_t j = 0; j < points; ++j) record[points + j] = torque[i * n_node + nodes[j]];
      }
      offset += points * (rotates(op) ? 2 : 1);
    }
    for (std::size_t i = 0; i < count; ++i) {
      double* d = out + i * values_per_sample + offset;
      double sum = 0.0, sum2 = 0.0, contacts[3] = {0.0, 0.0, 0.0};
      for (std::size_t e = 0; e < n_el; ++e) {
        const double m = mu[i * n_el + e];
        sum += m;
        sum2 += m * m;
        contacts[static_cast<int>(el.kind[e])] += gamma.empty() ? 1.0 : gamma[i * n_el + e];
      }
      d[0] = sum;
      d[1] = sum2;
      d[2] = contacts[0];
      d[3] = contacts[1];
      d[4] = contacts[2];
    }
    return Status::ok();
  }

  Plot profile_plot(const std::string& table, const OperationInfo& info, const std::string& what,
                    const std::string& y_label, bool monte_carlo) const {
    Plot plot;
    plot.name = table.substr(0, table.size() - std::string("_profile").size()) + "_" + what;
    plot.title = std::string(info.title) + ": " + (what == "torque" ? "torque" : "axial force") + " along the string";
    plot.x_label = "measured depth (m)";
    plot.y_label = y_label;
    if (monte_carlo) {
      plot.series.push_back(
          {table, "measured_depth", what + "_min", what + "_max", "all samples (min to max)", SeriesStyle::band});
      plot.series.push_back({table, "measured_depth", what + "_mean", "", "Monte Carlo mean", SeriesStyle::line});
    }
    plot.series.push_back({table, "measured_depth", what + "_deterministic", "",
                           "deterministic (mu = " + number(setup_.friction) + ", full contact)", SeriesStyle::line});
    return plot;
  }

  /// The buckling check's view of the elements (from the bit up); the critical loads depend on the hole and
  /// the string only, not on the operation.
  std::vector<drillsim::buckling::BucklingElement> buckling_elements() const {
    const well::Elements& el = setup_.elements;
    std::vector<drillsim::buckling::BucklingElement> elements(el.count);
    for (std::size_t i = 0; i < el.count; ++i) {
      const well::StringSection& s = setup_.string->sections()[el.string_section[i]];
      auto& b = elements[i];
      b.md_lower = el.md_lower[i];
      b.md_upper = el.md_upper[i];
      b.inclination = 0.5 * (el.inclination_lower[i] + el.inclination_upper[i]);
      b.build_curvature = (el.inclination_lower[i] - el.inclination_upper[i]) / el.length[i];
      b.buoyed_unit_weight = el.buoyed_unit_weight[i];
      b.bending_stiffness = setup_.youngs_modulus * s.second_moment_of_area();
      b.radial_clearance = 0.5 * (setup_.hole_diameter - s.outer_diameter);
    }
    return elements;
  }

  /// `buckled` receives the operation's sinusoidal and helical ranges (empty when it is not checked).
  void write_buckling(drillsim::ResultSink& sink, const OperationInfo& info, const std::vector<double>& force,
                      std::vector<drillsim::buckling::BuckledRange>& buckled) const {
    const bool compression = *std::min_element(force.begin(), force.end()) < 0.0;
    const bool compressive_operation = info.operation == DragOperation::lowering ||
                                       info.operation == DragOperation::rotating_on_bottom ||
                                       info.operation == DragOperation::ream_in;
    if (!compression && !compressive_operation) return;
    const well::Elements& el = setup_.elements;
    const auto report = drillsim::buckling::check_buckling(buckling_elements(), force.data());
    Table t;
    t.name = std::string("buckling_") + info.name;
    t.doc = std::string(info.title) +
            ": compression against the critical buckling loads at both ends of every element, surface first (an "
            "interior station appears twice, once per element: the critical load is constant along an element, the "
            "compression linear)";
    Column md{"measured_depth", "m", {}}, compression_column{"compression", "N", {}},
        sinusoidal{"critical_sinusoidal", "N", {}}, helical{"critical_helical", "N", {}}, mode{"mode", "1", {}};
    for (std::size_t j = 0; j < el.count; ++j) {
      const std::size_t i = el.count - 1 - j;  // surface first
      // Element ends, not midpoints: with one element per straight section a midpoint table would leave
      // the ends of a 1000 m lateral, where the compression is largest, out of the table and its plot.
      for (const std::size_t node : {i + 1, i}) {
        md.values.push_back(node == i ? el.md_lower[i] : el.md_upper[i]);
        compression_column.values.push_back(-force[node]);
        sinusoidal.values.push_back(report.critical[i].sinusoidal);
        helical.values.push_back(report.critical[i].helical);
        mode.values.push_back(static_cast<double>(report.mode[i]));
      }
    }
    t.columns = {md, compression_column, sinusoidal, helical, mode};
    sink.table(t);
    Table ranges;
    ranges.name = std::string("buckling_") + info.name + "_ranges";
    ranges.doc = "measured-depth ranges where the compression exceeds the critical load (mode 1 sinusoidal, 2 helical)";
    Column top{"md_top", "m", {}}, bottom{"md_bottom", "m", {}}, range_mode{"mode", "1", {}};
    for (const auto* list : {&report.sinusoidal_ranges, &report.helical_ranges})
      for (const auto& r : *list) {
        top.values.push_back(r.md_top);
        bottom.values.push_back(r.md_bottom);
        range_mode.values.push_back(static_cast<double>(r.mode));
        buckled.push_back(r);
      }
    ranges.columns = {top, bottom, range_mode};
    sink.table(ranges);
    const std::string key = std::string("buckling.") + info.name + ".";
    sink.scalar(key + "sinusoidal_length_m", report.sinusoidal_length);
    sink.scalar(key + "helical_length_m", report.helical_length);
    sink.scalar(key + "max_compression_N", std::max(0.0, -*std::min_element(force.begin(), force.end())));
    if (!report.sinusoidal_ranges.empty()) {
      double shallowest = report.sinusoidal_ranges.front().md_top;
      for (const auto& r : report.sinusoidal_ranges) shallowest = std::min(shallowest, r.md_top);
      sink.scalar(key + "shallowest_sinusoidal_md_m", shallowest);
    }
    Plot plot;
    plot.name = t.name;
    plot.title = std::string(info.title) + ": compression against the critical buckling loads";
    plot.x_label = "measured depth (m)";
    plot.y_label = "force (N)";
    plot.series.push_back({t.name, "measured_depth", "compression", "", "effective compression", SeriesStyle::line});
    plot.series.push_back(
        {t.name, "measured_depth", "critical_sinusoidal", "", "critical sinusoidal", SeriesStyle::line});
    plot.series.push_back({t.name, "measured_depth", "critical_helical", "", "critical helical", SeriesStyle::line});
    plot.notes.push_back("sinusoidally buckled: " + number(report.sinusoidal_length) +
                         " m, helically: " + number(report.helical_length) + " m");
    sink.plot(plot);
  }

  /// The torque-and-drag chart as drilling engineers draw it: every operation's deterministic tension (and
  /// torque) against depth on one figure, depth downward, in kN and kN m, with the buckling limits as
  /// (negative) tension lines and the buckled intervals shaded. Rows at both ends of every element, so the
  /// piecewise-constant critical loads and the linear-in-element forces are drawn exactly as checked.
  void write_chart(drillsim::ResultSink& sink, const std::vector<OperationResult>& reference,
                   const std::vector<std::vector<drillsim::buckling::BuckledRange>>& buckled) const {
    const well::Elements& el = setup_.elements;
    std::vector<drillsim::buckling::CriticalLoads> critical;
    if (setup_.buckling)
      for (const auto& e : buckling_elements()) critical.push_back(drillsim::buckling::critical_loads(e));
    Table t;
    t.name = "torque_drag_chart";
    t.doc =
        "deterministic tension and torque of every operation and the buckling limits (as tension, < 0) at both "
        "ends of every element, surface first; kN and kN m";
    Column md{"measured_depth", "m", {}}, tvd{"true_vertical_depth", "m", {}}, sinusoidal{"sinusoidal_limit", "kN", {}},
        helical{"helical_limit", "kN", {}};
    std::vector<Column> tension, torque;
    for (DragOperation op : setup_.operations) {
      const char* name = drillsim::torque_drag::operation_info(op).name;
      tension.push_back({std::string("tension_") + name, "kN", {}});
      torque.push_back({std::string("torque_") + name, "kN m", {}});
    }
    double low = 0.0, high = 0.0, torque_high = 0.0;
    for (std::size_t j = 0; j < el.count; ++j) {
      const std::size_t i = el.count - 1 - j;  // surface first
      for (const std::size_t node : {i + 1, i}) {
        md.values.push_back(node == i ? el.md_lower[i] : el.md_upper[i]);
        tvd.values.push_back(node == i ? el.tvd_lower[i] : el.tvd_upper[i]);
        for (std::size_t k = 0; k < setup_.operations.size(); ++k) {
          tension[k].values.push_back(reference[k].force[node] / 1e3);
          torque[k].values.push_back(reference[k].torque[node] / 1e3);
          low = std::min(low, tension[k].values.back());
          high = std::max(high, tension[k].values.back());
          torque_high = std::max(torque_high, torque[k].values.back());
        }
        if (setup_.buckling) {
          sinusoidal.values.push_back(-critical[i].sinusoidal / 1e3);
          helical.values.push_back(-critical[i].helical / 1e3);
        }
      }
    }
    t.columns = {md, tvd};
    std::vector<std::size_t> rotating;
    for (std::size_t k = 0; k < setup_.operations.size(); ++k) {
      t.columns.push_back(tension[k]);
      if (rotates(setup_.operations[k])) {
        t.columns.push_back(torque[k]);
        rotating.push_back(k);
      }
    }
    if (setup_.buckling) {
      t.columns.push_back(sinusoidal);
      t.columns.push_back(helical);
      // The limits span the x axis only as far as the compression of the operations needs: a hold's helical
      // limit of -1000 kN would otherwise squeeze a string in tension into a corner of the chart.
      for (const Column* limit : {&sinusoidal, &helical})
        low = std::min(low, *std::min_element(limit->values.begin(), limit->values.end()));
    }
    sink.table(t);

    // Buckled intervals as rectangles across the chart: a band over two rows at the x range's ends.
    Table shaded;
    shaded.name = "torque_drag_chart_buckled";
    shaded.doc =
        "buckled measured-depth intervals of the deterministic profiles (top_K / bottom_K), over the chart's "
        "tension and torque ranges, for shading";
    shaded.columns.push_back({"tension_span", "kN", {low, high}});
    shaded.columns.push_back({"torque_span", "kN m", {0.0, torque_high}});
    std::vector<PlotSeries> bands, torque_bands;
    for (std::size_t k = 0; k < setup_.operations.size(); ++k) {
      const OperationInfo& info = drillsim::torque_drag::operation_info(setup_.operations[k]);
      bool labelled[3] = {false, false, false};
      for (const auto& r : buckled[k]) {
        const std::string id = std::to_string(shaded.columns.size() / 2 - 1);
        shaded.columns.push_back({"top_" + id, "m", {r.md_top, r.md_top}});
        shaded.columns.push_back({"bottom_" + id, "m", {r.md_bottom, r.md_bottom}});
        const int m = static_cast<int>(r.mode);
        const std::string label =
            labelled[m] ? std::string()
                        : std::string(info.title) + ": " +
                              (r.mode == drillsim::buckling::BucklingMode::helical ? "helically buckled"
                                                                                   : "sinusoidally buckled");
        labelled[m] = true;
        bands.push_back({shaded.name, "tension_span", "top_" + id, "bottom_" + id, label, SeriesStyle::band});
        torque_bands.push_back({shaded.name, "torque_span", "top_" + id, "bottom_" + id, label, SeriesStyle::band});
      }
    }
    if (!bands.empty()) sink.table(shaded);

    const std::string mu = " (mu = " + number(setup_.friction) + ")";
    Plot plot;
    plot.name = "torque_drag_tension";
    plot.title = "Torque and drag: effective tension" + mu;
    plot.x_label = "effective tension (kN), compression < 0";
    plot.y_label = "measured depth (m)";
    plot.series = bands;
    for (std::size_t k = 0; k < setup_.operations.size(); ++k)
      plot.series.push_back({t.name, tension[k].name, "measured_depth", "",
                             drillsim::torque_drag::operation_info(setup_.operations[k]).title, SeriesStyle::line});
    if (setup_.buckling) {
      plot.series.push_back(
          {t.name, "sinusoidal_limit", "measured_depth", "", "sinusoidal buckling limit", SeriesStyle::line});
      plot.series.push_back(
          {t.name, "helical_limit", "measured_depth", "", "helical buckling limit", SeriesStyle::line});
    }
    sink.plot(plot);
    if (rotating.empty()) return;
    Plot torque_plot;
    torque_plot.name = "torque_drag_torque";
    torque_plot.title = "Torque and drag: torque" + mu;
    torque_plot.x_label = "torque (kN m)";
    torque_plot.y_label = "measured depth (m)";
    torque_plot.series = torque_bands;
    for (std::size_t k : rotating)
      torque_plot.series.push_back({t.name, torque[k].name, "measured_depth", "",
                                    drillsim::torque_drag::operation_info(setup_.operations[k]).title,
                                    SeriesStyle::line});
    sink.plot(torque_plot);
  }

  void write_diagnostics(drillsim::ResultSink& sink, const Inputs& in, const std::vector<double>& mc,
                         std::uint64_t samples, std::size_t values_per_sample) const {
    const well::Elements& el = setup_.elements;
    double sum = 0.0, sum2 = 0.0, contacts[3] = {0.0, 0.0, 0.0}, kinds[3] = {0.0, 0.0, 0.0};
    for (std::size_t e = 0; e < el.count; ++e) kinds[static_cast<int>(el.kind[e])] += 1.0;
    for (std::size_t s = 0; s < samples; ++s) {
      const double* d = mc.data() + s * values_per_sample + values_per_sample - diagnostic_count;
      sum += d[0];
      sum2 += d[1];
      for (int k = 0; k < 3; ++k) contacts[k] += d[2 + k];
    }
    const double n = static_cast<double>(samples) * static_cast<double>(el.count);
    if (in.friction != nullptr) {
      // Seed Fig 6.6: the friction actually drawn has the planned mean and standard deviation.
      const double mean = sum / n;
      sink.scalar("drawn_friction.mean_1", mean);
      sink.scalar("drawn_friction.std_1", std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1.0))));
    }
    if (in.contact != nullptr) {
      // Seed Fig 6.10: the fraction of elements in contact matches the configured probability.
      const char* names[3] = {"vertical", "hold", "curved"};
      for (int k = 0; k < 3; ++k)
        if (kinds[k] > 0.0)
          sink.scalar(std::string("drawn_contact_fraction.") + names[k] + "_1",
                      contacts[k] / (kinds[k] * static_cast<double>(samples)));
    }
  }

  void write_elements(drillsim::ResultSink& sink, const std::vector<OperationResult>& reference) const {
    const well::Elements& el = setup_.elements;
    Table t;
    t.name = "elements";
    t.doc = "soft-string elements, surface first, with the deterministic normal force per length of each operation";
    Column index{"element", "1", {}}, top{"md_top", "m", {}}, bottom{"md_bottom", "m", {}}, length{"length", "m", {}},
        inclination{"inclination_mean", "deg", {}}, azimuth{"azimuth_top", "deg", {}},
        severity{"dogleg_severity", "deg/30m", {}}, kind{"kind", "1", {}}, section{"string_section", "1", {}},
        weight{"buoyed_unit_weight", "N/m", {}};
    for (std::size_t j = 0; j < el.count; ++j) {
      const std::size_t i = el.count - 1 - j;
      index.values.push_back(static_cast<double>(i));
      top.values.push_back(el.md_upper[i]);
      bottom.values.push_back(el.md_lower[i]);
      length.values.push_back(el.length[i]);
      inclination.values.push_back(0.5 * (el.inclination_lower[i] + el.inclination_upper[i]) / degree);
      azimuth.values.push_back(el.azimuth_upper[i] / degree);
      severity.values.push_back(el.dogleg[i] / degree / el.length[i] * 30.0);
      kind.values.push_back(static_cast<double>(el.kind[i]));
      section.values.push_back(static_cast<double>(el.string_section[i]));
      weight.values.push_back(el.buoyed_unit_weight[i]);
    }
    t.columns = {index, top, bottom, length, inclination, azimuth, severity, kind, section, weight};
    for (std::size_t k = 0; k < setup_.operations.size(); ++k) {
      Column normal{
          std::string("normal_force_per_length_") + drillsim::torque_drag::operation_info(setup_.operations[k]).name,
          "N/m",
          {}};
      for (std::size_t j = 0; j < el.count; ++j) normal.values.push_back(reference[k].normal[el.count - 1 - j]);
      t.columns.push_back(normal);
    }
    sink.table(t);
  }

  void write_trajectory(drillsim::ResultSink& sink, const std::vector<double>& static_force) const {
    const well::Elements& el = setup_.elements;
    const well::Trajectory& path = *setup_.trajectory;
    Table t;
    t.name = "trajectory";
    t.doc = "well path at the element nodes, surface first (minimum curvature)";
    Column md{"measured_depth", "m", {}}, inc{"inclination", "deg", {}}, az{"azimuth", "deg", {}},
        north{"north", "m", {}}, east{"east", "m", {}}, tvd{"true_vertical_depth", "m", {}},
        horizontal{"horizontal_displacement", "m", {}}, elevation{"elevation", "m", {}},
        weight{"static_axial_force", "N", {}}, section{"vertical_section", "m", {}};
    // The vertical section is the horizontal displacement projected on the closure azimuth at the bit (the
    // usual convention of survey reports); the plan view shows what it hides, e.g. an azimuth turn.
    const well::PathPoint bit = path.at(el.md_lower[0]);
    const double closure = std::hypot(bit.north, bit.east);
    const double cos_closure = closure > 0.0 ? bit.north / closure : 1.0;
    const double sin_closure = closure > 0.0 ? bit.east / closure : 0.0;
    for (std::size_t j = 0; j <= el.count; ++j) {
      const std::size_t node = el.count - j;
      const double at = node == 0 ? el.md_lower[0] : el.md_upper[node - 1];
      const well::PathPoint p = path.at(at);
      md.values.push_back(at);
      inc.values.push_back(well::inclination_of(p.tangent) / degree);
      az.values.push_back(well::azimuth_of(p.tangent, 0.0) / degree);
      north.values.push_back(p.north);
      east.values.push_back(p.east);
      tvd.values.push_back(p.true_vertical_depth);
      horizontal.values.push_back(std::hypot(p.north, p.east));
      elevation.values.push_back(-p.true_vertical_depth);
      weight.values.push_back(static_force[node]);
      section.values.push_back(p.north * cos_closure + p.east * sin_closure);
    }
    t.columns = {md, inc, az, north, east, tvd, horizontal, elevation, weight, section};
    sink.table(t);
    // Three views of the one path: a vertical section, the plan view (where an azimuth turn shows) and the
    // path in perspective, north, east and TVD at equal scales, depth downward (issue 17, item 1). A line with a
    // third column (z) is a 3-D curve; the writer names the z axis after the column and its unit.
    const auto view = [&sink](const std::string& name, const std::string& title, const std::string& x,
                              const std::string& y, const std::string& z, const std::string& x_label,
                              const std::string& y_label) {
      Plot plot;
      plot.name = name;
      plot.title = title;
      plot.x_label = x_label;
      plot.y_label = y_label;
      plot.series.push_back({"trajectory", x, y, z, "well path", SeriesStyle::line});
      sink.plot(plot);
    };
    view("trajectory",
         "Well path: vertical section at azimuth " + number(std::atan2(sin_closure, cos_closure) / degree) +
             " deg (closure at the bit)",
         "vertical_section", "true_vertical_depth", "", "vertical section (m)", "true vertical depth (m)");
    view("trajectory_plan", "Well path: plan view", "east", "north", "", "east (m)", "north (m)");
    view("trajectory_3d", "Well path: 3-D view (equal scales, depth downward)", "east", "north", "true_vertical_depth",
         "east (m)", "north (m)");
    if (setup_.write_survey) {
      Table survey;
      survey.name = "survey";
      survey.doc = "the trajectory's stations (reads back with trajectory = \"survey\")";
      Column smd{"measured_depth", "m", {}}, sinc{"inclination", "deg", {}}, saz{"azimuth", "deg", {}};
      for (const well::Station& s : path.stations()) {
        smd.values.push_back(s.measured_depth);
        sinc.values.push_back(s.inclination / degree);
        saz.values.push_back(s.azimuth / degree);
      }
      survey.columns = {smd, sinc, saz};
      sink.table(survey);
    }
  }

  TorqueDragSetup setup_;
  drillsim::DragGeometry geometry_;
  drillsim::adaptive::Settings adaptive_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(TorqueDragSolver, "torque_drag", "1.0.0",
                       "soft-string torque and drag in a 3-D well with random friction and contact (seed ch 6)")
