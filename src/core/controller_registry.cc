#include "controller_registry.h"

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

namespace {
std::vector<OutsideScheme>& Schemes() {  // filled at static initialisation by the layers that register
  static std::vector<OutsideScheme> schemes;
  return schemes;
}
}  // namespace

void RegisterOutsideScheme(const OutsideScheme& scheme) { Schemes().push_back(scheme); }

const OutsideScheme* OutsideSchemeOf(const std::string& controller) {
  for (const auto& s : Schemes())
    if (controller.rfind(s.prefix, 0) == 0) return &s;
  return nullptr;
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
  if (const OutsideScheme* o = OutsideSchemeOf(s.controller))
    throw std::invalid_argument("the scenario's controller is " + o->describe(s.controller) + ", which only " +
                                o->runner + " can run (" + o->how + "); choose a listed controller to run it here "
                                "(valid: " + valid + ")");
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
