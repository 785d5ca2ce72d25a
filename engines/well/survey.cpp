#include "survey.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <drillsim/units.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace drillsim::well {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  const char separator = line.find(',') != std::string::npos ? ',' : line.find(';') != std::string::npos ? ';' : ' ';
  if (separator == ' ') {
    std::istringstream in(line);
    for (std::string f; in >> f;) fields.push_back(f);
    return fields;
  }
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, separator)) fields.push_back(trim(field));
  if (!line.empty() && line.back() == separator) fields.emplace_back();
  return fields;
}

/// Parses the whole field as a number; false when it is not one (NaN and inf parse, and are rejected later).
bool parse_number(const std::string& field, double& value) {
  if (field.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && errno != ERANGE;
}

}  // namespace

std::vector<Station> read_survey_csv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::invalid_argument(path +
                                ": is a folder, not a survey file (a CSV of MD m, inclination deg, azimuth deg)");
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the survey file");
  static const char* const column_names[3] = {"measured depth (m)", "inclination (deg)", "azimuth (deg)"};
  std::vector<Station> stations;
  std::vector<std::size_t> lines;
  std::string line;
  std::size_t line_number = 0;
  bool seen_header = false, seen_data = false;
  // Each column's unit, from its header field ("md [ft]") or a units row under the header ("ft, deg, deg");
  // empty: the SI unit (m, deg). Converted by the one unit table (drillsim/units.hpp).
  static const char* const si_units[3] = {"m", "deg", "deg"};
  std::string unit[3];
  bool units_given = false;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string text = trim(line);
    if (text.empty() || text[0] == '#') continue;
    auto fail = [&](const std::string& why) {
      throw std::invalid_argument(path + ":" + std::to_string(line_number) + ": " + why);
    };
    const std::vector<std::string> fields = split_fields(text);
    double first = 0.0;
    if (!seen_data && !parse_number(fields[0], first)) {
      // The header (names, each with an optional unit), then optionally a units row: nothing but units.
      const bool units_row = seen_header && !units_given;
      if (seen_header && units_given)
        fail("another row before the data ('" + text + "'): expected the header, an optional units row, then numbers");
      for (std::size_t c = 0; c < 3 && c < fields.size(); ++c) {
        std::string given = units::parse_header(fields[c]).unit;
        if (units_row) {
          given = fields[c];
          if (given.size() >= 2 && (given.front() == '[' || given.front() == '('))
            given = given.substr(1, given.size() - 2);
        }
        if (given.empty()) continue;
        try {
          (void)units::to_si(1.0, given, si_units[c]);
        } catch (const std::invalid_argument& error) {
          fail(std::string("column ") + std::to_string(c + 1) + " (" + column_names[c] + "): " + error.what());
        }
        unit[c] = given;
        units_given = true;
      }
      if (units_row && !units_given)
        fail("a second row before the data is a units row, but names no unit: '" + text + "'");
      units_given = units_given || units_row;
      seen_header = true;
      continue;
    }
    seen_data = true;
    if (fields.size() < 3)
      fail("expected 3 columns (measured depth m, inclination deg, azimuth deg), found " +
           std::to_string(fields.size()));
    double value[3];
    for (int c = 0; c < 3; ++c) {
      if (fields[c].empty())
        fail(std::string("column ") + std::to_string(c + 1) + " (" + column_names[c] + ") is empty");
      if (!parse_number(fields[c], value[c]))
        fail(std::string("column ") + std::to_string(c + 1) + " (" + column_names[c] + ") '" + fields[c] +
             "' is not a number");
      if (!std::isfinite(value[c]))
        fail(std::string("column ") + std::to_string(c + 1) + " (" + column_names[c] + ") is " + fields[c] +
             " (rule: a finite number)");
      if (!unit[c].empty()) value[c] = units::to_si(value[c], unit[c], si_units[c]);
    }
    std::ostringstream why;
    why.precision(12);
    if (value[0] < 0.0) {
      why << "measured depth " << value[0] << " m is negative";
      fail(why.str());
    }
    if (!stations.empty() && !(value[0] > stations.back().measured_depth)) {
      why << "measured depth " << value[0] << " m does not increase (line " << lines.back() << " has "
          << stations.back().measured_depth << " m)";
      fail(why.str());
    }
    if (value[1] < 0.0 || value[1] > 180.0) {
      why << "inclination " << value[1] << " deg is outside [0, 180] deg";
      fail(why.str());
    }
    double azimuth = std::fmod(value[2], 360.0);
    if (azimuth < 0.0) azimuth += 360.0;
    stations.push_back({value[0], value[1] * degree, azimuth * degree});
    lines.push_back(line_number);
  }
  if (stations.empty())
    throw std::invalid_argument(path + ": no survey rows (expected measured depth, inclination, azimuth)");
  if (stations.front().measured_depth > 0.0)
    stations.insert(stations.begin(), Station{0.0, 0.0, stations.front().azimuth});
  if (stations.size() < 2) throw std::invalid_argument(path + ": a survey needs at least two stations");
  return stations;
}

void write_survey_csv(const std::string& path, const std::vector<Station>& stations) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::invalid_argument(path + ": cannot write the survey file");
  std::fprintf(f, "measured_depth_m,inclination_deg,azimuth_deg\n");
  for (const Station& s : stations)
    std::fprintf(f, "%.17g,%.17g,%.17g\n", s.measured_depth, s.inclination / degree, s.azimuth / degree);
  if (std::fclose(f) != 0) throw std::invalid_argument(path + ": error writing the survey file");
}

}  // namespace drillsim::well
