// The MuJoCo floor: wheel-floor friction and the caster's rolling resistance (plant keys), and
// noise and actuation on the contact plant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <mujoco/mujoco.h>

#include "controller_registry.h"
#include "mujoco_plant.h"
#include "mujoco_support.h"
#include "runner.h"
#include "test_support.h"

namespace wmr {
namespace {

using namespace test;  // Paper, MujocoTest

class Floor : public MujocoTest {};

RunResult RunMujoco(const Scenario& s) {
  MujocoPlant p(s);
  auto c = MakeController(s);
  return Simulate(s, p, *c);
}

// Largest |v| over the rows from t0 on.
double MaxAbsFrom(const std::vector<double>& t, const std::vector<double>& v, double t0) {
  double m = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (t[i] >= t0) m = std::max(m, std::abs(v[i]));
  return m;
}

// The line's start, with the code's default gains (the floor is under test, not the tuning): the
// controller drives at the torque limit, 3 N m a wheel, which takes
// 3 / 0.0975 = 31 N of traction; each wheel carries about 31 N of the weight. The torque step
// from rest makes even the default floor slip for a few hundredths of a second, so the slip is
// measured after 0.5 s.
TEST_F(Floor, LowFrictionMakesTheWheelsSlipAndHighFrictionDoesNot) {
  // On ice (0.05), with this test's ideal torque sources, the spinning wheels may end the run once
  // the robot hops off the floor: it must have run past 1 s, which the slip is read over.
  auto slip = [](const char* mu) {
    const RunResult r =
        RunMujoco(PaperUntuned("line", "ahftsmc", {"time.duration=3", std::string("plant.wheel_friction=") + mu}));
    const auto t = r.Column("t");
    if (std::string(mu) == "0.05")
      EXPECT_TRUE(r.complete || (!t.empty() && t.back() > 1.0)) << r.failure;
    else
      EXPECT_TRUE(r.complete) << r.failure;
    return std::max(MaxAbsFrom(t, r.Column("slip_r"), 0.5), MaxAbsFrom(t, r.Column("slip_l"), 0.5));
  };
  const double low = slip("0.05"), standard = slip("1.0"), high = slip("2.0");
  EXPECT_GT(low, 0.1);         // [m/s] the wheels spin
  EXPECT_LT(standard, 0.005);  // soft-contact creep only (models/README.md)
  EXPECT_LT(high, 0.005);
  EXPECT_LT(high, low / 20);
}

// A model of the user's own keeps its wheel friction (and priority) unless plant.wheel_friction is
// set: a copy of the built-in model with wheel friction 0.3 runs with 0.3, and the key overrides it.
TEST_F(Floor, AModelKeepsItsOwnWheelFrictionUnlessTheKeyIsSet) {
  const std::string dir = TempDir("floor-model");
  auto copy = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::ifstream in(SourcePath("models/" + name));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!from.empty()) {
      const auto at = text.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    }
    std::ofstream(dir + "/" + name) << text;
  };
  copy("scene.xml", "", "");
  copy("wmr3.xml", R"(<geom name="wheel_r" type="sphere")", R"(<geom name="wheel_r" friction="0.3 0.005 0.0001" type="sphere")");
  auto friction = [&](std::vector<std::string> sets) {
    sets.push_back("plant.model=" + dir + "/scene.xml");
    MujocoPlant p(Paper("line", sets));
    const int g = mj_name2id(p.model(), mjOBJ_GEOM, "wheel_r");
    return std::make_pair(p.model()->geom_friction[3 * g], p.model()->geom_priority[g]);
  };
  EXPECT_EQ(friction({}).first, 0.3);
  EXPECT_EQ(friction({}).second, 0);
  EXPECT_EQ(friction({"plant.wheel_friction=0.7"}).first, 0.7);
  EXPECT_GT(friction({"plant.wheel_friction=0.7"}).second, 0);
}

TEST_F(Floor, CasterRollingResistanceDeceleratesACoastingRobot) {
  // no torque from 0.5 m/s for 1 s: deceleration Crr N / m_eff, N the caster's share of the
  // weight (26 N, models/wmr3.xml), m_eff the mass with the wheels' spin inertia (models/README.md)
  auto speed_after = [](double crr) {
    Scenario s = Paper("line", {"initial.v=0.5", "initial.theta=0", "uncertainty.mass_scale=1",
                                "uncertainty.inertia_scale=1", "plant.caster_rolling=" + std::to_string(crr)});
    MujocoPlant p(s);
    for (int i = 0; i < 1000; ++i) p.Step({0, 0}, {0, 0, 0}, s.time.physics_step);
    EXPECT_EQ(p.Failure(), "");
    return p.Measure().xdot;
  };
  const double free = speed_after(0), rolling = speed_after(0.05);
  EXPECT_NEAR(free, 0.5, 0.005);
  const double expected = 0.05 * 26.0 / (9.0 + 2 * (0.0014259375 + 0.0001) / (0.0975 * 0.0975));
  EXPECT_NEAR(free - rolling, expected, 0.15 * expected);
}

TEST_F(Floor, TheContactPlantHonoursNoiseAndDelay) {
  const RunResult r = RunMujoco(Paper("line", "hsmc", {"time.duration=2", "time.log_period=0.001",
                                                      "sensors.position_std=0.01", "actuation.delay=0.004"}));
  ASSERT_TRUE(r.complete) << r.failure;
  const auto x = r.Column("x"), xm = r.Column("x_meas"), cmd = r.Column("tau_r"), act = r.Column("tau_r_act");
  ASSERT_EQ(act.size(), cmd.size());
  for (std::size_t i = 4; i < act.size(); ++i) ASSERT_EQ(act[i], cmd[i - 4]) << i;
  double sq = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sq += (xm[i] - x[i]) * (xm[i] - x[i]);
  EXPECT_NEAR(std::sqrt(sq / x.size()), 0.01, 0.001);  // 2001 samples: 1.6 % per sigma
}

// models/wmr3.xml copied into `dir` (MuJoCo 2.2 takes an include's path against the model's folder).
void CopyRobot(const std::string& dir) {
  std::ifstream in(SourcePath("models/wmr3.xml"));
  std::ofstream(dir + "/wmr3.xml") << in.rdbuf();
}

// The robot must stand on a floor: a model of the robot alone (models/wmr3.xml), gravity
// reversed or sideways are refused when the plant is built, naming the cause.
TEST_F(Floor, AModelWithoutAFloorOrWithGravityNotDownIsRefused) {
  auto problem = [](const std::string& model) {
    try {
      MujocoPlant p(Paper("line", {"plant.model=" + model}));
    } catch (const ModelError& e) {
      EXPECT_EQ(e.key(), "plant.model");
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(problem(SourcePath("models/wmr3.xml")).find("the robot has no floor"), std::string::npos);
  const std::string dir = TempDir("floor-gravity");
  CopyRobot(dir);
  for (const char* g : {"0 0 9.81", "1 0 -9.81", "0 0 0"}) {
    std::ofstream(dir + "/scene.xml") << "<mujoco><include file=\"wmr3.xml\"/><option gravity=\"" << g
                                      << "\"/><worldbody><geom name=\"floor\" type=\"plane\" size=\"20 20 0.1\"/>"
                                         "</worldbody></mujoco>";
    EXPECT_NE(problem(dir + "/scene.xml").find("gravity is (" + std::string(g) + ") m/s^2"), std::string::npos) << g;
  }
  EXPECT_EQ(problem(SourcePath("models/scene.xml")), "");
}

// A floor that ends: the robot drives off the edge of a 1 m box and falls; the run fails saying
// so (never complete with no contact), at the time the wheels left the floor plus kMaxAirborne.
TEST_F(Floor, ARobotThatLeavesTheFloorFailsItsRun) {
  const std::string dir = TempDir("floor-edge");
  CopyRobot(dir);
  std::ofstream(dir + "/scene.xml") << "<mujoco><include file=\"wmr3.xml\"/><worldbody><geom name=\"floor\" type=\"box\" size=\"0.5 0.5 0.05\" "
                                       "pos=\"0 0 -0.05\"/></worldbody></mujoco>";
  const Scenario s = Paper("line", "hsmc", {"plant.model=" + dir + "/scene.xml", "time.duration=20"});
  const RunResult r = RunMujoco(s);
  EXPECT_FALSE(r.complete);
  // off the edge the wheels drop first: the chassis tilts over it (or, level, falls)
  EXPECT_TRUE(r.reason == FailureReason::kTipOver || r.reason == FailureReason::kAirborne) << r.failure;
  EXPECT_LT(r.failure_time, s.time.duration);
  const RunResult on_floor = RunMujoco(Paper("line", "hsmc", {"time.duration=5"}));
  EXPECT_TRUE(on_floor.complete) << on_floor.failure;
}

}  // namespace
}  // namespace wmr
