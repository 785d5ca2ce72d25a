#include "report_html.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "results_metadata.hpp"
#include "study_runner.hpp"
#include "sweep_outputs.hpp"

namespace drillsim::host {

namespace fs = std::filesystem;

namespace {

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw RunError("report.html: cannot read '" + path.string() + "'");
  return text.str();
}

std::string base64(const std::string& bytes) {
  static const char* const alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t chunk = 0;
    for (std::size_t k = 0; k < 3; ++k) chunk = chunk << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? alphabet[(chunk >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::string number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "NaN" : (v > 0 ? "inf" : "-inf");
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string scalar_text(const Json& j) {
  if (std::holds_alternative<double>(j.value)) return number(std::get<double>(j.value));
  if (std::holds_alternative<std::string>(j.value)) return std::get<std::string>(j.value);
  if (std::holds_alternative<bool>(j.value)) return std::get<bool>(j.value) ? "true" : "false";
  return "null";  // summary.json writes NaN as null
}

/// Every leaf of a JSON tree as (dotted path, value). A sweep's list is numbered point_KK, the name its entry
/// has in results.h5 and sweep.csv's `point` column.
void flatten(const Json& j, const std::string& path, std::vector<std::pair<std::string, const Json*>>& out) {
  if (const auto* object = std::get_if<std::shared_ptr<JsonObject>>(&j.value)) {
    for (const auto& [key, value] : **object) flatten(value, path.empty() ? key : path + "." + key, out);
  } else if (const auto* array = std::get_if<std::shared_ptr<JsonArray>>(&j.value)) {
    const bool sweep = path == "sweep" || (path.size() > 6 && path.compare(path.size() - 6, 6, ".sweep") == 0);
    for (std::size_t i = 0; i < (*array)->size(); ++i)
      flatten((**array)[i], path + (sweep ? "." + sweep_point_name(i) : "[" + std::to_string(i) + "]"), out);
  } else {
    out.emplace_back(path, &j);
  }
}

/// The unit of summary leaf `key` (the path after the case's name) of case `case_name`: a sweep point's swept value
/// ("sweep.point_KK.model.top_speed") in its schema's unit, as sweep.csv has it; its results and every other
/// number in the unit its key names; text has none.
std::string summary_unit(const std::string& case_name, const std::string& key, const Json& value,
                         const StudyPlan& plan) {
  if (std::get_if<double>(&value.value) == nullptr) return "";
  const std::string sweep = "sweep.point_";
  const std::size_t dot = key.rfind(sweep, 0) == 0 ? key.find('.', sweep.size()) : std::string::npos;
  if (dot == std::string::npos) return describe_quantity(key).unit;
  const std::string rest = key.substr(dot + 1);
  if (rest.rfind("results.", 0) == 0) return describe_quantity(rest.substr(8)).unit;
  for (const CasePlan& c : plan.cases)
    if (c.name == case_name && !c.points.empty()) return swept_unit(c.points.front().study, rest);
  return "";
}

const Json* member(const Json& j, const std::string& key) {
  if (const auto* object = std::get_if<std::shared_ptr<JsonObject>>(&j.value))
    for (const auto& [k, v] : **object)
      if (k == key) return &v;
  return nullptr;
}

/// gnuplot names the same ids (gpPt0, gnuplot_canvas, ...) in every SVG; inline in one page they must be unique,
/// or one figure's markers would be drawn from another's definitions.
std::string unique_ids(std::string svg, const std::string& tag) {
  const std::pair<std::string, std::string> rules[] = {{"id=\"", "id=\"" + tag},
                                                       {"id='", "id='" + tag},
                                                       {"href=\"#", "href=\"#" + tag},
                                                       {"href='#", "href='#" + tag},
                                                       {"url(#", "url(#" + tag}};
  for (const auto& [from, to] : rules)
    for (std::size_t at = svg.find(from); at != std::string::npos; at = svg.find(from, at + to.size()))
      svg.replace(at, from.size(), to);
  // gnuplot itself repeats a group id within one file when a plot is drawn in two passes (gnuplot_plot_1): the
  // repeats, which nothing refers to, get a suffix so every id of the page is unique.
  std::set<std::string> seen;
  for (const char* opening : {"id=\"", "id='"}) {
    const char quote = opening[3];
    for (std::size_t at = svg.find(opening); at != std::string::npos; at = svg.find(opening, at + 4)) {
      const std::size_t end = svg.find(quote, at + 4);
      if (end == std::string::npos) break;
      const std::string id = svg.substr(at + 4, end - at - 4);
      if (seen.insert(id).second) continue;
      std::string renamed;
      for (int k = 2; !seen.insert(renamed = id + "_" + std::to_string(k)).second; ++k) {
      }
      svg.replace(at + 4, id.size(), renamed);
    }
  }
  return svg;
}

/// The <svg> element of a gnuplot SVG file, without its XML prolog and doctype (not allowed inside HTML).
std::string svg_element(const std::string& file) {
  const std::size_t start = file.find("<svg");
  return start == std::string::npos ? std::string() : file.substr(start);
}

void table_row(std::ostringstream& html, const std::vector<std::string>& cells) {
  html << "<tr>";
  for (const std::string& c : cells) html << "<td>" << escape(c) << "</td>";
  html << "</tr>\n";
}

}  // namespace

std::string report_html(const fs::path& folder, const StudyPlan& plan, const Json& summary, const Json& run,
                        const std::vector<std::string>& files) {
  std::ostringstream html;
  const std::string title = "drillsim: " + plan.name;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << escape(title)
       << "</title>\n<style>\n"
       << "body{font-family:sans-serif;margin:1.5em;max-width:1100px}table{border-collapse:collapse;margin:1em 0}"
       << "td,th{border:1px solid #bbb;padding:2px 8px;text-align:left;font-size:90%}"
       << "td.number{text-align:right;font-family:monospace}figure{margin:1.5em 0}"
       << "figure svg,figure img{max-width:100%;height:auto}pre{background:#f4f4f4;padding:1em;overflow:auto}\n"
       << "</style>\n</head>\n<body>\n<h1>" << escape(title) << "</h1>\n<p>" << escape(plan.description) << "</p>\n";

  // Summary: every scalar of summary.json with the unit its key names (drillsim's suffix rule, SI).
  std::vector<std::pair<std::string, const Json*>> leaves;
  flatten(summary, "", leaves);
  html << "<h2 id=\"summary\">Summary</h2>\n<table id=\"summary-table\">\n"
       << "<tr><th>quantity (summary.json key)</th><th>value</th><th>unit</th></tr>\n";
  for (const auto& [path, value] : leaves) {
    // Without [cases] the first component is the case's name; the unit is read from the key after it.
    const std::size_t dot = path.find('.');
    const std::string key = dot == std::string::npos ? path : path.substr(dot + 1);
    html << "<tr><td>" << escape(path) << "</td><td class=\"number\">" << escape(scalar_text(*value)) << "</td><td>"
         << escape(summary_unit(path.substr(0, dot), key, *value, plan)) << "</td></tr>\n";
  }
  html << "</table>\n";

  // Figures: one per plot the writers drew, the SVG inline where there is one, else the PNG as a data URI.
  std::map<std::string, std::pair<bool, bool>> plots;  // stem: has svg, has png
  for (const std::string& f : files) {
    if (f.rfind("plots/", 0) != 0) continue;
    const std::size_t dot = f.rfind('.');
    if (dot == std::string::npos) continue;
    const std::string stem = f.substr(6, dot - 6), extension = f.substr(dot + 1);
    if (extension == "svg") plots[stem].first = true;
    if (extension == "png") plots[stem].second = true;
  }
  html << "<h2 id=\"figures\">Figures</h2>\n";
  if (plots.empty()) html << "<p>This run drew no plots (no gnuplot writer, or gnuplot was absent).</p>\n";
  std::size_t index = 0;
  for (const auto& [stem, kinds] : plots) {
    html << "<figure class=\"plot\" id=\"figure-" << index << "\" data-plot=\"" << escape(stem) << "\">\n";
    if (kinds.first) {
      html << unique_ids(svg_element(read_file(folder / "plots" / (stem + ".svg"))), "f" + std::to_string(index) + "_")
           << "\n";
    } else {
      html << "<img alt=\"" << escape(stem) << "\" src=\"data:image/png;base64,"
           << base64(read_file(folder / "plots" / (stem + ".png"))) << "\">\n";
    }
    html << "<figcaption>" << escape(stem) << " (plots/" << escape(stem) << (kinds.first ? ".svg" : ".png")
         << ")</figcaption>\n</figure>\n";
    ++index;
  }

  // Provenance: run.json's scalars, its plugin list as a table of its own.
  html << "<h2 id=\"provenance\">Provenance (run.json)</h2>\n<table id=\"provenance-table\">\n";
  std::vector<std::pair<std::string, const Json*>> run_leaves;
  for (const char* key :
       {"drillsim_version", "git_revision", "build_type", "study", "config_file", "command_line", "seed", "threads",
        "mpi", "mpi_ranks", "sample_block", "start_time_utc", "end_time_utc", "wall_time_s"})
    if (const Json* j = member(run, key)) run_leaves.emplace_back(key, j);
  for (const auto& [key, value] : run_leaves) table_row(html, {key, scalar_text(*value)});
  html << "</table>\n";
  if (const Json* plugins = member(run, "plugins")) {
    html << "<table id=\"plugins-table\">\n<tr><th>plugin</th><th>kind</th><th>version</th><th>path</th></tr>\n";
    if (const auto* list = std::get_if<std::shared_ptr<JsonArray>>(&plugins->value))
      for (const Json& p : **list) {
        std::vector<std::string> cells;
        for (const char* key : {"name", "kind", "version", "path"})
          cells.push_back(member(p, key) ? scalar_text(*member(p, key)) : "");
        table_row(html, cells);
      }
    html << "</table>\n";
  }
  for (const char* list_name : {"warnings", "notes"}) {
    const Json* list = member(run, list_name);
    const auto* items = list ? std::get_if<std::shared_ptr<JsonArray>>(&list->value) : nullptr;
    if (items == nullptr || (*items)->empty()) continue;
    html << "<h3>" << list_name << "</h3>\n<ul>\n";
    for (const Json& item : **items) html << "<li>" << escape(scalar_text(item)) << "</li>\n";
    html << "</ul>\n";
  }

  html << "<h2 id=\"config\">Config (config.resolved.toml)</h2>\n<pre id=\"config-text\">" << escape(plan.resolved_toml)
       << "</pre>\n";
  html << "<h2 id=\"files\">Files</h2>\n<ul>\n";
  for (const std::string& f : files) html << "<li><a href=\"" << escape(f) << "\">" << escape(f) << "</a></li>\n";
  html << "</ul>\n</body>\n</html>\n";
  return html.str();
}

void document_results_folder(const fs::path& folder, const StudyPlan& plan, const Json& summary, const Json& run,
                             std::vector<std::string>& files) {
  stamp_results_h5(folder, plan);
  const std::string page = report_html(folder, plan, summary, run, files);
  std::ofstream out(folder / "report.html", std::ios::binary);
  out << page;
  out.close();
  if (!out) throw RunError("cannot write '" + (folder / "report.html").string() + "'");
  files.push_back("report.html");
}

}  // namespace drillsim::host
