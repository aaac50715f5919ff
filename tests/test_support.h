// What the C++ tests share: the paper's scenarios with overrides, a run on the analytic plant,
// the problems a scenario text reports, a scratch folder. Header-only; WMR_SOURCE_DIR (the
// source tree) comes from wmr_gtest() in tests/CMakeLists.txt.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>  // mkdtemp

#include <cmath>
#include <string>
#include <vector>

#include "controller_registry.h"
#include "runner.h"
#include "scenario_yaml.h"

#ifndef WMR_SOURCE_DIR
#error "WMR_SOURCE_DIR must name the source tree (tests/CMakeLists.txt, wmr_gtest)"
#endif

namespace wmr::test {

// A file of the source tree: SourcePath("models/scene.xml").
inline std::string SourcePath(const std::string& relative) { return std::string(WMR_SOURCE_DIR) + "/" + relative; }

// configs/paper/NAME.yaml
inline std::string PaperPath(const std::string& name) { return SourcePath("configs/paper/" + name + ".yaml"); }

// The paper's scenario NAME ("line", "sine") with the overrides `sets` (KEY=VALUE, as --set), in order.
inline Scenario Paper(const std::string& name, const std::vector<std::string>& sets = {}) {
  return LoadScenarioFile(PaperPath(name), sets);
}

// The same run by `controller`: "controller=CONTROLLER" comes after `sets`. `sets` has no
// default on purpose: Paper("line", {"time.duration=2"}) must not be able to mean this one.
inline Scenario Paper(const std::string& name, const std::string& controller, std::vector<std::string> sets) {
  sets.push_back("controller=" + controller);
  return Paper(name, sets);
}

// The scenario's controller on the analytic plant.
inline RunResult RunAnalytic(const Scenario& s) {
  auto p = MakeAnalyticPlant(s);
  auto c = MakeController(s);
  return Simulate(s, *p, *c);
}

// The problems ParseScenario reports for `yaml` (read as test.yaml) with `sets`; none if it parses.
inline std::vector<Problem> ProblemsOf(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    ParseScenario(yaml, "test.yaml", sets);
  } catch (const ConfigError& e) {
    return e.problems();
  }
  return {};
}

// A new, empty folder below GoogleTest's temporary directory, named PREFIX-XXXXXX.
inline std::string TempDir(const std::string& prefix) {
  std::string t = ::testing::TempDir() + prefix + "-XXXXXX";
  if (!mkdtemp(t.data())) ADD_FAILURE() << "mkdtemp " << t;
  return t;
}

// Speed along the heading [m/s].
inline double Speed(const State& s) { return s.xdot * std::cos(s.theta) + s.ydot * std::sin(s.theta); }

}  // namespace wmr::test
