#include "python_controllers.h"

#include <cctype>

#include "controller_registry.h"

namespace wmr {

namespace {
std::string Ref(const std::string& controller) {
  return controller.substr(std::char_traits<char>::length(kPythonControllerPrefix));
}

// Registered from this unit, which every binary writing run directories links (output.cc uses it).
[[maybe_unused]] const bool kRegistered =
    (RegisterOutsideScheme({kPythonControllerPrefix, PythonControllerProblem, DescribePythonController, "Python",
                            "wmr.run(scenario, controller=...)"}),
     true);
}  // namespace

bool IsPythonController(const std::string& controller) { return controller.rfind(kPythonControllerPrefix, 0) == 0; }

std::string PythonControllerProblem(const std::string& controller) {
  const std::string ref = Ref(controller);
  const std::size_t colon = ref.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == ref.size() || ref.size() > 256)
    return "a Python controller is recorded as python:MODULE:CLASS, got '" + controller + "'";
  for (const char ch : ref)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '.' && ch != '<' && ch != '>' && ch != ':')
      return "a Python controller is recorded as python:MODULE:CLASS (letters, digits, _ . < >), got '" + controller + "'";
  return {};
}

std::string DescribePythonController(const std::string& controller) {
  const std::string ref = Ref(controller);
  const std::size_t colon = ref.find(':');
  if (colon == std::string::npos) return "the Python controller " + ref;
  return "the Python controller " + ref.substr(colon + 1) + " (module " + ref.substr(0, colon) + ")";
}

std::pair<std::string, std::string> PythonControllerClass(const std::string& controller) {
  const std::string ref = Ref(controller);
  const std::size_t colon = ref.find(':');
  return {ref.substr(0, colon), ref.substr(colon + 1)};
}

}  // namespace wmr
