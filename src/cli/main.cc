// wmr: the thin command line. Parse, load, call the library, print.
// Exit codes, the same for every verb (docs/cli.md): 0 success; 1 a run that failed (divergence,
// a limit, an engine error) or an I/O error while working; 2 usage or configuration error
// (nothing run); 128 + N interrupted by signal N.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench.h"
#include "compare.h"
#include "controller_registry.h"
#include "python_controllers.h"
#include "indices.h"
#include "listing.h"
#include "motor.h"
#include "mujoco_plant.h"
#include "output.h"
#include "plants.h"
#include "pool.h"
#include "progress.h"
#include "runner.h"
#include "safe_output.h"
#include "scenario_yaml.h"
#include "sweep.h"
#include "encoder.h"
#include "video_run.h"
#include "view.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

namespace {

constexpr int kOk = 0, kRunFailed = 1, kUsage = 2;

// SIGINT / SIGTERM: before a command writes anything (loading, validation) it ends the process
// at once; then the first asks every run to stop at its next step (results so far are written,
// marked incomplete, atomically), and a second one ends the process at once.
extern "C" void OnSignal(int sig) {
  if (!wmr::WritingBegun()) _exit(128 + sig);
  if (wmr::StopRequested()) {
    wmr::UnlinkPartialVideos();
    _exit(128 + sig);
  }
  wmr::RequestStop(sig);
}

void InstallSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// Exit code of a finished command: 128 + signal when interrupted.
int Interrupted(int code) { return wmr::StopRequested() ? 128 + wmr::StopRequested() : code; }

// An error of the input (2) or of the environment (1) that stopped a sweep or a compare.
int ExternalExit(const wmr::ExternalError& e) {
  return Interrupted(e.cause() == wmr::ExternalError::Cause::kInput ? kUsage : kRunFailed);
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool Contains(const std::vector<std::string>& v, const std::string& x) {
  for (const auto& y : v)
    if (y == x) return true;
  return false;
}

// Every name in `names` is one of `valid`; otherwise says which is not, and the valid ones.
bool KnownNames(const std::string& where, const std::string& what, const std::vector<std::string>& names,
                const std::vector<std::string>& valid) {
  for (const auto& n : names)
    if (!Contains(valid, n)) {
      std::cerr << where << ": unknown " << what << " '" << n << "' (valid: " << Join(valid) << ")\n";
      return false;
    }
  return true;
}

// -q / -v of every verb.
struct Common {
  bool quiet = false, verbose = false;
};

struct RunArgs {
  std::string config, plant, controller, out, video;
  std::vector<std::string> sets, overlays;
  bool force = false, out_given = false;
};

// The motors' line at the wheel (robot.motor), and a warning when another robot read from a model
// (its mass or wheels not the built-in robot's) runs with the built-in robot's motor (the defaults).
void PrintMotorLine(const wmr::Scenario& s, bool quiet) {
  const wmr::MotorParams& m = s.robot.motor;
  if (!m.enabled) return;
  const wmr::MotorParams builtin;
  const wmr::RobotParams builtin_robot;
  const bool other_robot = s.robot.from_model && (s.robot.mass != builtin_robot.mass ||
                                                  s.robot.wheel_radius != builtin_robot.wheel_radius ||
                                                  s.robot.half_track != builtin_robot.half_track);
  if (other_robot && m.stall_torque == builtin.stall_torque && m.no_load_speed == builtin.no_load_speed &&
      m.peak_torque == builtin.peak_torque)
    std::cerr << "warning: robot.motor: the robot comes from plant.model but its motor is the built-in robot's "
                 "(the defaults of robot.motor); set its own stall_torque, no_load_speed and peak_torque\n";
  if (quiet) return;
  // the full torque limit is available up to the speed where the line meets it
  const double full = std::min(m.peak_torque, s.robot.torque_limit);
  const double up_to = full < m.stall_torque ? m.no_load_speed * (1 - full / m.stall_torque) : 0;
  char line[256];
  std::snprintf(line, sizeof line,
                "  motors: stall %.4g N m, no-load %.4g rad/s (%.3g m/s), current limit %.4g N m; full torque "
                "%.4g N m up to %.3g m/s\n",
                m.stall_torque, m.no_load_speed, m.no_load_speed * s.robot.wheel_radius, m.peak_torque,
                std::min(full, m.stall_torque), up_to * s.robot.wheel_radius);
  std::cout << line;
}

// The MuJoCo plant's contact options and each driven wheel's static traction beside the torque
// limit (models/README.md, Traction); a limit above a wheel's traction is a warning on stderr.
void PrintTraction(const wmr::Scenario& s, const Common& c) {
  const auto traction = wmr::StaticTraction(s);
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return std::string(b);
  };
  if (!c.quiet) {
    std::cout << "  contact: " << wmr::ContactOptions(s) << "\n  static traction mu N r:";
    const char* sides[2] = {"right", "left"};
    for (int w = 0; w < 2; ++w)
      std::cout << (w ? ";" : "") << " " << sides[w] << " " << num(traction[w].Limit()) << " N m (mu " << num(traction[w].mu)
                << ", N " << num(traction[w].load) << " N, r " << num(traction[w].radius) << " m)";
    std::cout << "; robot.torque_limit " << num(s.robot.torque_limit) << " N m\n";
  }
  // the motor line acts as damping evaluated at the step's start: on a sliding wheel, with only
  // its own inertia, it is stable while physics_step x slope / J < 2 (and free of step-to-step
  // reversals below 1)
  const wmr::MotorParams& m = s.robot.motor;
  if (m.enabled) {
    const double slope = m.stall_torque / m.no_load_speed + m.viscous_friction + m.coulomb_friction / wmr::Motors::kCoulombZone;
    const double J = std::min(traction[0].spin_inertia, traction[1].spin_inertia);
    const double dt = s.time.physics_step, number = dt * slope / J;
    if (number >= 1)
      std::cerr << "warning: robot.motor: a sliding wheel's speed would swing from step to step: time.physics_step x "
                   "the motor line's slope / the wheel's spin inertia = "
                << num(dt) << " x " << num(slope) << " / " << num(J) << " = " << num(number)
                << " (>= 1); a physics step of at most " << num(J / slope)
                << " s, or an armature on the wheel joints (a geared motor's rotor inertia times the gear ratio "
                   "squared) of at least "
                << num(dt * slope) << " kg m^2, keeps it stable\n";
  }
  for (int w = 0; w < 2; ++w)
    if (s.robot.torque_limit > traction[w].Limit())
      std::cerr << "warning: robot.torque_limit " << num(s.robot.torque_limit) << " N m exceeds the " << (w ? "left" : "right")
                << " wheel's static traction " << num(traction[w].Limit())
                << " N m: at full torque from rest that wheel slides (models/README.md, Traction)\n";
}

int CmdValidate(const std::string& config, const std::vector<std::string>& sets,
                const std::vector<std::string>& overlays, bool print, const Common& c) {
  try {
    const wmr::Scenario s = wmr::LoadScenarioFile(config, sets, overlays);
    if (print) {
      std::cout << wmr::EmitScenario(s);
      return kOk;
    }
    if (!c.quiet)
      std::cout << config << ": ok (" << s.name << ", controller " << s.controller << ", plant " << s.plant.type
                << ")\n";
    if (s.plant.type == wmr::kMujocoPlant) PrintTraction(s, c);
    PrintMotorLine(s, c.quiet);
    return kOk;
  } catch (const wmr::ModelError& e) {
    std::cerr << config << ": " << e.what() << "\n";
    return kUsage;
  } catch (const wmr::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return kUsage;
  }
}

// The registry's indices (indices.h) on their lines, each line's pieces in their places: an axis
// line starts with its axis; the first line ends with `first_suffix`; a line with nothing to
// show (-v only) is left out.
void PrintIndexLines(const wmr::Metrics& m, bool verbose, const char* first_suffix) {
  using wmr::TextLine;
  const std::pair<TextLine, const char*> lines[] = {{TextLine::kX, "x"}, {TextLine::kY, "y"},
                                                    {TextLine::kTheta, "theta"}, {TextLine::kPosition, nullptr},
                                                    {TextLine::kPrimary, nullptr}, {TextLine::kActuation, nullptr}};
  bool first = true;
  for (const auto& [line, axis] : lines) {
    std::vector<const wmr::IndexInfo*> on;
    for (const auto& index : wmr::Indices())
      if (index.text.line == line && (verbose || !index.text.verbose_only)) on.push_back(&index);
    if (on.empty()) continue;
    std::stable_sort(on.begin(), on.end(), [](auto* a, auto* b) { return a->text.at < b->text.at; });
    std::string text = "  ";
    if (axis) text += std::string(axis) + std::string(5 - std::min<std::size_t>(5, std::strlen(axis)), ' ') + " ";
    for (std::size_t i = 0; i < on.size(); ++i) {
      const std::optional<double> v = wmr::IndexValue(*on[i], m);
      char piece[160];
      if (v) std::snprintf(piece, sizeof piece, on[i]->text.format.c_str(), *v * on[i]->text.scale);
      text += (i ? "  " : "") + (v ? std::string(piece) : on[i]->text.unset);
    }
    std::printf("%s%s\n", text.c_str(), first ? first_suffix : "");
    first = false;
  }
}

void PrintRun(const wmr::Scenario& s, const wmr::RunResult& r, const std::string& out, const std::string& video,
              bool verbose) {
  std::printf("%s: %s on %s, %.3g s simulated in %.3g s -> %s\n", s.name.c_str(), s.controller.c_str(),
              s.plant.type.c_str(), r.metrics.duration, r.wall_time, out.c_str());
  if (!video.empty()) std::printf("  video -> %s\n", video.c_str());
  if (!(r.metrics.duration > 0)) {  // indices over no time are no indices
    std::printf("  no indices: the run stopped before its first step\n");
    return;
  }
  const char* over = r.complete ? "" : " (incomplete run: indices over the time simulated)";
  PrintIndexLines(r.metrics, verbose, over);
}

// Every output check of `wmr run`, before any work. Throws wmr::OutputError.
void CheckRunOutputs(const RunArgs& a, const std::string& out, std::filesystem::path& target,
                     std::filesystem::path& video) {
  target = wmr::ResolveOutput(out, "--out");
  wmr::CheckReplaceable(target, a.force, out, "run");
  if (a.video.empty()) return;
  video = wmr::ResolveOutput(a.video, "--video");
  wmr::CheckReplaceableFile(video, a.force, a.video);
  if (!std::filesystem::is_directory(video.parent_path()))
    throw wmr::OutputError("the folder of --video " + a.video + " does not exist");
  if (wmr::PathsOverlap(video, target))
    throw wmr::OutputError("--video " + a.video + " lies inside --out " + out +
                           ", which the run replaces: put it elsewhere (a run directory has no video.mp4 of its own)");
}

// Runs the scenario into a staging folder, commits it, then moves the video into place.
// Returns -1 on success, else the exit code (the error printed).
int RunAndCommit(const RunArgs& a, const wmr::Scenario& s, std::unique_ptr<wmr::Plant> plant,
                 wmr::Controller& controller, const std::filesystem::path& target,
                 const std::filesystem::path& video, const std::string& out, wmr::RunResult& r,
                 bool& video_written, bool quiet) {
  // the video is finished under a hidden name and moved to --video only once the run directory
  // is in place: a run that fails to commit leaves no video and overwrites none
  const std::filesystem::path video_tmp =
      video.empty() ? video
                    : video.parent_path() / ("." + video.filename().string() + ".wmr-run-" + std::to_string(::getpid()) + ".mp4");
  try {
    wmr::Staging stage(target, "run", out);
    wmr::CsvFileWriter csv((stage.dir() / "timeseries.csv").string());
    if (a.video.empty()) {
      r = wmr::Simulate(s, *plant, controller, nullptr, &csv);
    } else {
      plant.reset();
      r = wmr::RunWithVideo(s, video_tmp.string(), !quiet, &csv);
    }
    csv.Close();
    wmr::WriteRunFiles(stage.dir().string(), s, r);
    stage.Commit(a.force);
    if (!video_tmp.empty() && std::filesystem::is_regular_file(std::filesystem::symlink_status(video_tmp))) {
      if (::renameat2(AT_FDCWD, video_tmp.c_str(), AT_FDCWD, video.c_str(), a.force ? 0 : RENAME_NOREPLACE) != 0)
        throw std::runtime_error("cannot move the video to " + a.video + ": " + std::strerror(errno));
      video_written = true;
    }
  } catch (const wmr::OutputError& e) {
    if (!video_tmp.empty()) ::unlink(video_tmp.c_str());
    std::cerr << "wmr run: " << e.what() << "\n";
    return Interrupted(kUsage);
  } catch (const std::exception& e) {
    if (!video_tmp.empty()) ::unlink(video_tmp.c_str());
    std::cerr << "wmr run: " << e.what() << "\n";
    return Interrupted(kRunFailed);
  }
  return -1;
}

int CmdRun(const RunArgs& a, const Common& c) {
  if ((!a.controller.empty() && !KnownNames("wmr run", "controller", {a.controller}, wmr::ControllerNames())) ||
      (!a.plant.empty() && !KnownNames("wmr run", "or unavailable plant", {a.plant}, wmr::PlantNames())))
    return kUsage;
  // --controller and --plant are overrides like --set, so validation sees the final scenario
  std::vector<std::string> sets = a.sets;
  if (!a.controller.empty()) sets.push_back("controller=" + a.controller);
  if (!a.plant.empty()) sets.push_back("plant.type=" + a.plant);
  wmr::Scenario s;
  try {
    s = wmr::LoadScenarioFile(a.config, sets, a.overlays);
  } catch (const wmr::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return kUsage;
  }

  if (!a.video.empty() && s.plant.type != wmr::kMujocoPlant) {
    std::cerr << "wmr run: --video needs the mujoco plant (--plant mujoco); the scenario's plant is "
              << s.plant.type << "\n";
    return kUsage;
  }
  if (wmr::IsPythonController(s.controller)) {  // a run directory a Python controller wrote
    std::cerr << a.config << ": controller: " << s.controller << " is " << wmr::DescribePythonController(s.controller)
              << ", which only Python can run (wmr.run(scenario, controller=...)); --controller NAME runs a listed "
              << "one (" << Join(wmr::ControllerNames()) << ")\n";
    return kUsage;
  }
  std::unique_ptr<wmr::Plant> plant;
  std::unique_ptr<wmr::Controller> controller;
  try {
    plant = wmr::MakePlant(s);
    controller = wmr::MakeController(s);
  } catch (const wmr::ExternalError& e) {  // a model that validated but cannot be opened now: 1
    std::cerr << a.config << ": " << e.what() << "\n";
    return ExternalExit(e);
  } catch (const std::exception& e) {
    std::cerr << a.config << ": " << e.what() << "\n";
    return kUsage;
  }
  if (a.out_given && a.out.empty()) {
    std::cerr << "wmr run: --out is empty\n";
    return kUsage;
  }
  const std::string out =
      a.out.empty() ? "results/runs/" + s.name + "-" + s.controller + "-" + s.plant.type : a.out;
  std::filesystem::path target, video;
  try {
    CheckRunOutputs(a, out, target, video);
  } catch (const wmr::OutputError& e) {
    std::cerr << "wmr run: " << e.what() << "\n";
    return kUsage;
  }

  wmr::RunResult r;
  bool video_written = false;
  if (const int code = RunAndCommit(a, s, std::move(plant), *controller, target, video, out, r, video_written, c.quiet);
      code >= 0)
    return code;
  if (!c.quiet) PrintRun(s, r, out, video_written ? a.video : std::string(), c.verbose);
  if (!r.complete) {
    std::cerr << "wmr run: " << s.name << " stopped at t = " << r.failure_time << " s: " << r.failure
              << " (results so far in " << out << ", marked incomplete"
              << (a.video.empty() || !wmr::StopRequested() ? "" : "; no video written") << ")\n";
    return Interrupted(kRunFailed);
  }
  return kOk;
}

int CmdCompare(wmr::CompareOptions o, const Common& c) {
  if (!KnownNames("wmr compare", "controller", o.controllers, wmr::ControllerNames()) ||
      !KnownNames("wmr compare: --video-for", "controller", o.video_for, wmr::ControllerNames()) ||
      !KnownNames("wmr compare", "or unavailable plant", o.plants, wmr::PlantNames()))
    return kUsage;
  wmr::Progress progress("compare", "runs", wmr::Progress::ModeFor(c.quiet), c.verbose);
  o.progress = &progress;
  wmr::CompareResult r;
  try {
    r = wmr::RunCompare(o);
    progress.Finish();
  } catch (const wmr::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return kUsage;
  } catch (const wmr::OutputError& e) {
    std::cerr << "wmr compare: " << e.what() << "\n";
    return Interrupted(kUsage);
  } catch (const std::invalid_argument& e) {
    std::cerr << "wmr compare: " << e.what() << "\n";
    return kUsage;
  } catch (const wmr::ExternalError& e) {
    std::cerr << "wmr compare: " << e.what() << "\n";
    return ExternalExit(e);
  } catch (const std::exception& e) {
    std::cerr << "wmr compare: " << e.what() << "\n";
    return kRunFailed;
  }
  int complete = 0, failed = 0;
  for (const auto& run : r.runs) {
    if (run.ok && run.result.complete) {
      ++complete;
    } else {
      ++failed;
      std::cerr << "wmr compare: " << run.dir << ": "
                << (run.ok ? "stopped at t = " + std::to_string(run.result.failure_time) + " s: " + run.result.failure
                           : run.failure)
                << "\n";
    }
  }
  if (!c.quiet) {
    std::printf("%s", wmr::FormatTableMd(r).c_str());
    std::printf("\ncompare: %zu runs (%d complete, %d failed) in %.3g s -> %s/table.md\n", r.runs.size(), complete,
                failed, r.wall_time, o.out.c_str());
  }
  return Interrupted(failed ? kRunFailed : kOk);
}

int CmdBench(wmr::BenchOptions o, const std::string& json, bool force, const Common& c) {
  std::filesystem::path json_path;
  if (!json.empty()) {
    try {  // checked before the minutes of measuring
      json_path = wmr::ResolveOutput(json, "--json");
      wmr::CheckReplaceableFile(json_path, force, json);
      if (!std::filesystem::is_directory(json_path.parent_path()))
        throw wmr::OutputError("the folder of --json " + json + " does not exist");
    } catch (const wmr::OutputError& e) {
      std::cerr << "wmr bench: " << e.what() << "\n";
      return kUsage;
    }
  }
  std::vector<wmr::BenchFigure> figs;
  wmr::Progress progress("bench", "parts", wmr::Progress::ModeFor(c.quiet), c.verbose);
  o.progress = &progress;
  try {
    figs = wmr::RunBench(o);
    progress.Finish();
  } catch (const std::exception& e) {
    progress.Finish();
    std::cerr << "wmr bench: " << e.what() << "\n";
    return Interrupted(kRunFailed);
  }
  if (!c.quiet) std::printf("%s", wmr::FormatBenchTable(figs).c_str());
  if (!json.empty()) {
    try {
      wmr::WriteFileAtomic(json_path.string(), wmr::FormatBenchJson(figs, o));
    } catch (const std::exception& e) {
      std::cerr << "wmr bench: " << e.what() << "\n";
      return kRunFailed;
    }
  }
  return kOk;
}

int CmdSweep(wmr::SweepOptions o, const std::string& shard, const Common& c) {
  if (!shard.empty()) {
    int k = -1, n = 0;
    char extra;
    if (std::sscanf(shard.c_str(), "%d/%d%c", &k, &n, &extra) != 2 || n < 1 || k < 0 || k >= n) {
      std::cerr << "wmr sweep: --shard takes K/N with 0 <= K < N (e.g. 0/4), got '" << shard << "'\n";
      return kUsage;
    }
    o.shard = k;
    o.shards = n;
  }
  if (!KnownNames("wmr sweep", "controller", o.controllers, wmr::ControllerNames()) ||
      !KnownNames("wmr sweep", "or unavailable plant", o.plants, wmr::PlantNames()))
    return kUsage;
  wmr::Progress progress("sweep", "runs", wmr::Progress::ModeFor(c.quiet), c.verbose);
  o.progress = &progress;
  wmr::SweepOutcome r;
  try {
    r = wmr::RunSweep(o);
    progress.Finish();
  } catch (const wmr::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return kUsage;
  } catch (const wmr::OutputError& e) {
    std::cerr << "wmr sweep: " << e.what() << "\n";
    return kUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << "wmr sweep: " << e.what() << "\n";
    return kUsage;
  } catch (const wmr::ExternalError& e) {
    std::cerr << "wmr sweep: " << e.what() << "\n";
    return ExternalExit(e);
  } catch (const std::exception& e) {
    std::cerr << "wmr sweep: " << e.what() << "\n";
    return kRunFailed;
  }
  if (r.validating) {
    std::printf("sweep: interrupted while validating the draws: nothing written\n");
    return Interrupted(kRunFailed);
  }
  if (!c.quiet)
    std::printf("sweep: %ld runs in this shard, %ld already done, %ld run now (%ld failed) -> %s/results.jsonl\n",
                r.total, r.done_before, r.ran, r.failed, r.out.c_str());
  if (r.interrupted) {
    std::printf("sweep: interrupted; run the same command again to resume\n");
    return Interrupted(kRunFailed);
  }
  if (!c.quiet) std::printf("sweep: summary in %s/table.md\n", r.out.c_str());
  // the rule of every verb: a failed run is exit 1 (its line is in results.jsonl all the same)
  if (const long failed = r.failed + r.failed_before; failed > 0) {
    std::cerr << "wmr sweep: " << failed << " of " << r.total << " runs failed (\"complete\": false in "
              << r.out << "/results.jsonl; failure rates in table.md)\n";
    return kRunFailed;
  }
  return kOk;
}

int CmdMerge(const std::vector<std::string>& dirs, const std::string& out, bool force, const Common& c) {
  try {
    wmr::MergeSweeps(dirs, out, force);
  } catch (const wmr::OutputError& e) {
    std::cerr << "wmr merge: " << e.what() << "\n";
    return kUsage;
  } catch (const std::exception& e) {
    std::cerr << "wmr merge: " << e.what() << "\n";
    return kRunFailed;
  }
  if (!c.quiet)
    std::printf("merge: %zu shard directories -> %s/results.jsonl, %s/table.md\n", dirs.size(), out.c_str(),
                out.c_str());
  return kOk;
}

// Every subcommand's options, filled by the parser.
struct ViewArgs {
  std::string target, plant, controller, screenshot;
  std::vector<std::string> sets;
  double at = 0;
  bool force = false;
};

// wmr check-output: the output contract for the Python tools (tools/tool_output.py).
struct CheckOutputArgs {
  std::string path, kind = "file", as = "--out";
  bool force = false, create = false;
};

struct Args {
  RunArgs run;
  ViewArgs view;
  std::string vconfig;
  std::vector<std::string> vsets, voverlays;
  bool vprint = false;
  wmr::CompareOptions cmp;
  wmr::BenchOptions bench;
  std::string bench_json;
  bool bench_force = false;
  wmr::SweepOptions sweep;
  std::string sweep_shard;
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  bool merge_force = false;
  bool list_json = false;
  CheckOutputArgs check;
  Common common;  // -q / -v: only the one verb that runs sets them
};

// The scenario `wmr view` shows: a run directory's own (replayed as it was), or a config with
// overrides, on the mujoco plant. Returns false after printing why not.
bool ViewScenario(const ViewArgs& a, wmr::ViewOptions& o) {
  std::error_code ec;
  if (std::filesystem::is_directory(a.target, ec)) {
    if (!a.sets.empty() || !a.plant.empty() || !a.controller.empty()) {
      std::cerr << "wmr view: " << a.target << " is a run directory, replayed as it ran: --set, --plant and "
                << "--controller apply to a scenario file\n";
      return false;
    }
    const auto dir = std::filesystem::path(a.target);
    o.replay_csv = dir / "timeseries.csv";
    if (!std::filesystem::is_regular_file(dir / "scenario.yaml") || !std::filesystem::is_regular_file(o.replay_csv)) {
      std::cerr << "wmr view: " << a.target << " is not a run directory (no scenario.yaml and timeseries.csv)\n";
      return false;
    }
    o.scenario = wmr::LoadScenarioFile((dir / "scenario.yaml").string());
    if (wmr::IsPythonController(o.scenario.controller)) {
      std::cerr << "wmr view: " << a.target << " is a run of " << wmr::DescribePythonController(o.scenario.controller)
                << ", which the viewer cannot replay (it runs listed controllers only); its files are the record of "
                << "the run: plot them, or view its scenario.yaml with --controller NAME\n";
      return false;
    }
  } else {
    std::vector<std::string> sets = a.sets;
    if (!a.controller.empty()) sets.push_back("controller=" + a.controller);
    sets.push_back("plant.type=" + (a.plant.empty() ? std::string(wmr::kMujocoPlant) : a.plant));
    o.scenario = wmr::LoadScenarioFile(a.target, sets);
  }
  if (o.scenario.plant.type != wmr::kMujocoPlant) {
    const std::string who = a.plant.empty() ? a.target : "--plant " + a.plant;
    std::cerr << "wmr view: the window shows the mujoco plant only; " << who << " chose " << o.scenario.plant.type
              << "\n";
    return false;
  }
  return true;
}

int CmdView(const ViewArgs& a, bool at_given, bool quiet) {
  if ((!a.controller.empty() && !KnownNames("wmr view", "controller", {a.controller}, wmr::ControllerNames())) ||
      (!a.plant.empty() && !KnownNames("wmr view", "or unavailable plant", {a.plant}, wmr::PlantNames())))
    return kUsage;
  wmr::ViewOptions o;
  try {
    if (!ViewScenario(a, o)) return kUsage;
  } catch (const wmr::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return kUsage;
  }
  if (at_given != !a.screenshot.empty() || (at_given && !(a.at >= 0 && a.at <= o.scenario.time.duration))) {
    std::cerr << "wmr view: --screenshot FILE and --at T go together, with 0 <= T <= time.duration ("
              << o.scenario.time.duration << " s)\n";
    return kUsage;
  }
  if (a.force && a.screenshot.empty()) {
    std::cerr << "wmr view: --force replaces an existing --screenshot file; it takes --screenshot FILE --at T\n";
    return kUsage;
  }
  o.at = a.at;
  o.force = a.force;
  o.quiet = quiet;
  try {
    if (!a.screenshot.empty()) {
      o.screenshot = wmr::ResolveOutput(a.screenshot, "--screenshot");
      wmr::CheckReplaceableFile(o.screenshot, a.force, a.screenshot);
      if (!std::filesystem::is_directory(o.screenshot.parent_path()))
        throw wmr::OutputError("the folder of --screenshot " + a.screenshot + " does not exist");
    }
  } catch (const wmr::OutputError& e) {
    std::cerr << "wmr view: " << e.what() << "\n";
    return kUsage;
  }
  if (const std::string why = wmr::NoDisplayReason(); !why.empty()) {
    std::cerr << "wmr view: " << why << "\n";
    return kUsage;
  }
  try {
    return Interrupted(wmr::RunView(o));
  } catch (const wmr::ModelError& e) {
    std::cerr << a.target << ": " << e.what() << "\n";
    return ExternalExit(e);
  } catch (const std::exception& e) {
    std::cerr << "wmr view: " << e.what() << "\n";
    return Interrupted(kRunFailed);
  }
}

// -q and -v, on every verb.
void AddCommon(CLI::App* cmd, Common& c) {
  auto* q = cmd->add_flag("-q,--quiet", c.quiet, "Print nothing but errors and failed runs (no progress, no summary)");
  cmd->add_flag("-v,--verbose", c.verbose, "Say more: every index (run), a line per finished run (compare, sweep), "
                                           "a line per part (bench)")
      ->excludes(q);
}

// A list option of names, comma- or space-separated (see JoinLists).
CLI::Option* AddNames(CLI::App* cmd, const std::string& name, std::vector<std::string>& v, const std::string& help) {
  return cmd->add_option(name, v, help + "; comma- or space-separated")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->type_name("NAME[,NAME...]");
}

CLI::App* AddView(CLI::App& app, ViewArgs& v) {
  auto* cmd = app.add_subcommand("view", "Watch a scenario live in a window (mujoco), or replay a run directory");
  cmd->add_option("target", v.target, "Scenario YAML file (run live), or a run directory (replayed and checked)")
      ->required();
  cmd->add_option("--plant", v.plant, "Plant (the window shows mujoco, the default here)");
  cmd->add_option("--controller", v.controller, "Controller: " + Join(wmr::ControllerNames()) + " (default: the scenario's)");
  cmd->add_option("--set", v.sets, "Override a scenario key (repeatable)")->allow_extra_args(false);
  cmd->add_option("--screenshot", v.screenshot, "Scripted: write a PNG of the window at --at T, then exit");
  cmd->add_option("--at", v.at, "Simulated time [s] of the --screenshot");
  cmd->add_flag("--force", v.force, "Replace an existing --screenshot file");
  return cmd;
}

// A count on the command line is written as in a sweep file: decimal digits, no sign, no leading
// zero (CLI11 alone reads 010 as octal 8, 0x10 as 16 and +5 as 5; 1e3 is no count).
const CLI::Validator kDecimal(
    [](std::string& v) -> std::string {
      const bool digits = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
      if (digits && (v == "0" || v[0] != '0')) return {};
      return "'" + v + "' is not a whole number written in decimal digits (e.g. 16)";
    },
    "DECIMAL");

constexpr const char* kOverlayHelp =
    "YAML merged over the scenario before --set: maps key by key, scalars and lists replace (repeatable, in order)";

CLI::App* AddRun(CLI::App& app, RunArgs& run) {
  auto* cmd = app.add_subcommand("run", "Run one scenario and write its results directory");
  cmd->add_option("config", run.config, "Scenario YAML file")->required();
  cmd->add_option("--plant", run.plant, "Plant: " + Join(wmr::PlantNames()) + " (default: the scenario's)");
  cmd->add_option("--controller", run.controller,
                  "Controller: " + Join(wmr::ControllerNames()) + " (default: the scenario's)");
  cmd->add_option("-o,--out", run.out, "Output directory (default: results/runs/NAME-CONTROLLER-PLANT)");
  cmd->add_option("--set", run.sets, "Override a scenario key, e.g. --set time.duration=5 (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--overlay", run.overlays, kOverlayHelp)->allow_extra_args(false);
  cmd->add_option("--video", run.video, "Render the run to this MP4 (mujoco plant; settings: scenario's video:)");
  cmd->add_flag("--force", run.force, "Replace an existing output directory");
  return cmd;
}

CLI::App* AddValidate(CLI::App& app, Args& a) {
  auto* cmd = app.add_subcommand("validate", "Check a scenario file without running it");
  cmd->add_option("config", a.vconfig, "Scenario YAML file")->required();
  cmd->add_option("--set", a.vsets, "Override a scenario key (repeatable)")->allow_extra_args(false);
  cmd->add_option("--overlay", a.voverlays, kOverlayHelp)->allow_extra_args(false);
  cmd->add_flag("--print", a.vprint, "Print the fully resolved scenario: every key, its value and unit");
  return cmd;
}

CLI::App* AddCompare(CLI::App& app, wmr::CompareOptions& cmp) {
  cmp.out = "results/runs/compare";
  auto* cmd = app.add_subcommand(
      "compare", "Run scenarios x controllers x plants in parallel and write table.md, table.csv (and gap.md)");
  cmd->add_option("configs", cmp.configs, "Scenario YAML files")->required();
  AddNames(cmd, "--controllers", cmp.controllers, "Controllers (default: all: " + Join(wmr::ControllerNames()) + ")");
  AddNames(cmd, "--plants", cmp.plants, "Plants (default: all: " + Join(wmr::PlantNames()) + ")");
  cmd->add_option("-o,--out", cmp.out, "Output directory (default: results/runs/compare)");
  AddNames(cmd, "--video-for", cmp.video_for, "Controllers whose mujoco runs also write video.mp4");
  cmd->add_option("-j,--jobs", cmp.jobs, "Parallel runs (default: one per core)")
      ->check(kDecimal)
      ->check(CLI::Range(0, wmr::kMaxJobs));
  cmd->add_option("--set", cmp.sets, "Override a key in every scenario (repeatable)")->allow_extra_args(false);
  cmd->add_option("--overlay", cmp.overlays, kOverlayHelp)->allow_extra_args(false);
  cmd->add_flag("--force", cmp.force, "Replace an existing output directory");
  return cmd;
}

CLI::App* AddBench(CLI::App& app, Args& a) {
  auto* cmd = app.add_subcommand("bench", "Measure speed as ratios in one run (see results/PERFORMANCE.md)");
  cmd->add_option("--json", a.bench_json, "Also write the figures to this JSON file");
  cmd->add_flag("--force", a.bench_force, "Replace an existing --json file");
  cmd->add_flag("--quick", a.bench.quick, "Short (about half a minute on 2 cores): every figure produced, none meaningful (smoke test)");
  cmd->add_option("-j,--jobs", a.bench.jobs, "Parallel jobs for the compare speed-up (default: one per core)")
      ->check(kDecimal)
      ->check(CLI::Range(0, wmr::kMaxJobs));
  return cmd;
}

CLI::App* AddSweep(CLI::App& app, Args& a) {
  auto* cmd = app.add_subcommand("sweep", "Monte Carlo over scenario keys; resumable, shardable (JSON lines)");
  wmr::SweepOptions& s = a.sweep;
  cmd->add_option("sweep", s.file, "Sweep YAML file (configs/sweeps/)")->required();
  cmd->add_option("--draws", s.draws, "Number of draws, 1 to " + std::to_string(wmr::kMaxDraws) + " (default: the file's)")
      ->check(kDecimal)
      ->check(CLI::Range(1, wmr::kMaxDraws));
  AddNames(cmd, "--controllers", s.controllers, "Controllers (default: the file's)");
  AddNames(cmd, "--plants", s.plants, "Plants (default: the file's)");
  cmd->add_option("-o,--out", s.out, "Output directory (default: results/runs/sweep-NAME); reused to resume");
  cmd->add_option("-j,--jobs", s.jobs, "Parallel runs (default: one per core)")
      ->check(kDecimal)
      ->check(CLI::Range(0, wmr::kMaxJobs));
  cmd->add_option("--shard", a.sweep_shard, "Run only draws with index % N == K (K/N)");
  cmd->add_option("--overlay", s.overlays, kOverlayHelp)->allow_extra_args(false);
  return cmd;
}

CLI::App* AddMerge(CLI::App& app, Args& a) {
  auto* cmd = app.add_subcommand("merge", "Combine sweep shard directories, checking nothing is missing or doubled");
  cmd->add_option("dirs", a.merge_dirs, "Shard directories")->required();
  cmd->add_option("-o,--out", a.merge_out, "Merged output directory")->required();
  cmd->add_flag("--force", a.merge_force, "Replace an existing merged directory (one wmr wrote)");
  return cmd;
}

CLI::App* AddList(CLI::App& app, Args& a) {
  auto* cmd = app.add_subcommand("list", "List controllers, plants and reference types with every key, unit and default");
  cmd->add_flag("--json", a.list_json, "As JSON (what tools/*.py read)");
  return cmd;
}

// For scripts, not listed: whether PATH may be written as one output file (--kind file) or as a
// folder of named outputs of a kind (figures), by the rules every verb's --out follows. Prints
// the normalised path; a refusal is its message and exit 2.
CLI::App* AddCheckOutput(CLI::App& app, CheckOutputArgs& a) {
  auto* cmd = app.add_subcommand("check-output", "For scripts: may PATH be written as an output (the rules of --out)?");
  cmd->group("");  // not among the verbs of --help: tools/tool_output.py's
  cmd->add_option("path", a.path, "The output path")->required();
  cmd->add_option("--kind", a.kind, "file, or the kind of a folder of named outputs (figures, suite, evaluation)");
  cmd->add_option("--as", a.as, "The option the path was given with, for messages (default --out)");
  cmd->add_flag("--force", a.force, "An existing output may be replaced (a regular file, or a folder of that kind)");
  cmd->add_flag("--create", a.create, "Make the folder (with its marker) when absent");
  return cmd;
}

int CmdCheckOutput(const CheckOutputArgs& a) {
  // a tool writes one file, a folder of figures, of generated scenarios (a suite) or of one
  // entrant's evaluation (tools/evaluate.py); a run (report.py's side-slip runs) is only checked
  if (a.kind != "file" && a.kind != "figures" && a.kind != "suite" && a.kind != "evaluation" && a.kind != "run") {
    std::cerr << "wmr check-output: --kind is file, figures, suite, evaluation or run, got '" << a.kind << "'\n";
    return kUsage;
  }
  if (a.create && a.kind != "figures" && a.kind != "suite" && a.kind != "evaluation") {
    std::cerr << "wmr check-output: --create makes a folder of figures, of a suite or of an evaluation only\n";
    return kUsage;
  }
  try {
    std::filesystem::path target;
    if (a.kind == "file") {
      target = wmr::ResolveOutput(a.path, a.as);
      wmr::CheckReplaceableFile(target, a.force, a.path);
    } else {
      target = wmr::PrepareNamedOutputs(a.path, a.force, a.kind, a.as, a.create);
    }
    std::cout << target.string() << "\n";
    return kOk;
  } catch (const wmr::OutputError& e) {
    std::cerr << e.what() << "\n";
    return kUsage;
  }
}

int CmdList(bool json) {
  if (json) std::cout << wmr::ListJson().dump(2) << "\n";
  else std::cout << wmr::ListText();
  return kOk;
}

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// The arguments with every list option's names joined by commas: `--controllers hsmc kanayama
// a.yaml` is `--controllers hsmc,kanayama a.yaml`. A list takes the words after it up to an
// option (-...) or a file argument: after its first name, a word that is not a known name and
// ends in .yaml or .yml or names an existing file or folder ends the list. An unknown name is
// kept, so that it is reported with the valid ones.
std::vector<std::string> JoinLists(int argc, char** argv) {
  const std::map<std::string, std::function<std::vector<std::string>()>> lists = {
      {"--controllers", wmr::ControllerNames}, {"--video-for", wmr::ControllerNames}, {"--plants", wmr::PlantNames}};
  std::vector<std::string> out;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    const std::string opt = arg.substr(0, arg.find('='));
    const auto list = lists.find(opt);
    // an empty name is passed on as given, to be refused as an unknown one
    if (list == lists.end() || (opt == arg && (i + 1 >= argc || argv[i + 1][0] == '-' || argv[i + 1][0] == '\0'))) {
      out.push_back(arg);
      continue;
    }
    const auto names = list->second();
    const auto known = [&](const std::string& w) {
      std::stringstream parts(w);
      std::string p;
      while (std::getline(parts, p, ','))
        if (std::find(names.begin(), names.end(), p) == names.end()) return false;
      return true;
    };
    std::string value = opt == arg ? argv[++i] : arg.substr(opt.size() + 1);
    std::error_code ec;
    while (i + 1 < argc && argv[i + 1][0] != '-' &&
           (known(argv[i + 1]) || !(EndsWith(argv[i + 1], ".yaml") || EndsWith(argv[i + 1], ".yml") ||
                                    std::filesystem::exists(argv[i + 1], ec))))
      value += std::string(",") + argv[++i];
    // an empty name between commas (--controllers , or hsmc,,kanayama) names nothing
    if (value.empty() || value.front() == ',' || value.back() == ',' || value.find(",,") != std::string::npos)
      throw std::invalid_argument(opt + " '" + value + "': an empty name (names are comma- or space-separated)");
    out.push_back(opt + "=" + value);
  }
  return out;
}

// `wmr NAME` with no such verb: say which there are.
bool KnownVerb(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return true;
  std::vector<std::string> verbs;
  // check-output, for scripts, is a verb too; an unknown one is answered with the verbs of --help
  for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->get_name() == argv[1]) return true;
  for (const auto* sub : app.get_subcommands([](const CLI::App* c) { return !c->get_group().empty(); }))
    verbs.push_back(sub->get_name());
  return KnownNames("wmr", "verb", {argv[1]}, verbs);
}

// The exit code, once standard output is flushed: output that could not be written (a full
// disk, /dev/full, a closed pipe) is an I/O error, never a success.
int OutputWritten(int code) {
  if (std::fflush(stdout) == 0 && !std::ferror(stdout)) return code;
  std::cerr << "wmr: cannot write the standard output: " << std::strerror(errno) << "\n";
  return code == kOk ? kRunFailed : code;
}

// An option given with an empty value (--controller '') is a mistake, never "not given".
bool GivenNotEmpty(CLI::App* cmd, std::initializer_list<const char*> names) {
  if (!*cmd) return true;
  for (const char* name : names)
    if (cmd->count(name) > 0 && cmd->get_option(name)->as<std::string>().empty()) {
      std::cerr << "wmr " << cmd->get_name() << ": " << name << " is empty: give a value, or leave the option out\n";
      return false;
    }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // glibc's adaptive mmap threshold stays: MuJoCo's large blocks have their own cache
  // (mj_memory.cc), and the renderer's per-frame buffers are reused from the heap.
  CLI::App app{"wmr: hierarchical sliding-mode control of a three-wheeled mobile robot, on the "
               "paper's analytic model and on MuJoCo contact physics"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("wmr ") + WMR_VERSION);
  Args a;
  auto* cmd_run = AddRun(app, a.run);
  auto* cmd_validate = AddValidate(app, a);
  auto* cmd_compare = AddCompare(app, a.cmp);
  auto* cmd_bench = AddBench(app, a);
  auto* cmd_sweep = AddSweep(app, a);
  auto* cmd_merge = AddMerge(app, a);
  auto* cmd_list = AddList(app, a);
  auto* cmd_view = AddView(app, a.view);
  auto* cmd_check = AddCheckOutput(app, a.check);
  for (auto* cmd : {cmd_run, cmd_validate, cmd_compare, cmd_bench, cmd_sweep, cmd_merge, cmd_list, cmd_view})
    AddCommon(cmd, a.common);
  if (!KnownVerb(app, argc, argv)) return kUsage;
  std::vector<std::string> args;
  try {
    args = JoinLists(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::cerr << "wmr: " << e.what() << "\n";
    return kUsage;
  }
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector last argument first
  try {
    app.parse(args);
  } catch (const CLI::CallForHelp& e) {  // printed to stdout, which may be full
    return OutputWritten(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return OutputWritten(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return OutputWritten(app.exit(e));
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kUsage;
  }
  InstallSignalHandlers();
  if (!GivenNotEmpty(cmd_run, {"--controller", "--plant", "--video"}) ||
      !GivenNotEmpty(cmd_view, {"--controller", "--plant", "--screenshot"}) || !GivenNotEmpty(cmd_bench, {"--json"}) ||
      !GivenNotEmpty(cmd_sweep, {"--shard"}))
    return kUsage;
  a.run.out_given = cmd_run->count("--out") > 0;
  const Common& c = a.common;
  // these start their work at once (each stops at a signal by itself)
  if (*cmd_bench || *cmd_view) wmr::BeginWriting();
  auto dispatch = [&] {
    if (*cmd_run) return CmdRun(a.run, c);
    if (*cmd_validate) return CmdValidate(a.vconfig, a.vsets, a.voverlays, a.vprint, c);
    if (*cmd_compare) return CmdCompare(a.cmp, c);
    if (*cmd_bench) return CmdBench(a.bench, a.bench_json, a.bench_force, c);
    if (*cmd_sweep) return CmdSweep(a.sweep, a.sweep_shard, c);
    if (*cmd_merge) return CmdMerge(a.merge_dirs, a.merge_out, a.merge_force, c);
    if (*cmd_list) return CmdList(a.list_json);
    if (*cmd_check) return CmdCheckOutput(a.check);
    if (*cmd_view) return CmdView(a.view, cmd_view->count("--at") > 0, c.quiet);
    return kUsage;
  };
  return OutputWritten(dispatch());
}
