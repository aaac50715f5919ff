// wmr sweep / wmr merge: Monte Carlo over scenario keys (sweep_spec.h).
//
// Each (draw, controller, plant) run streams one JSON line to DIR/results.jsonl as it finishes
// (flushed), so a crash or an interrupt loses at most the runs in flight; running the same
// command again resumes: finished lines are kept and skipped, a torn last line is dropped.
// A line holds the draw's overrides ("sets"), so `wmr run BASE --set ... --controller C
// --plant P` reproduces it alone. No wall-clock time is stored: lines are deterministic.
// --shard K/N runs the draws with index % N == K; `wmr merge` combines shard directories,
// checking that no line is missing or doubled. Both write table.md / table.csv: per controller
// and plant, mean, median, p95 and worst of each index, and the failure rate.
#pragma once

#include <string>
#include <vector>

#include "progress.h"
#include "sweep_spec.h"

namespace wmr {

struct SweepOptions {
  std::string file;
  int draws = 0;                         // 0: the file's
  std::vector<std::string> controllers;  // empty: the file's (or all)
  std::vector<std::string> plants;       // empty: the file's (or all)
  std::string out;                       // empty: results/runs/sweep-NAME[-shardK-of-N]
  int jobs = 0;
  int shard = 0, shards = 1;
  Progress* progress = nullptr;          // runs done (and a note per run); null: none
  std::vector<std::string> overlays;     // merged over the base scenario, before the file's sets
};

struct SweepOutcome {
  std::string out;
  long total = 0, done_before = 0, ran = 0, failed = 0;
  long failed_before = 0;  // failed runs among done_before
  bool interrupted = false;
  bool validating = false;  // interrupted while validating the draws: nothing written
};

// Throws ConfigError (sweep file, or any draw that does not validate; nothing runs then) and
// std::runtime_error (I/O).
SweepOutcome RunSweep(const SweepOptions& o);

// Merges the results.jsonl of `dirs` into out/results.jsonl (sorted) with its tables. Throws
// std::runtime_error listing missing or doubled lines, or sweeps that do not belong together.
// `out` follows the output contract (safe_output.h): refused if it exists and !force, or if it
// overlaps an input.
void MergeSweeps(const std::vector<std::string>& dirs, const std::string& out, bool force = false);

// The sets of the first `n` draws of `spec` (as loaded: the lists may be empty) over the base
// scenario text `base_text`, each validated as RunSweep validates a draw (without the model check),
// and each drawn again from the sweep.json RunSweep would write, as resume and merge draw it.
// Throws ConfigError (naming the sweep file or the base, never a bare override) and
// std::logic_error when the two draws differ. For the fuzzer and tests.
std::vector<std::vector<std::string>> CheckSweepDraws(SweepSpec spec, const std::string& base_text, int n);

// table.md / table.csv of a results.jsonl.
void WriteSweepTables(const std::string& jsonl, const std::string& dir);

}  // namespace wmr
