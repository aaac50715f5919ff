// The closed loop: column contract, divergence stop, determinism.
#include "runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "controller_registry.h"
#include "failure.h"
#include "metrics.h"
#include "scenario_yaml.h"
#include "test_support.h"

namespace wmr {
namespace {

using namespace test;  // Paper, RunAnalytic

TEST(Runner, LogsEveryLogPeriodWithBaseColumnsFirst) {
  const Scenario s = Paper("line", {"time.duration=2"});
  const RunResult r = RunAnalytic(s);
  ASSERT_TRUE(r.complete) << r.failure;
  for (std::size_t i = 0; i < BaseColumns().size(); ++i) EXPECT_EQ(r.columns[i], BaseColumns()[i]);
  EXPECT_EQ(r.RowCount(), 201u);  // t = 0, 0.01, ..., 2.0
  const auto t = r.Column("t");
  EXPECT_DOUBLE_EQ(t.back(), 2.0);
  EXPECT_EQ(r.metrics.steps, 2000);
  for (double v : r.rows) ASSERT_TRUE(std::isfinite(v));
}

// A controller whose Log gives more values than names once it runs: the run stops, named, and
// nothing is written past its columns.
class OverLogging final : public Controller {
 public:
  std::string Name() const override { return "overlogging"; }
  Inputs Compute(const ControlContext&) override {
    ++calls_;
    return {0, 0};
  }
  bool UsesObserver() const override { return false; }
  void Log(LogWriter& w) const override {
    w("a", 1.0);
    if (calls_ > 10) w("b", 2.0);
  }

 private:
  int calls_ = 0;
};

TEST(Runner, AControllerLoggingOtherThanItsColumnsStopsTheRun) {
  const Scenario s = Paper("line", {"time.duration=1"});
  auto plant = MakeAnalyticPlant(s);
  OverLogging c;
  const RunResult r = Simulate(s, *plant, c);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.failure, "controller overlogging logged 2 values for its 1 columns");
  EXPECT_EQ(r.rows.size() % r.columns.size(), 0u);
  for (std::size_t i = 0; i < r.RowCount(); ++i) EXPECT_EQ(r.rows[i * r.columns.size() + BaseColumns().size()], 1.0);
}

TEST(Runner, TorquesRespectTheLimit) {
  const Scenario s = Paper("sine", {"robot.torque_limit=0.2", "time.duration=3"});
  const RunResult r = RunAnalytic(s);
  for (const char* c : {"tau_r", "tau_l"})
    for (double v : r.Column(c)) ASSERT_LE(std::abs(v), 0.2);
  EXPECT_GT(r.metrics.saturation_fraction, 0.0);
}

TEST(Runner, StopsAtTheFirstOutOfBoundsState) {
  // The line scenario starts with a 0.08 m lateral transient; a 1 cm bound must stop it.
  const Scenario s = Paper("line", {"limits.max_position_error=0.01"});
  const RunResult r = RunAnalytic(s);
  EXPECT_FALSE(r.complete);
  EXPECT_NE(r.failure.find("position error"), std::string::npos) << r.failure;
  EXPECT_GT(r.failure_time, 0.0);
  EXPECT_LT(r.failure_time, 2.0);
  EXPECT_NEAR(r.Column("t").back(), r.failure_time - 0.01, 0.0100001);  // rows stop there
}

TEST(Runner, LostTrackOnlyAfterTheSettlingAllowance) {
  // The line starts 0.08 m off the path: any bound fails it at once, but lost_track_error
  // applies from the primary index's start (5 s) only, and 0 leaves it off.
  const Scenario s = Paper("line", {"limits.lost_track_error=1e-9", "time.duration=8"});
  const RunResult r = RunAnalytic(s);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.reason, FailureReason::kLostTrack);
  EXPECT_NE(r.failure.find("limits.lost_track_error"), std::string::npos) << r.failure;
  EXPECT_NEAR(r.failure_time, kPrimaryIndex.from, 1e-9);
  EXPECT_EQ(ClassifyFailureText(r.failure), FailureReason::kLostTrack);
  EXPECT_TRUE(RunAnalytic(Paper("line", {"limits.lost_track_error=0", "time.duration=8"})).complete);
  // a robot far off after the allowance: 0.5 m fails it, the code's default does not
  const std::vector<std::string> weak = {"robot.torque_limit=0.02", "time.duration=12"};
  std::vector<std::string> bounded = weak;
  bounded.push_back("limits.lost_track_error=0.5");
  EXPECT_TRUE(RunAnalytic(Paper("sine", weak)).complete);
  const RunResult f = RunAnalytic(Paper("sine", bounded));
  EXPECT_EQ(f.reason, FailureReason::kLostTrack) << f.failure;
  EXPECT_GE(f.failure_time, kPrimaryIndex.from);
}

TEST(Runner, SameScenarioSameBits) {
  const Scenario s = Paper("sine", {"time.duration=5"});
  const RunResult a = RunAnalytic(s), b = RunAnalytic(s);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(0, std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(double)));
}

}  // namespace
}  // namespace wmr
