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

// A controller outside the list that another layer runs (the Python module's) is named
// "PREFIX..." by that layer, which registers the scheme: the core then validates, records and
// refuses such names without knowing the layer (src/app/python_controllers.h registers "python:").
struct OutsideScheme {
  std::string prefix;                                // e.g. "python:"
  std::string (*problem)(const std::string& name);   // empty when the name is well-formed
  std::string (*describe)(const std::string& name);  // for messages: what it names
  std::string runner;                                // who runs it ("Python")
  std::string how;                                   // and how (refusals, scenario.yaml's header)
};
void RegisterOutsideScheme(const OutsideScheme& scheme);
// The scheme `controller` belongs to, or nullptr (a listed name, or an unknown one).
const OutsideScheme* OutsideSchemeOf(const std::string& controller);

// What `wmr list` prints of a controller: its metadata and every key of its section.
struct ControllerInfo {
  std::string name, label, color, summary;
  std::vector<std::string> tuned;  // keys tools/tune.py searches
  std::vector<KeyInfo> keys;       // below controllers.NAME, with the defaults
};
std::vector<ControllerInfo> ControllerInfos();

}  // namespace wmr
