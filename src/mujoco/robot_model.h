// The model contract: what the MuJoCo plant needs of an MJCF (models/README.md, "The model
// contract"), found through the scenario's plant.names, and the robot the analytic model sees in
// it. Every check collects its problems, so a model is reported whole, not one item at a time.
//
// Frames: the base body's frame is x forward, y left, z up. Geometry is read at the reference
// pose: the model's qpos0 with the base level (the plant starts the base level, at the
// scenario's pose), after mj_kinematics.
#pragma once

#include <string>
#include <vector>

#include "scenario.h"

struct mjModel_;
struct mjData_;

namespace wmr {

// One thing wrong with a model: the scenario key to fix and what is wrong, naming the kind and
// the name looked for.
struct ModelProblem {
  std::string key, message;
};

// The parts of a model, by id, and its geometry in the base frame.
struct ModelParts {
  int base = -1;                     // body on the free joint
  int free_qpos = 0, free_dof = 0;   // addresses of that free joint
  int wheel[2] = {-1, -1};           // hinge joints, right then left
  int wheel_geom[2] = {-1, -1};      // the contact geom of each wheel
  int actuator[2] = {-1, -1};        // the torque motor on each wheel joint
  double torque_per_ctrl[2] = {1, 1};  // |gear * gain|: the joint torque of ctrl = 1
  double forward[2] = {1, 1};        // +1 when a positive joint rate rolls the wheel forward, else -1
  int site = -1;                     // the reference site; -1: the midpoint of the wheel joints
  double reference[3] = {0, 0, 0};   // the reference point in the base frame
  bool reference_at_origin = true;   // the reference point is the base origin, exactly
  double wheel_radius = 0, half_track = 0;  // [m]
};

// Checks the model against the contract with the scenario's names and finds its parts; each
// problem found is appended to `problems` (the parts are usable only when none was). `path`
// names the file in the messages. `scratch`, data of m, is overwritten (null: one is made).
ModelParts FindModelParts(const mjModel_* m, const ModelNames& names, const std::string& path,
                          std::vector<ModelProblem>* problems, mjData_* scratch = nullptr);

// Sets `d` to the reference pose (mj_kinematics).
void ReferencePose(const mjModel_* m, mjData_* d, const ModelParts& parts);
// The reference point in world coordinates, from the current kinematics of `d`.
void ReferencePoint(const mjModel_* m, const mjData_* d, const ModelParts& parts, double out[3]);

// The robot the analytic model sees, about the reference point at the reference pose: the
// bodies of the base's tree (another free body in the scene is not the robot).
struct ModelRobot {
  double mass = 0;         // [kg]
  double yaw_inertia = 0;  // [kg m^2] about the vertical through the reference point
  double com_offset = 0;   // [m] centre of mass ahead of the reference point (base x)
  double com_lateral = 0;  // [m] to the left of it (base y); the analytic model has no such term
};
ModelRobot RobotOfModel(const mjModel_* m, const mjData_* reference_pose, const ModelParts& parts);

// MuJoCo's compile error, with a sentence more when it names an element, attribute or keyword
// this MuJoCo (2.2.2) does not know: that a later MuJoCo's feature is unavailable here.
std::string ExplainCompileError(const std::string& mujoco_message);

}  // namespace wmr
