// Survey files: one station per row, measured depth (m), inclination (deg), azimuth (deg).
//
// Format (docs/torque-and-drag.md): comma-, semicolon- or whitespace-separated columns in that order; an
// optional header row (its first field is not a number) whose fields may name their units ("md [ft]",
// "inclination (deg)"), or an optional units row under it ("ft, deg, deg"); the values are converted to SI by
// the unit table (drillsim/units.hpp); '#' starts a comment line; further columns are
// ignored. Rows must have strictly increasing measured depth >= 0 and inclination in [0, 180] deg; the
// azimuth may take any finite value and is wrapped into [0, 360). If the first row is deeper than 0 the
// surface is taken as a vertical tie-in at measured depth 0. Every error names the file and line.
#pragma once

#include <string>
#include <vector>

#include "trajectory.hpp"

namespace drillsim::well {

/// Reads a survey; throws std::invalid_argument "<path>:<line>: <what is wrong, with the value found>".
std::vector<Station> read_survey_csv(const std::string& path);

/// Writes stations with a header and 17 significant digits, so reading back reproduces them to rounding.
void write_survey_csv(const std::string& path, const std::vector<Station>& stations);

}  // namespace drillsim::well
