// Scenario files: parsing with validation (every problem reported at once, each naming file,
// line and key), `--set key=value` overrides, and emission of the fully resolved scenario
// (which parses back to an identical struct: doubles are written in shortest round-trip form).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "scenario.h"

namespace wmr {

struct Problem {
  std::string file;  // path, or "--set KEY=VALUE" for an override
  int line = 0;      // 1-based; 0 when the key is not in the file
  std::string key;   // dotted path, e.g. time.control_period
  std::string message;
  std::string ToString() const;
};

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<Problem> problems);
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  std::vector<Problem> problems_;
};

// Each override is "dotted.key=yaml value"; list items by index (disturbances.0.start=5).
Scenario ParseScenario(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides = {});
Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides = {});
std::string EmitScenario(const Scenario& s);

}  // namespace wmr
