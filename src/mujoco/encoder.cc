#include "encoder.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "runner.h"  // StopRequested

extern char** environ;

namespace wmr {

namespace {
// Temporary videos in the making and their ffmpeg process groups, for UnlinkPartialVideos()
// from a signal handler: fixed slots, no allocation, lock-free.
constexpr int kSlots = kMaxVideosAtOnce;
std::atomic<bool> g_used[kSlots], g_ready[kSlots];
std::atomic<pid_t> g_pids[kSlots];
char g_paths[kSlots][4096];

int RegisterPartial(const std::string& path) {
  if (path.size() >= sizeof g_paths[0]) throw VideoError("video: path too long: " + path);
  for (int i = 0; i < kSlots; ++i)
    if (!g_used[i].exchange(true)) {
      std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
      g_pids[i].store(-1);
      g_ready[i].store(true);
      return i;
    }
  throw VideoError("video: more than " + std::to_string(kSlots) + " videos in the making at once");
}

void UnregisterPartial(int& slot) {
  if (slot < 0) return;
  g_ready[slot].store(false);
  g_pids[slot].store(-1);
  g_used[slot].store(false);
  slot = -1;
}

// ffmpeg runs in a process group of its own (pgid = pid): killing the group also ends any child
// a wrapper script started that still holds the pipe, so a write blocked on it fails at once.
void KillGroup(pid_t pid) {
  if (pid > 0) ::kill(-pid, SIGKILL);
}

std::string Fps(double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", fps);
  return buf;
}

// Raw RGB frames on stdin, H.264 in an MP4 at `out`.
std::vector<std::string> FfmpegArgs(const std::string& ffmpeg, int width, int height, double fps, int crf,
                                    const std::string& out) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  return {ffmpeg, "-nostdin", "-y", "-loglevel", "error", "-f", "rawvideo",
          "-pix_fmt", "rgb24", "-s", size, "-r", Fps(fps), "-i", "-",
          "-c:v", "libx264", "-preset", VideoEncoder::kPreset, "-crf", std::to_string(crf),
          "-pix_fmt", "yuv420p", "-movflags", "+faststart", out};
}
}  // namespace

void UnlinkPartialVideos() {
  for (int i = 0; i < kSlots; ++i)
    if (g_ready[i].load()) {
      KillGroup(g_pids[i].load());
      ::unlink(g_paths[i]);
    }
}

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, double fps, int crf)
    : path_(path), frame_bytes_(static_cast<std::size_t>(width) * height * 3) {
  // a write to a dead ffmpeg must fail with EPIPE, not kill the process
  std::signal(SIGPIPE, SIG_IGN);
  CreatePartial();
  const char* env = std::getenv("WMR_FFMPEG");
  const std::string ffmpeg = env && *env ? env : "ffmpeg";
  StartFfmpeg(ffmpeg, FfmpegArgs(ffmpeg, width, height, fps, crf, partial_));
  // room for a whole frame (or as much as the system allows), so rendering seldom waits for
  // ffmpeg to read
  fcntl(fd_, F_SETPIPE_SZ, static_cast<int>(std::min<std::size_t>(frame_bytes_, 1 << 20)));
  try {
    buffers_.assign(kQueue, std::vector<unsigned char>(frame_bytes_));
    for (int i = 0; i < kQueue; ++i) free_.push_back(i);
    writer_ = std::thread(&VideoEncoder::WriterLoop, this);
  } catch (const std::exception& e) {  // no destructor runs for a failed constructor
    Abandon();
    throw VideoError(std::string("video: cannot start the frame writer: ") + e.what());
  }
}

// A fresh hidden file beside the target (same file system for the final rename), created here
// with O_EXCL | O_NOFOLLOW so ffmpeg never writes through a link planted at a fixed name.
void VideoEncoder::CreatePartial() {
  static std::atomic<unsigned> counter{0};
  const auto slash = path_.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path_.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  partial_ = dir + "." + base + ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".mp4";
  const int fd = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw VideoError("video: cannot create " + partial_ + ": " + std::strerror(errno));
  ::close(fd);
  try {
    slot_ = RegisterPartial(partial_);
  } catch (const VideoError&) {
    Abandon();
    throw;
  }
}

// ffmpeg reading frames from the pipe fd_; abandons the partial file if it cannot start.
void VideoEncoder::StartFfmpeg(const std::string& ffmpeg, std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipefd[2];
  if (pipe2(pipefd, O_CLOEXEC) != 0) {
    const std::string why = std::strerror(errno);
    Abandon();
    throw VideoError("video: pipe: " + why);
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[0], STDIN_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const int rc = posix_spawnp(&pid_, ffmpeg.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
  close(pipefd[0]);
  if (rc != 0) {
    close(pipefd[1]);
    pid_ = -1;
    Abandon();  // the temporary file
    throw VideoError("video: cannot start '" + ffmpeg + "': " + std::strerror(rc) +
                     (rc == ENOENT ? " (install ffmpeg, or set WMR_FFMPEG)" : ""));
  }
  fd_ = pipefd[1];
  if (slot_ >= 0) g_pids[slot_].store(pid_);
}

VideoEncoder::~VideoEncoder() { Abandon(); }

// The writer thread: queued frames to the pipe, in order, until closing with an empty queue or
// a failed write (kept in error_; it stops taking frames).
void VideoEncoder::WriterLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  WriterQueue(lock);
  writer_done_ = true;
  cv_.notify_all();
}

void VideoEncoder::WriterQueue(std::unique_lock<std::mutex>& lock) {
  for (;;) {
    cv_.wait(lock, [this] { return !ready_.empty() || closing_; });
    if (ready_.empty()) return;
    const int b = ready_.front();
    ready_.pop_front();
    lock.unlock();
    const bool ok = WriteFrame(buffers_[b].data());
    const std::string why = ok ? "" : std::strerror(errno);
    lock.lock();
    if (!ok) {
      error_ = "video: ffmpeg stopped taking frames (" + why + ") after " + std::to_string(written_) +
               " frames; no file written";
      cv_.notify_all();
      return;
    }
    ++written_;
    free_.push_back(b);
    cv_.notify_all();
  }
}

// One frame to the pipe; false (errno set) if ffmpeg does not take it.
bool VideoEncoder::WriteFrame(const unsigned char* rgb) {
  std::size_t done = 0;
  while (done < frame_bytes_) {
    const ssize_t n = write(fd_, rgb + done, frame_bytes_ - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// Ends the writer thread: after the queued frames, or at once dropping them (ffmpeg must then be
// gone already, so that a write in progress fails). A stop request while the queue drains kills
// ffmpeg, so a hung one cannot hold the run.
void VideoEncoder::StopWriter(bool drop_queued) {
  if (!writer_.joinable()) return;
  {
    std::unique_lock<std::mutex> lock(mu_);
    closing_ = true;
    if (drop_queued) ready_.clear();
    cv_.notify_all();
    while (!writer_done_ && !StopRequested()) cv_.wait_for(lock, kStopPoll);
  }
  if (StopRequested()) KillGroup(pid_);
  writer_.join();
}

// Waits for ffmpeg; a stop request meanwhile kills it. Polled: the signal may land on another
// thread and not interrupt a blocking waitpid. The wait status, or -1.
int VideoEncoder::ReapFfmpeg() {
  int status = -1;
  while (pid_ > 0) {
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_ || (r < 0 && errno != EINTR)) break;
    if (StopRequested()) KillGroup(pid_);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (slot_ >= 0) g_pids[slot_].store(-1);
  pid_ = -1;
  return status;
}

void VideoEncoder::Abandon() {
  KillGroup(pid_);  // a write blocked on the full pipe then fails
  StopWriter(true);
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  ReapFfmpeg();
  if (!partial_.empty()) std::remove(partial_.c_str());
  partial_.clear();
  UnregisterPartial(slot_);
}

void VideoEncoder::Fail(const std::string& why) {
  Abandon();
  throw VideoError(why);
}

void VideoEncoder::Write(const unsigned char* rgb) {
  if (fd_ < 0) throw VideoError("video: encoder is closed");
  std::unique_lock<std::mutex> lock(mu_);
  // polled: a stop request (a signal handler) cannot notify the condition
  while (free_.empty() && error_.empty() && !StopRequested()) cv_.wait_for(lock, kStopPoll);
  if (!error_.empty() || StopRequested()) {
    const std::string why = error_.empty() ? std::string(kInterrupted) : error_;
    lock.unlock();
    Fail(why);
  }
  const int b = free_.front();
  free_.pop_front();
  lock.unlock();
  std::memcpy(buffers_[b].data(), rgb, frame_bytes_);
  lock.lock();
  ready_.push_back(b);
  cv_.notify_all();
  ++frames_;
}

void VideoEncoder::Finish() {
  StopWriter(false);
  if (StopRequested()) Fail(kInterrupted);
  if (!error_.empty()) Fail(error_);
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  const int status = ReapFfmpeg();
  if (StopRequested()) Fail(kInterrupted);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    Fail("video: ffmpeg failed (" +
         (status == -1          ? std::string("lost")
          : WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                              : "signal " + std::to_string(WTERMSIG(status))) +
         "); no file written");
  struct stat st {};
  if (::stat(partial_.c_str(), &st) != 0 || st.st_size == 0)
    Fail("video: ffmpeg exited 0 but wrote nothing after " + std::to_string(frames_) + " frames; no file written");
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) Fail("video: cannot move the video to " + path_ + ": " + std::strerror(errno));
  partial_.clear();
  UnregisterPartial(slot_);
}

}  // namespace wmr
