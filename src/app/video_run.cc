#include "video_run.h"

#include <stdexcept>

#include "controller_registry.h"
#include "mujoco_plant.h"
#include "simulation.h"
#include "video.h"

namespace wmr {

RunResult RunWithVideo(const Scenario& s, const std::string& video_path, bool progress, RowSink* sink) {
  if (s.plant.type != "mujoco") throw std::invalid_argument("a video needs the mujoco plant (--plant mujoco)");
  GhostTrack ghost;
  if (s.video.ghost) {
    Scenario a = s;
    a.plant.type = "analytic";
    ghost = GhostTrack::From(RunScenario(a));
  }
  // the recorder renders this very plant: built here, not by RunScenario
  MujocoPlant plant(s);
  auto controller = MakeController(s);
  VideoRecorder recorder(s, plant, video_path, std::move(ghost), progress);
  RunResult r = Simulate(s, plant, *controller, &recorder, sink);
  if (StopRequested()) return r;  // interrupted: the recorder's destructor abandons the file
  recorder.Finish();
  return r;
}

}  // namespace wmr
