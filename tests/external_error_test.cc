// What a run cannot help is not its outcome: a MuJoCo model that cannot be opened or compiled
// reaches the caller as an ExternalError with its cause (RunScenario), while a diverging
// controller is a RunResult that failed; WithRetries tries an ExternalError again, a bounded
// number of times, and stops at once on a stop request.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mujoco_support.h"
#include "simulation.h"
#include "test_support.h"

namespace wmr {
namespace {

using namespace test;  // Paper, SourcePath, TempDir, MujocoTest

class ExternalErrors : public MujocoTest {};

// A short scenario on the MuJoCo plant, validated against the built-in model.
Scenario OnMujoco() { return Paper("sine", {"plant.type=mujoco", "time.duration=0.1"}); }

TEST_F(ExternalErrors, AModelThatCannotBeOpenedIsTheEnvironments) {
  const std::string dir = TempDir("external");
  Scenario s = OnMujoco();
  s.plant.model = dir + "/gone.xml";  // as if moved away after validation
  try {
    RunScenario(s);
    FAIL() << "a missing model file ran";
  } catch (const ExternalError& e) {
    EXPECT_EQ(e.cause(), ExternalError::Cause::kEnvironment) << e.what();
    EXPECT_NE(std::string(e.what()).find("gone.xml"), std::string::npos) << e.what();
  }
}

TEST_F(ExternalErrors, AModelThatDoesNotCompileIsTheInputs) {
  const std::string dir = TempDir("external");
  std::ofstream(dir + "/half.xml") << "<mujoco><worldbody>";  // as an editor leaves it mid-write
  Scenario s = OnMujoco();
  s.plant.model = dir + "/half.xml";
  try {
    RunScenario(s);
    FAIL() << "a truncated model ran";
  } catch (const ExternalError& e) {
    EXPECT_EQ(e.cause(), ExternalError::Cause::kInput) << e.what();
  }
}

TEST_F(ExternalErrors, ADivergingControllerIsAResult) {
  // a position limit the robot crosses at once: the loop's own failure, returned, not thrown
  const Scenario s = Paper("sine", {"time.duration=2", "limits.max_position_error=1e-9", "initial.x=0.5"});
  const RunResult r = RunScenario(s);
  EXPECT_FALSE(r.complete);
  EXPECT_NE(r.failure.find("limits.max_position_error"), std::string::npos) << r.failure;
}

TEST(WithRetries, TriesAgainThenSucceeds) {
  int calls = 0;
  WithRetries(
      "a test", [&] {
        if (++calls < 3) throw ExternalError(ExternalError::Cause::kEnvironment, "not yet");
      },
      5, 1e-4);
  EXPECT_EQ(calls, 3);
}

TEST(WithRetries, GivesUpAfterTheStatedNumberOfRetries) {
  int calls = 0;
  auto never = [&] {
    ++calls;
    throw ExternalError(ExternalError::Cause::kInput, "never");
  };
  EXPECT_THROW(WithRetries("a test", never, 3, 1e-4), ExternalError);
  EXPECT_EQ(calls, 4);
  calls = 0;
  RequestStop(15);
  EXPECT_THROW(WithRetries("a test", never), ExternalError);
  ClearStop();
  EXPECT_EQ(calls, 1) << "a stop request ends the retries at once";
}

TEST(WithRetries, OtherErrorsAreNotRetried) {
  int calls = 0;
  EXPECT_THROW(WithRetries("a test", [&] {
                 ++calls;
                 throw std::runtime_error("a controller's own exception");
               }),
               std::runtime_error);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace wmr
