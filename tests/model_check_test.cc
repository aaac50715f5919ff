// Validation sees the MuJoCo model (the check plants.cc registers): a scenario the model cannot
// run fails ParseScenario with the key and the line, not only later at run time.
#include <gtest/gtest.h>

#include <algorithm>

#include "plants.h"
#include "scenario_yaml.h"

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

TEST(ModelCheck, IsRegisteredWithThePlants) {
  // plants.cc registers the check; naming PlantNames keeps it linked
  const auto names = PlantNames();
  EXPECT_EQ(std::count(names.begin(), names.end(), "mujoco"), 1);
}

TEST(ModelCheck, WheelRadiusMismatchNamesKeyAndLine) {
  const auto ps = ProblemsOf("plant:\n  type: mujoco\nrobot:\n  wheel_radius: 0.2\n");
  ASSERT_EQ(ps.size(), 1u) << (ps.empty() ? "no problem" : ConfigError(ps).what());
  EXPECT_EQ(ps[0].file, "test.yaml");
  EXPECT_EQ(ps[0].key, "robot.wheel_radius");
  EXPECT_EQ(ps[0].line, 4);
  EXPECT_NE(ps[0].message.find("does not match the wheel radius"), std::string::npos) << ps[0].ToString();
  // the analytic plant has no model to disagree with
  EXPECT_TRUE(ProblemsOf("robot:\n  wheel_radius: 0.2\n").empty());
}

TEST(ModelCheck, OverrideIsNamed) {
  const auto ps = ProblemsOf("plant:\n  type: mujoco\n", {"robot.half_track=0.3"});
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].file, "--set robot.half_track=0.3");
  EXPECT_EQ(ps[0].key, "robot.half_track");
}

TEST(ModelCheck, MassAndModelFile) {
  const auto pm = ProblemsOf("plant:\n  type: mujoco\n", {"robot.mass=0.1"});
  ASSERT_EQ(pm.size(), 1u);
  EXPECT_EQ(pm[0].key, "robot.mass");
  const auto pf = ProblemsOf("plant:\n  type: mujoco\n  model: " WMR_SOURCE_DIR "/models/README.md\n");
  ASSERT_EQ(pf.size(), 1u);
  EXPECT_EQ(pf[0].key, "plant.model");
  EXPECT_EQ(pf[0].line, 3);
  // the built-in model and the paper's robot agree
  EXPECT_TRUE(ProblemsOf("plant:\n  type: mujoco\n").empty());
}

}  // namespace
}  // namespace wmr
