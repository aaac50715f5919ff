#include "bench.h"

#include <mujoco/mujoco.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "compare.h"
#include "controller_registry.h"
#include "mujoco_plant.h"
#include "observer.h"
#include "runner.h"
#include "scenario_yaml.h"
#include "video_run.h"

#ifndef WMR_SOURCE_DIR
#error "WMR_SOURCE_DIR must point at the source tree"
#endif
#ifndef WMR_RECORD_BIN
#define WMR_RECORD_BIN ""
#endif

namespace fs = std::filesystem;

namespace wmr {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Scenario Paper(const std::string& name, std::vector<std::string> sets = {}) {
  return LoadScenarioFile(std::string(WMR_SOURCE_DIR) + "/configs/paper/" + name + ".yaml", sets);
}

volatile double g_sink;  // keeps measured results alive

// Records the torques and disturbance applied at every physics step, so that bare mj_step can
// replay the very same trajectory (same contacts, same solver work).
struct InputRecorder final : StepListener {
  std::vector<WheelTorques> tau;
  std::vector<Vec3> dist;
  void OnStep(const StepInfo& i) override {
    tau.push_back(i.applied);
    dist.push_back(i.disturbance);
  }
};

// Contexts along a real closed-loop run: states and references of the sine scenario.
std::vector<ControlContext> Contexts(const Scenario& s) {
  auto plant = MakeAnalyticPlant(s);
  auto c = MakeController(s);
  const RunResult r = Simulate(s, *plant, *c);
  std::vector<ControlContext> out;
  const auto col = [&](const char* n) { return r.Column(n); };
  const auto t = col("t"), x = col("x"), y = col("y"), th = col("theta"), vx = col("vx"), vy = col("vy"),
             w = col("omega"), xd = col("xd"), yd = col("yd"), thd = col("thetad");
  const Reference ref(s.reference);
  for (std::size_t i = 0; i < t.size(); ++i) {
    ControlContext ctx;
    ctx.t = t[i];
    ctx.dt = s.time.control_period;
    ctx.state = {x[i], y[i], th[i], vx[i], vy[i], w[i]};
    ctx.ref = ref.Sample(t[i]);
    ctx.ref.theta = thd[i];
    out.push_back(ctx);
  }
  return out;
}

struct Process {
  int status = -1;
  double seconds = 0;
};

Process Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto t0 = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", 1);
    if (null >= 0) {
      dup2(null, 1);
      dup2(null, 2);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  Process p;
  waitpid(pid, &p.status, 0);
  p.seconds = Seconds(t0, Clock::now());
  return p;
}

// A copy of models/scene.xml whose offscreen buffer is exactly WxH without multisampling, so
// both renderers draw into the same buffer at the same quality.
std::string BenchScene(const fs::path& dir, int w, int h) {
  const fs::path models = fs::path(MujocoModelPath(Scenario{})).parent_path();
  std::ifstream in(models / "scene.xml");
  std::stringstream buf;
  buf << in.rdbuf();
  std::string xml = buf.str();
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = xml.find(from);
    if (at == std::string::npos) throw std::runtime_error("bench: models/scene.xml lacks '" + from + "'");
    xml.replace(at, from.size(), to);
  };
  // MJCF includes resolve against the including file's folder: the robot goes beside it
  fs::copy_file(models / "wmr3.xml", dir / "wmr3.xml", fs::copy_options::overwrite_existing);
  replace("offwidth=\"1920\" offheight=\"1080\"",
          "offwidth=\"" + std::to_string(w) + "\" offheight=\"" + std::to_string(h) + "\"");
  replace("offsamples=\"4\"", "offsamples=\"0\"");
  const fs::path out = dir / "bench-scene.xml";
  std::ofstream(out) << xml;
  return out.string();
}

}  // namespace

namespace {
// A fresh private directory (mkdtemp), removed with its contents when it goes out of scope.
class TempDir {
 public:
  explicit TempDir(const std::string& stem) {
    std::string tmpl = (fs::temp_directory_path() / (stem + "-XXXXXX")).string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary directory: " + tmpl);
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Ctrl-C / SIGTERM end the bench between measurements.
void StopPoint() {
  if (const int sig = StopRequested()) throw std::runtime_error("interrupted by signal " + std::to_string(sig));
}
}  // namespace

std::vector<BenchFigure> RunBench(const BenchOptions& o) {
  std::vector<BenchFigure> figs;
  const int reps = o.quick ? 1 : 5;
  const Scenario sine = Paper("sine", o.quick ? std::vector<std::string>{"time.duration=2"} : std::vector<std::string>{});

  StopPoint();
  // 1. controllers and the FTDO: ns per control step along a real trajectory
  {
    const auto ctxs = Contexts(sine);
    const int passes = o.quick ? 2 : 50;
    for (const auto& name : ControllerNames()) {
      Scenario s = sine;
      s.controller = name;
      std::vector<double> ns;
      for (int r = 0; r < reps; ++r) {
      StopPoint();
        auto c = MakeController(s);
        const auto t0 = Clock::now();
        double acc = 0;
        for (int p = 0; p < passes; ++p)
          for (const auto& ctx : ctxs) acc += c->Compute(ctx).u1;
        ns.push_back(1e9 * Seconds(t0, Clock::now()) / (passes * ctxs.size()));
        g_sink = acc;
      }
      figs.push_back({"controller " + name, Median(ns), "ns/step", 0, false, "Compute() along the sine run"});
    }
    std::vector<double> ns;
    for (int r = 0; r < reps; ++r) {
      StopPoint();
      Ftdo f(sine.observer);
      f.Reset(ctxs[0].state);
      const auto t0 = Clock::now();
      for (int p = 0; p < passes; ++p)
        for (const auto& ctx : ctxs) f.Update(sine.robot, ctx.state, {0.1, 0.01}, 1e-3);
      ns.push_back(1e9 * Seconds(t0, Clock::now()) / (passes * ctxs.size()));
      g_sink = f.Estimate()[0];
    }
    figs.push_back({"FTDO update", Median(ns), "ns/step", 0, false, "three axes"});
  }

  StopPoint();
  // 2. analytic closed loop with and without logging
  {
    Scenario logged = sine, quiet = sine;
    logged.controller = quiet.controller = "ahftsmc";
    quiet.time.log_period = quiet.time.duration;
    std::vector<double> a, b;
    for (int r = 0; r < reps; ++r)
      for (auto* s : {&logged, &quiet}) {
        auto p = MakeAnalyticPlant(*s);
        auto c = MakeController(*s);
        const auto t0 = Clock::now();
        const RunResult res = Simulate(*s, *p, *c);
        (s == &logged ? a : b).push_back(s->time.duration / Seconds(t0, Clock::now()));
        g_sink = res.metrics.axis[0].rmse;
      }
    figs.push_back({"analytic loop, logging every 10 ms", Median(a), "sim s / wall s", 0, true, "sine, ahftsmc"});
    figs.push_back({"analytic loop, no logging", Median(b), "sim s / wall s", 0, true, "sine, ahftsmc"});
  }

  StopPoint();
  // 3. MuJoCo: the full loop against bare mj_step replaying the same inputs from the same state
  {
    Scenario s = sine;
    s.controller = "ahftsmc";
    s.plant.type = "mujoco";
    const long steps = StepRatio(s.time.duration, s.time.physics_step);
    InputRecorder inputs;
    {
      MujocoPlant p(s);
      auto c = MakeController(s);
      Simulate(s, p, *c, &inputs);
    }
    std::vector<double> full, bare;
    for (int r = 0; r < reps; ++r) {
      StopPoint();
      {
        MujocoPlant p(s);
        auto c = MakeController(s);
        const auto t0 = Clock::now();
        const RunResult res = Simulate(s, p, *c);
        full.push_back(steps / Seconds(t0, Clock::now()));
        g_sink = res.metrics.axis[0].rmse;
      }
      {
        MujocoPlant p(s);
        mjModel* m = const_cast<mjModel*>(p.model());
        mjData* d = mj_makeData(m);
        mj_copyData(d, m, p.data());
        const int chassis = mj_name2id(m, mjOBJ_BODY, "chassis");
        const double mass = p.Totals().mass, inertia = p.Totals().yaw_inertia;
        const auto t0 = Clock::now();
        for (long k = 0; k < steps; ++k) {
          d->ctrl[0] = inputs.tau[k].right;
          d->ctrl[1] = inputs.tau[k].left;
          double* f = d->xfrc_applied + 6 * chassis;
          f[0] = mass * inputs.dist[k][0];
          f[1] = mass * inputs.dist[k][1];
          f[5] = inertia * inputs.dist[k][2];
          mj_step(m, d);
        }
        bare.push_back(steps / Seconds(t0, Clock::now()));
        mj_deleteData(d);
      }
    }
    figs.push_back({"MuJoCo full loop", Median(full), "steps/s", 0, true, "controller, observer, disturbances, logging"});
    figs.push_back({"MuJoCo bare mj_step", Median(bare), "steps/s", 0, true,
                    "same model, state and per-step inputs, replayed"});
    std::vector<double> ratio;
    for (int r = 0; r < reps; ++r) ratio.push_back(full[r] / bare[r]);
    figs.push_back({"MuJoCo full loop / bare mj_step", Median(ratio), "ratio", 0.95, true,
                    "median of paired repetitions; control every physics step (1 ms)"});
    // the same with the controller and observer every 2 ms: shows how much of the gap they are
    Scenario s2 = s;
    s2.time.control_period = 2 * s.time.physics_step;
    std::vector<double> full2;
    for (int r = 0; r < reps; ++r) {
      StopPoint();
      MujocoPlant p(s2);
      auto c = MakeController(s2);
      const auto t0 = Clock::now();
      const RunResult res = Simulate(s2, p, *c);
      full2.push_back(steps / Seconds(t0, Clock::now()));
      g_sink = res.metrics.axis[0].rmse;
    }
    figs.push_back({"MuJoCo full loop, control every 2 ms / bare mj_step", Median(full2) / Median(bare), "ratio", 0,
                    true, "bare replay of the 1 ms run's inputs (comparable solver work)"});
  }

  StopPoint();
  // 4. rendering + encoding at 640x480 against MuJoCo's record sample
  {
    const TempDir tmp("wmr-bench");
    const fs::path& dir = tmp.path();
    const int w = 640, h = 480;
    const double fps = 30, duration = o.quick ? 1.0 : 10.0;
    const std::string scene = BenchScene(dir, w, h);
    const long frames = static_cast<long>(std::floor(duration * fps)) + 1;
    Scenario full = Paper("sine", {"time.duration=" + std::to_string(duration)});
    full.controller = "ahftsmc";
    full.plant.type = "mujoco";
    full.plant.model = scene;
    full.video.width = w;
    full.video.height = h;
    full.video.fps = fps;
    Scenario same = full;  // the sample's scene content: the model and a text overlay only
    same.video.ghost = same.video.trail = same.video.path = false;
    // an "ffmpeg" that takes the frames and discards them: separates encoding from rendering
    const fs::path discard = dir / "discard-ffmpeg";
    std::ofstream(discard) << "#!/bin/sh\nfor a; do last=\"$a\"; done\ncat > /dev/null\n: > \"$last\"\n";
    fs::permissions(discard, fs::perms::owner_all);
    const char* env = std::getenv("WMR_FFMPEG");
    const std::string saved = env ? env : "";
    const std::string record = WMR_RECORD_BIN;
    std::vector<double> ours_same, ours_full, ours_discard, theirs;
    for (int r = 0; r < reps; ++r) {
      StopPoint();
      auto render = [&](const Scenario& s) {
        const auto t0 = Clock::now();
        RunWithVideo(s, (dir / "bench.mp4").string(), false);
        return frames / Seconds(t0, Clock::now());
      };
      ours_same.push_back(render(same));
      if (!record.empty() && fs::exists(record)) {
        const Process p = Spawn({record, scene, std::to_string(duration), std::to_string(fps), "/dev/null"});
        if (p.status == 0 || (WIFEXITED(p.status) && WEXITSTATUS(p.status) == 1))  // the sample returns 1
          theirs.push_back(frames / p.seconds);
      }
      ours_full.push_back(render(full));
      setenv("WMR_FFMPEG", discard.c_str(), 1);
      ours_discard.push_back(render(same));
      if (env) setenv("WMR_FFMPEG", saved.c_str(), 1);
      else unsetenv("WMR_FFMPEG");
    }
    figs.push_back({"render + encode, ours, sample's scene", Median(ours_same), "frames/s", 0, true,
                    "640x480, fast defaults, follow camera, overlay; H.264 by ffmpeg beside it"});
    figs.push_back({"render + encode, ours, with path, trail, ghost", Median(ours_full), "frames/s", 0, true,
                    "what tools/run.sh renders"});
    figs.push_back({"render, ours, frames discarded (no encoding)", Median(ours_discard), "frames/s", 0, true,
                    "sample's scene; isolates the encoder's cost"});
    if (!theirs.empty()) {
      figs.push_back({"render + raw write, MuJoCo record (OSMesa)", Median(theirs), "frames/s", 0, true,
                      "same scene, size and quality, no depth readback, raw RGB to /dev/null, no encoding"});
      std::vector<double> ratio;
      for (std::size_t r = 0; r < std::min(ours_same.size(), theirs.size()); ++r) ratio.push_back(ours_same[r] / theirs[r]);
      figs.push_back({"rendering, ours (encoded) / record sample (raw)", Median(ratio), "ratio", 1.0, true,
                      "like-for-like scene; median of paired repetitions"});
      ratio.clear();
      for (std::size_t r = 0; r < std::min(ours_discard.size(), theirs.size()); ++r)
        ratio.push_back(ours_discard[r] / theirs[r]);
      figs.push_back({"rendering, ours (not encoded) / record sample (raw)", Median(ratio), "ratio", 0, true,
                      "the renderers alone"});
    } else {
      figs.push_back({"rendering, ours (encoded) / record sample (raw)", std::nan(""), "ratio", 1.0, true,
                      "record sample not built (libmujoco-samples missing)"});
    }
  }

  StopPoint();
  // 5. wmr compare of the paper matrix: --jobs 1 against --jobs N
  {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int n = o.jobs > 0 ? o.jobs : cores;
    const TempDir tmp("wmr-bench-cmp");
    const fs::path& dir = tmp.path();
    std::vector<double> serial, parallel;
    for (int r = 0; r < (o.quick ? 1 : 3); ++r)
      for (int jobs : {1, n}) {
        StopPoint();
        CompareOptions c;
        c.configs = {std::string(WMR_SOURCE_DIR) + "/configs/paper/line.yaml",
                     std::string(WMR_SOURCE_DIR) + "/configs/paper/sine.yaml"};
        if (o.quick) c.sets = {"time.duration=2"};
        c.jobs = jobs;
        c.out = (dir / ("j" + std::to_string(jobs))).string();
        c.force = true;
        const auto t0 = Clock::now();
        RunCompare(c);
        (jobs == 1 ? serial : parallel).push_back(Seconds(t0, Clock::now()));
      }
    std::vector<double> speedup;
    for (std::size_t r = 0; r < serial.size(); ++r) speedup.push_back(serial[r] / parallel[r]);
    figs.push_back({"compare, --jobs 1", Median(serial), "s", 0, false, "paper matrix, 16 runs"});
    figs.push_back({"compare, --jobs " + std::to_string(n), Median(parallel), "s", 0, false, "paper matrix, 16 runs"});
    figs.push_back({"compare speed-up, jobs 1 / jobs " + std::to_string(n), Median(speedup), "x", 0.9 * n, true,
                    "target 0.9 x " + std::to_string(n) + " jobs on " + std::to_string(cores) + " cores"});
  }
  return figs;
}

std::string FormatBenchTable(const std::vector<BenchFigure>& figures) {
  std::ostringstream s;
  s << "| figure | value | unit | target | |\n|---|---|---|---|---|\n";
  for (const auto& f : figures) {
    char v[32];
    std::snprintf(v, sizeof v, std::abs(f.value) >= 100 ? "%.0f" : "%.3g", f.value);
    s << "| " << f.name << " | " << v << " | " << f.unit << " | ";
    if (f.target != 0) s << (f.higher_is_better ? ">= " : "<= ") << f.target;
    s << " | " << (f.target == 0 ? "" : (std::isfinite(f.value) ? (f.ok() ? "met" : "MISSED") : "n/a")) << " |\n";
  }
  return s.str();
}

std::string FormatBenchJson(const std::vector<BenchFigure>& figures, const BenchOptions& o) {
  nlohmann::json j;
  j["quick"] = o.quick;
  j["cores"] = std::thread::hardware_concurrency();
  for (const auto& f : figures) {
    nlohmann::json e = {{"name", f.name}, {"unit", f.unit}, {"note", f.note}};
    e["value"] = std::isfinite(f.value) ? nlohmann::json(f.value) : nlohmann::json(nullptr);
    if (f.target != 0) {
      e["target"] = f.target;
      e["met"] = std::isfinite(f.value) ? nlohmann::json(f.ok()) : nlohmann::json(nullptr);
    }
    j["figures"].push_back(e);
  }
  return j.dump(2) + "\n";
}

}  // namespace wmr
