// The run's metadata in results.h5. The hdf5 writer runs before the host knows everything a reader of the
// file alone needs (run.json is written last), so the host adds it to the file afterwards, while the results
// folder is still unpublished: the folder appears complete or not at all.
#pragma once

#include <filesystem>
#include <string>

#include "study_config.hpp"

namespace drillsim::host {

/// Adds to `folder`/results.h5, if the writers made one: on the root group drillsim_version, git_revision,
/// build_type, study, description, seed, config (the resolved config text), and `case` when
/// the study has one case; on each case's group (studies with [cases]) its `case`; on each sweep point's group
/// point_KK its `sweep_point` (KK) and every swept value, numbers with a companion `<path>_unit`. Throws
/// RunError when the file cannot be written.
/// No time stamp: the same results give the same file, byte for byte, for any thread count or MPI layout (the
/// times are in run.json).
void stamp_results_h5(const std::filesystem::path& folder, const StudyPlan& plan);

}  // namespace drillsim::host
