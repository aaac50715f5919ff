// For tests that run MuJoCo: a fixture that fails the test on any MuJoCo warning.
//
// MuJoCo counts each warning in mjData::warning[i].number (i an mjtWarning) and, the first time
// a kind of warning occurs in an mjData, passes its text to the process-wide hook
// mju_user_warning. The fixture puts its own hook there for the test (SetUp) and puts the
// previous one back (TearDown); every warning is recorded and handed on to the previous hook,
// the plant's, so MujocoPlant::Failure() still names it. TearDown fails the test
// (ADD_FAILURE) with the text of each warning the test did not declare with ExpectWarning.
//
// MujocoPlant installs its handlers once per process, in its first constructor, over whatever
// is there: SetUp builds one plant first, so that the fixture's hook is installed over the
// plant's and not the other way round.
#pragma once

#include <mujoco/mujoco.h>
#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "mujoco_plant.h"
#include "scenario.h"

namespace wmr::test {

// The warnings MuJoCo raised while installed, on any thread.
class MujocoWarningLog {
 public:
  void Install() {
    static std::once_flag plant_handlers;  // see the file comment
    std::call_once(plant_handlers, [] { MujocoPlant plant{Scenario{}}; });
    std::lock_guard<std::mutex> lock(mutex_);
    previous_ = mju_user_warning;
    messages_.clear();
    mju_user_warning = Hook;
  }
  // The warnings recorded since Install; false if the hook was replaced meanwhile.
  bool Restore(std::vector<std::string>* messages) {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool intact = mju_user_warning == Hook;
    mju_user_warning = previous_;
    *messages = std::exchange(messages_, {});
    return intact;
  }
  static MujocoWarningLog& Instance() {
    static MujocoWarningLog log;
    return log;
  }

 private:
  static void Hook(const char* msg) {
    MujocoWarningLog& log = Instance();
    void (*previous)(const char*) = nullptr;
    {
      std::lock_guard<std::mutex> lock(log.mutex_);
      log.messages_.emplace_back(msg);
      previous = log.previous_;
    }
    if (previous) previous(msg);
  }

  std::mutex mutex_;
  void (*previous_)(const char*) = nullptr;
  std::vector<std::string> messages_;
};

// Base: testing::Test, or testing::TestWithParam<T> for a parameterised suite.
template <class Base = ::testing::Test>
class FailOnMujocoWarning : public Base {
 protected:
  void SetUp() override { MujocoWarningLog::Instance().Install(); }
  void TearDown() override {
    std::vector<std::string> messages;
    if (!MujocoWarningLog::Instance().Restore(&messages))
      ADD_FAILURE() << "mju_user_warning was replaced during the test: warnings may have gone unseen";
    std::vector<bool> seen(expected_.size(), false);
    for (const std::string& m : messages) {
      bool expected = false;
      for (std::size_t i = 0; i < expected_.size(); ++i)
        if (m.find(expected_[i]) != std::string::npos) expected = seen[i] = true;
      if (!expected) ADD_FAILURE() << "MuJoCo warning: " << m;
    }
    for (std::size_t i = 0; i < expected_.size(); ++i)
      if (!seen[i]) ADD_FAILURE() << "no MuJoCo warning containing \"" << expected_[i] << "\"";
  }
  // The test raises this warning on purpose: one whose text contains `fragment` must come, and
  // does not fail the test; any other still does.
  void ExpectWarning(const std::string& fragment) { expected_.push_back(fragment); }

 private:
  std::vector<std::string> expected_;
};

using MujocoTest = FailOnMujocoWarning<>;

}  // namespace wmr::test
