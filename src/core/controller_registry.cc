#include "controller_registry.h"

#include <stdexcept>
#include <type_traits>

namespace wmr {

std::vector<std::string> ControllerNames() {
  std::vector<std::string> names;
  ForEachController([&](auto* tag) { names.push_back(std::remove_pointer_t<decltype(tag)>::kName); });
  return names;
}

std::unique_ptr<Controller> MakeController(const Scenario& s) {
  std::unique_ptr<Controller> made;
  ForEachController([&](auto* tag) {
    using C = std::remove_pointer_t<decltype(tag)>;
    if (!made && s.controller == C::kName) made = std::make_unique<C>(s.controllers.Get<C>(), s.robot);
  });
  if (made) return made;
  std::string valid;
  for (const auto& n : ControllerNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown controller '" + s.controller + "' (valid: " + valid + ")");
}

std::vector<ControllerInfo> ControllerInfos() {
  std::vector<ControllerInfo> infos;
  ForEachController([&](auto* tag) {
    using C = std::remove_pointer_t<decltype(tag)>;
    ControllerInfo info{C::kName, C::kLabel, C::kColor, C::kSummary, {}, DescribeKeys(typename C::Params{})};
    for (const char* k : C::kTuned) info.tuned.push_back(k);
    infos.push_back(std::move(info));
  });
  return infos;
}

}  // namespace wmr
