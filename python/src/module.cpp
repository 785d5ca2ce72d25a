// drillsim._core: the C++ half of the Python package `drillsim` (python/drillsim/__init__.py is the other half).
//
// A study runs exactly as `drillsim run` runs it (study_session + run_study, the code the CLI calls), so the same
// config and seed give the same bits. The run computes on a thread of its own with the GIL released; the calling
// (main) thread wakes every 100 ms to poll Python's signals (Ctrl-C) and to hand progress to the Python callback.
// A Ctrl-C sets the run's stop flag, the host's cancel path for SIGINT, so nothing is published.
#include <dlfcn.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "drillsim/bit_rock_law.hpp"
#include "drillsim/build_info.hpp"
#include "drillsim/friction_law.hpp"
#include "drillsim/parameter_ranges.hpp"
#include "drillsim/random.hpp"
#include "drillsim/random_block.hpp"
#include "drillsim/random_input.hpp"
#include "plugin_catalogue.hpp"
#include "study_check.hpp"
#include "study_runner.hpp"
#include "study_session.hpp"

namespace py = pybind11;
using namespace pybind11::literals;
namespace host = drillsim::host;
namespace fs = std::filesystem;

namespace {

/// What one run shares with the Python laws it calls: the stop flag (a law that raises stops the run) and the
/// first exception a law raised, re-raised in the caller once the run has stopped.
struct LawFailure {
  std::atomic<bool>* stop = nullptr;
  std::mutex mutex;
  py::object exception;  // touched with the GIL held only
  std::string where;
  std::atomic<bool> failed{false};

  /// Keeps the first failure and asks the run to stop. The GIL is held.
  void record(const py::object& error, const std::string& message) {
    std::lock_guard lock(mutex);
    if (failed.exchange(true)) return;
    exception = error;
    where = message;
    if (stop != nullptr) stop->store(true);
  }
};

/// The GIL for one call of a Python law from a worker thread. The thread's Python thread state is made on its
/// first call and kept until the thread ends (the run's pool is joined before the run returns), instead of being
/// made and deleted on every call as a plain PyGILState_Ensure / Release pair on a non-Python thread does.
class LawGil {
 public:
  LawGil() : state_((keep(), PyGILState_Ensure())) {}
  ~LawGil() { PyGILState_Release(state_); }
  LawGil(const LawGil&) = delete;
  LawGil& operator=(const LawGil&) = delete;

 private:
  struct Kept {
    PyGILState_STATE outer{};
    PyThreadState* thread = nullptr;
    ~Kept() {
      if (thread == nullptr) return;
      PyEval_RestoreThread(thread);
      PyGILState_Release(outer);  // the outermost release deletes the thread state
    }
  };
  static void keep() {
    thread_local Kept kept;
    if (kept.thread != nullptr || PyGILState_Check() != 0) return;  // kept, or a Python thread holding the GIL
    if (PyGILState_GetThisThreadState() != nullptr) return;         // a thread Python knows: nothing to keep
    kept.outer = PyGILState_Ensure();
    kept.thread = PyEval_SaveThread();
  }
  PyGILState_STATE state_;
};

/// Copies a law's output (anything numpy reads as `count` float64 values) to the solver's array, or throws.
void copy_out(const char* what, const py::object& value, std::size_t count, double* target) {
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array || array.ndim() != 1 || static_cast<std::size_t>(array.size()) != count)
    throw std::invalid_argument(std::string("its ") + what + " must be a 1-D array of " + std::to_string(count) +
                                " numbers (one per point of the block), got " + py::repr(value).cast<std::string>());
  std::copy(array.data(), array.data() + count, target);
}

/// A config table's parameters as the dict a Python law receives: reals as float, integers as int, text as str.
std::shared_ptr<py::object> parameters_of(const drillsim::ParameterSet& p);

/// Adds a law object's calls and seconds of one run to its Python attributes.
void add_statistics(const py::object& law, std::uint64_t calls, double seconds) {
  py::gil_scoped_acquire gil;
  try {
    law.attr("calls") = law.attr("calls").cast<std::uint64_t>() + calls;
    law.attr("seconds") = law.attr("seconds").cast<double>() + seconds;
  } catch (py::error_already_set&) {
    // Statistics only: a law object that refuses the attributes loses them, nothing else.
  }
}

/// A friction law whose kinetic branch is a Python callable over a block of contact points:
///   kinetic(speed, static_coefficient, parameters) -> coefficient, or (coefficient, derivative)
/// with numpy arrays of `count` float64 values (static_coefficient None when the solver gives none) and the
/// table's parameters as a dict. Each call takes the GIL, so worker threads take turns in Python.
class PythonFrictionLaw final : public drillsim::FrictionLaw {
 public:
  struct Binding {
    std::string name;
    std::shared_ptr<py::object> kinetic;     // released with the GIL held (see held_by_gil)
    std::shared_ptr<LawFailure>* failure;    // the current run's, set by run() before it starts
    std::shared_ptr<py::object> statistics;  // the Python law object: its calls and seconds are updated
    std::shared_ptr<py::object> harmonic;    // bit-rock laws: harmonic(top_speed, parameters) or None
  };

  PythonFrictionLaw(std::shared_ptr<Binding> binding, const drillsim::ParameterSet& p)
      : binding_(std::move(binding)),
        static_(p.real("static_coefficient")),
        tolerance_(p.real("stick_tolerance")),
        failure_(*binding_->failure) {
    py::gil_scoped_acquire gil;
    parameters_ = parameters_of(p);
  }
  ~PythonFrictionLaw() override {
    if (calls_ == 0) return;
    add_statistics(*binding_->statistics, calls_, seconds_);
  }

  double static_coefficient() const noexcept override { return static_; }
  double stick_tolerance() const noexcept override { return tolerance_; }

  void kinetic(const drillsim::FrictionRequest& request) const noexcept override {
    // No silent wrong answer: a failed law leaves NaN, and the run, already asked to stop, publishes nothing.
    auto fill_nan = [&] {
      for (std::size_t i = 0; i < request.count; ++i) request.coefficient[i] = std::nan("");
      if (request.derivative != nullptr)
        for (std::size_t i = 0; i < request.count; ++i) request.derivative[i] = std::nan("");
    };
    if (failure_ == nullptr || failure_->failed.load()) return fill_nan();
    const auto start = std::chrono::steady_clock::now();
    LawGil gil;
    try {
      const auto n = static_cast<py::ssize_t>(request.count);
      py::array_t<double> speed(n, request.sliding_speed);
      py::object statics = py::none();
      if (request.static_coefficient != nullptr) statics = py::array_t<double>(n, request.static_coefficient);
      py::object out = (*binding_->kinetic)(speed, statics, *parameters_);
      py::object coefficient = out, derivative = py::none();
      if (py::isinstance<py::tuple>(out)) {
        auto pair = out.cast<py::tuple>();
        if (pair.size() != 2)
          throw std::invalid_argument("returned a tuple of " + std::to_string(pair.size()) +
                                      " items; expected (coefficient, derivative)");
        coefficient = pair[0];
        derivative = pair[1];
      }
      copy_out("coefficient", coefficient, request.count, request.coefficient);
      if (request.derivative != nullptr) {
        if (derivative.is_none())
          throw std::invalid_argument(
              "the solver needs d coefficient / d speed here: return (coefficient, derivative)");
        copy_out("derivative", derivative, request.count, request.derivative);
      }
    } catch (py::error_already_set& error) {
      record(error.value(), error.what());
      return fill_nan();
    } catch (const std::exception& error) {
      record(py::module_::import("builtins")
                 .attr("ValueError")(std::string("Python friction law '") + binding_->name + "': " + error.what()),
             error.what());
      return fill_nan();
    }
    ++calls_;
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  static void released_with_gil(py::object* object) {
    py::gil_scoped_acquire gil;
    delete object;
  }

 private:
  void record(const py::object& exception, const std::string& message) const { failure_->record(exception, message); }

  std::shared_ptr<Binding> binding_;
  double static_, tolerance_;
  std::shared_ptr<LawFailure> failure_;
  std::shared_ptr<py::object> parameters_;
  // kinetic() is const and may run on several threads, but each call holds the GIL: the GIL guards these.
  mutable std::uint64_t calls_ = 0;
  mutable double seconds_ = 0.0;
};
std::shared_ptr<py::object> parameters_of(const drillsim::ParameterSet& p) {
  py::dict parameters;
  for (const auto& [name, value] : p.entries()) {
    if (const auto* number = std::get_if<double>(&value)) parameters[py::str(name)] = *number;
    if (const auto* whole = std::get_if<std::int64_t>(&value)) parameters[py::str(name)] = *whole;
    if (const auto* word = std::get_if<std::string>(&value)) parameters[py::str(name)] = *word;
  }
  return std::shared_ptr<py::object>(new py::object(std::move(parameters)), PythonFrictionLaw::released_with_gil);
}

/// A bit-rock law written in Python, called once per block of samples (bit_rock_law.hpp's BitRockRequest):
///   evaluate(state, parameters) -> dict of output arrays
/// `state` holds time and top_speed (floats), the request's input arrays that are set, `sticking` as uint8, the
/// wired friction law's kinetic coefficient and slope at |angular_velocity| (`friction_coefficient`,
/// `friction_slope`: the C++ laws evaluate the friction there, eq 4.8, and a Python law cannot call a C++ plugin),
/// `static_coefficient` (the per-sample mu1, or the friction law's own filled in) and `requested`, the names of
/// the outputs the solver asks for. Every requested output must be in the returned dict: no silent default.
class PythonBitRockLaw final : public drillsim::BitRockLaw {
 public:
  using Binding = PythonFrictionLaw::Binding;

  PythonBitRockLaw(std::shared_ptr<Binding> binding, const drillsim::ParameterSet& p)
      : binding_(std::move(binding)), failure_(*binding_->failure) {
    py::gil_scoped_acquire gil;
    parameters_ = parameters_of(p);
  }
  ~PythonBitRockLaw() override {
    if (calls_ != 0) add_statistics(*binding_->statistics, calls_, seconds_);
  }

  drillsim::Status harmonic_torque(double top_speed, drillsim::HarmonicTorque& out) const noexcept override {
    py::gil_scoped_acquire gil;
    if (binding_->harmonic->is_none())
      return drillsim::Status::not_provided("Python bit-rock law '" + binding_->name + "' has no harmonic=");
    try {
      const auto t = (*binding_->harmonic)(top_speed, *parameters_).cast<py::tuple>();
      if (t.size() != 3) throw std::invalid_argument("harmonic must return (mean, amplitude, angular_frequency)");
      out.mean = t[0].cast<double>();
      out.amplitude = t[1].cast<double>();
      out.angular_frequency = t[2].cast<double>();
    } catch (const std::exception& error) {
      return drillsim::Status::invalid("Python bit-rock law '" + binding_->name + "' harmonic: " + error.what());
    }
    return drillsim::Status::ok();
  }

  drillsim::Status evaluate(const drillsim::BitRockRequest& r) const noexcept override {
    if (r.count == 0) return drillsim::Status::ok();
    const std::pair<const char*, double*> outputs[] = {{"weight_on_bit", r.weight_on_bit},
                                                       {"torque_on_bit", r.torque_on_bit},
                                                       {"weight_on_bit_slope", r.weight_on_bit_slope},
                                                       {"torque_on_bit_slope", r.torque_on_bit_slope},
                                                       {"torque_on_bit_speed_slope", r.torque_on_bit_speed_slope},
                                                       {"static_torque_capacity", r.static_torque_capacity}};
    // No silent wrong answer: a failed law leaves NaN and a failed status; the run stops and publishes nothing.
    auto fail = [&](const std::string& message) {
      for (const auto& [name, target] : outputs)
        if (target != nullptr) std::fill(target, target + r.count, std::nan(""));
      return drillsim::Status::invalid("Python bit-rock law '" + binding_->name + "': " + message);
    };
    // failure_ is null when `check` evaluates the law outside a run: a failure is then only this call's status.
    if (failure_ != nullptr && failure_->failed.load()) return fail("a Python law failed earlier in this run");
    const auto start = std::chrono::steady_clock::now();
    // The friction law is C++ and needs no GIL: evaluate it before taking the GIL, as the C++ laws do.
    std::vector<double> speed, mu, slope, statics;
    if (r.friction != nullptr) {
      speed.resize(r.count, 0.0);
      mu.resize(r.count);
      slope.resize(r.count);
      if (r.angular_velocity != nullptr)
        for (std::size_t i = 0; i < r.count; ++i) speed[i] = std::abs(r.angular_velocity[i]);
      r.friction->kinetic({r.count, speed.data(), r.static_coefficient, mu.data(), slope.data()});
      if (r.static_coefficient == nullptr) statics.assign(r.count, r.friction->static_coefficient());
    }
    LawGil gil;
    try {
      const auto n = static_cast<py::ssize_t>(r.count);
      py::dict state("time"_a = r.time, "top_speed"_a = r.top_speed, "count"_a = r.count);
      auto put = [&](const char* name, const double* values) {
        if (values != nullptr) state[name] = py::array_t<double>(n, values);
      };
      put("depth_of_cut", r.depth_of_cut);
      put("axial_velocity", r.axial_velocity);
      put("angular_velocity", r.angular_velocity);
      put("applied_weight_on_bit", r.applied_weight_on_bit);
      if (r.sticking != nullptr) state["sticking"] = py::array_t<std::uint8_t>(n, r.sticking);
      if (r.friction != nullptr) {
        put("friction_coefficient", mu.data());
        put("friction_slope", slope.data());
        put("static_coefficient", r.static_coefficient != nullptr ? r.static_coefficient : statics.data());
      }
      py::list requested;
      for (const auto& [name, target] : outputs)
        if (target != nullptr) requested.append(name);
      state["requested"] = py::tuple(requested);
      py::object out = (*binding_->kinetic)(state, *parameters_);
      if (!py::isinstance<py::dict>(out))
        throw std::invalid_argument("evaluate must return a dict of output arrays, got " +
                                    py::repr(out).cast<std::string>());
      const auto result = out.cast<py::dict>();
      for (const auto& [name, target] : outputs) {
        if (target == nullptr) continue;
        if (!result.contains(name))
          throw std::invalid_argument(std::string("the solver asks for '") + name +
                                      "' here and evaluate's dict has none (state['requested'] lists them)");
        copy_out(name, result[name], r.count, target);
      }
    } catch (py::error_already_set& error) {
      if (failure_ != nullptr) failure_->record(error.value(), error.what());
      return fail(error.what());
    } catch (const std::exception& error) {
      if (failure_ != nullptr)
        failure_->record(
            py::module_::import("builtins")
                .attr("ValueError")(std::string("Python bit-rock law '") + binding_->name + "': " + error.what()),
            error.what());
      return fail(error.what());
    }
    ++calls_;
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return drillsim::Status::ok();
  }

 private:
  std::shared_ptr<Binding> binding_;
  std::shared_ptr<LawFailure> failure_;
  std::shared_ptr<py::object> parameters_;
  mutable std::uint64_t calls_ = 0;  // guarded by the GIL, as in PythonFrictionLaw
  mutable double seconds_ = 0.0;
};

/// A random input written in Python (python/drillsim/__init__.py, RandomInput), called once per block of samples
/// and step:
///   draw(state, parameters) -> array of `count` values
/// The callable draws no randomness of its own: `state` hands it the block's counter-based variates, computed here
/// before the GIL is taken -- `normals` (rows: draws 0, 1, ... of fill_standard_normals, drillsim/random_block.hpp,
/// row 0 is what the C++ white_noise plugin transforms) and `uniforms` (rows: the first word of
/// uniforms() at draws 0, 1, ..., drillsim/random.hpp, as the C++ uniform plugin) -- each a pure function of
/// (seed, stream, sample, step), so a Python input gives the same bits for any thread count and block size.
class PythonRandomInput final : public drillsim::RandomInput {
 public:
  using Binding = PythonFrictionLaw::Binding;

  PythonRandomInput(std::shared_ptr<Binding> binding, const drillsim::ParameterSet& p)
      : binding_(std::move(binding)), failure_(*binding_->failure) {
    py::gil_scoped_acquire gil;
    parameters_ = parameters_of(p);
    const py::object& law = *binding_->statistics;
    process_ = law.attr("process").cast<bool>();
    normals_ = law.attr("normals").cast<std::size_t>();
    uniforms_ = law.attr("uniforms").cast<std::size_t>();
    state_size_ = law.attr("state_size").cast<std::size_t>();
    unit_ = law.attr("unit").cast<std::string>();
    // A `unit` key of the config table (as white_noise has) names the values' unit.
    for (const auto& [name, value] : p.entries())
      if (const auto* word = std::get_if<std::string>(&value); word != nullptr && name == "unit") unit_ = *word;
    mean_ = std::shared_ptr<py::object>(new py::object(law.attr("mean")), PythonFrictionLaw::released_with_gil);
    variance_ = std::shared_ptr<py::object>(new py::object(law.attr("variance")), PythonFrictionLaw::released_with_gil);
  }
  ~PythonRandomInput() override {
    if (calls_ != 0) add_statistics(*binding_->statistics, calls_, seconds_);
  }

  bool is_process() const noexcept override { return process_; }
  std::size_t state_size() const noexcept override { return state_size_; }
  const char* unit() const noexcept override { return unit_.c_str(); }
  double mean(double dt) const noexcept override { return moment("mean", *mean_, dt); }
  double variance(double dt) const noexcept override { return moment("variance", *variance_, dt); }

  drillsim::Status draw(const drillsim::RandomRequest& r) const noexcept override {
    const std::string who = "Python random input '" + binding_->name + "'";
    DRILLSIM_TRY(drillsim::random_inputs::check_request(who.c_str(), r, state_size_, process_));
    if (r.sample_count == 0) return drillsim::Status::ok();
    // No silent wrong answer: a failed input leaves NaN and a failed status; the run stops and publishes nothing.
    auto fail = [&](const std::string& message) {
      std::fill(r.values, r.values + r.sample_count, std::nan(""));
      return drillsim::Status::invalid(who + ": " + message);
    };
    if (failure_ != nullptr && failure_->failed.load()) return fail("a Python law failed earlier in this run");
    const auto start = std::chrono::steady_clock::now();
    const std::size_t n = r.sample_count;
    std::vector<double> normals(normals_ * n), uniforms(uniforms_ * n);
    for (std::size_t j = 0; j < normals_; ++j)
      drillsim::fill_standard_normals({r.seed, r.stream, r.first_sample, r.step}, n, normals.data() + j * n, j);
    for (std::size_t j = 0; j < uniforms_; ++j)
      for (std::size_t i = 0; i < n; ++i)
        uniforms[j * n + i] = drillsim::uniforms({r.seed, r.stream, r.first_sample + i, r.step}, j)[0];
    LawGil gil;
    try {
      const auto count = static_cast<py::ssize_t>(n);
      py::dict state("time"_a = static_cast<double>(r.step) * r.dt, "step"_a = r.step, "dt"_a = r.dt,
                     "first_sample"_a = r.first_sample, "count"_a = n);
      state["normals"] = py::array_t<double>({static_cast<py::ssize_t>(normals_), count}, normals.data());
      state["uniforms"] = py::array_t<double>({static_cast<py::ssize_t>(uniforms_), count}, uniforms.data());
      if (state_size_ > 0) {
        // A view onto the solver's state buffer (no copy, written in place), alive for this call only: the capsule
        // base keeps numpy from owning or freeing the memory.
        const auto width = static_cast<py::ssize_t>(state_size_), item = static_cast<py::ssize_t>(sizeof(double));
        state["state"] = py::array_t<double>({count, width}, {width * item, item}, r.state, py::capsule(r.state));
      }
      py::object out = (*binding_->kinetic)(state, *parameters_);
      auto array = py::array::ensure(out);
      const char kind = array ? array.dtype().kind() : '?';
      if (!array || (kind != 'f' && kind != 'i' && kind != 'u'))
        throw std::invalid_argument(
            "draw must return real numbers (a float64 array), got " +
            (array ? "dtype " + py::str(array.dtype()).cast<std::string>() : py::repr(out).cast<std::string>()));
      copy_out("values", array, n, r.values);
    } catch (py::error_already_set& error) {
      if (failure_ != nullptr) failure_->record(error.value(), error.what());
      return fail(error.what());
    } catch (const std::exception& error) {
      if (failure_ != nullptr)
        failure_->record(py::module_::import("builtins").attr("ValueError")(who + ": " + error.what()), error.what());
      return fail(error.what());
    }
    ++calls_;
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return drillsim::Status::ok();
  }

 private:
  /// mean(dt) or variance(dt): a number, or the callable's value. NaN when the callable fails (the solvers refuse
  /// a non-finite mean or variance); its exception is then the run's.
  double moment(const char* what, const py::object& value, double dt) const noexcept {
    LawGil gil;
    try {
      if (PyCallable_Check(value.ptr()) == 0) return value.cast<double>();
      return value(dt, *parameters_).cast<double>();
    } catch (py::error_already_set& error) {
      if (failure_ != nullptr) failure_->record(error.value(), error.what());
    } catch (const std::exception& error) {
      if (failure_ != nullptr)
        failure_->record(
            py::module_::import("builtins")
                .attr("ValueError")("Python random input '" + binding_->name + "' " + what + ": " + error.what()),
            error.what());
    }
    return std::nan("");
  }

  std::shared_ptr<Binding> binding_;
  std::shared_ptr<LawFailure> failure_;
  std::shared_ptr<py::object> parameters_, mean_, variance_;
  bool process_ = true;
  std::size_t normals_ = 1, uniforms_ = 0, state_size_ = 0;
  std::string unit_ = {};
  mutable std::uint64_t calls_ = 0;  // guarded by the GIL, as in PythonFrictionLaw
  mutable double seconds_ = 0.0;
};

/// One law a study registers: its name, schema and callable (from drillsim.FrictionLaw).
struct LawSpec {
  std::string kind;  // "friction_law"
  std::string name;
  std::string doc;
  py::object law;  // the Python FrictionLaw object: .kinetic, .schema
};

/// Everything the Python Study hands over for a check or a run.
struct Request {
  std::string builtin;  // the built-in plugin folder, found by __init__.py relative to the package
  std::string file;
  std::optional<std::string> text;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> cases;
};

struct Prepared {
  host::PluginRegistry registry;
  std::vector<host::Override> overrides;
  host::StudyPlan plan;
  std::vector<std::string> warnings;
  std::shared_ptr<LawFailure> failure;  // read by the laws' objects when the run builds them
  std::vector<std::shared_ptr<PythonFrictionLaw::Binding>> bindings;
};

host::StudySource source_of(const Request& r) { return host::StudySource{fs::path(r.file), r.text}; }

/// Keeps every plugin library loaded until the process ends, as Python keeps its own extension modules. Unloading
/// the hdf5 writer unloads the HDF5 C++ library, whose teardown resets the HDF5 state h5py uses in the same
/// process ("can't get property list" on the next h5py read). RTLD_NOLOAD finds the library already opened.
void pin_libraries(const host::PluginRegistry& registry) {
  for (const host::PluginEntry* entry : registry.entries())
    if (entry->library != nullptr) (void)dlopen(entry->path.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}

host::PluginRegistry registry_for(const host::StudySource& source, const std::string& builtin) {
  host::PluginRegistry registry = host::load_registry(source, fs::path(builtin));
  pin_libraries(registry);
  return registry;
}

std::unique_ptr<Prepared> prepare(const Request& r, const std::vector<py::object>& laws) {
  auto prepared = std::make_unique<Prepared>();
  prepared->overrides = host::parse_overrides(r.sets);
  prepared->registry = registry_for(source_of(r), r.builtin);
  for (const py::object& law : laws) {
    auto binding = std::make_shared<PythonFrictionLaw::Binding>();
    binding->name = law.attr("name").cast<std::string>();
    binding->kinetic =
        std::shared_ptr<py::object>(new py::object(law.attr("kinetic")), PythonFrictionLaw::released_with_gil);
    binding->statistics = std::shared_ptr<py::object>(new py::object(law), PythonFrictionLaw::released_with_gil);
    binding->failure = &prepared->failure;
    const auto law_kind = law.attr("kind").cast<std::string>();
    const bool bit_rock = law_kind == "bit_rock_law", random = law_kind == "random_input";
    binding->harmonic = std::shared_ptr<py::object>(
        new py::object(bit_rock ? py::object(law.attr("harmonic")) : py::object(py::none())),
        PythonFrictionLaw::released_with_gil);
    auto description = std::make_shared<drillsim::PluginDescription>();
    for (const py::handle item : law.attr("schema")()) {
      const auto t = item.cast<py::tuple>();  // (name, unit, default, doc): the default's type is the parameter's
      const auto name = t[0].cast<std::string>(), unit = t[1].cast<std::string>(), doc = t[3].cast<std::string>();
      if (py::isinstance<py::str>(t[2]))
        description->parameters.push_back(drillsim::text(name, doc).otherwise(t[2].cast<std::string>()));
      else if (py::isinstance<py::int_>(t[2]) && !py::isinstance<py::bool_>(t[2]))
        description->parameters.push_back(drillsim::integer(name, doc).otherwise(t[2].cast<std::int64_t>()));
      else
        description->parameters.push_back(drillsim::real(name, unit, doc).otherwise(t[2].cast<double>()));
    }
    host::PluginEntry entry;
    if (random)
      description->nature =
          law.attr("process").cast<bool>() ? drillsim::RandomNature::process : drillsim::RandomNature::variable;
    entry.kind = random     ? drillsim::PluginKind::random_input
                 : bit_rock ? drillsim::PluginKind::bit_rock_law
                            : drillsim::PluginKind::friction_law;
    entry.name = binding->name;
    entry.version = "python";
    entry.summary = law.attr("doc").cast<std::string>();
    entry.path = "<python>";
    entry.owned_description = description;
    entry.make = [binding, bit_rock, random](const drillsim::ParameterSet& p,
                                             drillsim::Status& status) -> drillsim::Plugin* {
      try {
        status = drillsim::Status::ok();
        if (random) return new PythonRandomInput(binding, p);
        if (bit_rock) return new PythonBitRockLaw(binding, p);
        return new PythonFrictionLaw(binding, p);
      } catch (const std::exception& error) {
        status = drillsim::Status::invalid(error.what());
      }
      return nullptr;
    };
    prepared->registry.add_in_process(std::move(entry));
    prepared->bindings.push_back(binding);
  }
  prepared->plan = host::load_plan(source_of(r), prepared->registry, prepared->overrides, r.seed, r.cases);
  prepared->warnings = host::check_plan(prepared->plan, prepared->registry);
  return prepared;
}

py::dict check(const Request& r, const std::vector<py::object>& laws) {
  const auto prepared = prepare(r, laws);
  std::size_t points = 0;
  py::list cases;
  for (const auto& c : prepared->plan.cases) {
    points += c.points.size();
    cases.append(c.name);
  }
  return py::dict("study"_a = prepared->plan.name, "cases"_a = cases, "runs"_a = points, "seed"_a = prepared->plan.seed,
                  "warnings"_a = prepared->warnings, "notes"_a = prepared->plan.notes,
                  "strict"_a = prepared->plan.strict, "resolved_toml"_a = prepared->plan.resolved_toml);
}

py::array numpy_copy(const std::vector<double>& values, const std::vector<std::size_t>& shape) {
  std::vector<py::ssize_t> dims(shape.begin(), shape.end());
  if (dims.empty()) dims.push_back(static_cast<py::ssize_t>(values.size()));
  py::array_t<double> array(dims);
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

struct ProgressState {
  std::mutex mutex;
  std::condition_variable wake;
  bool done = false;
  bool changed = false;
  std::string label;
  double fraction = 0.0;
};

py::dict run(const Request& r, const std::vector<py::object>& laws, std::size_t threads, const std::string& out,
             bool force, std::size_t sample_block, bool strict, const py::object& progress) {
  auto prepared = prepare(r, laws);
  std::atomic<bool> stop{false};
  prepared->failure = std::make_shared<LawFailure>();
  prepared->failure->stop = &stop;
  ProgressState state;

  host::RunOptions options;
  options.publish = !out.empty();
  options.output = out.empty() ? fs::path() : fs::path(out);
  options.threads = threads;
  options.quiet = true;  // the Python callback draws the bar
  options.force = force;
  options.strict = strict || prepared->plan.strict;
  options.validation_warnings = prepared->warnings;
  options.sample_block = sample_block;
  options.stop = &stop;
  options.overrides = r.sets;
  options.cases = r.cases;
  options.seed_override = r.seed;
  options.command_line = "python: drillsim.Study(" + r.file + ").run()";
  options.on_progress = [&state](const std::string& label, double fraction) {
    std::lock_guard lock(state.mutex);
    state.label = label;
    state.fraction = fraction;
    state.changed = true;
  };

  host::RunOutcome outcome;
  std::exception_ptr failure;
  std::optional<py::error_already_set> interrupt;
  {
    // Joined on every way out of this block (an exception too): a joinable std::thread's destructor aborts.
    // Leaving early (an interrupt, an exception) stops the run first, so the join does not wait for its end.
    struct Joiner {
      std::atomic<bool>& stop;
      std::thread thread;
      ~Joiner() {
        if (!thread.joinable()) return;
        stop.store(true);
        py::gil_scoped_release release;
        thread.join();
      }
    } joiner{stop, {}};
    std::thread& worker = joiner.thread;
    worker = std::thread([&] {
      try {
        outcome = host::run_study(prepared->plan, prepared->registry, options);
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard lock(state.mutex);
      state.done = true;
      state.wake.notify_all();
    });
    for (;;) {
      std::string label;
      double fraction = 0.0;
      bool changed = false, done = false;
      {
        py::gil_scoped_release release;
        std::unique_lock lock(state.mutex);
        state.wake.wait_for(lock, std::chrono::milliseconds(100), [&] { return state.done; });
        done = state.done;
        changed = std::exchange(state.changed, false);
        label = state.label;
        fraction = state.fraction;
      }
      if (done) break;
      if (PyErr_CheckSignals() != 0) {  // Ctrl-C: KeyboardInterrupt is set; stop the run, then raise it
        interrupt.emplace();
        stop.store(true);
        break;
      }
      if (changed && !progress.is_none()) {
        try {
          progress(label, fraction);
        } catch (py::error_already_set& error) {  // a progress callback that raises stops the run the same way
          interrupt.emplace(std::move(error));
          stop.store(true);
          break;
        }
      }
    }
  }
  if (interrupt) {
    interrupt->restore();
    throw py::error_already_set();
  }
  if (prepared->failure->failed) {
    py::object exception = prepared->failure->exception;
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(exception.ptr())), exception.ptr());
    throw py::error_already_set();
  }
  if (failure) std::rethrow_exception(failure);
  if (!progress.is_none()) progress("done", 1.0);

  py::list tables;
  for (const auto& t : outcome.store.tables) {
    py::list columns;
    for (const auto& c : t.columns) columns.append(py::make_tuple(c.name, c.unit, numpy_copy(c.values, {})));
    tables.append(py::dict("name"_a = t.name, "doc"_a = t.doc, "columns"_a = columns));
  }
  py::list arrays;
  for (const auto& a : outcome.store.arrays)
    arrays.append(py::dict("name"_a = a.name, "unit"_a = a.unit, "doc"_a = a.doc,
                           "data"_a = numpy_copy(a.data, a.shape), "dimensions"_a = a.dimension_names,
                           "attributes"_a = a.attributes));
  return py::dict("summary_json"_a = outcome.summary_json, "tables"_a = tables, "arrays"_a = arrays,
                  "folder"_a = outcome.directory.empty() ? py::object(py::none()) : py::str(outcome.directory.string()),
                  "files"_a = outcome.files, "warnings"_a = outcome.warnings, "seed"_a = prepared->plan.seed);
}

std::string catalogue(const std::string& builtin, const std::string& config, const std::string& name,
                      const std::string& kind) {
  const auto registry = registry_for({fs::path(config)}, builtin);
  std::optional<drillsim::PluginKind> k;
  if (!kind.empty()) k = host::parse_kind(kind);
  return host::plugin_catalogue_json(registry, name, k);
}

py::list issue_list(const host::ConfigError& error) {
  py::list issues;
  for (const auto& i : error.issues())
    issues.append(py::dict("file"_a = i.file, "line"_a = i.line, "column"_a = i.column, "table"_a = i.table,
                           "key"_a = i.key, "message"_a = i.message, "text"_a = i.format()));
  return issues;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "drillsim's C++ core; use the package `drillsim`, which wraps it.";
  py::class_<Request>(m, "_Request")
      .def(py::init<>())
      .def_readwrite("builtin", &Request::builtin)
      .def_readwrite("file", &Request::file)
      .def_readwrite("text", &Request::text)
      .def_readwrite("sets", &Request::sets)
      .def_readwrite("seed", &Request::seed)
      .def_readwrite("cases", &Request::cases);
  m.def("check", &check, "Loads and validates a study (as `drillsim check`); returns what it found.", "request"_a,
        "laws"_a);
  m.def("run", &run, "Runs a study (as `drillsim run`) and returns its results in memory.", "request"_a, "laws"_a,
        "threads"_a, "out"_a, "force"_a, "sample_block"_a, "strict"_a, "progress"_a);
  m.def("catalogue_json", &catalogue, "The plugin catalogue as `drillsim plugins --json` prints it.", "builtin"_a,
        "config"_a, "name"_a, "kind"_a);
  m.attr("version") = std::string(drillsim::build::version);
  m.attr("git_revision") = std::string(drillsim::build::git_revision);

  // The host's errors become the package's exception classes (python/drillsim/_errors.py), which carry every
  // issue's file, line, column, table, key and message.
  py::register_exception_translator([](std::exception_ptr pointer) {
    try {
      if (pointer) std::rethrow_exception(pointer);
    } catch (const host::ConfigError& error) {
      py::object type = py::module_::import("drillsim._errors").attr("ConfigError");
      py::object value = type(std::string(error.what()), issue_list(error));
      PyErr_SetObject(type.ptr(), value.ptr());
    } catch (const host::PluginError& error) {
      py::object type = py::module_::import("drillsim._errors").attr("PluginError");
      PyErr_SetObject(type.ptr(), type(std::string(error.what())).ptr());
    } catch (const host::RunError& error) {
      py::object type = py::module_::import("drillsim._errors").attr("RunError");
      PyErr_SetObject(type.ptr(), type(std::string(error.what())).ptr());
    }
  });
}
