// A sweep's results.jsonl: its lines (one a run), read one at a time and checked against the
// sweep.json they belong to, and the runs of a shard by index.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "regular_file.h"
#include "runner.h"
#include "output.h"
#include "safe_output.h"
#include "sweep.h"
#include "sweep_manifest.h"

namespace wmr::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

inline const char* const kAxes[3] = {"x", "y", "theta"};

json Line(const SweepSpec& spec, int draw, const std::string& c, const std::string& p,
          const std::vector<std::string>& sets, const RunResult& r);

std::string Key(int draw, const std::string& c, const std::string& p);

// A line's run: its draw and the indices of its plant and controller in the manifest's lists.
struct LineKey {
  int draw;
  std::size_t plant, controller;
};

// A result line belongs to the sweep of `manifest` (and its shard), and its sets are those the
// manifest draws for it (`sweep`): else a clear error, so a stray, edited or forged line is
// never counted. Returns its run.
LineKey CheckedKey(const json& line, const json& manifest, const ManifestSweep& sweep, const fs::path& path,
                   std::size_t n);

// Calls f(line, n) for each complete line of a results.jsonl in order (n from 1), one line in
// memory at a time; a torn last line (no newline) is cut off the file when `repair`, else an error.
// f(line, n, offset, bytes) is also given where the line's text (with its newline) is in the file.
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
    if constexpr (std::is_invocable_v<F&, const json&, std::size_t, std::uintmax_t, std::size_t>)
      f(j, ++n, complete - static_cast<std::uintmax_t>(len), static_cast<std::size_t>(len));
    else
      f(j, ++n);
  }
  if (std::ferror(file.get())) throw std::runtime_error("cannot read " + path.string());
}

inline void WriteText(const fs::path& p, const std::string& text) { WriteFileAtomic(p.string(), text); }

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

// Resume: marks in `done` the runs of this shard that `results` holds (a torn last line is cut
// off). A line not of this sweep, forged or doubled is refused; a line that is not its
// controller's own outcome (a run a signal stopped) is dropped from the file, to run again.
void ScanResults(const fs::path& results, const json& manifest, const ShardRuns& runs, std::vector<bool>& done,
                 SweepOutcome& out);

}  // namespace wmr::sweep
