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
// naming the valid controllers when the name is unknown or a Python controller's.
std::unique_ptr<Controller> MakeController(const Scenario& s);

// A run of a controller written in Python records it as the scenario's controller
// "python:MODULE:CLASS" (the class's module and qualified name), so that its saved scenario.yaml
// names what ran; only Python can run it (MakeController and the CLI refuse it, naming the class).
inline constexpr const char* kPythonControllerPrefix = "python:";
bool IsPythonController(const std::string& controller);
// Empty when `controller` is a well-formed "python:MODULE:CLASS", else what is wrong with it.
std::string PythonControllerProblem(const std::string& controller);
// "the Python controller CLASS (module MODULE)".
std::string DescribePythonController(const std::string& controller);

// What `wmr list` prints of a controller: its metadata and every key of its section.
struct ControllerInfo {
  std::string name, label, color, summary;
  std::vector<std::string> tuned;  // keys tools/tune.py searches
  std::vector<KeyInfo> keys;       // below controllers.NAME, with the defaults
};
std::vector<ControllerInfo> ControllerInfos();

}  // namespace wmr
