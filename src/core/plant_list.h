// The plants, one list (as controllers/list.h is for the controllers): each with what it is, what
// it needs and the keys that apply to it. The scenario reader, the app (MakePlant), the CLI, the
// Python module and `wmr list` ask it instead of spelling plant names out.
#pragma once

#include <string>
#include <vector>

namespace wmr {

inline constexpr const char* kAnalyticPlant = "analytic";
inline constexpr const char* kMujocoPlant = "mujoco";

struct PlantEntry {
  const char* name;
  const char* summary;
  bool contact;  // contact physics from a model file: plant.model, videos, the viewer, contact forces
  std::vector<std::string> keys;  // the plant.* and robot.* keys that apply to it
};

// In display order (tables, figures, `wmr list`).
const std::vector<PlantEntry>& PlantList();
// The entry of `name`, or nullptr.
const PlantEntry* FindPlant(const std::string& name);
std::vector<std::string> PlantNames();
// "analytic, mujoco": the valid names, for messages.
std::string PlantNamesText();
// True when `name` is a listed contact plant (videos, the viewer and plant.model need one).
bool IsContactPlant(const std::string& name);

}  // namespace wmr
