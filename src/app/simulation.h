// The simulation in one call: the plant and the controller the scenario names, built and run.
// compare, sweep and bench run through it; Simulate (runner.h) is for a caller that brings its
// own plant or controller object: `wmr run` (its plant is built first, to check the model before
// the output is staged), the video (the recorder renders that very plant), Python controllers.
#pragma once

#include <functional>
#include <string>

#include "runner.h"
#include "scenario.h"

namespace wmr {

// Throws ExternalError when the plant or the controller cannot be built (ModelError for a MuJoCo
// model the scenario cannot use or cannot open, the input otherwise) and when memory runs out:
// neither is the run's outcome. What the loop itself throws (a controller's exception, a MuJoCo
// error while stepping) passes through. The log goes to `sink` when given (see Simulate).
RunResult RunScenario(const Scenario& s, StepListener* listener = nullptr, RowSink* sink = nullptr);

// How sweep and compare treat an ExternalError: the attempt is made again up to `retries` times,
// after waits of `first_wait` seconds doubling each time (by default 0.25 + 0.5 + 1 + 2 + 4 =
// 7.75 s in all, long enough for a file an editor or `git checkout` rewrites to be back); then,
// or at once on a stop request (RequestStop), the last error is thrown. Other exceptions pass.
// Each retry is said on stderr, the attempt named by `what`.
inline constexpr int kExternalRetries = 5;
inline constexpr double kFirstRetryWait = 0.25;  // [s]
void WithRetries(const std::string& what, const std::function<void()>& attempt, int retries = kExternalRetries,
                 double first_wait = kFirstRetryWait);

}  // namespace wmr
