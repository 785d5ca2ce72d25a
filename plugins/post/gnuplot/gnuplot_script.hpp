// Translates one drillsim::Plot into a gnuplot script plus the data files it reads (no inline data, so
// the script stays readable and a user can rerun it by hand from the temporary folder).
#pragma once

#include <drillsim/results.hpp>
#include <drillsim/status.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace drillsim::post {

struct GnuplotOutput {
  std::string terminal;  // "pngcairo", "png" or "svg"
  std::filesystem::path file;
};

struct GnuplotScriptOptions {
  int width = 1200, height = 800;     // pixels
  std::filesystem::path work_folder;  // where the data files go
  std::string file_stem;              // prefix of this plot's data files inside work_folder
};

/// Writes the data files of `plot` into options.work_folder and returns the script in `script`, which
/// renders the plot once per entry of `outputs`. `skipped` receives a reason when the plot has no finite
/// data at all (then no script is made and the status is ok). Errors name the plot and what is missing.
Status make_gnuplot_script(const Plot& plot, const ResultStore& store, const std::vector<GnuplotOutput>& outputs,
                           const GnuplotScriptOptions& options, std::string& script, std::string& skipped);

/// A gnuplot double-quoted string literal of `text` (backslash and quote escaped; newlines become \n).
std::string gnuplot_string(const std::string& text);

}  // namespace drillsim::post
