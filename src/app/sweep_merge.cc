// wmr merge: shard directories into one sweep directory (sweep.h). It streams: a line is read to
// be checked, then again from its shard's file as the merged file is written in order; only a
// compact entry per run is held (its place in the order, where it is, a hash of its text), never
// the lines (about 2 KB a run).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "fnv1a.h"
#include "regular_file.h"
#include "safe_output.h"
#include "sweep.h"
#include "sweep_manifest.h"
#include "sweep_results.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace wmr {

namespace {

using namespace sweep;

std::uint64_t TextHash(const std::string& text) { return std::stoull(Fnv1a64().Add(text).Hex(), nullptr, 16); }

// A run's line, by where it is: the merged file is written in `order`, each line read again.
struct MergedEntry {
  std::uint64_t order;   // (draw, plant name, controller name) as one number
  std::uint64_t offset;  // of the line in its shard's results.jsonl (the shard: draw % shards)
  std::uint64_t bytes;   // with its newline
  std::uint64_t hash;    // of those bytes, as checked: a file changed since is refused
};

// What the shards given to merge hold so far.
struct MergedShards {
  json identity;  // sweep.json without the shard, the same in every shard
  int shards = 0;
  std::set<int> seen;
  std::map<int, fs::path> files;  // results.jsonl of each shard given
  std::vector<bool> present;  // a bit per run of the whole sweep (ShardRuns of shard 0 of 1)
  std::vector<std::size_t> plant_rank, controller_rank;  // in name order, as the merged file sorts
  std::vector<MergedEntry> lines;
  long doubled = 0;
  std::vector<std::string> doubled_keys;  // the first ten
};

ShardRuns AllRuns(const json& identity) {
  return {0, 1, identity["draws"].get<int>(), identity["plants"].size(), identity["controllers"].size()};
}

// The rank of each name of a manifest's list in name order.
std::vector<std::size_t> RankByName(const json& names) {
  std::vector<std::size_t> by_name(names.size()), rank(names.size());
  std::iota(by_name.begin(), by_name.end(), std::size_t{0});
  std::sort(by_name.begin(), by_name.end(),
            [&](std::size_t a, std::size_t b) { return names[a].get<std::string>() < names[b].get<std::string>(); });
  for (std::size_t r = 0; r < by_name.size(); ++r) rank[by_name[r]] = r;
  return rank;
}

// The first shard's manifest sets what the others must match; a shard given twice is refused.
void AdoptShard(const std::string& d, const json& m, MergedShards& merged) {
  json identity = m;
  identity.erase("shard");
  if (merged.identity.is_null()) {
    merged.identity = identity;
    merged.shards = m["shards"].get<int>();
    merged.present.assign(AllRuns(identity).size(), false);
    merged.plant_rank = RankByName(identity["plants"]);
    merged.controller_rank = RankByName(identity["controllers"]);
  } else if (identity != merged.identity) {
    throw std::runtime_error(d + ": belongs to another sweep (its sweep.json differs in " +
                             Differences(identity, merged.identity) + ")");
  }
  if (!merged.seen.insert(m["shard"].get<int>()).second)
    throw std::runtime_error(d + ": shard " + std::to_string(m["shard"].get<int>()) + " given twice");
}

// Reads the shard directory `d` into `merged`, refusing a shard of another sweep or given twice.
void ReadShard(const std::string& d, MergedShards& merged) {
  if (!fs::exists(fs::path(d) / "sweep.json")) throw std::runtime_error(d + ": no sweep.json (not a sweep directory)");
  const json m = ReadManifest(fs::path(d) / "sweep.json");
  if (const std::string why = EarlierManifest(m, d); !why.empty()) throw std::runtime_error(why + ": run that shard again");
  AdoptShard(d, m, merged);
  const ManifestSweep sweep = SweepOfManifest(m, (fs::path(d) / "sweep.json").string());
  const ShardRuns all = AllRuns(merged.identity);
  const fs::path results = fs::path(d) / "results.jsonl";
  merged.files[m["shard"].get<int>()] = results;
  ForEachLine(results, false, [&](const json& line, std::size_t n, std::uintmax_t offset, std::size_t bytes) {
    const LineKey key = CheckedKey(line, m, sweep, results, n);
    if (merged.present[all.Index(key)]) {
      if (merged.doubled++ < 10)
        merged.doubled_keys.push_back(Key(key.draw, m["controllers"][key.controller].get<std::string>(),
                                          m["plants"][key.plant].get<std::string>()));
      return;
    }
    merged.present[all.Index(key)] = true;
    const std::uint64_t order =
        (static_cast<std::uint64_t>(key.draw) * all.plants + merged.plant_rank[key.plant]) * all.controllers +
        merged.controller_rank[key.controller];
    merged.lines.push_back({order, offset, bytes, TextHash(line.dump() + "\n")});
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

// The shards' results.jsonl, opened as the merged file is written; a few held open at a time.
class ShardFiles {
 public:
  explicit ShardFiles(const std::map<int, fs::path>& paths) : paths_(paths) {}
  ~ShardFiles() {
    for (auto& [s, fd] : open_) ::close(fd);
  }
  ShardFiles(const ShardFiles&) = delete;
  ShardFiles& operator=(const ShardFiles&) = delete;

  // The text of the line at `e` of shard `shard`, as it was checked (else the file changed since).
  std::string Line(int shard, const MergedEntry& e) {
    const fs::path& path = paths_.at(shard);
    std::string text(e.bytes, '\0');
    std::size_t got = 0;
    const int fd = Fd(shard);
    while (got < text.size()) {
      const ssize_t n = ::pread(fd, text.data() + got, text.size() - got, static_cast<off_t>(e.offset + got));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
    }
    std::string checked;
    if (got == text.size() && text.back() == '\n') {
      const json j = json::parse(text.substr(0, text.size() - 1), nullptr, false);
      if (!j.is_discarded()) checked = j.dump() + "\n";
    }
    if (checked.empty() || TextHash(checked) != e.hash)
      throw std::runtime_error(path.string() + " changed while it was merged: nothing written; run the merge again");
    return checked;
  }

 private:
  int Fd(int shard) {
    if (const auto it = open_.find(shard); it != open_.end()) return it->second;
    if (open_.size() >= kMaxOpen) {  // many shards: a descriptor each would run out
      for (auto& [s, fd] : open_) ::close(fd);
      open_.clear();
    }
    const int fd = OpenRegularFile(paths_.at(shard).string(), {std::numeric_limits<std::size_t>::max(), true});
    open_.emplace(shard, fd);
    return fd;
  }
  static constexpr std::size_t kMaxOpen = 64;
  const std::map<int, fs::path>& paths_;
  std::map<int, int> open_;
};

// Writes the lines of `merged` in their order to `path` (through a temporary file renamed over it).
void WriteMergedLines(const MergedShards& merged, const fs::path& path) {
  const ShardRuns all = AllRuns(merged.identity);
  const std::uint64_t per_draw = static_cast<std::uint64_t>(all.plants) * all.controllers;
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(fd < 0 ? nullptr : ::fdopen(fd, "wb"), std::fclose);
  if (!f) {
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
  }
  ShardFiles files(merged.files);
  int err = 0;
  try {
    for (const MergedEntry& e : merged.lines) {
      const std::string text = files.Line(static_cast<int>(e.order / per_draw % merged.shards), e);
      if (!err && std::fwrite(text.data(), 1, text.size(), f.get()) != text.size()) err = errno ? errno : EIO;
    }
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  if (std::fflush(f.get()) != 0 && !err) err = errno;
  if (std::fclose(f.release()) != 0 && !err) err = errno;
  if (!err && ::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(err));
  }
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
  // sorted by draw, plant, controller (by name): the order does not depend on the shards' own
  std::sort(merged.lines.begin(), merged.lines.end(),
            [](const MergedEntry& a, const MergedEntry& b) { return a.order < b.order; });
  Staging stage(target, "merge", out);
  WriteMergedLines(merged, stage.dir() / "results.jsonl");
  json m = merged.identity;
  m["shard"] = 0;
  m["shards"] = 1;
  WriteText(stage.dir() / "sweep.json", m.dump(2) + "\n");
  WriteSweepTables((stage.dir() / "results.jsonl").string(), stage.dir().string());
  stage.Commit(force);
}

}  // namespace wmr
