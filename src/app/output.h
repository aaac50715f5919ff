// Run directories: timeseries.csv, metrics.json and scenario.yaml, written into a staging
// folder beside the target and renamed into place, so a reader never sees a half-written run.
#pragma once

#include <string>
#include <vector>

#include "runner.h"
#include "scenario.h"

namespace wmr {

// Writes `text` to `path` through a temporary file renamed into place: a reader sees the old
// file or the whole new one. Throws std::runtime_error.
void WriteFileAtomic(const std::string& path, const std::string& text);

// CSV with a header row; numbers in shortest round-trip form.
std::string FormatCsv(const RunResult& r);
// metrics.json text. The "timing" object (wall time, real-time factor) is the only part that
// differs between two runs of the same scenario.
std::string FormatMetricsJson(const Scenario& s, const RunResult& r);

// Writes the run into `dir`. Files in `adopt` (e.g. a rendered video) are moved into it under
// their file names. Throws std::runtime_error if `dir` exists and !force, or on I/O failure
// (nothing is left behind then).
void WriteRunDir(const std::string& dir, const Scenario& s, const RunResult& r, bool force,
                 const std::vector<std::string>& adopt = {});

}  // namespace wmr
