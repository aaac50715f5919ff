// What the control-law unit tests (control_law_test.cc, kanayama_test.cc) share: a robot
// written out (not the defaults), the context of one control step, a logged value by name.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "controller.h"
#include "types.h"

namespace wmr::test {

// Robot constants, written out and passed explicitly (not the defaults).
constexpr double kM = 9.0, kJ = 0.30, kR = 0.0975, kL = 0.165;
constexpr double kRm = kR * kM;         // r m
constexpr double kGt = kL / (kR * kJ);  // g_theta: model.h, theta'' = L/(r J) u2 with u2 = T_r - T_l
constexpr double kTol = 1e-12;
constexpr double kDt = 0.01;  // control period of Ctx

inline RobotParams Robot() {
  RobotParams p;
  p.mass = kM;
  p.inertia = kJ;
  p.wheel_radius = kR;
  p.half_track = kL;
  p.torque_limit = 3.0;
  return p;
}

// One control step's input: state s, reference sample r, disturbance estimate dhat, at time t.
inline ControlContext Ctx(const State& s, const RefSample& r, Vec3 dhat = {0, 0, 0}, double t = 1.3) {
  ControlContext c;
  c.t = t;
  c.dt = kDt;
  c.state = s;
  c.ref = r;
  c.dhat = dhat;
  return c;
}

// Value of a logged column by name; fails the test when the column is missing.
inline double Logged(const Controller& c, const std::string& name) {
  const auto cols = LogNames(c);
  std::vector<double> v(cols.size());
  LogWriter w(v.data(), v.size());
  c.Log(w);
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return v[i];
  ADD_FAILURE() << c.Name() << " logs no column " << name;
  return std::nan("");
}

}  // namespace wmr::test
