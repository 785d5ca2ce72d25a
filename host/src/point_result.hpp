// What one (case, sweep point) run produces, in a form that can travel between MPI ranks: when sweep
// points are dealt to ranks, each rank runs its points alone and rank 0 receives their results in point
// order, so the results folder is the same as one process would write.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "drillsim/results.hpp"

namespace drillsim::host {

struct PointResult {
  std::vector<std::pair<std::string, double>> scalars;
  std::vector<Table> tables;
  std::vector<Array> arrays;
  std::vector<Plot> plots;  // not sent between ranks: sweeps do not draw per-point plots
  bool had_plots = false;
  std::vector<std::string> warnings;
  std::string error;   // empty: the point ran; otherwise why it failed (reported by rank 0 in point order)
  int error_exit = 0;  // 0 ok, 2 cancelled, 3 failed
};

/// Exact (bit-preserving) binary encoding of everything but the plots.
std::string encode(const PointResult& result);
/// Inverse of encode; throws std::runtime_error on a truncated or corrupt buffer.
PointResult decode(std::string_view bytes);

}  // namespace drillsim::host
