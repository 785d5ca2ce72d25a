// Post-processor `gnuplot`: renders every Plot of the result store into <results>/plots/<name>.png and .svg.
//
// Each plot becomes a script and data files in a private temporary folder (removed afterwards), run as
// `gnuplot script.gp` by std::system. PNG uses the cairo terminal when this gnuplot has it, else libgd's
// png. Series styles: line, points, steps, boxes, and band (grey filledcurves between y and y_high, drawn
// behind everything else: "all samples as a grey band", seed Fig 6.7a). A density map renders with
// `with image` on a uniform grid, else as one filled box per cell. Text is printed verbatim (noenhanced),
// so names with '_' are not turned into subscripts.
//
// Without gnuplot on PATH nothing is written and the report carries exactly one warning,
// "gnuplot not found on PATH: N plots skipped (data is in the CSV/HDF5 files)".
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <drillsim/sdk.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/files.hpp"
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

std::string read_text(const fs::path& file, std::size_t limit) {
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (text.size() > limit) text = "..." + text.substr(text.size() - limit);
  return text;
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
      for (std::size_t k = 0; k < store.plots.size(); ++k) {
        DRILLSIM_TRY(render(gnuplot, png_terminal, store, k, work.path(), directory, report));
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

  drillsim::Status render(const std::string& gnuplot, const std::string& png_terminal,
                          const drillsim::ResultStore& store, std::size_t k, const fs::path& work,
                          const std::string& directory, drillsim::WriteReport& report) const {
    const drillsim::Plot& plot = store.plots[k];
    struct Target {
      std::string relative;
      fs::path final_path, temporary;
    };
    std::vector<Target> targets;
    std::vector<drillsim::post::GnuplotOutput> outputs;
    for (const std::string& format : formats_) {
      Target target;
      target.relative = "plots/" + plot.name + "." + format;
      target.final_path = fs::path(directory) / target.relative;
      target.temporary = drillsim::post::temporary_sibling(target.final_path);
      DRILLSIM_TRY(drillsim::post::make_parent("gnuplot", target.final_path));
      outputs.push_back({format == "png" ? png_terminal : "svg", target.temporary});
      targets.push_back(std::move(target));
    }
    auto discard = [&] {
      std::error_code ignored;
      for (const Target& target : targets) fs::remove(target.temporary, ignored);
    };

    drillsim::post::GnuplotScriptOptions options;
    options.width = width_;
    options.height = height_;
    options.work_folder = work;
    options.file_stem = "plot" + std::to_string(k);
    std::string script, skipped;
    DRILLSIM_TRY(drillsim::post::make_gnuplot_script(plot, store, outputs, options, script, skipped));
    if (!skipped.empty()) {
      report.warnings.push_back("gnuplot: " + skipped);
      return drillsim::Status::ok();
    }
    const fs::path script_file = work / (options.file_stem + ".gp");
    const fs::path log_file = work / (options.file_stem + ".log");
    {
      std::ofstream out(script_file, std::ios::binary | std::ios::trunc);
      out << script;
      out.close();
      if (!out) return drillsim::Status::failure("gnuplot: cannot write the script '" + script_file.string() + "'");
    }
    const std::string command = shell_quote(gnuplot) + " " + shell_quote(script_file.string()) + " > " +
                                shell_quote(log_file.string()) + " 2>&1";
    const int status = std::system(command.c_str());
    const std::string log = read_text(log_file, 600);
    if (!exited_cleanly(status)) {
      discard();
      return drillsim::Status::failure("gnuplot: rendering plot '" + plot.name + "' into '" +
                                       targets.front().final_path.string() +
                                       "' failed: " + (log.empty() ? "gnuplot exited with an error" : log));
    }
    for (const Target& target : targets) {
      std::error_code error;
      if (!fs::is_regular_file(target.temporary, error) || fs::file_size(target.temporary, error) == 0) {
        discard();
        return drillsim::Status::failure("gnuplot: plot '" + plot.name + "': gnuplot wrote nothing to '" +
                                         target.final_path.string() + "'" + (log.empty() ? "" : ": " + log));
      }
    }
    for (const Target& target : targets) {
      const drillsim::Status committed = drillsim::post::commit_file("gnuplot", target.temporary, target.final_path);
      if (!committed) {
        discard();
        return committed;
      }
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
