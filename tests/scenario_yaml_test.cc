// Scenario files: each kind of bad input names the key and the line; the resolved scenario
// round-trips and reproduces the run bit for bit.
#include "scenario_yaml.h"

#include <gtest/gtest.h>

#include <cstring>

#include "controller_registry.h"
#include "runner.h"

namespace wmr {
namespace {

std::vector<Problem> ProblemsOf(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    ParseScenario(yaml, "test.yaml", sets);
  } catch (const ConfigError& e) {
    return e.problems();
  }
  return {};
}

void ExpectOne(const std::string& yaml, const std::string& key, int line, const std::string& fragment) {
  const auto ps = ProblemsOf(yaml);
  ASSERT_EQ(ps.size(), 1u) << (ps.empty() ? "no problem reported" : ConfigError(ps).what());
  EXPECT_EQ(ps[0].file, "test.yaml");
  EXPECT_EQ(ps[0].key, key);
  EXPECT_EQ(ps[0].line, line);
  EXPECT_NE(ps[0].message.find(fragment), std::string::npos) << ps[0].ToString();
}

TEST(ScenarioYaml, EmptyFileGivesDefaults) {
  const Scenario s = ParseScenario("", "empty.yaml");
  EXPECT_EQ(s.controller, "hsmc");
  EXPECT_DOUBLE_EQ(s.robot.mass, RobotParams{}.mass);
}

TEST(ScenarioYaml, MalformedYaml) {
  const auto ps = ProblemsOf("robot:\n  mass: [1, 2\n");
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_GT(ps[0].line, 0);
  EXPECT_NE(ps[0].message.find("malformed YAML"), std::string::npos);
}

TEST(ScenarioYaml, UnknownKey) {
  ExpectOne("robot:\n  mass: 9\n  mas: 3\n", "robot.mas", 3, "unknown key");
}

TEST(ScenarioYaml, UnknownKeyForReferenceType) {
  // amplitude belongs to a sine, not to a line
  ExpectOne("reference:\n  type: line\n  amplitude: 0.3\n", "reference.amplitude", 3, "unknown key");
}

TEST(ScenarioYaml, WrongType) {
  ExpectOne("time:\n  duration: twenty\n", "time.duration", 2, "expected a number");
}

TEST(ScenarioYaml, OutOfRange) {
  ExpectOne("robot:\n  mass: -9\n", "robot.mass", 2, "must be > 0");
  ExpectOne("robot:\n  mass: .nan\n", "robot.mass", 2, "finite");
}

TEST(ScenarioYaml, BadEnum) {
  ExpectOne("plant:\n  constraint: loose\n", "plant.constraint", 2, "exact, as_printed");
}

TEST(ScenarioYaml, ControlPeriodNotAMultiple) {
  ExpectOne("time:\n  physics_step: 0.002\n  control_period: 0.003\n", "time.control_period", 3,
            "whole multiple");
}

TEST(ScenarioYaml, DisturbanceEndsBeforeStart) {
  ExpectOne("disturbances:\n  - {axis: x, start: 5, end: 4, type: constant, value: 1}\n",
            "disturbances[0].end", 2, "after start");
}

TEST(ScenarioYaml, UnknownController) {
  const auto ps = ProblemsOf("controller: pid\n");
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].key, "controller");
  EXPECT_EQ(ps[0].line, 1);
  for (const auto& n : ControllerNames()) EXPECT_NE(ps[0].message.find(n), std::string::npos);
}

TEST(ScenarioYaml, EveryProblemAtOnce) {
  const auto ps = ProblemsOf("robot:\n  mass: 0\n  inertia: x\ntime:\n  log_period: 0.0015\nbogus: 1\n");
  ASSERT_EQ(ps.size(), 4u) << ConfigError(ps).what();
}

TEST(ScenarioYaml, SetOverridesAndNamesItselfInErrors) {
  const Scenario s = ParseScenario("time:\n  duration: 20\n", "t.yaml", {"time.duration=5", "controllers.hsmc.c1=3"});
  EXPECT_DOUBLE_EQ(s.time.duration, 5.0);
  EXPECT_DOUBLE_EQ(s.controllers.hsmc.c1, 3.0);
  const auto ps = ProblemsOf("", {"robot.mass=heavy"});
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].file, "--set robot.mass=heavy");
  EXPECT_EQ(ps[0].key, "robot.mass");
  const auto ps2 = ProblemsOf("", {"robot.mas=3"});
  ASSERT_EQ(ps2.size(), 1u);
  EXPECT_EQ(ps2[0].file, "--set robot.mas=3");
  EXPECT_NE(ps2[0].message.find("unknown key"), std::string::npos);
  EXPECT_EQ(ProblemsOf("", {"novalue"}).size(), 1u);
}

TEST(ScenarioYaml, SetIndexesLists) {
  const Scenario s = ParseScenario("disturbances:\n  - {axis: x, start: 1, type: constant, value: 1}\n", "t.yaml",
                                   {"disturbances.0.start=2.5"});
  EXPECT_DOUBLE_EQ(s.disturbances.at(0).start, 2.5);
}

TEST(ScenarioYaml, MissingFile) {
  try {
    LoadScenarioFile("/nonexistent/x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.problems().at(0).file, "/nonexistent/x.yaml");
  }
}

TEST(ScenarioYaml, ResolvedScenarioRoundTripsBitForBit) {
  for (const char* f : {"/configs/paper/line.yaml", "/configs/paper/sine.yaml"}) {
    Scenario a = LoadScenarioFile(std::string(WMR_SOURCE_DIR) + f, {"time.duration=3"});
    a.reference.omega = 0.1 + 1e-16 * 3;  // a value with a long decimal expansion
    const std::string text = EmitScenario(a);
    const Scenario b = ParseScenario(text, "resolved.yaml");
    EXPECT_EQ(EmitScenario(b), text);
    auto pa = MakeAnalyticPlant(a), pb = MakeAnalyticPlant(b);
    auto ca = MakeController(a), cb = MakeController(b);
    const RunResult ra = Simulate(a, *pa, *ca), rb = Simulate(b, *pb, *cb);
    ASSERT_EQ(ra.rows.size(), rb.rows.size());
    EXPECT_EQ(0, std::memcmp(ra.rows.data(), rb.rows.data(), ra.rows.size() * sizeof(double))) << f;
  }
}

}  // namespace
}  // namespace wmr
