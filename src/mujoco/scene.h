// What a picture of a MuJoCo run shows, for the offscreen video and the viewer window alike:
// the robot (MuJoCo's own scene of the model and data), the reference path on the floor with a
// marker at the current reference point, the travelled trail, the analytic plant's robot as a translucent ghost (pose interpolated from an
// analytic run of the same scenario and controller) with its own trail, an arrow for the
// disturbance force while it acts, and the text overlay. No GL here: a FrameRenderer or the
// viewer's window draws the mjvScene this builds.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "runner.h"
#include "scenario.h"

struct mjModel_;
struct mjData_;
struct mjvScene_;
struct mjvCamera_;
struct mjvOption_;

namespace wmr {

// Pose samples of the ghost (x, y, theta over t) from an analytic RunResult.
struct GhostTrack {
  std::vector<double> t, x, y, theta;
  static GhostTrack From(const RunResult& r);
  bool empty() const { return t.empty(); }
};

// The part of a step a picture needs, copyable (a viewer keeps one per frame it may show again).
struct SceneSample {
  double t = 0;
  double x = 0, y = 0;  // robot position [m]
  Vec3 error{}, disturbance{};
  static SceneSample From(const StepInfo& info);
};

// What is drawn; starts from the scenario's video: section (path, trail, ghost).
struct SceneToggles {
  bool path = true, trail = true, ghost = true, arrow = true, overlay = true, marker = true;
};

class RunScene {
 public:
  // m must outlive the scene. Samples the reference path and aims the camera (video.camera).
  RunScene(const Scenario& s, const mjModel_* m, GhostTrack ghost);
  ~RunScene();
  RunScene(const RunScene&) = delete;
  RunScene& operator=(const RunScene&) = delete;

  // MuJoCo's scene of (m, d) plus the decor at `at`; with `extend`, `at` first joins the trails.
  void Build(const mjModel_* m, mjData_* d, const SceneSample& at, bool extend = true);
  // The trails: one point per call (the video adds one a frame); CutTrail drops those after t.
  void ExtendTrail(const SceneSample& at);
  void CutTrail(double t);
  const mjModel_* model() const { return m_; }
  mjvScene_& scene() { return *scn_; }
  mjvCamera_& camera() { return *cam_; }
  mjvOption_& option() { return *opt_; }
  SceneToggles& toggles() { return toggles_; }
  // Aims the camera as video.camera names it ("follow", "overview"), or "top" (from above).
  void AimCamera(const std::string& mode);

  // The overlay's two columns.
  static const char* OverlayLabels();
  std::string OverlayValues(const SceneSample& at) const;

 private:
  struct Pose {
    double x, y, theta;
  };
  void SampleReferencePath();
  void AddPathAndTrail();
  Pose GhostPose(double t) const;
  void AddGhost(const mjModel_* m, const mjData_* d, const Pose& ghost);
  void AddReferenceMarker(const SceneSample& at);
  void AddDisturbanceArrow(const SceneSample& at);

  const Scenario& s_;
  const mjModel_* m_;
  int chassis_;  // body id, looked up once
  GhostTrack ghost_;
  SceneToggles toggles_;
  double xmin_ = 1e9, xmax_ = -1e9, ymin_ = 1e9, ymax_ = -1e9;  // [m] of floor the run covers
  std::vector<std::array<double, 2>> ref_path_;
  std::vector<std::array<double, 2>> trail_, ghost_trail_;
  std::vector<double> trail_t_;  // the time of each trail point (both trails grow together)
  std::unique_ptr<mjvScene_, void (*)(mjvScene_*)> scn_;  // mjv_freeScene
  std::unique_ptr<mjvCamera_> cam_;
  std::unique_ptr<mjvOption_> opt_;
};

// A pose of the model apart from any run's data, for a picture of a kept sample (the viewer
// scrubbing back): kinematics only, so no run's control callback sees it.
class ShownPose {
 public:
  explicit ShownPose(const mjModel_* m);  // m must outlive it
  ~ShownPose();
  ShownPose(const ShownPose&) = delete;
  ShownPose& operator=(const ShownPose&) = delete;
  // The model's own pose (qpos0) with no sample: the picture before a run's first sample.
  void BuildInitial(RunScene& scene);
  // The pose qpos (nq values) at `at`; a tracking camera follows the body rigidly (MuJoCo would
  // ease towards it frame by frame).
  void Build(RunScene& scene, const std::vector<double>& qpos, const SceneSample& at);

 private:
  const mjModel_* m_;
  std::unique_ptr<mjData_, void (*)(mjData_*)> d_;
};

}  // namespace wmr
