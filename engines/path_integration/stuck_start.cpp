#include "stuck_start.hpp"

#include <cmath>
#include <cstddef>

namespace drillsim::path_integration {

std::vector<StuckMass> gaussian_stuck_start(const Grid& grid, double leave_mean, double leave_sd, double truncation,
                                            double lead) {
  std::vector<StuckMass> start;
  for (std::size_t a = 0; a < grid.x_nodes(); ++a) {
    const double z = (grid.x()[a] - leave_mean) / leave_sd;
    if (std::abs(z) > truncation) continue;
    start.push_back({grid.x()[a] - lead, grid.wx()[a] * std::exp(-0.5 * z * z), grid.x()[a]});
  }
  return start;
}

}  // namespace drillsim::path_integration
