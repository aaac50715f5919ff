#include "compare.h"


#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "controller_registry.h"
#include "encoder.h"
#include "file_tree.h"
#include "indices.h"
#include "numeric_text.h"
#include "output.h"
#include "plants.h"
#include "pool.h"
#include "safe_output.h"
#include "simulation.h"
#include "scenario_yaml.h"
#include "video_run.h"

namespace fs = std::filesystem;

namespace wmr {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const char* kAxes[3] = {"x", "y", "theta"};

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

std::string Short(double v) { return GeneralDouble(v, 4); }

void WriteText(const fs::path& p, const std::string& text) { WriteFileAtomic(p.string(), text); }

// The table's index columns: the registry's kTable entries in its order (the primary first).
// A value unset (settling "never", an unmeasured primary) or from a run that could not start
// ranks last: +inf, or -inf where higher is better.
std::vector<const IndexInfo*> Columns() {
  std::vector<const IndexInfo*> c;
  for (const auto& index : Indices())
    if (index.outputs & kTable) c.push_back(&index);
  return c;
}

double Value(const CompareRun& r, const IndexInfo& c) {
  const double worst = c.better == Better::kHigher ? -kInf : kInf;
  if (!r.ok) return worst;
  return IndexValue(c, r.result.metrics).value_or(worst);
}

// The better of two values of column `c` (the lower unless higher is better).
double Best(const IndexInfo& c, double a, double b) {
  return c.better == Better::kHigher ? std::max(a, b) : std::min(a, b);
}

std::string Status(const CompareRun& r) {
  if (!r.ok) return "not run: " + r.failure;
  if (!r.result.complete) return "failed at t = " + Short(r.result.failure_time) + " s: " + r.result.failure;
  return "ok";
}

std::string CsvQuote(const std::string& s) {
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// quoted only when it has to be, so plain names stay as they are
std::string CsvField(const std::string& s) {
  return s.find_first_of(",\"\n\r") == std::string::npos ? s : CsvQuote(s);
}

// A table row is one line: a multi-line text (a Python traceback) shows its first and last
// lines, which say when and which error; metrics.json keeps the whole text.
std::string MdCell(const std::string& s) {
  std::string line = s;
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  if (const auto last = line.find_last_of("\r\n"); last != std::string::npos)
    line = line.substr(0, line.find_first_of("\r\n")) + " ... " + line.substr(last + 1);
  std::string o;
  for (char ch : line) o += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return o;
}

// A run directory or a video that cannot be written (a full disk, the encoder): the
// environment's, and not tried again (waiting does not mend it).
struct CannotWrite : ExternalError {
  explicit CannotWrite(const std::string& what) : ExternalError(Cause::kEnvironment, what) {}
};

// `io`, a write of the run directory, its errors CannotWrite: never a run's outcome.
template <class F>
auto Environment(F&& io) {
  try {
    return io();
  } catch (const std::exception& e) {
    throw CannotWrite(e.what());
  }
}

// One attempt at a cell into `dir`: run.ok once its directory is complete; what the closed loop
// throws (a controller's exception) is the run's failure, in run.failure. Throws ExternalError.
void AttemptCell(const Scenario& s, bool video, const fs::path& dir, CompareRun& run) {
  Environment([&] { fs::create_directories(dir); });
  // streamed to disk; x, y, theta kept for the plant-gap table
  auto csv = Environment([&] {
    return std::make_unique<CsvFileWriter>((dir / "timeseries.csv").string(),
                                           std::vector<std::string>{kAxes[0], kAxes[1], kAxes[2]});
  });
  try {
    run.result = video ? RunWithVideo(s, (dir / "video.mp4").string(), false, csv.get())
                       : RunScenario(s, nullptr, csv.get());
  } catch (const VideoError& e) {  // the renderer or the encoder, not the run
    throw CannotWrite(e.what());
  } catch (const ExternalError&) {
    throw;
  } catch (const std::exception& e) {
    run.failure = e.what();
    return;
  }
  Environment([&] { csv->Close(); });
  csv->MoveKeptInto(run.result);
  Environment([&] { WriteRunFiles(dir.string(), s, run.result); });
  run.ok = true;
}

// One cell of the matrix into `dir` (inside the staging folder), tried again on an ExternalError
// (simulation.h), which it then throws; a directory that is not complete is removed.
void RunCell(Scenario s, bool video, const fs::path& dir, CompareRun& run) {
  s.controller = run.controller;
  s.plant.type = run.plant;
  if (run.paper_model) {  // the paper's model: no offset (and a scenario.yaml that reruns so)
    s.robot.com_offset = 0;
    s.robot.from_model = false;
  }
  try {
    std::exception_ptr unwritable;
    WithRetries(run.dir, [&] {
      RemoveTree(dir);  // inside our staging folder: never a half-written run
      run.ok = false;
      run.failure.clear();
      try {
        AttemptCell(s, video, dir, run);
      } catch (const CannotWrite&) {
        unwritable = std::current_exception();
      }
    });
    if (unwritable) std::rethrow_exception(unwritable);
  } catch (const ExternalError&) {
    RemoveTree(dir);
    throw;
  }
  if (!run.ok) RemoveTree(dir);
}

// Runs every cell of `res` (scenario_of: each cell's scenario) into `staged` and times it.
// Throws the first ExternalError of a cell once the cells in flight are done; none starts after it.
void ReportRun(Progress& progress, const CompareRun& run);

void RunMatrix(const CompareOptions& o, const std::vector<Scenario>& scenarios, const std::vector<std::size_t>& scenario_of,
               const fs::path& staged, CompareResult& res) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::mutex external_mutex;
  std::unique_ptr<ExternalError> external;  // the first: it stops the compare, nothing written
  std::atomic<bool> stopped{false};
  if (o.progress) o.progress->Start(static_cast<long>(res.runs.size()));
  RunPool(o.jobs, res.runs.size(), [&](std::size_t k) {
    CompareRun& run = res.runs[k];
    if (const int sig = StopRequested()) {
      run.failure = "interrupted by signal " + std::to_string(sig) + " before it started";
      return;
    }
    if (stopped) return;
    const bool video = run.plant == wmr::kMujocoPlant &&
                       std::find(o.video_for.begin(), o.video_for.end(), run.controller) != o.video_for.end();
    try {
      RunCell(scenarios[scenario_of[k]], video, staged / run.dir, run);
      if (o.progress) ReportRun(*o.progress, run);
    } catch (const ExternalError& e) {
      if (StopRequested()) {  // the retries were cut short: an interrupted run
        run.failure = "interrupted by signal " + std::to_string(StopRequested()) + " before it ran";
        return;
      }
      std::lock_guard<std::mutex> guard(external_mutex);
      if (!external) external = std::make_unique<ExternalError>(e.cause(), run.dir + ": " + e.what());
      stopped = true;
    }
  });
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (external)
    throw ExternalError(external->cause(),
                        std::string(external->what()) + ": the compare stopped and wrote nothing; fix the cause and run it again");
}

// The runs in matrix order (config, plant, controller; then the paper's model beside a robot
// with an offset, when both plants run); returns each run's scenario index.
std::vector<std::size_t> Matrix(const CompareOptions& o, const std::vector<Scenario>& scenarios,
                                const std::vector<std::string>& plants, const std::vector<std::string>& controllers,
                                CompareResult& res) {
  std::vector<std::size_t> scenario_of;
  auto has = [&](const char* p) { return std::find(plants.begin(), plants.end(), p) != plants.end(); };
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    std::vector<std::pair<std::string, bool>> cells;  // plant, paper model
    for (const auto& p : plants) cells.emplace_back(p, false);
    if (has(wmr::kAnalyticPlant) && has(wmr::kMujocoPlant) && scenarios[i].robot.com_offset != 0) cells.emplace_back(wmr::kAnalyticPlant, true);
    for (const auto& [p, paper] : cells)
      for (const auto& c : controllers) {
        CompareRun run;
        run.config = o.configs[i];
        run.scenario = scenarios[i].name;
        run.controller = c;
        run.plant = p;
        run.paper_model = paper;
        run.com_offset = scenarios[i].robot.com_offset;
        run.dir = scenarios[i].name + "/" + run.PlantLabel() + "/" + c;
        res.runs.push_back(std::move(run));
        scenario_of.push_back(i);
      }
  }
  return scenario_of;
}

// One finished cell: counted, and with --verbose its line.
void ReportRun(Progress& progress, const CompareRun& run) {
  const bool failed = !(run.ok && run.result.complete);
  progress.Done(failed);
  if (!progress.WantsNotes()) return;
  const auto& a = run.result.metrics.axis;
  progress.Note("compare: " + run.dir + ": " +
                (!run.ok ? "failed: " + run.failure
                         : (failed ? "stopped at t = " + Short(run.result.failure_time) + " s: " + run.result.failure
                                   : "rmse x " + Short(a[0].rmse) + ", y " + Short(a[1].rmse) + ", theta " +
                                         Short(a[2].rmse)) +
                               ", " + Short(run.result.wall_time) + " s"));
}

// The controllers and plants of the matrix, each named once; --video-for only of controllers
// that run, on the mujoco plant. Throws std::invalid_argument.
std::pair<std::vector<std::string>, std::vector<std::string>> ControllersAndPlants(const CompareOptions& o) {
  const auto controllers = o.controllers.empty() ? ControllerNames() : o.controllers;
  const auto plants = o.plants.empty() ? PlantNames() : o.plants;
  for (const auto* list : {&controllers, &plants, &o.video_for})
    for (std::size_t i = 0; i < list->size(); ++i)
      if (std::find(list->begin(), list->begin() + i, (*list)[i]) != list->begin() + i)
        throw std::invalid_argument("'" + (*list)[i] + "' is named twice");
  for (const auto& c : o.video_for)
    if (std::find(controllers.begin(), controllers.end(), c) == controllers.end())
      throw std::invalid_argument("--video-for " + c + ": that controller does not run here (--controllers " +
                                  Joined(controllers) + ")");
  if (!o.video_for.empty() && std::find(plants.begin(), plants.end(), wmr::kMujocoPlant) == plants.end())
    throw std::invalid_argument("--video-for: videos are of mujoco runs, and --plants " + Joined(plants) +
                                " has no mujoco");
  return {controllers, plants};
}

}  // namespace

CompareResult RunCompare(const CompareOptions& o) {
  const auto [controllers, plants] = ControllersAndPlants(o);
  // load every scenario first: all configuration problems before any run
  std::vector<Scenario> scenarios;
  std::vector<std::string> loaded_from;  // the config of each scenario
  std::vector<Problem> problems;
  const bool mujoco = std::find(plants.begin(), plants.end(), wmr::kMujocoPlant) != plants.end();
  for (const auto& path : o.configs) {
    try {
      scenarios.push_back(LoadScenarioFile(path, o.sets, o.overlays));
      loaded_from.push_back(path);
      if (mujoco) {  // the model checks too, whatever plant the file names
        std::vector<std::string> sets = o.sets;
        sets.push_back("plant.type=mujoco");
        LoadScenarioFile(path, sets, o.overlays);
      }
    } catch (const ConfigError& e) {
      problems.insert(problems.end(), e.problems().begin(), e.problems().end());
    }
  }
  std::map<std::string, std::string> seen;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    auto [it, fresh] = seen.emplace(scenarios[i].name, loaded_from[i]);
    if (!fresh)
      problems.push_back({loaded_from[i], 0, "name", "scenario name '" + scenarios[i].name + "' is also the name in " +
                                                         it->second + " (run directories would clash)"});
  }
  if (!problems.empty()) throw ConfigError(problems);

  const fs::path target = ResolveOutput(o.out, "--out");
  CheckReplaceable(target, o.force, o.out, "compare");
  Staging stage(target, "compare", o.out);

  CompareResult res;
  const std::vector<std::size_t> scenario_of = Matrix(o, scenarios, plants, controllers, res);

  RunMatrix(o, scenarios, scenario_of, stage.dir(), res);
  WriteText(stage.dir() / "table.md", FormatTableMd(res));
  WriteText(stage.dir() / "table.csv", FormatTableCsv(res));
  const std::string gap = FormatGapMd(res);
  if (!gap.empty()) {
    WriteText(stage.dir() / "gap.md", gap);
    WriteText(stage.dir() / "gap.csv", FormatGapCsv(res));
  }
  if (const std::string offset = FormatOffsetGapMd(res); !offset.empty()) {
    WriteText(stage.dir() / "gap-offset.md", offset);
    WriteText(stage.dir() / "gap-offset.csv", FormatOffsetGapCsv(res));
  }
  stage.Commit(o.force);
  return res;
}

std::string FormatTableMd(const CompareResult& r) {
  const auto cols = Columns();
  // best value per column within each scenario x plant group
  std::map<std::pair<std::string, std::string>, std::vector<double>> best;
  for (const auto& run : r.runs) {
    auto& b = best[{run.scenario, run.PlantLabel()}];
    if (b.empty())
      for (const IndexInfo* c : cols) b.push_back(c->better == Better::kHigher ? -kInf : kInf);
    if (!run.ok || !run.result.complete) continue;
    for (std::size_t c = 0; c < cols.size(); ++c) b[c] = Best(*cols[c], b[c], Value(run, *cols[c]));
  }
  std::string s = "| scenario | plant | controller |", rule = "|---|---|---|";
  for (const IndexInfo* c : cols) {
    s += " " + c->label + (c->unit.empty() ? "" : " [" + c->unit + "]") + " |";
    rule += "---|";
  }
  s += " status |\n" + rule + "---|\n";
  for (const auto& run : r.runs) {
    s += "| " + MdCell(run.scenario) + " | " + run.PlantLabel() + " | " + run.controller + " |";
    const auto& b = best[{run.scenario, run.PlantLabel()}];
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const double v = Value(run, *cols[c]);
      std::string cell = !run.ok ? "-" : (std::isinf(v) ? cols[c]->unset : Short(v));
      if (run.ok && run.result.complete && std::isfinite(v) && v == b[c]) cell = "**" + cell + "**";
      s += " " + cell + " |";
    }
    s += " " + MdCell(Status(run)) + " |\n";
  }
  s += "\nBest value per column in bold within each scenario and plant (complete runs only). Primary index: "
       "the RMS Euclidean position error from " + Short(kPrimaryIndex.from) + " s to the end (docs/benchmark.md); "
       "n/a = the run ended before. Position RMSE: whole run. "
       "Settling: the error stays within the scenario's band from then on; never = outside at the end.\n";
  return s;
}

std::string FormatTableCsv(const CompareResult& r) {
  std::string s = "scenario,plant,controller";
  for (const IndexInfo* c : Columns()) s += "," + c->column;
  s += ",complete,status,dir\n";
  for (const auto& run : r.runs) {
    s += CsvField(run.scenario) + "," + run.PlantLabel() + "," + run.controller;
    for (const IndexInfo* c : Columns()) {
      const double v = Value(run, *c);
      s += "," + (run.ok && std::isfinite(v) ? ShortestDouble(v) : std::string());
    }
    s += std::string(",") + (run.ok && run.result.complete ? "true" : "false") + "," + CsvQuote(Status(run)) + "," +
         CsvField(run.dir) + "\n";
  }
  return s;
}

namespace {
struct Gap {
  const CompareRun *a, *m;  // analytic, mujoco
  double rms[3];            // RMS difference of x, y, theta over the common rows
};

bool Usable(const CompareRun& r) { return r.ok && r.result.complete; }

// RMS difference of x, y, theta between two runs over their common rows.
void RmsGap(const CompareRun& a, const CompareRun& m, double rms[3]) {
  for (int i = 0; i < 3; ++i) {
    const auto xa = a.result.Column(kAxes[i]), xm = m.result.Column(kAxes[i]);
    const std::size_t n = std::min(xa.size(), xm.size());
    double sum = 0;
    for (std::size_t k = 0; k < n; ++k) sum += (xm[k] - xa[k]) * (xm[k] - xa[k]);
    rms[i] = n ? std::sqrt(sum / n) : 0.0;
  }
}

// The run of `plant_label` for the scenario and controller of `like` (null: none usable).
const CompareRun* Partner(const CompareResult& r, const CompareRun& like, const std::string& plant_label) {
  for (const auto& m : r.runs)
    if (m.PlantLabel() == plant_label && Usable(m) && m.scenario == like.scenario && m.controller == like.controller)
      return &m;
  return nullptr;
}

std::vector<Gap> Gaps(const CompareResult& r) {
  std::vector<Gap> gaps;
  for (const auto& a : r.runs) {
    // complete runs only: a run cut short would be compared over a different time span
    if (a.PlantLabel() != wmr::kAnalyticPlant || !Usable(a)) continue;
    const CompareRun* m = Partner(r, a, wmr::kMujocoPlant);
    if (!m) continue;
    Gap g{&a, m, {0, 0, 0}};
    RmsGap(a, *m, g.rms);
    gaps.push_back(g);
  }
  return gaps;
}

// Both gaps of a scenario with a centre-of-mass offset.
struct OffsetGap {
  const CompareRun *paper, *offset, *m;  // analytic-d0, analytic, mujoco
  double com_offset;  // [m]
  double paper_rms[3], offset_rms[3];
};

std::vector<OffsetGap> OffsetGaps(const CompareResult& r) {
  std::vector<OffsetGap> out;
  for (const auto& p : r.runs) {
    if (!p.paper_model || !Usable(p)) continue;
    const CompareRun* a = Partner(r, p, wmr::kAnalyticPlant);
    const CompareRun* m = Partner(r, p, wmr::kMujocoPlant);
    if (!a || !m) continue;
    OffsetGap g{&p, a, m, a->com_offset, {}, {}};
    RmsGap(p, *m, g.paper_rms);
    RmsGap(*a, *m, g.offset_rms);
    out.push_back(g);
  }
  return out;
}
}  // namespace

std::string FormatGapMd(const CompareResult& r) {
  const auto gaps = Gaps(r);
  if (gaps.empty()) return {};
  std::string s =
      "| scenario | controller | RMS gap x [m] | RMS gap y [m] | RMS gap theta [rad] | d RMSE x | d RMSE y | "
      "d RMSE theta | d settling x | d settling y | d settling theta |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : gaps) {
    s += "| " + MdCell(g.a->scenario) + " | " + g.a->controller + " |";
    for (double v : g.rms) s += " " + Short(v) + " |";
    for (int i = 0; i < 3; ++i)
      s += " " + Short(g.m->result.metrics.axis[i].rmse - g.a->result.metrics.axis[i].rmse) + " |";
    for (int i = 0; i < 3; ++i) {
      const auto& sa = g.a->result.metrics.axis[i].settling_time;
      const auto& sm = g.m->result.metrics.axis[i].settling_time;
      s += " " + (sa && sm ? Short(*sm - *sa) : std::string(sa ? "mujoco never" : (sm ? "analytic never" : "both never"))) + " |";
    }
    s += "\n";
  }
  s += "\nRMS gap: root-mean-square difference between the MuJoCo and analytic trajectories of the same "
       "controller and scenario, over the logged samples; pairs where either run failed are left out. "
       "d: MuJoCo minus analytic.\n";
  return s;
}

std::string FormatGapCsv(const CompareResult& r) {
  std::string s = "scenario,controller,gap_x,gap_y,gap_theta,d_rmse_x,d_rmse_y,d_rmse_theta\n";
  for (const auto& g : Gaps(r)) {
    s += CsvField(g.a->scenario) + "," + g.a->controller;
    for (double v : g.rms) s += "," + ShortestDouble(v);
    for (int i = 0; i < 3; ++i) s += "," + ShortestDouble(g.m->result.metrics.axis[i].rmse - g.a->result.metrics.axis[i].rmse);
    s += "\n";
  }
  return s;
}

// The share of the paper model's gap the offset explains, per axis: 1 - offset gap / paper gap
// (negative when the offset model is further from MuJoCo).
std::string Explained(double paper, double offset) { return paper > 0 ? Short(1 - offset / paper) : std::string("-"); }

std::string FormatOffsetGapMd(const CompareResult& r) {
  const auto gaps = OffsetGaps(r);
  if (gaps.empty()) return {};
  std::string s =
      "| scenario | controller | d [m] | paper model gap x [m] | y [m] | theta [rad] | offset model gap x [m] | "
      "y [m] | theta [rad] | explained x | y | theta |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : gaps) {
    s += "| " + MdCell(g.paper->scenario) + " | " + g.paper->controller + " | " + Short(g.com_offset) + " |";
    for (double v : g.paper_rms) s += " " + Short(v) + " |";
    for (double v : g.offset_rms) s += " " + Short(v) + " |";
    for (int i = 0; i < 3; ++i) s += " " + Explained(g.paper_rms[i], g.offset_rms[i]) + " |";
    s += "\n";
  }
  s += "\nThe robot's centre of mass is d ahead of its reference point (robot.com_offset). Paper model: the "
       "analytic plant without the offset, eq. (5) (plant analytic-d0); offset model: with it (plant analytic, "
       "the Fierro-Lewis terms). Gap: RMS difference to the MuJoCo trajectory of the same controller and "
       "scenario, per axis. Explained: 1 - offset model gap / paper model gap, the share of the gap the offset "
       "accounts for (negative: the offset model is further from MuJoCo). Pairs where a run failed are left out.\n";
  return s;
}

std::string FormatOffsetGapCsv(const CompareResult& r) {
  std::string s = "scenario,controller,com_offset,paper_gap_x,paper_gap_y,paper_gap_theta,offset_gap_x,offset_gap_y,"
                  "offset_gap_theta\n";
  for (const auto& g : OffsetGaps(r)) {
    s += CsvField(g.paper->scenario) + "," + g.paper->controller + "," + ShortestDouble(g.com_offset);
    for (double v : g.paper_rms) s += "," + ShortestDouble(v);
    for (double v : g.offset_rms) s += "," + ShortestDouble(v);
    s += "\n";
  }
  return s;
}

}  // namespace wmr
