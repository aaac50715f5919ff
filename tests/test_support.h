// What the C++ tests share: the paper's scenarios with overrides, a run on the analytic plant,
// the problems a scenario text reports, a scratch folder. Header-only; WMR_SOURCE_DIR (the
// source tree) comes from wmr_gtest() in tests/CMakeLists.txt.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>  // mkdtemp

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "controller_registry.h"
#include "runner.h"
#include "scenario_yaml.h"

#ifndef WMR_SOURCE_DIR
#error "WMR_SOURCE_DIR must name the source tree (tests/CMakeLists.txt, wmr_gtest)"
#endif

namespace wmr::test {

// A file's whole text (a test's own output, a model to edit).
inline std::string ReadText(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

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

// The paper's scenario with the code's default gains: the tuned-gains block tools/tune.py writes
// is left out, for tests of a plant or a law's structure that must not move when the tuning does.
inline Scenario PaperUntuned(const std::string& name, const std::string& controller, std::vector<std::string> sets) {
  const std::string path = PaperPath(name), text = ReadConfigFile(path);
  const std::string begin = "# --- tuned gains:", end = "# --- end of tuned gains ---";
  const auto b = text.find(begin), e = text.find(end);
  const bool found = b != std::string::npos && e != std::string::npos && b < e;
  if (!found) ADD_FAILURE() << path << ": no tuned-gains block";
  const std::string untuned = found ? text.substr(0, b) + text.substr(e + end.size()) : text;
  sets.push_back("controller=" + controller);
  return ParseScenario(untuned, path, sets);
}

// configs/factorial/NAME-CELL.yaml (CELL: paper-ftdo, extended-noftdo, ...): the paper's scenario
// in one cell of the factorial, every controller with the gains tuned for that cell.
inline Scenario Factorial(const std::string& name, const std::string& cell, const std::string& controller,
                          std::vector<std::string> sets) {
  sets.push_back("controller=" + controller);
  return LoadScenarioFile(SourcePath("configs/factorial/" + name + "-" + cell + ".yaml"), sets);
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
