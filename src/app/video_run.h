// A MuJoCo run with its video: the analytic ghost run first (same scenario and controller),
// then the contact run with the recorder attached.
#pragma once

#include <string>

#include "controller.h"
#include "runner.h"
#include "scenario.h"

namespace wmr {

// s.plant.type must be a contact plant (plant_list.h). An interrupted run (RequestStop) writes no video. Throws ModelError (configuration), VideoError (rendering or
// encoding; the run's result is then lost with the video, so callers report exit 1).
// The log goes to `sink` when given (see Simulate).
RunResult RunWithVideo(const Scenario& s, const std::string& video_path, bool progress, RowSink* sink = nullptr);

// The same with the caller's controllers (the Python module's): `controller` drives the contact
// run, `ghost` (a fresh controller of the same law, or null for no ghost) the analytic run.
RunResult RunWithVideo(const Scenario& s, Controller& controller, Controller* ghost, const std::string& video_path,
                       bool progress, RowSink* sink = nullptr);

}  // namespace wmr
