// H.264 MP4 encoding by an ffmpeg child process fed raw RGB frames through a pipe, so encoding
// runs beside the simulation (on the other core). A writer thread feeds the pipe from a bounded
// queue of frame buffers: Write() copies the frame and returns, so the caller renders the next
// frame while ffmpeg takes the previous ones; it waits only when every buffer is queued. The
// bytes ffmpeg reads, and so the MP4, are those of a direct write. The file appears only when
// ffmpeg finished successfully: frames go to a fresh hidden .NAME.partial-PID-N.mp4 beside
// PATH, renamed on success, removed on failure (also an empty one: ffmpeg wrote nothing). A stop
// request (RequestStop) makes Write and Finish kill ffmpeg and throw rather than wait on it.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace wmr {

// Videos that can be in the making at once: one per parallel job (kMaxJobs, checked in bench.cc)
// and one more. More is a VideoError, never a temporary file the second Ctrl-C cannot remove.
inline constexpr int kMaxVideosAtOnce = 257;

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

  // One frame of width * height * 3 bytes, top row first, copied: the caller may reuse rgb at
  // once. Throws VideoError if ffmpeg died.
  void Write(const unsigned char* rgb);
  // Writes the queued frames, closes the pipe, waits for ffmpeg, renames the file into place.
  // Throws VideoError.
  void Finish();
  long frames() const { return frames_; }

  // x264 preset (chosen by measurement: docs/video-and-viewer.md) and frame buffers in the queue.
  static constexpr const char* kPreset = "ultrafast";
  static constexpr int kQueue = 3;
  // how often a wait for ffmpeg looks at the stop flag (a signal handler cannot notify)
  static constexpr std::chrono::milliseconds kStopPoll{50};
  static constexpr const char* kInterrupted = "video: interrupted; no file written";

 private:
  void CreatePartial();
  void StartFfmpeg(const std::string& ffmpeg, std::vector<std::string> args);
  void WriterLoop();
  void WriterQueue(std::unique_lock<std::mutex>& lock);
  int ReapFfmpeg();
  [[noreturn]] void Fail(const std::string& why);
  bool WriteFrame(const unsigned char* rgb);
  void StopWriter(bool drop_queued);
  void Abandon();
  std::string path_, partial_;
  std::size_t frame_bytes_;
  int fd_ = -1;
  pid_t pid_ = -1;
  long frames_ = 0;
  int slot_ = -1;  // in the registry of UnlinkPartialVideos
  // the queue: buffers in ready_ go to ffmpeg in order, then back to free_
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<std::vector<unsigned char>> buffers_;
  std::deque<int> ready_, free_;
  bool closing_ = false, writer_done_ = false;
  std::string error_;  // the writer's failure, reported by the next Write or Finish
  long written_ = 0;
  std::thread writer_;
};

}  // namespace wmr
