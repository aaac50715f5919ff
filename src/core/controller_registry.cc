#include "controller_registry.h"

#include <cctype>
#include <stdexcept>
#include <type_traits>

#include "list.h"

namespace wmr {

ControllersSpec::ControllersSpec() : p_(std::make_unique<AllControllerParams>()) {}
ControllersSpec::ControllersSpec(const ControllersSpec& o)
    : p_(o.p_ ? std::make_unique<AllControllerParams>(*o.p_) : nullptr) {}
ControllersSpec::ControllersSpec(ControllersSpec&& o) noexcept = default;
ControllersSpec& ControllersSpec::operator=(const ControllersSpec& o) {
  if (this != &o) p_ = o.p_ ? std::make_unique<AllControllerParams>(*o.p_) : nullptr;
  return *this;
}
ControllersSpec& ControllersSpec::operator=(ControllersSpec&& o) noexcept = default;
ControllersSpec::~ControllersSpec() = default;

std::vector<std::string> ControllerNames() {
  std::vector<std::string> names;
  ForEachController([&](auto* tag) { names.push_back(std::remove_pointer_t<decltype(tag)>::kName); });
  return names;
}

bool IsPythonController(const std::string& controller) {
  return controller.rfind(kPythonControllerPrefix, 0) == 0;
}

std::string PythonControllerProblem(const std::string& controller) {
  const std::string ref = controller.substr(std::char_traits<char>::length(kPythonControllerPrefix));
  const std::size_t colon = ref.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == ref.size() || ref.size() > 256)
    return "a Python controller is recorded as python:MODULE:CLASS, got '" + controller + "'";
  for (const char ch : ref)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '.' && ch != '<' && ch != '>' && ch != ':')
      return "a Python controller is recorded as python:MODULE:CLASS (letters, digits, _ . < >), got '" + controller + "'";
  return {};
}

std::string DescribePythonController(const std::string& controller) {
  const std::string ref = controller.substr(std::char_traits<char>::length(kPythonControllerPrefix));
  const std::size_t colon = ref.find(':');
  if (colon == std::string::npos) return "the Python controller " + ref;
  return "the Python controller " + ref.substr(colon + 1) + " (module " + ref.substr(0, colon) + ")";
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
  if (IsPythonController(s.controller))
    throw std::invalid_argument("the scenario's controller is " + DescribePythonController(s.controller) +
                                ", which only Python can run (wmr.run(scenario, controller=...)); choose a listed "
                                "controller to run it here (valid: " + valid + ")");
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
