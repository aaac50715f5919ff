// H.264 MP4 encoding by an ffmpeg child process fed raw RGB frames through a pipe, so encoding
// runs beside the simulation (on the other core). The file appears only when ffmpeg finished
// successfully: frames go to a fresh hidden .NAME.partial-PID-N.mp4 beside PATH, renamed on success, removed on failure.
#pragma once

#include <sys/types.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace wmr {

class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Removes every temporary video still in the making. Async-signal-safe: for a handler that is
// about to end the process at once (a second Ctrl-C), so no hidden temporary is left behind.
void UnlinkPartialVideos();

class VideoEncoder {
 public:
  // Starts ffmpeg (the one on PATH, or $WMR_FFMPEG). Throws VideoError when it cannot start.
  VideoEncoder(const std::string& path, int width, int height, double fps, int crf);
  ~VideoEncoder();  // abandons an unfinished file
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // One frame of width * height * 3 bytes, top row first. Throws VideoError if ffmpeg died.
  void Write(const unsigned char* rgb);
  // Closes the pipe, waits for ffmpeg, renames the file into place. Throws VideoError.
  void Finish();
  long frames() const { return frames_; }

 private:
  void CreatePartial();
  void StartFfmpeg(const std::string& ffmpeg, std::vector<std::string> args);
  void Abandon();
  std::string path_, partial_;
  std::size_t frame_bytes_;
  int fd_ = -1;
  pid_t pid_ = -1;
  long frames_ = 0;
  int slot_ = -1;  // in the registry of UnlinkPartialVideos
};

}  // namespace wmr
