// wmr.sweep: `wmr sweep`'s draws (sweep_draws.h) run with controllers written in Python as well as
// listed ones, into a sweep directory of the same files (sweep.json, results.jsonl, table.md,
// table.csv): the same draws from the same file, the same line per run (sweep_results.h), so the
// report's sweep readers take it as they take the CLI's. Draw by draw, each draw's lines
// appended as it ends, so memory does not grow with the draws. Unlike the CLI's, it does not resume: the
// directory is staged and appears whole, or not at all after Ctrl-C.
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cells.h"
#include "pool.h"
#include "controller_registry.h"
#include "plants.h"
#include "py_controller.h"
#include "safe_output.h"
#include "scenario_yaml.h"
#include "sweep.h"
#include "sweep_draws.h"
#include "sweep_manifest.h"
#include "sweep_models.h"
#include "sweep_results.h"

namespace wmrpy {

namespace {

using nlohmann::json;
using namespace wmr::sweep;

// One draw's runs (plants x controllers) from the base loaded with the draw's sets.
std::vector<Cell> DrawCells(int draw, const ScenarioPtr& base, const std::vector<std::string>& sets,
                            const std::vector<std::string>& plants, const py::list& laws,
                            const std::vector<std::string>& names, std::vector<wmr::CompareRun>& runs) {
  std::vector<Cell> cells;
  for (const auto& p : plants)
    for (std::size_t c = 0; c < names.size(); ++c) {
      const bool python = IsPythonController(laws[c]);
      std::vector<std::string> all = sets;
      all.push_back("plant.type=" + p);
      all.push_back("controller=" + (python ? PythonControllerRef(laws[c]) : names[c]));
      Cell cell;
      cell.scenario = base->With(all);
      if (python) {
        const std::string run = "draw " + std::to_string(draw) + ", " + names[c] + " on " + p + ": ";
        try {
          cell.python = MakePyController(laws[c], cell.scenario, true);
          // a clash with the plant's columns, as compare and run refuse it
          if (!cell.python->log_names().empty()) CheckLogColumns(*cell.python, *wmr::MakePlant(cell.scenario->s));
        } catch (py::error_already_set& e) {
          if (e.matches(PyExc_KeyboardInterrupt) || e.matches(PyExc_SystemExit)) throw;
          throw py::value_error(run + e.what());  // which run, not a bare message hours in
        }
      }
      wmr::CompareRun run;
      run.controller = names[c];
      run.plant = p;
      runs.push_back(std::move(run));
      cells.push_back(std::move(cell));
    }
  return cells;
}

// A run as its line sees it: one that could not start (or whose Python law raised) has failed.
wmr::RunResult Outcome(const wmr::CompareRun& run) {
  if (run.ok) return run.result;
  wmr::RunResult r;
  r.complete = false;
  r.failure = run.failure;
  return r;
}

py::str Sweep(const py::object& file_arg, const py::object& controllers, const py::object& plants, int draws,
                  const py::object& overlays, int jobs, const py::object& out_arg, bool force) {
  const std::string file = PathArg(file_arg, "file"), out = PathArg(out_arg, "out");
  wmr::SweepSpec spec = wmr::LoadSweepFile(file);
  if (draws < 0 || draws > wmr::kMaxDraws)
    throw py::value_error("draws must be between 1 and " + std::to_string(wmr::kMaxDraws) + " (0: the file's)");
  if (draws > 0) spec.draws = draws;
  if (const std::string why = wmr::LevelsProblem(spec); !why.empty()) throw py::value_error("draws: " + why);
  if (jobs < 0 || jobs > wmr::kMaxJobs) throw py::value_error("jobs must be 0 (one per core) to " + std::to_string(wmr::kMaxJobs));
  const py::list plant_list = AsList(plants);
  if (!plant_list.empty()) {
    spec.plants.clear();
    for (const auto& p : plant_list) spec.plants.push_back(PlantName(p));
  }
  if (spec.plants.empty()) spec.plants = wmr::PlantNames();
  py::list laws = AsList(controllers);
  if (laws.empty())  // the file's, else every listed one: as the CLI
    for (const auto& n : spec.controllers.empty() ? wmr::ControllerNames() : spec.controllers) laws.append(n);
  std::vector<std::string> names;
  for (const auto& c : laws)
    names.push_back(IsPythonController(c) ? ControllerName(c) : ValidName(py::str(c), wmr::ControllerNames(), "controller"));
  for (const std::vector<std::string>* list : {&names, &spec.plants})
    for (std::size_t i = 0; i < list->size(); ++i)
      if (std::find(list->begin(), list->begin() + i, (*list)[i]) != list->begin() + i)
        throw py::value_error("'" + (*list)[i] + "' is named twice");
  spec.controllers = names;
  std::vector<std::string> over;
  for (const auto& o : AsList(overlays)) over.push_back(PathArg(o, "overlays"));

  const std::filesystem::path target = wmr::ResolveOutput(out, "out");
  wmr::CheckReplaceable(target, force, out, "sweep");  // before any work
  const BaseSource source{wmr::ReadConfigFile(spec.base), over};
  const wmr::Scenario base = ParseBase(spec, source);
  const std::string base_resolved = wmr::EmitScenario(base);
  ExpandAgainst(spec, YAML::Load(base_resolved));
  const BaseValues base_values = BaseValuesOf(spec, YAML::Load(base_resolved));
  const ModelPins models(spec, source, base);
  {
    InterruptGuard guard;  // Ctrl-C stops the validation too
    bool validated = false;
    {
      py::gil_scoped_release nogil;
      validated = ValidateDraws(spec, 0, 1, source, base_values, jobs);
    }
    if (!validated) {
      RaisePendingInterrupt();
      throw py::value_error(MessageText("sweep: interrupted while validating the draws: " + out + " is not written").cast<std::string>());
    }
  }
  const ScenarioPtr base_sc = LoadScenario(spec.base, {}, over);
  wmr::Staging stage(target, "sweep", out);
  const json manifest = Manifest(spec, base_resolved, base_values, models.Identities(), 0, 1, over);
  WriteText(stage.dir() / "sweep.json", manifest.dump(2) + "\n");
  const std::filesystem::path results = stage.dir() / "results.jsonl";
  std::ofstream lines(results, std::ios::binary);
  for (int i = 0; i < spec.draws; ++i) {
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    const std::vector<std::string> sets = Draw(spec, i, base_values);
    std::vector<wmr::CompareRun> runs;
    std::vector<Cell> cells = DrawCells(i, base_sc, sets, spec.plants, laws, names, runs);
    {
      InterruptGuard guard;
      RunCells(cells, runs, jobs);
      if (ReraiseInterrupts(cells)) throw py::value_error(MessageText("sweep: interrupted: " + out + " is not written").cast<std::string>());
    }
    SettleFailures(cells, runs);
    for (const auto& run : runs)
      lines << Line(spec, i, run.controller, run.plant, sets, Outcome(run)).dump(-1, ' ', false, json::error_handler_t::replace) << '\n';
  }
  lines.close();
  if (!lines) throw std::runtime_error("cannot write " + results.string());
  wmr::WriteSweepTables(results.string(), stage.dir().string());
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  stage.Commit(force);
  return PathText(out);
}

}  // namespace

void BindSweep(py::module_& m) {
  m.def("sweep", &Sweep, py::arg("file"), py::arg("controllers") = py::none(), py::arg("plants") = py::none(), py::arg("draws") = 0,
        py::arg("overlays") = py::none(), py::arg("jobs") = 0, py::kw_only(), py::arg("out"),
        py::arg("force") = false,
        "sweep(file, controllers=None, plants=None, draws=0, overlays=None, jobs=0, *, out, force=False)\n--\n\n"
        "`wmr sweep FILE --out OUT` with controllers written in Python as well as listed names: the file's draws "
        "(draws: the first N; 0: the file's), each run on every plant (default: the file's, else all) with every "
        "controller (names, wmr.Controller classes or instances, copied per run; default: the file's, else every "
        "listed one; one value for a list of one), one results.jsonl line per run "
        "as the CLI writes it, sweep.json and the tables. Every draw is validated before any run (wmr.ConfigError). "
        "out follows the output rules (an existing directory needs force=True and must be wmr's); it is written "
        "whole at the end, nothing after Ctrl-C. Returns out.");
}

}  // namespace wmrpy
