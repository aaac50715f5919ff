// wmr merge: shard directories into one sweep directory (sweep.h).
#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "safe_output.h"
#include "sweep.h"
#include "sweep_manifest.h"
#include "sweep_results.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace wmr {


namespace {

using namespace sweep;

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

}  // namespace wmr
