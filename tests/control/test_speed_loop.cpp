// The top-drive speed loop the controllers share (engines/control/speed_loop.hpp) and the drive limit of the SDK:
// the limits cut and are counted, the integrator holds at a limit (no wind-up), and the closed loop on a bare drive
// inertia settles at the set speed with the integrator carrying the load torque.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "engines/control/speed_loop.hpp"

namespace {

drillsim::ParameterSet drive(double max_torque, double max_power, double kp, double ki) {
  drillsim::ParameterSet p;
  p.set("max_torque", max_torque);
  p.set("max_power", max_power);
  p.set("tuning", std::string("given"));
  p.set("speed_gain", kp);
  p.set("integral_gain", ki);
  return p;
}

}  // namespace

TEST_CASE("limit_motor_torque: the torque rating, then the power rating over the speed", "[control]") {
  bool saturated = false;
  CHECK(drillsim::limit_motor_torque(5.0e4, 1.0, 6.0e4, 1.0e6, saturated) == 5.0e4);
  CHECK_FALSE(saturated);
  CHECK(drillsim::limit_motor_torque(7.0e4, 1.0, 6.0e4, 1.0e6, saturated) == 6.0e4);
  CHECK(saturated);
  CHECK(drillsim::limit_motor_torque(-7.0e4, 1.0, 6.0e4, 1.0e6, saturated) == -6.0e4);
  CHECK(saturated);
  // At 20 rad/s a 1 MW drive gives 50 kN m, below the 60 kN m rating.
  CHECK(drillsim::limit_motor_torque(5.5e4, -20.0, 6.0e4, 1.0e6, saturated) == Approx(5.0e4).epsilon(1e-15));
  CHECK(saturated);
}

TEST_CASE("speed loop: a PI loop on a drive inertia settles at the set speed carrying the load", "[control]") {
  // J Omega' = T_m - T_load; kp = 2 w J, ki = w^2 J: critically damped at w = 5 rad/s, no limit reached.
  const double J = 500.0, w = 5.0, load = 1.0e4, dt = 1e-3, set = 2.0;
  drillsim::control::SpeedLoop loop(drive(1.0e6, 1.0e9, 2.0 * w * J, w * w * J));
  loop.set_gains({2.0 * w * J, w * w * J, 0.0, 0.0});
  loop.set_speed(set);
  std::vector<double> state(2), speed{set}, torque{load}, motor(1);
  std::vector<std::uint64_t> saturated{0};
  const double steady = 0.0;
  loop.initialise(1, &steady, state.data());
  drillsim::ControllerBlock b;
  b.samples = 1;
  b.dt = dt;
  b.top_speed = speed.data();
  b.surface_torque = torque.data();
  b.state = state.data();
  b.motor_torque = motor.data();
  b.saturation_steps = saturated.data();
  for (int k = 0; k < 20000; ++k) {  // 20 s = 100 / w
    loop.control(b);
    speed[0] += dt * (motor[0] - load) / J;
  }
  CHECK(speed[0] == Approx(set).epsilon(1e-9));
  CHECK(state[0] == Approx(load).epsilon(1e-9));  // the integrator holds the load torque
  CHECK(saturated[0] == 0);
}

TEST_CASE("speed loop: at the torque limit the integrator holds and every cut step is counted", "[control]") {
  drillsim::control::SpeedLoop loop(drive(1.0e3, 1.0e9, 1.0e4, 1.0e4));
  loop.set_gains({1.0e4, 1.0e4, 0.0, 0.0});
  loop.set_speed(10.0);
  std::vector<double> state(2, 0.0), speed{0.0}, torque{0.0}, motor(1);
  std::vector<std::uint64_t> saturated{0};
  drillsim::ControllerBlock b;
  b.samples = 1;
  b.dt = 1e-3;
  b.top_speed = speed.data();
  b.surface_torque = torque.data();
  b.state = state.data();
  b.motor_torque = motor.data();
  b.saturation_steps = saturated.data();
  for (int k = 0; k < 10; ++k) loop.control(b);  // the demand 1e5 N m is far above the 1 kN m rating
  CHECK(motor[0] == 1.0e3);
  CHECK(saturated[0] == 10);
  CHECK(state[0] == 0.0);  // no wind-up
}

TEST_CASE("speed loop: torque feedback lowers the speed reference by h times the high-passed torque", "[control]") {
  drillsim::control::SpeedLoop loop(drive(1.0e9, 1.0e12, 100.0, 1.0));
  const double h = 1e-3, tau = 2.0;
  loop.set_gains({100.0, 1.0, h, tau});
  loop.set_speed(5.0);
  std::vector<double> state{0.0, 0.0}, speed{5.0}, torque{2.0e3}, motor(1);
  std::vector<std::uint64_t> saturated{0};
  drillsim::ControllerBlock b;
  b.samples = 1;
  b.dt = 1e-6;
  b.top_speed = speed.data();
  b.surface_torque = torque.data();
  b.state = state.data();
  b.motor_torque = motor.data();
  b.saturation_steps = saturated.data();
  loop.control(b);
  // Omega_ref = 5 - 1e-3 (2000 - 0) = 3: the demand is kp (3 - 5) + I = -200 N m.
  CHECK(motor[0] == Approx(-200.0).epsilon(1e-12));
  // The low-pass moved by (1 - exp(-dt / tau)) of the gap, exactly.
  CHECK(state[1] == Approx(2.0e3 * -std::expm1(-1e-6 / tau)).epsilon(1e-12));
}

TEST_CASE("speed loop: gains written with tuning = model are refused at their key", "[control]") {
  drillsim::ParameterSet p = drive(1.0, 1.0, 5.0, 0.0);
  p.set("tuning", std::string("model"));
  CHECK_THROWS_AS(drillsim::control::SpeedLoop(p), drillsim::ParameterError);
  CHECK_THROWS_AS(drillsim::control::SpeedLoop(drive(1.0, 1.0, 0.0, 3.0)), drillsim::ParameterError);
}
