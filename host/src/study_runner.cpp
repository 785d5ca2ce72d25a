#include "study_runner.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "bulk_buffer.hpp"
#include "checkpoint.hpp"
#include "comparison.hpp"
#include "display_units.hpp"
#include "drillsim/build_info.hpp"
#include "drillsim/post_processor.hpp"
#include "drillsim/random.hpp"
#include "drillsim/solver.hpp"
#include "json_writer.hpp"
#include "mpi_layer.hpp"
#include "point_result.hpp"
#include "progress_bar.hpp"
#include "report_html.hpp"
#include "resume_manifest.hpp"
#include "sweep_outputs.hpp"
#include "thread_pool.hpp"

namespace drillsim::host {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// The stop request's cause as a user reads it: a batch system's SIGTERM is not a Ctrl-C.
std::string signal_name(const std::atomic<int>* stop_signal) {
  const int number = stop_signal != nullptr ? stop_signal->load() : 0;
  if (number == SIGTERM) return "SIGTERM";
  if (number == SIGINT) return "SIGINT, Ctrl-C";
  return "stop requested";
}

std::string utc_timestamp(std::time_t t, const char* format) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof buffer, format, &tm);
  return buffer;
}

/// Collects what one (case, sweep point) produces. Solvers may publish from worker threads.
class PointSink final : public ResultSink {
 public:
  void scalar(const std::string& name, double value) override {
    std::lock_guard lock(mutex_);
    for (auto& entry : scalars)
      if (entry.first == name) {
        entry.second = value;
        return;
      }
    scalars.emplace_back(name, value);
  }
  void table(Table t) override {
    std::lock_guard lock(mutex_);
    tables.push_back(std::move(t));
  }
  void array(Array a) override {
    std::lock_guard lock(mutex_);
    arrays.push_back(std::move(a));
  }
  void plot(Plot p) override {
    std::lock_guard lock(mutex_);
    plots.push_back(std::move(p));
  }
  void samples(SampleSet s) override {
    std::lock_guard lock(mutex_);
    sets.push_back(std::move(s));
  }

  std::vector<std::pair<std::string, double>> scalars;
  std::vector<Table> tables;
  std::vector<Array> arrays;
  std::vector<Plot> plots;
  std::vector<SampleSet> sets;

 private:
  std::mutex mutex_;
};

struct Component {
  const ComponentConfig* config;
  std::shared_ptr<Plugin> object;
};

class Context final : public StudyContext {
 public:
  Context(const ResolvedStudy& study, std::vector<Component> components, std::uint64_t seed, ThreadPool& pool,
          ProgressBar& progress, const RunOptions& options, const std::string& case_name, const std::string& label,
          const MpiLayer& mpi, CheckpointStore* checkpoint, CheckpointKey key)
      : study_(study),
        components_(std::move(components)),
        seed_(seed),
        pool_(pool),
        progress_(progress),
        options_(options),
        case_name_(case_name),
        label_(label),
        mpi_(mpi),
        checkpoint_(checkpoint),
        key_(key) {}

  const ParameterSet& parameters() const noexcept override { return study_.solver.parameters; }

  Plugin* component(const std::string& role) const noexcept override {
    for (const auto& c : components_)
      if (c.config->table == role) return c.object.get();
    return nullptr;
  }

  std::vector<std::pair<std::string, Plugin*>> components(const std::string& role) const override {
    std::vector<std::pair<std::string, Plugin*>> out;
    for (const auto& c : components_)
      if (c.config->role == role && c.config->table.size() > role.size())
        out.emplace_back(c.config->table.substr(role.size() + 1), c.object.get());
    return out;
  }

  std::uint64_t stream(const std::string& role) const noexcept override { return stream_id(role.c_str()); }
  std::uint64_t seed() const noexcept override { return seed_; }
  std::size_t threads() const noexcept override { return pool_.size(); }
  const std::string& case_name() const noexcept override { return case_name_; }

  Status map_samples(std::uint64_t sample_count, std::size_t values_per_sample, const SampleKernel& kernel,
                     std::vector<double>& out) override {
    const auto call_start = std::chrono::steady_clock::now();
    struct Clocked {  // the call's wall time, merge included, for run.json's sample rate
      Context& context;
      std::chrono::steady_clock::time_point start;
      std::uint64_t samples;
      ~Clocked() {
        context.sampling_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        context.samples_drawn += samples;
      }
    } clocked{*this, call_start, sample_count};
    // The buffer's size is a product of two counts: refuse one that wraps rather than allocate a wrong size.
    if (values_per_sample != 0 && sample_count > std::numeric_limits<std::size_t>::max() / 8 / values_per_sample)
      return Status::failure("map_samples: " + std::to_string(sample_count) + " samples x " +
                             std::to_string(values_per_sample) + " values do not fit in memory's address range");
    reserve_bulk(out, static_cast<std::size_t>(sample_count) * values_per_sample);
    out.assign(static_cast<std::size_t>(sample_count) * values_per_sample, 0.0);
    const std::size_t block = options_.sample_block;
    const std::size_t blocks = static_cast<std::size_t>((sample_count + block - 1) / block);
    CheckpointKey key = key_;
    key.call_index = calls_++;
    std::vector<bool> done(blocks, false);
    if (checkpoint_ != nullptr) {
      done = checkpoint_->load(key, sample_count, values_per_sample, block, out);
      // Every rank must see the same finished blocks before any rank appends new ones.
      (void)mpi_.any(false);
    }
    std::vector<std::size_t> remaining;
    for (std::size_t b = 0; b < blocks; ++b)
      if (!done[b]) remaining.push_back(b);
    // The remaining blocks are claimed one at a time by the threads of every rank from one shared counter. Each
    // sample's values depend only on its index, so who computes a block never changes a single bit.
    std::mutex mutex;  // guards the error and the list of blocks filled here
    std::size_t first_error_block = blocks;
    Status first_error;
    std::vector<std::size_t> filled;
    {
      SharedCounter counter(mpi_, remaining.size());
      pool_.run(pool_.size(), [&](std::size_t) {
        for (std::size_t i = counter.claim(); i < remaining.size() && !stop_requested(); i = counter.claim()) {
          const std::size_t b = remaining[i];
          {
            std::lock_guard lock(mutex);
            if (first_error_block < b) continue;
          }
          const std::uint64_t first = static_cast<std::uint64_t>(b) * block;
          const std::size_t count = static_cast<std::size_t>(std::min<std::uint64_t>(block, sample_count - first));
          Status status;
          try {
            status = kernel(first, count, out.data() + first * values_per_sample);
            if (status && checkpoint_ != nullptr)
              checkpoint_->add(key, b, first, count, values_per_sample, out.data() + first * values_per_sample);
          } catch (const std::exception& error) {
            status = Status::failure(std::string("exception in sample kernel: ") + error.what());
          }
          {
            std::lock_guard lock(mutex);
            if (status) {
              filled.push_back(b);
            } else if (b < first_error_block) {
              first_error_block = b;
              first_error = status;
            }
          }
          // Claims run in order over all ranks, so the claimed index is the run's progress.
          progress(label_, static_cast<double>(i + 1) / static_cast<double>(remaining.size()));
        }
      });
    }
    if (checkpoint_ != nullptr) {
      try {
        checkpoint_->flush();
      } catch (const std::exception& error) {
        if (first_error) first_error = Status::failure(error.what());
      }
    }
    // All ranks learn whether any failed or stopped, so none waits forever in the merge.
    const bool failed_here = !first_error || stop_requested();
    if (mpi_.any(failed_here)) {
      if (!first_error) return first_error;
      if (stop_requested())
        return Status::error(StatusCode::cancelled, "interrupted (" + signal_name(options_.stop_signal) + ")");
      return Status::failure("another MPI rank failed (its message is on its standard error)");
    }
    return mpi_.gather_blocks(out, filled, block * values_per_sample);
  }

  void parallel_for(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) override {
    if (count == 0) return;
    const std::size_t chunks = std::min(count, pool_.size() * 8);
    pool_.run(chunks, [&](std::size_t c) { body(c * count / chunks, (c + 1) * count / chunks); });
  }

  ResultSink& results() noexcept override { return sink; }
  void progress(const std::string& stage, double fraction) noexcept override {
    progress_.update(label_ == stage ? stage : label_ + " " + stage, fraction);
  }
  bool stop_requested() const noexcept override { return options_.stop != nullptr && options_.stop->load(); }
  void warn(const std::string& message) override {
    std::lock_guard lock(warn_mutex_);
    warnings.push_back(label_ + ": " + message);  // the case, and the sweep point if any
  }

  PointSink sink;
  std::vector<std::string> warnings;
  double sampling_seconds = 0.0;  // wall time inside map_samples, merges across ranks included
  std::uint64_t samples_drawn = 0;

 private:
  const ResolvedStudy& study_;
  std::vector<Component> components_;
  std::uint64_t seed_;
  ThreadPool& pool_;
  ProgressBar& progress_;
  const RunOptions& options_;
  std::string case_name_, label_;
  const MpiLayer& mpi_;
  CheckpointStore* checkpoint_;
  CheckpointKey key_;
  std::size_t calls_ = 0;
  std::mutex warn_mutex_;
};

std::string prefixed(const std::string& prefix, const std::string& name) { return prefix + name; }

Json plugin_record(const PluginEntry& entry) {
  Json j = Json::object();
  j["name"] = entry.name;
  j["kind"] = to_string(entry.kind);
  j["version"] = entry.version;
  j["path"] = entry.path.string();
  return j;
}

/// Appends `point` rows to the sweep's copy of table `t`, with the swept values as leading columns.
void append_sweep_rows(std::vector<Table>& tables, const Table& t, const SweepPoint& point) {
  const std::size_t rows = t.columns.empty() ? 0 : t.columns.front().values.size();
  Table* target = nullptr;
  for (auto& existing : tables)
    if (existing.name == t.name) target = &existing;
  if (target == nullptr) {
    Table fresh;
    fresh.name = t.name;
    fresh.doc = t.doc;
    for (const auto& [path, value] : point.numeric) fresh.columns.push_back({path, swept_unit(point.study, path), {}});
    for (const auto& column : t.columns) fresh.columns.push_back({column.name, column.unit, {}});
    tables.push_back(std::move(fresh));
    target = &tables.back();
  }
  std::size_t c = 0;
  for (const auto& [path, value] : point.numeric) {
    auto& values = target->columns[c++].values;
    values.insert(values.end(), rows, value);
  }
  for (const auto& column : t.columns) {
    if (c >= target->columns.size()) break;
    auto& values = target->columns[c++].values;
    values.insert(values.end(), column.values.begin(), column.values.end());
  }
}

RunOutcome run_checked(const StudyPlan& plan, const PluginRegistry& registry, const RunOptions& options,
                       ResultsFolder& folder) {
  const MpiLayer serial;
  const MpiLayer& mpi = options.mpi != nullptr ? *options.mpi : serial;
  const auto wall_start = Clock::now();
  const std::time_t start_time = std::time(nullptr);
  RunOutcome outcome;
  outcome.warnings = options.validation_warnings;
  outcome.directory = folder.final_dir();
  const fs::path partial = folder.partial();
  if (options.resume) {
    std::ifstream stored(partial / "checkpoint" / "config.resolved.toml");
    std::stringstream text;
    text << stored.rdbuf();
    if (!stored) throw std::invalid_argument("nothing to resume: '" + partial.string() + "' holds no checkpoint");
    if (text.str() != plan.resolved_toml)
      throw std::invalid_argument("cannot resume '" + partial.string() +
                                  "': the config (or a plugin's defaults) "
                                  "changed since the run was interrupted; its checkpoints belong to '" +
                                  (partial / "checkpoint" / "config.resolved.toml").string() + "'");
    if (mpi.is_root()) folder.adopt();
  } else if (!options.publish) {
    if (options.checkpoint_every > 0)
      throw std::invalid_argument("a run in memory writes no folder, so it cannot keep checkpoints");
  } else if (mpi.is_root()) {
    folder.create(options.force, plan.config_file);
    if (options.checkpoint_every > 0) write_resume_manifest(partial, plan, options);
  }
  // No rank may look for (or write) checkpoints before rank 0 has prepared the folder.
  if (mpi.size() > 1) (void)mpi.any(false);

  const std::size_t threads =
      options.threads > 0 ? options.threads : std::max<std::size_t>(1, std::thread::hardware_concurrency());
  ThreadPool pool(threads);
  ProgressBar progress(!options.quiet && mpi.is_root(), options.on_progress);

  Json summary = Json::object();
  Json stages = Json::object();
  ResultStore store;
  std::map<std::string, const PluginEntry*> used;
  std::vector<std::string> notes = plan.notes;

  // Every plugin the plan uses is recorded in run.json, whichever rank ran it.
  for (const CasePlan& case_plan : plan.cases)
    for (const SweepPoint& point : case_plan.points) {
      used[point.study.solver.plugin->path.string()] = point.study.solver.plugin;
      for (const auto& c : point.study.components) used[c.plugin->path.string()] = c.plugin;
      for (const auto& c : point.study.post) used[c.plugin->path.string()] = c.plugin;
    }

  const bool split_points = plan.has_sweep && mpi.size() > 1;
  std::size_t points_before = 0;
  std::unique_ptr<CheckpointStore> checkpoint;
  if (options.checkpoint_every > 0 || options.resume) {
    std::vector<std::pair<std::string, std::string>> plugin_versions;
    for (const auto& [path, entry] : used) plugin_versions.emplace_back(entry->name, entry->version);
    std::sort(plugin_versions.begin(), plugin_versions.end());  // not by path: a reinstalled plugin is the same
    checkpoint = std::make_unique<CheckpointStore>(
        partial / "checkpoint", mpi.rank(), options.checkpoint_every,
        study_fingerprint(plan.resolved_toml, plan.seed, options.sample_block, plugin_versions));
  }

  // Runs one (case, sweep point): the solver, then the analysis post-processors on its sample sets.
  std::map<std::string, std::pair<double, std::uint64_t>> sampling;  // case: Monte Carlo wall time, samples
  auto run_point = [&](std::size_t case_index, const CasePlan& case_plan, std::size_t p, const MpiLayer& point_mpi) {
    const SweepPoint& point = case_plan.points[p];
    const ResolvedStudy& study = point.study;
    std::vector<Component> components;
    std::shared_ptr<Plugin> solver_object;
    std::vector<std::shared_ptr<Plugin>> post_objects;
    try {
      if (options.validated != nullptr) solver_object = options.validated->take(case_index, p);
      if (solver_object == nullptr) solver_object = registry.create(*study.solver.plugin, study.solver.parameters);
      for (const auto& c : study.components) components.push_back({&c, registry.create(*c.plugin, c.parameters)});
      for (const auto& c : study.post) post_objects.push_back(registry.create(*c.plugin, c.parameters));
    } catch (const PluginError& error) {
      throw RunError("case '" + case_plan.name + "': " + error.what());
    }
    std::string label = case_plan.name;
    if (plan.has_sweep) label += " point " + std::to_string(p + 1) + "/" + std::to_string(case_plan.points.size());
    Context context(study, std::move(components), plan.seed, pool, progress, options, case_plan.name, label, point_mpi,
                    checkpoint.get(), CheckpointKey{case_index, p, 0});
    auto* solver = dynamic_cast<Solver*>(solver_object.get());
    const Status status = solver->run(context);
    if (context.samples_drawn > 0) {
      auto& [seconds, samples] = sampling[case_plan.name];
      seconds += context.sampling_seconds;
      samples += context.samples_drawn;
    }
    if (!status) {
      progress.finish();
      if (status.code() == StatusCode::cancelled) throw RunError(status.message());
      throw RunError("case '" + case_plan.name + "'" +
                     (plan.has_sweep ? " sweep point " + std::to_string(p + 1) : std::string()) + ": solver '" +
                     study.solver.plugin->name + "' failed: " + status.message());
    }
    for (std::size_t i = 0; i < post_objects.size(); ++i) {
      auto* post = dynamic_cast<PostProcessor*>(post_objects[i].get());
      const Status s = post->analyse(context.sink.sets, context.sink);
      if (!s)
        throw RunError("case '" + case_plan.name + "': post-processor '" + study.post[i].table +
                       "' failed: " + s.message());
    }
    PointResult result;
    result.scalars = std::move(context.sink.scalars);
    result.tables = std::move(context.sink.tables);
    result.arrays = std::move(context.sink.arrays);
    result.had_plots = !context.sink.plots.empty();
    result.plots = std::move(context.sink.plots);
    result.warnings = std::move(context.warnings);
    return result;
  };

  for (std::size_t case_index = 0; case_index < plan.cases.size(); ++case_index) {
    const CasePlan& case_plan = plan.cases[case_index];
    const std::string prefix = plan.has_cases ? case_plan.name + "/" : "";
    Json& case_summary = summary[case_plan.name];
    if (!case_summary.is_object()) case_summary = Json::object();
    Json sweep_rows = Json::array();
    std::vector<std::string> sweep_scalar_names;
    std::vector<std::vector<std::pair<std::string, double>>> sweep_scalars;
    std::vector<Table> sweep_tables;
    const auto case_start = Clock::now();

    // Sweep points on several ranks: each rank runs its points alone, rank 0 collects them in point order.
    std::vector<PointResult> results(case_plan.points.size());
    std::string encoded_here;
    for (std::size_t p = 0; p < case_plan.points.size(); ++p) {
      const std::size_t global_point = points_before + p;
      if (split_points && global_point % mpi.size() != mpi.rank()) continue;
      PointResult result;
      try {
        result = run_point(case_index, case_plan, p, split_points ? serial : mpi);
      } catch (const RunError& error) {
        if (!split_points) throw;
        result.error = error.what();
      }
      if (split_points) {
        const std::string bytes = encode(result);
        const std::uint64_t header[2] = {p, bytes.size()};
        encoded_here.append(reinterpret_cast<const char*>(header), sizeof header);
        encoded_here += bytes;
      } else {
        results[p] = std::move(result);
      }
    }
    points_before += case_plan.points.size();
    if (split_points) {
      std::string first_error;
      for (const std::string& from_rank : mpi.gather_to_root(encoded_here)) {
        std::size_t at = 0;
        while (at + 16 <= from_rank.size()) {
          std::uint64_t header[2];
          std::memcpy(header, from_rank.data() + at, sizeof header);
          at += 16;
          results[header[0]] = decode(std::string_view(from_rank).substr(at, header[1]));
          at += header[1];
        }
      }
      for (const auto& r : results)
        if (first_error.empty() && !r.error.empty()) first_error = r.error;
      if (!mpi.is_root()) encoded_here.clear();
      if (mpi.any(!first_error.empty())) {
        progress.finish();
        throw RunError(first_error.empty() ? "another MPI rank failed (its message is on rank 0's standard error)"
                                           : first_error);
      }
      if (!mpi.is_root()) continue;  // rank 0 alone assembles and writes
    }

    for (std::size_t p = 0; p < case_plan.points.size(); ++p) {
      const SweepPoint& point = case_plan.points[p];
      PointResult& context = results[p];
      for (auto& w : context.warnings) outcome.warnings.push_back(w);
      if (!plan.has_sweep) {
        for (const auto& [name, value] : context.scalars) case_summary.set_path(name, value);
        for (auto& t : context.tables) {
          t.name = prefixed(prefix, t.name);
          store.tables.push_back(std::move(t));
        }
        for (auto& a : context.arrays) {
          a.name = prefixed(prefix, a.name);
          store.arrays.push_back(std::move(a));
        }
        for (auto& plot : context.plots) {
          plot.name = prefixed(prefix, plot.name);
          for (auto& s : plot.series) s.table = prefixed(prefix, s.table);
          if (!plot.map_array.empty()) plot.map_array = prefixed(prefix, plot.map_array);
          if (!plot.x_array.empty()) plot.x_array = prefixed(prefix, plot.x_array);
          if (!plot.y_array.empty()) plot.y_array = prefixed(prefix, plot.y_array);
          store.plots.push_back(std::move(plot));
        }
      } else {
        Json row = Json::object();
        for (const auto& [path, value] : point.numeric) row[path] = value;
        for (const auto& [path, value] : point.labels) row[path] = value;
        Json quantities = Json::object();
        for (const auto& [name, value] : context.scalars) {
          quantities.set_path(name, value);
          if (std::find(sweep_scalar_names.begin(), sweep_scalar_names.end(), name) == sweep_scalar_names.end())
            sweep_scalar_names.push_back(name);
        }
        row["results"] = quantities;
        sweep_rows.push_back(row);
        sweep_scalars.push_back(context.scalars);
        for (const auto& t : context.tables) append_sweep_rows(sweep_tables, t, point);
        for (auto& a : context.arrays) {
          a.name = prefix + sweep_point_name(p) + "/" + a.name;
          for (const auto& [path, value] : point.numeric) a.attributes.emplace_back(path, shortest_number(value));
          store.arrays.push_back(std::move(a));
        }
        if (context.had_plots && p == 0)
          notes.push_back("case " + case_plan.name +
                          ": the per-point plots of a sweep are not drawn; the sweep's "
                          "own plots (every scalar against the swept values) are");
      }
    }
    stages[case_plan.name] = std::chrono::duration<double>(Clock::now() - case_start).count();

    if (plan.has_sweep) {
      case_summary["sweep"] = sweep_rows;
      add_sweep_outputs(case_plan, prefix, sweep_scalar_names, sweep_scalars, store);
      for (auto& t : sweep_tables) {
        t.name = prefix + t.name;
        store.tables.push_back(std::move(t));
      }
    }
  }
  progress.finish();
  if (checkpoint != nullptr)
    for (const auto& w : checkpoint->warnings()) outcome.warnings.push_back(w);

  if (!mpi.is_root()) return outcome;     // rank 0 alone writes the results folder
  add_case_map_comparisons(plan, store);  // cases over a two-range sweep: one colour scale, difference maps

  for (const auto& name : plan.skipped_comparisons)
    notes.push_back("comparison " + name + " not made: --case left out one of its cases");
  if (!plan.comparisons.empty()) {
    Json& all = summary["comparisons"];
    all = Json::object();
    for (const auto& comparison : plan.comparisons) {
      Json& target = all[comparison.name];
      target = Json::object();
      compare_cases(comparison, store, target);
    }
  }

  // --strict: a warning means a method outside its validity, so nothing that looks like a result is published.
  if (options.strict && !outcome.warnings.empty()) {
    std::string list;
    for (const auto& w : outcome.warnings) list += "\n  " + w;
    throw RunError("--strict: " + std::to_string(outcome.warnings.size()) + " warning" +
                   (outcome.warnings.size() == 1 ? "" : "s") + ", no results published:" + list);
  }

  // A signal that came after the last block (or during a solver that does not poll it) still stops the run: a
  // results folder is published only complete, and only if nobody asked the run to stop.
  auto stop_if_requested = [&] {
    if (options.stop != nullptr && options.stop->load())
      throw RunError("interrupted (" + signal_name(options.stop_signal) +
                     ") while writing the results; nothing was published");
  };
  if (!options.publish) {
    stop_if_requested();
    outcome.directory.clear();
    outcome.summary_json = summary.dump();
    outcome.store = std::move(store);
    return outcome;
  }
  const auto write_start = Clock::now();
  const ResolvedStudy& first_study = plan.cases.front().points.front().study;
  // [study] units = "field": the CSVs and plots show field units; results.h5 (the archive, read by programs) and
  // summary.json's keys stay SI, and summary.json gains the "display" block (docs/units.md).
  const ResultStore display_store = plan.units == "si" ? ResultStore{} : to_display_units(store, plan.units);
  if (plan.units != "si") summary["display"] = display_block(summary, plan.units);
  for (const auto& writer_config : first_study.writers) {
    stop_if_requested();
    std::shared_ptr<Plugin> object;
    try {
      object = registry.create(*writer_config.plugin, writer_config.parameters);
    } catch (const PluginError& error) {
      throw RunError(error.what());
    }
    used[writer_config.plugin->path.string()] = writer_config.plugin;
    WriteReport report;
    const bool shows_units = plan.units != "si" && writer_config.plugin->name != "hdf5";
    const Status s = dynamic_cast<PostProcessor*>(object.get())
                         ->write(shows_units ? display_store : store, partial.string(), report);
    if (!s) throw RunError("writer '" + writer_config.plugin->name + "' failed: " + s.message());
    outcome.files.insert(outcome.files.end(), report.files.begin(), report.files.end());
    outcome.warnings.insert(outcome.warnings.end(), report.warnings.begin(), report.warnings.end());
  }
  stages["write"] = std::chrono::duration<double>(Clock::now() - write_start).count();

  auto write_text = [&](const std::string& name, const std::string& text) {
    std::ofstream file(partial / name);
    file << text;
    if (!file) throw RunError("cannot write '" + (partial / name).string() + "'");
    outcome.files.push_back(name);
  };
  write_text("config.resolved.toml", plan.resolved_toml);
  outcome.summary_json = summary.dump();
  write_text("summary.json", outcome.summary_json);

  Json run = Json::object();
  run["drillsim_version"] = build::version;
  run["git_revision"] = build::git_revision;
  run["build_type"] = build::build_type;
  run["mpi"] = mpi.available() ? Json(true) : Json(false);
  run["mpi_ranks"] = static_cast<unsigned long>(mpi.size());
  run["study"] = plan.name;
  run["description"] = plan.description;
  run["config_file"] = fs::absolute(plan.config_file).string();
  run["command_line"] = options.command_line;
  run["seed"] = static_cast<unsigned long long>(plan.seed);
  run["threads"] = static_cast<unsigned long>(threads);
  run["sample_block"] = static_cast<unsigned long>(options.sample_block);
  Json plugins = Json::array();
  for (const auto& [path, entry] : used) plugins.push_back(plugin_record(*entry));
  run["plugins"] = plugins;
  run["start_time_utc"] = utc_timestamp(start_time, "%Y-%m-%dT%H:%M:%SZ");
  run["end_time_utc"] = utc_timestamp(std::time(nullptr), "%Y-%m-%dT%H:%M:%SZ");
  run["wall_time_s"] = std::chrono::duration<double>(Clock::now() - wall_start).count();
  Json stage_times = Json::object();
  for (const auto& [name, seconds] : options.prior_stages) stage_times[name] = seconds;
  stage_times["cases_s"] = stages;
  run["stage_wall_time_s"] = stage_times;
  // The sample rate of each case's Monte Carlo (map_samples calls, merges included; with sweep points split over
  // ranks, rank 0's own points), the figure the thread and rank scaling are judged by (docs/performance.md).
  Json monte_carlo = Json::object();
  for (const auto& [name, record] : sampling) {
    Json entry = Json::object();
    entry["samples"] = static_cast<unsigned long long>(record.second);
    entry["wall_time_s"] = record.first;
    entry["samples_per_s"] = record.first > 0.0 ? static_cast<double>(record.second) / record.first : 0.0;
    monte_carlo[name] = entry;
  }
  run["monte_carlo"] = monte_carlo;
  Json warnings = Json::array();
  for (const auto& w : outcome.warnings) warnings.push_back(w);
  run["warnings"] = warnings;
  Json note_list = Json::array();
  for (const auto& n : notes) note_list.push_back(n);
  run["notes"] = note_list;
  write_text("run.json", run.dump());
  document_results_folder(partial, plan, summary, run, outcome.files);  // results.h5's metadata, report.html

  // Publish: the folder appears under its final name only now, complete, and without the checkpoints.
  stop_if_requested();
  checkpoint.reset();
  folder.publish(options.force, plan.config_file);
  outcome.store = std::move(store);
  return outcome;
}

}  // namespace

RunOutcome run_study(const StudyPlan& plan, const PluginRegistry& registry, const RunOptions& options) {
  RunOptions named = options;
  if (named.output.empty()) named.output = default_output_directory(plan.name, OutputStamp::now());
  ResultsFolder folder(named.output);
  try {
    return run_checked(plan, registry, named, folder);
  } catch (const RunError& error) {
    if (!folder.discard()) throw;
    throw RunError(std::string(error.what()) +
                   "\nthe finished samples are checkpointed: continue with `drillsim run --resume " +
                   folder.partial().string() + "`");
  } catch (...) {
    (void)folder.discard();
    throw;
  }
}

}  // namespace drillsim::host
