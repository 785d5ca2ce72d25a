#include "study.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <drillsim/gauss_hermite.hpp>
#include <drillsim/statistics.hpp>
#include <drillsim/stick_slip.hpp>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "engines/control/drive_attachment.hpp"
#include "newmark_sampler.hpp"
#include "stochastic_newmark.hpp"

namespace drillsim::at {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inverse_sqrt_two_pi = 0.398942280401432677939946059934381868;

std::string number(double value) {
  std::ostringstream out;
  out.precision(8);
  out << value;
  return out.str();
}

std::size_t steps_of(double time, double dt, const std::string& key) {
  return static_cast<std::size_t>(whole_count(time, dt, key, "'" + key + "' / 'dt'"));
}

/// P(X < 0) for X ~ N(mean, std^2).
double probability_below_zero(double mean, double std) {
  if (!(std > 0.0)) return mean < 0.0 ? 1.0 : 0.0;
  return 0.5 * std::erfc(mean / (std::sqrt(2.0) * std));
}

double gaussian_density(double x, double mean, double std) {
  const double z = (x - mean) / std;
  return inverse_sqrt_two_pi / std * std::exp(-0.5 * z * z);
}

/// The first depth > 0 where the law's WOB slope drops by more than 1 % (d* for the drag bit), located on a grid
/// and refined by bisection on the slope; NaN if the slope never drops over [0, 20 max(static depth, 1 mm)].
double wob_slope_break(const BitSystem& system, double static_depth) {
  const std::size_t points = 4001;
  const double top = 20.0 * std::max(std::abs(static_depth), 1e-3);
  std::vector<double> depth(points), speed(points, system.top_speed), wob(points), slope(points);
  for (std::size_t i = 0; i < points; ++i) depth[i] = top * static_cast<double>(i + 1) / static_cast<double>(points);
  BitRockRequest r;
  r.count = points;
  r.top_speed = system.top_speed;
  r.depth_of_cut = depth.data();
  r.angular_velocity = speed.data();
  r.friction = system.friction;
  r.weight_on_bit = wob.data();
  r.weight_on_bit_slope = slope.data();
  std::vector<double> torque(points);
  r.torque_on_bit = torque.data();
  if (!system.law->evaluate(r)) return nan;
  for (std::size_t i = 1; i < points; ++i) {
    if (!(slope[i] < 0.99 * slope[i - 1])) continue;
    double lo = depth[i - 1], hi = depth[i];
    const double before = slope[i - 1];
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      BitForces f;
      if (!bit_forces(system, mid, system.top_speed, f)) return nan;
      (f.weight_slope < 0.99 * before ? hi : lo) = mid;
    }
    return hi;
  }
  return nan;
}

}  // namespace

Schema common_schema() {
  return {
      real("dt", "s", "time step of both Newmark schemes (seed 5.6.1: 2e-4)").above(0.0).otherwise(2e-4),
      real("duration", "s", "simulated time; a whole number of steps").above(0.0).otherwise(20.0),
      real("output_interval", "s", "time between the rows of the time-series tables; a whole number of steps")
          .above(0.0)
          .otherwise(0.01),
      real("report_time", "s", "instant of the summary values and densities (seed: t = 10 s)")
          .at_least(0.0)
          .otherwise(10.0),
      reals("probe_times", "s", "further instants with bit-speed densities and stick probabilities (Fig 5.14)")
          .otherwise(std::vector<double>{}),
      real("static_tolerance", "1", "Newton tolerance of the static state, max |residual| / max |load| (eq 5.45)")
          .above(0.0)
          .otherwise(1e-10),
      integer("static_max_iterations", "Newton iterations allowed for the static state (eq 5.45)")
          .at_least(0)
          .otherwise(std::int64_t{50}),
      integer("density_bins", "bins of the Monte Carlo densities at the report and probe times")
          .at_least(5)
          .otherwise(std::int64_t{60}),
      real("max_frequency_step", "1",
           "largest omega_max dt allowed, omega_max the fastest mode of the string with the bit's contact stiffness")
          .above(0.0)
          .otherwise(2.0),
  };
}

std::size_t TimeGrid::record_index(std::size_t step) const {
  const auto it = std::lower_bound(record_steps.begin(), record_steps.end(), step);
  return static_cast<std::size_t>(it - record_steps.begin());
}

TimeGrid make_time_grid(const ParameterSet& p) {
  TimeGrid grid;
  grid.dt = p.real("dt");
  grid.steps = steps_of(p.real("duration"), grid.dt, "duration");
  if (grid.steps == 0) throw std::invalid_argument("[solver] duration: shorter than one time step dt");
  const std::size_t stride = steps_of(p.real("output_interval"), grid.dt, "output_interval");
  if (stride == 0) throw std::invalid_argument("[solver] output_interval: shorter than one time step dt");
  // Every output instant is a row of each time table and a stored moment set: a duration typed 1e12 would fill the
  // memory before the first step, so the count is refused above ten million.
  constexpr std::size_t max_output_instants = 10'000'000;
  if (grid.steps / stride + 1 > max_output_instants)
    throw std::invalid_argument("[solver] output_interval: duration / output_interval gives " +
                                std::to_string(grid.steps / stride + 1) + " output instants, above the limit of " +
                                std::to_string(max_output_instants) +
                                " (a longer output_interval or a shorter duration)");
  for (std::size_t s = 0; s <= grid.steps; s += stride) grid.output_steps.push_back(s);
  if (grid.output_steps.back() != grid.steps) grid.output_steps.push_back(grid.steps);
  const double report = p.real("report_time");
  if (report > p.real("duration") + 0.5 * grid.dt)
    throw std::invalid_argument("[solver] report_time = " + number(report) + " s lies beyond the duration " +
                                number(p.real("duration")) + " s (rule: report_time <= duration)");
  grid.report_step = static_cast<std::size_t>(std::llround(report / grid.dt));
  for (double t : p.reals("probe_times")) {
    if (!(t >= 0.0) || t > p.real("duration") + 0.5 * grid.dt)
      throw std::invalid_argument("[solver] probe_times: " + number(t) +
                                  " s lies outside [0, duration = " + number(p.real("duration")) + " s]");
    grid.probe_steps.push_back(static_cast<std::size_t>(std::llround(t / grid.dt)));
  }
  grid.record_steps = grid.output_steps;
  grid.record_steps.push_back(grid.report_step);
  grid.record_steps.insert(grid.record_steps.end(), grid.probe_steps.begin(), grid.probe_steps.end());
  std::sort(grid.record_steps.begin(), grid.record_steps.end());
  grid.record_steps.erase(std::unique(grid.record_steps.begin(), grid.record_steps.end()), grid.record_steps.end());
  return grid;
}

namespace {

constexpr const char* controlled_without_controller =
    "this model's top drive is driven by a controller (top_drive = \"controller\") and the config has no "
    "[controller] table (e.g. plugin = \"pi_speed\"; axial_torsional_monte_carlo takes one, "
    "statistical_linearisation cannot run a controlled top); without one the top would run free";
constexpr const char* controller_without_controlled =
    "the model prescribes its top speed and the config has a [controller] that would drive it too (rule: one "
    "drive; axial_torsional_bar takes top_drive = \"controller\" and drive_inertia)";

/// The [controller] configured from the string with its top clamped (engines/control/drive_attachment.hpp): the
/// rotation DOFs below the top (unit rad), the bit's torsional DOF among them.
Status attach_controller(StudyContext& context, Study& out) {
  auto* controller = context.get<Controller>("controller");
  const BitSystem& s = out.system;
  if (s.controlled && controller == nullptr) return Status::invalid_key("top_drive", controlled_without_controller);
  if (!s.controlled && controller != nullptr) return Status::invalid_key("plugin", controller_without_controlled);
  out.controller = controller;
  if (controller == nullptr) return Status::ok();
  std::vector<Eigen::Index> below;
  const std::vector<DofInfo> dofs = s.model->dofs();
  for (std::size_t i = 0; i < dofs.size(); ++i)
    if (dofs[i].unit == "rad" && i != s.top) below.push_back(static_cast<Eigen::Index>(i));
  const ControllerSetup setup =
      control::clamped_string_setup(s.mass, s.stiffness, static_cast<Eigen::Index>(s.top), below,
                                    static_cast<Eigen::Index>(s.bit_torsional), s.top_speed, out.grid.dt);
  const Status configured = controller->configure(setup);
  if (!configured) return Status::invalid("[controller] " + configured.message());
  try {
    out.bit_speed_delay_steps = control::measurement_delay_steps(*controller, out.grid.dt);
  } catch (const ParameterError& error) {
    return Status::invalid_key(error.key(), error.what());
  } catch (const std::exception& error) {
    return Status::invalid(error.what());
  }
  return Status::ok();
}

}  // namespace

Status make_study(StudyContext& context, Study& out) {
  const ParameterSet& p = context.parameters();
  try {
    out.grid = make_time_grid(p);
  } catch (const ParameterError& error) {
    return Status::invalid_key(error.key(), error.what());
  } catch (const std::exception& error) {
    return Status::invalid(error.what());
  }
  auto* model = context.get<ElementModel>("model");
  auto* law = context.get<BitRockLaw>("bit_rock");
  auto* friction = context.get<FrictionLaw>("friction");
  out.excitation = context.get<RandomInput>("excitation");
  if (model == nullptr || law == nullptr || out.excitation == nullptr)
    return Status::invalid("the [model], [bit_rock] and [excitation] components are required");
  DRILLSIM_TRY(make_bit_system(*model, *law, friction, out.system));
  DRILLSIM_TRY(attach_controller(context, out));
  const std::ptrdiff_t noise_dof = model->dof("excitation");
  out.noise_dof = noise_dof >= 0 ? static_cast<std::size_t>(noise_dof) : out.system.bit_axial;
  out.noise = noise_intensity(*out.excitation, out.grid.dt);

  StaticOptions options;
  options.tolerance = p.real("static_tolerance");
  options.max_iterations = static_cast<std::size_t>(p.integer("static_max_iterations"));
  DRILLSIM_TRY(solve_static_state(out.system, options, out.initial));
  out.critical_depth = wob_slope_break(out.system, out.initial.depth_of_cut);

  // Fastest mode with the bit's static contact stiffness (the torsional coupling of TOB is one-way and does not
  // change the spectrum).
  Eigen::MatrixXd K = out.system.stiffness;
  const auto a = static_cast<Eigen::Index>(out.system.bit_axial);
  K(a, a) += out.initial.bit.weight_slope;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(K, out.system.mass, Eigen::EigenvaluesOnly);
  if (modes.info() != Eigen::Success) return Status::failure("the model's mass matrix is not positive definite");
  out.fastest_frequency = std::sqrt(std::max(0.0, modes.eigenvalues().maxCoeff()));
  const double limit = p.real("max_frequency_step");
  if (out.fastest_frequency * out.grid.dt > limit)
    return Status::invalid_key(
        "dt", "[solver] dt = " + number(out.grid.dt) + " s is too large: the fastest mode of the string " +
                  "with the bit's contact stiffness has omega_max = " + number(out.fastest_frequency) +
                  " rad/s, and omega_max dt = " + number(out.fastest_frequency * out.grid.dt) +
                  " exceeds max_frequency_step = " + number(limit) +
                  " (rule: dt <= " + number(limit / out.fastest_frequency) + " s)");
  try {
    out.step = std::make_unique<NewmarkStep>(out.system.mass, out.system.damping, out.system.stiffness,
                                             out.system.half_bandwidth, out.grid.dt);
  } catch (const std::exception& error) {
    return Status::invalid(std::string("[model] ") + error.what());
  }
  return Status::ok();
}

Status run_stochastic_newmark(StudyContext& context, Study& study, const BitLinearisationOptions& options,
                              StochasticNewmarkResult& out) {
  if (!study.noise.white)
    return Status::invalid(
        "[excitation] stochastic Newmark needs white noise (a memoryless process whose variance "
        "is 2 pi S0 / dt); this input is not");
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = study.system.dofs;
  Eigen::VectorXd load = study.system.load;
  load(static_cast<Eigen::Index>(study.noise_dof)) += study.noise.mean;
  BitLineariser lineariser(study.system, load, options);
  GaussianState state;
  state.mean = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * n));
  state.mean.head(static_cast<Eigen::Index>(n)) = study.initial.displacement;
  state.covariance = RowMatrix::Zero(static_cast<Eigen::Index>(2 * n), static_cast<Eigen::Index>(2 * n));
  StochasticNewmark scheme(*study.step, {study.noise_dof, study.noise.spectral_density});
  out.records.clear();
  out.closed_form = true;
  std::size_t next = 0;
  const std::size_t steps = study.grid.steps;
  auto observe = [&](std::size_t step, const GaussianState& s) -> Status {
    if (step % 2000 == 0) {
      context.progress("stochastic Newmark", static_cast<double>(step) / static_cast<double>(steps));
      if (context.stop_requested()) return Status::error(StatusCode::cancelled, "stopped");
    }
    if (next < study.grid.record_steps.size() && study.grid.record_steps[next] == step) {
      BitMoments m;
      m.state = lineariser.bit_state_of(s);
      bool closed = true;
      if (options.force_quadrature) {
        closed = false;
        DRILLSIM_TRY(quadrature::expectation_by_quadrature(*study.system.law, m.state, study.system.friction,
                                                           m.expectation, options.quadrature_order));
      } else {
        DRILLSIM_TRY(quadrature::bit_rock_expectation(*study.system.law, m.state, study.system.friction, m.expectation,
                                                      options.quadrature_order, &closed));
      }
      out.closed_form = out.closed_form && closed;
      out.records.push_back(m);
      ++next;
    }
    return Status::ok();
  };
  DRILLSIM_TRY(scheme.run(state, steps, lineariser, observe));
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::ok();
}

Status validate_study(StudyContext& context, ConfigReport& report, std::uint64_t samples,
                      const std::string& samples_key) noexcept {
  try {
    const auto* model = context.get<ElementModel>("model");
    if (model != nullptr &&
        !require_dof_roles(report, *model, {dof_roles::bit_axial, dof_roles::bit_torsional}, "the bit-rock law"))
      return Status::ok();
    // One drive per top, at the key's line: a controlled top needs a [controller], a [controller] a controlled top.
    if (model != nullptr) {
      bool controlled = false;
      for (const BoundaryDrive& drive : model->drives())
        controlled = controlled || drive.kind == BoundaryDrive::Kind::controller_torque;
      const bool has_controller = context.get<Controller>("controller") != nullptr;
      if (controlled && !has_controller) report.error_at("model", "top_drive", controlled_without_controller);
      if (!controlled && has_controller) report.error_at("controller", "plugin", controller_without_controlled);
      if (controlled != has_controller) return Status::ok();
    }
    Study study;
    const Status status = make_study(context, study);
    if (!status) {
      report.failed("", status);
      return Status::ok();
    }
    // Depth of cut and bit speed per record, then the per-sample summary.
    const std::size_t values = 2 * study.grid.record_steps.size() + summary_size;
    require_memory(report, samples_key, 8.0 * static_cast<double>(values) * static_cast<double>(samples),
                   std::to_string(samples) + " samples x " + std::to_string(values) + " recorded values");
  } catch (const std::exception& error) {
    return Status::failure(error.what());
  }
  return Status::ok();
}

double operating_point_growth_rate(const Study& study) {
  const BitSystem& s = study.system;
  const auto n = static_cast<Eigen::Index>(s.dofs);
  const auto a = static_cast<Eigen::Index>(s.bit_axial), t = static_cast<Eigen::Index>(s.bit_torsional);
  Eigen::MatrixXd K = s.stiffness, C = s.damping;
  K(a, a) += study.initial.bit.weight_slope;        // WOB rises with the depth of cut (eqs 5.9, 5.10)
  C(t, t) += study.initial.bit.torque_speed_slope;  // TOB's friction part falls with speed for a weakening law
  const Eigen::MatrixXd inverse_mass = s.mass.inverse();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -inverse_mass * K;
  A.bottomRightCorner(n, n) = -inverse_mass * C;
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(A, false);
  if (eigen.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return eigen.eigenvalues().real().maxCoeff();
}

void warn_outside_validity(StudyContext& context, const Study& study, const StochasticNewmarkResult& sn,
                           double threshold) {
  const double growth = operating_point_growth_rate(study);
  if (growth > 0.0)
    context.warn(
        "the operating point is unstable: linearised about the steady rotation, the string's fastest "
        "growth rate is +" +
        number(growth) +
        " 1/s (the bit's torque falls with speed, d TOB / d omega = " + number(study.initial.bit.torque_speed_slope) +
        " N m s/rad, faster than the damping holds it); statistical linearisation's Gaussian closure "
        "cannot represent the stick-slip that grows from it: use axial_torsional_monte_carlo");
  double worst_stick = 0.0, worst_bounce = 0.0, stick_time = 0.0, bounce_time = 0.0;
  for (std::size_t k = 0; k < sn.records.size(); ++k) {
    const GaussianBitState& g = sn.records[k].state;
    const double time = static_cast<double>(study.grid.record_steps[k]) * study.grid.dt;
    const double stick = probability_below_zero(g.angular_velocity_mean, g.angular_velocity_std);
    const double bounce = probability_below_zero(g.depth_of_cut_mean, g.depth_of_cut_std);
    if (stick > worst_stick) worst_stick = stick, stick_time = time;
    if (bounce > worst_bounce) worst_bounce = bounce, bounce_time = time;
  }
  if (worst_stick > threshold)
    context.warn("statistical linearisation predicts P(bit speed <= 0) = " + number(worst_stick) +
                 " at t = " + number(stick_time) + " s (above validity_threshold = " + number(threshold) +
                 "): the bit sticks, which the Gaussian closure cannot represent; use axial_torsional_monte_carlo");
  if (worst_bounce > threshold)
    context.warn("statistical linearisation predicts P(depth of cut < 0) = " + number(worst_bounce) +
                 " at t = " + number(bounce_time) + " s (above validity_threshold = " + number(threshold) +
                 "): the bit bounces off the rock, which the Gaussian closure cannot represent; use "
                 "axial_torsional_monte_carlo");
}

// --- outputs ------------------------------------------------------------------------------------------------------

namespace {

struct McColumn {
  stats::Moments moments;
  double below_zero = 0.0;  // fraction <= 0 (speed) or < 0 (depth)
};

/// Column `j` of quantity `which` (0 depth, 1 speed) of the Monte Carlo values.
std::vector<double> mc_column(const MonteCarloResult& mc, std::size_t records, std::size_t which, std::size_t j) {
  std::vector<double> x(mc.samples);
  for (std::size_t s = 0; s < mc.samples; ++s) x[s] = mc.values[s * mc.stride + which * records + j];
  return x;
}

McColumn mc_statistics(const std::vector<double>& x, bool speed) {
  McColumn out;
  out.moments = stats::moments(x.data(), x.size());
  std::size_t below = 0;
  for (double value : x) below += speed ? (value <= 0.0) : (value < 0.0);
  out.below_zero = static_cast<double>(below) / static_cast<double>(x.size());
  return out;
}

/// A density table at one instant: the SN Gaussian and the MC histogram on common bins.
Table density_table(const std::string& name, const std::string& doc, const std::string& unit, const BitMoments* sn,
                    bool speed, const std::vector<double>* mc, std::size_t bins, double& peak) {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  double mean = 0.0, std = 0.0;
  if (sn != nullptr) {
    mean = speed ? sn->state.angular_velocity_mean : sn->state.depth_of_cut_mean;
    std = speed ? sn->state.angular_velocity_std : sn->state.depth_of_cut_std;
    if (std > 0.0) low = mean - 5.0 * std, high = mean + 5.0 * std;
  }
  if (mc != nullptr && !mc->empty()) {
    const auto [mn, mx] = std::minmax_element(mc->begin(), mc->end());
    low = std::min(low, *mn), high = std::max(high, *mx);
  }
  if (!(high > low)) {
    const double c = std::isfinite(low) ? low : mean;
    low = c - 1e-6 * std::max(1.0, std::abs(c)), high = c + 1e-6 * std::max(1.0, std::abs(c));
  }
  Table t;
  t.name = name;
  t.doc = doc;
  std::vector<double> centres, sn_density, mc_density, mc_error;
  if (mc != nullptr && !mc->empty()) {
    const stats::Histogram h = stats::histogram_density(mc->data(), mc->size(), bins, low, high);
    centres = h.centres, mc_density = h.density, mc_error = h.density_stderr;
  } else {
    const std::size_t points = 201;
    for (std::size_t i = 0; i < points; ++i)
      centres.push_back(low + (high - low) * static_cast<double>(i) / static_cast<double>(points - 1));
  }
  peak = 0.0;
  if (sn != nullptr)
    for (double x : centres) {
      sn_density.push_back(std > 0.0 ? gaussian_density(x, mean, std) : 0.0);
      peak = std::max(peak, sn_density.back());
    }
  for (double d : mc_density) peak = std::max(peak, d);
  const std::string density_unit = "1/" + unit;
  t.columns.push_back({speed ? "bit_speed" : "depth_of_cut", unit, centres});
  if (sn != nullptr) t.columns.push_back({"density_sn", density_unit, sn_density});
  if (mc != nullptr && !mc->empty()) {
    t.columns.push_back({"density_mc", density_unit, mc_density});
    t.columns.push_back({"density_mc_stderr", density_unit, mc_error});
  }
  return t;
}

/// Per-sample stick-slip severity (max - min) / (2 mean) of the bit speed per cycle (stick_slip::severity_index,
/// the one definition ch3 and ch4 use), over every recorded instant of the run: a sample is stuck where its
/// speed is 0 (no back rotation, section 5.4). Sampled at the output instants, so a cycle's speed maximum is
/// read at that resolution (output_interval). Mean, standard deviation, standard error and the density go to
/// summary.json and mc_stick_slip_severity_density; the SampleSet feeds the analysis post-processors.
void publish_severity(const MonteCarloResult& mc, const TimeGrid& grid, std::size_t bins, ResultSink& sink) {
  const std::size_t records = grid.record_steps.size();
  std::vector<double> times(records), speeds(records), severity;
  std::vector<std::uint8_t> stuck(records);
  for (std::size_t j = 0; j < records; ++j) times[j] = static_cast<double>(grid.record_steps[j]) * grid.dt;
  for (std::size_t s = 0; s < mc.samples; ++s) {
    for (std::size_t j = 0; j < records; ++j) {
      speeds[j] = mc.values[s * mc.stride + records + j];
      stuck[j] = speeds[j] <= 0.0 ? 1 : 0;
    }
    const double index = stick_slip::severity_index(times.data(), speeds.data(), stuck.data(), records).index;
    if (std::isfinite(index)) severity.push_back(index);
  }
  if (severity.size() < mc.samples)
    sink.scalar("mc_stick_slip_severity_undefined_samples_1", static_cast<double>(mc.samples - severity.size()));
  if (severity.empty()) return;
  const stats::Moments m = stats::moments(severity.data(), severity.size());
  sink.scalar("mc_stick_slip_severity_mean_1", m.mean);
  if (std::isfinite(m.mean_stderr)) sink.scalar("mc_stick_slip_severity_mean_stderr_1", m.mean_stderr);
  if (std::isfinite(m.std)) sink.scalar("mc_stick_slip_severity_std_1", m.std);
  const stats::Histogram h = stats::histogram_density(severity.data(), severity.size(), bins);
  Table table;
  table.name = "mc_stick_slip_severity_density";
  table.doc = "density of the per-sample stick-slip severity (max - min) / (2 mean) of the bit speed";
  table.columns = {
      {"stick_slip_severity", "1", h.centres}, {"density", "1", h.density}, {"density_stderr", "1", h.density_stderr}};
  sink.table(table);
  Plot plot;
  plot.name = table.name;
  plot.title = "Monte Carlo: stick-slip severity per sample";
  plot.x_label = "stick-slip severity (max - min) / (2 mean) of the bit speed (1)";
  plot.y_label = "probability density (1)";
  plot.series.push_back({table.name, "stick_slip_severity", "density", "", "Monte Carlo", SeriesStyle::boxes});
  plot.notes = {"mean = " + number(m.mean), "n = " + std::to_string(m.count)};
  sink.plot(std::move(plot));
  sink.samples({"stick_slip_severity_1", "1",
                "stick-slip severity (max - min) / (2 mean) of the bit speed per cycle, mean over the sample's cycles",
                std::move(severity)});
}

}  // namespace

Status publish(StudyContext& context, const Study& study, const StochasticNewmarkResult* sn,
               const MonteCarloResult* mc) {
  try {
    ResultSink& sink = context.results();
    const TimeGrid& grid = study.grid;
    const std::size_t records = grid.record_steps.size();
    const std::size_t bins = static_cast<std::size_t>(context.parameters().integer("density_bins"));

    // Static state (eq 5.45) and the model's derived quantities.
    sink.scalar("static_wob_N", study.initial.bit.weight_on_bit);
    sink.scalar("static_torque_on_bit_Nm", study.initial.bit.torque_on_bit);
    sink.scalar("static_depth_of_cut_m", study.initial.depth_of_cut);
    sink.scalar("static_newton_iterations_1", static_cast<double>(study.initial.iterations));
    sink.scalar("critical_depth_of_cut_m", study.critical_depth);
    sink.scalar("rotary_speed_rad_per_s", study.system.top_speed);
    sink.scalar("noise_S0_N2_s", study.noise.spectral_density);
    sink.scalar("fastest_frequency_rad_per_s", study.fastest_frequency);
    sink.scalar("report_time_s", static_cast<double>(grid.report_step) * grid.dt);
    for (const auto& [name, value] : study.system.model->derived_quantities()) sink.scalar("model." + name, value);

    // Time series at the output steps.
    Table series;
    series.name = "bit_statistics";
    series.doc = "mean and standard deviation of the bit's depth of cut (axial displacement) and rotary speed";
    std::vector<double> time;
    std::vector<double> sn_dm, sn_ds, sn_wm, sn_ws, sn_k1, sn_k3, sn_u, sn_bounce, sn_stick;
    std::vector<double> mc_dm, mc_dm_lo, mc_dm_hi, mc_ds, mc_ds_lo, mc_ds_hi, mc_wm, mc_wm_lo, mc_wm_hi, mc_ws,
        mc_ws_lo, mc_ws_hi, mc_bounce, mc_stick;
    for (std::size_t step : grid.output_steps) {
      const std::size_t j = grid.record_index(step);
      time.push_back(static_cast<double>(step) * grid.dt);
      if (sn != nullptr) {
        const BitMoments& m = sn->records[j];
        sn_dm.push_back(m.state.depth_of_cut_mean), sn_ds.push_back(m.state.depth_of_cut_std);
        sn_wm.push_back(m.state.angular_velocity_mean), sn_ws.push_back(m.state.angular_velocity_std);
        sn_k1.push_back(m.expectation.contact_stiffness_ratio), sn_k3.push_back(m.expectation.cutting_stiffness_ratio);
        sn_u.push_back(m.expectation.friction_coefficient);
        sn_bounce.push_back(probability_below_zero(m.state.depth_of_cut_mean, m.state.depth_of_cut_std));
        sn_stick.push_back(probability_below_zero(m.state.angular_velocity_mean, m.state.angular_velocity_std));
      }
      if (mc != nullptr) {
        const McColumn d = mc_statistics(mc_column(*mc, records, 0, j), false);
        const McColumn w = mc_statistics(mc_column(*mc, records, 1, j), true);
        auto band = [](double v, double e, std::vector<double>& a, std::vector<double>& lo, std::vector<double>& hi) {
          const double err = std::isfinite(e) ? e : 0.0;
          a.push_back(v), lo.push_back(v - 2.0 * err), hi.push_back(v + 2.0 * err);
        };
        band(d.moments.mean, d.moments.mean_stderr, mc_dm, mc_dm_lo, mc_dm_hi);
        band(d.moments.std, d.moments.std_stderr, mc_ds, mc_ds_lo, mc_ds_hi);
        band(w.moments.mean, w.moments.mean_stderr, mc_wm, mc_wm_lo, mc_wm_hi);
        band(w.moments.std, w.moments.std_stderr, mc_ws, mc_ws_lo, mc_ws_hi);
        mc_bounce.push_back(d.below_zero), mc_stick.push_back(w.below_zero);
      }
    }
    series.columns.push_back({"time", "s", time});
    if (sn != nullptr) {
      series.columns.insert(series.columns.end(), {{"depth_mean_sn", "m", sn_dm},
                                                   {"depth_std_sn", "m", sn_ds},
                                                   {"speed_mean_sn", "rad/s", sn_wm},
                                                   {"speed_std_sn", "rad/s", sn_ws},
                                                   {"contact_stiffness_ratio_sn", "1", sn_k1},
                                                   {"cutting_stiffness_ratio_sn", "1", sn_k3},
                                                   {"friction_coefficient_sn", "1", sn_u},
                                                   {"bounce_probability_sn", "1", sn_bounce},
                                                   {"stick_probability_sn", "1", sn_stick}});
    }
    if (mc != nullptr) {
      series.columns.insert(series.columns.end(), {{"depth_mean_mc", "m", mc_dm},
                                                   {"depth_mean_mc_low", "m", mc_dm_lo},
                                                   {"depth_mean_mc_high", "m", mc_dm_hi},
                                                   {"depth_std_mc", "m", mc_ds},
                                                   {"depth_std_mc_low", "m", mc_ds_lo},
                                                   {"depth_std_mc_high", "m", mc_ds_hi},
                                                   {"speed_mean_mc", "rad/s", mc_wm},
                                                   {"speed_mean_mc_low", "rad/s", mc_wm_lo},
                                                   {"speed_mean_mc_high", "rad/s", mc_wm_hi},
                                                   {"speed_std_mc", "rad/s", mc_ws},
                                                   {"speed_std_mc_low", "rad/s", mc_ws_lo},
                                                   {"speed_std_mc_high", "rad/s", mc_ws_hi},
                                                   {"bounce_probability_mc", "1", mc_bounce},
                                                   {"stick_probability_mc", "1", mc_stick}});
    }
    sink.table(series);

    // Figs 5.5, 5.7, 5.9: SN and MC (with its +-2 standard-error band) on the same axes.
    const struct {
      const char* name;
      const char* title;
      const char* column;
      const char* label;
    } panels[] = {
        {"bit_depth_mean", "Mean of the bit axial displacement (Fig 5.5a)", "depth_mean", "mean depth of cut (m)"},
        {"bit_depth_std", "Std of the bit axial displacement (Fig 5.5b)", "depth_std", "std of depth of cut (m)"},
        {"bit_speed_mean", "Mean of the bit rotary speed (Fig 5.5c)", "speed_mean", "mean bit speed (rad/s)"},
        {"bit_speed_std", "Std of the bit rotary speed (Fig 5.5d)", "speed_std", "std of bit speed (rad/s)"}};
    for (const auto& panel : panels) {
      Plot plot;
      plot.name = panel.name;
      plot.title = panel.title;
      plot.x_label = "time (s)";
      plot.y_label = panel.label;
      const std::string c = panel.column;
      if (mc != nullptr) {
        plot.series.push_back({series.name, "time", c + "_mc_low", c + "_mc_high", "MC +-2 SE", SeriesStyle::band});
        plot.series.push_back({series.name, "time", c + "_mc", "", "Monte Carlo", SeriesStyle::line});
      }
      if (sn != nullptr)
        plot.series.push_back({series.name, "time", c + "_sn", "", "stochastic Newmark", SeriesStyle::line});
      sink.plot(std::move(plot));
    }
    if (sn != nullptr) {
      Plot plot;
      plot.name = "stiffness_ratios";
      plot.title = "Equivalent over nominal stiffness: k1e/k1 (contact), k3e/k3 (cutting) (Figs 5.6c-d, 5.11)";
      plot.x_label = "time (s)";
      plot.y_label = "ratio (1)";
      plot.series.push_back({series.name, "time", "contact_stiffness_ratio_sn", "", "k1e/k1", SeriesStyle::line});
      plot.series.push_back({series.name, "time", "cutting_stiffness_ratio_sn", "", "k3e/k3", SeriesStyle::line});
      sink.plot(std::move(plot));
    }

    // Densities at the report time (Figs 5.6a, 5.8a, 5.10a with the d* line; 5.13 for the speed).
    const std::size_t jr = grid.record_index(grid.report_step);
    const BitMoments* snr = sn != nullptr ? &sn->records[jr] : nullptr;
    std::vector<double> mcd, mcw;
    if (mc != nullptr) mcd = mc_column(*mc, records, 0, jr), mcw = mc_column(*mc, records, 1, jr);
    double peak = 0.0;
    const Table depth = density_table("depth_density", "density of the depth of cut at the report time", "m", snr,
                                      false, mc != nullptr ? &mcd : nullptr, bins, peak);
    sink.table(depth);
    Table markers;
    markers.name = "depth_markers";
    markers.doc = "vertical lines at the critical depth of cut d* and at 0 (bit bounce)";
    markers.columns = {{"critical_depth", "m", {study.critical_depth, study.critical_depth}},
                       {"zero", "m", {0.0, 0.0}},
                       {"height", "1/m", {0.0, 1.05 * peak}}};
    sink.table(markers);
    {
      Plot plot;
      plot.name = "depth_density";
      plot.title =
          "Density of the bit axial displacement at t = " + number(static_cast<double>(grid.report_step) * grid.dt) +
          " s";
      plot.x_label = "bit axial displacement = depth of cut (m)";
      plot.y_label = "probability density (1/m)";
      if (mc != nullptr)
        plot.series.push_back({depth.name, "depth_of_cut", "density_mc", "", "Monte Carlo", SeriesStyle::steps});
      if (sn != nullptr)
        plot.series.push_back({depth.name, "depth_of_cut", "density_sn", "", "stochastic Newmark", SeriesStyle::line});
      plot.series.push_back({markers.name, "critical_depth", "height", "", "d*", SeriesStyle::line});
      plot.series.push_back({markers.name, "zero", "height", "", "0 (bounce)", SeriesStyle::line});
      sink.plot(std::move(plot));
    }
    const Table speed = density_table("speed_density", "density of the bit rotary speed at the report time", "rad/s",
                                      snr, true, mc != nullptr ? &mcw : nullptr, bins, peak);
    sink.table(speed);
    {
      Plot plot;
      plot.name = "speed_density";
      plot.title = "Density of the bit rotary speed at the report time (Fig 5.13)";
      plot.x_label = "bit rotary speed (rad/s)";
      plot.y_label = "probability density (s/rad)";
      if (mc != nullptr)
        plot.series.push_back({speed.name, "bit_speed", "density_mc", "", "Monte Carlo", SeriesStyle::steps});
      if (sn != nullptr)
        plot.series.push_back({speed.name, "bit_speed", "density_sn", "", "stochastic Newmark", SeriesStyle::line});
      sink.plot(std::move(plot));
    }

    // Summary at the report time.
    McColumn mr_d, mr_w;
    if (mc != nullptr) {
      mr_d = mc_statistics(mcd, false), mr_w = mc_statistics(mcw, true);
      sink.scalar("mc_samples_1", static_cast<double>(mc->samples));
      sink.scalar("mc_depth_mean_m", mr_d.moments.mean);
      sink.scalar("mc_depth_mean_stderr_m", mr_d.moments.mean_stderr);
      sink.scalar("mc_depth_std_m", mr_d.moments.std);
      sink.scalar("mc_depth_std_stderr_m", mr_d.moments.std_stderr);
      sink.scalar("mc_speed_mean_rad_per_s", mr_w.moments.mean);
      sink.scalar("mc_speed_mean_stderr_rad_per_s", mr_w.moments.mean_stderr);
      sink.scalar("mc_speed_std_rad_per_s", mr_w.moments.std);
      sink.scalar("mc_speed_std_stderr_rad_per_s", mr_w.moments.std_stderr);
      const double n = static_cast<double>(mc->samples);
      sink.scalar("mc_bounce_probability_1", mr_d.below_zero);
      sink.scalar("mc_bounce_probability_stderr_1", std::sqrt(mr_d.below_zero * (1.0 - mr_d.below_zero) / n));
      sink.scalar("mc_stick_probability_1", mr_w.below_zero);
      SampleSet d_set{"depth_of_cut_m", "m", "bit axial displacement at the report time, one value per sample", mcd};
      SampleSet w_set{"bit_speed_rad_per_s", "rad/s", "bit rotary speed at the report time, one value per sample", mcw};
      sink.samples(std::move(d_set));
      sink.samples(std::move(w_set));
      publish_severity(*mc, grid, bins, sink);
    }
    if (sn != nullptr) {
      const BitMoments& m = *snr;
      sink.scalar("sn_depth_mean_m", m.state.depth_of_cut_mean);
      sink.scalar("sn_depth_std_m", m.state.depth_of_cut_std);
      sink.scalar("sn_speed_mean_rad_per_s", m.state.angular_velocity_mean);
      sink.scalar("sn_speed_std_rad_per_s", m.state.angular_velocity_std);
      sink.scalar("sn_bounce_probability_1",
                  probability_below_zero(m.state.depth_of_cut_mean, m.state.depth_of_cut_std));
      sink.scalar("sn_stick_probability_1",
                  probability_below_zero(m.state.angular_velocity_mean, m.state.angular_velocity_std));
      sink.scalar("sn_contact_stiffness_ratio_1", m.expectation.contact_stiffness_ratio);
      sink.scalar("sn_cutting_stiffness_ratio_1", m.expectation.cutting_stiffness_ratio);
      sink.scalar("sn_friction_coefficient_1", m.expectation.friction_coefficient);
      sink.scalar("sn_mean_wob_N", m.expectation.weight_on_bit);
      sink.scalar("sn_closed_form_1", sn->closed_form ? 1.0 : 0.0);
      if (mc != nullptr) {
        // SN-MC agreement at the report time: relative differences (the bounds: means 2 %, stds 10 %) and
        // the same differences in Monte Carlo standard errors.
        const double rd_dm = (m.state.depth_of_cut_mean - mr_d.moments.mean) / std::abs(mr_d.moments.mean);
        const double rd_ds = (m.state.depth_of_cut_std - mr_d.moments.std) / mr_d.moments.std;
        const double rd_wm = (m.state.angular_velocity_mean - mr_w.moments.mean) / std::abs(mr_w.moments.mean);
        const double rd_ws = (m.state.angular_velocity_std - mr_w.moments.std) / mr_w.moments.std;
        sink.scalar("agreement_depth_mean_relative_1", rd_dm);
        sink.scalar("agreement_depth_std_relative_1", rd_ds);
        sink.scalar("agreement_speed_mean_relative_1", rd_wm);
        sink.scalar("agreement_speed_std_relative_1", rd_ws);
        sink.scalar("agreement_depth_mean_z_1",
                    (m.state.depth_of_cut_mean - mr_d.moments.mean) / mr_d.moments.mean_stderr);
        sink.scalar("agreement_depth_std_z_1", (m.state.depth_of_cut_std - mr_d.moments.std) / mr_d.moments.std_stderr);
        sink.scalar("agreement_speed_mean_z_1",
                    (m.state.angular_velocity_mean - mr_w.moments.mean) / mr_w.moments.mean_stderr);
        sink.scalar("agreement_speed_std_z_1",
                    (m.state.angular_velocity_std - mr_w.moments.std) / mr_w.moments.std_stderr);
        const double worst =
            std::max({std::abs(rd_dm) / 0.02, std::abs(rd_wm) / 0.02, std::abs(rd_ds) / 0.10, std::abs(rd_ws) / 0.10});
        sink.scalar("sn_mc_agreement_1", worst);  // <= 1: means within 2 % and stds within 10 %
      }
    }

    // Probe instants (Fig 5.14): bit-speed densities and P(stick).
    for (std::size_t k = 0; k < grid.probe_steps.size(); ++k) {
      const std::size_t j = grid.record_index(grid.probe_steps[k]);
      const std::string id = "probe_" + std::to_string(k + 1);
      const double t = static_cast<double>(grid.probe_steps[k]) * grid.dt;
      sink.scalar(id + "_time_s", t);
      const BitMoments* snp = sn != nullptr ? &sn->records[j] : nullptr;
      std::vector<double> w;
      if (mc != nullptr) w = mc_column(*mc, records, 1, j);
      if (snp != nullptr)
        sink.scalar(id + "_sn_stick_probability_1",
                    probability_below_zero(snp->state.angular_velocity_mean, snp->state.angular_velocity_std));
      if (mc != nullptr) sink.scalar(id + "_mc_stick_probability_1", mc_statistics(w, true).below_zero);
      const Table table = density_table(id + "_speed_density", "density of the bit speed at t = " + number(t) + " s",
                                        "rad/s", snp, true, mc != nullptr ? &w : nullptr, bins, peak);
      sink.table(table);
      Plot plot;
      plot.name = table.name;
      plot.title = "Bit rotary speed at t = " + number(t) + " s (Fig 5.14)";
      plot.x_label = "bit rotary speed (rad/s)";
      plot.y_label = "probability density (s/rad)";
      if (mc != nullptr)
        plot.series.push_back({table.name, "bit_speed", "density_mc", "", "Monte Carlo", SeriesStyle::steps});
      if (snp != nullptr)
        plot.series.push_back({table.name, "bit_speed", "density_sn", "", "stochastic Newmark", SeriesStyle::line});
      sink.plot(std::move(plot));
    }
    return Status::ok();
  } catch (const std::exception& error) {
    return Status::failure(std::string("publishing the results: ") + error.what());
  }
}

}  // namespace drillsim::at
