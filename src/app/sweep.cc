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
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <exception>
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
#include "fnv1a.h"
#include "mujoco_plant.h"
#include "numeric_text.h"
#include "output.h"
#include "plants.h"
#include "pool.h"
#include "regular_file.h"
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

// The base scenario's value of each relative or offset vary key that has one (BaseValues).
using BaseValues = std::map<std::string, double>;

// Draw `index`: the fixed sets, then one value per vary key; a function of (spec, index, base)
// alone. Throws ConfigError when a relative or offset key has no number in the base.
std::vector<std::string> Draw(const SweepSpec& spec, int index, const BaseValues& base) {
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
      case VaryItem::Kind::kLevels:  // no generator draw: the other items' values stay as they were
        choice = item.choices[LevelOf(spec, v, index)];
        break;
      case VaryItem::Kind::kDrawIndex:
        choice = std::to_string(item.first + static_cast<std::uint64_t>(index));
        break;
    }
    const bool literal = item.kind != VaryItem::Kind::kUniform && item.kind != VaryItem::Kind::kNormal;
    for (const auto& key : item.keys) {
      if (literal) {
        sets.push_back(key + "=" + choice);
        continue;
      }
      double value = u;
      if (item.mode != VaryItem::Mode::kAbsolute) {
        const auto found = base.find(key);
        if (found == base.end()) {
          problems.push_back({spec.file, item.line, "vary[" + std::to_string(v) + "]",
                              "'" + key + "' has no numeric value in the base scenario to be " +
                                  (item.mode == VaryItem::Mode::kRelative ? "scaled" : "offset")});
          continue;
        }
        const double b = found->second;
        value = item.mode == VaryItem::Mode::kRelative ? b * u : b + u;
      }
      sets.push_back(key + "=" + ShortestDouble(value));
    }
  }
  if (!problems.empty()) throw ConfigError(problems);
  return sets;
}

const char* const kKinds[] = {"uniform", "normal", "choice", "levels", "draw_index"};
const char* const kModes[] = {"absolute", "relative", "offset"};

// The base values of the relative and offset vary keys, from the resolved base scenario.
BaseValues BaseValuesOf(const SweepSpec& spec, const YAML::Node& resolved) {
  BaseValues values;
  for (const auto& item : spec.vary)
    if (item.mode != VaryItem::Mode::kAbsolute)
      for (const auto& key : item.keys)
        if (double b; Lookup(resolved, key, b)) values[key] = b;
  return values;
}

// sweep.json's vary: each item as drawn, with the base value of each relative or offset key, so
// that a line's sets can be drawn again from sweep.json alone (VaryFromJson).
json VaryJson(const std::vector<VaryItem>& vary, const BaseValues& base) {
  json out = json::array();
  for (const auto& v : vary) {
    json j{{"keys", v.keys}, {"mode", kModes[static_cast<int>(v.mode)]}};
    const char* kind = kKinds[static_cast<int>(v.kind)];
    if (v.kind == VaryItem::Kind::kChoice || v.kind == VaryItem::Kind::kLevels) j[kind] = v.choices;
    else if (v.kind == VaryItem::Kind::kDrawIndex) j[kind] = v.first;
    else j[kind] = {v.a, v.b};
    if (v.mode != VaryItem::Mode::kAbsolute) {
      j["base"] = json::array();
      for (const auto& key : v.keys) j["base"].push_back(base.count(key) ? json(base.at(key)) : json(nullptr));
    }
    out.push_back(j);
  }
  return out;
}

// The vary items and base values of a sweep.json's vary (VaryJson's inverse). Throws
// std::runtime_error naming the item that is not of that shape.
std::vector<VaryItem> VaryFromJson(const json& vary, BaseValues& base, const std::string& where) {
  std::vector<VaryItem> items;
  for (std::size_t i = 0; vary.is_array() && i < vary.size(); ++i) {
    const json& j = vary[i];
    auto bad = [&] { return std::runtime_error(where + ": vary[" + std::to_string(i) + "] is not of the shape wmr writes"); };
    VaryItem item;
    if (!j.is_object() || !j.contains("keys") || !j["keys"].is_array() || !j.contains("mode")) throw bad();
    for (const auto& k : j["keys"]) item.keys.push_back(k.is_string() ? k.get<std::string>() : throw bad());
    const auto mode = std::find(std::begin(kModes), std::end(kModes), j["mode"].is_string() ? j["mode"].get<std::string>() : "");
    if (mode == std::end(kModes)) throw bad();
    item.mode = static_cast<VaryItem::Mode>(mode - std::begin(kModes));
    int kinds = 0;
    for (int k = 0; k < static_cast<int>(std::size(kKinds)); ++k) {
      if (!j.contains(kKinds[k])) continue;
      ++kinds;
      item.kind = static_cast<VaryItem::Kind>(k);
      const json& v = j[kKinds[k]];
      if (item.kind == VaryItem::Kind::kDrawIndex) {
        if (!v.is_number_unsigned()) throw bad();
        item.first = v.get<std::uint64_t>();
        continue;
      }
      if (!v.is_array() || v.empty()) throw bad();
      if (item.kind == VaryItem::Kind::kChoice || item.kind == VaryItem::Kind::kLevels) {
        for (const auto& c : v) item.choices.push_back(c.is_string() ? c.get<std::string>() : throw bad());
      } else if (v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
        throw bad();
      } else {
        item.a = v[0].get<double>();
        item.b = v[1].get<double>();
      }
    }
    if (kinds != 1) throw bad();
    if (item.mode != VaryItem::Mode::kAbsolute) {
      const json b = j.value("base", json());
      if (!b.is_array() || b.size() != item.keys.size()) throw bad();
      for (std::size_t k = 0; k < b.size(); ++k)
        if (b[k].is_number()) base[item.keys[k]] = b[k].get<double>();
    }
    items.push_back(std::move(item));
  }
  return items;
}

// Everything that decides a sweep's lines: resume and merge refuse a directory whose sweep.json
// differs in any of it. `models`: ModelIdentity of each model file the sweep's MuJoCo runs read.
json Manifest(const SweepSpec& spec, const std::string& base_resolved, const BaseValues& base,
              const std::vector<std::string>& models, int shard, int shards) {
  return {{"sweep", spec.name},         {"seed", spec.seed},       {"draws", spec.draws},
          {"base", spec.base},          {"base_scenario_fnv1a64", Fnv1a64().Add(base_resolved).Hex()},
          {"sets", spec.sets},          {"vary", VaryJson(spec.vary, base)},
          {"models_fnv1a64", models},
          {"controllers", spec.controllers}, {"plants", spec.plants}, {"shard", shard}, {"shards", shards}};
}

// The sweep a manifest describes, as far as its lines go (draws, seed, sets, vary, lists).
struct ManifestSweep {
  SweepSpec spec;
  BaseValues base;
};
ManifestSweep SweepOfManifest(const json& m, const std::string& where) {
  ManifestSweep ms;
  ms.spec.file = where;
  ms.spec.name = m["sweep"].get<std::string>();
  ms.spec.seed = m["seed"].get<std::uint64_t>();
  ms.spec.draws = m["draws"].get<int>();
  for (const auto& s : m.value("sets", json::array()))
    ms.spec.sets.push_back(s.is_string() ? s.get<std::string>() : throw std::runtime_error(where + ": sets must be strings"));
  ms.spec.vary = VaryFromJson(m.value("vary", json()), ms.base, where);
  return ms;
}

// The keys in which two manifests differ, for the message.
std::string Differences(const json& a, const json& b) {
  std::string d;
  std::set<std::string> named;
  for (const auto* m : {&a, &b})
    for (auto it = m->begin(); it != m->end(); ++it) {
      const bool differs = !a.contains(it.key()) || !b.contains(it.key()) || a[it.key()] != b[it.key()];
      if (differs && named.insert(it.key()).second) {
        d += (d.empty() ? "" : ", ") + it.key();
        if (it.key() == "models_fnv1a64") d += " (the MuJoCo model's files: edited in between?)";
        if (it.key() == "base_scenario_fnv1a64") d += " (the resolved base scenario)";
      }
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
  PutIndices(j, r.metrics, kResultsLine, false);
  if (r.has_window) {  // from the disturbance onset
    PutIndices(j["window"], r.window, kResultsWindow, true);
    j["window"]["start"] = r.window_start;
  } else {
    j["window"] = nullptr;
  }
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  j["second_layer_denominator_min"] = num(r.second_layer_den_min);
  return j;
}

std::string Key(int draw, const std::string& c, const std::string& p) {
  return std::to_string(draw) + "/" + p + "/" + c;
}

// A line's run: its draw and the indices of its plant and controller in the manifest's lists.
struct LineKey {
  int draw;
  std::size_t plant, controller;
};

std::size_t IndexIn(const json& list, const json& name) {
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i] == name) return i;
  return list.size();
}

// A result line belongs to the sweep of `manifest` (and its shard), and its sets are those the
// manifest draws for it (`sweep`): else a clear error, so a stray, edited or forged line is
// never counted. Returns its run.
LineKey CheckedKey(const json& line, const json& manifest, const ManifestSweep& sweep, const fs::path& path,
                   std::size_t n) {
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
  const LineKey key{static_cast<int>(draw), IndexIn(manifest["plants"], line["plant"]),
                    IndexIn(manifest["controllers"], line["controller"])};
  if (key.controller == manifest["controllers"].size() || key.plant == manifest["plants"].size())
    throw bad("controller or plant not in the sweep");
  if (line.value("sweep", json()) != manifest.value("sweep", json()) ||
      line.value("seed", json()) != manifest.value("seed", json()))
    throw bad("sweep name or seed differs");
  if (!line["complete"].get<bool>() && !line.value("failure", json()).is_string()) throw bad("a failed run without its failure");
  // the shape the tables read
  const json axes = line.value("axes", json());
  for (const char* a : kAxes)
    for (const char* k : {"rmse", "ise", "settling_time"})
      if (!axes.is_object() || !axes.contains(a) || !axes[a].is_object() || !axes[a].contains(k) ||
          !(axes[a][k].is_number() || axes[a][k].is_null()))
        throw bad(std::string("axes.") + a + "." + k + " missing or not a number");
  std::vector<std::string> sets;
  try {
    sets = Draw(sweep.spec, key.draw, sweep.base);
  } catch (const ConfigError& e) {
    throw std::runtime_error(path.string() + ":" + std::to_string(n) + ": sweep.json cannot draw it: " + e.what());
  }
  if (line.value("sets", json()) != json(sets))
    throw bad("its sets are not those sweep.json draws for draw " + std::to_string(key.draw) + " (an edited or forged line)");
  return key;
}

// Calls f(line, n) for each complete line of a results.jsonl in order (n from 1), one line in
// memory at a time; a torn last line (no newline) is cut off the file when `repair`, else an error.
template <class F>
void ForEachLine(const fs::path& path, bool repair, F&& f) {
  std::error_code ec;
  const auto st = fs::symlink_status(path, ec);
  if (!fs::exists(st)) return;
  // opened without blocking and checked to be a regular file (a FIFO would hang), then read one
  // line at a time: memory does not grow with the file
  const int fd = OpenRegularFile(path.string(), {std::numeric_limits<std::size_t>::max(), true});
  std::unique_ptr<FILE, int (*)(FILE*)> file(::fdopen(fd, "rb"), std::fclose);
  if (!file) {
    ::close(fd);
    throw std::runtime_error("cannot read " + path.string());
  }
  std::unique_ptr<char, void (*)(void*)> buf(nullptr, std::free);
  std::size_t cap = 0;
  std::uintmax_t complete = 0;  // bytes of the complete lines
  std::size_t n = 0;
  for (;;) {
    char* raw = buf.release();
    const ssize_t len = ::getline(&raw, &cap, file.get());
    buf.reset(raw);
    if (len < 0) break;
    std::string line(raw, static_cast<std::size_t>(len));
    if (line.back() != '\n') {  // no newline after it
      if (!repair) throw std::runtime_error(path.string() + ": the last line is incomplete");
      fs::resize_file(path, complete);
      return;
    }
    line.pop_back();
    complete += static_cast<std::uintmax_t>(len);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      throw std::runtime_error(path.string() + ":" + std::to_string(n + 1) + ": not a result line: " + e.what());
    }
    f(j, ++n);
  }
  if (std::ferror(file.get())) throw std::runtime_error("cannot read " + path.string());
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

constexpr std::size_t kMaxManifestBytes = std::size_t{16} << 20;  // sweep.json

json ReadManifest(const fs::path& path) {
  json m = json::parse(ReadRegularFile(path.string(), {kMaxManifestBytes, true}), nullptr, false);
  if (!m.is_object()) throw std::runtime_error(path.string() + ": not a sweep manifest");
  for (const char* k : {"draws", "shard", "shards"})
    if (!m.contains(k) || !m[k].is_number_integer()) throw std::runtime_error(path.string() + ": '" + k + "' is not a whole number");
  if (!m.contains("sweep") || !m["sweep"].is_string() || !m.contains("seed") || !m["seed"].is_number_unsigned())
    throw std::runtime_error(path.string() + ": 'sweep' or 'seed' missing");
  if (!m.contains("controllers") || !m["controllers"].is_array() || !m.contains("plants") || !m["plants"].is_array())
    throw std::runtime_error(path.string() + ": 'controllers' and 'plants' must be lists");
  // of names wmr knows, each once: the runs of a sweep stay as many as a real one can have
  for (const auto& [field, known] : {std::make_pair("controllers", ControllerNames()), std::make_pair("plants", PlantNames())})
    for (std::size_t i = 0; i < m[field].size(); ++i)
      if (!m[field][i].is_string() || std::find(known.begin(), known.end(), m[field][i].get<std::string>()) == known.end() ||
          IndexIn(m[field], m[field][i]) != i)
        throw std::runtime_error(path.string() + ": '" + field + "' must name known " + field + ", each once");
  const long long draws = m["draws"].get<long long>(), shard = m["shard"].get<long long>(),
                  shards = m["shards"].get<long long>();
  if (draws < 0 || draws > kMaxDraws || shards < 1 || shards > 100000 || shard < 0 || shard >= shards)
    throw std::runtime_error(path.string() + ": draws, shard or shards out of range");
  return m;
}

// A sweep.json an earlier wmr wrote (it does not name the model files the lines were run on, and
// that wmr recorded a model it could not read as failed runs): its lines are refused, not mixed.
std::string EarlierManifest(const json& m, const std::string& dir) {
  if (!m.is_object() || m.contains("models_fnv1a64")) return "";
  return dir + " was written by an earlier wmr, whose sweep.json does not identify the model files and whose "
               "lines may count a model it could not read as failed runs: its lines are not mixed with new ones";
}

// Creates or reopens a sweep directory under its lock; a directory of another sweep (its
// sweep.json differs) is refused, naming what differs, as are lines without a sweep.json.
DirLock OpenSweepDir(const fs::path& dir, const std::string& typed, const json& manifest) {
  BeginWriting();  // from here a signal stops the runs and keeps the lines written
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + typed + ": " + ec.message());
  DirLock lock(dir, typed);
  const fs::path manifest_path = dir / "sweep.json";
  if (!IsWmrOutput(dir)) WriteMarker(dir, "sweep");  // SweepTarget let only an empty or new one through
  if (fs::exists(fs::symlink_status(manifest_path))) {
    const json old = json::parse(ReadRegularFile(manifest_path.string(), {kMaxManifestBytes, true}), nullptr, false);
    if (const std::string why = EarlierManifest(old, typed); !why.empty())
      throw OutputError(why + "; run the sweep into another --out");
    if (old != manifest)
      throw OutputError(typed + " holds another sweep: its sweep.json differs in " +
                        (old.is_object() ? Differences(old, manifest) : std::string("everything (unreadable)")) +
                        "; choose another --out");
  } else if (fs::file_size(dir / "results.jsonl", ec) > 0 && !ec) {
    throw OutputError(typed + " holds result lines but no sweep.json: what they were run with is unknown, so they "
                              "are not adopted; choose another --out");
  } else {
    WriteText(manifest_path, manifest.dump(2) + "\n");
  }
  return lock;
}

// A problem of an override the sweep made belongs to the sweep file: a fixed `sets` entry at its
// line, a drawn value at its vary key's line. `sets` is what was applied (the fixed ones first);
// `draw` < 0 for the base alone.
Problem Blame(Problem p, const SweepSpec& spec, const std::vector<std::string>& sets, int draw) {
  const std::string at_draw = draw < 0 ? "" : "draw " + std::to_string(draw);
  if (p.file.rfind("--set ", 0) != 0) {
    if (!at_draw.empty()) p.message = at_draw + ": " + p.message;
    return p;
  }
  const std::string assignment = p.file.substr(6);
  const std::size_t k = std::find(sets.begin(), sets.end(), assignment) - sets.begin();
  p.file = spec.file;
  p.line = 0;
  if (k < spec.sets.size()) {
    p.line = k < spec.set_lines.size() ? spec.set_lines[k] : 0;
    p.message = (at_draw.empty() ? "" : at_draw + ", ") + "sets[" + std::to_string(k) + "] (" + assignment + "): " + p.message;
    return p;
  }
  const std::string key = assignment.substr(0, assignment.find('='));
  for (const auto& item : spec.vary)
    for (std::size_t j = 0; j < item.keys.size(); ++j)
      if (item.keys[j] == key && p.line == 0) p.line = j < item.key_lines.size() ? item.key_lines[j] : item.line;
  p.message = at_draw + " (" + assignment + "): " + p.message;
  return p;
}

// What every draw is parsed from: the base scenario's text and the overlays merged over it.
struct BaseSource {
  std::string text;
  std::vector<std::string> overlays;
  Scenario Parse(const SweepSpec& spec, const std::vector<std::string>& sets) const {
    return ParseScenario(text, spec.base, sets, overlays);
  }
};

// The scenario of draw `i` for its runs (the plant and controller are the run's), and its sets.
std::pair<Scenario, std::vector<std::string>> ResolveDraw(const SweepSpec& spec, int i, const BaseSource& source,
                                                          const BaseValues& base) {
  std::vector<std::string> sets = Draw(spec, i, base);
  std::vector<std::string> parsed = sets;
  parsed.push_back("plant.type=analytic");  // validated with every plant before; no model check again
  return {source.Parse(spec, parsed), std::move(sets)};
}

// The last few draws resolved (ResolveDraw), shared by a sweep's threads: the runs of one draw
// (every plant and controller) follow each other, and parsing a draw costs a few milliseconds.
class DrawCache {
 public:
  using Resolved = std::pair<Scenario, std::vector<std::string>>;
  DrawCache(const SweepSpec& spec, const BaseSource& source, const BaseValues& base, std::size_t capacity)
      : spec_(spec), source_(source), base_(base), capacity_(capacity) {}
  std::shared_ptr<const Resolved> Get(int draw) {
    {
      std::lock_guard<std::mutex> guard(mutex_);
      for (const auto& [i, r] : recent_)
        if (i == draw) return r;
    }
    auto r = std::make_shared<const Resolved>(ResolveDraw(spec_, draw, source_, base_));  // outside the lock
    std::lock_guard<std::mutex> guard(mutex_);
    recent_.emplace_back(draw, r);
    if (recent_.size() > capacity_) recent_.erase(recent_.begin());
    return r;
  }

 private:
  const SweepSpec& spec_;
  const BaseSource& source_;
  const BaseValues& base_;
  const std::size_t capacity_;
  std::mutex mutex_;
  std::vector<std::pair<int, std::shared_ptr<const Resolved>>> recent_;
};

// Every draw of this shard, validated before anything runs, on `jobs` threads (the MuJoCo check
// builds a plant per draw: serial, it held back every sweep's scaling); nothing is kept of a good
// draw, so memory does not grow with the draws. With the MuJoCo plant in the sweep, each draw is
// also checked against the model, so a configuration error is never counted as a failed run.
// Throws ConfigError naming the sweep file's line that drew or set a bad value, with the problems
// of the first draws in order, as one thread would find them. False when a stop request ended it.
bool ValidateDraws(const SweepSpec& spec, int shard, int shards, const BaseSource& source, const BaseValues& base,
                   int jobs) {
  const bool mujoco = std::find(spec.plants.begin(), spec.plants.end(), "mujoco") != spec.plants.end();
  const std::size_t n = spec.draws > shard ? static_cast<std::size_t>((spec.draws - shard + shards - 1) / shards) : 0;
  constexpr std::size_t kEnough = 3;  // one bad distribution fails every draw
  std::mutex mutex;
  std::map<std::size_t, std::vector<Problem>> bad;  // by draw, the draws with problems only
  std::exception_ptr other;
  std::atomic<bool> stopped{false};
  // a draw after kEnough problems of earlier draws would not have been reached one at a time
  auto reached = [&](std::size_t k) {
    std::size_t before = 0;
    for (const auto& [j, ps] : bad)
      if (j < k) before += ps.size();
    return before < kEnough;
  };
  RunPool(jobs, n, [&](std::size_t k) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (other || !reached(k)) return;
    }
    if (StopRequested()) {
      stopped = true;
      return;
    }
    const int i = shard + static_cast<int>(k) * shards;
    std::vector<std::string> sets;
    try {
      sets = Draw(spec, i, base);
      std::vector<std::string> checked = sets;
      if (mujoco) checked.push_back("plant.type=mujoco");
      source.Parse(spec, checked);
    } catch (const ConfigError& e) {
      std::vector<Problem> ps;
      for (const Problem& p : e.problems()) ps.push_back(Blame(p, spec, sets, i));
      std::lock_guard<std::mutex> lock(mutex);
      bad.emplace(k, std::move(ps));
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!other) other = std::current_exception();
    }
  });
  if (other) std::rethrow_exception(other);
  if (stopped) return false;
  std::vector<Problem> problems;
  for (const auto& [k, ps] : bad) {
    if (problems.size() >= kEnough) break;
    problems.insert(problems.end(), ps.begin(), ps.end());
  }
  if (!problems.empty()) throw ConfigError(problems);
  return true;
}

// controllers.*.KEY over the controllers whose section in the resolved base has KEY. The
// manifest stores the expansion: a changed controller list is another sweep to resume or merge.
void ExpandAgainst(SweepSpec& spec, const YAML::Node& resolved) {
  ExpandControllerKeys(spec, ControllerNames(), [&](const std::string& key) {
    YAML::Node n;
    return Find(resolved, key, n);
  });
}

// The runs of a shard in order (draw, plant, controller), by index: nothing stored per run.
struct ShardRuns {
  int shard, shards, draws;
  std::size_t plants, controllers;
  std::size_t Draws() const { return draws > shard ? static_cast<std::size_t>((draws - shard + shards - 1) / shards) : 0; }
  std::size_t size() const { return Draws() * plants * controllers; }
  std::size_t Index(const LineKey& k) const {
    return (static_cast<std::size_t>((k.draw - shard) / shards) * plants + k.plant) * controllers + k.controller;
  }
  LineKey At(std::size_t i) const {
    return {shard + static_cast<int>(i / (plants * controllers)) * shards, i / controllers % plants, i % controllers};
  }
};

// Writes the lines of `results` but those numbered in `drop` through a fresh file renamed over it.
void DropLines(const fs::path& results, const std::vector<bool>& drop) {
  const fs::path tmp = results.string() + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  std::FILE* f = fd < 0 ? nullptr : ::fdopen(fd, "wb");
  if (!f) throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(errno));
  bool ok = true;
  ForEachLine(results, false, [&](const json& line, std::size_t n) {
    if (n < drop.size() && drop[n]) return;
    const std::string text = line.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
    ok = ok && std::fwrite(text.data(), 1, text.size(), f) == text.size();
  });
  ok = std::fflush(f) == 0 && ::fsync(fd) == 0 && ok;
  std::fclose(f);
  if (!ok || ::rename(tmp.c_str(), results.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot rewrite " + results.string() + ": " + std::strerror(err));
  }
}

// Resume: marks in `done` the runs of this shard that `results` holds (a torn last line is cut
// off). A line not of this sweep, forged or doubled is refused; a line that is not its
// controller's own outcome (a run a signal stopped) is dropped from the file, to run again.
void ScanResults(const fs::path& results, const json& manifest, const ShardRuns& runs, std::vector<bool>& done,
                 SweepOutcome& out) {
  const ManifestSweep sweep = SweepOfManifest(manifest, results.string());
  std::vector<bool> drop;
  ForEachLine(results, true, [&](const json& line, std::size_t n) {
    const LineKey key = CheckedKey(line, manifest, sweep, results, n);
    if (!line["complete"].get<bool>() && StoppedFromOutside(line["failure"].get<std::string>())) {
      drop.resize(n + 1);
      drop[n] = true;
      return;
    }
    const std::size_t i = runs.Index(key);
    if (done[i])
      throw std::runtime_error(results.string() + ":" + std::to_string(n) + ": " +
                               Key(key.draw, manifest["controllers"][key.controller].get<std::string>(),
                                   manifest["plants"][key.plant].get<std::string>()) +
                               " is there twice (an edited or mixed file): refused");
    done[i] = true;
    ++out.done_before;
    if (!line["complete"].get<bool>()) ++out.failed_before;
  });
  if (!drop.empty()) DropLines(results, drop);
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

// One finished run: counted, and with --verbose its line.
void ReportRun(Progress& progress, int draw, const std::string& c, const std::string& p, const RunResult& r) {
  progress.Done(!r.complete);
  if (!progress.WantsNotes()) return;
  char b[96];
  std::snprintf(b, sizeof b, r.complete ? "position rmse %.4g m" : "stopped at t = %.4g s: ",
                r.complete ? r.metrics.position.rmse : r.failure_time);
  progress.Note("sweep: draw " + std::to_string(draw) + " " + c + " " + p + ": " + b + (r.complete ? "" : r.failure));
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

// Runs the runs of `runs` not `done` on `jobs` threads, each draw resolved when it runs, appending
// each run's line to `results` as it finishes (flushed); the counts go into `out`. Throws
// std::runtime_error (a write error) and ExternalError (a run that could not start: the runs in
// flight finish, no further one starts).
void RunTasks(const SweepSpec& spec, const ShardRuns& runs, const std::vector<bool>& done, const BaseSource& source,
              const BaseValues& base, const fs::path& results, int jobs, Progress* progress, SweepOutcome& out) {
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
  if (progress) progress->Start(static_cast<long>(std::count(done.begin(), done.end(), false)));
  const unsigned threads = jobs > 0 ? static_cast<unsigned>(jobs) : std::thread::hardware_concurrency();
  DrawCache draws(spec, source, base, 2 * std::max(threads, 4u));  // a draw or two per thread
  RunPool(jobs, runs.size(), [&](std::size_t k) {
    if (done[k] || cannot_write || external.Seen()) return;  // a full disk: the remaining work would be lost as well
    if (StopRequested()) {
      interrupted = true;
      return;
    }
    const LineKey key = runs.At(k);
    const std::string &controller = spec.controllers[key.controller], &plant = spec.plants[key.plant];
    RunResult r;
    std::shared_ptr<const DrawCache::Resolved> draw;
    try {
      draw = draws.Get(key.draw);
      r = RunOne(draw->first, key.draw, controller, plant);
    } catch (const ExternalError& e) {
      if (StopRequested()) {  // the retries were cut short: rerun on resume
        interrupted = true;
        return;
      }
      external.Note(e, RunName(key.draw, controller, plant));
      return;
    } catch (const ConfigError& e) {  // validated before: the input changed under the sweep
      external.Note(ExternalError(ExternalError::Cause::kInput, e.what()), RunName(key.draw, controller, plant));
      return;
    }
    if (StopRequested() && !r.complete) {  // interrupted mid-run: not a result; rerun on resume
      interrupted = true;
      return;
    }
    const std::string text =
        Line(spec, key.draw, controller, plant, draw->second, r).dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
    std::lock_guard<std::mutex> guard(io);
    if (std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fflush(f) != 0) {
      if (write_error.empty()) write_error = "cannot write " + results.string() + ": " + std::strerror(errno);
      cannot_write = true;
    }
    ++ran;
    if (!r.complete) ++failed;
    if (progress) ReportRun(*progress, key.draw, controller, plant, r);
  });
  std::fclose(f);
  if (!write_error.empty()) throw std::runtime_error(write_error);
  external.Throw(ran);
  out.ran = ran;
  out.failed = failed;
  out.interrupted = interrupted;
}

// The MuJoCo models of a sweep with the MuJoCo plant, held (ModelPin) from before its validation
// to its end: the base's model and each plant.model a vary item chooses. Their identities go
// into sweep.json; every run compiles nothing of its own.
class ModelPins {
 public:
  ModelPins(const SweepSpec& spec, const BaseSource& source, const Scenario& base) {
    if (std::find(spec.plants.begin(), spec.plants.end(), "mujoco") == spec.plants.end()) return;
    std::set<std::string> paths{MujocoModelPath(base)};
    for (const auto& item : spec.vary)
      if (std::find(item.keys.begin(), item.keys.end(), "plant.model") != item.keys.end())
        for (const auto& choice : item.choices) {
          std::vector<std::string> sets = spec.sets;
          sets.push_back("plant.model=" + choice);
          sets.push_back("plant.type=analytic");  // the path as a run resolves it; the model is checked below
          try {
            paths.insert(MujocoModelPath(source.Parse(spec, sets)));
          } catch (const ConfigError&) {  // the draws' validation says what is wrong with it
          }
        }
    for (const auto& path : paths) {
      try {
        pins_.push_back(std::make_unique<ModelPin>(path));
      } catch (const ModelError&) {  // the draws' validation names a model it cannot read first
        if (!error_) error_ = std::current_exception();
      }
    }
  }
  // The identities, sorted; throws the error of a model that could not be held.
  std::vector<std::string> Identities() const {
    if (error_) std::rethrow_exception(error_);
    std::set<std::string> ids;
    for (const auto& pin : pins_) ids.insert(pin->identity());
    return {ids.begin(), ids.end()};
  }

 private:
  std::vector<std::unique_ptr<ModelPin>> pins_;
  std::exception_ptr error_;
};

// The base scenario with the fixed sets, a problem of a set blamed on its line in the sweep file.
Scenario ParseBase(const SweepSpec& spec, const BaseSource& source) {
  try {
    return source.Parse(spec, spec.sets);
  } catch (const ConfigError& e) {
    std::vector<Problem> problems;
    for (const Problem& p : e.problems()) problems.push_back(Blame(p, spec, spec.sets, -1));
    throw ConfigError(problems);
  }
}

}  // namespace

SweepOutcome RunSweep(const SweepOptions& o) {
  SweepSpec spec = LoadSweepFile(o.file);
  if (o.draws < 0 || o.draws > kMaxDraws)
    throw std::invalid_argument("--draws must be between 1 and " + std::to_string(kMaxDraws) + " (as the file's draws)");
  if (o.draws > 0) spec.draws = o.draws;
  if (const std::string why = LevelsProblem(spec); !why.empty()) throw std::invalid_argument("--draws: " + why);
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
  const ShardRuns runs{o.shard, o.shards, spec.draws, spec.plants.size(), spec.controllers.size()};
  out.total = static_cast<long>(runs.size());

  // the base, its models held as they are now, then every draw validated before anything runs
  const BaseSource source{ReadText(spec.base), o.overlays};
  const Scenario base = ParseBase(spec, source);
  const std::string base_resolved = EmitScenario(base);
  const YAML::Node resolved = YAML::Load(base_resolved);
  ExpandAgainst(spec, resolved);
  const BaseValues base_values = BaseValuesOf(spec, resolved);
  const ModelPins models(spec, source, base);
  if (!ValidateDraws(spec, o.shard, o.shards, source, base_values, o.jobs)) {
    out.interrupted = out.validating = true;
    return out;
  }

  const json manifest = Manifest(spec, base_resolved, base_values, models.Identities(), o.shard, o.shards);
  const DirLock lock = OpenSweepDir(dir, out.out, manifest);

  const fs::path results = dir / "results.jsonl";
  std::vector<bool> done(runs.size());
  ScanResults(results, manifest, runs, done, out);

  RunTasks(spec, runs, done, source, base_values, results, o.jobs, o.progress, out);
  if (!out.interrupted) WriteSweepTables(results.string(), out.out);
  return out;
}

namespace {

struct MergedLine {
  int draw;
  std::string plant, controller, text;
};

// What the shards given to merge hold so far.
struct MergedShards {
  json identity;  // sweep.json without the shard, the same in every shard
  int shards = 0;
  std::set<int> seen;
  std::vector<bool> present;  // a bit per run of the whole sweep (ShardRuns of shard 0 of 1)
  std::vector<MergedLine> lines;
  long doubled = 0;
  std::vector<std::string> doubled_keys;  // the first ten
};

ShardRuns AllRuns(const json& identity) {
  return {0, 1, identity["draws"].get<int>(), identity["plants"].size(), identity["controllers"].size()};
}

// Reads the shard directory `d` into `merged`, refusing a shard of another sweep or given twice.
void ReadShard(const std::string& d, MergedShards& merged) {
  if (!fs::exists(fs::path(d) / "sweep.json")) throw std::runtime_error(d + ": no sweep.json (not a sweep directory)");
  const json m = ReadManifest(fs::path(d) / "sweep.json");
  if (const std::string why = EarlierManifest(m, d); !why.empty()) throw std::runtime_error(why + ": run that shard again");
  json identity = m;
  identity.erase("shard");
  if (merged.identity.is_null()) {
    merged.identity = identity;
    merged.shards = m["shards"].get<int>();
    merged.present.assign(AllRuns(identity).size(), false);
  } else if (identity != merged.identity) {
    throw std::runtime_error(d + ": belongs to another sweep (its sweep.json differs in " +
                             Differences(identity, merged.identity) + ")");
  }
  if (!merged.seen.insert(m["shard"].get<int>()).second)
    throw std::runtime_error(d + ": shard " + std::to_string(m["shard"].get<int>()) + " given twice");
  const ManifestSweep sweep = SweepOfManifest(m, (fs::path(d) / "sweep.json").string());
  const ShardRuns all = AllRuns(identity);
  const fs::path results = fs::path(d) / "results.jsonl";
  ForEachLine(results, false, [&](const json& line, std::size_t n) {
    const LineKey key = CheckedKey(line, m, sweep, results, n);
    MergedLine merged_line{key.draw, m["plants"][key.plant].get<std::string>(),
                           m["controllers"][key.controller].get<std::string>(), line.dump() + "\n"};
    if (merged.present[all.Index(key)]) {
      if (merged.doubled++ < 10) merged.doubled_keys.push_back(Key(key.draw, merged_line.controller, merged_line.plant));
      return;
    }
    merged.present[all.Index(key)] = true;
    merged.lines.push_back(std::move(merged_line));
  });
}

// "a, b, ..." of the first items of a list of `count`.
std::string List(const std::vector<std::string>& first, long count) {
  std::string s;
  for (const auto& x : first) s += (s.empty() ? "" : ", ") + x;
  return count > static_cast<long>(first.size()) ? s + ", ..." : s;
}

// "N missing (the first ten)", or empty: shards not given, then runs of given shards without a
// line. Counted, not listed: its size does not depend on what sweep.json claims.
std::string MissingReport(const MergedShards& merged) {
  std::vector<std::string> first;
  long count = 0;
  for (int s = 0; s < merged.shards; ++s)
    if (!merged.seen.count(s) && count++ < 10) first.push_back("shard " + std::to_string(s) + " of " + std::to_string(merged.shards));
  const ShardRuns all = AllRuns(merged.identity);
  long expected = 0;
  for (int s : merged.seen)
    expected += static_cast<long>(ShardRuns{s, merged.shards, all.draws, all.plants, all.controllers}.size());
  const long runs_missing = expected - static_cast<long>(merged.lines.size());
  for (std::size_t i = 0; first.size() < 10 && count + runs_missing > static_cast<long>(first.size()) && i < all.size(); ++i) {
    const LineKey k = all.At(i);
    if (merged.seen.count(k.draw % merged.shards) && !merged.present[i])
      first.push_back(Key(k.draw, merged.identity["controllers"][k.controller].get<std::string>(),
                          merged.identity["plants"][k.plant].get<std::string>()));
  }
  count += runs_missing;
  return count == 0 ? "" : std::to_string(count) + " missing (" + List(first, count) + ")";
}

}  // namespace

std::vector<std::vector<std::string>> CheckSweepDraws(SweepSpec spec, const std::string& base_text, int n) {
  const BaseSource source{base_text, {}};
  const Scenario base = ParseBase(spec, source);
  const std::string base_resolved = EmitScenario(base);
  const YAML::Node resolved = YAML::Load(base_resolved);
  ExpandAgainst(spec, resolved);
  const BaseValues base_values = BaseValuesOf(spec, resolved);
  SweepSpec first = spec;
  first.draws = std::min(n, spec.draws);
  ValidateDraws(first, 0, 1, source, base_values, 1);
  // as resume and merge draw them, from sweep.json's text
  const json manifest = json::parse(Manifest(spec, base_resolved, base_values, {}, 0, 1).dump(2));
  const ManifestSweep again = SweepOfManifest(manifest, "sweep.json");
  std::vector<std::vector<std::string>> sets;
  for (int i = 0; i < first.draws; ++i) {
    sets.push_back(Draw(spec, i, base_values));
    if (Draw(again.spec, i, again.base) != sets.back())
      throw std::logic_error("draw " + std::to_string(i) + " of " + spec.file + " differs when drawn from its sweep.json");
  }
  return sets;
}

void MergeSweeps(const std::vector<std::string>& dirs, const std::string& out, bool force) {
  const fs::path target = ResolveOutput(out, "--out");
  for (const auto& d : dirs) {
    std::error_code ec;
    const fs::path in = fs::weakly_canonical(fs::absolute(d), ec);
    if (!ec && PathsOverlap(in, target))
      throw OutputError("--out " + out + " overlaps the input directory " + d + ": choose another --out");
  }
  CheckReplaceable(target, force, out, "merge");

  MergedShards merged;
  for (const auto& d : dirs) ReadShard(d, merged);
  if (merged.identity.is_null()) throw std::runtime_error("merge: no directories");
  if (const std::string missing = MissingReport(merged); !missing.empty() || merged.doubled > 0) {
    std::string msg = "merge: " + missing;
    if (merged.doubled > 0)
      msg += std::string(missing.empty() ? "" : "; ") + std::to_string(merged.doubled) + " doubled (" +
             List(merged.doubled_keys, merged.doubled) + ")";
    throw std::runtime_error(msg + "; nothing written");
  }
  // sorted by draw, plant, controller
  std::sort(merged.lines.begin(), merged.lines.end(), [](const MergedLine& a, const MergedLine& b) {
    return std::tie(a.draw, a.plant, a.controller) < std::tie(b.draw, b.plant, b.controller);
  });
  Staging stage(target, "merge", out);
  std::string text;
  for (const MergedLine& line : merged.lines) text += line.text;
  WriteText(stage.dir() / "results.jsonl", text);
  json m = merged.identity;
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
  ForEachLine(jsonl, false, [&](const json& line, std::size_t) {
    // .at(): a line of the wrong shape is an error here, never undefined behaviour
    Group& g = groups[{line.at("controller").get<std::string>(), line.at("plant").get<std::string>()}];
    ++g.n;
    if (!line.at("complete").get<bool>()) {
      ++g.failed;
      return;
    }
    for (const char* kind : kinds)
      for (const char* a : kAxes) {
        const json& x = line.at("axes").at(a).at(kind);
        g.v[std::string(kind) + "_" + a].push_back(x.is_null() ? kInf : x.get<double>());
      }
    if (line.contains("primary")) {  // absent in lines of older sweeps; null: the run ended before
      const json& x = line["primary"].at("value");
      g.v["primary"].push_back(x.is_null() ? kInf : x.get<double>());
    }
  });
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
      "| controller | plant | runs | failure rate | " + std::string(kPrimaryIndex.label) + " [m] mean / median / p95 / worst | "
      "RMSE x [m] | RMSE y [m] | RMSE theta [rad] | settling theta [s] median / p95 |\n|---|---|---|---|---|---|---|---|---|\n";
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
    for (const std::string index : {"primary", "rmse_x", "rmse_y", "rmse_theta"}) {
      const auto s = stats(g.v[index]);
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
