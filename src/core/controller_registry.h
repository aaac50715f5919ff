// The registry of controllers, built from the one list in controllers/list.h.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "controller.h"
#include "describe.h"
#include "scenario.h"

namespace wmr {

// Names in list order (the display order of tables and figures).
std::vector<std::string> ControllerNames();
// Builds scenario.controller with its gains and the nominal robot. Throws std::invalid_argument
// naming the valid controllers when the name is unknown.
std::unique_ptr<Controller> MakeController(const Scenario& s);

// What `wmr list` prints of a controller: its metadata and every key of its section.
struct ControllerInfo {
  std::string name, label, color, summary;
  std::vector<std::string> tuned;  // keys tools/tune.py searches
  std::vector<KeyInfo> keys;       // below controllers.NAME, with the defaults
};
std::vector<ControllerInfo> ControllerInfos();

}  // namespace wmr
