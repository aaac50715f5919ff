// A MuJoCo run with its video: the analytic ghost run first (same scenario and controller),
// then the contact run with the recorder attached.
#pragma once

#include <string>

#include "runner.h"
#include "scenario.h"

namespace wmr {

// s.plant.type must be "mujoco". An interrupted run (RequestStop) writes no video. Throws ModelError (configuration), VideoError (rendering or
// encoding; the run's result is then lost with the video, so callers report exit 1).
// The log goes to `sink` when given (see Simulate).
RunResult RunWithVideo(const Scenario& s, const std::string& video_path, bool progress, RowSink* sink = nullptr);

}  // namespace wmr
