// Validation sees the MuJoCo model (the check plants.cc registers): a scenario the model cannot
// run fails ParseScenario with the key and the line, not only later at run time.
#include <gtest/gtest.h>

#include <algorithm>

#include "mujoco_support.h"
#include "plants.h"
#include "scenario_yaml.h"
#include "test_support.h"

namespace wmr {
namespace {

using namespace test;  // ProblemsOf, SourcePath, MujocoTest

// The check builds a MujocoPlant: a MuJoCo warning fails the test (mujoco_support.h).
class ModelCheck : public MujocoTest {};

TEST_F(ModelCheck, IsRegisteredWithThePlants) {
  // plants.cc registers the check; naming PlantNames keeps it linked
  const auto names = PlantNames();
  EXPECT_EQ(std::count(names.begin(), names.end(), "mujoco"), 1);
}

TEST_F(ModelCheck, WheelRadiusMismatchNamesKeyAndLine) {
  const auto ps = ProblemsOf("plant:\n  type: mujoco\nrobot:\n  wheel_radius: 0.2\n");
  ASSERT_EQ(ps.size(), 1u) << (ps.empty() ? "no problem" : ConfigError(ps).what());
  EXPECT_EQ(ps[0].file, "test.yaml");
  EXPECT_EQ(ps[0].key, "robot.wheel_radius");
  EXPECT_EQ(ps[0].line, 4);
  EXPECT_NE(ps[0].message.find("does not match the wheel radius"), std::string::npos) << ps[0].ToString();
  // the analytic plant has no model to disagree with
  EXPECT_TRUE(ProblemsOf("robot:\n  wheel_radius: 0.2\n").empty());
}

TEST_F(ModelCheck, OverrideIsNamed) {
  const auto ps = ProblemsOf("plant:\n  type: mujoco\n", {"robot.half_track=0.3"});
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].file, "--set robot.half_track=0.3");
  EXPECT_EQ(ps[0].key, "robot.half_track");
}

TEST_F(ModelCheck, MassAndModelFile) {
  const auto pm = ProblemsOf("plant:\n  type: mujoco\n", {"robot.mass=0.1"});
  ASSERT_EQ(pm.size(), 1u);
  EXPECT_EQ(pm[0].key, "robot.mass");
  const auto pf = ProblemsOf("plant:\n  type: mujoco\n  model: " + SourcePath("models/README.md") + "\n");
  ASSERT_EQ(pf.size(), 1u);
  EXPECT_EQ(pf[0].key, "plant.model");
  EXPECT_EQ(pf[0].line, 3);
  // the built-in model and the paper's robot agree
  EXPECT_TRUE(ProblemsOf("plant:\n  type: mujoco\n").empty());
}

}  // namespace
}  // namespace wmr
