// wmr.run and wmr.Result: one scenario through the runner (runner.h) without the GIL, a C++ or a
// Python controller, an optional video; results as numpy views and the metrics.json dict; save()
// writes the CLI's run directory.
#include <fcntl.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "controller_registry.h"
#include "output.h"
#include "plants.h"
#include "py_controller.h"
#include "safe_output.h"
#include "video_run.h"

namespace fs = std::filesystem;

namespace wmrpy {

namespace {

std::mutex g_guard_mutex;
int g_guards = 0;
bool g_installed = false;  // false: the process ignores SIGINT or takes its default action
struct sigaction g_old_sigint;

extern "C" void OnSigint(int sig) {
  wmr::RequestStop(sig);      // every run ends at its next step
  PyErr_SetInterruptEx(sig);  // async-signal-safe: Python runs its SIGINT handler when it can
}

}  // namespace

InterruptGuard::InterruptGuard() {
  std::lock_guard<std::mutex> lock(g_guard_mutex);
  if (g_guards++ > 0) return;
  wmr::ClearStop();
  // SIG_IGN (a multiprocessing worker, a background job, signal.SIG_IGN) stays ignored and
  // SIG_DFL (signal.SIG_DFL) still terminates: only a handler is stood in for
  sigaction(SIGINT, nullptr, &g_old_sigint);
  const bool handler = (g_old_sigint.sa_flags & SA_SIGINFO) != 0 ||
                       (g_old_sigint.sa_handler != SIG_IGN && g_old_sigint.sa_handler != SIG_DFL);
  g_installed = handler;
  if (!handler) return;
  struct sigaction sa {};
  sa.sa_handler = OnSigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
}

InterruptGuard::~InterruptGuard() {
  std::lock_guard<std::mutex> lock(g_guard_mutex);
  if (--g_guards > 0) return;
  if (g_installed) sigaction(SIGINT, &g_old_sigint, nullptr);
  g_installed = false;
  wmr::ClearStop();
}

void RaisePendingInterrupt() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

namespace {

std::string NameArg(const py::handle& v, const char* what, const std::vector<std::string>& valid) {
  if (!py::isinstance<py::str>(v)) throw py::type_error(std::string(what) + " must be a name (str)");
  const std::string name = v.cast<std::string>();
  for (const auto& n : valid)
    if (n == name) return name;
  std::string list;
  for (const auto& n : valid) list += (list.empty() ? "" : ", ") + n;
  throw py::value_error(std::string("unknown ") + what + " '" + name + "' (valid: " + list + ")");
}

// What one run needs: the scenario as run and its controller (a listed law or a Python one,
// plus a fresh copy of the Python one for the video's analytic ghost).
struct RunPlan {
  ScenarioPtr scenario;
  std::unique_ptr<wmr::Controller> cpp;
  std::unique_ptr<PyController> python, ghost;
  wmr::Controller& controller() { return python ? static_cast<wmr::Controller&>(*python) : *cpp; }
};

RunPlan Plan(const PyScenario& sc, const py::object& plant, const py::object& controller, bool video) {
  // plant and controller names are overrides, as --plant and --controller: validation sees them
  std::vector<std::string> sets;
  if (!plant.is_none()) sets.push_back("plant.type=" + NameArg(plant, "plant", wmr::PlantNames()));
  const bool python = !controller.is_none() && IsPythonController(controller);
  if (!controller.is_none() && !python)
    sets.push_back("controller=" + NameArg(controller, "controller", wmr::ControllerNames()));
  RunPlan p;
  p.scenario = sc.With(sets);
  if (!python) {
    p.cpp = wmr::MakeController(p.scenario->s);
    return p;
  }
  p.python = MakePyController(controller, p.scenario, false);
  if (video && p.scenario->s.video.ghost) {
    try {
      p.ghost = MakePyController(controller, p.scenario, true);
    } catch (py::error_already_set& e) {
      py::module_::import("warnings").attr("warn")("video without the analytic ghost: the controller cannot be copied (" +
                                                  std::string(e.what()) + ")");
    }
  }
  return p;
}

// A video goes to a hidden name beside its target and is moved there once the run is done.
struct VideoTarget {
  fs::path path, tmp;
  std::string typed;
  bool force = false;
};

VideoTarget CheckVideo(const py::object& video, bool force, const wmr::Scenario& s) {
  VideoTarget v;
  if (video.is_none()) return v;
  if (s.plant.type != "mujoco")
    throw py::value_error("a video needs the mujoco plant (plant='mujoco'); the scenario's plant is " + s.plant.type);
  static std::atomic<unsigned> counter{0};
  v.typed = py::str(py::module_::import("os").attr("fspath")(video));
  v.force = force;
  v.path = wmr::ResolveOutput(v.typed, "video");
  wmr::CheckReplaceableFile(v.path, force, v.typed);
  if (!fs::is_directory(v.path.parent_path())) throw wmr::OutputError("the folder of video " + v.typed + " does not exist");
  v.tmp = v.path.parent_path() / ("." + v.path.filename().string() + ".wmr-run-" + std::to_string(::getpid()) + "-" +
                                  std::to_string(counter++) + ".mp4");
  return v;
}

void CommitVideo(const VideoTarget& v) {
  if (v.tmp.empty() || !fs::is_regular_file(fs::symlink_status(v.tmp))) return;
  if (::renameat2(AT_FDCWD, v.tmp.c_str(), AT_FDCWD, v.path.c_str(), v.force ? 0 : RENAME_NOREPLACE) != 0) {
    const int err = errno;
    ::unlink(v.tmp.c_str());
    throw wmr::OutputError("cannot move the video to " + v.typed + ": " + std::strerror(err));
  }
}

wmr::RunResult Simulate(RunPlan& p, const VideoTarget& v) {
  const wmr::Scenario& s = p.scenario->s;
  auto plant = wmr::MakePlant(s);
  if (p.python) CheckLogColumns(*p.python, *plant);
  wmr::RunResult r;
  {
    py::gil_scoped_release nogil;
    if (v.tmp.empty()) {
      r = wmr::Simulate(s, *plant, p.controller());
    } else {
      plant.reset();
      wmr::Controller* ghost = p.python ? p.ghost.get() : nullptr;
      std::unique_ptr<wmr::Controller> cpp_ghost = p.python ? nullptr : wmr::MakeController(s);
      r = wmr::RunWithVideo(s, p.controller(), ghost ? ghost : cpp_ghost.get(), v.tmp.string(), false);
    }
  }
  return r;
}

py::object Run(const PyScenario& sc, const py::object& plant, const py::object& controller, const py::object& video,
               bool force) {
  RunPlan p = Plan(sc, plant, controller, !video.is_none());
  const VideoTarget v = CheckVideo(video, force, p.scenario->s);
  wmr::RunResult r;
  bool interrupted = false;
  try {
    InterruptGuard guard;
    r = Simulate(p, v);
    interrupted = wmr::StopRequested() != 0;
  } catch (...) {
    if (!v.tmp.empty()) ::unlink(v.tmp.c_str());
    throw;
  }
  // a KeyboardInterrupt raised inside the Python code (by Ctrl-C, whose pending signal it has
  // taken, or by the code itself) is re-raised, as compare does; nothing is written
  const PyController* raised = nullptr;
  for (const PyController* c : {p.python.get(), p.ghost.get()})
    if (!raised && c && c->interrupted()) raised = c;
  if (interrupted || raised) {
    if (!v.tmp.empty()) ::unlink(v.tmp.c_str());  // the video is dropped
    if (raised) raised->Reraise();
    RaisePendingInterrupt();
  } else {
    CommitVideo(v);
  }
  if (p.ghost && p.ghost->failed())  // the run itself is sound: its ghost track ends early
    py::module_::import("warnings").attr("warn")("the video's analytic ghost stopped early: " +
                                                  LastLine(p.ghost->error_text()));
  if (p.python && p.python->failed()) {
    if (r.complete) r.failure_time = r.metrics.duration;
    r.complete = false;
    r.failure = p.python->error_text();
  }
  return MakeResult(std::make_shared<const wmr::RunResult>(std::move(r)), p.scenario);
}

}  // namespace

void SaveRunDir(const std::string& out, bool force, const wmr::Scenario& s, const wmr::RunResult& r) {
  const fs::path target = wmr::ResolveOutput(out, "dir");
  wmr::CheckReplaceable(target, force, out, "run");
  wmr::Staging stage(target, "run", out);
  SaveRunFiles(stage.dir().string(), s, r);
  stage.Commit(force);
}

void SaveRunFiles(const std::string& dir, const wmr::Scenario& s, const wmr::RunResult& r) {
  // the CLI's streaming writer, fed in the runner's chunks: the same bytes as `wmr run`
  wmr::CsvFileWriter csv(dir + "/timeseries.csv");
  csv.Columns(r.columns);
  const std::size_t n = r.RowCount(), width = r.columns.size();
  for (std::size_t i = 0; i < n; i += wmr::kSinkChunk)
    csv.Rows(r.rows.data() + i * width, std::min(wmr::kSinkChunk, n - i));
  csv.Close();
  wmr::WriteRunFiles(dir, s, r);
}

namespace {

// Read-only numpy views of the rows, which the result owns: the 2-D table and one strided
// column view per name (no copies).
py::dict ColumnViews(const PyResult& res) {
  const auto& r = *res.r;
  const auto n = static_cast<py::ssize_t>(r.RowCount()), w = static_cast<py::ssize_t>(r.columns.size());
  auto keep = new std::shared_ptr<const wmr::RunResult>(res.r);
  py::capsule owner(keep, [](void* p) { delete static_cast<std::shared_ptr<const wmr::RunResult>*>(p); });
  py::dict d;
  for (py::ssize_t c = 0; c < w; ++c) {
    py::array_t<double> col({n}, {w * static_cast<py::ssize_t>(sizeof(double))}, r.rows.data() + c, owner);
    col.attr("setflags")(py::arg("write") = false);
    d[py::str(r.columns[c])] = col;
  }
  return d;
}

py::array Table(const PyResult& res) {
  const auto& r = *res.r;
  const auto n = static_cast<py::ssize_t>(r.RowCount()), w = static_cast<py::ssize_t>(r.columns.size());
  auto keep = new std::shared_ptr<const wmr::RunResult>(res.r);
  py::capsule owner(keep, [](void* p) { delete static_cast<std::shared_ptr<const wmr::RunResult>*>(p); });
  py::array_t<double> a({n, w}, r.rows.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

}  // namespace

py::object MakeResult(std::shared_ptr<const wmr::RunResult> r, ScenarioPtr scenario, bool ran) {
  PyResult res;
  res.r = std::move(r);
  res.scenario = std::move(scenario);
  res.ran = ran;
  return py::cast(std::move(res));
}

void BindRun(py::module_& m) {
  py::class_<PyResult>(m, "Result", "One run: columns, metrics, complete/failure; save(dir) writes its run directory.")
      .def_property_readonly("columns", [](PyResult& res) {
        if (!res.columns) res.columns = ColumnViews(res);
        return res.columns;
      }, "{name: read-only numpy view}, in timeseries.csv's order (no copy)")
      .def_property_readonly("column_names", [](const PyResult& res) { return res.r->columns; })
      .def_property_readonly("table", &Table, "the rows as one read-only (rows x columns) array (no copy)")
      .def_property_readonly("metrics", [](PyResult& res) {
        if (!res.metrics)
          res.metrics = py::module_::import("json").attr("loads")(wmr::FormatMetricsJson(res.scenario->s, *res.r));
        return res.metrics;
      }, "metrics.json as a dict")
      .def_property_readonly("complete", [](const PyResult& res) { return res.r->complete; })
      .def_property_readonly("failure", [](const PyResult& res) -> py::object {
        return res.r->complete ? py::object(py::none()) : py::object(py::str(res.r->failure));
      }, "why the run stopped early (a Python controller's traceback), None when complete")
      .def_property_readonly("failure_time", [](const PyResult& res) -> py::object {
        return res.r->complete ? py::object(py::none()) : py::object(py::float_(res.r->failure_time));
      })
      .def_property_readonly("controller", [](const PyResult& res) { return res.r->controller; })
      .def_property_readonly("plant", [](const PyResult& res) { return res.r->plant; })
      .def_property_readonly("scenario", [](const PyResult& res) { return res.scenario; }, "the scenario as run")
      .def_property_readonly("wall_time", [](const PyResult& res) { return res.r->wall_time; }, "[s] in the loop")
      .def("save", [](const PyResult& res, const py::object& dir, bool force) {
        if (!res.ran)
          throw py::value_error("this run never started (" + res.r->failure + "): there is no run directory to save");
        const std::string out = py::str(py::module_::import("os").attr("fspath")(dir));
        py::gil_scoped_release nogil;
        SaveRunDir(out, force, res.scenario->s, *res.r);
      }, py::arg("dir"), py::arg("force") = false,
           "Writes timeseries.csv, metrics.json, scenario.yaml as `wmr run --out DIR` (same bytes; staged, atomic; "
           "an existing DIR only with force and only if wmr wrote it). A compare cell that never started (failure "
           "'not run: ...') has none: ValueError.")
      .def("__repr__", [](const PyResult& res) {
        return "<wmr.Result " + res.scenario->s.name + ": " + res.r->controller + " on " + res.r->plant + ", " +
               std::to_string(res.r->RowCount()) + " rows, " +
               (res.r->complete ? std::string("complete")
                                : "incomplete: " + LastLine(res.r->failure).substr(0, 80)) + ">";
      });

  m.def("run", &Run, py::arg("scenario"), py::arg("plant") = py::none(), py::arg("controller") = py::none(),
        py::arg("video") = py::none(), py::arg("force") = false,
        "Runs a scenario (without the GIL). plant: 'analytic' | 'mujoco' (default: the scenario's); controller: a "
        "listed name, or a wmr.Controller (instance or class); video: an MP4 path (mujoco; force replaces a file). "
        "Ctrl-C (or a KeyboardInterrupt raised in a Python controller) stops the run and raises KeyboardInterrupt; "
        "nothing is written.");
}

}  // namespace wmrpy
