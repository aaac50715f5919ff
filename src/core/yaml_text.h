// The text layer under the scenario and sweep loaders (internal to them): checked text, plain
// decimal numbers, a YAML document bounded before it is expanded, duplicate keys, file checks.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <functional>
#include <string>

#include "regular_file.h"  // RegularFileProblem

namespace wmr {

// Strict UTF-8: no overlong forms, surrogates or code points above U+10FFFF.
bool ValidUtf8(const std::string& s);
// Why a string cannot go into JSON, CSV or a path (invalid UTF-8, NUL); empty when it can.
std::string TextProblem(const std::string& s);
// Why a scenario or sweep name cannot name an output directory; empty when it can.
std::string NameProblem(const std::string& n);
// Plain decimal digits (no octal 010, hex 0x1F, exponent or sign but an optional minus).
bool IsDecimal(const std::string& s, bool allow_minus);
// A float scalar with a leading zero before a digit (010), which YAML 1.1 reads as octal.
bool LeadingZero(const YAML::Node& n);
// A scalar as a double, refusing LeadingZero forms.
bool DecodeDouble(const YAML::Node& n, double& x);
// A count for a message: whole below 1e15, else in exponent form.
std::string FormatCount(double n);

// Thrown by LoadBounded: where the count passed kMaxYamlNodes, and whether aliases were involved.
struct TooManyNodes {
  int line;
  bool aliases;
  std::string Message() const;
};
// YAML::Load of the first document with its expansion bounded first. Throws
// YAML::ParserException or TooManyNodes.
YAML::Node LoadBounded(const std::string& text);

// Walks the loaded tree as a reader would and reports duplicate mapping keys (yaml-cpp keeps
// both). False when the walk passes kMaxYamlNodes (possible only after overrides edited a
// shared node). A null `report` only counts.
using Report = std::function<void(const std::string& path, const YAML::Mark& mark, const std::string& msg)>;
bool WalkTree(const YAML::Node& root, const std::string& root_path, const Report& report);

}  // namespace wmr
