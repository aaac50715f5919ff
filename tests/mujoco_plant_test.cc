// The MuJoCo plant against the analytic model and against itself.
#include "mujoco_plant.h"

#include <mujoco/mujoco.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

#include "analytic_plant.h"
#include "controller_registry.h"
#include "mj_memory.h"
#include "mujoco_support.h"
#include "runner.h"
#include "scenario_yaml.h"
#include "test_support.h"

namespace wmr {
namespace {

using namespace test;  // Paper, SourcePath, Speed, MujocoTest

// Every test fails on a MuJoCo warning it does not expect (mujoco_support.h).
class MujocoModel : public MujocoTest {};
class MujocoVsAnalytic : public MujocoTest {};

RunResult RunMujoco(const Scenario& s) {
  MujocoPlant p(s);
  auto c = MakeController(s);
  return Simulate(s, p, *c);
}

TEST_F(MujocoModel, TotalsEqualTheRobotParameters) {
  // The analytic model's m, J, r, L are the compiled model's, wheels included.
  const Scenario s = Paper("line");
  MujocoPlant p(s);
  const ModelTotals t = p.Totals();
  EXPECT_NEAR(t.mass, s.robot.mass, 1e-9);
  EXPECT_NEAR(t.yaw_inertia, s.robot.inertia, 1e-9);
  EXPECT_NEAR(t.wheel_radius, s.robot.wheel_radius, 1e-9);
  EXPECT_NEAR(t.half_track, s.robot.half_track, 1e-9);
}

TEST_F(MujocoModel, FileMatchesTheDefaultsWithoutAdjustment) {
  // models/wmr3.xml itself (not only the plant's adjusted copy) carries the default robot.
  char err[1000] = "";
  mjModel* m = mj_loadXML(SourcePath("models/scene.xml").c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);
  const int site = mj_name2id(m, mjOBJ_SITE, "axle_mid");
  double mass = 0, izz = 0;
  for (int b = 1; b < m->nbody; ++b) {
    const double* R = d->ximat + 9 * b;
    const double* I = m->body_inertia + 3 * b;
    const double dx = d->xipos[3 * b] - d->site_xpos[3 * site], dy = d->xipos[3 * b + 1] - d->site_xpos[3 * site + 1];
    izz += R[6] * R[6] * I[0] + R[7] * R[7] * I[1] + R[8] * R[8] * I[2] + m->body_mass[b] * (dx * dx + dy * dy);
    mass += m->body_mass[b];
  }
  const RobotParams def;
  EXPECT_NEAR(mass, def.mass, 1e-9);
  EXPECT_NEAR(izz, def.inertia, 1e-9);
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST_F(MujocoModel, UncertaintyScalesTheTotals) {
  const Scenario s = Paper("sine");  // +30 % mass and inertia
  MujocoPlant p(s);
  EXPECT_NEAR(p.Totals().mass, 1.3 * s.robot.mass, 1e-9);
  EXPECT_NEAR(p.Totals().yaw_inertia, 1.3 * s.robot.inertia, 1e-9);
  const Scenario s2 = Paper("line", {"uncertainty.mass_scale=0.8", "uncertainty.inertia_scale=1.2"});
  MujocoPlant p2(s2);
  EXPECT_NEAR(p2.Totals().mass, 0.8 * s.robot.mass, 1e-9);
  EXPECT_NEAR(p2.Totals().yaw_inertia, 1.2 * s.robot.inertia, 1e-9);
}

TEST_F(MujocoModel, GeometryMismatchIsAClearError) {
  try {
    MujocoPlant p(Paper("line", {"robot.wheel_radius=0.1"}));
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.wheel_radius"), std::string::npos) << e.what();
  }
  try {
    MujocoPlant p(Paper("line", {"plant.model=/nonexistent.xml"}));
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent.xml"), std::string::npos) << e.what();
  }
}

// Neglected by the analytic model (models/README.md): wheel spin inertia plus armature,
// 2 (I_s + a)/r^2 = 0.32 kg (3.6 % of the mass) in drive and 2 (I_s + a)(L/r)^2 = 0.0087 kg m^2
// (2.9 % of J) in yaw; contact creep (~0.1 %). 5 % covers them.
constexpr double kNeglected = 0.05;

// Open loop, same torques on both plants, no disturbance.
TEST_F(MujocoVsAnalytic, StraightDriveSpeedAgrees) {
  const Scenario s = Paper("line", {"disturbances=[]"});
  MujocoPlant mj(s);
  auto an = MakeAnalyticPlant(s);
  for (int k = 0; k < 2000; ++k) {
    mj.Step({0.1, 0.1}, {0, 0, 0}, 1e-3);
    an->Step({0.1, 0.1}, {0, 0, 0}, 1e-3);
  }
  ASSERT_TRUE(mj.Failure().empty()) << mj.Failure();
  EXPECT_NEAR(Speed(mj.Measure()), Speed(an->Measure()), kNeglected * Speed(an->Measure()));
  EXPECT_NEAR(mj.Measure().theta, 0.0, 1e-3);  // straight: no yaw
}

TEST_F(MujocoVsAnalytic, TurnInPlaceHeadingAgrees) {
  const Scenario s = Paper("line", {"disturbances=[]"});
  MujocoPlant mj(s);
  auto an = MakeAnalyticPlant(s);
  // 1 s, up to 1.1 rad/s: the centre-of-mass coupling below (m d omega^2 pulling the axle,
  // then m d v omega) stays under 1 % of the steer torque here
  for (int k = 0; k < 1000; ++k) {
    mj.Step({0.1, -0.1}, {0, 0, 0}, 1e-3);
    an->Step({0.1, -0.1}, {0, 0, 0}, 1e-3);
  }
  ASSERT_TRUE(mj.Failure().empty()) << mj.Failure();
  const State a = an->Measure(), b = mj.Measure();
  EXPECT_NEAR(b.theta, a.theta, kNeglected * a.theta);
  EXPECT_NEAR(b.thetadot, a.thetadot, kNeglected * a.thetadot);
  EXPECT_LT(std::hypot(b.x, b.y), 0.01);  // turning about the axle midpoint
}

TEST_F(MujocoVsAnalytic, DrivingWhileTurningFollowsTheCentreOfMassCoupling) {
  // Eq. (5) puts the centre of mass at the axle midpoint. The model's is ahead of it, which
  // adds the coupling of a differential-drive robot with offset centre of mass (Fierro and
  // Lewis 1997):  m_e v' = u1/r + (m d) omega^2,  J_e omega' = L u2/r - (m d) v omega
  // (m_e, J_e include the wheel spin inertia; m d is the mass moment about the axle). While
  // driving at 0.9 m/s the yaw coupling exceeds the steer torque, so MuJoCo's yaw rate falls
  // far below eq. (5)'s; it must follow the extended model within the 5 % of the neglected
  // effects.
  const Scenario s = Paper("line", {"disturbances=[]"});
  MujocoPlant mj(s);
  auto an = MakeAnalyticPlant(s);
  const RobotParams& p = s.robot;
  const double spin = 2 * (0.0014259375 + 0.0001);  // 2 (I_s + armature), models/wmr3.xml
  const double me = p.mass + spin / (p.wheel_radius * p.wheel_radius);
  const double Je = p.inertia + spin * p.half_track * p.half_track / (p.wheel_radius * p.wheel_radius);
  // mass moment about the axle from the compiled model, at its reference pose
  const mjModel* mm = mj.model();
  mjData* scratch = mj_makeData(mm);
  mj_kinematics(mm, scratch);
  double md = 0;
  for (int b = 1; b < mm->nbody; ++b) md += mm->body_mass[b] * scratch->xipos[3 * b];
  mj_deleteData(scratch);
  EXPECT_GT(md, 0.5);  // the coupling this test is about is there
  double v = 0, w = 0;
  const double dt = 1e-3;
  for (int k = 0; k < 4000; ++k) {
    const WheelTorques tau = k < 2000 ? WheelTorques{0.1, 0.1} : WheelTorques{0.15, 0.05};
    const Inputs u = FromWheels(tau);
    mj.Step(tau, {0, 0, 0}, dt);
    an->Step(tau, {0, 0, 0}, dt);
    const double dv = (u.u1 / p.wheel_radius + md * w * w) / me;
    const double dw = (p.half_track * u.u2 / p.wheel_radius - md * v * w) / Je;
    v += dt * dv;
    w += dt * dw;
  }
  ASSERT_TRUE(mj.Failure().empty()) << mj.Failure();
  const State b = mj.Measure();
  EXPECT_NEAR(b.thetadot, w, kNeglected * w);
  EXPECT_NEAR(Speed(b), v, kNeglected * v);
  EXPECT_LT(b.thetadot, 0.7 * an->Measure().thetadot);  // the gap to eq. (5) is real and large
}

TEST_F(MujocoVsAnalytic, WheelsResistTheLateralDisturbance) {
  // The line scenario's d = [1.2, -1.2] perpendicular to a robot heading pi/4: as_printed
  // slides sideways at d_lat t = 1.7 m/s^2 * 3 s; MuJoCo's wheels hold. 0.02 m/s bounds soft-
  // contact creep (about 1 mm/s seen) with margin.
  const double th = kPi / 4;
  const std::vector<std::string> sets = {"initial.theta=" + std::to_string(th), "initial.v=0.35",
                                         "disturbances.0.start=0", "disturbances.1.start=0",
                                         "plant.constraint=as_printed"};
  const Scenario s = Paper("line", sets);
  MujocoPlant mj(s);
  auto an = MakeAnalyticPlant(s);
  double worst_mj = 0, last_an = 0, out[6];
  for (int k = 0; k < 3000; ++k) {
    const Vec3 d{1.2, -1.2, 0};
    mj.Step({0, 0}, d, s.time.physics_step);
    an->Step({0, 0}, d, s.time.physics_step);
    mj.ExtraValues(d, out);
    worst_mj = std::max(worst_mj, std::abs(out[0]));
    an->ExtraValues(d, out);
    last_an = out[0];
  }
  EXPECT_LT(worst_mj, 0.02);
  EXPECT_GT(std::abs(last_an), 4.0);  // 1.7 * 3 = 5.1 m/s
}

TEST_F(MujocoVsAnalytic, DisturbanceAtTheReferencePointAddsNoYaw) {
  // The scenario's d acts at the axle midpoint, as in eq. (5): the FTDO then sees no yaw
  // disturbance on the line (d_theta = 0), within 0.3 rad/s^2 on average while d acts. At the
  // chassis' centre of mass (0.08 m ahead) the lateral force yaws the robot: several rad/s^2.
  auto mean_dhat_theta = [](const std::string& point) {
    Scenario s = Paper("line", {"plant.type=mujoco", "controller=ahftsmc", "time.duration=9.5",
                                "plant.disturbance_point=" + point});
    MujocoPlant plant(s);
    auto c = MakeController(s);
    const RunResult r = Simulate(s, plant, *c);
    EXPECT_TRUE(r.complete) << r.failure;
    const auto t = r.Column("t"), dh = r.Column("dhat_theta");
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= 6.0 && t[k] <= 9.5) sum += dh[k], ++n;
    EXPECT_GT(n, 300);
    return n ? sum / n : 0.0;
  };
  EXPECT_LT(std::abs(mean_dhat_theta("reference")), 0.3);
  EXPECT_LT(mean_dhat_theta("com"), -2.0);
}

class MujocoPaper : public FailOnMujocoWarning<testing::TestWithParam<std::tuple<std::string, std::string>>> {};

TEST_P(MujocoPaper, RunsToTheEndWithoutWarnings) {
  const auto& [scenario, controller] = GetParam();
  const RunResult r = RunMujoco(Paper(scenario, {"controller=" + controller}));
  EXPECT_TRUE(r.complete) << r.failure;
  EXPECT_EQ(r.metrics.steps, 20000);
  for (double v : r.rows) ASSERT_TRUE(std::isfinite(v));
}

INSTANTIATE_TEST_SUITE_P(All, MujocoPaper,
                         testing::Combine(testing::Values("line", "sine"), testing::ValuesIn(ControllerNames())),
                         [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

// The suite is named after the class it tests. Its fixture, MujocoPlant, lives in a namespace of
// its own, where the name means the fixture: the tests below say wmr::MujocoPlant for the plant.
namespace plant_suite {

class MujocoPlant : public MujocoTest {};

TEST_F(MujocoPlant, MoreMassLowersAcceleration) {
  // Constant drive torque from rest for 1 s: the speed (hence the acceleration) falls by 1/1.3
  // when every mass and inertia is scaled by 1.3. Wheel spin inertia scales with it, so the
  // ratio holds up to contact creep; 0.5 % tolerance.
  double v[2];
  const char* scales[2] = {"1.0", "1.3"};
  for (int i = 0; i < 2; ++i) {
    wmr::MujocoPlant p(Paper("line", {"disturbances=[]", std::string("uncertainty.mass_scale=") + scales[i],
                                      std::string("uncertainty.inertia_scale=") + scales[i]}));
    for (int k = 0; k < 1000; ++k) p.Step({0.5, 0.5}, {0, 0, 0}, 1e-3);
    v[i] = Speed(p.Measure());
  }
  EXPECT_NEAR(v[1] / v[0], 1 / 1.3, 0.005 / 1.3);
}

TEST_F(MujocoPlant, ParallelRunsEqualSerialRuns) {
  const Scenario a = Paper("sine", {"controller=ahftsmc", "time.duration=4"});
  const Scenario b = Paper("line", {"controller=hsmc", "time.duration=4"});
  const RunResult sa = RunMujoco(a), sb = RunMujoco(b);
  RunResult pa, pb;
  std::thread ta([&] { pa = RunMujoco(a); }), tb([&] { pb = RunMujoco(b); });
  ta.join();
  tb.join();
  ASSERT_EQ(sa.rows.size(), pa.rows.size());
  ASSERT_EQ(sb.rows.size(), pb.rows.size());
  EXPECT_EQ(0, std::memcmp(sa.rows.data(), pa.rows.data(), sa.rows.size() * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(sb.rows.data(), pb.rows.data(), sb.rows.size() * sizeof(double)));
}

TEST_F(MujocoPlant, AWarningEndsTheRunNamingTimeAndWarning) {
  // MuJoCo does not stop on a bad control: it zeroes it and sets d->warning. The plant must
  // turn that into a failure. The warning is this test's subject, so it is expected here.
  ExpectWarning("in CTRL");
  wmr::MujocoPlant p(Paper("line"));
  p.Step({0.1, 0.1}, {0, 0, 0}, 1e-3);
  EXPECT_TRUE(p.Failure().empty());
  p.Step({std::nan(""), 0.1}, {0, 0, 0}, 1e-3);
  EXPECT_NE(p.Failure().find("bad ctrl"), std::string::npos) << p.Failure();
  EXPECT_NE(p.Failure().find("t = 0.001"), std::string::npos) << p.Failure();
}

TEST_F(MujocoPlant, InstabilityEndsTheRunWithAMessage) {
  // A 50 ms step with huge gains and torque limit is far beyond what Euler with these
  // contacts tolerates: the run must stop (here at the divergence bound) and say why.
  const Scenario s = Paper("line", {"time.physics_step=0.05", "time.control_period=0.05", "time.log_period=0.05",
                                    "robot.torque_limit=1000", "controllers.hsmc.c1=200", "controllers.hsmc.c4=200",
                                    "controllers.hsmc.c7=200", "controllers.hsmc.k1_s2=200"});
  const RunResult r = RunMujoco(s);
  EXPECT_FALSE(r.complete);
  EXPECT_FALSE(r.failure.empty());
  EXPECT_GT(r.failure_time, 0.0);
}

}  // namespace plant_suite

// MuJoCo's memory: a freed large block is reused by the next of its size (its pages already
// present), small ones go to the heap, every block keeps MuJoCo's alignment, and the cache of
// waiting blocks stays bounded however many are freed.
TEST(MujocoMemory, LargeBlocksAreReusedAlignedAndTheCacheIsBounded) {
  ASSERT_TRUE(MujocoMemoryInstalled());
  const std::size_t big = 3 << 20;
  void* a = mju_malloc(big);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a) % 64, 0u);
  std::memset(a, 1, big);
  mju_free(a);
  const std::size_t waiting = CachedMujocoBytes();
  EXPECT_GE(waiting, big);
  void* b = mju_malloc(big);
  EXPECT_EQ(b, a);  // the same block again
  EXPECT_EQ(CachedMujocoBytes(), waiting - (big + 4096) / 4096 * 4096);  // the block and its header, in pages
  mju_free(b);
  void* small = mju_malloc(100);
  ASSERT_NE(small, nullptr);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(small) % 64, 0u);
  mju_free(small);
  std::vector<void*> many;
  for (int i = 0; i < 40; ++i) many.push_back(mju_malloc((2 << 20) + 4096 * i));  // 40 sizes, 120 MiB
  for (void* p : many) mju_free(p);
  EXPECT_LE(CachedMujocoBytes(), std::size_t{64} << 20);
  // a model and its data through it: a plant's whole life
  char err[1000] = "";
  mjModel* m = mj_loadXML(SourcePath("models/scene.xml").c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  for (int k = 0; k < 3; ++k) {
    mjData* d = mj_makeData(m);
    ASSERT_NE(d, nullptr);
    mj_step(m, d);
    mj_deleteData(d);
  }
  mj_deleteModel(m);
}

}  // namespace
}  // namespace wmr
