// A wheel driven beyond its traction on a level floor: it slides, as a real one does, and stays
// on the floor (mujoco_plant.h, sliding wheels); and a run that ends says what happened. In
// app_tests: the zoo's scenarios read their robot from the model (robot.from_model).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "controller_registry.h"
#include "mujoco_plant.h"
#include "mujoco_support.h"
#include "plants.h"
#include "runner.h"
#include "scenario_yaml.h"
#include "test_support.h"

namespace wmr {
namespace {

using namespace test;

class WheelContact : public MujocoTest {};

struct Hold {
  double both_on = 0;     // share of steps with both driven wheels on the floor
  double speed = 0;       // [m/s] at the end, signed along the heading
  double peak_load = 0;   // [N] largest normal force on a driven wheel
  bool sliding = false;   // a wheel slid at the end
  std::string failure;
};

// The robot at rest on its floor for 0.2 s, then `tau` on both wheels for 1 s.
Hold HoldTorque(const Scenario& s, double tau) {
  wmr::MujocoPlant p(s);
  const double dt = s.time.physics_step;
  for (long k = 0; k < std::lround(0.2 / dt); ++k) p.Step({0, 0}, {0, 0, 0}, dt);
  Hold h;
  const long n = std::lround(1.0 / dt);
  long on = 0;
  for (long k = 0; k < n && p.Failure().empty(); ++k) {
    p.Step({tau, tau}, {0, 0, 0}, dt);
    const auto f = p.WheelContactForces();
    on += f[0][2] > 0 && f[1][2] > 0;
    h.peak_load = std::max({h.peak_load, f[0][2], f[1][2]});
  }
  const State x = p.Measure();
  h.both_on = double(on) / n;
  h.speed = x.xdot * std::cos(x.theta) + x.ydot * std::sin(x.theta);
  h.sliding = p.Sliding(0) || p.Sliding(1);
  h.failure = p.Failure();
  return h;
}

TEST_F(WheelContact, FullReverseTorqueAtRestKeepsTheWheelsOnTheFloor) {
  // 3 N m a wheel is above the rear wheels' traction once braking moves load to the caster
  // (31 N at rest, about 19 N while decelerating: mu N r = 1.9 N m), so the wheels spin up and
  // slide. A real robot this size cannot lift its rear wheels (that needs 17.6 m/s^2 of
  // deceleration): before the sliding model MuJoCo's convex contact bounced the spinning wheels
  // off the floor in 93 % of the steps, with 1000 N peaks. The robot decelerates at what the
  // rear wheels' kinetic friction gives, mu x rear load / m = 38.8 N / 9 kg = 4.3 m/s^2 (10 %:
  // the load transfer is the soft contacts').
  for (const double step : {1e-3, 2.5e-4}) {
    SCOPED_TRACE(step);
    const Scenario s = Paper("line", {"disturbances=[]", "time.physics_step=" + std::to_string(step),
                                      "time.control_period=" + std::to_string(step),
                                      "time.log_period=" + std::to_string(step)});
    const Hold h = HoldTorque(s, -s.robot.torque_limit);
    EXPECT_TRUE(h.failure.empty()) << h.failure;
    EXPECT_GE(h.both_on, 0.99);
    EXPECT_TRUE(h.sliding);
    EXPECT_LT(h.peak_load, 2 * 31.0);  // no impacts: at most the static load and the transfer
    EXPECT_NEAR(h.speed, -4.3, 0.43);
  }
}

TEST_F(WheelContact, BelowTractionTheWheelsRollAsBefore) {
  // -2.2 N m holds (traction 2.2 N m at the decelerating load): no wheel slides.
  const Scenario s = Paper("line", {"disturbances=[]"});
  const Hold h = HoldTorque(s, -2.2);
  EXPECT_TRUE(h.failure.empty()) << h.failure;
  EXPECT_EQ(h.both_on, 1.0);
  EXPECT_FALSE(h.sliding);
}

TEST_F(WheelContact, TheZooUnderFullReverseTorqueKeepsItsWheelsOnTheFloorOrTipsForward) {
  // The Pioneer and the Kobuki hold their wheels on the floor. The TurtleBot3 Burger has its
  // caster behind the axle and nothing in front: backing off at its torque limit (0.1 N m a
  // wheel, the traction of its static load) it accelerates at about 6 m/s^2, beyond the
  // g x 0.030 m / 0.080 m = 3.7 m/s^2 at which its centre of mass (3.0 cm behind the axle, 8 cm
  // up) lets the caster lift: it pitches forward over its wheels, as the real robot would,
  // and is reported tipped over, its wheels on the floor until then.
  for (const char* robot : {"pioneer3dx", "kobuki", "turtlebot3_burger"}) {
    SCOPED_TRACE(robot);
    const Scenario s = LoadScenarioFile(SourcePath(std::string("configs/examples/robots/") + robot + "-line.yaml"),
                                        {"plant.type=mujoco", "disturbances=[]"});
    wmr::MujocoPlant p(s);
    const double dt = s.time.physics_step, tau = -s.robot.torque_limit;
    long steps = 0, on = 0;
    for (; steps < std::lround(1.0 / dt) && p.Failure().empty(); ++steps) {
      p.Step({tau, tau}, {0, 0, 0}, dt);
      const auto f = p.WheelContactForces();
      on += f[0][2] > 0 && f[1][2] > 0;
    }
    EXPECT_GE(double(on) / steps, 0.99);
    if (std::string(robot) == "turtlebot3_burger") {
      EXPECT_EQ(p.FailureKind(), FailureReason::kTipOver) << p.Failure();
    } else {
      EXPECT_TRUE(p.Failure().empty()) << p.Failure();
    }
  }
}

TEST_F(WheelContact, ARobotThatFlipsOverTippedOver) {
  // 30 N m a wheel forward: the reaction on the chassis (60 N m) far outweighs what holds its
  // nose down (6.6 N m), so it rears up and over its axle. Its wheels may still touch: tip_over.
  const Scenario s = Paper("line", {"disturbances=[]", "robot.torque_limit=30"});
  wmr::MujocoPlant p(s);
  for (int k = 0; k < 2000 && p.Failure().empty(); ++k) p.Step({30, 30}, {0, 0, 0}, 1e-3);
  EXPECT_EQ(p.FailureKind(), FailureReason::kTipOver) << p.Failure();
  EXPECT_NE(p.Failure().find("tipped over"), std::string::npos) << p.Failure();
  EXPECT_NE(p.Failure().find("limits.max_tilt"), std::string::npos) << p.Failure();
}

TEST_F(WheelContact, SlipBeyondItsBoundForItsTimeIsWheelSlip) {
  // Off by default: the slide above completes. With a bound, the same run fails after the time.
  const Scenario s = Paper("line", {"disturbances=[]", "limits.max_wheel_slip=1", "limits.wheel_slip_time=0.3"});
  const Hold h = HoldTorque(s, -s.robot.torque_limit);
  EXPECT_NE(h.failure.find("limits.max_wheel_slip"), std::string::npos) << h.failure;
  wmr::MujocoPlant p(s);
  for (int k = 0; k < 1500 && p.Failure().empty(); ++k) p.Step({-3, -3}, {0, 0, 0}, 1e-3);
  EXPECT_EQ(p.FailureKind(), FailureReason::kWheelSlip) << p.Failure();
}

TEST_F(WheelContact, TheRunCarriesThePlantsReason) {
  // the runner takes the plant's reason with its text
  const Scenario s = Paper("line", {"controller=hsmc", "disturbances=[]", "limits.max_wheel_slip=0.001",
                                    "limits.wheel_slip_time=0"});
  wmr::MujocoPlant p(s);
  auto c = MakeController(s);
  const RunResult r = Simulate(s, p, *c);
  ASSERT_FALSE(r.complete);
  EXPECT_EQ(r.reason, FailureReason::kWheelSlip) << r.failure;
  EXPECT_STREQ(FailureReasonName(r.reason), "wheel_slip");
}

// A nose-dive is not a flight. Kanayama's first-protocol gains on waypoints-loop drive both wheels
// backwards at full torque while they slide; the chassis, pitched back 13 degrees, swings down
// at 4.8 rad/s, lands on its caster and rocks the driven wheels 2 mm off the floor for 0.1 s.
// The caster is on the floor throughout: that is a tip-over, named so, never "left the floor".
TEST_F(WheelContact, RockingOntoTheCasterIsATipOverNotAFlight) {
  const Scenario s = LoadScenarioFile(SourcePath("configs/suites/test/waypoints-loop.yaml"),
                                      {"plant.type=mujoco", "controller=kanayama", "time.duration=1.5"},
                                      {SourcePath("configs/tuning/benchmark.yaml")});
  wmr::MujocoPlant p(s);
  auto c = MakeController(s);
  const RunResult r = Simulate(s, p, *c);
  ASSERT_FALSE(r.complete);
  EXPECT_EQ(r.reason, FailureReason::kTipOver) << r.failure;
  EXPECT_NE(r.failure.find("pitched onto its caster"), std::string::npos) << r.failure;
}

}  // namespace
}  // namespace wmr
