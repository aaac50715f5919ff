// The robot on its floor. The plant is planar (eq. (5)): it needs gravity straight down and the
// driven wheels on a floor. Checked when the plant is built (so `wmr validate` names a model
// without a floor, or with gravity reversed) and at every step (a robot that leaves the floor
// fails its run), so a run in free fall is never reported complete.
#pragma once

#include <string>

struct mjModel_;
struct mjData_;
struct mjContact_;

namespace wmr {

// The robot: the bodies of the chassis' tree; its driven wheels: the bodies of the two wheel
// joints.
struct RobotBodies {
  int chassis = -1;
  int wheels[2] = {-1, -1};
};

// [m] a wheel of the initial pose must be at most this far above a geom it can collide with
inline constexpr double kGroundGap = 0.01;
// [s] no wheel touching the floor for longer than this fails the run (a robot placed 1 cm above
// its floor lands within 45 ms)
inline constexpr double kMaxAirborne = 0.1;

// Why the robot cannot stand on this model at the pose in `d`: gravity not straight down, or a
// driven wheel with no floor within kGroundGap below it. Empty if none. Uses `m` and `d` and
// leaves them as they were, `d` as mj_forward leaves it (warnings included: a check of the
// warnings seen comes after).
std::string GroundProblem(mjModel_* m, mjData_* d, const RobotBodies& robot);

// The driven wheel (0 right, 1 left) contact `c` joins to a geom outside the robot, or -1.
int GroundedWheel(const mjModel_* m, const mjContact_& c, const RobotBodies& robot);

// True if a contact of the last step joins a driven wheel to a geom outside the robot.
bool WheelOnGround(const mjModel_* m, const mjData_* d, const RobotBodies& robot);

// True if one joins another part of the robot (its caster, its chassis) to a geom outside it.
bool OtherPartOnGround(const mjModel_* m, const mjData_* d, const RobotBodies& robot);

}  // namespace wmr
