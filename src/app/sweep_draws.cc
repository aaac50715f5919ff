#include "sweep_draws.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "controller_registry.h"
#include "numeric_text.h"
#include "pool.h"
#include "runner.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace wmr::sweep {

namespace {

// SplitMix64: a well-mixed seed for draw `index` of sweep seed `seed`.
std::uint64_t DrawSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The number at a dotted path of a YAML tree.
bool Lookup(const YAML::Node& root, const std::string& key, double& out) {
  YAML::Node cur;
  return Find(root, key, cur) && cur.IsScalar() && YAML::convert<double>::decode(cur, out);
}

}  // namespace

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

BaseValues BaseValuesOf(const SweepSpec& spec, const YAML::Node& resolved) {
  BaseValues values;
  for (const auto& item : spec.vary)
    if (item.mode != VaryItem::Mode::kAbsolute)
      for (const auto& key : item.keys)
        if (double b; Lookup(resolved, key, b)) values[key] = b;
  return values;
}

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

std::pair<Scenario, std::vector<std::string>> ResolveDraw(const SweepSpec& spec, int i, const BaseSource& source,
                                                          const BaseValues& base) {
  std::vector<std::string> sets = Draw(spec, i, base);
  std::vector<std::string> parsed = sets;
  parsed.push_back("plant.type=analytic");  // validated with every plant before; no model check again
  return {source.Parse(spec, parsed), std::move(sets)};
}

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

void ExpandAgainst(SweepSpec& spec, const YAML::Node& resolved) {
  ExpandControllerKeys(spec, ControllerNames(), [&](const std::string& key) {
    YAML::Node n;
    return Find(resolved, key, n);
  });
}

Scenario ParseBase(const SweepSpec& spec, const BaseSource& source) {
  try {
    return source.Parse(spec, spec.sets);
  } catch (const ConfigError& e) {
    std::vector<Problem> problems;
    for (const Problem& p : e.problems()) problems.push_back(Blame(p, spec, spec.sets, -1));
    throw ConfigError(problems);
  }
}

}  // namespace wmr::sweep
