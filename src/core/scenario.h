// A scenario: everything one run needs, as one plain struct with in-class defaults. Each part
// lists its keys in its Serialize (params.h); scenario_yaml.cc reads, checks and writes them.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "analytic_plant.h"
#include "disturbance.h"
#include "observer.h"
#include "reference.h"
#include "types.h"

namespace wmr {

// Every listed controller's parameters, a tuple by controller type (controllers/list.h).
struct AllControllerParams;

// The controllers: section, held through a pointer so that this header, which nearly every unit
// includes, names no controller: touching one controller's header then rebuilds its own unit and
// the few that use every controller (those include list.h, which defines Get and
// SerializeControllers). A moved-from one may only be assigned or destroyed.
class ControllersSpec {
 public:
  ControllersSpec();  // every controller's defaults
  ControllersSpec(const ControllersSpec& o);
  ControllersSpec(ControllersSpec&& o) noexcept;
  ControllersSpec& operator=(const ControllersSpec& o);
  ControllersSpec& operator=(ControllersSpec&& o) noexcept;
  ~ControllersSpec();
  // s.controllers.Get<Hsmc>().c1
  template <class C>
  typename C::Params& Get();
  template <class C>
  const typename C::Params& Get() const;

 private:
  std::unique_ptr<AllControllerParams> p_;
};

// Visits controllers.NAME for every listed controller, in list order (defined in list.h).
template <class A>
void SerializeControllers(A& a, ControllersSpec& c);

// Integer ratio of two periods, or 0 if `period` is not a whole multiple of `step`.
long StepRatio(double period, double step);

struct TimeSpec {
  double duration = 20.0;         // [s]
  double physics_step = 0.001;    // [s]
  double control_period = 0.001;  // [s], a whole multiple of physics_step
  double log_period = 0.01;       // [s], a whole multiple of physics_step

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(duration), Positive(), "s");
    a.Num(WMR_NVP(physics_step), Positive(), "s");
    a.Num(WMR_NVP(control_period), Positive(), "s", "a multiple of physics_step");
    a.Num(WMR_NVP(log_period), Positive(), "s", "a multiple of physics_step");
  }
};

// Initial pose and body-frame speeds (so the no-slip constraint holds at t = 0).
struct InitialSpec {
  double x = 0, y = 0, theta = 0;  // [m], [m], [rad]
  double v = 0;                    // [m/s] forward speed
  double omega = 0;                // [rad/s]

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(x), Magnitude(), "m");
    a.Num(WMR_NVP(y), Magnitude(), "m");
    a.Num(WMR_NVP(theta), Magnitude(), "rad");
    a.Num(WMR_NVP(v), Magnitude(), "m/s", "forward speed");
    a.Num(WMR_NVP(omega), Magnitude(), "rad/s");
  }
};

// The names the MuJoCo plant looks for in plant.model (models/README.md, "The model contract");
// the defaults are the built-in model's.
struct ModelNames {
  std::string base = "chassis";           // body on a free joint
  std::string wheel_right = "wheel_r";    // hinge joints of the driven wheels
  std::string wheel_left = "wheel_l";
  std::string actuator_right = "tau_r";   // torque motors on those joints
  std::string actuator_left = "tau_l";
  std::string caster = "caster";          // optional: the geom plant.caster_rolling acts on
  std::string reference_site = "axle_mid";  // optional: "" = the midpoint of the wheel joints

  template <class A>
  void Serialize(A& a) {
    a.Str(WMR_NVP(base), "body with the free joint");
    a.Str(WMR_NVP(wheel_right), "hinge joint of the right driven wheel");
    a.Str(WMR_NVP(wheel_left), "hinge joint of the left driven wheel");
    a.Str(WMR_NVP(actuator_right), "torque motor on wheel_right");
    a.Str(WMR_NVP(actuator_left), "torque motor on wheel_left");
    a.Str(WMR_NVP(caster), "geom, only for plant.caster_rolling");
    a.Str(WMR_NVP(reference_site), "site on the base at the axle midpoint; empty = the wheel joints' midpoint");
  }
};

struct PlantSpec {
  std::string type = "analytic";          // a name of plant_list.h
  Constraint constraint = Constraint::kExact;  // analytic plant only
  std::string model;                           // mujoco plant: MJCF path; empty = models/scene.xml
  ModelNames names;                            // what the plant looks for in the model
  // mujoco plant: where the disturbance force m d acts. reference: the axle midpoint, the point
  // whose acceleration d is in eq. (5), as on the analytic plant; com: the chassis centre of
  // mass (adds a yaw moment the scenario does not have)
  enum class DisturbancePoint { kReference, kCom } disturbance_point = DisturbancePoint::kReference;
  // mujoco plant: the floor. wheel_friction, when > 0, replaces the wheels' sliding friction
  // coefficient and gives the wheel geoms contact priority, so it is the wheel-floor value; 0
  // keeps the model's own (1 in models/wmr3.xml, MuJoCo's default). caster_rolling: a rolling-
  // resistance coefficient, a force caster_rolling * N against the caster's motion (0: the
  // frictionless caster of models/wmr3.xml)
  double wheel_friction = 0.0;
  double caster_rolling = 0.0;

  template <class A>
  void Serialize(A& a) {
    static const Names<Constraint> constraints = {{"exact", Constraint::kExact}, {"as_printed", Constraint::kAsPrinted}};
    static const Names<DisturbancePoint> points = {{"reference", DisturbancePoint::kReference},
                                                   {"com", DisturbancePoint::kCom}};
    a.Str(WMR_NVP(type));
    a.Enum(WMR_NVP(constraint), constraints);
    a.Str(WMR_NVP(model));
    a.Section(WMR_NVP(names));
    a.Enum(WMR_NVP(disturbance_point), points);
    a.Num(WMR_NVP(wheel_friction), Between(0, 10), "",
          "wheel-floor sliding friction coefficient, mujoco plant; 0 = the model's own");
    a.Num(WMR_NVP(caster_rolling), Between(0, 1), "", "caster rolling-resistance coefficient, mujoco plant; 0 = none");
  }
};

// Parametric uncertainty, applied to the plant only; the controller keeps nominal values.
struct UncertaintySpec {
  double mass_scale = 1.0;
  double inertia_scale = 1.0;

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(mass_scale), Positive(), "", "plant mass / nominal");
    a.Num(WMR_NVP(inertia_scale), Positive(), "", "plant yaw inertia / nominal");
  }
};

// Where the pose the controller sees comes from (sensors.h describes each exactly).
enum class PoseSource { kTruth, kHeld, kOdometry, kFused };

// What the controller and the FTDO see (sensors.h); all off by default: the exact state. The
// metrics stay on the true state.
struct SensorsSpec {
  double position_std = 0;   // [m] additive Gaussian noise on x and on y (per fix when localised)
  double heading_std = 0;    // [rad]
  double velocity_std = 0;   // [m/s] on each world-frame component xdot, ydot
  double yaw_rate_std = 0;   // [rad/s]
  int encoder_ticks = 0;     // per wheel revolution; > 0: speeds from quantised wheel angles
  std::uint64_t seed = 1;
  double encoder_cutoff = 0;       // [Hz] first-order low-pass of the tick-differenced wheel rates; 0 = none
  double gyro_noise_density = 0;   // [rad/s/sqrt(Hz)] white rate noise (angle random walk)
  double gyro_bias = 0;            // [rad/s] the bias at t = 0
  double gyro_bias_walk = 0;       // [rad/s/sqrt(s)] random walk of the bias (rate random walk)
  PoseSource pose = PoseSource::kTruth;
  double localisation_rate = 0;    // [Hz] fixes for pose held or fused
  bool Gyro() const { return gyro_noise_density > 0 || gyro_bias != 0 || gyro_bias_walk > 0; }
  bool On() const {
    return position_std > 0 || heading_std > 0 || velocity_std > 0 || yaw_rate_std > 0 || encoder_ticks > 0 ||
           encoder_cutoff > 0 || Gyro() || pose != PoseSource::kTruth || localisation_rate > 0;
  }

  template <class A>
  void Serialize(A& a) {
    static const Names<PoseSource> poses = {{"truth", PoseSource::kTruth},
                                            {"held", PoseSource::kHeld},
                                            {"odometry", PoseSource::kOdometry},
                                            {"fused", PoseSource::kFused}};
    a.Num(WMR_NVP(position_std), Between(0, 10), "m", "on x and on y; 0 = exact");
    a.Num(WMR_NVP(heading_std), Between(0, 3.141592653589793), "rad", "0 = exact");
    a.Num(WMR_NVP(velocity_std), Between(0, 10), "m/s", "on each of xdot, ydot; 0 = exact");
    a.Num(WMR_NVP(yaw_rate_std), Between(0, 10), "rad/s", "0 = exact");
    a.Int(WMR_NVP(encoder_ticks), 0, 1 << 30, "1/rev", "wheel encoders: speeds from tick counts; 0 = off");
    a.Seed(WMR_NVP(seed), "of the noise");
    a.Num(WMR_NVP(encoder_cutoff), Between(0, 1e5), "Hz",
          "first-order low-pass of the tick-differenced wheel rates; 0 = none");
    a.Num(WMR_NVP(gyro_noise_density), Between(0, 1), "rad/s/sqrt(Hz)",
          "gyro white noise, std per sample = density / sqrt(time.control_period); 0 = none");
    a.Num(WMR_NVP(gyro_bias), Between(-1, 1), "rad/s", "gyro bias at t = 0");
    a.Num(WMR_NVP(gyro_bias_walk), Between(0, 1), "rad/s/sqrt(s)", "random walk of the gyro bias; 0 = constant");
    a.Enum(WMR_NVP(pose), poses,
           "truth, held (localisation fixes, position_std and heading_std per fix), odometry (dead reckoning), fused");
    a.Num(WMR_NVP(localisation_rate), Between(0, 1e6), "Hz", "fixes, the first at t = 0; pose held or fused");
    // each problem is reported at the key the file gives (the other may be a default)
    const bool fixes = pose == PoseSource::kHeld || pose == PoseSource::kFused;
    const bool odometry = pose == PoseSource::kOdometry || pose == PoseSource::kFused;
    const std::string mode = pose == PoseSource::kHeld ? "held" : pose == PoseSource::kFused ? "fused" : "odometry";
    a.Require(!fixes || localisation_rate > 0, "pose", mode + " needs sensors.localisation_rate > 0",
              "localisation_rate");
    a.Require(fixes || localisation_rate == 0, "localisation_rate",
              "applies with sensors.pose held or fused only: set the pose, or 0 Hz", "pose");
    a.Require(!odometry || encoder_ticks > 0, "pose",
              mode + " needs sensors.encoder_ticks > 0 (it integrates the ticks)", "encoder_ticks");
    a.Require(encoder_cutoff == 0 || encoder_ticks > 0, "encoder_cutoff",
              "filters the encoders' speeds: needs sensors.encoder_ticks > 0", "encoder_ticks");
    a.Require(!Gyro() || yaw_rate_std == 0, "yaw_rate_std",
              "must be 0 with the gyro on (its white noise is sensors.gyro_noise_density)", "gyro_noise_density");
  }
};

// Between the controller's (saturated) command and the wheels (actuator.h); off by default.
struct ActuationSpec {
  double delay = 0;            // [s], a whole number of physics steps
  double time_constant = 0;    // [s] first-order motor lag; 0 = none, else >= physics_step
  double rate_limit = std::numeric_limits<double>::infinity();  // [N m/s] per wheel
  bool On() const { return delay > 0 || time_constant > 0 || rate_limit < std::numeric_limits<double>::infinity(); }

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(delay), Between(0, 10), "s", "a whole number of physics steps; 0 = none");
    a.Num(WMR_NVP(time_constant), Between(0, 10), "s", "first-order motor lag; 0 = none");
    a.Num(WMR_NVP(rate_limit), PositiveOrInf(), "N m/s", "per wheel; .inf = none");
  }
};

struct MetricsSpec {
  Vec3 settling_band{0.05, 0.05, 0.05};  // settling band per axis [m], [m], [rad]
  // > 0: the indices are also computed over [window_start, end] (e.g. from the disturbance
  // onset, to measure rejection apart from the start-up transient)
  double window_start = 0.0;  // [s]
  // Two primary-index values closer than this tie in the report (and its ratios floor both at
  // it): the smallest difference the conditions can support. Not used by a run; declared with
  // its reason by each condition set (configs/conditions/), so it travels with the runs.
  double tie_floor = 1e-4;  // [m]

  template <class A>
  void Serialize(A& a) {
    a.Map("settling_band", [&](auto& b) {
      b.Num("x", settling_band[0], Positive(), "m");
      b.Num("y", settling_band[1], Positive(), "m");
      b.Num("theta", settling_band[2], Positive(), "rad");
    });
    a.Num(WMR_NVP(window_start), NonNegative(), "s", "0 = no window; none if the run ends first");
    a.Num(WMR_NVP(tie_floor), Between(1e-9, 1), "m",
          "the report: primary-index values closer than this tie (the conditions' resolution)");
  }
};

// A run stops as diverged when a state is non-finite or leaves these bounds.
struct LimitsSpec {
  double max_position_error = 20.0;  // [m] |(ex, ey)|: the robot has lost the path (lost_track)
  // > 0: |(ex, ey)| beyond this after the settling allowance (the primary index's start, 5 s) is
  // lost_track too: a robot that far off has stopped tracking, whatever its index would say
  // (the benchmark's condition sets set 0.5 m); 0 = off
  double lost_track_error = 0.0;  // [m]
  double max_speed = 100.0;          // [m/s] and [rad/s] (divergence)
  // mujoco plant (failure.h): the chassis' tilt from upright beyond which the robot has tipped
  // over (a robot on a level floor tilts a few degrees at most while its wheels and caster touch)
  double max_tilt = 30.0;  // [deg]
  // a driven wheel's longitudinal slip (slip_r, slip_l) faster than max_wheel_slip for longer
  // than wheel_slip_time fails the run (wheel_slip); 0 = off: a wheel driven beyond its traction
  // slips, as a real one does, and the run goes on
  double max_wheel_slip = 0.0;  // [m/s]
  double wheel_slip_time = 0.5;  // [s]

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(max_position_error), Positive(), "m");
    a.Num(WMR_NVP(lost_track_error), NonNegative(), "m",
          "position error after the settling allowance (5 s) that is lost_track; 0 = off");
    a.Num(WMR_NVP(max_speed), Positive(), "m/s and rad/s");
    a.Num(WMR_NVP(max_tilt), Between(1, 180), "deg", "mujoco plant: tilt from upright that is a tip-over");
    a.Num(WMR_NVP(max_wheel_slip), NonNegative(), "m/s", "mujoco plant: wheel slip that fails the run; 0 = off");
    a.Num(WMR_NVP(wheel_slip_time), NonNegative(), "s", "mujoco plant: for longer than this");
  }
};

// Extensions applied to the reference every controller sees (guidance.h). 0 = the paper.
struct GuidanceSpec {
  double lateral_gain = 0.0;  // k [1/m]

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(lateral_gain), NonNegative(), "1/m", "0 = off (the paper)");
  }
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
  bool marker = true;             // the current reference point: a pole with a ball on top
  int crf = 23;                   // x264 quality (lower = better, larger)

  template <class A>
  void Serialize(A& a) {
    a.Int(WMR_NVP(width), 16, 7680, "px");
    a.Int(WMR_NVP(height), 16, 4320, "px");
    a.Require(width % 2 == 0, "width", "must be even (H.264 yuv420p)");
    a.Require(height % 2 == 0 || width % 2 != 0, "height", "must be even (H.264 yuv420p)");
    a.Num(WMR_NVP(fps), Above(0, 1000), "", "frames per simulated second");
    a.Str(WMR_NVP(camera), "follow (tracks the robot) or overview (the whole path)");
    a.Require(camera == "follow" || camera == "overview", "camera",
              "expected one of follow, overview, got '" + camera + "'");
    a.Bool(WMR_NVP(shadows));
    a.Bool(WMR_NVP(reflections));
    a.Int(WMR_NVP(multisample), 0, 16, "", "MSAA samples, 0 = off");
    a.Bool(WMR_NVP(ghost), "the analytic plant's robot, translucent");
    a.Bool(WMR_NVP(trail), "the robot's travelled path");
    a.Bool(WMR_NVP(path), "the reference path on the floor");
    a.Bool(WMR_NVP(marker), "the current reference point: a pole with a ball on top");
    a.Int(WMR_NVP(crf), 0, 51, "", "x264 quality: lower = better, larger");
  }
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
  SensorsSpec sensors;
  ActuationSpec actuation;
  GuidanceSpec guidance;
  std::string controller = "hsmc";
  ControllersSpec controllers;
  FtdoParams observer;
  MetricsSpec metrics;
  LimitsSpec limits;
  VideoSpec video;

  template <class A>
  void Serialize(A& a) {
    a.Str(WMR_NVP(name));
    a.Str(WMR_NVP(description));
    a.Section(WMR_NVP(robot));
    a.Section(WMR_NVP(reference));
    a.Section(WMR_NVP(initial));
    a.Section(WMR_NVP(time));
    a.Section(WMR_NVP(plant));
    a.Section(WMR_NVP(uncertainty));
    a.List(WMR_NVP(disturbances), [](auto& sub, DisturbanceWindow& w) { w.Serialize(sub); });
    a.Section(WMR_NVP(sensors));
    CheckSensors(a);
    a.Section(WMR_NVP(actuation));
    CheckActuation(a);
    a.Section(WMR_NVP(guidance));
    a.Str(WMR_NVP(controller));
    a.Map("controllers", [&](auto& sub) { SerializeControllers(sub, controllers); });
    a.Section(WMR_NVP(observer));
    a.Section(WMR_NVP(metrics));
    a.Section(WMR_NVP(video));
    a.Section(WMR_NVP(limits));
  }

  // Checks of sensing against the control period.
  template <class A>
  void CheckSensors(A& a) {
    const double tc = time.control_period, f = sensors.localisation_rate;
    a.Require(!(tc > 0) || f * tc <= 1 + 1e-9, "sensors.localisation_rate",
              "must be at most the control rate 1 / time.control_period (" + FormatDouble(1 / tc) + " Hz), got " +
                  FormatDouble(f) + " Hz",
              "time.control_period");
  }

  // Checks of actuation against the physics step.
  template <class A>
  void CheckActuation(A& a) {
    const double h = time.physics_step, d = actuation.delay, tc = actuation.time_constant;
    const long steps = StepRatio(d, h);
    a.Require(d == 0 || !(h > 0) || (d / h <= kMaxDelaySteps && steps > 0), "actuation.delay",
              d / h > kMaxDelaySteps ? "gives more than 1000000 physics steps of delay"
                                     : "must be a whole number of physics steps (time.physics_step " + FormatDouble(h) +
                                           " s), got " + FormatDouble(d) + " s",
              "time.physics_step");
    a.Require(tc == 0 || !(h > 0) || tc >= h, "actuation.time_constant",
              "must be 0 (no lag) or at least time.physics_step (" + FormatDouble(h) + " s), got " + FormatDouble(tc) +
                  " s",
              "time.physics_step");
  }
  static constexpr double kMaxDelaySteps = 1e6;
};

}  // namespace wmr
