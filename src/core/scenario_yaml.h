// Scenario files: parsing with validation (every problem reported at once, each naming file,
// line and key), `--set key=value` overrides, and emission of the fully resolved scenario
// (which parses back to an identical struct: doubles are written in shortest round-trip form).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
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

// Limits on what the loaders accept (configs/README.md, "Input rules and limits").
constexpr std::size_t kMaxConfigBytes = 10u << 20;  // a scenario or sweep file: 10 MB
constexpr std::size_t kMaxYamlNodes = 100000;       // nodes after alias expansion
constexpr double kMaxPhysicsSteps = 1e9;            // time.duration / time.physics_step
constexpr double kMaxLogRows = 1e7;                 // time.duration / time.log_period (rows in memory)

// The text of a scenario or sweep file: a regular file of at most kMaxConfigBytes (a
// directory, a device or a FIFO is refused before it is read). Throws ConfigError.
std::string ReadConfigFile(const std::string& path);

// Each override is "dotted.key=yaml value"; list items by index (disturbances.0.start=5).
// `overlays`: YAML files merged over the scenario, in order, before the overrides: mappings
// merge key by key, scalars and lists replace; a problem in what an overlay supplied names the
// overlay's file and line.
// A relative plant.model is resolved against the folder of the file that gives it (the current
// folder when it comes from an override) and stored absolute.
Scenario ParseScenario(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides = {},
                       const std::vector<std::string>& overlays = {});
Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides = {},
                          const std::vector<std::string>& overlays = {});
std::string EmitScenario(const Scenario& s);

// A check of the MuJoCo model against the scenario, registered by the app layer (core does not
// link MuJoCo). ParseScenario calls it when plant.type is mujoco or robot.from_model is true,
// once everything else is valid; each (key, message) becomes a Problem at that key's line. With
// robot.from_model it also returns the robot the model gives, which ParseScenario copies into
// the scenario (a robot key the file sets must agree with it).
struct ModelFacts {
  std::vector<std::pair<std::string, std::string>> problems;
  bool derived = false;  // robot holds the model's mass, inertia, wheel_radius, half_track, com_offset
  RobotParams robot;
};
using ModelCheck = ModelFacts (*)(const Scenario&);
void SetModelCheck(ModelCheck check);

}  // namespace wmr
