// A sweep's runs: each run on the threads, its external errors tried again, its line appended.
#pragma once

#include <filesystem>
#include <vector>

#include "progress.h"
#include "sweep.h"
#include "sweep_draws.h"
#include "sweep_results.h"

namespace wmr::sweep {

namespace fs = std::filesystem;

// Runs the runs of `runs` not `done` on `jobs` threads, each draw resolved when it runs, appending
// each run's line to `results` as it finishes (flushed); the counts go into `out`. Throws
// std::runtime_error (a write error) and ExternalError (a run that could not start: the runs in
// flight finish, no further one starts).
void RunTasks(const SweepSpec& spec, const ShardRuns& runs, const std::vector<bool>& done, const BaseSource& source,
              const BaseValues& base, const fs::path& results, int jobs, Progress* progress, SweepOutcome& out);

}  // namespace wmr::sweep
