// Headless rendering of a MuJoCo run to MP4.
//
// OffscreenRenderer: an OSMesa context (made current before mjr_makeContext, as MuJoCo 2.2.2
// resolves GL at that first call), an mjvScene and an mjrContext, each in an RAII holder with
// its library's free function; fails loudly when offscreen rendering is not active. Frames are
// read without depth and flipped to top-row first.
//
// VideoRecorder: a StepListener that renders frame k at the first physics step with
// t >= k / fps (never by accumulating 1/fps), adds the reference path on the floor, the
// travelled trail, an arrow for the disturbance force while it acts, the analytic plant's
// robot as a translucent ghost (pose interpolated from an analytic run of the same scenario
// and controller), and a text overlay; frames go to ffmpeg on a pipe (encoder.h).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "encoder.h"
#include "mujoco_plant.h"
#include "runner.h"
#include "scenario.h"

struct mjvScene_;
struct mjrContext_;
struct mjvCamera_;
struct mjvOption_;
struct osmesa_context;  // GL/osmesa.h: OSMesaContext points at one

namespace wmr {

// An OSMesa context drawing into its own RGBA buffer. GL work is serialised by one process-wide
// lock (video.cc); the context is created and destroyed under it.
class OsMesaContext {
 public:
  OsMesaContext(int width, int height);  // current on this thread; throws VideoError
  // Makes it current on this thread (compare renders from worker threads). Under the GL lock.
  void MakeCurrent();

 private:
  int w_, h_;
  std::vector<unsigned char> colour_;  // outlives the context
  std::unique_ptr<osmesa_context, void (*)(osmesa_context*)> ctx_;
};

class OffscreenRenderer {
 public:
  // Sets m's offscreen buffer size and samples from `spec`. Throws VideoError.
  OffscreenRenderer(mjModel_* m, const VideoSpec& spec);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  mjvScene_& scene() { return *scn_; }
  mjvCamera_& camera() { return *cam_; }
  mjvOption_& option() { return *opt_; }
  // Builds the scene from (m, d) into scene(); the caller may then add decor geoms.
  void Update(const mjModel_* m, mjData_* d);
  // Renders scene() with an overlay (left column labels, right column values) and returns the
  // frame, width * height * 3 bytes, top row first.
  const unsigned char* Render(const std::string& labels, const std::string& values);
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  // mjr_freeContext needs the GL context the mjrContext was made in: current, under the lock.
  struct FreeMjrContext {
    OsMesaContext* gl;
    void operator()(mjrContext_* con) const;
  };

  int w_, h_;
  OsMesaContext gl_;  // first: destroyed after everything made in it
  std::unique_ptr<mjvScene_, void (*)(mjvScene_*)> scn_;  // mjv_freeScene
  std::unique_ptr<mjrContext_, FreeMjrContext> con_;      // mjr_freeContext
  std::unique_ptr<mjvCamera_> cam_;
  std::unique_ptr<mjvOption_> opt_;
  std::vector<unsigned char> rgb_, flipped_;
};

// Pose samples of the ghost (x, y, theta over t) from an analytic RunResult.
struct GhostTrack {
  std::vector<double> t, x, y, theta;
  static GhostTrack From(const RunResult& r);
  bool empty() const { return t.empty(); }
};

class VideoRecorder final : public StepListener {
 public:
  VideoRecorder(const Scenario& s, MujocoPlant& plant, const std::string& path, GhostTrack ghost,
                bool progress);
  ~VideoRecorder() override;
  void OnStep(const StepInfo& info) override;
  // Ends encoding; throws VideoError (also for an error raised while recording).
  void Finish();

 private:
  struct Area {  // [m] of the floor the run covers
    double xmin, xmax, ymin, ymax;
  };
  struct Pose {
    double x, y, theta;
  };

  Area SampleReferencePath();  // into ref_path_
  void AimCamera(const Area& area);
  void Frame(const StepInfo& info);
  void AddPathAndTrail(mjvScene_& scn, const StepInfo& info);
  Pose GhostPose(double t) const;
  void AddGhost(mjvScene_& scn, const Pose& ghost);
  void AddDisturbanceArrow(mjvScene_& scn, const StepInfo& info);
  std::string OverlayValues(const StepInfo& info) const;
  void ReportProgress() const;

  const Scenario& s_;
  MujocoPlant& plant_;
  int chassis_;  // body id, looked up once
  std::unique_ptr<OffscreenRenderer> renderer_;
  std::unique_ptr<VideoEncoder> encoder_;
  GhostTrack ghost_;
  std::vector<std::array<double, 2>> ref_path_, trail_, ghost_trail_;
  long next_frame_ = 0, total_frames_ = 0;
  bool progress_;
  double wall_start_ = 0;
  std::string error_;
};

}  // namespace wmr
