// Plant registry: the analytic plant always; the MuJoCo plant where it is built.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "plant.h"
#include "scenario.h"

namespace wmr {

std::vector<std::string> PlantNames();
// Builds s.plant.type. Throws std::invalid_argument naming the valid plants.
std::unique_ptr<Plant> MakePlant(const Scenario& s);

}  // namespace wmr
