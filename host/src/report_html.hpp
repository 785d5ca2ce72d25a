// report.html: one page a reader opens to see a run, readable offline (no script, no network): the summary
// table with units, every plot inline (the SVG the gnuplot writer drew, or its PNG as a data URI), the
// resolved config and run.json's provenance. It is written by the host at the very end of a run, after
// summary.json and run.json, into the still unpublished results folder, so a published folder always has it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "json_writer.hpp"
#include "study_config.hpp"

namespace drillsim::host {

/// The page itself, from what the run wrote into `folder` (its plots are read from there).
std::string report_html(const std::filesystem::path& folder, const StudyPlan& plan, const Json& summary,
                        const Json& run, const std::vector<std::string>& files);

/// Completes the results folder once run.json is known: adds the run's metadata to results.h5
/// (results_metadata.hpp) and writes report.html, appending it to `files`. Throws RunError on failure.
void document_results_folder(const std::filesystem::path& folder, const StudyPlan& plan, const Json& summary,
                             const Json& run, std::vector<std::string>& files);

}  // namespace drillsim::host
