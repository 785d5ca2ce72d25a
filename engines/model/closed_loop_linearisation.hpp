// The linear check of a top-drive controller (docs/control.md, section 5): the closed loop of a ModelSystem
// (engines/model/model_system.hpp), its top drive and its controller, linearised about steady rotation at a top
// speed Omega, and the damping ratio of its modes.
//
// Steady rotation: every DOF at Omega, the friction contacts slipping at u0 = Omega - ground. A small
// perturbation (dq, dq') of the free DOFs obeys
//   M dq'' + (C + C_f) dq' + K dq = e_top dT_m,        C_f = diag(F_N r mu'(u0)) at the contact DOFs,
// the friction law's slope d mu / du at the operating speed acting as a damper (eq 4.8 / eq 3.8 linearised:
// Coulomb has mu' = 0, the velocity-weakening exponential law mu' = -gamma (mu_s - mu_c) exp(-gamma u0) < 0, a
// negative damper: the seed's chapter-3 mechanism of self-excited stick-slip). The random excitation and the stick
// state play no part (they are not in the linearisation; steady rotation never sticks).
//
// Without a controller (the top at a prescribed speed, or no top drive) the eigenvalues s of the first-order form
// are the modes. With a controller, it is a sampled-data loop, as monte_carlo runs it: the controller's step map
// (state x_c, measured top speed and surface torque (K dq + C dq')_top) -> (x_c', T_m) is linearised by central
// differences of Controller::control() around its steady state (initialise() at the steady torque), so any
// controller plugin is covered, not only the four of plugins/control/; the plant is discretised exactly with the
// torque held over the step (zero-order hold, matrix exponential), and the closed-loop map's eigenvalues z give
// s = log(z) / dt. A controller that reads the bit speed (uses_bit_speed()) with a delay of n steps: the loop's
// state gains the n delayed samples d_1..d_n of the bit DOF's speed (d_1' = q'_bit, d_j' = d_(j-1), the controller
// reads d_n; n = 0: q'_bit itself), the exact discrete-time form of the DelayLine the solvers run, so the delay is
// in the map exactly, not approximated (no Pade). A mode with z = 0 (a delay slot nothing feeds back) is
// infinitely damped and left out. Damping ratio of a mode: zeta = -Re(s) / |s| (for a real s: +1 or -1). The rigid
// rotation of the whole string (s = 0: K has the rigid mode and no feedback acts on the absolute angle) is left out.
#pragma once

#include <complex>
#include <cstddef>
#include <drillsim/sdk.hpp>
#include <limits>
#include <vector>

#include "engines/model/model_system.hpp"

namespace drillsim::model_mc {

struct LinearMode {
  std::complex<double> eigenvalue = {};  // s, 1/s (one of each complex pair: Im s > 0)
  double frequency = 0.0;                // |s|, rad/s (the undamped natural frequency of the mode)
  double damping_ratio = 0.0;            // -Re(s) / |s|
};

struct LinearCheck {
  std::vector<LinearMode> modes;                                          // ascending in frequency
  double least_damping_ratio = std::numeric_limits<double>::quiet_NaN();  // min over the modes
  double friction_slope = 0.0;  // d mu / du at the bit contact's operating sliding speed, per (rad/s)
  double held_torque = 0.0;     // N m, the drive's steady torque
  bool saturated = false;       // the drive is at a limit at steady rotation: no linear loop, no modes
};

/// What the linearisation needs beyond the system.
struct LinearCheckSetup {
  double speed = 0.0;                     // Omega, rad/s: every DOF's steady speed
  Controller* controller = nullptr;       // null: no controller (a prescribed or absent top drive)
  std::size_t top = 0;                    // the controlled DOF (with a controller)
  double dt = 0.0;                        // s, the controller's step (with a controller)
  std::size_t bit_contact = 0;            // the contact whose slope is reported (and whose DOF's speed a bit-speed
                                          // controller reads)
  std::size_t bit_speed_delay_steps = 0;  // a controller that reads the bit: its measurement's delay / dt
};

/// The steady torque the top drive holds at speed Omega: 1^T (C 1 Omega - b) + sum F_N r mu(|u0|) sgn(u0) (the
/// balance of the whole string: 1^T K = 0). Refuses a system whose K has no rigid mode.
Status steady_drive_torque(const ModelSystem& system, double speed, double& torque);

/// Linearises and analyses the closed loop; refuses a first-order system or a non-finite friction slope. A
/// controller at a drive limit at steady rotation (the loop is then not linear there) gives `saturated` and no modes.
/// The controller must be configured for set speed `setup.speed` (its initialise() gives the steady state).
Status linearise_closed_loop(const ModelSystem& system, const LinearCheckSetup& setup, LinearCheck& out);

/// The damping ratio's sign changes over a speed grid (ascending speeds, values at each): the speeds where
/// least_damping_ratio crosses 0, by linear interpolation between grid points.
std::vector<double> damping_sign_changes(const std::vector<double>& speeds, const std::vector<double>& damping);

}  // namespace drillsim::model_mc
