// Post-processor `gnuplot`: renders every Plot of the result store into <results>/plots/<name>.png and .svg.
//
// Each plot becomes a script and data files in a private temporary folder (removed afterwards). The scripts run in
// batches, one gnuplot process per batch and as many batches at once as the machine has cores: starting gnuplot
// costs ~45 ms, rendering a plot into PNG and SVG ~25 ms, so one process per plot spent most of its time starting
// (the 2,100 plots of the sweep configs). Each script in a batch starts from `reset session`, so no setting leaks
// from one plot into the next, and a marker printed before it splits the batch's log into per-plot warnings.
// Files are committed and reported in plot order: a successful write gives the files and warnings, in the order,
// of a one-at-a-time loop. PNG uses the cairo terminal
// when this gnuplot has it, else libgd's png. Series styles: line, points, steps, boxes, and band (grey filledcurves
// between y and y_high, drawn behind everything else: "all samples as a grey band", seed Fig 6.7a). A density map
// renders with `with image` on a uniform grid, else as one filled box per cell. Text is printed verbatim (noenhanced),
// so names with '_' are not turned into subscripts.
//
// Without gnuplot on PATH nothing is written and the report carries exactly one warning,
// "gnuplot not found on PATH: N plots skipped (data is in the CSV/HDF5 files)".
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <drillsim/files.hpp>
#include <drillsim/sdk.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "gnuplot_script.hpp"

namespace {

namespace fs = std::filesystem;

/// The first executable regular file named `program` in $PATH (an empty entry means the current folder).
std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::string entries = path;
  std::size_t start = 0;
  while (start <= entries.size()) {
    std::size_t end = entries.find(':', start);
    if (end == std::string::npos) end = entries.size();
    std::string folder = entries.substr(start, end - start);
    if (folder.empty()) folder = ".";
    const fs::path candidate = fs::path(folder) / program;
    std::error_code error;
    if (fs::is_regular_file(candidate, error) && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return {};
}

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool exited_cleanly(int status) { return status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0; }

/// Starts `program argument` with standard output and error going to `log`; the child's pid, or -1 with `error` set.
/// posix_spawn rather than std::system: several run at once, and nothing here touches the process's signal state.
pid_t spawn_logged(const std::string& program, const std::string& argument, const fs::path& log, std::string& error) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string program_text = program, argument_text = argument;
  char* arguments[] = {program_text.data(), argument_text.data(), nullptr};
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, program.c_str(), &actions, nullptr, arguments, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    error = "cannot start '" + program + "': " + std::strerror(rc);
    return -1;
  }
  return pid;
}

/// The child's wait status (as std::system returns it), or -1 when it cannot be waited for.
int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) == -1) {
    if (errno != EINTR) return -1;
  }
  return status;
}

/// A private folder under the system temporary directory, removed with everything in it on exit.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "drillsim-gnuplot-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a temporary folder from '" + pattern + "'");
    }
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

class GnuplotWriter final : public drillsim::PostProcessor {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::texts("formats", "image formats to write, each 'png' or 'svg'")
            .otherwise(std::vector<std::string>{"png", "svg"}),
        drillsim::integer("width", "image width in pixels").within(200, 10000).otherwise(std::int64_t{1200}),
        drillsim::integer("height", "image height in pixels").within(200, 10000).otherwise(std::int64_t{800}),
    };
  }

  explicit GnuplotWriter(const drillsim::ParameterSet& p) : formats_(p.texts("formats")) {
    if (formats_.empty()) throw std::invalid_argument("gnuplot: 'formats' must list at least one of png, svg, got []");
    std::set<std::string> seen;
    for (const std::string& format : formats_) {
      if (format != "png" && format != "svg") {
        throw std::invalid_argument("gnuplot: every entry of 'formats' must be one of: png, svg, got '" + format + "'");
      }
      if (!seen.insert(format).second) throw std::invalid_argument("gnuplot: 'formats' lists '" + format + "' twice");
    }
    for (const char* key : {"width", "height"}) {
      const std::int64_t pixels = p.integer(key);
      if (pixels < 200 || pixels > 10000) {
        throw std::invalid_argument(std::string("gnuplot: '") + key + "' must satisfy 200 <= " + key +
                                    " <= 10000, got " + std::to_string(pixels));
      }
    }
    width_ = static_cast<int>(p.integer("width"));
    height_ = static_cast<int>(p.integer("height"));
  }

  drillsim::Status write(const drillsim::ResultStore& store, const std::string& directory,
                         drillsim::WriteReport& report) noexcept override {
    try {
      if (store.plots.empty()) return drillsim::Status::ok();
      const std::string gnuplot = find_on_path("gnuplot");
      if (gnuplot.empty()) {
        report.warnings.push_back("gnuplot not found on PATH: " + std::to_string(store.plots.size()) +
                                  " plots skipped (data is in the CSV/HDF5 files)");
        return drillsim::Status::ok();
      }
      std::set<std::string> names;
      for (const drillsim::Plot& plot : store.plots) {
        DRILLSIM_TRY(drillsim::post::check_relative_name("gnuplot", "plot", plot.name));
        if (!names.insert(plot.name).second) {
          return drillsim::Status::invalid("gnuplot: two plots are named '" + plot.name + "'");
        }
      }
      TemporaryFolder work;
      const std::string png_terminal = has_terminal(gnuplot, "pngcairo", work.path()) ? "pngcairo" : "png";
      std::vector<Job> jobs(store.plots.size());
      for (std::size_t k = 0; k < jobs.size(); ++k) {
        const drillsim::Status prepared = prepare(png_terminal, store, k, work.path(), directory, jobs[k]);
        if (!prepared) {
          discard(jobs);
          return prepared;
        }
      }
      run_all(gnuplot, jobs, work.path());
      for (std::size_t k = 0; k < jobs.size(); ++k) {
        const drillsim::Status finished = finish(store.plots[k], jobs[k], report);
        if (!finished) {
          discard(jobs);
          return finished;
        }
      }
      return drillsim::Status::ok();
    } catch (const std::exception& error) {
      return drillsim::Status::failure(std::string("gnuplot: ") + error.what());
    }
  }

 private:
  static bool has_terminal(const std::string& gnuplot, const std::string& terminal, const fs::path& work) {
    const std::string command = shell_quote(gnuplot) + " -e " + shell_quote("set terminal " + terminal) + " > " +
                                shell_quote((work / "probe.log").string()) + " 2>&1";
    return exited_cleanly(std::system(command.c_str()));
  }

  struct Target {
    std::string relative;
    fs::path final_path, temporary;
  };
  /// One plot's rendering: its script, its images written under temporary names, and how gnuplot ended.
  struct Job {
    std::vector<Target> targets;
    std::string name;  // the plot's name, to say which plot stopped a batch
    fs::path script_file;
    std::string skipped;  // why there is nothing to draw (reported as a warning), or empty
    int status = -1;      // gnuplot's wait status for this plot (0 when its batch went on past it)
    std::string log;      // what gnuplot printed while drawing this plot (its tail)
    std::string start_error;
  };

  static void discard(const std::vector<Job>& jobs) {
    std::error_code ignored;
    for (const Job& job : jobs)
      for (const Target& target : job.targets) fs::remove(target.temporary, ignored);
  }

  drillsim::Status prepare(const std::string& png_terminal, const drillsim::ResultStore& store, std::size_t k,
                           const fs::path& work, const std::string& directory, Job& job) const {
    const drillsim::Plot& plot = store.plots[k];
    std::vector<drillsim::post::GnuplotOutput> outputs;
    for (const std::string& format : formats_) {
      Target target;
      target.relative = "plots/" + plot.name + "." + format;
      target.final_path = fs::path(directory) / target.relative;
      target.temporary = drillsim::post::temporary_sibling(target.final_path);
      DRILLSIM_TRY(drillsim::post::make_parent("gnuplot", target.final_path));
      outputs.push_back({format == "png" ? png_terminal : "svg", target.temporary});
      job.targets.push_back(std::move(target));
    }
    drillsim::post::GnuplotScriptOptions options;
    options.width = width_;
    options.height = height_;
    options.work_folder = work;
    options.file_stem = "plot" + std::to_string(k);
    std::string script;
    DRILLSIM_TRY(drillsim::post::make_gnuplot_script(plot, store, outputs, options, script, job.skipped));
    if (!job.skipped.empty()) return drillsim::Status::ok();
    job.name = plot.name;
    job.script_file = work / (options.file_stem + ".gp");
    std::ofstream out(job.script_file, std::ios::binary | std::ios::trunc);
    out << script;
    out.close();
    if (!out) return drillsim::Status::failure("gnuplot: cannot write the script '" + job.script_file.string() + "'");
    return drillsim::Status::ok();
  }

  /// The line each plot's script is preceded by in a batch's log, so the log can be split per plot.
  static std::string batch_marker(std::size_t k) { return "@@drillsim-gnuplot-plot " + std::to_string(k) + "@@"; }

  /// Runs every prepared job in batches (a handful of plots per gnuplot process), at most one gnuplot per core at a
  /// time, oldest first, and gives each job its own status and log. A script that fails stops its batch: the plots
  /// after it in that batch are reported as not drawn, naming the plot that stopped it.
  static void run_all(const std::string& gnuplot, std::vector<Job>& jobs, const fs::path& work) {
    std::vector<std::size_t> drawable;
    for (std::size_t k = 0; k < jobs.size(); ++k)
      if (jobs[k].skipped.empty()) drawable.push_back(k);
    if (drawable.empty()) return;
    const std::size_t limit = std::max(1u, std::thread::hardware_concurrency());
    // Batches no larger than 16 plots, and at least one per core while there are plots enough to share.
    const std::size_t batch_size = std::clamp<std::size_t>((drawable.size() + limit - 1) / limit, 1, 16);
    struct Batch {
      std::vector<std::size_t> plots;
      fs::path script_file, log_file;
      int status = -1;
      std::string start_error;
    };
    std::vector<Batch> batches;
    for (std::size_t first = 0; first < drawable.size(); first += batch_size) {
      Batch batch;
      batch.plots.assign(drawable.begin() + static_cast<std::ptrdiff_t>(first),
                         drawable.begin() + static_cast<std::ptrdiff_t>(std::min(first + batch_size, drawable.size())));
      batch.script_file = work / ("batch" + std::to_string(batches.size()) + ".gp");
      batch.log_file = work / ("batch" + std::to_string(batches.size()) + ".log");
      std::ofstream out(batch.script_file, std::ios::binary | std::ios::trunc);
      for (const std::size_t k : batch.plots) {
        out << "print " << drillsim::post::gnuplot_string(batch_marker(k)) << "\n";
        out << "reset session\n";
        out << "load " << drillsim::post::gnuplot_string(jobs[k].script_file.string()) << "\n";
      }
      out.close();
      if (!out) batch.start_error = "cannot write the batch script '" + batch.script_file.string() + "'";
      batches.push_back(std::move(batch));
    }
    std::deque<std::pair<pid_t, Batch*>> running;
    const auto wait_oldest = [&] {
      running.front().second->status = wait_for(running.front().first);
      running.pop_front();
    };
    for (Batch& batch : batches) {
      if (!batch.start_error.empty()) continue;
      if (running.size() == limit) wait_oldest();
      const pid_t pid = spawn_logged(gnuplot, batch.script_file.string(), batch.log_file, batch.start_error);
      if (pid != -1) running.emplace_back(pid, &batch);
    }
    while (!running.empty()) wait_oldest();
    for (const Batch& batch : batches) split_log(batch.plots, batch.log_file, batch.status, batch.start_error, jobs);
  }

  /// Gives each plot of a finished batch its part of the log (the text after its marker) and its status: a plot
  /// whose marker is followed by the next one's, or that ends a batch which exited cleanly, was drawn; the last plot
  /// whose marker appears in a failed batch failed; the plots after it never ran.
  static void split_log(const std::vector<std::size_t>& plots, const fs::path& log_file, int status,
                        const std::string& start_error, std::vector<Job>& jobs) {
    if (!start_error.empty()) {
      for (const std::size_t k : plots) jobs[k].start_error = start_error;
      return;
    }
    std::ifstream in(log_file, std::ios::binary);
    const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::size_t> starts;  // where each plot's part begins (after its marker line), or npos
    for (const std::size_t k : plots) {
      const std::string marker = batch_marker(k);
      const std::size_t at = log.find(marker);
      starts.push_back(at == std::string::npos ? at : at + marker.size());
    }
    const bool clean = exited_cleanly(status);
    std::string stopped_by;
    for (std::size_t i = 0; i < plots.size(); ++i) {
      Job& job = jobs[plots[i]];
      if (starts[i] == std::string::npos) {
        job.status = -1;
        job.log = stopped_by.empty() ? "gnuplot stopped before this plot"
                                     : "not drawn: gnuplot stopped at plot " + stopped_by;
        continue;
      }
      const bool last_started = i + 1 == plots.size() || starts[i + 1] == std::string::npos;
      const std::size_t end = i + 1 < plots.size() && starts[i + 1] != std::string::npos
                                  ? log.rfind(batch_marker(plots[i + 1]), starts[i + 1])
                                  : log.size();
      job.log = trimmed_tail(log.substr(starts[i], end - starts[i]), 600);
      job.status = last_started && !clean ? status : 0;
      if (last_started && !clean) stopped_by = "'" + job.name + "'";
    }
  }

  static std::string trimmed_tail(std::string text, std::size_t limit) {
    while (!text.empty() && (text.front() == '\n' || text.front() == ' ')) text.erase(text.begin());
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    if (text.size() > limit) text = "..." + text.substr(text.size() - limit);
    return text;
  }

  static drillsim::Status finish(const drillsim::Plot& plot, const Job& job, drillsim::WriteReport& report) {
    if (!job.skipped.empty()) {
      report.warnings.push_back("gnuplot: " + job.skipped);
      return drillsim::Status::ok();
    }
    if (!job.start_error.empty())
      return drillsim::Status::failure("gnuplot: plot '" + plot.name + "': " + job.start_error);
    const std::string& log = job.log;
    if (!exited_cleanly(job.status)) {
      return drillsim::Status::failure("gnuplot: rendering plot '" + plot.name + "' into '" +
                                       job.targets.front().final_path.string() +
                                       "' failed: " + (log.empty() ? "gnuplot exited with an error" : log));
    }
    for (const Target& target : job.targets) {
      std::error_code error;
      if (!fs::is_regular_file(target.temporary, error) || fs::file_size(target.temporary, error) == 0) {
        return drillsim::Status::failure("gnuplot: plot '" + plot.name + "': gnuplot wrote nothing to '" +
                                         target.final_path.string() + "'" + (log.empty() ? "" : ": " + log));
      }
    }
    for (const Target& target : job.targets) {
      DRILLSIM_TRY(drillsim::post::commit_file("gnuplot", target.temporary, target.final_path));
      report.files.push_back(target.relative);
    }
    if (!log.empty()) report.warnings.push_back("gnuplot: plot '" + plot.name + "': " + log);
    return drillsim::Status::ok();
  }

  std::vector<std::string> formats_;
  int width_ = 1200, height_ = 800;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(
    GnuplotWriter, "gnuplot", "1.0.0",
    "renders every plot to plots/<name>.png and .svg with gnuplot (skipped with a warning if absent)")
