// wmr.run_many: independent runs (scenario, plant, controller) in parallel, as compare runs its
// cells (cells.h): C++ laws without the GIL on worker threads, Python laws on the calling thread.
#include <pybind11/stl.h>

#include "cells.h"
#include "controller_registry.h"
#include "plants.h"
#include "pool.h"

namespace wmrpy {

namespace {

struct Job {
  py::object scenario, plant = py::none(), controller = py::none();
};

// A job: (scenario[, plant[, controller]]), {"scenario": ..., "plant": ..., "controller": ...}, or
// a scenario alone.
Job ReadJob(const py::handle& item, std::size_t index) {
  const std::string where = "run_many: job " + std::to_string(index);
  Job j;
  if (py::isinstance<py::dict>(item)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(item);
    for (const auto& kv : d) {
      const std::string key = py::str(kv.first);
      if (key != "scenario" && key != "plant" && key != "controller")
        throw py::value_error(where + ": unknown key '" + key + "' (scenario, plant, controller)");
    }
    if (!d.contains("scenario")) throw py::value_error(where + ": no 'scenario'");
    j.scenario = d["scenario"];
    if (d.contains("plant")) j.plant = d["plant"];
    if (d.contains("controller")) j.controller = d["controller"];
  } else if (py::isinstance<py::tuple>(item) || py::isinstance<py::list>(item)) {
    const py::sequence t = py::reinterpret_borrow<py::sequence>(item);
    if (t.size() < 1 || t.size() > 3) throw py::value_error(where + ": expected (scenario, plant, controller)");
    j.scenario = t[0];
    if (t.size() > 1) j.plant = t[1];
    if (t.size() > 2) j.controller = t[2];
  } else {
    j.scenario = py::reinterpret_borrow<py::object>(item);
  }
  return j;
}

Cell MakeCell(const Job& j, wmr::CompareRun& run) {
  const ScenarioPtr sc = ScenarioArg(j.scenario);
  std::vector<std::string> sets;
  if (!j.plant.is_none()) sets.push_back("plant.type=" + PlantName(j.plant));
  const bool python = !j.controller.is_none() && IsPythonController(j.controller);
  if (python) {
    sets.push_back("controller=" + PythonControllerRef(j.controller));
  } else if (!j.controller.is_none()) {
    if (!py::isinstance<py::str>(j.controller)) throw py::type_error("controller must be a name or a wmr.Controller");
    sets.push_back("controller=" + j.controller.cast<std::string>());
  }
  Cell cell;
  cell.scenario = sc->With(sets);
  const wmr::Scenario& s = cell.scenario->s;
  if (!python && wmr::IsPythonController(s.controller))
    throw py::value_error("the scenario " + s.name + " names " + wmr::DescribePythonController(s.controller) +
                          ": give the job its controller");
  if (python) {
    cell.python = MakePyController(j.controller, cell.scenario, true);
    if (!cell.python->log_names().empty()) CheckLogColumns(*cell.python, *wmr::MakePlant(s));
  }
  run.scenario = s.name;
  run.controller = python ? cell.python->Name() : s.controller;
  run.plant = s.plant.type;
  return cell;
}

py::list RunMany(const py::iterable& jobs, int workers, const py::object& progress) {
  if (workers < 0 || workers > wmr::kMaxJobs)
    throw py::value_error("workers must be in 0.." + std::to_string(wmr::kMaxJobs) + " (0: one per core)");
  auto runs = std::make_shared<std::vector<wmr::CompareRun>>();
  std::vector<Job> list;
  for (const auto& item : jobs) list.push_back(ReadJob(item, list.size()));
  runs->resize(list.size());
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))  // refused before any run, not after the first
    throw py::type_error("progress must be callable as progress(done, total), or None");
  std::vector<Cell> cells;
  for (std::size_t k = 0; k < list.size(); ++k) {  // all before any run; a refusal names its job
    try {
      cells.push_back(MakeCell(list[k], (*runs)[k]));
    } catch (const py::type_error& e) {
      throw py::type_error("job " + std::to_string(k) + ": " + e.what());
    } catch (const py::value_error& e) {
      throw py::value_error("job " + std::to_string(k) + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      throw py::value_error("job " + std::to_string(k) + ": " + e.what());
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
      const std::string msg = "job " + std::to_string(k) + ": " + py::str(e.value()).cast<std::string>();
      if (e.matches(PyExc_TypeError)) throw py::type_error(msg);
      throw py::value_error(msg);
    }
  }
  std::size_t n_done = 0;
  const std::function<void(std::size_t)> done = [&](std::size_t) { progress(++n_done, cells.size()); };
  {
    InterruptGuard guard;
    RunCells(cells, *runs, workers, progress.is_none() ? std::function<void(std::size_t)>() : done);
    ReraiseInterrupts(cells);
  }
  SettleFailures(cells, *runs);
  py::list out;
  for (std::size_t k = 0; k < cells.size(); ++k)
    out.append(MakeResult(std::shared_ptr<const wmr::RunResult>(runs, &(*runs)[k].result), cells[k].scenario,
                          (*runs)[k].ok));
  return out;
}

}  // namespace

void BindBatch(py::module_& m) {
  m.def("run_many", &RunMany, py::arg("jobs"), py::arg("workers") = 0, py::arg("progress") = py::none(),
        "run_many(jobs, workers=0, progress=None)\n--\n\n"
        "Runs independent jobs in parallel and returns their wmr.Result objects in order. A job is (scenario, "
        "plant, controller) (plant and controller may be left off or None: the scenario's), a dict with those "
        "keys, or a scenario; a scenario is a wmr.Scenario or a path; a controller a listed name or a "
        "wmr.Controller class or instance (copied per job). workers: threads for the C++ controllers, which run "
        "without the GIL (0: one per core); Python controllers run one after another on this thread. progress: "
        "called as progress(done, total) on this thread after each job (an exception in it stops every run and "
        "is raised). Every job is checked before any runs (wmr.ConfigError, ValueError); a job that cannot start "
        "gives a Result with failure 'not run: ...'. Ctrl-C stops every run and raises KeyboardInterrupt.");
}

}  // namespace wmrpy
