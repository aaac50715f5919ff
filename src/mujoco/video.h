// Headless rendering of a MuJoCo run to MP4.
//
// VideoRecorder: a StepListener that renders frame k at the first physics step with
// t >= k / fps (never by accumulating 1/fps): the picture of scene.h, drawn offscreen by the
// OSMesa renderer library (render_plugin.h, opened only here), piped to ffmpeg (encoder.h).
#pragma once

#include <memory>
#include <string>

#include "encoder.h"
#include "mujoco_plant.h"
#include "progress.h"
#include "render_plugin.h"
#include "runner.h"
#include "scenario.h"
#include "scene.h"

namespace wmr {

class VideoRecorder final : public StepListener {
 public:
  VideoRecorder(const Scenario& s, MujocoPlant& plant, const std::string& path, GhostTrack ghost,
                bool progress);  // progress: frames done, rate and ETA on stderr
  ~VideoRecorder() override;
  void OnStep(const StepInfo& info) override;
  // Ends encoding; throws VideoError (also for an error raised while recording).
  void Finish();

 private:
  void Frame(const StepInfo& info);

  const Scenario& s_;
  MujocoPlant& plant_;
  RunScene scene_;
  std::unique_ptr<FrameRenderer> renderer_;
  std::unique_ptr<VideoEncoder> encoder_;
  long next_frame_ = 0, total_frames_ = 0;
  std::unique_ptr<Progress> progress_;  // frames rendered, on stderr (null: none)
  std::string error_;
};

}  // namespace wmr
