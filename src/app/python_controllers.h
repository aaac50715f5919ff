// How the Python module names the controllers written in Python: a run of one records it as
// the scenario's controller "python:MODULE:CLASS" (the class's module and qualified name), so
// that its saved scenario.yaml names what ran. Only Python can run it: the CLI and
// MakeController refuse it, naming the class. This file registers the scheme with the core
// (controller_registry.h), which otherwise knows nothing of Python.
#pragma once

#include <string>
#include <utility>

namespace wmr {

inline constexpr const char* kPythonControllerPrefix = "python:";
bool IsPythonController(const std::string& controller);
// Empty when `controller` is a well-formed "python:MODULE:CLASS", else what is wrong with it.
std::string PythonControllerProblem(const std::string& controller);
// "the Python controller CLASS (module MODULE)".
std::string DescribePythonController(const std::string& controller);
// (MODULE, CLASS) of a well-formed name: metrics.json's "python_controller".
std::pair<std::string, std::string> PythonControllerClass(const std::string& controller);

}  // namespace wmr
