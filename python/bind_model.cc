// wmr.model: the analytic model of a scenario as functions, for design in Python (an LQR, an
// MPC): the state derivative f(x, u, d) of eq. (5) (AnalyticPlant::Derivative, the very code the
// analytic plant integrates), its Jacobians (linearise.h) and the reference as functions of t.
#include <cmath>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "analytic_plant.h"
#include "linearise.h"
#include "module.h"
#include "reference.h"

namespace wmrpy {

namespace {

struct PyModel {
  wmr::AnalyticPlantParams p;
  std::shared_ptr<wmr::AnalyticPlant> plant;  // for Derivative only
  bool nominal = true;
};

wmr::Constraint ConstraintArg(const py::object& v, wmr::Constraint dflt) {
  if (v.is_none()) return dflt;
  const std::string c = py::str(v);
  if (c == "exact") return wmr::Constraint::kExact;
  if (c == "as_printed") return wmr::Constraint::kAsPrinted;
  throw py::value_error("constraint must be 'exact' or 'as_printed', got '" + c + "'");
}

PyModel MakeModel(const py::object& scenario, const py::object& constraint, bool nominal) {
  const ScenarioPtr sc = ScenarioArg(scenario);
  const wmr::Scenario& s = sc->s;
  PyModel m;
  m.p.robot = s.robot;
  m.p.mass_scale = nominal ? 1.0 : s.uncertainty.mass_scale;
  m.p.inertia_scale = nominal ? 1.0 : s.uncertainty.inertia_scale;
  m.p.constraint = ConstraintArg(constraint, s.plant.constraint);
  m.nominal = nominal;
  m.plant = std::make_shared<wmr::AnalyticPlant>(m.p, wmr::State{});
  return m;
}

// v as a numpy array of real numbers: None, complex numbers, strings and objects are a TypeError
// naming `what` (a float cast would make them NaN, a real part with a warning, or a number).
py::array RealArray(const py::handle& v, const std::string& what) {
  const py::array a = py::module_::import("numpy").attr("asarray")(v);
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u' && kind != 'f')
    throw py::type_error(what + " must be real numbers, got " + py::str(py::handle(v).get_type().attr("__name__")).cast<std::string>() +
                         (a.ndim() > 0 ? " of " + py::str(a.dtype()).cast<std::string>() : std::string()));
  return a;
}

// n numbers from a sequence (or a wmr.State for the state), else TypeError naming `what`.
template <std::size_t N>
std::array<double, N> Vector(const py::handle& v, const char* what) {
  std::array<double, N> out{};
  if (N == 6 && py::isinstance<wmr::State>(v)) {
    const auto& s = v.cast<const wmr::State&>();
    const double q[6] = {s.x, s.y, s.theta, s.xdot, s.ydot, s.thetadot};
    std::copy(q, q + 6, out.begin());
    return out;
  }
  const py::array_t<double, py::array::forcecast> a = py::array_t<double, py::array::forcecast>::ensure(RealArray(v, what));
  if (!a || a.ndim() != 1 || a.shape(0) != static_cast<py::ssize_t>(N))
    throw py::type_error(std::string(what) + " must be " + std::to_string(N) + " numbers");
  for (std::size_t i = 0; i < N; ++i) out[i] = a.at(static_cast<py::ssize_t>(i));
  return out;
}

struct Point {
  wmr::AnalyticPlant::Vec6 x;
  wmr::Inputs u;
  wmr::Vec3 d;
};

Point ReadPoint(const py::handle& x, const py::handle& u, const py::handle& d) {
  const auto uu = Vector<2>(u, "u (u1, u2)");
  return {Vector<6>(x, "x (x, y, theta, xdot, ydot, thetadot)"), {uu[0], uu[1]},
          d.is_none() ? wmr::Vec3{0, 0, 0} : Vector<3>(d, "d (d_x, d_y, d_theta)")};
}

py::array F(const PyModel& m, const py::handle& x, const py::handle& u, const py::handle& d) {
  const Point p = ReadPoint(x, u, d);
  const auto f = m.plant->Derivative(p.x, p.u, p.d);
  return py::array_t<double>(6, f.data());
}

py::tuple Jacobians(const PyModel& m, const py::handle& x, const py::handle& u, const py::handle& d) {
  const Point p = ReadPoint(x, u, d);
  const wmr::ModelJacobians j = wmr::AnalyticJacobians(m.p, p.x, p.u, p.d);
  py::array_t<double> A({6, 6}), B({6, 2});
  auto a = A.mutable_unchecked<2>();
  auto b = B.mutable_unchecked<2>();
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 6; ++k) a(i, k) = j.A[i][k];
    for (int k = 0; k < 2; ++k) b(i, k) = j.B[i][k];
  }
  return py::make_tuple(A, B);
}

struct PyReference {
  std::shared_ptr<wmr::Reference> ref;
  double duration;
};

// `width` values of t: shape (width,) for a number t, (n, width) for a 1-D array of n times.
template <class Fn>
py::array OverTimes(const py::handle& t, int width, Fn&& fn) {
  const auto ts = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(RealArray(t, "t"));
  if (!ts || ts.ndim() > 1) throw py::type_error("t must be a number or a 1-D array of times [s]");
  const py::ssize_t n = ts.ndim() == 0 ? 1 : ts.shape(0);
  std::vector<double> out(static_cast<std::size_t>(n * width));
  const double* tv = ts.data();
  // a NaN time would carry into every later heading (the unwrapping is cumulative)
  for (py::ssize_t i = 0; i < n; ++i)
    if (!std::isfinite(tv[i])) throw py::value_error("t must be finite times [s], got " + std::to_string(tv[i]) +
                                                     (n > 1 ? " at index " + std::to_string(i) : std::string()));
  for (py::ssize_t i = 0; i < n; ++i) fn(tv[i], &out[static_cast<std::size_t>(i * width)]);
  if (ts.ndim() == 0) return py::array_t<double>(width, out.data());
  return py::array_t<double>({n, static_cast<py::ssize_t>(width)}, out.data());
}

py::array PathPart(const PyReference& r, const py::handle& t, int which) {
  return OverTimes(t, 2, [&](double ti, double* o) {
    const wmr::PathSample p = r.ref->Path(ti);
    const double* v = which == 0 ? p.p : which == 1 ? p.d1 : which == 2 ? p.d2 : p.d3;
    o[0] = v[0];
    o[1] = v[1];
  });
}

py::array Heading(const PyReference& r, const py::handle& t) {
  wmr::HeadingUnwrapper unwrap;
  return OverTimes(t, 3, [&](double ti, double* o) {
    const wmr::RefSample s = r.ref->Sample(ti);
    o[0] = unwrap(s.theta);
    o[1] = s.dtheta;
    o[2] = s.ddtheta;
  });
}

void BindReference(py::module_& mm) {
  py::class_<PyReference>(mm, "Reference",
                          "The scenario's reference as functions of t [s] (a number or a 1-D array): position, its "
                          "derivatives, and the heading theta_d = atan2(yd', xd') with its derivatives. What a "
                          "controller sees adds the scenario's guidance (guidance.lateral_gain) to it.")
      .def(py::init([](const py::object& scenario) {
             const ScenarioPtr sc = ScenarioArg(scenario);
             return PyReference{std::make_shared<wmr::Reference>(sc->s.reference), sc->s.time.duration};
           }),
           py::arg("scenario"), "__init__(self, scenario)\n--\n\nscenario: a wmr.Scenario or a path.")
      .def("position", [](const PyReference& r, const py::handle& t) { return PathPart(r, t, 0); }, py::arg("t"),
           "position(self, t)\n--\n\n(xd, yd) [m]; shape (2,) or (n, 2)")
      .def("velocity", [](const PyReference& r, const py::handle& t) { return PathPart(r, t, 1); }, py::arg("t"),
           "velocity(self, t)\n--\n\n(xd', yd') [m/s]")
      .def("acceleration", [](const PyReference& r, const py::handle& t) { return PathPart(r, t, 2); }, py::arg("t"),
           "acceleration(self, t)\n--\n\n(xd'', yd'') [m/s^2]")
      .def("jerk", [](const PyReference& r, const py::handle& t) { return PathPart(r, t, 3); }, py::arg("t"),
           "jerk(self, t)\n--\n\n(xd''', yd''') [m/s^3]")
      .def("heading", &Heading, py::arg("t"),
           "heading(self, t)\n--\n\n(theta_d, theta_d', theta_d'') [rad, rad/s, rad/s^2]; over an array of t the "
           "heading is unwrapped along it, as the runner unwraps it along its steps.")
      .def("sample", [](const PyReference& r, double t) { return r.ref->Sample(t); }, py::arg("t"),
           "sample(self, t)\n--\n\nA wmr.RefSample at t (heading in (-pi, pi]).")
      .def_property_readonly("end_time", [](const PyReference& r) { return r.ref->EndTime(); },
                             "[s] where the path ends (inf for an unbounded one)")
      .def_readonly("duration", &PyReference::duration, "[s] the scenario's time.duration");
}

}  // namespace

void BindModel(py::module_& m) {
  py::module_ mm = m.def_submodule("model", R"doc(The analytic model of eq. (5) as functions, for design (an LQR, an MPC).

    model = wmr.model.Model(scenario)              # the controller's (nominal) model; nominal=False: the plant's
    xdot = model.f(x, u, d=None)                   # x = (x, y, theta, xdot, ydot, thetadot), u = (u1, u2)
    A, B = model.jacobians(x, u, d=None)           # df/dx (6 x 6), df/du (6 x 2)
    ref = wmr.model.Reference(scenario)            # ref.position(t), velocity, acceleration, jerk, heading

f is the function the analytic plant integrates (RK4); constraint 'exact' or 'as_printed'
(docs/model.md) defaults to the scenario's plant.constraint.)doc");
  py::class_<PyModel>(mm, "Model", "The analytic model of a scenario (docs/model.md).")
      .def(py::init(&MakeModel), py::arg("scenario"), py::arg("constraint") = py::none(), py::arg("nominal") = true,
           "__init__(self, scenario, constraint=None, nominal=True)\n--\n\n"
           "scenario: a wmr.Scenario or a path. constraint: 'exact' | 'as_printed' (default: the scenario's "
           "plant.constraint). nominal: the robot as the controllers know it; False: the plant's mass and inertia "
           "(uncertainty.mass_scale, inertia_scale).")
      .def("f", &F, py::arg("x"), py::arg("u"), py::arg("d") = py::none(),
           "f(self, x, u, d=None)\n--\n\nThe state derivative (6,): x (6 numbers or a wmr.State), u = (u1, u2) "
           "[N m], d = (d_x, d_y, d_theta) disturbance accelerations (default zero).")
      .def("jacobians", &Jacobians, py::arg("x"), py::arg("u"), py::arg("d") = py::none(),
           "jacobians(self, x, u, d=None)\n--\n\n(A, B): df/dx (6, 6) and df/du (6, 2) at the point, exact "
           "(linearise.h).")
      .def_property_readonly("constraint", [](const PyModel& p) {
        return p.p.constraint == wmr::Constraint::kExact ? "exact" : "as_printed";
      })
      .def_property_readonly("nominal", [](const PyModel& p) { return p.nominal; })
      .def_property_readonly("mass", [](const PyModel& p) { return p.p.robot.mass * p.p.mass_scale; }, "[kg]")
      .def_property_readonly("inertia", [](const PyModel& p) { return p.p.robot.inertia * p.p.inertia_scale; },
                             "[kg m^2] yaw, about the axle midpoint")
      .def_property_readonly("wheel_radius", [](const PyModel& p) { return p.p.robot.wheel_radius; }, "[m]")
      .def_property_readonly("half_track", [](const PyModel& p) { return p.p.robot.half_track; }, "[m]")
      .def_property_readonly("torque_limit", [](const PyModel& p) { return p.p.robot.torque_limit; },
                             "[N m] per wheel");
  BindReference(mm);
}

}  // namespace wmrpy
