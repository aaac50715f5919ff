// The runs of compare and run_many: one cell per run (its scenario as run and, for a Python law,
// its own controller instance), run in parallel without the GIL.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "compare.h"
#include "module.h"
#include "py_controller.h"

namespace wmrpy {

struct Cell {
  ScenarioPtr scenario;
  std::unique_ptr<PyController> python;
};

// Runs every cell into runs[k]: the C++ laws on up to `jobs` pool threads (0: one per core),
// which block SIGINT so that Ctrl-C reaches this thread; the Python laws on this thread, one
// after another (they take turns on the GIL anyway), so that a compute() blocked in a system call
// (time.sleep) is interrupted by Ctrl-C, which raises KeyboardInterrupt in it and stops every run.
// Called with the GIL held; `done(k)` runs on this thread with the GIL after each cell (a
// progress callback); an exception it raises stops every run (RequestStop) and is rethrown once
// the runs have ended. Returns the wall time [s].
double RunCells(std::vector<Cell>& cells, std::vector<wmr::CompareRun>& runs, int jobs,
                const std::function<void(std::size_t)>& done = {});

// After RunCells: re-raises a KeyboardInterrupt or SystemExit a Python law raised, then a pending
// Ctrl-C (through Python's SIGINT handler); returns whether the runs were interrupted (a user's
// handler that does not raise). Then a Python law's error becomes its run's failure, and a run
// that did not start says "not run: ..." as its failure.
bool ReraiseInterrupts(const std::vector<Cell>& cells);
void SettleFailures(const std::vector<Cell>& cells, std::vector<wmr::CompareRun>& runs);

}  // namespace wmrpy
