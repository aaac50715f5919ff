// wmr sweep (sweep.h): the base, its models held, every draw validated, the directory opened under
// its lock, the lines it holds checked, then the runs not done.
#include "sweep.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "controller_registry.h"
#include "plants.h"
#include "safe_output.h"
#include "scenario_yaml.h"
#include "sweep_dir.h"
#include "sweep_draws.h"
#include "sweep_manifest.h"
#include "sweep_models.h"
#include "sweep_results.h"
#include "sweep_runs.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace wmr {

namespace {

std::string ReadText(const std::string& path) { return ReadConfigFile(path); }

void RefuseDuplicates(const std::vector<std::string>& v, const char* what) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::find(v.begin(), v.begin() + i, v[i]) != v.begin() + i)
      throw std::invalid_argument(std::string(what) + " '" + v[i] + "' is named twice");
}

}  // namespace

using namespace sweep;  // the parts of a sweep (sweep_*.h)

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

  const json manifest = Manifest(spec, base_resolved, base_values, models.Identities(), o.shard, o.shards, o.overlays);
  const DirLock lock = OpenSweepDir(dir, out.out, manifest);

  const fs::path results = dir / "results.jsonl";
  std::vector<bool> done(runs.size());
  ScanResults(results, manifest, runs, done, out);

  RunTasks(spec, runs, done, source, base_values, results, o.jobs, o.progress, out);
  if (!out.interrupted) WriteSweepTables(results.string(), out.out);
  return out;
}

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

}  // namespace wmr
