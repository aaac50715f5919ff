#include "view.h"

#include <fcntl.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "controller_registry.h"
#include "mujoco_plant.h"
#include "output.h"
#include "png_file.h"
#include "regular_file.h"
#include "render_plugin.h"
#include "runner.h"
#include "safe_output.h"
#include "view_plugin.h"

namespace wmr {

namespace fs = std::filesystem;

namespace {

// One kept sample: what the picture and the plot need, and the pose to draw the robot in.
struct Sample {
  SceneSample at;
  WheelTorques tau;
  std::vector<double> qpos;
};

// The first line (1-based) where two CSV texts differ, with both lines; 0 when equal.
std::size_t FirstDifference(const std::string& a, const std::string& b, std::string* la, std::string* lb) {
  std::istringstream sa(a), sb(b);
  std::string x, y;
  for (std::size_t n = 1;; ++n) {
    const bool ga = static_cast<bool>(std::getline(sa, x)), gb = static_cast<bool>(std::getline(sb, y));
    if (!ga && !gb) return 0;
    if (ga != gb || x != y) {
      *la = ga ? x : "(end of file)";
      *lb = gb ? y : "(end of file)";
      return n;
    }
  }
}

std::string ReadFile(const fs::path& p) { return ReadRegularFile(p.string()); }

// The first `lines` lines of text (all of it when shorter).
std::string FirstLines(const std::string& text, std::size_t lines) {
  std::size_t pos = 0;
  for (std::size_t i = 0; i < lines && pos != std::string::npos; ++i) {
    pos = text.find('\n', pos);
    if (pos != std::string::npos) ++pos;
  }
  return pos == std::string::npos ? text : text.substr(0, pos);
}

// A stored run's metrics.json says it is incomplete: its failure ("" when complete or unreadable).
std::string StoredFailure(const fs::path& metrics) {
  const auto j = nlohmann::json::parse(ReadFile(metrics), nullptr, false);
  if (!j.is_object() || !j.contains("complete") || j["complete"] != false) return "";
  return j.contains("failure") && j["failure"].is_string() ? j["failure"].get<std::string>() : "unknown reason";
}

class ViewSession final : public ViewerHost, public StepListener {
 public:
  explicit ViewSession(const ViewOptions& o)
      : o_(o), s_(o.scenario), plant_(s_), controller_(MakeController(s_)), scene_(s_, plant_.model(), Ghost()),
        shown_(plant_.model()) {
    // samples on a grid that holds every video frame time k / fps, at least 100 a second
    const double per_frame = std::ceil(100.0 / s_.video.fps);
    sample_dt_ = 1.0 / (s_.video.fps * per_frame);
    replay_ = !o.replay_csv.empty();
    // a screenshot needs the run up to T only (a replay then compares up to T)
    until_ = replay_ && o.screenshot.empty() ? std::numeric_limits<double>::infinity() : 0.0;
  }

  ~ViewSession() override { Stop(); }

  void Start() {
    sim_ = std::thread([this] {
      RunResult r;
      std::string error;
      try {
        r = Simulate(s_, plant_, *controller_, this);
      } catch (const std::exception& e) {
        error = e.what();
      } catch (...) {
        error = "unknown exception";
      }
      std::lock_guard<std::mutex> lock(mu_);
      result_ = std::move(r);
      sim_error_ = std::move(error);
      done_ = true;
    });
  }

  // Stops the run at its next control step (the window closed, the screenshot is written), then
  // reports it (and a replay's comparison of what was simulated); returns the exit code.
  int Finish() {
    if (!sim_.joinable()) return code_;
    Stop();
    if (!sim_error_.empty()) {
      std::cerr << "wmr view: the simulation failed: " << sim_error_ << "\n";
      return code_ = 1;
    }
    stopped_ = !result_.complete && result_.failure == kStoppedByListener;
    if (!result_.complete && !stopped_) {
      std::cerr << "wmr view: the run stopped at t = " << result_.failure_time << " s: " << result_.failure << "\n";
      code_ = 1;
    }
    if (replay_ && !CheckReplay()) code_ = 1;
    return code_;
  }

  bool WantsStop() const override { return stop_; }

  // Stops the run now, unreported; the simulated time it had reached [s].
  double StopNow() {
    Stop();
    return result_.complete ? result_.metrics.duration : result_.failure_time;
  }

  // StepListener: keeps the samples on the grid, waits while the window is behind.
  void OnStep(const StepInfo& info) override {
    if (info.t + 1e-9 < next_sample_ * sample_dt_) return;
    Sample smp{SceneSample::From(info), info.applied, {}};
    const MujocoPlant::Values qpos = plant_.Qpos();
    smp.qpos.assign(qpos.data, qpos.data + qpos.size);
    std::unique_lock<std::mutex> lock(mu_);
    while (info.t + 1e-9 >= next_sample_ * sample_dt_) ++next_sample_;
    history_.push_back(std::move(smp));
    cv_.wait(lock, [&] { return info.t < until_ || stopping_; });
  }

  double Duration() const override { return s_.time.duration; }
  double StepSize() const override { return sample_dt_; }
  RunScene& Scene() override { return scene_; }
  void AimCamera(const std::string& mode) override { scene_.AimCamera(mode); }

  double Latest() override {
    std::lock_guard<std::mutex> lock(mu_);
    return history_.empty() ? 0.0 : history_.back().at.t;
  }

  bool Done() override {
    std::lock_guard<std::mutex> lock(mu_);
    return done_;
  }

  bool StopRequested() override { return wmr::StopRequested() != 0; }

  void RunUntil(double t) override {
    std::lock_guard<std::mutex> lock(mu_);
    if (t <= until_) return;
    until_ = t;
    cv_.notify_all();
  }

  void Show(double t, std::string* labels, std::string* values) override;
  void Plot(double t, double window, std::size_t max_points, PlotLines* lines) override;
  std::string Status() override;
  std::string SaveScreenshot(const unsigned char* rgb, int width, int height) override;

 private:
  GhostTrack Ghost() {
    if (!s_.video.ghost) return {};
    Scenario a = s_;
    a.plant.type = "analytic";
    auto plant = MakeAnalyticPlant(a);
    auto controller = MakeController(a);
    return GhostTrack::From(Simulate(a, *plant, *controller));
  }

  // Index of the last sample at or before t (history_ is not empty). Under mu_.
  std::size_t At(double t) const {
    auto it = std::upper_bound(history_.begin(), history_.end(), t + 1e-9,
                               [](double v, const Sample& s) { return v < s.at.t; });
    return it == history_.begin() ? 0 : static_cast<std::size_t>(it - history_.begin()) - 1;
  }

  // Index of the first sample at or after t, as the video takes frame k at the first step with
  // t >= k / fps (the grid holds those times). Under mu_.
  std::size_t AtOrAfter(double t) const {
    auto it = std::lower_bound(history_.begin(), history_.end(), t - 1e-9,
                               [](const Sample& s, double v) { return s.at.t < v; });
    return std::min<std::size_t>(it - history_.begin(), history_.size() - 1);
  }

  bool CheckReplay();

  // Ends the simulation thread at its next control step (a waiting one at once).
  void Stop() {
    if (!sim_.joinable()) return;
    stop_ = true;
    {
      std::lock_guard<std::mutex> lock(mu_);
      stopping_ = true;
      cv_.notify_all();
    }
    sim_.join();
  }

  const ViewOptions& o_;
  const Scenario& s_;
  MujocoPlant plant_;
  std::unique_ptr<Controller> controller_;
  std::atomic<bool> stop_{false};  // the window asked the run to end (WantsStop)
  RunScene scene_;
  ShownPose shown_;  // the shown pose, apart from the run's data
  double sample_dt_ = 0;
  long next_sample_ = 0, next_frame_ = 0;
  bool replay_ = false;
  std::thread sim_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<Sample> history_;
  double until_ = 0;
  bool done_ = false, stopping_ = false, stopped_ = false;  // stopped_: by Finish, before the end
  RunResult result_;
  std::string sim_error_;
  std::string mismatch_;
  int code_ = 0;
};

// The trail as the video draws it (one point per frame time k / fps up to t), then the scene
// at t in the shown pose (kinematics only: the run's control callback stays out of it).
void ViewSession::Show(double t, std::string* labels, std::string* values) {
  std::lock_guard<std::mutex> lock(mu_);
  if (history_.empty()) {
    shown_.BuildInitial(scene_);
    return;
  }
  const long frame = static_cast<long>(std::floor(std::min(t, history_.back().at.t) * s_.video.fps + 1e-9));
  if (frame + 1 < next_frame_) {  // scrubbed back
    scene_.CutTrail(history_[AtOrAfter(frame / s_.video.fps)].at.t);
    next_frame_ = frame + 1;
  }
  for (; next_frame_ <= frame; ++next_frame_) scene_.ExtendTrail(history_[AtOrAfter(next_frame_ / s_.video.fps)].at);
  const Sample& smp = history_[At(t)];
  shown_.Build(scene_, smp.qpos, smp.at);
  *labels = RunScene::OverlayLabels();
  *values = scene_.OverlayValues(smp.at);
}

// Errors (x, y, theta) and wheel torques over [t - window, t], at most max_points points a
// line; the last line of each marks the disturbance window at the top of the other lines' range.
void ViewSession::Plot(double t, double window, std::size_t max_points, PlotLines* lines) {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto& l : lines->errors) l.clear();
  for (auto& l : lines->torques) l.clear();
  if (history_.empty()) return;
  const std::size_t end = At(t) + 1, begin = AtOrAfter(t - window);
  if (end <= begin) return;
  const std::size_t stride = (end - begin + max_points - 1) / max_points;
  double emax = 1e-3, tmax = 1e-3;
  for (std::size_t i = begin; i < end; i += stride) {
    const Sample& s = history_[i];
    for (int a = 0; a < 3; ++a) emax = std::max(emax, std::abs(s.at.error[a]));
    tmax = std::max({tmax, std::abs(s.tau.right), std::abs(s.tau.left)});
  }
  auto put = [](std::vector<float>& line, double x, double y) {
    line.push_back(static_cast<float>(x));
    line.push_back(static_cast<float>(y));
  };
  for (std::size_t i = begin; i < end; i += stride) {
    const Sample& s = history_[i];
    const bool on = std::hypot(s.at.disturbance[0], s.at.disturbance[1]) > 1e-9 || s.at.disturbance[2] != 0;
    for (int a = 0; a < 3; ++a) put(lines->errors[a], s.at.t, s.at.error[a]);
    put(lines->errors[3], s.at.t, on ? emax : 0.0);
    put(lines->torques[0], s.at.t, s.tau.right);
    put(lines->torques[1], s.at.t, s.tau.left);
    put(lines->torques[2], s.at.t, on ? tmax : 0.0);
  }
}

std::string ViewSession::Status() {
  std::lock_guard<std::mutex> lock(mu_);
  std::string mode = replay_ ? "replay of " + o_.replay_csv.parent_path().filename().string() : "live";
  mode += "  " + s_.name + "  " + s_.controller + " on mujoco";
  if (!sim_error_.empty()) mode += "  FAILED: " + sim_error_;
  if (done_ && !result_.complete && !stopping_) mode += "  STOPPED: " + result_.failure;
  if (!mismatch_.empty()) mode += "  MISMATCH: " + mismatch_;
  return mode;
}

// Through a hidden temporary beside the checked target, renamed into place.
std::string ViewSession::SaveScreenshot(const unsigned char* rgb, int width, int height) {
  try {
    const fs::path& target = o_.screenshot;
    CheckReplaceableFile(target, o_.force, target.string());
    const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".wmr-view-" +
                                                 std::to_string(::getpid()) + ".png");
    WriteFileAtomic(tmp.string(), EncodePng(rgb, width, height));
    if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), o_.force ? 0 : RENAME_NOREPLACE) != 0) {
      const int err = errno;
      ::unlink(tmp.c_str());
      return "cannot write the screenshot " + target.string() + ": " + std::strerror(err);
    }
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

// The re-simulated log against the stored one, byte for byte, as far as it was simulated; the
// first difference is reported, and a stored run that ends early because it was incomplete.
bool ViewSession::CheckReplay() {
  std::string stored_line, ours_line;
  const std::string ours = FormatCsv(result_);
  std::string stored = ReadFile(o_.replay_csv);
  const std::size_t ours_lines = static_cast<std::size_t>(std::count(ours.begin(), ours.end(), '\n'));
  if (stopped_) stored = FirstLines(stored, ours_lines);
  const std::size_t line = FirstDifference(stored, ours, &stored_line, &ours_line);
  const std::string csv = o_.replay_csv.string();
  std::ostringstream upto;
  if (stopped_) upto << " up to t = " << result_.failure_time << " s, where the view stopped (the rest was not simulated)";
  std::lock_guard<std::mutex> lock(mu_);
  if (line == 0) {
    if (stopped_ && !o_.quiet) std::cerr << "wmr view: the replay matches " << csv << upto.str() << "\n";
    return true;
  }
  const std::string failure = StoredFailure(o_.replay_csv.parent_path() / "metrics.json");
  if (stored_line == "(end of file)" && !failure.empty()) {
    std::cerr << "wmr view: the stored run is incomplete (its metrics.json says complete false: " << failure
              << "); the replay matches its " << line - 1 << " lines of " << csv << upto.str() << "\n";
    return true;
  }
  mismatch_ = csv + " line " + std::to_string(line);
  std::cerr << "wmr view: the replay differs from " << csv << " at line " << line << upto.str()
            << ":\n  stored:       " << stored_line << "\n  re-simulated: " << ours_line << "\n";
  return false;
}

}  // namespace

std::string NoDisplayReason() {
  const char* d = std::getenv("DISPLAY");
  if (d && *d) return "";
  return "no display: DISPLAY is not set, so no window can open (a remote shell, a batch job); render the run "
         "headless instead with `wmr run CONFIG --plant mujoco --video FILE.mp4`, or run under xvfb-run";
}

int RunView(const ViewOptions& o) {
  auto entry = reinterpret_cast<ViewerEntry>(RendererSymbol(kGlfwLibrary, kGlfwEntry));
  ViewSession session(o);
  ViewerSettings vs;
  if (!o.screenshot.empty()) {
    vs.screenshot = true;
    vs.at = o.at;
    vs.width = o.scenario.video.width;  // the size of the video's frames, to compare with them
    vs.height = o.scenario.video.height;
  }
  const std::string title = "wmr view: " + o.scenario.name + " (" + o.scenario.controller + ")";
  vs.title = title.c_str();
  session.Start();
  char error[512] = "";
  const int rc = entry(&session, &vs, error, sizeof error);
  if (rc == 2) {  // the run stops at once, reporting nothing but how far it got
    const double reached = session.StopNow();
    std::cerr << "wmr view: " << error << ": no window can open here; render the run headless instead with "
              << "`wmr run CONFIG --plant mujoco --video FILE.mp4` (the run was stopped at t = " << reached << " s of "
              << o.scenario.time.duration << " s)\n";
    return 2;
  }
  const int run_rc = session.Finish();
  if (rc != 0) {
    std::cerr << "wmr view: " << error << "\n";
    return 1;
  }
  return run_rc;
}

}  // namespace wmr
