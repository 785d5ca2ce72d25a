// Shared by the analysis post-processors: choosing the SampleSets a plugin analyses, and the unit and
// number formatting of what they write. Header-only (no plugin of its own: this folder has no CMakeLists).
#pragma once

#include <cstdio>
#include <drillsim/results.hpp>
#include <drillsim/status.hpp>
#include <string>
#include <vector>

namespace drillsim::post {

/// The sets named in `wanted` (in that order), or every set when `wanted` is empty. A name the solver did
/// not publish is an error that lists the names it did publish.
inline Status select_sets(const std::string& plugin, const std::vector<SampleSet>& sets,
                          const std::vector<std::string>& wanted, std::vector<const SampleSet*>& selected) {
  selected.clear();
  if (wanted.empty()) {
    for (const SampleSet& set : sets) selected.push_back(&set);
    return Status::ok();
  }
  for (const std::string& name : wanted) {
    const SampleSet* found = nullptr;
    for (const SampleSet& set : sets) {
      if (set.name == name) {
        found = &set;
        break;
      }
    }
    if (found == nullptr) {
      std::string available;
      for (const SampleSet& set : sets) available += (available.empty() ? "" : ", ") + set.name;
      return Status::invalid(
          plugin + ": 'quantities' names '" + name +
          "', which the solver did not publish; available: " + (available.empty() ? "(none)" : available));
    }
    selected.push_back(found);
  }
  return Status::ok();
}

/// The unit of a density over a quantity of unit `unit`: "1/N", "1/(N m)", or "1" for dimensionless.
inline std::string reciprocal_unit(const std::string& unit) {
  if (unit.empty() || unit == "1") return "1";
  if (unit.find_first_of(" /*^") != std::string::npos) return "1/(" + unit + ")";
  return "1/" + unit;
}

/// Unit of a product of two quantities, e.g. "N rad/s" (dimensionless factors dropped).
inline std::string product_unit(const std::string& a, const std::string& b) {
  const bool a_one = a.empty() || a == "1", b_one = b.empty() || b == "1";
  if (a_one && b_one) return "1";
  if (a_one) return b;
  if (b_one) return a;
  return a + " " + b;
}

/// Short human-readable number for plot notes (6 significant digits).
inline std::string short_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

/// Axis label of a set: its doc (or name) and its unit in parentheses.
inline std::string quantity_label(const SampleSet& set) {
  const std::string what = set.doc.empty() ? set.name : set.doc;
  const bool dimensionless = set.unit.empty() || set.unit == "1";
  return dimensionless ? what + " (1)" : what + " (" + set.unit + ")";
}

}  // namespace drillsim::post
