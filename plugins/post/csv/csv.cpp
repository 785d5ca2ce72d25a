// Post-processor `csv`: writes every Table of the result store to <results>/<table name>.csv.
//
// Format (one header line, so any CSV reader loads it without options):
//   line 1: one field per column, "name [unit]", e.g. "measured_depth [m],hook_load [N]";
//   then one line per row, each value printed with %.17g (reads back to the identical double;
//   non-finite values appear as nan, inf, -inf).
// Fields are comma-separated; a header field holding a comma or a quote is quoted RFC 4180 style.
// A table name with '/' writes into a subfolder ("mc/hookload" -> mc/hookload.csv).
#include <cstdio>
#include <drillsim/files.hpp>
#include <drillsim/sdk.hpp>
#include <filesystem>
#include <ostream>
#include <set>
#include <string>

namespace {

std::string header_field(const drillsim::Column& column) {
  std::string field = column.name + " [" + column.unit + "]";
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string quoted = "\"";
  for (char c : field) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void write_table(const drillsim::Table& table, std::ostream& out) {
  for (std::size_t c = 0; c < table.columns.size(); ++c) out << (c ? "," : "") << header_field(table.columns[c]);
  out << '\n';
  const std::size_t rows = table.columns.empty() ? 0 : table.columns.front().values.size();
  char buffer[32];
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      std::snprintf(buffer, sizeof buffer, "%.17g", table.columns[c].values[r]);
      if (c) out << ',';
      out << buffer;
    }
    out << '\n';
  }
}

class CsvWriter final : public drillsim::PostProcessor {
 public:
  static drillsim::Schema schema() { return {}; }
  explicit CsvWriter(const drillsim::ParameterSet&) {}

  drillsim::Status write(const drillsim::ResultStore& store, const std::string& directory,
                         drillsim::WriteReport& report) noexcept override {
    try {
      std::set<std::string> seen;
      for (const drillsim::Table& table : store.tables) {
        DRILLSIM_TRY(drillsim::post::check_relative_name("csv", "table", table.name));
        if (!seen.insert(table.name).second) {
          return drillsim::Status::invalid("csv: two tables are named '" + table.name + "'");
        }
        if (table.columns.empty()) return drillsim::Status::invalid("csv: table '" + table.name + "' has no columns");
        for (const drillsim::Column& column : table.columns) {
          if (column.values.size() != table.columns.front().values.size()) {
            return drillsim::Status::invalid("csv: table '" + table.name + "': column '" + column.name + "' has " +
                                             std::to_string(column.values.size()) + " rows, column '" +
                                             table.columns.front().name + "' has " +
                                             std::to_string(table.columns.front().values.size()));
          }
        }
        const std::string relative = table.name + ".csv";
        DRILLSIM_TRY(drillsim::post::write_text_file("csv", std::filesystem::path(directory) / relative,
                                                     [&](std::ostream& out) { write_table(table, out); }));
        report.files.push_back(relative);
      }
      return drillsim::Status::ok();
    } catch (const std::exception& error) {
      return drillsim::Status::failure(std::string("csv: ") + error.what());
    }
  }
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(CsvWriter, "csv", "1.0.0",
                       "writes every table to <name>.csv: one header line 'name [unit]', values at %.17g")
