#include "simulation.h"

#include "controller_registry.h"
#include "plants.h"

namespace wmr {

RunResult RunScenario(const Scenario& s, StepListener* listener, RowSink* sink) {
  auto plant = MakePlant(s);
  auto controller = MakeController(s);
  return Simulate(s, *plant, *controller, listener, sink);
}

}  // namespace wmr
