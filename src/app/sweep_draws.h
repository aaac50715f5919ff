// A sweep's draws (sweep_spec.h): each draw's sets from (seed, index) alone, the base values of
// its relative and offset keys, each draw validated before anything runs and resolved as it runs.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "scenario_yaml.h"
#include "sweep_spec.h"

namespace wmr::sweep {

// The node at a dotted path (list items by index) of a YAML tree, if there is one.
bool Find(const YAML::Node& root, const std::string& key, YAML::Node& cur);

// The base scenario's value of each relative or offset vary key that has one (BaseValues).
using BaseValues = std::map<std::string, double>;

// Draw `index`: the fixed sets, then one value per vary key; a function of (spec, index, base)
// alone. Throws ConfigError when a relative or offset key has no number in the base.
std::vector<std::string> Draw(const SweepSpec& spec, int index, const BaseValues& base);

// The base values of the relative and offset vary keys, from the resolved base scenario.
BaseValues BaseValuesOf(const SweepSpec& spec, const YAML::Node& resolved);

// A problem of an override the sweep made belongs to the sweep file: a fixed `sets` entry at its
// line, a drawn value at its vary key's line. `sets` is what was applied (the fixed ones first);
// `draw` < 0 for the base alone.
Problem Blame(Problem p, const SweepSpec& spec, const std::vector<std::string>& sets, int draw);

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
                                                          const BaseValues& base);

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
                   int jobs);

// controllers.*.KEY over the controllers whose section in the resolved base has KEY. The
// manifest stores the expansion: a changed controller list is another sweep to resume or merge.
void ExpandAgainst(SweepSpec& spec, const YAML::Node& resolved);

// The base scenario with the fixed sets, a problem of a set blamed on its line in the sweep file.
Scenario ParseBase(const SweepSpec& spec, const BaseSource& source);

}  // namespace wmr::sweep
