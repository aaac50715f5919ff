// The Python module `wmr` (docs/python.md): what its parts share. Each part binds itself from
// wmr_module.cc; the pure-Python classes (Controller, ConfigError, Problem, OutputError) live in
// wmr_side.py (embedded at build time).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "runner.h"
#include "scenario.h"

namespace wmrpy {

namespace py = pybind11;

// A scenario as loaded: its source (re-parsed with more overrides when a run changes plant or
// controller, so validation is the CLI's) and the resolved struct.
struct PyScenario {
  std::string text, file;  // file as typed: the name in messages
  std::string base;        // file made absolute when first parsed: a re-parse resolves against its folder
  std::vector<std::string> sets;  // overrides, KEY=VALUE
  std::vector<std::string> overlays;  // --overlay files, absolute: a re-parse reads them again
  wmr::Scenario s;
  // A copy with more overrides, validated again. Throws wmr::ConfigError.
  std::shared_ptr<PyScenario> With(const std::vector<std::string>& more) const;
};
using ScenarioPtr = std::shared_ptr<PyScenario>;

// A path argument (str, bytes or os.PathLike) as the bytes the file system sees: os.fsencode,
// so a str that os.fsdecode made of a non-UTF-8 name gives that name's bytes back. Raises
// TypeError naming `what` for anything else.
std::string PathArg(const py::handle& v, const char* what);
// Text from C++ for Python: a path as os.fsdecode gives it (undecodable bytes as surrogates,
// so the str opens the same file), and a message (undecodable bytes as \x escapes).
py::str PathText(const std::string& s);
py::str MessageText(const std::string& s);
// A scenario argument: a wmr.Scenario, or a path loaded as load_scenario(path).
ScenarioPtr ScenarioArg(const py::handle& v);
// A plant name: a str naming a listed plant (TypeError, ValueError).
std::string PlantName(const py::handle& v);

// Overrides from None, a dict {key: value} or a list of "key=value" strings.
std::vector<std::string> SetsFrom(const py::handle& sets);
// Loads a scenario file like `wmr validate` (throws wmr::ConfigError).
ScenarioPtr LoadScenario(const std::string& path, const std::vector<std::string>& sets,
                         const std::vector<std::string>& overlays = {});

// One run's outcome as Python sees it: the runner's result (shared: compare's results alias
// into its matrix) and the scenario as run.
struct PyResult {
  std::shared_ptr<const wmr::RunResult> r;
  ScenarioPtr scenario;
  bool ran = true;               // false: a compare cell that never started (nothing to save)
  py::object columns, metrics;  // built on first use
};
py::object MakeResult(std::shared_ptr<const wmr::RunResult> r, ScenarioPtr scenario, bool ran = true);
// Writes the run directory as `wmr run --out` does (refusals raise wmr.OutputError).
void SaveRunDir(const std::string& out, bool force, const wmr::Scenario& s, const wmr::RunResult& r);
// The files of a run directory (timeseries.csv, metrics.json, scenario.yaml, marker) into `dir`.
void SaveRunFiles(const std::string& dir, const wmr::Scenario& s, const wmr::RunResult& r);

// Ctrl-C while runs go on without the GIL: the first guard installs a C handler that asks every
// run to stop (RequestStop) and tells Python (PyErr_SetInterruptEx), on the thread that made the
// guard (a signal another thread takes is passed on to it, where it interrupts a Python
// controller blocked in a system call); the last one restores the previous handler and clears
// the stop request. A SIGINT the process ignores (SIG_IGN) or leaves
// to its default action (SIG_DFL, termination) is left as it is.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};
// After an interrupted run (GIL held): raises KeyboardInterrupt through Python's own SIGINT
// handler, so a handler the user installed decides. Returns if that handler does not raise.
void RaisePendingInterrupt();

// True for a controller written in Python (an object or class with compute); false for a name.
bool IsPythonController(const py::handle& obj);
// Its name in results and tables: its `name` attribute, else its class's name.
std::string ControllerName(const py::handle& spec);

void BindScenario(py::module_& m);
void BindController(py::module_& m);
void BindRun(py::module_& m);
void BindCompare(py::module_& m);
void BindSweep(py::module_& m);
// One name, path, scenario or law as a list of one, None as empty, anything else as its items.
py::list AsList(const py::object& v);
// `name` if `valid` holds it, else ValueError ("unknown WHAT 'name'").
std::string ValidName(const std::string& name, const std::vector<std::string>& valid, const char* what);
void BindSimulation(py::module_& m);
void BindModel(py::module_& m);

}  // namespace wmrpy
