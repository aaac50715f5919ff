// A controller written in Python behind the C++ interface (controller.h), so it runs through the
// same runner as the C++ laws. The runner calls it without the GIL; each call takes it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "controller.h"
#include "plant.h"
#include "module.h"

namespace wmrpy {

// What compute(ctx) sees: one object per run, updated in place before every call.
struct PyContext {
  wmr::ControlContext c;
};

class PyController final : public wmr::Controller {
 public:
  // GIL held. Calls obj.reset(scenario), then reads name, uses_observer and log_columns().
  // Throws (TypeError, ValueError, or what reset raised) for a controller that cannot run.
  PyController(py::object obj, const ScenarioPtr& scenario);
  ~PyController() override;  // GIL held

  std::string Name() const override { return name_; }
  wmr::Inputs Compute(const wmr::ControlContext& c) override;
  bool UsesObserver() const override { return uses_observer_; }
  void Applied(const wmr::Inputs& u) override;
  void Log(wmr::LogWriter& w) const override;

  const std::vector<std::string>& log_names() const { return log_names_; }
  // The first exception the Python code raised (then every later Compute returns NaN, which
  // stops the run), its traceback text, and whether it was a KeyboardInterrupt or a SystemExit
  // (a BaseException that is not an Exception, which also requests a stop of every run, as
  // Ctrl-C: run and compare re-raise it).
  bool failed() const { return failed_; }
  const std::string& error_text() const { return error_text_; }
  bool interrupted() const { return interrupted_; }
  [[noreturn]] void Reraise() const { throw *error_; }

 private:
  void Catch() const;  // takes the pending Python error (GIL held)
  void FetchLogValues() const;

  py::object obj_, compute_, applied_, log_values_, ctx_obj_;
  PyContext* ctx_ = nullptr;
  std::string name_;
  bool uses_observer_ = false;
  std::vector<std::string> log_names_;
  bool computed_ = false;  // Log before the first Compute is the runner asking for names
  mutable std::vector<double> log_row_;
  mutable bool failed_ = false, interrupted_ = false;
  mutable std::string error_text_;
  mutable std::unique_ptr<py::error_already_set> error_;
};

// The names of an iterable of log columns, checked: strings, letters, digits, _ - . +, none named
// twice, none a base column or a column the runner adds with sensors: or actuation:. Raises
// TypeError or ValueError naming `who`.
std::vector<std::string> CheckedLogNames(const py::handle& columns, const std::string& who);
// The inputs (u1, u2) from what `who` gave: a tuple or list of two numbers, or a sequence of two
// such as a numpy array of shape (2,); never a mapping, a set or text. False with a Python error
// set (a TypeError "WHO two numbers ..." with what it gave, or what a conversion raised).
bool ReadInputs(PyObject* out, wmr::Inputs& u, const std::string& who);
// Raises ValueError unless `name` is fit for a controller's name in results (and not listed).
void CheckControllerName(const std::string& name);
// "python:MODULE:QUALNAME" of an instance's or a class's class: the scenario's controller as run
// (controller_registry.h).
std::string PythonControllerRef(const py::handle& spec);

// Throws ValueError when one of the controller's log columns is a column of the plant.
void CheckLogColumns(const PyController& c, const wmr::Plant& plant);
// The last non-empty line of a failure (a traceback's exception line), for one-line displays.
std::string LastLine(const std::string& text);

// The Python controller for one run: `spec` an instance (used as is, or deep-copied when
// `copy`), or a class (instantiated without arguments).
std::unique_ptr<PyController> MakePyController(const py::handle& spec, const ScenarioPtr& scenario, bool copy);

}  // namespace wmrpy
