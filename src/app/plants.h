// The plants of plant_list.h as objects: MakePlant builds each listed one; `wmr list`'s view of them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "plant.h"
#include "plant_list.h"
#include "scenario.h"

namespace wmr {

// What `wmr list` prints of a plant: the plant.* keys that apply to it.
struct PlantInfo {
  std::string name, summary;
  std::vector<std::string> keys;
};
std::vector<PlantInfo> PlantInfos();
// What the MuJoCo plant needs of a model (models/README.md, "The model contract"), one item a line.
std::vector<std::string> ModelContract();
// Builds s.plant.type. Throws std::invalid_argument naming the valid plants.
std::unique_ptr<Plant> MakePlant(const Scenario& s);

}  // namespace wmr
