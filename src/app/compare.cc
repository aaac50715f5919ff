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


std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

void WriteText(const fs::path& p, const std::string& text) { WriteFileAtomic(p.string(), text); }

// The index columns of the table, in order: the primary index first, then the whole-run
// position RMSE, then per axis; settling "never" and an unmeasured primary count as +inf when
// ranking.
struct Column {
  std::string name;
  int axis;
  int kind;  // 0 settling, 1 rmse, 2 ise, 3 primary, 4 position rmse
};
std::vector<Column> Columns() {
  std::vector<Column> c = {{"primary", 0, 3}, {"rmse_position", 0, 4}};
  const char* kinds[3] = {"settling", "rmse", "ise"};
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) c.push_back({std::string(kinds[k]) + "_" + kAxes[a], a, k});
  return c;
}

double Value(const CompareRun& r, const Column& c) {
  if (!r.ok) return kInf;
  const Metrics& all = r.result.metrics;
  if (c.kind == 3) return all.primary ? *all.primary : kInf;
  if (c.kind == 4) return all.position.rmse;
  const AxisMetrics& m = all.axis[c.axis];
  if (c.kind == 0) return m.settling_time ? *m.settling_time : kInf;
  return c.kind == 1 ? m.rmse : m.ise;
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
  std::error_code ec;
  try {
    std::exception_ptr unwritable;
    WithRetries(run.dir, [&] {
      fs::remove_all(dir, ec);  // inside our staging folder: never a half-written run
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
    fs::remove_all(dir, ec);
    throw;
  }
  if (!run.ok) fs::remove_all(dir, ec);
}

// Runs every cell of `res` (per_scenario cells a scenario, in order) into `staged` and times it.
// Throws the first ExternalError of a cell once the cells in flight are done; none starts after it.
void RunMatrix(const CompareOptions& o, const std::vector<Scenario>& scenarios, std::size_t per_scenario,
               const fs::path& staged, CompareResult& res) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::mutex external_mutex;
  std::unique_ptr<ExternalError> external;  // the first: it stops the compare, nothing written
  std::atomic<bool> stopped{false};
  RunPool(o.jobs, res.runs.size(), [&](std::size_t k) {
    CompareRun& run = res.runs[k];
    if (const int sig = StopRequested()) {
      run.failure = "interrupted by signal " + std::to_string(sig) + " before it started";
      return;
    }
    if (stopped) return;
    const bool video = run.plant == "mujoco" &&
                       std::find(o.video_for.begin(), o.video_for.end(), run.controller) != o.video_for.end();
    try {
      RunCell(scenarios[k / per_scenario], video, staged / run.dir, run);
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

}  // namespace

CompareResult RunCompare(const CompareOptions& o) {
  // load every scenario first: all configuration problems before any run
  std::vector<Scenario> scenarios;
  std::vector<Problem> problems;
  const auto plants_wanted = o.plants.empty() ? PlantNames() : o.plants;
  const bool mujoco = std::find(plants_wanted.begin(), plants_wanted.end(), "mujoco") != plants_wanted.end();
  for (const auto& path : o.configs) {
    try {
      scenarios.push_back(LoadScenarioFile(path, o.sets, o.overlays));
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
    auto [it, fresh] = seen.emplace(scenarios[i].name, o.configs[i]);
    if (!fresh)
      problems.push_back({o.configs[i], 0, "name", "scenario name '" + scenarios[i].name + "' is also the name in " +
                                                       it->second + " (run directories would clash)"});
  }
  if (!problems.empty()) throw ConfigError(problems);

  const auto controllers = o.controllers.empty() ? ControllerNames() : o.controllers;
  const auto plants = o.plants.empty() ? PlantNames() : o.plants;
  for (const auto* list : {&controllers, &plants, &o.video_for})
    for (std::size_t i = 0; i < list->size(); ++i)
      if (std::find(list->begin(), list->begin() + i, (*list)[i]) != list->begin() + i)
        throw std::invalid_argument("'" + (*list)[i] + "' is named twice");

  const fs::path target = ResolveOutput(o.out, "--out");
  CheckReplaceable(target, o.force, o.out);
  Staging stage(target, "compare", o.out);

  CompareResult res;
  for (std::size_t i = 0; i < scenarios.size(); ++i)
    for (const auto& p : plants)
      for (const auto& c : controllers) {
        CompareRun run;
        run.config = o.configs[i];
        run.scenario = scenarios[i].name;
        run.controller = c;
        run.plant = p;
        run.dir = scenarios[i].name + "/" + p + "/" + c;
        res.runs.push_back(std::move(run));
      }

  RunMatrix(o, scenarios, plants.size() * controllers.size(), stage.dir(), res);
  WriteText(stage.dir() / "table.md", FormatTableMd(res));
  WriteText(stage.dir() / "table.csv", FormatTableCsv(res));
  const std::string gap = FormatGapMd(res);
  if (!gap.empty()) {
    WriteText(stage.dir() / "gap.md", gap);
    WriteText(stage.dir() / "gap.csv", FormatGapCsv(res));
  }
  stage.Commit(o.force);
  return res;
}

std::string FormatTableMd(const CompareResult& r) {
  const auto cols = Columns();
  // best (lowest) value per column within each scenario x plant group
  std::map<std::pair<std::string, std::string>, std::vector<double>> best;
  for (const auto& run : r.runs) {
    auto& b = best[{run.scenario, run.plant}];
    if (b.empty()) b.assign(cols.size(), kInf);
    if (!run.ok || !run.result.complete) continue;
    for (std::size_t c = 0; c < cols.size(); ++c) b[c] = std::min(b[c], Value(run, cols[c]));
  }
  std::string s =
      "| scenario | plant | controller | " + std::string(kPrimaryIndex.label) + " [" + kPrimaryIndex.unit +
      "] | position RMSE [m] | settling x [s] | settling y [s] | settling theta [s] | RMSE x [m] | "
      "RMSE y [m] | RMSE theta [rad] | ISE x [m^2 s] | ISE y [m^2 s] | ISE theta [rad^2 s] | status |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& run : r.runs) {
    s += "| " + MdCell(run.scenario) + " | " + run.plant + " | " + run.controller + " |";
    const auto& b = best[{run.scenario, run.plant}];
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const double v = Value(run, cols[c]);
      std::string cell = !run.ok ? "-" : (std::isinf(v) ? (cols[c].kind == 0 ? "never" : "n/a") : Short(v));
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
  for (const auto& c : Columns()) s += "," + c.name;
  s += ",complete,status,dir\n";
  for (const auto& run : r.runs) {
    s += CsvField(run.scenario) + "," + run.plant + "," + run.controller;
    for (const auto& c : Columns()) {
      const double v = Value(run, c);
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

std::vector<Gap> Gaps(const CompareResult& r) {
  std::vector<Gap> gaps;
  for (const auto& a : r.runs) {
    // complete runs only: a run cut short would be compared over a different time span
    if (a.plant != "analytic" || !a.ok || !a.result.complete) continue;
    for (const auto& m : r.runs) {
      if (m.plant != "mujoco" || !m.ok || !m.result.complete || m.scenario != a.scenario || m.controller != a.controller)
        continue;
      Gap g{&a, &m, {0, 0, 0}};
      for (int i = 0; i < 3; ++i) {
        const auto xa = a.result.Column(kAxes[i]), xm = m.result.Column(kAxes[i]);
        const std::size_t n = std::min(xa.size(), xm.size());
        double sum = 0;
        for (std::size_t k = 0; k < n; ++k) sum += (xm[k] - xa[k]) * (xm[k] - xa[k]);
        g.rms[i] = n ? std::sqrt(sum / n) : 0.0;
      }
      gaps.push_back(g);
    }
  }
  return gaps;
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

}  // namespace wmr
