// The Python module `wmr` (docs/python.md): scenarios, runs, comparisons and controllers
// written in Python, on the same library as the CLI, with its validation and output rules.
#include <pybind11/eval.h>
#include <pybind11/stl.h>

#include <new>
#include <stdexcept>

#include "controller_registry.h"
#include "listing.h"
#include "metrics.h"
#include "module.h"
#include "plants.h"
#include "safe_output.h"
#include "scenario_yaml.h"
#include "wmr_env.py.h"
#include "wmr_side.py.h"

namespace wmrpy {
namespace {

// wmr::ConfigError -> wmr.ConfigError(message, [Problem(file, line, key, message), ...]).
void RaiseConfigError(const py::module_& m, const wmr::ConfigError& e) {
  py::list problems;
  for (const auto& p : e.problems())
    problems.append(m.attr("Problem")(PathText(p.file), p.line, MessageText(p.key), MessageText(p.message)));
  const py::object err = m.attr("ConfigError")(MessageText(e.what()), problems);
  PyErr_SetObject(m.attr("ConfigError").ptr(), err.ptr());
}

void SetError(PyObject* type, const char* what) { PyErr_SetObject(type, MessageText(what).ptr()); }

// The C++ library's exceptions as Python's (pybind11's own mapping), their messages decoded
// leniently: a path in them may not be UTF-8.
void TranslateStd(std::exception_ptr p) {
  try {
    std::rethrow_exception(p);
  } catch (const py::error_already_set&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const std::bad_alloc& e) {
    SetError(PyExc_MemoryError, e.what());
  } catch (const std::invalid_argument& e) {
    SetError(PyExc_ValueError, e.what());
  } catch (const std::domain_error& e) {
    SetError(PyExc_ValueError, e.what());
  } catch (const std::length_error& e) {
    SetError(PyExc_ValueError, e.what());
  } catch (const std::out_of_range& e) {
    SetError(PyExc_IndexError, e.what());
  } catch (const std::range_error& e) {
    SetError(PyExc_ValueError, e.what());
  } catch (const std::overflow_error& e) {
    SetError(PyExc_OverflowError, e.what());
  } catch (const std::exception& e) {
    SetError(PyExc_RuntimeError, e.what());
  }
}

void RegisterErrors(py::module_& m) {
  // the translators outlive this call: the module lives in sys.modules for the process
  static py::module_* module = new py::module_(m);
  py::register_exception_translator(&TranslateStd);  // tried after the one below
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const wmr::ConfigError& e) {
      RaiseConfigError(*module, e);
    } catch (const wmr::OutputError& e) {
      std::string msg = e.what();  // the CLI's wording, with the keyword argument's name
      for (std::size_t at; (at = msg.find("--force")) != std::string::npos;) msg.replace(at, 7, "force=True");
      SetError(module->attr("OutputError").ptr(), msg.c_str());
    }
  });
}

// Runs one of the module's Python files (embedded at build time) into its namespace, compiled under
// the file's own name so that tracebacks show its lines.
void ExecPython(const py::module_& m, const char* source, const char* file) {
  const py::module_ builtins = py::module_::import("builtins");
  builtins.attr("exec")(builtins.attr("compile")(source, file, "exec"), m.attr("__dict__"));
}

}  // namespace

void BindBatch(py::module_& m);

}  // namespace wmrpy

PYBIND11_MODULE(wmr, m) {
  namespace py = pybind11;
  // every docstring starts with its signature ("name(args)\n--\n\n"), which inspect.signature reads
  py::options options;
  options.disable_function_signatures();
  m.doc() = "wmr: sliding-mode controllers of a three-wheeled mobile robot on the analytic and MuJoCo plants "
            "(load_scenario, run, compare, run_many, Controller, Simulation, Env, model). See docs/python.md.";
  m.attr("__version__") = WMR_VERSION;
  wmrpy::ExecPython(m, wmrpy::kPythonSide, wmrpy::kPythonSideFile);  // python/wmr_side.py
  try {
    m.attr("_check_interpreter")(WMR_PYTHON_EXECUTABLE, WMR_PYTHON_VERSION, WMR_PYTHON_BASE, WMR_PYTHON_MODULE_DIR);
  } catch (py::error_already_set& e) {
    // a C++ exception becomes the import's only ImportError (a Python one would be chained to
    // "initialization failed"), so its message is the last line the user reads
    if (e.matches(PyExc_ImportError)) throw std::runtime_error(py::str(e.value()).cast<std::string>());
    throw;
  }
  wmrpy::RegisterErrors(m);
  wmrpy::BindScenario(m);
  wmrpy::BindController(m);
  wmrpy::BindRun(m);
  wmrpy::BindCompare(m);
  wmrpy::BindSweep(m);
  wmrpy::BindBatch(m);
  wmrpy::BindSimulation(m);
  wmrpy::BindModel(m);
  m.def("controllers", &wmr::ControllerNames, "controllers()\n--\n\nThe listed controllers, in display order.");
  m.def("plants", &wmr::PlantNames, "plants()\n--\n\nThe plants.");
  m.def("base_columns", &wmr::BaseColumns, "base_columns()\n--\n\nThe base columns of timeseries.csv, in order.");
  m.def("primary_index", [] {
    py::dict d;
    d["name"] = wmr::kPrimaryIndex.name;
    d["unit"] = wmr::kPrimaryIndex.unit;
    d["from"] = wmr::kPrimaryIndex.from;
    d["label"] = wmr::kPrimaryIndex.label;
    return d;
  }, "primary_index()\n--\n\nThe benchmark's primary index as metrics.json's \"primary\" declares it: name, unit, "
     "from [s], label (docs/benchmark.md).");
  m.def("describe", [] { return py::module_::import("json").attr("loads")(wmr::ListJson().dump()); },
        "describe()\n--\n\n`wmr list --json` as a dict: controllers, plants, reference types, every key with unit, "
        "range, default.");
  wmrpy::ExecPython(m, wmrpy::kPythonEnv, wmrpy::kPythonEnvFile);  // python/wmr_env.py
}
