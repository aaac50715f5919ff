#include "py_controller.h"

#include <pybind11/stl.h>

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cctype>
#include <set>

#include "controller_registry.h"
#include "python_controllers.h"
#include "plant.h"
#include "stages.h"

namespace wmrpy {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A name that is safe as a run directory component and as a CSV field.
bool GoodName(const std::string& n) {
  if (n.empty() || n.size() > 64 || n[0] == '.') return false;
  for (char ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-' && ch != '.' && ch != '+') return false;
  return true;
}

// A method of `obj` only when its class overrides wmr.Controller's (a no-op there), so the
// per-step cost of an unused hook is nil.
py::object Override(const py::object& obj, const char* method) {
  const py::object base = py::module_::import("wmr").attr("Controller");
  const py::object mine = py::getattr(py::type::of(obj), method, py::none());
  if (mine.is_none() || mine.is(py::getattr(base, method))) return py::none();
  return obj.attr(method);
}

}  // namespace

std::vector<std::string> CheckedLogNames(const py::handle& columns, const std::string& who) {
  std::vector<std::string> names;
  if (py::isinstance<py::str>(columns) || py::isinstance<py::bytes>(columns))  // "abc" would be a, b, c
    throw py::type_error(who + ": log columns must be a list of names, not one string");
  for (const auto& n : columns) {
    if (!py::isinstance<py::str>(n)) throw py::type_error(who + ": log columns must be strings");
    names.push_back(n.cast<std::string>());
  }
  std::set<std::string> seen(wmr::BaseColumns().begin(), wmr::BaseColumns().end());
  const std::vector<std::string> stage_cols = wmr::StageColumns();
  std::set<std::string> runner(stage_cols.begin(), stage_cols.end());
  for (const auto& n : names) {
    if (!GoodName(n)) throw py::value_error(who + ": log column '" + n + "' must be letters, digits, _ - . +");
    if (runner.count(n))
      throw py::value_error(who + ": log column '" + n + "' is a column the runner logs with sensors: or actuation:");
    if (!seen.insert(n).second) throw py::value_error(who + ": log column '" + n + "' is named twice or is a base column");
  }
  return names;
}

namespace {

// True for a numpy array (it has ndim) whose shape is not (2,).
bool NotAPairArray(PyObject* out) {
  if (!PyObject_HasAttrString(out, "ndim") || !PyObject_HasAttrString(out, "shape")) return false;
  const py::object a = py::reinterpret_borrow<py::object>(out);
  return py::int_(a.attr("ndim")).cast<long>() != 1;
}

}  // namespace

bool ReadInputs(PyObject* out, wmr::Inputs& u, const std::string& who) {
  // a tuple or a list (the common case, checked first), else a sequence (a numpy array of
  // shape (2,)); never a mapping or a set, whose iteration would give keys, nor text
  const bool plain = PyTuple_Check(out) || PyList_Check(out);
  bool ok = plain || (PySequence_Check(out) && !PyUnicode_Check(out) && !PyBytes_Check(out) &&
                      !PyByteArray_Check(out) && !NotAPairArray(out));
  PyObject* seq = ok ? PySequence_Fast(out, "") : nullptr;
  ok = seq && PySequence_Fast_GET_SIZE(seq) == 2;
  if (ok) {
    u.u1 = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, 0));
    ok = !(u.u1 == -1.0 && PyErr_Occurred());  // item 1 only once item 0 converted
  }
  if (ok) {
    u.u2 = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, 1));
    ok = !(u.u2 == -1.0 && PyErr_Occurred());
  }
  Py_XDECREF(seq);
  if (ok) return true;
  if (PyErr_Occurred() && !PyErr_ExceptionMatches(PyExc_TypeError)) return false;
  PyErr_Clear();
  PyErr_Format(PyExc_TypeError,
               "%s two numbers (u1, u2): a tuple, a list or a numpy array of shape (2,), got %R",
               who.c_str(), out);
  return false;
}

void CheckControllerName(const std::string& n) {
  if (!GoodName(n)) throw py::value_error("controller name '" + n + "' must be letters, digits, _ - . + (set the class's name)");
  const auto listed = wmr::ControllerNames();
  if (std::find(listed.begin(), listed.end(), n) != listed.end())
    throw py::value_error("controller name '" + n +
                          "' is the name of a listed controller: a Python controller needs its own (set the class's "
                          "name)");
}

std::string PythonControllerRef(const py::handle& spec) {
  const py::object cls = PyType_Check(spec.ptr()) ? py::reinterpret_borrow<py::object>(spec) : py::type::of(spec);
  auto clean = [](std::string t) {
    for (char& ch : t)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '.' && ch != '<' && ch != '>') ch = '_';
    return t.empty() ? std::string("_") : t.substr(0, 120);
  };
  const std::string module = py::str(py::getattr(cls, "__module__", py::str("_")));
  const std::string qualname = py::str(py::getattr(cls, "__qualname__", cls.attr("__name__")));
  return wmr::kPythonControllerPrefix + clean(module) + ":" + clean(qualname);
}

std::string ControllerName(const py::handle& spec) {
  const py::object cls = PyType_Check(spec.ptr()) ? py::reinterpret_borrow<py::object>(spec) : py::type::of(spec);
  const py::object name = py::getattr(spec, "name", py::none());
  const std::string n = py::str(name.is_none() ? cls.attr("__name__") : name);
  CheckControllerName(n);
  return n;
}

PyController::PyController(py::object obj, const ScenarioPtr& scenario) : obj_(std::move(obj)) {
  const std::string cls = py::str(py::type::of(obj_).attr("__name__"));
  name_ = ControllerName(obj_);
  const py::object compute = py::getattr(obj_, "compute", py::none());
  if (!PyCallable_Check(compute.ptr())) throw py::type_error(cls + " has no compute(ctx) method");
  compute_ = compute;
  applied_ = Override(obj_, "applied");
  // reset first: it may choose uses_observer and the log columns from the scenario
  if (py::hasattr(obj_, "reset")) obj_.attr("reset")(scenario);
  uses_observer_ = py::bool_(py::getattr(obj_, "uses_observer", py::bool_(false)));
  if (py::hasattr(obj_, "log_columns")) log_names_ = CheckedLogNames(obj_.attr("log_columns")(), name_);
  if (!log_names_.empty()) log_values_ = obj_.attr("log_values");
  log_row_.assign(log_names_.size(), 0.0);
  ctx_obj_ = py::cast(PyContext{});
  ctx_ = ctx_obj_.cast<PyContext*>();
}

PyController::~PyController() = default;

void PyController::Catch() const {
  py::error_already_set e;
  if (failed_) return;  // the first error is the cause; later ones follow from it
  failed_ = true;
  // KeyboardInterrupt, SystemExit: a BaseException that is not an Exception is not the
  // controller's failure but the program's; as Ctrl-C, every run stops and the caller re-raises
  interrupted_ = !e.matches(PyExc_Exception);
  if (interrupted_) wmr::RequestStop(SIGINT);
  try {
    const py::object tb = e.trace() ? e.trace() : py::none();
    error_text_ = py::module_::import("wmr").attr("_format_traceback")(e.type(), e.value(), tb).cast<std::string>();
  } catch (const std::exception&) {
    error_text_ = e.what();
  }
  log_row_.assign(log_row_.size(), kNaN);
  error_ = std::make_unique<py::error_already_set>(std::move(e));
}

wmr::Inputs PyController::Compute(const wmr::ControlContext& c) {
  computed_ = true;
  if (failed_) return {kNaN, kNaN};
  py::gil_scoped_acquire gil;
  ctx_->c = c;
  PyObject* out = PyObject_CallOneArg(compute_.ptr(), ctx_obj_.ptr());
  wmr::Inputs u;
  if (!out || !ReadInputs(out, u, name_ + ".compute() must return")) {
    Catch();
    u = {kNaN, kNaN};
  }
  Py_XDECREF(out);
  return u;
}

void PyController::Applied(const wmr::Inputs& u) {
  if (applied_.is_none() || failed_) return;
  py::gil_scoped_acquire gil;
  try {
    applied_(u.u1, u.u2);
  } catch (py::error_already_set& e) {
    e.restore();
    Catch();
  }
}

void PyController::FetchLogValues() const {
  py::gil_scoped_acquire gil;
  PyObject* out = PyObject_CallNoArgs(log_values_.ptr());
  PyObject* seq = out ? PySequence_Fast(out, "") : nullptr;
  bool ok = seq && static_cast<std::size_t>(PySequence_Fast_GET_SIZE(seq)) == log_row_.size();
  for (std::size_t i = 0; ok && i < log_row_.size(); ++i) {
    log_row_[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, static_cast<Py_ssize_t>(i)));
    ok = !PyErr_Occurred();
  }
  if (!ok && out && !(PyErr_Occurred() && !PyErr_ExceptionMatches(PyExc_TypeError))) {
    PyErr_Clear();
    PyErr_Format(PyExc_TypeError, "%s.log_values() must return %zu numbers (one per log_columns() name), got %R",
                 name_.c_str(), log_row_.size(), out);
  }
  Py_XDECREF(seq);
  Py_XDECREF(out);
  if (!ok) Catch();
}

void PyController::Log(wmr::LogWriter& w) const {
  if (computed_ && !failed_ && !log_names_.empty()) FetchLogValues();
  for (std::size_t i = 0; i < log_names_.size(); ++i) w(log_names_[i], log_row_[i]);
}

std::unique_ptr<PyController> MakePyController(const py::handle& spec, const ScenarioPtr& scenario, bool copy) {
  py::object obj = py::reinterpret_borrow<py::object>(spec);
  if (PyType_Check(spec.ptr())) obj = obj();
  else if (copy) obj = py::module_::import("copy").attr("deepcopy")(obj);
  return std::make_unique<PyController>(std::move(obj), scenario);
}

void CheckLogColumns(const PyController& c, const wmr::Plant& plant) {
  for (const auto& p : plant.ExtraColumns())
    for (const auto& n : c.log_names())
      if (n == p)
        throw py::value_error(c.Name() + ": log column '" + n + "' is a column of the " + plant.Name() + " plant");
}

std::string LastLine(const std::string& text) {
  const std::size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return "";
  const std::size_t nl = text.find_last_of('\n', end);
  const std::size_t begin = nl == std::string::npos ? 0 : nl + 1;
  return text.substr(begin, end + 1 - begin);
}

bool IsPythonController(const py::handle& obj) {
  return !py::isinstance<py::str>(obj) && py::hasattr(obj, "compute");
}

void BindController(py::module_& m) {
  using wmr::RefSample;
  using wmr::State;
  py::class_<State>(m, "State", "Measured state of the axle midpoint, world frame (m, rad, m/s, rad/s).")
      .def_readonly("x", &State::x)
      .def_readonly("y", &State::y)
      .def_readonly("theta", &State::theta)
      .def_readonly("xdot", &State::xdot)
      .def_readonly("ydot", &State::ydot)
      .def_readonly("thetadot", &State::thetadot)
      .def("__repr__", [](const State& s) {
        return py::str("State(x={!r}, y={!r}, theta={!r}, xdot={!r}, ydot={!r}, thetadot={!r})")
            .format(s.x, s.y, s.theta, s.xdot, s.ydot, s.thetadot);
      });
  py::class_<RefSample>(m, "RefSample", "Reference sample with first and second derivatives; theta unwrapped.")
      .def_readonly("x", &RefSample::x)
      .def_readonly("y", &RefSample::y)
      .def_readonly("theta", &RefSample::theta)
      .def_readonly("dx", &RefSample::dx)
      .def_readonly("dy", &RefSample::dy)
      .def_readonly("dtheta", &RefSample::dtheta)
      .def_readonly("ddx", &RefSample::ddx)
      .def_readonly("ddy", &RefSample::ddy)
      .def_readonly("ddtheta", &RefSample::ddtheta);
  py::class_<PyContext>(m, "Context", "What compute(ctx) sees (controller.h ControlContext); reused between calls.")
      .def_property_readonly("t", [](const PyContext& x) { return x.c.t; }, "time [s]")
      .def_property_readonly("dt", [](const PyContext& x) { return x.c.dt; }, "control period [s]")
      .def_property_readonly("state", [](const PyContext& x) { return x.c.state; }, "a copy of the measured state")
      .def_property_readonly("ref", [](const PyContext& x) { return x.c.ref; }, "a copy of the reference sample")
      .def_property_readonly("dhat", [](const PyContext& x) { return py::make_tuple(x.c.dhat[0], x.c.dhat[1], x.c.dhat[2]); },
                             "FTDO estimate (x, y, theta) before this step's update; zeros unless uses_observer")
      .def_property_readonly("e1", [](const PyContext& x) {
        const wmr::TrackingErrors e(x.c.state, x.c.ref);
        return py::make_tuple(e.e1[0], e.e1[1], e.e1[2]);
      }, "q - q_d per axis, heading wrapped to (-pi, pi]")
      .def_property_readonly("e2", [](const PyContext& x) {
        const wmr::TrackingErrors e(x.c.state, x.c.ref);
        return py::make_tuple(e.e2[0], e.e2[1], e.e2[2]);
      }, "q' - q_d' per axis");
}

}  // namespace wmrpy
