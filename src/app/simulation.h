// The simulation in one call: the plant and the controller the scenario names, built and run.
// Everything that runs a scenario (the CLI, compare, sweep, bench, the tests) goes through here.
#pragma once

#include "runner.h"
#include "scenario.h"

namespace wmr {

// Throws std::invalid_argument for an unknown plant or controller, ModelError for a MuJoCo model
// the scenario cannot use. The log goes to `sink` when given (see Simulate).
RunResult RunScenario(const Scenario& s, StepListener* listener = nullptr, RowSink* sink = nullptr);

}  // namespace wmr
