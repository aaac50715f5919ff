// wmr bench: speed measured side by side in one process and one run, as ratios where a ratio
// is the claim (these machines are noisy). Paired measurements are interleaved (A, B, A, B, ...)
// and each figure is the median over repetitions.
#pragma once

#include <string>
#include <vector>

#include "progress.h"

namespace wmr {

struct BenchFigure {
  std::string name;
  double value = 0;
  std::string unit;
  double target = 0;         // 0: no target
  bool higher_is_better = true;
  std::string note;
  bool ok() const { return target == 0 || (higher_is_better ? value >= target : value <= target); }
};

struct BenchOptions {
  bool quick = false;  // short (half a minute on 2 cores): every figure produced, none meaningful
  int jobs = 0;        // compare speed-up against this many jobs (0: one per core)
  Progress* progress = nullptr;  // sections done (and a note per section); null: none
};

// Throws std::runtime_error when a measurement cannot be made at all.
std::vector<BenchFigure> RunBench(const BenchOptions& o);
std::string FormatBenchTable(const std::vector<BenchFigure>& figures);
std::string FormatBenchJson(const std::vector<BenchFigure>& figures, const BenchOptions& o);

}  // namespace wmr
