// model_path_integration's seed chapter-4 outputs of a one-DOF rotation model with a stick line (the kind of
// mc::one_dof_line: sdof_torsional with its bit-rock contact): the tables and arrays the chapter solver
// path_integration writes, with its names, columns and dimensionless units (docs/path-integration.md sections 4, 9),
// so that a config's [[compare]] sets this solver beside a Monte Carlo exactly as it sets the chapter solver:
//   x = q / 2 pi,  x' = q' / (2 pi omega_n),  t = omega_n t_s,  omega_n = sqrt(K / M)   (eq 4.15)
// and every density scaled by the Jacobian of that change (per unit x: times 2 pi; per unit x': times 2 pi omega_n).
#pragma once

#include <cstddef>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

#include "engines/model/model_path_integration.hpp"
#include "engines/model/model_system.hpp"
#include "engines/path_integration/grid.hpp"

namespace drillsim::model_pi {

/// omega_n = sqrt(K / M) of a model that can have the chapter's maps, or the reason it cannot (Status invalid): a
/// one-DOF second-order model with a stick line of one_dof_line's kind, whose DOF is a rotation (unit rad).
Status phase_map_frequency(const model_mc::ModelSystem& system, const std::string& unit, double& omega_n);

/// Writes pi/x, pi/v, pi/density/<name>, pi/stick_line/<name>, pi/marginal_x, pi/marginal_v (by
/// drillsim::stats::write_phase_maps), pi/density/evolution, pi/marked_points and the scalars pi.stick_mass.<name>,
/// pi.outside.<name> from the snapshots (TransientSnapshot::density and the marginals, taken on `grid` in SI), the
/// instants named point_00 (the start) .. point_KK. `start_time` (s) is the model's time at the start, so that t and
/// t_s are the model's own time as the chapter's are.
void write_chapter_phase_maps(ResultSink& sink, const path_integration::GridSpec& grid, double omega_n,
                              double start_time, const std::vector<model_mc::TransientSnapshot>& snaps);

}  // namespace drillsim::model_pi
