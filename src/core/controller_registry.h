// The list of controllers: a plain function, as MJPC's task list. Adding a controller means
// one entry here and one params section in ControllersSpec.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "controller.h"
#include "scenario.h"

namespace wmr {

std::vector<std::string> ControllerNames();
// Builds scenario.controller with its gains and the nominal robot. Throws std::invalid_argument
// naming the valid controllers when the name is unknown.
std::unique_ptr<Controller> MakeController(const Scenario& s);

}  // namespace wmr
