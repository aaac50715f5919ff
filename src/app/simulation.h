// The simulation in one call: the plant and the controller the scenario names, built and run.
// compare, sweep and bench run through it; Simulate (runner.h) is for a caller that brings its
// own plant or controller object: `wmr run` (its plant is built first, to check the model before
// the output is staged), the video (the recorder renders that very plant), Python controllers.
#pragma once

#include "runner.h"
#include "scenario.h"

namespace wmr {

// Throws std::invalid_argument for an unknown plant or controller, ModelError for a MuJoCo model
// the scenario cannot use. The log goes to `sink` when given (see Simulate).
RunResult RunScenario(const Scenario& s, StepListener* listener = nullptr, RowSink* sink = nullptr);

}  // namespace wmr
