// Bare mj_step, the yardstick of `wmr bench`: MuJoCo stepping a copy of a plant's data with the
// inputs its control callback would apply, and nothing else of the loop.
#pragma once

#include <vector>

#include "mujoco_plant.h"

namespace wmr {

// Wall seconds of `steps` mj_step calls from the plant's current state (on a copy of its data):
// step k with tau[k] on the wheel motors and dist[k] as the force m d_x, m d_y and the torque
// J d_theta at the chassis' centre of mass, m and J the plant's totals. tau and dist hold at
// least `steps` items.
double BareStepSeconds(const MujocoPlant& p, const std::vector<WheelTorques>& tau, const std::vector<Vec3>& dist,
                       long steps);

}  // namespace wmr
