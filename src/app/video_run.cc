#include "video_run.h"

#include <stdexcept>

#include "controller_registry.h"
#include "plant_list.h"
#include "mujoco_plant.h"
#include "video.h"

namespace wmr {

RunResult RunWithVideo(const Scenario& s, const std::string& video_path, bool progress, RowSink* sink) {
  auto controller = MakeController(s);
  std::unique_ptr<Controller> ghost = s.video.ghost ? MakeController(s) : nullptr;
  return RunWithVideo(s, *controller, ghost.get(), video_path, progress, sink);
}

RunResult RunWithVideo(const Scenario& s, Controller& controller, Controller* ghost_controller,
                       const std::string& video_path, bool progress, RowSink* sink) {
  if (s.plant.type != wmr::kMujocoPlant) throw std::invalid_argument("a video needs the mujoco plant (--plant mujoco)");
  GhostTrack ghost;
  if (s.video.ghost && ghost_controller) {
    Scenario a = s;
    a.plant.type = wmr::kAnalyticPlant;
    auto plant = MakeAnalyticPlant(a);
    ghost = GhostTrack::From(Simulate(a, *plant, *ghost_controller));
  }
  // the recorder renders this very plant: built here, not by RunScenario
  MujocoPlant plant(s);
  VideoRecorder recorder(s, plant, video_path, std::move(ghost), progress);
  RunResult r = Simulate(s, plant, controller, &recorder, sink);
  if (StopRequested()) return r;  // interrupted: the recorder's destructor abandons the file
  recorder.Finish();
  return r;
}

}  // namespace wmr
