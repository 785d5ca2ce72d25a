// The outputs of a sweep: sweep.csv (one row per point: the swept values, then every scalar result, each
// column with its unit) and the plots that make it readable at a glance: every varying quantity against
// the first swept value, axis labels from the quantity's name and unit, a 95 % band from its standard error
// where the summary has one, one labelled series per value of the other swept values, and for two swept
// ranges on a full grid a colour map of the quantity over both.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "drillsim/results.hpp"
#include "study_config.hpp"

namespace drillsim::host {

/// A summary key as a reader sees it: "hookload_surface_N.mean" -> {"hookload surface, mean", "N"}. The unit
/// is the key's SI suffix (drillsim's naming rule: N, Nm, m, s, 1, ...); "" when it has none drillsim knows.
struct QuantityName {
  std::string label, unit;
};
QuantityName describe_quantity(const std::string& key);

/// "friction (1)" style axis label; the unit alone is dropped when it is empty.
std::string axis_label(const QuantityName& q);

/// The SI unit of a swept config value (from its plugin's schema, e.g. "solver.friction" -> "1"), or "".
std::string swept_unit(const ResolvedStudy& study, const std::string& path);

/// "point_KK", the one name of sweep point `index` (0-based, two digits at least) in every file: results.h5's
/// groups, sweep.csv's `point` column, report.html, and summary.json's sweep list (whose entry KK it is).
std::string sweep_point_name(std::size_t index);

/// A swept value as text, in the shortest form that reads back as the same double (0.1, 0.1000001, 2e-07):
/// series labels and results.h5's point attributes must keep apart values that differ in the 7th digit.
std::string shortest_number(double value);

/// Adds sweep.csv's table, the plot tables and the plots of one case to `store` (names after `prefix`).
void add_sweep_outputs(const CasePlan& case_plan, const std::string& prefix,
                       const std::vector<std::string>& scalar_names,
                       const std::vector<std::vector<std::pair<std::string, double>>>& scalars, ResultStore& store);

/// Side-by-side maps of a study with cases over a two-range sweep (a full grid, the same in every case): for each
/// quantity one case maps, every case gets its map (also where it is constant) and all of them one colour scale,
/// so equal colours mean equal values across cases; and for each case after the first (the reference, the first
/// in the file) a difference map, case minus reference, on a colour scale symmetric about 0, with its standard
/// error sqrt(se_case^2 + se_reference^2) beside it, for the quantities with a standard error (the estimates) (arrays
/// `differences/<case>_minus_<reference>/sweep_map/<quantity>` and `..._stderr`). Nothing for other studies.
///
/// The cases share the seed, so sample i of two cases shares its random draws and their estimates are correlated.
/// Where both cases have a per-sample table `<case>/samples` (a solver's `sample_table = true`: columns `sample` and
/// the quantity's per-sample values, whose mean over the cell's finite values is the map's value) the difference's
/// standard error is the paired one (paired_difference_stderr); elsewhere it is the independent bound above, and
/// `..._stderr_paired` (1 paired, 0 bound, per cell) says which.
void add_case_map_comparisons(const StudyPlan& plan, ResultStore& store);

/// Standard error of mean(a) - mean(b) for two samples of one Monte Carlo whose sample i shares its random draws
/// (a[i] and b[i] from sample index i; NaN: undefined for that sample, left out as the estimates leave it out). With
/// n_a, n_b finite values and the m samples finite in both:
///   Var = s_a^2 / n_a + s_b^2 / n_b - 2 s_ab m / (n_a n_b),  s_ab the sample covariance over the m pairs,
/// which with every sample finite in both is the standard error of the per-sample differences, s_d / sqrt(n).
/// NaN when it is undefined (fewer than 2 values or pairs) or its estimate is negative.
double paired_difference_stderr(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace drillsim::host
