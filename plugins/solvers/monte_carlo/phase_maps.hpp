// monte_carlo's phase-plane maps at the marked instants t0..t13 (initial_state = "leave_stick", a one-DOF model with
// one friction or bit-rock contact): the density on an (x, x') grid, the stick line apart, the marginals of x and x'
// and the marked statistics, under the chapter solver's names, columns and units (docs/stick-slip.md section 5), so
// that [[compare]] sets them beside path_integration's pi/ tables
// (configs/benchmarks/ch4_sdof_stick_slip_composed.toml).
//
// The grid is in seed chapter 4's dimensionless coordinates (eq 4.15), whatever the model: x = q / 2 pi (revolutions
// of the contact DOF's rotation q, rad) and x' = dx / dt~ = q' / (2 pi omega_n), t~ = omega_n t, omega_n = sqrt(K / M)
// of the model's one DOF (K, M its linear part). For sdof_torsional these are the chapter's x = phi / 2 pi and x'
// exactly, so a chapter config's grid keys carry over unchanged; a stuck sample sits on the stick line x' = Omega /
// (2 pi omega_n) = omega~ (eq 4.16). A DOF that is not a rotation (unit other than rad) or has no stiffness (no
// omega_n) is refused at check. The samples are binned by drillsim/phase_density.hpp (the chapter solver's own
// binning): slipping samples off the grid are counted in `outside`, stuck ones in `stick_outside`, never dropped.
#pragma once

#include <cstddef>
#include <drillsim/phase_density.hpp>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

#include "engines/model/model_system.hpp"
#include "leave_stick.hpp"

namespace drillsim::model_mc {

struct PhaseMaps {
  bool enabled = false;          // all six grid keys given
  stats::PhaseGrid grid = {};    // in x = q / 2 pi and x' = q' / (2 pi omega_n)
  double natural_frequency = 0;  // omega_n = sqrt(K / M), rad/s (set by check_phase_maps)
};

/// The grid keys x_min, x_max, x_cells, v_min, v_max, v_cells (all or none).
void add_phase_map_parameters(Schema& schema);
/// Reads them; throws ParameterError for some but not all six, an empty range, or a grid without leave_stick.
[[nodiscard]] PhaseMaps read_phase_maps(const ParameterSet& p, bool leave_stick);
/// Where the maps apply (a rotation DOF with a stiffness; leave_stick_refusal has checked the rest): an error at the
/// key x_min otherwise; sets maps.natural_frequency.
void check_phase_maps(const ModelSystem& system, ConfigReport& report, PhaseMaps& maps);

/// The marked states of `samples` rows of `width` values, those of mark m at base + m * (1 + 2 n): the stick flag,
/// the coordinate, the rate (n = 1). Writes arrays mc/x, mc/v, mc/density/point_KK, mc/stick_line/point_KK, the
/// tables mc/marginal_x and mc/marginal_v, scalars mc.outside.point_KK and mc.stick_outside.point_KK, the plots; and
/// adds the chapter's columns (t, outside, mean_x, std_x, mean_v, std_v, samples and their standard errors) to
/// `marked`, the mc/marked_points table whose index, t_s (s after t0) and stick_mass columns monte_carlo writes.
void report_phase_maps(ResultSink& sink, const PhaseMaps& maps, const LeaveStickPlan& plan, const double* rows,
                       std::size_t samples, std::size_t width, std::size_t base, Table& marked);

}  // namespace drillsim::model_mc
