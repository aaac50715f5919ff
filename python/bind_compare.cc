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
#include "python_controllers.h"
#include "output.h"
#include "plants.h"
#include "cells.h"
#include "py_controller.h"
#include "safe_output.h"
#include "scenario_yaml.h"

namespace fs = std::filesystem;

namespace wmrpy {

py::list AsList(const py::object& v) {
  if (v.is_none()) return py::list();
  if (py::isinstance<py::str>(v) || py::isinstance<py::bytes>(v) || py::isinstance<PyScenario>(v) ||
      py::hasattr(v, "__fspath__") || IsPythonController(v))
    return py::list(py::make_tuple(v));
  return py::list(v);
}

std::string ValidName(const std::string& name, const std::vector<std::string>& valid, const char* what) {
  if (std::find(valid.begin(), valid.end(), name) == valid.end())
    throw py::value_error(std::string("unknown ") + what + " '" + name + "'");
  return name;
}

namespace {

struct PyCompare {
  std::shared_ptr<wmr::CompareResult> r;
  std::vector<ScenarioPtr> as_run;  // per run, in r->runs' order
  py::list runs;                    // wmr.Result per run
};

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
                          : LoadScenario(PathArg(c, "configs"), sets);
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

// The paper's model beside a robot with an offset (the CLI's analytic-d0): the robot as loaded,
// without the offset, and no longer read from the model.
std::vector<std::string> PaperModelSets(const wmr::RobotParams& r) {
  using wmr::FormatDouble;
  return {"plant.type=analytic", "robot.from_model=false", "robot.com_offset=0", "robot.mass=" + FormatDouble(r.mass),
          "robot.inertia=" + FormatDouble(r.inertia), "robot.wheel_radius=" + FormatDouble(r.wheel_radius),
          "robot.half_track=" + FormatDouble(r.half_track)};
}

// The matrix in the CLI's order (config, plant, controller; then the paper's model) with one
// Cell per run.
void BuildCells(const std::vector<ScenarioPtr>& scenarios, const std::vector<std::string>& plants,
                const py::list& controllers, wmr::CompareResult& res, std::vector<Cell>& cells) {
  std::vector<std::string> names;
  for (const auto& c : controllers)
    names.push_back(IsPythonController(c) ? ControllerName(c) : ValidName(py::str(c), wmr::ControllerNames(), "controller"));
  for (const std::vector<std::string>* list : {static_cast<const std::vector<std::string>*>(&names), &plants})
    for (std::size_t i = 0; i < list->size(); ++i)
      if (std::find(list->begin(), list->begin() + i, (*list)[i]) != list->begin() + i)
        throw py::value_error("'" + (*list)[i] + "' is named twice");
  const auto has = [&](const char* p) { return std::find(plants.begin(), plants.end(), p) != plants.end(); };
  for (const auto& sc : scenarios) {
    std::vector<std::pair<std::string, bool>> matrix;  // plant, the paper's model (as the CLI's)
    for (const auto& p : plants) matrix.emplace_back(p, false);
    if (has(wmr::kAnalyticPlant) && has(wmr::kMujocoPlant) && sc->s.robot.com_offset != 0) matrix.emplace_back(wmr::kAnalyticPlant, true);
    for (const auto& [p, paper] : matrix)
      for (std::size_t c = 0; c < names.size(); ++c) {
        const bool python = IsPythonController(controllers[c]);
        std::vector<std::string> sets{"plant.type=" + p};
        if (paper) sets = PaperModelSets(sc->s.robot);
        sets.push_back("controller=" + (python ? PythonControllerRef(controllers[c]) : names[c]));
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
        run.paper_model = paper;
        run.com_offset = sc->s.robot.com_offset;
        run.dir = sc->s.name + "/" + run.PlantLabel() + "/" + names[c];
        res.runs.push_back(std::move(run));
        cells.push_back(std::move(cell));
      }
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
  if (const std::string offset = wmr::FormatOffsetGapMd(*c.r); !offset.empty()) {
    wmr::WriteFileAtomic((stage.dir() / "gap-offset.md").string(), offset);
    wmr::WriteFileAtomic((stage.dir() / "gap-offset.csv").string(), wmr::FormatOffsetGapCsv(*c.r));
  }
  stage.Commit(force);
}

// Every run becomes a wmr.Result (aliasing into the matrix), with its scenario as run.
void Finish(PyCompare& c, const std::vector<Cell>& cells) {
  SettleFailures(cells, c.r->runs);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const wmr::CompareRun& run = c.r->runs[k];
    c.as_run.push_back(cells[k].scenario);
    c.runs.append(MakeResult(std::shared_ptr<const wmr::RunResult>(c.r, &run.result), cells[k].scenario, run.ok));
  }
}

// compare(out=...) that cannot write its directory (a full disk): nothing is written there, and
// the runs are not lost: wmr.OutputError carries the Comparison.
void SaveOrKeep(const PyCompare& c, const std::string& out_dir, bool force) {
  std::string why;
  try {
    py::gil_scoped_release nogil;
    SaveCompareDir(c, out_dir, force);
    return;
  } catch (const std::exception& e) {
    why = e.what();
  }
  const py::object err = py::module_::import("wmr").attr("OutputError")(
      MessageText("compare: nothing is written to " + out_dir + " (" + why + "); the " +
                  std::to_string(c.r->runs.size()) + " runs are kept in this error's .comparison (its save(dir) "
                  "writes them elsewhere)"));
  err.attr("comparison") = py::cast(c);
  PyErr_SetObject(err.get_type().ptr(), err.ptr());
  throw py::error_already_set();
}

PyCompare Compare(const py::object& configs, const py::object& controllers, const py::object& plants,
                  const py::object& sets, int jobs, const py::object& out, bool force) {
  std::vector<std::string> plant_names;
  for (const auto& p : AsList(plants)) plant_names.push_back(ValidName(py::str(p), wmr::PlantNames(), "plant"));
  if (plant_names.empty()) plant_names = wmr::PlantNames();
  const bool mujoco = std::find(plant_names.begin(), plant_names.end(), wmr::kMujocoPlant) != plant_names.end();
  const auto scenarios = LoadAll(AsList(configs), SetsFrom(sets), mujoco);
  py::list laws = AsList(controllers);
  if (laws.empty())
    for (const auto& n : wmr::ControllerNames()) laws.append(n);
  const std::string out_dir = out.is_none() ? "" : PathArg(out, "out");
  if (!out_dir.empty()) wmr::CheckReplaceable(wmr::ResolveOutput(out_dir, "out"), force, out_dir, "compare");  // before any work

  PyCompare c;
  c.r = std::make_shared<wmr::CompareResult>();
  std::vector<Cell> cells;
  BuildCells(scenarios, plant_names, laws, *c.r, cells);
  bool interrupted = false;
  {
    InterruptGuard guard;
    c.r->wall_time = RunCells(cells, c.r->runs, jobs);
    interrupted = ReraiseInterrupts(cells);
  }
  Finish(c, cells);
  if (!out_dir.empty() && interrupted) {  // nothing is written after Ctrl-C
    py::module_::import("warnings").attr("warn")(MessageText("compare was interrupted: " + out_dir +
                                                             " is not written (save() writes what ran)"));
  } else if (!out_dir.empty()) {
    SaveOrKeep(c, out_dir, force);
  }
  return c;
}

}  // namespace

void BindCompare(py::module_& m) {
  py::class_<PyCompare>(m, "Comparison", "The runs of a compare matrix, the CLI's tables, save(dir).")
      .def_readonly("runs", &PyCompare::runs, "wmr.Result per run, in matrix order (config, plant, controller)")
      .def_property_readonly("wall_time", [](const PyCompare& c) { return c.r->wall_time; })
      .def("table", [](const PyCompare& c) { return wmr::FormatTableMd(*c.r); }, "table(self)\n--\n\ntable.md: the CLI's comparison table")
      .def("table_csv", [](const PyCompare& c) { return wmr::FormatTableCsv(*c.r); }, "table_csv(self)\n--\n\ntable.csv")
      .def("gap", [](const PyCompare& c) { return wmr::FormatGapMd(*c.r); }, "gap(self)\n--\n\ngap.md (empty unless both plants ran)")
      .def("gap_csv", [](const PyCompare& c) { return wmr::FormatGapCsv(*c.r); }, "gap_csv(self)\n--\n\ngap.csv")
      .def("gap_offset", [](const PyCompare& c) { return wmr::FormatOffsetGapMd(*c.r); },
           "gap_offset(self)\n--\n\ngap-offset.md: both gaps to MuJoCo when a robot has a centre-of-mass offset (else empty)")
      .def("save", [](const PyCompare& c, const py::object& dir, bool force) {
        const std::string out = PathArg(dir, "dir");
        py::gil_scoped_release nogil;
        SaveCompareDir(c, out, force);
      }, py::arg("dir"), py::arg("force") = false, "save(self, dir, force=False)\n--\n\nWrites the directory `wmr compare --out DIR` writes.")
      .def("__repr__", [](const PyCompare& c) {
        return "<wmr.Comparison of " + std::to_string(c.r->runs.size()) + " runs>";
      }, "__repr__(self)\n--\n\n");

  m.def("compare", &Compare, py::arg("configs"), py::arg("controllers") = py::none(), py::arg("plants") = py::none(),
        py::arg("sets") = py::none(), py::arg("jobs") = 0, py::arg("out") = py::none(), py::arg("force") = false,
        "compare(configs, controllers=None, plants=None, sets=None, jobs=0, out=None, force=False)\n--\n\n"
        "Runs configs x plants x controllers in parallel like `wmr compare` (default: every listed controller on "
        "every plant). configs: paths or wmr.Scenario objects; controllers: names and wmr.Controller classes or "
        "instances (copied per run; they run one after another on this thread, the C++ ones on `jobs` threads); "
        "out: also write the compare directory (not after Ctrl-C; when it cannot be written, wmr.OutputError "
        "carries the runs as .comparison). Raises wmr.ConfigError (a config) or ValueError (a name, a Python "
        "controller's log column) before any run.");
}

}  // namespace wmrpy
