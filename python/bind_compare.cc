// wmr.compare: the CLI's matrix (compare.h) of scenarios x plants x controllers, run in
// parallel without the GIL; controllers by name or written in Python (one fresh instance per
// cell). The tables are the CLI's (FormatTableMd, FormatGapMd, ...); save() writes its directory.
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>

#include "compare.h"
#include "controller_registry.h"
#include "output.h"
#include "plants.h"
#include "pool.h"
#include "py_controller.h"
#include "safe_output.h"
#include "scenario_yaml.h"

namespace fs = std::filesystem;

namespace wmrpy {

namespace {

struct PyCompare {
  std::shared_ptr<wmr::CompareResult> r;
  std::vector<ScenarioPtr> as_run;  // per run, in r->runs' order
  py::list runs;                    // wmr.Result per run
};

// One cell: its scenario as run and, for a Python law, its own controller instance.
struct Cell {
  ScenarioPtr scenario;
  std::unique_ptr<PyController> python;
};

py::list AsList(const py::object& v) {
  if (v.is_none()) return py::list();
  if (py::isinstance<py::str>(v) || py::isinstance<PyScenario>(v) || py::hasattr(v, "__fspath__") ||
      IsPythonController(v))
    return py::list(py::make_tuple(v));
  return py::list(v);
}

// Every config loaded (and checked against the MuJoCo model when that plant runs) before any
// run; all problems at once, as RunCompare.
std::vector<ScenarioPtr> LoadAll(const py::list& configs, const std::vector<std::string>& sets, bool mujoco) {
  std::vector<ScenarioPtr> out;
  std::vector<wmr::Problem> problems;
  std::map<std::string, std::string> seen;
  for (const auto& c : configs) {
    try {
      ScenarioPtr s = py::isinstance<PyScenario>(c)
                          ? c.cast<const PyScenario&>().With(sets)
                          : LoadScenario(py::str(py::module_::import("os").attr("fspath")(c)), sets);
      if (mujoco) s->With({"plant.type=mujoco"});
      auto [it, fresh] = seen.emplace(s->s.name, s->file);
      if (!fresh)
        problems.push_back({s->file, 0, "name", "scenario name '" + s->s.name + "' is also the name in " + it->second +
                                                    " (run directories would clash)"});
      out.push_back(std::move(s));
    } catch (const wmr::ConfigError& e) {
      problems.insert(problems.end(), e.problems().begin(), e.problems().end());
    }
  }
  if (!problems.empty()) throw wmr::ConfigError(problems);
  return out;
}

std::string ValidName(const std::string& name, const std::vector<std::string>& valid, const char* what) {
  if (std::find(valid.begin(), valid.end(), name) == valid.end())
    throw py::value_error(std::string("unknown ") + what + " '" + name + "'");
  return name;
}

void RunCell(Cell& cell, wmr::CompareRun& run) {
  if (const int sig = wmr::StopRequested()) {
    run.failure = "interrupted by signal " + std::to_string(sig) + " before it started";
    return;
  }
  try {
    const wmr::Scenario& s = cell.scenario->s;
    auto plant = wmr::MakePlant(s);
    if (!cell.python) {
      auto controller = wmr::MakeController(s);
      run.result = wmr::Simulate(s, *plant, *controller);
    } else {  // its log columns were checked against the plant's in BuildCells
      // this thread's Python state lives for the whole run, not one controller call
      py::gil_scoped_acquire hold;
      py::gil_scoped_release free;
      run.result = wmr::Simulate(s, *plant, *cell.python);
    }
    run.ok = true;
  } catch (const std::exception& e) {
    run.failure = e.what();
  } catch (...) {
    run.failure = "unknown error";
  }
}

// The matrix in the CLI's order (config, plant, controller) with one Cell per run.
void BuildCells(const std::vector<ScenarioPtr>& scenarios, const std::vector<std::string>& plants,
                const py::list& controllers, wmr::CompareResult& res, std::vector<Cell>& cells) {
  std::vector<std::string> names;
  for (const auto& c : controllers)
    names.push_back(IsPythonController(c) ? ControllerName(c) : ValidName(py::str(c), wmr::ControllerNames(), "controller"));
  for (const std::vector<std::string>* list : {static_cast<const std::vector<std::string>*>(&names), &plants})
    for (std::size_t i = 0; i < list->size(); ++i)
      if (std::find(list->begin(), list->begin() + i, (*list)[i]) != list->begin() + i)
        throw py::value_error("'" + (*list)[i] + "' is named twice");
  for (const auto& sc : scenarios)
    for (const auto& p : plants)
      for (std::size_t c = 0; c < names.size(); ++c) {
        const bool python = IsPythonController(controllers[c]);
        std::vector<std::string> sets{"plant.type=" + p};
        if (!python) sets.push_back("controller=" + names[c]);
        Cell cell;
        cell.scenario = sc->With(sets);
        if (python) {
          cell.python = MakePyController(controllers[c], cell.scenario, true);
          // a clash with the plant's columns raises ValueError before any run, as in run()
          if (!cell.python->log_names().empty()) CheckLogColumns(*cell.python, *wmr::MakePlant(cell.scenario->s));
        }
        wmr::CompareRun run;
        run.config = sc->file;
        run.scenario = sc->s.name;
        run.controller = names[c];
        run.plant = p;
        run.dir = sc->s.name + "/" + p + "/" + names[c];
        res.runs.push_back(std::move(run));
        cells.push_back(std::move(cell));
      }
}

void SaveCompareDir(const PyCompare& c, const std::string& out, bool force) {
  const fs::path target = wmr::ResolveOutput(out, "out");
  wmr::CheckReplaceable(target, force, out, "compare");
  wmr::Staging stage(target, "compare", out);
  for (std::size_t i = 0; i < c.r->runs.size(); ++i) {
    const auto& run = c.r->runs[i];
    if (!run.ok) continue;  // a run that could not start has no directory, as in the CLI
    const fs::path dir = stage.dir() / run.dir;
    fs::create_directories(dir);
    SaveRunFiles(dir.string(), c.as_run[i]->s, run.result);
  }
  wmr::WriteFileAtomic((stage.dir() / "table.md").string(), wmr::FormatTableMd(*c.r));
  wmr::WriteFileAtomic((stage.dir() / "table.csv").string(), wmr::FormatTableCsv(*c.r));
  if (const std::string gap = wmr::FormatGapMd(*c.r); !gap.empty()) {
    wmr::WriteFileAtomic((stage.dir() / "gap.md").string(), gap);
    wmr::WriteFileAtomic((stage.dir() / "gap.csv").string(), wmr::FormatGapCsv(*c.r));
  }
  stage.Commit(force);
}

// After the pool: a Python controller's error is its run's failure; a run that did not start
// shows its reason as a failure too; every run becomes a wmr.Result.
void Finish(PyCompare& c, const std::vector<Cell>& cells) {
  for (std::size_t k = 0; k < cells.size(); ++k) {
    wmr::CompareRun& run = c.r->runs[k];
    if (run.ok && cells[k].python && cells[k].python->failed()) {
      if (run.result.complete) run.result.failure_time = run.result.metrics.duration;
      run.result.complete = false;
      run.result.failure = cells[k].python->error_text();
    }
    if (!run.ok) {
      run.result.complete = false;
      run.result.failure = "not run: " + run.failure;
      run.result.controller = run.controller;
      run.result.plant = run.plant;
    }
    c.as_run.push_back(cells[k].scenario);
    c.runs.append(MakeResult(std::shared_ptr<const wmr::RunResult>(c.r, &run.result), cells[k].scenario, run.ok));
  }
}

PyCompare Compare(const py::object& configs, const py::object& controllers, const py::object& plants,
                  const py::object& sets, int jobs, const py::object& out, bool force) {
  std::vector<std::string> plant_names;
  for (const auto& p : AsList(plants)) plant_names.push_back(ValidName(py::str(p), wmr::PlantNames(), "plant"));
  if (plant_names.empty()) plant_names = wmr::PlantNames();
  const bool mujoco = std::find(plant_names.begin(), plant_names.end(), "mujoco") != plant_names.end();
  const auto scenarios = LoadAll(AsList(configs), SetsFrom(sets), mujoco);
  py::list laws = AsList(controllers);
  if (laws.empty())
    for (const auto& n : wmr::ControllerNames()) laws.append(n);
  const std::string out_dir = out.is_none() ? "" : py::str(py::module_::import("os").attr("fspath")(out)).cast<std::string>();
  if (!out_dir.empty()) wmr::CheckReplaceable(wmr::ResolveOutput(out_dir, "out"), force, out_dir, "compare");  // before any work

  PyCompare c;
  c.r = std::make_shared<wmr::CompareResult>();
  std::vector<Cell> cells;
  BuildCells(scenarios, plant_names, laws, *c.r, cells);
  bool interrupted = false;
  {
    InterruptGuard guard;
    py::gil_scoped_release nogil;
    const auto wall0 = std::chrono::steady_clock::now();
    wmr::RunPool(jobs, cells.size(), [&](std::size_t k) { RunCell(cells[k], c.r->runs[k]); });
    c.r->wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    interrupted = wmr::StopRequested() != 0;
  }
  for (const auto& cell : cells)
    if (cell.python && cell.python->interrupted()) cell.python->Reraise();
  if (interrupted) RaisePendingInterrupt();  // returns when a SIGINT handler of the user's does not raise
  Finish(c, cells);
  if (!out_dir.empty() && interrupted) {  // nothing is written after Ctrl-C
    py::module_::import("warnings").attr("warn")("compare was interrupted: " + out_dir +
                                                  " is not written (save() writes what ran)");
  } else if (!out_dir.empty()) {
    py::gil_scoped_release nogil;
    SaveCompareDir(c, out_dir, force);
  }
  return c;
}

}  // namespace

void BindCompare(py::module_& m) {
  py::class_<PyCompare>(m, "Comparison", "The runs of a compare matrix, the CLI's tables, save(dir).")
      .def_readonly("runs", &PyCompare::runs, "wmr.Result per run, in matrix order (config, plant, controller)")
      .def_property_readonly("wall_time", [](const PyCompare& c) { return c.r->wall_time; })
      .def("table", [](const PyCompare& c) { return wmr::FormatTableMd(*c.r); }, "table.md: the CLI's comparison table")
      .def("table_csv", [](const PyCompare& c) { return wmr::FormatTableCsv(*c.r); })
      .def("gap", [](const PyCompare& c) { return wmr::FormatGapMd(*c.r); }, "gap.md (empty unless both plants ran)")
      .def("gap_csv", [](const PyCompare& c) { return wmr::FormatGapCsv(*c.r); })
      .def("save", [](const PyCompare& c, const py::object& dir, bool force) {
        const std::string out = py::str(py::module_::import("os").attr("fspath")(dir));
        py::gil_scoped_release nogil;
        SaveCompareDir(c, out, force);
      }, py::arg("dir"), py::arg("force") = false, "Writes the directory `wmr compare --out DIR` writes.")
      .def("__repr__", [](const PyCompare& c) {
        return "<wmr.Comparison of " + std::to_string(c.r->runs.size()) + " runs>";
      });

  m.def("compare", &Compare, py::arg("configs"), py::arg("controllers") = py::none(), py::arg("plants") = py::none(),
        py::arg("sets") = py::none(), py::arg("jobs") = 0, py::arg("out") = py::none(), py::arg("force") = false,
        "Runs configs x plants x controllers in parallel like `wmr compare` (default: every listed controller on "
        "every plant). configs: paths or wmr.Scenario objects; controllers: names and wmr.Controller classes or "
        "instances (copied per run); out: also write the compare directory (not after Ctrl-C). Raises "
        "wmr.ConfigError (a config) or ValueError (a name, a Python controller's log column) before any run.");
}

}  // namespace wmrpy
