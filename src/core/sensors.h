// The measurement the controller and the FTDO see (scenario `sensors:`), read once per control
// step from the true state:
//   x, y, theta:   truth + N(0, position_std^2), N(0, heading_std^2)
//   xdot, ydot:    truth + N(0, velocity_std^2) each (isotropic: the same in any frame)
//   thetadot:      truth + N(0, yaw_rate_std^2)
// With encoder_ticks > 0 the speeds come from the wheels as a robot's odometry derives them: each
// wheel angle is floored to whole ticks, differenced over the control period (rad/s), then
//   v = r (w_r + w_l) / 2,  omega = r (w_r - w_l) / (2 L),  (xdot, ydot) = v (cos, sin)(theta measured)
// and the Gaussian velocity terms are added on top. The draws come from one mt19937_64 seeded by
// `seed` through Box-Muller (portable, unlike <random>'s distributions): a rerun is bit-identical.
#pragma once

#include <array>
#include <random>

#include "scenario.h"
#include "types.h"

namespace wmr {

class Sensors {
 public:
  Sensors(const SensorsSpec& spec, const RobotParams& robot, double control_period);
  // The measurement of `truth`; `wheels` (right, left) [rad] are the plant's wheel angles.
  State Read(const State& truth, const std::array<double, 2>& wheels);

 private:
  double Gauss(double std);
  SensorsSpec spec_;
  RobotParams robot_;
  double period_;
  std::mt19937_64 gen_;
  bool primed_ = false;
  std::array<long long, 2> ticks_{0, 0};  // at the previous read
};

}  // namespace wmr
