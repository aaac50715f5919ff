#include "simulation.h"

#include <chrono>
#include <cstdio>
#include <new>
#include <thread>

#include "controller_registry.h"
#include "plants.h"

namespace wmr {

RunResult RunScenario(const Scenario& s, StepListener* listener, RowSink* sink) {
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Controller> controller;
  try {
    plant = MakePlant(s);
    controller = MakeController(s);
  } catch (const ExternalError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw ExternalError(ExternalError::Cause::kEnvironment, "out of memory building the run");
  } catch (const std::exception& e) {
    throw ExternalError(ExternalError::Cause::kInput, e.what());
  }
  try {
    return Simulate(s, *plant, *controller, listener, sink);
  } catch (const std::bad_alloc&) {
    throw ExternalError(ExternalError::Cause::kEnvironment, "out of memory during the run");
  }
}

void WithRetries(const std::string& what, const std::function<void()>& attempt, int retries, double first_wait) {
  double wait = first_wait;
  for (int retry = 0;; ++retry, wait *= 2) {
    try {
      attempt();
      return;
    } catch (const ExternalError& e) {
      if (StopRequested() || retries == 0) throw;
      if (retry == retries)
        throw ExternalError(e.cause(), std::string(e.what()) + " (tried " + std::to_string(retries + 1) + " times)");
      std::fprintf(stderr, "wmr: %s: %s; trying again in %g s\n", what.c_str(), e.what(), wait);
    }
    // in slices, so that Ctrl-C ends the wait at once
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait);
    while (std::chrono::steady_clock::now() < until && !StopRequested())
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace wmr
