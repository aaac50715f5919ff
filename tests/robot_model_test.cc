// Bring your own robot: the model contract through plant.names, the robot read from the model
// (robot.from_model), cylinder and mesh wheels, a swivel caster, the zoo of models/robots/, the
// analytic twin with the centre-of-mass offset and the gap table that splits the gap.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analytic_plant.h"
#include "compare.h"
#include "controller_registry.h"
#include "mujoco_plant.h"
#include "mujoco_support.h"
#include "plants.h"
#include "scenario_yaml.h"
#include "test_support.h"

namespace wmr {
namespace {

using namespace test;  // Paper, SourcePath, TempDir, ProblemsOf, MujocoTest

class OwnRobot : public MujocoTest {};

// `text` with each `from` replaced by its `to` (each must occur).
std::string Edit(std::string text, const std::vector<std::pair<std::string, std::string>>& edits) {
  for (const auto& [from, to] : edits) {
    std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    for (; at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  }
  return text;
}

// models/scene.xml with models/wmr3.xml edited, in a folder of its own; returns the scene's path.
std::string EditedBuiltin(const std::string& tag, const std::vector<std::pair<std::string, std::string>>& edits) {
  const std::string dir = TempDir(tag);
  std::ofstream(dir + "/wmr3.xml") << Edit(ReadText(SourcePath("models/wmr3.xml")), edits);
  std::ofstream(dir + "/scene.xml") << ReadText(SourcePath("models/scene.xml"));
  return dir + "/scene.xml";
}

// The built-in model in other names, its actuators listed left first.
const std::vector<std::pair<std::string, std::string>> kRenames = {
    {R"(<body name="chassis")", R"(<body name="base_link")"},
    {R"(<site name="axle_mid")", R"(<site name="ref_point")"},
    {R"(<body name="wheel_r")", R"(<body name="right_wheel")"},
    {R"(<joint name="wheel_r")", R"(<joint name="right_wheel_joint")"},
    {R"(<geom name="wheel_r")", R"(<geom name="right_contact")"},
    {R"(<body name="wheel_l")", R"(<body name="left_wheel")"},
    {R"(<joint name="wheel_l")", R"(<joint name="left_wheel_joint")"},
    {R"(<geom name="wheel_l")", R"(<geom name="left_contact")"},
    {R"(<motor name="tau_r" joint="wheel_r" gear="1" ctrlrange="-3 3"/>
    <motor name="tau_l" joint="wheel_l" gear="1" ctrlrange="-3 3"/>)",
     R"(<motor name="left_motor" joint="left_wheel_joint" gear="1" ctrlrange="-3 3"/>
    <motor name="right_motor" joint="right_wheel_joint" gear="1" ctrlrange="-3 3"/>)"}};
const std::vector<std::string> kNameSets = {
    "plant.names.base=base_link",           "plant.names.wheel_right=right_wheel_joint",
    "plant.names.wheel_left=left_wheel_joint", "plant.names.actuator_right=right_motor",
    "plant.names.actuator_left=left_motor",  "plant.names.reference_site=ref_point"};

RunResult RunOn(const Scenario& s) {
  auto plant = MakePlant(s);
  auto c = MakeController(s);
  return Simulate(s, *plant, *c);
}

// Every controller on both plants: each run complete, every step taken, every value finite.
void EveryControllerOnBothPlantsToTheEnd(const Scenario& s) {
  for (const auto& c : ControllerNames())
    for (const char* plant : {"analytic", "mujoco"}) {
      Scenario run = s;
      run.controller = c;
      run.plant.type = plant;
      const RunResult r = RunOn(run);
      EXPECT_TRUE(r.complete) << c << " on " << plant << ": " << r.failure;
      EXPECT_EQ(r.metrics.steps, std::lround(s.time.duration / s.time.physics_step)) << c << " on " << plant;
      for (double v : r.rows) ASSERT_TRUE(std::isfinite(v)) << c << " on " << plant;
    }
}

void ExpectSameRows(const RunResult& a, const RunResult& b) {
  ASSERT_TRUE(a.complete) << a.failure;
  ASSERT_EQ(a.columns, b.columns);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(0, std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(double)));
}

TEST_F(OwnRobot, OtherNamesRunThroughTheMapBitForBit) {
  // Names carry no physics and actuators are found by name: the renamed model, motors in the
  // other order, runs exactly as the built-in one. Without its site (the reference point then
  // the wheel joints' midpoint, which is where the site sits) too.
  std::vector<std::string> sets = kNameSets;
  sets.push_back("plant.model=" + EditedBuiltin("renamed", kRenames));
  for (const std::string c : {"hsmc", "ahftsmc"}) {
    const RunResult builtin = RunOn(Paper("line", c, {"plant.type=mujoco", "time.duration=6"}));
    std::vector<std::string> renamed = sets;
    renamed.insert(renamed.end(), {"plant.type=mujoco", "time.duration=6"});
    ExpectSameRows(builtin, RunOn(Paper("line", c, renamed)));
    renamed.push_back("plant.names.reference_site=\"\"");
    ExpectSameRows(builtin, RunOn(Paper("line", c, renamed)));
  }
}

TEST_F(OwnRobot, EveryMissingItemIsListedWithItsKindAndName) {
  // A model without the built-in names: each part is reported, once, at its key.
  const std::string model = SourcePath("tests/models/own_names.xml");
  const auto ps = ProblemsOf("plant: {type: mujoco, model: " + model + "}\n");
  std::map<std::string, std::string> by_key;
  for (const auto& p : ps) by_key[p.key] += p.message;
  for (const auto& [key, fragment] :
       std::vector<std::pair<std::string, std::string>>{{"plant.names.base", "no body 'chassis'"},
                                                        {"plant.names.wheel_right", "no joint 'wheel_r'"},
                                                        {"plant.names.wheel_left", "no joint 'wheel_l'"},
                                                        {"plant.names.actuator_right", "no actuator 'tau_r'"},
                                                        {"plant.names.actuator_left", "no actuator 'tau_l'"},
                                                        {"plant.names.reference_site", "no site 'axle_mid'"}})
    EXPECT_NE(by_key[key].find(fragment), std::string::npos) << key << ": " << by_key[key];
  EXPECT_EQ(ps.size(), 6u) << ConfigError(ps).what();
  // the message names what the model has, to pick from
  EXPECT_NE(by_key["plant.names.wheel_right"].find("right_wheel_joint"), std::string::npos);
}

TEST_F(OwnRobot, TwoMissingItemsAndAMirroredAxisAreAllCaught) {
  // One model, three faults: no actuator tau_l, no site axle_mid, and the right wheel's hinge
  // axis mirrored (a positive torque would drive that wheel backwards).
  const std::string model = EditedBuiltin(
      "faults", {{R"(<motor name="tau_l")", R"(<motor name="left_drive")"},
                 {R"(<site name="axle_mid")", R"(<site name="middle")"},
                 {R"(<joint name="wheel_r" type="hinge" axis="0 1 0"/>)", R"(<joint name="wheel_r" type="hinge" axis="0 -1 0"/>)"}});
  try {
    MujocoPlant plant(Paper("line", {"plant.model=" + model}));
    FAIL() << "accepted";
  } catch (const ModelError& e) {
    std::map<std::string, std::string> by_key;
    for (const auto& p : e.problems()) by_key[p.key] += p.message;
    EXPECT_EQ(e.problems().size(), 3u) << e.what();
    EXPECT_NE(by_key["plant.names.actuator_left"].find("no actuator 'tau_l'"), std::string::npos) << e.what();
    EXPECT_NE(by_key["plant.names.reference_site"].find("no site 'axle_mid'"), std::string::npos) << e.what();
    EXPECT_NE(by_key["plant.names.wheel_right"].find("backwards"), std::string::npos) << e.what();
    EXPECT_NE(by_key["plant.names.wheel_right"].find("'wheel_r'"), std::string::npos) << e.what();
  }
  // mirrored axis and gear together drive forward: accepted, and the run equals the built-in's
  const std::string both = EditedBuiltin(
      "mirrored-both", {{R"(<joint name="wheel_r" type="hinge" axis="0 1 0"/>)", R"(<joint name="wheel_r" type="hinge" axis="0 -1 0"/>)"},
                        {R"(<motor name="tau_r" joint="wheel_r" gear="1")", R"(<motor name="tau_r" joint="wheel_r" gear="-1")"}});
  const RunResult a = RunOn(Paper("line", "hsmc", {"plant.type=mujoco", "time.duration=3"}));
  const RunResult b = RunOn(Paper("line", "hsmc", {"plant.type=mujoco", "time.duration=3", "plant.model=" + both}));
  ASSERT_TRUE(b.complete) << b.failure;
  const auto xa = a.Column("x"), xb = b.Column("x");
  EXPECT_NEAR(xb.back(), xa.back(), 1e-9);
}

TEST_F(OwnRobot, WrongKindsOfPartsAreNamed) {
  // a wheel hinge with a range, a position servo for a motor, a caster that is not a sphere
  // on the base: each a problem at its key, all at once
  const std::string model = EditedBuiltin(
      "kinds", {{R"(<joint name="wheel_l" type="hinge" axis="0 1 0"/>)", R"(<joint name="wheel_l" type="hinge" axis="0 1 0" range="-1 1"/>)"},
                {R"(<motor name="tau_r" joint="wheel_r" gear="1" ctrlrange="-3 3"/>)", R"(<position name="tau_r" joint="wheel_r" kp="10"/>)"},
                {R"(<geom name="caster" type="sphere" pos="0.25 0 -0.0725" size="0.025")",
                 R"(<geom name="caster" type="cylinder" pos="0.25 0 -0.0725" size="0.025 0.01")"}});
  const auto ps = ProblemsOf("plant: {type: mujoco, model: " + model + ", caster_rolling: 0.02}\n");
  std::map<std::string, std::string> by_key;
  for (const auto& p : ps) by_key[p.key] += p.message;
  EXPECT_EQ(ps.size(), 3u) << ConfigError(ps).what();
  EXPECT_NE(by_key["plant.names.wheel_left"].find("has a range"), std::string::npos) << by_key["plant.names.wheel_left"];
  EXPECT_NE(by_key["plant.names.actuator_right"].find("not a torque motor"), std::string::npos);
  EXPECT_NE(by_key["plant.caster_rolling"].find("a sphere fixed to the base"), std::string::npos);
}

// Totals by hand from the numbers in each file's bodies (mass, position, inertia), about the
// reference point, against what robot.from_model reads.
struct Expected {
  std::string config;
  double mass, inertia, radius, half_track, com_offset;
};

std::vector<Expected> HandTotals() {
  std::vector<Expected> e;
  {  // models/wmr3.xml: chassis 8.4 kg at x = 0.08, two 0.3 kg wheels at y = +-0.165
    const double Izz_w = 0.00075296875, Lw = 0.165;
    e.push_back({"pioneer3dx-line", 9.0, 0.2283990625 + 8.4 * 0.08 * 0.08 + 2 * (Izz_w + 0.3 * Lw * Lw), 0.0975, Lw,
                 8.4 * 0.08 / 9.0});
  }
  {  // turtlebot3_burger.xml; the reference point (0, 0, 0.023) from base_link
    const double mb = 0.82573504, ml = 0.114, mw = 2.8498940e-02, mc = 0.005;
    const double m = mb + ml + 2 * mw + mc;
    const double J = 2.0064271e-03 + mb * 0.032 * 0.032 + 1.72e-04 + ml * 0.032 * 0.032 +
                     2 * (1.1192413e-05 + mw * 0.08 * 0.08) + 7.2e-08 + mc * 0.081 * 0.081;
    e.push_back({"turtlebot3_burger-line", m, J, 0.033, 0.08, (mb * -0.032 + ml * -0.032 + mc * -0.081) / m});
  }
  {  // kobuki.xml: base on the axle, wheels at y = +-0.115, casters at x = 0.115 and -0.135
    const double m = 2.4 + 2 * 0.01 + 2 * 0.01;
    const double J = 0.0371712 + 2 * (3.4302e-06 + 0.01 * 0.115 * 0.115) + 1.156e-06 + 0.01 * 0.115 * 0.115 +
                     1.156e-06 + 0.01 * 0.135 * 0.135;
    e.push_back({"kobuki-line", m, J, 0.035, 0.115, (0.01 * 0.115 - 0.01 * 0.135) / m});
  }
  return e;
}

TEST_F(OwnRobot, ZooTotalsEqualAHandComputation) {
  for (const Expected& x : HandTotals()) {
    const Scenario s = LoadScenarioFile(SourcePath("configs/examples/robots/" + x.config + ".yaml"));
    EXPECT_TRUE(s.robot.from_model);
    EXPECT_NEAR(s.robot.mass, x.mass, 1e-9) << x.config;
    EXPECT_NEAR(s.robot.inertia, x.inertia, 1e-9) << x.config;
    EXPECT_NEAR(s.robot.wheel_radius, x.radius, 1e-9) << x.config;
    EXPECT_NEAR(s.robot.half_track, x.half_track, 1e-9) << x.config;
    EXPECT_NEAR(s.robot.com_offset, x.com_offset, 1e-9) << x.config;
    // and the MuJoCo plant's compiled model carries them unchanged
    Scenario m = s;
    m.plant.type = "mujoco";
    const ModelTotals t = MujocoPlant(m).Totals();
    EXPECT_NEAR(t.mass, x.mass, 1e-9) << x.config;
    EXPECT_NEAR(t.yaw_inertia, x.inertia, 1e-9) << x.config;
    EXPECT_NEAR(t.com_offset, x.com_offset, 1e-9) << x.config;
  }
}

TEST_F(OwnRobot, OwnNamesCylinderWheelsAndASwivelCasterRunEveryController) {
  // tests/models/own_names.xml through plant.names and robot.from_model, nothing else edited:
  // its totals by hand (the file's header), then every controller on both plants to the end.
  const std::string yaml =
      "plant:\n  model: " + SourcePath("tests/models/own_names.xml") +
      "\n  names: {base: base_link, wheel_right: right_wheel_joint, wheel_left: left_wheel_joint,"
      " actuator_right: right_motor, actuator_left: left_motor, reference_site: \"\"}\n"
      "robot: {from_model: true}\n";
  const std::string file = TempDir("own") + "/own.yaml";
  std::ofstream(file) << yaml;
  const Scenario s = LoadScenarioFile(file, {"time.duration=8"});
  const double m = 3.9 + 2 * 0.2 + 0.15 + 0.05;
  EXPECT_NEAR(s.robot.mass, m, 1e-9);
  EXPECT_NEAR(s.robot.inertia,
              0.04 + 3.9 * 0.01 + 2 * (0.00015 + 0.2 * 0.04) + 1e-5 + 0.15 * 0.09 + 5e-6 + 0.05 * 0.28 * 0.28, 1e-9);
  EXPECT_NEAR(s.robot.wheel_radius, 0.05, 1e-12);
  EXPECT_NEAR(s.robot.half_track, 0.2, 1e-12);
  EXPECT_NEAR(s.robot.com_offset, (3.9 * 0.1 + 0.15 * 0.3 + 0.05 * 0.28) / m, 1e-9);
  EveryControllerOnBothPlantsToTheEnd(s);
}

// The vertical force [N] the floor exerts on the robot through the contacts not on a driven
// wheel (the casters), from MuJoCo's contacts directly.
double OtherVerticalContactForce(const MujocoPlant& p) {
  const mjModel* m = p.model();
  const mjData* d = p.data();
  const int root = m->body_rootid[p.parts().base];
  const int wheels[2] = {m->jnt_bodyid[p.parts().wheel[0]], m->jnt_bodyid[p.parts().wheel[1]]};
  double fz = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    const bool robot1 = m->body_rootid[b1] == root, robot2 = m->body_rootid[b2] == root;
    if (robot1 == robot2 || b1 == wheels[0] || b1 == wheels[1] || b2 == wheels[0] || b2 == wheels[1]) continue;
    mjtNum local[6];
    mj_contactForce(m, d, i, local);
    // the force on geom2 along the frame's axes; on the robot: negated when the robot is geom1
    const double z = local[0] * c.frame[2] + local[1] * c.frame[5] + local[2] * c.frame[8];
    fz += robot2 ? z : -z;
  }
  return fz;
}

TEST_F(OwnRobot, WheelContactForcesFindTheWheelsThroughTheNameMap) {
  // At rest on its floor after 0.5 s, the driven wheels and the casters carry the robot's
  // weight; the wheels found as plant.names finds them (models whose wheel geoms are not named
  // wheel_r and wheel_l once read 0 N). Tolerance 1e-6 of the weight: at rest the only other
  // vertical force is m times the residual vertical acceleration of the settled contacts
  // (measured 1e-11 of the weight on these four models); a wheel missed is 25 % to 35 % of it.
  const std::string own = "plant:\n  model: " + SourcePath("tests/models/own_names.xml") +
                          "\n  names: {base: base_link, wheel_right: right_wheel_joint, wheel_left: left_wheel_joint,"
                          " actuator_right: right_motor, actuator_left: left_motor, reference_site: \"\"}\n"
                          "robot: {from_model: true}\n";
  const std::vector<Scenario> robots = {
      LoadScenarioFile(SourcePath("configs/examples/robots/kobuki-line.yaml"), {"plant.type=mujoco"}),
      LoadScenarioFile(SourcePath("configs/examples/robots/turtlebot3_burger-line.yaml"), {"plant.type=mujoco"}),
      ParseScenario(own, "own.yaml", {"plant.type=mujoco"}), Paper("line", {"plant.type=mujoco"})};
  for (const Scenario& s : robots) {
    SCOPED_TRACE(s.plant.model.empty() ? "models/scene.xml" : s.plant.model);
    MujocoPlant p(s);
    for (int k = 0; k < 500; ++k) p.Step({0, 0}, {0, 0, 0}, s.time.physics_step);
    ASSERT_TRUE(p.Failure().empty()) << p.Failure();
    const auto f = p.WheelContactForces();
    const double weight = -s.robot.mass * p.model()->opt.gravity[2];
    EXPECT_NEAR(f[0][2] + f[1][2] + OtherVerticalContactForce(p), weight, 1e-6 * weight);
    for (const auto& wheel : f) {
      EXPECT_GT(wheel[2], 0.1 * weight);  // each wheel carries a real share, not a stray contact
      EXPECT_LT(std::hypot(wheel[0], wheel[1]), 1e-6 * weight);  // at rest: no traction
    }
  }
  // the built-in robot (9 kg): what the lookup by the geom names wheel_r and wheel_l read
  MujocoPlant p(Paper("line"));
  for (int k = 0; k < 300; ++k) p.Step({0, 0}, {0, 0, 0}, 1e-3);
  EXPECT_NEAR(p.WheelContactForces()[0][2], 30.963, 1e-3);
  EXPECT_NEAR(p.WheelContactForces()[1][2], 30.963, 1e-3);
}

TEST_F(OwnRobot, FromModelPrintsTheModelsValuesAndReadsThemBack) {
  const std::string yaml = "plant: {type: mujoco}\nrobot: {from_model: true}\n";
  const Scenario s = ParseScenario(yaml, "test.yaml");
  EXPECT_NEAR(s.robot.com_offset, 8.4 * 0.08 / 9.0, 1e-12);  // the built-in model's
  const std::string printed = EmitScenario(s);
  EXPECT_NE(printed.find("com_offset: 0.0746666"), std::string::npos) << printed;
  const Scenario back = ParseScenario(printed, "resolved.yaml");  // the resolved file reruns
  EXPECT_EQ(back.robot.com_offset, s.robot.com_offset);
  EXPECT_EQ(back.robot.inertia, s.robot.inertia);
  // a robot key that disagrees with the model is an error at its line, naming both values
  const auto ps = ProblemsOf("plant: {type: mujoco}\nrobot:\n  from_model: true\n  mass: 12\n");
  ASSERT_EQ(ps.size(), 1u) << ConfigError(ps).what();
  EXPECT_EQ(ps[0].key, "robot.mass");
  EXPECT_EQ(ps[0].line, 4);
  EXPECT_NE(ps[0].message.find("the model's 9"), std::string::npos) << ps[0].message;
  // the analytic plant reads the model too: from_model does not need plant.type mujoco
  EXPECT_NEAR(ParseScenario("robot: {from_model: true}\n", "test.yaml").robot.com_offset, s.robot.com_offset, 0);
}

TEST_F(OwnRobot, ACentreOfMassBesideTheAxlesForwardAxisIsRefusedNotDropped) {
  // both driven wheels on one side of the chassis (y = 0.035 and 0.365, the reference point their
  // midpoint y = 0.2): the centre of mass (y = 0.3 kg x 0.4 m / 9 kg) lies 0.187 m to the right of
  // the forward axis, a term the
  // analytic model does not have; robot.from_model once dropped it without a word
  const std::string model = EditedBuiltin(
      "one-side", {{R"(<body name="wheel_r" pos="0 -0.165 0">)", R"(<body name="wheel_r" pos="0 0.035 0">)"},
                   {R"(<body name="wheel_l" pos="0 0.165 0">)", R"(<body name="wheel_l" pos="0 0.365 0">)"}});
  const auto ps = ProblemsOf("plant: {type: mujoco, model: " + model + ", names: {reference_site: ''}}\n"
                             "robot: {from_model: true}\n");
  ASSERT_EQ(ps.size(), 1u) << ConfigError(ps).what();
  EXPECT_EQ(ps[0].key, "robot.from_model");
  EXPECT_NE(ps[0].message.find("lies 0.187 m to the right of the axle midpoint's forward axis"), std::string::npos)
      << ps[0].message;
  // every robot of the zoo keeps its centre on the axis
  for (const char* r : {"kobuki", "pioneer3dx", "turtlebot3_burger"})
    EXPECT_NO_THROW(LoadScenarioFile(SourcePath(std::string("configs/examples/robots/") + r + "-line.yaml"))) << r;
}

TEST_F(OwnRobot, AKerbBesideAWheelIsNotATiltedFloor) {
  // a level floor with a 2 cm kerb 5 mm behind the wheels: the wheels touch the kerb's edge too,
  // at about 41 degrees; the floor under each wheel is its most level contact, and it is level
  const std::string dir = TempDir("kerb");
  std::ofstream(dir + "/wmr3.xml") << ReadText(SourcePath("models/wmr3.xml"));
  std::ofstream(dir + "/kerb.xml") << R"(<mujoco model="kerb"><include file="wmr3.xml"/><worldbody>
    <geom name="floor" type="plane" size="20 20 0.1"/>
    <geom name="kerb" type="box" pos="-0.118 0 0.01" size="0.05 0.5 0.01"/></worldbody></mujoco>)";
  const auto ps = ProblemsOf("plant: {type: mujoco, model: " + dir + "/kerb.xml}\n");
  EXPECT_TRUE(ps.empty()) << ConfigError(ps).what();
}

TEST_F(OwnRobot, MeshWheelsTakeTheirRadiusFromTheVertices) {
  // the built-in model with 32-gon prism wheels (vertices at radius 0.0975 m): the radius is
  // the farthest vertex from the axis (vertices are floats: 1e-7)
  std::string verts;
  for (int k = 0; k < 32; ++k)
    for (double y : {-0.02, 0.02}) {
      const double a = 2 * kPi * k / 32;
      std::ostringstream v;
      v.precision(17);
      v << 0.0975 * std::cos(a) << " " << y << " " << 0.0975 * std::sin(a) << " ";
      verts += v.str();
    }
  const std::string model = EditedBuiltin(
      "mesh", {{R"(<geom name="wheel_r" type="sphere" size="0.0975")", R"(<geom name="wheel_r" type="mesh" mesh="tyre")"},
               {R"(<geom name="wheel_l" type="sphere" size="0.0975")", R"(<geom name="wheel_l" type="mesh" mesh="tyre")"},
               {"<worldbody>", "<asset><mesh name=\"tyre\" vertex=\"" + verts + "\"/></asset>\n  <worldbody>"}});
  const RobotParams r = RobotFromModel(Paper("line", {"plant.model=" + model}));
  EXPECT_NEAR(r.wheel_radius, 0.0975, 1e-7);
  const RunResult run =
      RunOn(Paper("line", "hsmc", {"plant.type=mujoco", "time.duration=3", "plant.model=" + model, "robot.from_model=true"}));
  EXPECT_TRUE(run.complete) << run.failure;
}

TEST_F(OwnRobot, ALaterMuJoCosFeatureIsNamedAsSuch) {
  const std::string model = EditedBuiltin("later", {{R"(<body name="chassis" pos="0 0 0.0975">)",
                                                     R"(<body name="chassis" pos="0 0 0.0975" gravcomp="1">)"}});
  const auto ps = ProblemsOf("plant: {type: mujoco, model: " + model + "}\n");
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].key, "plant.model");
  EXPECT_NE(ps[0].message.find("gravcomp"), std::string::npos) << ps[0].message;
  EXPECT_NE(ps[0].message.find("a feature of a later MuJoCo"), std::string::npos) << ps[0].message;
  EXPECT_NE(ps[0].message.find(mj_versionString()), std::string::npos) << ps[0].message;
}

TEST_F(OwnRobot, TheOffsetModelFollowsMuJoCoWhereThePapersDoesNot) {
  // Open loop on the built-in model: 2 s of straight drive, then 2 s of drive while turning.
  // MuJoCo's yaw rate falls far below eq. (5)'s (models/README.md: the m d v omega coupling);
  // the analytic plant with the model's offset (robot.from_model) follows it within the 5 % of
  // the effects both analytic models neglect (wheel spin inertia 3 %, creep).
  const Scenario s = Paper("line", {"disturbances=[]", "robot.from_model=true"});
  ASSERT_GT(s.robot.com_offset, 0.07);
  MujocoPlant mj(s);
  auto offset = MakeAnalyticPlant(s);
  Scenario paper = s;
  paper.robot.com_offset = 0;
  auto eq5 = MakeAnalyticPlant(paper);
  for (int k = 0; k < 4000; ++k) {
    const WheelTorques tau = k < 2000 ? WheelTorques{0.1, 0.1} : WheelTorques{0.15, 0.05};
    for (Plant* p : {static_cast<Plant*>(&mj), offset.get(), eq5.get()}) p->Step(tau, {0, 0, 0}, 1e-3);
  }
  ASSERT_TRUE(mj.Failure().empty()) << mj.Failure();
  const double w = mj.Measure().thetadot;
  EXPECT_NEAR(offset->Measure().thetadot, w, 0.05 * w);
  EXPECT_GT(eq5->Measure().thetadot, 1.4 * w);
}

TEST_F(OwnRobot, CompareSplitsTheGapWhenTheRobotHasAnOffset) {
  // the Pioneer of the zoo has d = 0.0747 m: compare adds the paper's model (analytic-d0) and
  // gap-offset.csv gives both gaps; the offset model's is gap.csv's analytic gap, the same pair
  CompareOptions o;
  o.configs = {SourcePath("configs/examples/robots/pioneer3dx-line.yaml")};
  o.controllers = {"hsmc", "kanayama"};
  o.sets = {"time.duration=3"};
  o.out = TempDir("offset-compare") + "/out";
  const CompareResult r = RunCompare(o);
  EXPECT_EQ(r.runs.size(), 6u);
  const std::string csv = ReadText(o.out + "/gap-offset.csv"), gap = ReadText(o.out + "/gap.csv");
  std::vector<std::vector<std::string>> rows, gaps;
  for (auto* t : {&csv, &gap}) {
    std::stringstream in(*t);
    for (std::string line; std::getline(in, line);) {
      std::vector<std::string> cells;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
      (t == &csv ? rows : gaps).push_back(cells);
    }
  }
  ASSERT_EQ(rows.size(), 3u) << csv;
  ASSERT_EQ(gaps.size(), 3u) << gap;
  for (int i = 1; i <= 2; ++i) {
    EXPECT_EQ(rows[i][1], gaps[i][1]);                   // controller
    EXPECT_NEAR(std::stod(rows[i][2]), 8.4 * 0.08 / 9.0, 1e-12);  // d
    for (int a = 0; a < 3; ++a) EXPECT_EQ(rows[i][6 + a], gaps[i][2 + a]) << csv << gap;
  }
  EXPECT_TRUE(std::filesystem::is_directory(o.out + "/pioneer3dx-line/analytic-d0/hsmc"));
  // without an offset nothing is added
  o.configs = {PaperPath("line")};
  o.out += "-paper";
  EXPECT_EQ(RunCompare(o).runs.size(), 4u);
  EXPECT_FALSE(std::filesystem::exists(o.out + "/gap-offset.md"));
}

TEST_F(OwnRobot, CylinderWheelsScrubInTurns) {
  // The TurtleBot3 of the zoo turning in place from rest, 0.5 s at u2 = 0.01 N m (a yaw torque
  // L u2 / r = 0.024 N m): with its sphere contacts it follows the offset model within 15 %
  // (its wheels' spin inertia and armature add 10 % to J); with the URDF's cylinders as contact
  // geoms (two points 18 mm apart per wheel) the scrub, about friction x load x width = 0.055 N m,
  // holds it below a tenth of that (models/README.md, "Wheel shapes in turns").
  const std::string dir = TempDir("cylinders");
  std::string xml = ReadText(SourcePath("models/robots/turtlebot3_burger.xml"));
  for (const char* side : {"right", "left"})
    xml = Edit(xml, {{std::string("<geom name=\"contact_") + side + "\" type=\"sphere\" size=\"0.033\" rgba=\"0 0 0 0\" group=\"3\"/>", ""},
                     {std::string("<geom name=\"tyre_") + side + "\" class=\"visual\" type=\"cylinder\"",
                      std::string("<geom name=\"tyre_") + side + "\" type=\"cylinder\""}});
  std::ofstream(dir + "/turtlebot3_burger.xml") << xml;
  std::ofstream(dir + "/floor.xml") << ReadText(SourcePath("models/robots/floor.xml"));
  auto yaw_rate = [](const std::string& model) {
    const Scenario s = LoadScenarioFile(SourcePath("configs/examples/robots/turtlebot3_burger-line.yaml"),
                                        {"plant.model=" + model, "plant.type=mujoco", "disturbances=[]"});
    MujocoPlant mj(s);
    auto an = MakeAnalyticPlant(s);
    for (int k = 0; k < 500; ++k) {
      mj.Step({0.005, -0.005}, {0, 0, 0}, 1e-3);
      an->Step({0.005, -0.005}, {0, 0, 0}, 1e-3);
    }
    EXPECT_EQ(mj.Failure(), "");
    return std::make_pair(mj.Measure().thetadot, an->Measure().thetadot);
  };
  const auto [spheres, model] = yaw_rate(SourcePath("models/robots/turtlebot3_burger.xml"));
  EXPECT_GT(model, 2.0);  // [rad/s] the analytic turn this is about
  EXPECT_NEAR(spheres, model, 0.15 * model);
  EXPECT_LT(yaw_rate(dir + "/turtlebot3_burger.xml").first, 0.1 * model);
}

// The zoo: every robot, both scenarios, every controller, both plants, to the end.
class Zoo : public FailOnMujocoWarning<testing::TestWithParam<std::tuple<std::string, std::string>>> {};

TEST_P(Zoo, RunsEveryControllerOnBothPlants) {
  const auto& [robot, scenario] = GetParam();
  const Scenario s = LoadScenarioFile(SourcePath("configs/examples/robots/" + robot + "-" + scenario + ".yaml"));
  EveryControllerOnBothPlantsToTheEnd(s);
}

INSTANTIATE_TEST_SUITE_P(Robots, Zoo,
                         testing::Combine(testing::Values("pioneer3dx", "turtlebot3_burger", "kobuki"),
                                          testing::Values("line", "sine")),
                         [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

}  // namespace
}  // namespace wmr
