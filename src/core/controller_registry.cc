#include "controller_registry.h"

#include <stdexcept>

#include "abhsmc.h"
#include "ahftsmc.h"
#include "hfsmac.h"
#include "hsmc.h"

namespace wmr {

namespace {
struct Entry {
  const char* name;
  std::unique_ptr<Controller> (*make)(const Scenario&);
};

const std::vector<Entry>& Entries() {
  static const std::vector<Entry> entries = {
      {"hsmc", [](const Scenario& s) -> std::unique_ptr<Controller> {
         return std::make_unique<Hsmc>(s.controllers.hsmc, s.robot);
       }},
      {"ahftsmc", [](const Scenario& s) -> std::unique_ptr<Controller> {
         return std::make_unique<Ahftsmc>(s.controllers.ahftsmc, s.robot);
       }},
      {"hfsmac", [](const Scenario& s) -> std::unique_ptr<Controller> {
         return std::make_unique<Hfsmac>(s.controllers.hfsmac, s.robot);
       }},
      {"abhsmc", [](const Scenario& s) -> std::unique_ptr<Controller> {
         return std::make_unique<Abhsmc>(s.controllers.abhsmc, s.robot);
       }},
  };
  return entries;
}
}  // namespace

std::vector<std::string> ControllerNames() {
  std::vector<std::string> names;
  for (const auto& e : Entries()) names.push_back(e.name);
  return names;
}

std::unique_ptr<Controller> MakeController(const Scenario& s) {
  for (const auto& e : Entries())
    if (s.controller == e.name) return e.make(s);
  std::string valid;
  for (const auto& n : ControllerNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown controller '" + s.controller + "' (valid: " + valid + ")");
}

}  // namespace wmr
