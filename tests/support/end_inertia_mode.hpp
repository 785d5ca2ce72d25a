// The first root beta in (pi/2, pi) of tan(beta) = -mu beta: the first torsional mode of a uniform bar free at one
// end with a lumped inertia mu (rho I_p L) at the other (omega = beta c / L). Shared by the top-drive tests of the
// torsional and the axial-torsional string, whose independent reference it is.
#pragma once

#include <cmath>
#include <numbers>

namespace drillsim::test {

inline double end_inertia_first_root(double mu) {
  double low = std::numbers::pi / 2.0 + 1e-12, high = std::numbers::pi - 1e-12;  // tan(b) + mu b changes sign once
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (low + high);
    (std::tan(mid) + mu * mid < 0.0 ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace drillsim::test
