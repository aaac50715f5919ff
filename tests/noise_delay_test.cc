// Sensor noise, encoders and actuation (sensors.h, actuator.h) in the closed loop, and their
// validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "actuator.h"
#include "runner.h"
#include "sensors.h"
#include "stages.h"
#include "test_support.h"

namespace wmr {
namespace {

using namespace test;  // Paper, RunAnalytic, ProblemsOf

// Mean and standard deviation of a - b.
std::pair<double, double> Stats(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0, sq = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i] - b[i];
  const double mean = sum / a.size();
  for (std::size_t i = 0; i < a.size(); ++i) sq += (a[i] - b[i] - mean) * (a[i] - b[i] - mean);
  return {mean, std::sqrt(sq / (a.size() - 1))};
}

TEST(Noise, TheLoggedMeasurementHasTheConfiguredDeviation) {
  // one fresh measurement per logged row: 20000 samples, so the sample std is within about
  // 0.5 % (1 sigma) of the true one; 3 % is six sigma
  const Scenario s = Paper("sine", {"time.log_period=0.001", "sensors.position_std=0.01", "sensors.heading_std=0.02",
                                    "sensors.velocity_std=0.03", "sensors.yaw_rate_std=0.05"});
  const RunResult r = RunAnalytic(s);
  ASSERT_TRUE(r.complete) << r.failure;
  const struct {
    const char *meas, *truth;
    double std;
  } cases[] = {{"x_meas", "x", 0.01},    {"y_meas", "y", 0.01},    {"theta_meas", "theta", 0.02},
               {"vx_meas", "vx", 0.03},  {"vy_meas", "vy", 0.03},  {"omega_meas", "omega", 0.05}};
  for (const auto& c : cases) {
    const auto [mean, sd] = Stats(r.Column(c.meas), r.Column(c.truth));
    ASSERT_EQ(r.Column(c.meas).size(), 20001u) << c.meas;
    EXPECT_NEAR(sd, c.std, 0.03 * c.std) << c.meas;
    EXPECT_NEAR(mean, 0, 4 * c.std / std::sqrt(20000.0)) << c.meas;
  }
}

TEST(Noise, IsReproducibleAndFollowsItsSeed) {
  const std::vector<std::string> on = {"time.duration=3", "sensors.position_std=0.01", "sensors.yaw_rate_std=0.02"};
  auto with = [&](const char* extra) {
    auto sets = on;
    sets.push_back(extra);
    return RunAnalytic(Paper("line", sets));
  };
  const RunResult a = with("sensors.seed=7"), b = with("sensors.seed=7"), c = with("sensors.seed=8");
  EXPECT_EQ(a.rows, b.rows);  // bit for bit
  EXPECT_NE(a.Column("x_meas"), c.Column("x_meas"));
}

TEST(Noise, TheResolvedScenarioRerunsBitForBit) {
  const Scenario s = Paper("line", {"time.duration=2", "sensors.heading_std=0.01", "sensors.encoder_ticks=4096",
                                    "sensors.seed=99", "actuation.delay=0.003", "actuation.time_constant=0.02",
                                    "actuation.rate_limit=50"});
  const Scenario back = ParseScenario(EmitScenario(s), "scenario.yaml");
  EXPECT_EQ(back.sensors.seed, 99u);
  EXPECT_EQ(back.actuation.rate_limit, 50);
  EXPECT_EQ(RunAnalytic(s).rows, RunAnalytic(back).rows);
  EXPECT_TRUE(std::isinf(ParseScenario(EmitScenario(Paper("line")), "s.yaml").actuation.rate_limit));
}

TEST(Noise, TheControllerSeesTheMeasurementAndTheMetricsTheTruth) {
  const RunResult exact = RunAnalytic(Paper("line", {"time.duration=5"}));
  const RunResult noisy = RunAnalytic(Paper("line", {"time.duration=5", "sensors.position_std=0.02"}));
  ASSERT_TRUE(noisy.complete) << noisy.failure;
  EXPECT_NE(exact.Column("u1"), noisy.Column("u1"));
  // ex is x - xd on the true state, whatever was measured
  const auto x = noisy.Column("x"), xd = noisy.Column("xd"), ex = noisy.Column("ex"), xm = noisy.Column("x_meas");
  for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(ex[i], x[i] - xd[i]);
  EXPECT_NE(xm, x);
}

TEST(Noise, OffLeavesTheColumnsAsTheyWere) {
  const RunResult r = RunAnalytic(Paper("line", {"time.duration=1", "sensors.seed=5", "actuation.delay=0"}));
  for (const char* c : {"x_meas", "omega_meas", "tau_r_act"}) EXPECT_TRUE(r.Column(c).empty()) << c;
}

TEST(Stages, OnlyTheStagesTheScenarioTurnsOnRunInTheListsOrder) {
  const Scenario off = Paper("line", {});
  const Stages none = MakeStages(off, off.time.control_period, off.time.physics_step);
  EXPECT_TRUE(none.sensing.empty());
  EXPECT_TRUE(none.actuation.empty());
  const Scenario on = Paper("line", {"sensors.position_std=0.01", "actuation.delay=0.004"});
  const Stages both = MakeStages(on, on.time.control_period, on.time.physics_step);
  ASSERT_EQ(both.sensing.size(), 1u);
  ASSERT_EQ(both.actuation.size(), 1u);
  // the run's columns after the plant's are the stages', sensing first
  const RunResult r = RunAnalytic(Paper("line", {"time.duration=1", "sensors.position_std=0.01", "actuation.delay=0.004"}));
  std::vector<std::string> tail(r.columns.end() - 8, r.columns.end()), want = both.sensing[0]->Columns();
  want.insert(want.end(), both.actuation[0]->Columns().begin(), both.actuation[0]->Columns().end());
  EXPECT_EQ(tail, want);
  // every stage's columns are reserved
  const std::vector<std::string> all = StageColumns();
  for (const auto& c : want) EXPECT_NE(std::find(all.begin(), all.end(), c), all.end()) << c;
}

TEST(Encoders, SpeedsComeFromWholeTicksOverTheControlPeriod) {
  // 65536 ticks a revolution over 1 ms: a wheel rate resolution of 2 pi / 65536 / 0.001 s
  const Scenario s = Paper("line", {"time.duration=5", "time.log_period=0.001", "sensors.encoder_ticks=65536"});
  const RunResult r = RunAnalytic(s);
  ASSERT_TRUE(r.complete) << r.failure;
  const double step = 2 * M_PI / 65536 / 0.001, rad = s.robot.wheel_radius, L = s.robot.half_track;
  const auto vx = r.Column("vx_meas"), vy = r.Column("vy_meas"), w = r.Column("omega_meas"), th = r.Column("theta_meas");
  const auto tvx = r.Column("vx"), tvy = r.Column("vy");
  double worst = 0;
  for (std::size_t i = 1; i < vx.size(); ++i) {
    const double v = vx[i] * std::cos(th[i]) + vy[i] * std::sin(th[i]);
    // wheel rates from (v, omega) are whole multiples of the resolution
    const double wr = (v + L * w[i]) / rad / step, wl = (v - L * w[i]) / rad / step;
    ASSERT_NEAR(wr, std::round(wr), 1e-6) << i;
    ASSERT_NEAR(wl, std::round(wl), 1e-6) << i;
    worst = std::max(worst, std::hypot(vx[i] - tvx[i], vy[i] - tvy[i]));
  }
  // the speed is off by at most about one tick of both wheels (plus the rate change in a period)
  EXPECT_LT(worst, 1.1 * rad * step);
  EXPECT_GT(worst, 0.2 * rad * step);  // and quantised, not exact
}

TEST(Actuation, ADelayOfKStepsShiftsTheAppliedTorqueByExactlyKSteps) {
  for (const int k : {1, 7, 25}) {
    const Scenario s = Paper("sine", {"time.duration=3", "time.log_period=0.001",
                                      "actuation.delay=" + std::to_string(k * 0.001)});
    const RunResult r = RunAnalytic(s);
    ASSERT_TRUE(r.complete) << r.failure;
    const auto cmd_r = r.Column("tau_r"), act_r = r.Column("tau_r_act");
    const auto cmd_l = r.Column("tau_l"), act_l = r.Column("tau_l_act");
    ASSERT_EQ(cmd_r.size(), act_r.size());
    for (int i = 0; i < k; ++i) ASSERT_EQ(act_r[i], 0.0) << "k " << k << " row " << i;
    bool moved = false;
    for (std::size_t i = k; i < cmd_r.size(); ++i) {
      ASSERT_EQ(act_r[i], cmd_r[i - k]) << "k " << k << " row " << i;
      ASSERT_EQ(act_l[i], cmd_l[i - k]) << "k " << k << " row " << i;
      moved = moved || act_r[i] != cmd_r[i];
    }
    EXPECT_TRUE(moved) << "the command must change for the shift to be seen";
  }
}

// RMS of the observer's estimate over t >= t0, all three axes.
double DhatRms(const RunResult& r, double t0) {
  const auto t = r.Column("t"), x = r.Column("dhat_x"), y = r.Column("dhat_y"), th = r.Column("dhat_theta");
  double sq = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0) sq += x[i] * x[i] + y[i] * y[i] + th[i] * th[i], ++n;
  return std::sqrt(sq / n);
}

// observer.input applied (an oracle) feeds the FTDO the torque at the wheels. Without actuation
// that is the command, bit for bit. Under a delay, on the nominal model before any disturbance,
// the commanded input leaves the observer a phantom disturbance g (u(t - D) - u(t)) while the
// initial turn's torques change; the applied input does not.
TEST(Actuation, TheObserverFedTheAppliedTorqueLearnsNoPhantomDisturbanceUnderDelay) {
  const std::vector<std::string> base = {"time.duration=4", "time.log_period=0.001"};  // onset at 5 s
  auto run = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), base.begin(), base.end());
    const RunResult r = RunAnalytic(Paper("line", extra));
    EXPECT_TRUE(r.complete) << r.failure;
    return r;
  };
  EXPECT_EQ(run({}).rows, run({"observer.input=applied"}).rows);
  const RunResult cmd = run({"actuation.delay=0.02"}), app = run({"actuation.delay=0.02", "observer.input=applied"});
  const double phantom = DhatRms(cmd, 0.2), oracle = DhatRms(app, 0.2);
  EXPECT_GT(phantom, 20 * oracle) << "commanded " << phantom << ", applied " << oracle;
  EXPECT_EQ(ParseScenario(EmitScenario(Paper("line", {"observer.input=applied"})), "s.yaml").observer.input,
            FtdoInput::kApplied);
  const auto bad = ProblemsOf("observer: {input: torque}\n");
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_NE(bad[0].ToString().find("test.yaml:1: observer.input"), std::string::npos) << bad[0].ToString();
}

TEST(Actuation, MotorLagAndRateLimit) {
  ActuationSpec lag;
  lag.time_constant = 0.01;
  Actuator a(lag, 0.001);
  WheelTorques y;
  for (int i = 0; i < 10; ++i) y = a.Step({1.0, -2.0});
  EXPECT_NEAR(y.right, 1 - std::exp(-1.0), 1e-12);  // one time constant of a unit step
  EXPECT_NEAR(y.left, -2 * (1 - std::exp(-1.0)), 1e-12);
  ActuationSpec rate;
  rate.rate_limit = 100;  // N m/s: 0.1 N m per 1 ms step
  Actuator b(rate, 0.001);
  for (int i = 1; i <= 5; ++i) {
    y = b.Step({1.0, -0.25});
    EXPECT_NEAR(y.right, 0.1 * i, 1e-12);
    EXPECT_NEAR(y.left, std::max(-0.1 * i, -0.25), 1e-12);
  }
}

TEST(Actuation, BadValuesNameTheirKey) {
  const std::string base = "time: {physics_step: 0.001, control_period: 0.004}\n";
  auto one = [&](const std::string& yaml) {
    const auto p = ProblemsOf(base + yaml);
    return p.size() == 1 ? p[0].ToString() : "got " + std::to_string(p.size()) + " problems";
  };
  EXPECT_EQ(one("actuation: {delay: 0.0025}\n"),
            "test.yaml:2: actuation.delay: must be a whole number of physics steps (time.physics_step 0.001 s), got 0.0025 s");
  EXPECT_EQ(one("actuation: {time_constant: 0.0005}\n"),
            "test.yaml:2: actuation.time_constant: must be 0 (no lag) or at least time.physics_step (0.001 s), got 5e-04 s");
  EXPECT_EQ(one("sensors: {heading_std: -0.1}\n"), "test.yaml:2: sensors.heading_std: must be >= 0.0 and <= 3.141592653589793, got -0.1");
  EXPECT_EQ(one("actuation: {rate_limit: 0}\n"), "test.yaml:2: actuation.rate_limit: must be > 0.0, got 0");
  EXPECT_TRUE(ProblemsOf(base + "actuation: {delay: 0.003, time_constant: 0.001}\n").empty());
  // an override of the physics step is blamed for the delay it breaks
  const auto p = ProblemsOf(base + "actuation: {delay: 0.003}\n", {"time.physics_step=0.002"});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, "--set time.physics_step=0.002");
}

}  // namespace
}  // namespace wmr
