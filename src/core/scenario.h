// A scenario: everything one run needs, as one plain struct with in-class defaults. Parsed and
// validated in scenario_yaml.cc only; everything else takes this struct.
#pragma once

#include <string>
#include <vector>

#include "abhsmc.h"
#include "ahftsmc.h"
#include "analytic_plant.h"
#include "disturbance.h"
#include "hfsmac.h"
#include "hsmc.h"
#include "observer.h"
#include "reference.h"
#include "types.h"

namespace wmr {

struct TimeSpec {
  double duration = 20.0;         // [s]
  double physics_step = 0.001;    // [s]
  double control_period = 0.001;  // [s], a whole multiple of physics_step
  double log_period = 0.01;       // [s], a whole multiple of physics_step
};

// Initial pose and body-frame speeds (so the no-slip constraint holds at t = 0).
struct InitialSpec {
  double x = 0, y = 0, theta = 0;  // [m], [m], [rad]
  double v = 0;                    // [m/s] forward speed
  double omega = 0;                // [rad/s]
};

struct PlantSpec {
  std::string type = "analytic";          // analytic | mujoco
  Constraint constraint = Constraint::kExact;  // analytic plant only
  std::string model;                           // mujoco plant: MJCF path; empty = models/scene.xml
  // mujoco plant: where the disturbance force m d acts. reference: the axle midpoint, the point
  // whose acceleration d is in eq. (5), as on the analytic plant; com: the chassis centre of
  // mass (adds a yaw moment the scenario does not have)
  enum class DisturbancePoint { kReference, kCom } disturbance_point = DisturbancePoint::kReference;
};

// Parametric uncertainty, applied to the plant only; the controller keeps nominal values.
struct UncertaintySpec {
  double mass_scale = 1.0;
  double inertia_scale = 1.0;
};

struct MetricsSpec {
  Vec3 band{0.05, 0.05, 0.05};  // settling band per axis [m], [m], [rad]
  // > 0: the indices are also computed over [window_start, end] (e.g. from the disturbance
  // onset, to measure rejection apart from the start-up transient)
  double window_start = 0.0;  // [s]
};

// A run stops as diverged when a state is non-finite or leaves these bounds.
struct LimitsSpec {
  double max_position_error = 20.0;  // [m] |(ex, ey)|: the robot has lost the path
  double max_speed = 100.0;          // [m/s] and [rad/s]
};

// Extensions applied to the reference every controller sees (guidance.h). 0 = the paper.
struct GuidanceSpec {
  double lateral_gain = 0.0;  // k [1/m]
};

// Headless video of a MuJoCo run (`wmr run --video`). Fast defaults; quality flags cost.
struct VideoSpec {
  int width = 640, height = 480;  // [px], even (yuv420p)
  double fps = 30.0;              // frames per simulated second; frame k at t = k / fps
  std::string camera = "follow";  // follow (tracks the robot) | overview (whole path)
  bool shadows = false;
  bool reflections = false;
  int multisample = 0;            // MSAA samples (0 = off)
  bool ghost = true;              // draw the analytic plant's robot, translucent
  bool trail = true;              // the robot's travelled path
  bool path = true;               // the reference path on the floor
  int crf = 23;                   // x264 quality (lower = better, larger)
};

struct ControllersSpec {
  HsmcParams hsmc;
  AhftsmcParams ahftsmc;
  HfsmacParams hfsmac;
  AbhsmcParams abhsmc;
};

struct Scenario {
  std::string name = "scenario";
  std::string description;
  RobotParams robot;
  ReferenceSpec reference;
  InitialSpec initial;
  TimeSpec time;
  PlantSpec plant;
  UncertaintySpec uncertainty;
  std::vector<DisturbanceWindow> disturbances;
  GuidanceSpec guidance;
  std::string controller = "hsmc";
  ControllersSpec controllers;
  FtdoParams observer;
  MetricsSpec metrics;
  LimitsSpec limits;
  VideoSpec video;
};

// Integer ratio of two periods, or 0 if `period` is not a whole multiple of `step`.
long StepRatio(double period, double step);

}  // namespace wmr
