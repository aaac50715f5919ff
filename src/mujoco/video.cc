#include "video.h"

#include <cmath>

namespace wmr {

VideoRecorder::VideoRecorder(const Scenario& s, MujocoPlant& plant, const std::string& path, GhostTrack ghost,
                             bool progress)
    : s_(s), plant_(plant), scene_(s, plant.model(), std::move(ghost)) {
  renderer_ = MakeOffscreenRenderer(plant.mutable_model(), RenderSettings{s.video.width, s.video.height, s.video.multisample});
  encoder_ = std::make_unique<VideoEncoder>(path, s.video.width, s.video.height, s.video.fps, s.video.crf);
  total_frames_ = static_cast<long>(std::floor(s.time.duration * s.video.fps + 1e-9)) + 1;
  if (progress) {
    progress_ = std::make_unique<Progress>("video", "frames", Progress::ModeFor(false));
    progress_->Start(total_frames_);
  }
}

VideoRecorder::~VideoRecorder() = default;

void VideoRecorder::OnStep(const StepInfo& info) {
  if (!error_.empty() || !encoder_) return;
  try {
    while (next_frame_ < total_frames_ && info.t + 1e-9 >= next_frame_ / s_.video.fps) {
      Frame(info);
      ++next_frame_;
    }
  } catch (const std::exception& e) {
    error_ = e.what();
    encoder_.reset();  // abandons the partial file
  }
}

void VideoRecorder::Frame(const StepInfo& info) {
  const SceneSample at = SceneSample::From(info);
  scene_.Build(plant_.model(), plant_.mutable_data(), at);
  char error[256] = "";
  const unsigned char* frame =
      renderer_->Render(scene_.scene(), RunScene::OverlayLabels(), scene_.OverlayValues(at).c_str(), error, sizeof error);
  if (!frame) throw VideoError(std::string("video: ") + error);
  encoder_->Write(frame);
  if (progress_) progress_->Done();
}

void VideoRecorder::Finish() {
  if (!error_.empty()) throw VideoError(error_);
  if (!encoder_) throw VideoError("video: nothing recorded");
  encoder_->Finish();
  if (progress_) progress_->Finish();
}

}  // namespace wmr
