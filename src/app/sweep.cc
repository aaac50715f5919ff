#include "sweep.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <random>
#include <thread>
#include <tuple>

#include "controller_registry.h"
#include "numeric_text.h"
#include "output.h"
#include "plants.h"
#include "pool.h"
#include "safe_output.h"
#include "simulation.h"
#include "runner.h"
#include "scenario_yaml.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace wmr {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const char* kAxes[3] = {"x", "y", "theta"};


std::string ReadText(const std::string& path) { return ReadConfigFile(path); }

// SplitMix64: a well-mixed seed for draw `index` of sweep seed `seed`.
std::uint64_t DrawSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}


// The node at a dotted path (list items by index) of a YAML tree, if there is one.
bool Find(const YAML::Node& root, const std::string& key, YAML::Node& cur) {
  cur.reset(root);
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    YAML::Node next;
    if (cur.IsSequence() && !part.empty() && part.find_first_not_of("0123456789") == std::string::npos) {
      if (part.size() > 9) return false;  // no list is that long
      const std::size_t i = std::stoul(part);
      if (i >= cur.size()) return false;
      next.reset(cur[i]);
    } else if (cur.IsMap() && cur[part].IsDefined()) {
      next.reset(cur[part]);
    } else {
      return false;
    }
    cur.reset(next);
  }
  return true;
}

// The number at a dotted path of a YAML tree.
bool Lookup(const YAML::Node& root, const std::string& key, double& out) {
  YAML::Node cur;
  return Find(root, key, cur) && cur.IsScalar() && YAML::convert<double>::decode(cur, out);
}

std::vector<std::string> Draw(const SweepSpec& spec, int index, const YAML::Node& base) {
  std::vector<std::string> sets = spec.sets;
  std::mt19937_64 gen(DrawSeed(spec.seed, static_cast<std::uint64_t>(index)));
  std::vector<Problem> problems;
  for (std::size_t v = 0; v < spec.vary.size(); ++v) {
    const VaryItem& item = spec.vary[v];
    double u = 0;
    std::string choice;
    switch (item.kind) {
      case VaryItem::Kind::kUniform:
        u = item.a + (item.b - item.a) * Uniform01(gen);
        break;
      case VaryItem::Kind::kNormal: {  // Box-Muller: portable, unlike <random>'s distributions
        const double u1 = 1.0 - Uniform01(gen), u2 = Uniform01(gen);
        u = item.a + item.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
        break;
      }
      case VaryItem::Kind::kChoice:
        choice = item.choices[std::min(item.choices.size() - 1,
                                       static_cast<std::size_t>(Uniform01(gen) * item.choices.size()))];
        break;
    }
    for (const auto& key : item.keys) {
      if (item.kind == VaryItem::Kind::kChoice) {
        sets.push_back(key + "=" + choice);
        continue;
      }
      double value = u;
      if (item.mode != VaryItem::Mode::kAbsolute) {
        double b;
        if (!Lookup(base, key, b)) {
          problems.push_back({spec.file, 0, "vary[" + std::to_string(v) + "]",
                              "'" + key + "' has no numeric value in the base scenario to be " +
                                  (item.mode == VaryItem::Mode::kRelative ? "scaled" : "offset")});
          continue;
        }
        value = item.mode == VaryItem::Mode::kRelative ? b * u : b + u;
      }
      sets.push_back(key + "=" + ShortestDouble(value));
    }
  }
  if (!problems.empty()) throw ConfigError(problems);
  return sets;
}

// FNV-1a, 64 bit: identifies the resolved base scenario in sweep.json (a change detector).
std::string Fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

json VaryJson(const std::vector<VaryItem>& vary) {
  static const char* kinds[] = {"uniform", "normal", "choice"};
  static const char* modes[] = {"absolute", "relative", "offset"};
  json out = json::array();
  for (const auto& v : vary) {
    json j{{"keys", v.keys}, {"mode", modes[static_cast<int>(v.mode)]}};
    if (v.kind == VaryItem::Kind::kChoice) j["choice"] = v.choices;
    else j[kinds[static_cast<int>(v.kind)]] = {v.a, v.b};
    out.push_back(j);
  }
  return out;
}

// Everything that decides a sweep's lines: resume and merge refuse a directory whose sweep.json
// differs in any of it.
json Manifest(const SweepSpec& spec, const std::string& base_resolved, int shard, int shards) {
  return {{"sweep", spec.name},         {"seed", spec.seed},       {"draws", spec.draws},
          {"base", spec.base},          {"base_scenario_fnv1a64", Fnv1a64(base_resolved)},
          {"sets", spec.sets},          {"vary", VaryJson(spec.vary)},
          {"controllers", spec.controllers}, {"plants", spec.plants}, {"shard", shard}, {"shards", shards}};
}

// The keys in which two manifests differ, for the message.
std::string Differences(const json& a, const json& b) {
  std::string d;
  for (const auto* m : {&a, &b})
    for (auto it = m->begin(); it != m->end(); ++it) {
      const bool differs = !a.contains(it.key()) || !b.contains(it.key()) || a[it.key()] != b[it.key()];
      if (differs && d.find(it.key()) == std::string::npos) d += (d.empty() ? "" : ", ") + it.key();
    }
  return d.empty() ? "nothing" : d;
}

json Line(const SweepSpec& spec, int draw, const std::string& c, const std::string& p,
          const std::vector<std::string>& sets, const RunResult& r) {
  json j;
  j["sweep"] = spec.name;
  j["seed"] = spec.seed;
  j["draw"] = draw;
  j["controller"] = c;
  j["plant"] = p;
  j["sets"] = sets;
  j["complete"] = r.complete;
  j["failure"] = r.complete ? json(nullptr) : json(r.failure);
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  for (int i = 0; i < 3; ++i) {
    const AxisMetrics& a = r.metrics.axis[i];
    j["axes"][kAxes[i]] = {{"rmse", num(a.rmse)},
                           {"ise", num(a.ise)},
                           {"max_abs", num(a.max_abs)},
                           {"settling_time", a.settling_time ? json(*a.settling_time) : json(nullptr)}};
  }
  if (r.has_window) {  // from the disturbance onset
    for (int i = 0; i < 3; ++i)
      j["window"]["axes"][kAxes[i]] = {{"rmse", num(r.window.axis[i].rmse)}, {"ise", num(r.window.axis[i].ise)}};
    j["window"]["start"] = r.window_start;
  } else {
    j["window"] = nullptr;
  }
  j["chattering"] = num(r.metrics.chattering);
  j["control_effort"] = num(r.metrics.control_effort);
  j["saturation_fraction"] = num(r.metrics.saturation_fraction);
  j["second_layer_denominator_min"] = num(r.second_layer_den_min);
  return j;
}

std::string Key(int draw, const std::string& c, const std::string& p) {
  return std::to_string(draw) + "/" + p + "/" + c;
}

bool Lists(const json& list, const json& name) {
  for (const auto& x : list)
    if (x == name) return true;
  return false;
}

// A result line belongs to the sweep of `manifest` (and its shard): else a clear error, so a
// stray or edited line is never counted. Returns its key.
std::string CheckedKey(const json& line, const json& manifest, const fs::path& path, std::size_t n) {
  auto bad = [&](const std::string& why) {
    return std::runtime_error(path.string() + ":" + std::to_string(n) + ": not a line of this sweep: " + why);
  };
  if (!line.is_object() || !line.contains("draw") || !line["draw"].is_number_integer() ||
      !line.contains("controller") || !line["controller"].is_string() || !line.contains("plant") ||
      !line["plant"].is_string() || !line.contains("complete") || !line["complete"].is_boolean())
    throw bad("draw, controller, plant or complete missing or of the wrong type");
  const long long draw = line["draw"].get<long long>();
  const long long draws = manifest["draws"].get<long long>(), shard = manifest["shard"].get<long long>(),
                  shards = manifest["shards"].get<long long>();
  if (draw < 0 || draw >= draws) throw bad("draw " + std::to_string(draw) + " is not in [0, " + std::to_string(draws) + ")");
  if (shards > 1 && draw % shards != shard) throw bad("draw " + std::to_string(draw) + " is not in shard " + std::to_string(shard));
  if (!Lists(manifest["controllers"], line["controller"]) || !Lists(manifest["plants"], line["plant"]))
    throw bad("controller or plant not in the sweep");
  if (line.value("sweep", json()) != manifest.value("sweep", json()) ||
      line.value("seed", json()) != manifest.value("seed", json()))
    throw bad("sweep name or seed differs");
  // the shape the tables read
  const json axes = line.value("axes", json());
  for (const char* a : kAxes)
    for (const char* k : {"rmse", "ise", "settling_time"})
      if (!axes.is_object() || !axes.contains(a) || !axes[a].is_object() || !axes[a].contains(k) ||
          !(axes[a][k].is_number() || axes[a][k].is_null()))
        throw bad(std::string("axes.") + a + "." + k + " missing or not a number");
  return Key(static_cast<int>(draw), line["controller"].get<std::string>(), line["plant"].get<std::string>());
}

// Complete lines of a results.jsonl; a torn last line (no newline) is cut off the file.
std::vector<json> ReadLines(const fs::path& path, bool repair) {
  std::vector<json> lines;
  std::error_code ec;
  const auto st = fs::symlink_status(path, ec);
  if (!fs::exists(st)) return lines;
  if (!fs::is_regular_file(st)) throw std::runtime_error(path.string() + " is not a regular file (a link?): refused");
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  const std::size_t end = text.rfind('\n');
  const std::size_t keep = end == std::string::npos ? 0 : end + 1;
  if (keep != text.size()) {
    if (!repair) throw std::runtime_error(path.string() + ": the last line is incomplete");
    fs::resize_file(path, keep);
  }
  std::stringstream in(text.substr(0, keep));
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    try {
      lines.push_back(json::parse(line));
    } catch (const json::exception& e) {
      throw std::runtime_error(path.string() + ":" + std::to_string(n) + ": not a result line: " + e.what());
    }
  }
  return lines;
}

void WriteText(const fs::path& p, const std::string& text) { WriteFileAtomic(p.string(), text); }

}  // namespace

namespace {

void RefuseDuplicates(const std::vector<std::string>& v, const char* what) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::find(v.begin(), v.begin() + i, v[i]) != v.begin() + i)
      throw std::invalid_argument(std::string(what) + " '" + v[i] + "' is named twice");
}

// A sweep directory is resumed in place: it must be absent, empty, or a sweep wmr wrote.
fs::path SweepTarget(const std::string& typed) {
  const fs::path target = ResolveOutput(typed, "--out");
  std::error_code ec;
  const auto st = fs::status(target, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw OutputError("'" + typed + "' exists and is not a directory");
    if (MarkerKind(target) != "sweep" && !fs::is_empty(target, ec))
      throw OutputError("'" + typed + "' is not a sweep directory wmr wrote (its " + kMarker +
                        " marker says so): choose another --out");
  }
  return target;
}

class DiscardRows final : public RowSink {
 public:
  void Columns(const std::vector<std::string>&) override {}
  void Rows(const double*, std::size_t) override {}
};

// flock on DIR/.wmr-lock, held for the process's life of the sweep: a second sweep on the
// same directory (a requeued job, a second terminal) is refused instead of doubling lines.
class DirLock {
 public:
  DirLock(const fs::path& dir, const std::string& typed) {
    fd_ = ::open((dir / ".wmr-lock").c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open " + (dir / ".wmr-lock").string() + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw OutputError("another wmr sweep is writing " + typed + " now: wait for it, or choose another --out");
    }
  }
  ~DirLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  DirLock(DirLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

json ReadManifest(const fs::path& path) {
  std::ifstream in(path);
  json m = json::parse(in, nullptr, false);
  if (!m.is_object()) throw std::runtime_error(path.string() + ": not a sweep manifest");
  for (const char* k : {"draws", "shard", "shards"})
    if (!m.contains(k) || !m[k].is_number_integer()) throw std::runtime_error(path.string() + ": '" + k + "' is not a whole number");
  if (!m.contains("sweep") || !m["sweep"].is_string() || !m.contains("seed") || !m["seed"].is_number_unsigned())
    throw std::runtime_error(path.string() + ": 'sweep' or 'seed' missing");
  if (!m.contains("controllers") || !m["controllers"].is_array() || !m.contains("plants") || !m["plants"].is_array())
    throw std::runtime_error(path.string() + ": 'controllers' and 'plants' must be lists");
  const long long draws = m["draws"].get<long long>(), shard = m["shard"].get<long long>(),
                  shards = m["shards"].get<long long>();
  if (draws < 0 || draws > 10000000 || shards < 1 || shards > 100000 || shard < 0 || shard >= shards)
    throw std::runtime_error(path.string() + ": draws, shard or shards out of range");
  return m;
}

// Creates or reopens a sweep directory under its lock; a directory of another sweep (its
// sweep.json differs) is refused, naming what differs.
DirLock OpenSweepDir(const fs::path& dir, const std::string& typed, const json& manifest) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + typed + ": " + ec.message());
  DirLock lock(dir, typed);
  const fs::path manifest_path = dir / "sweep.json";
  if (!IsWmrOutput(dir)) WriteMarker(dir, "sweep");  // SweepTarget let only an empty or new one through
  if (fs::exists(manifest_path)) {
    std::ifstream in(manifest_path);
    const json old = json::parse(in, nullptr, false);
    if (old != manifest)
      throw OutputError(typed + " holds another sweep: its sweep.json differs in " +
                        (old.is_object() ? Differences(old, manifest) : std::string("everything (unreadable)")) +
                        "; choose another --out");
  } else {
    WriteText(manifest_path, manifest.dump(2) + "\n");
  }
  return lock;
}

using DrawMap = std::map<int, std::pair<Scenario, std::vector<std::string>>>;  // draw -> (scenario, sets)

// Every draw of this shard, validated before anything runs; with the MuJoCo plant in the sweep,
// each draw is also checked against the model, so a configuration error is never counted as a
// failed run. Throws ConfigError naming the vary item that drew a bad value.
DrawMap ValidateDraws(const SweepSpec& spec, const std::vector<int>& draws, const std::string& base_text,
                      const Scenario& base, const YAML::Node& resolved) {
  const bool mujoco = std::find(spec.plants.begin(), spec.plants.end(), "mujoco") != spec.plants.end();
  DrawMap scenarios;
  std::vector<Problem> problems;
  for (int i : draws) {
    try {
      auto sets = Draw(spec, i, resolved);
      std::vector<std::string> checked = sets;
      if (mujoco) checked.push_back("plant.type=mujoco");
      Scenario s = ParseScenario(base_text, spec.base, checked);
      s.plant.type = base.plant.type;
      scenarios.emplace(i, std::make_pair(std::move(s), sets));
    } catch (const ConfigError& e) {
      // a drawn override's problem belongs to the vary item that drew it
      for (Problem p : e.problems()) {
        if (p.file.rfind("--set ", 0) == 0) {
          const std::string assignment = p.file.substr(6);
          const std::string key = assignment.substr(0, assignment.find('='));
          p.file = spec.file;
          p.line = 0;
          for (const auto& item : spec.vary)
            if (std::find(item.keys.begin(), item.keys.end(), key) != item.keys.end()) p.line = item.line;
          p.message = "draw " + std::to_string(i) + " (" + assignment + "): " + p.message;
        } else {
          p.message = "draw " + std::to_string(i) + ": " + p.message;
        }
        problems.push_back(p);
      }
      if (problems.size() >= 3) break;  // one bad distribution fails every draw: enough said
    }
  }
  if (!problems.empty()) throw ConfigError(problems);
  return scenarios;
}

// controllers.*.KEY over the controllers whose section in the resolved base has KEY. The
// manifest stores the expansion: a changed controller list is another sweep to resume or merge.
void ExpandAgainst(SweepSpec& spec, const YAML::Node& resolved) {
  ExpandControllerKeys(spec, ControllerNames(), [&](const std::string& key) {
    YAML::Node n;
    return Find(resolved, key, n);
  });
}

struct Task {
  int draw;
  std::string controller, plant;
};

// Resume: the runs of this shard without a line in `results` yet (a torn last line is cut off).
std::vector<Task> PendingTasks(const SweepSpec& spec, const std::vector<int>& draws, const json& manifest,
                               const fs::path& results, SweepOutcome& out) {
  std::set<std::string> done;
  std::size_t n = 0;
  for (const json& line : ReadLines(results, true)) done.insert(CheckedKey(line, manifest, results, ++n));
  out.done_before = static_cast<long>(done.size());
  std::vector<Task> tasks;
  for (int i : draws)
    for (const auto& p : spec.plants)
      for (const auto& c : spec.controllers) {
        ++out.total;
        if (!done.count(Key(i, c, p))) tasks.push_back({i, c, p});
      }
  return tasks;
}

std::string RunName(int draw, const std::string& controller, const std::string& plant) {
  return "draw " + std::to_string(draw) + ", " + controller + " on " + plant;
}

// One run of a sweep. What the closed loop throws (a controller's exception) is a failed run;
// an ExternalError (a model that cannot be opened or compiled now) is tried again and then
// thrown: it is never the run's outcome (simulation.h).
RunResult RunOne(Scenario s, int draw, const std::string& controller_name, const std::string& plant_name) {
  s.controller = controller_name;
  s.plant.type = plant_name;
  RunResult r;
  WithRetries(RunName(draw, controller_name, plant_name), [&] {
    try {
      DiscardRows no_log;  // a line needs the metrics only: memory independent of the run's length
      r = RunScenario(s, nullptr, &no_log);
    } catch (const ExternalError&) {
      throw;
    } catch (const std::exception& e) {
      r = RunResult{};
      r.complete = false;
      r.failure = e.what();
    }
  });
  return r;
}

// The first ExternalError of a sweep's runs: the sweep then starts no further run.
class FirstExternalError {
 public:
  bool Seen() const { return seen_; }
  void Note(const ExternalError& e, const std::string& run) {
    std::lock_guard<std::mutex> guard(mutex_);
    if (!seen_) error_ = std::make_unique<ExternalError>(e.cause(), run + ": " + e.what());
    seen_ = true;
  }
  // Throws the error, saying what became of the sweep, if there was one.
  void Throw(long recorded) const {
    if (!error_) return;
    throw ExternalError(error_->cause(), std::string(error_->what()) + "; the sweep stopped with " +
                                             std::to_string(recorded) +
                                             " runs recorded now and none recorded for this error: fix its cause, "
                                             "then run the same command again to resume");
  }

 private:
  std::mutex mutex_;
  std::atomic<bool> seen_{false};
  std::unique_ptr<ExternalError> error_;
};

// Runs `tasks` on `jobs` threads, appending each run's line to `results` as it finishes (flushed);
// the counts go into `out`. Throws std::runtime_error (a write error) and ExternalError (a run
// that could not start: the runs in flight finish, no further one starts).
void RunTasks(const SweepSpec& spec, const std::vector<Task>& tasks, const DrawMap& scenarios,
              const fs::path& results, int jobs, SweepOutcome& out) {
  const int fd = ::open(results.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  std::FILE* f = fd < 0 ? nullptr : ::fdopen(fd, "ab");
  if (!f) {
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot append to " + results.string() + ": " + std::strerror(errno));
  }
  std::mutex io;
  std::atomic<long> ran{0}, failed{0};
  std::atomic<bool> interrupted{false};
  std::string write_error;
  std::atomic<bool> cannot_write{false};
  FirstExternalError external;
  RunPool(jobs, tasks.size(), [&](std::size_t k) {
    if (cannot_write || external.Seen()) return;  // a full disk: the remaining work would be lost as well
    if (StopRequested()) {
      interrupted = true;
      return;
    }
    const Task& t = tasks[k];
    const auto& [scenario, sets] = scenarios.at(t.draw);
    RunResult r;
    try {
      r = RunOne(scenario, t.draw, t.controller, t.plant);
    } catch (const ExternalError& e) {
      if (StopRequested()) {  // the retries were cut short: rerun on resume
        interrupted = true;
        return;
      }
      external.Note(e, RunName(t.draw, t.controller, t.plant));
      return;
    }
    if (StopRequested() && !r.complete) {  // interrupted mid-run: not a result; rerun on resume
      interrupted = true;
      return;
    }
    const std::string text =
        Line(spec, t.draw, t.controller, t.plant, sets, r).dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
    std::lock_guard<std::mutex> guard(io);
    if (std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fflush(f) != 0) {
      if (write_error.empty()) write_error = "cannot write " + results.string() + ": " + std::strerror(errno);
      cannot_write = true;
    }
    ++ran;
    if (!r.complete) ++failed;
  });
  std::fclose(f);
  if (!write_error.empty()) throw std::runtime_error(write_error);
  external.Throw(ran);
  out.ran = ran;
  out.failed = failed;
  out.interrupted = interrupted;
}

}  // namespace

SweepOutcome RunSweep(const SweepOptions& o) {
  SweepSpec spec = LoadSweepFile(o.file);
  if (o.draws > 0) spec.draws = o.draws;
  if (!o.controllers.empty()) spec.controllers = o.controllers;
  if (!o.plants.empty()) spec.plants = o.plants;
  if (spec.controllers.empty()) spec.controllers = ControllerNames();
  if (spec.plants.empty()) spec.plants = PlantNames();
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
    throw std::invalid_argument("--shard K/N needs 0 <= K < N");
  RefuseDuplicates(spec.controllers, "controller");
  RefuseDuplicates(spec.plants, "plant");

  SweepOutcome out;
  out.out = !o.out.empty() ? o.out
                           : "results/runs/sweep-" + spec.name +
                                 (o.shards > 1 ? "-shard" + std::to_string(o.shard) + "-of-" + std::to_string(o.shards) : "");
  const fs::path dir = SweepTarget(out.out);

  // validate the base and every draw before anything runs
  const std::string base_text = ReadText(spec.base);
  const Scenario base = ParseScenario(base_text, spec.base, spec.sets);
  const std::string base_resolved = EmitScenario(base);
  std::vector<int> draws;
  for (int i = o.shard; i < spec.draws; i += o.shards) draws.push_back(i);
  const YAML::Node resolved = YAML::Load(base_resolved);
  ExpandAgainst(spec, resolved);
  const DrawMap scenarios = ValidateDraws(spec, draws, base_text, base, resolved);

  const json manifest = Manifest(spec, base_resolved, o.shard, o.shards);
  const DirLock lock = OpenSweepDir(dir, out.out, manifest);

  const fs::path results = dir / "results.jsonl";
  const std::vector<Task> tasks = PendingTasks(spec, draws, manifest, results, out);

  RunTasks(spec, tasks, scenarios, results, o.jobs, out);
  if (!out.interrupted) WriteSweepTables(results.string(), out.out);
  return out;
}

void MergeSweeps(const std::vector<std::string>& dirs, const std::string& out, bool force) {
  const fs::path target = ResolveOutput(out, "--out");
  for (const auto& d : dirs) {
    std::error_code ec;
    const fs::path in = fs::weakly_canonical(fs::absolute(d), ec);
    if (!ec && (in == target || fs::path(target).lexically_relative(in).string().rfind("..", 0) != 0 ||
                in.lexically_relative(target).string().rfind("..", 0) != 0))
      throw OutputError("--out " + out + " overlaps the input directory " + d + ": choose another --out");
  }
  CheckReplaceable(target, force, out);

  json first;
  std::set<int> shards_seen;
  int shards = 0;
  std::map<std::string, json> lines;
  std::vector<std::string> doubled;
  for (const auto& d : dirs) {
    if (!fs::exists(fs::path(d) / "sweep.json")) throw std::runtime_error(d + ": no sweep.json (not a sweep directory)");
    json m = ReadManifest(fs::path(d) / "sweep.json");
    json identity = m;
    identity.erase("shard");
    if (first.is_null()) {
      first = identity;
      shards = m["shards"].get<int>();
    } else if (identity != first) {
      throw std::runtime_error(d + ": belongs to another sweep (its sweep.json differs in " + Differences(identity, first) + ")");
    }
    if (!shards_seen.insert(m["shard"].get<int>()).second)
      throw std::runtime_error(d + ": shard " + std::to_string(m["shard"].get<int>()) + " given twice");
    std::size_t n = 0;
    const fs::path results = fs::path(d) / "results.jsonl";
    for (json& line : ReadLines(results, false)) {
      const std::string k = CheckedKey(line, m, results, ++n);
      if (!lines.emplace(k, std::move(line)).second) doubled.push_back(k);
    }
  }
  if (first.is_null()) throw std::runtime_error("merge: no directories");
  std::vector<std::string> missing;
  for (int s = 0; s < shards; ++s)
    if (!shards_seen.count(s)) missing.push_back("shard " + std::to_string(s) + " of " + std::to_string(shards));
  const int draws = first["draws"].get<int>();
  for (int i = 0; i < draws; ++i)
    for (const auto& p : first["plants"])
      for (const auto& c : first["controllers"])
        if (shards_seen.count(i % shards) && !lines.count(Key(i, c.get<std::string>(), p.get<std::string>())))
          missing.push_back(Key(i, c.get<std::string>(), p.get<std::string>()));
  if (!missing.empty() || !doubled.empty()) {
    std::string msg = "merge: ";
    if (!missing.empty()) {
      msg += std::to_string(missing.size()) + " missing (";
      for (std::size_t i = 0; i < std::min<std::size_t>(missing.size(), 10); ++i) msg += (i ? ", " : "") + missing[i];
      msg += missing.size() > 10 ? ", ...)" : ")";
    }
    if (!doubled.empty()) {
      msg += std::string(missing.empty() ? "" : "; ") + std::to_string(doubled.size()) + " doubled (";
      for (std::size_t i = 0; i < std::min<std::size_t>(doubled.size(), 10); ++i) msg += (i ? ", " : "") + doubled[i];
      msg += doubled.size() > 10 ? ", ...)" : ")";
    }
    throw std::runtime_error(msg + "; nothing written");
  }
  // sorted by draw, plant, controller
  std::vector<const json*> sorted;
  for (const auto& [k, j] : lines) sorted.push_back(&j);
  std::sort(sorted.begin(), sorted.end(), [](const json* a, const json* b) {
    return std::make_tuple((*a)["draw"].get<int>(), (*a)["plant"].get<std::string>(), (*a)["controller"].get<std::string>()) <
           std::make_tuple((*b)["draw"].get<int>(), (*b)["plant"].get<std::string>(), (*b)["controller"].get<std::string>());
  });
  Staging stage(target, "sweep", out);
  std::string text;
  for (const json* j : sorted) text += j->dump() + "\n";
  WriteText(stage.dir() / "results.jsonl", text);
  json m = first;
  m["shard"] = 0;
  m["shards"] = 1;
  WriteText(stage.dir() / "sweep.json", m.dump(2) + "\n");
  WriteSweepTables((stage.dir() / "results.jsonl").string(), stage.dir().string());
  stage.Commit(force);
}

void WriteSweepTables(const std::string& jsonl, const std::string& dir) {
  struct Group {
    long n = 0, failed = 0;
    std::map<std::string, std::vector<double>> v;  // index -> values over complete runs
  };
  std::map<std::pair<std::string, std::string>, Group> groups;  // (controller, plant)
  static const char* kinds[3] = {"rmse", "ise", "settling_time"};
  for (const json& line : ReadLines(jsonl, false)) {
    // .at(): a line of the wrong shape is an error here, never undefined behaviour
    Group& g = groups[{line.at("controller").get<std::string>(), line.at("plant").get<std::string>()}];
    ++g.n;
    if (!line.at("complete").get<bool>()) {
      ++g.failed;
      continue;
    }
    for (const char* kind : kinds)
      for (const char* a : kAxes) {
        const json& x = line.at("axes").at(a).at(kind);
        g.v[std::string(kind) + "_" + a].push_back(x.is_null() ? kInf : x.get<double>());
      }
  }
  auto stats = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    std::array<double, 4> s{std::nan(""), std::nan(""), std::nan(""), std::nan("")};  // mean median p95 worst
    if (v.empty()) return s;
    double sum = 0;
    for (double x : v) sum += x;
    s[0] = sum / v.size();
    s[1] = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    s[2] = v[static_cast<std::size_t>(std::ceil(0.95 * v.size())) - 1];  // nearest rank
    s[3] = v.back();
    return s;
  };
  auto cell = [](double x) {
    if (std::isnan(x)) return std::string("-");
    if (std::isinf(x)) return std::string("never");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return std::string(buf);
  };
  std::string csv = "controller,plant,index,runs,failed,failure_rate,mean,median,p95,worst\n";
  std::string md =
      "| controller | plant | runs | failure rate | RMSE x [m] mean / median / p95 / worst | RMSE y [m] | RMSE theta [rad] | "
      "settling theta [s] median / p95 |\n|---|---|---|---|---|---|---|---|\n";
  for (auto& [key, g] : groups) {
    const double rate = g.n ? static_cast<double>(g.failed) / g.n : 0.0;
    for (auto& [index, values] : g.v) {
      const auto s = stats(values);
      csv += key.first + "," + key.second + "," + index + "," + std::to_string(g.n) + "," + std::to_string(g.failed) + "," +
             ShortestDouble(rate);
      for (double x : s) csv += "," + (std::isnan(x) ? std::string() : (std::isinf(x) ? std::string("inf") : ShortestDouble(x)));
      csv += "\n";
    }
    md += "| " + key.first + " | " + key.second + " | " + std::to_string(g.n) + " | " + cell(100.0 * rate) + " % |";
    for (const char* a : kAxes) {
      const auto s = stats(g.v["rmse_" + std::string(a)]);
      md += " " + cell(s[0]) + " / " + cell(s[1]) + " / " + cell(s[2]) + " / " + cell(s[3]) + " |";
    }
    const auto st = stats(g.v["settling_time_theta"]);
    md += " " + cell(st[1]) + " / " + cell(st[2]) + " |\n";
  }
  md += "\nOver complete runs; a failed run (divergence, MuJoCo warning) counts in the failure rate only. "
        "p95: nearest rank. Settling never reached counts as infinite.\n";
  WriteText(fs::path(dir) / "table.md", md);
  WriteText(fs::path(dir) / "table.csv", csv);
}

}  // namespace wmr
