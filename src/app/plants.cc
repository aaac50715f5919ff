#include "plants.h"

#include <stdexcept>

#include "mujoco_plant.h"
#include "runner.h"

namespace wmr {

std::vector<std::string> PlantNames() { return {"analytic", "mujoco"}; }

std::unique_ptr<Plant> MakePlant(const Scenario& s) {
  if (s.plant.type == "analytic") return MakeAnalyticPlant(s);
  std::string valid;
  for (const auto& n : PlantNames()) valid += (valid.empty() ? "" : ", ") + n;
  if (s.plant.type == "mujoco") return std::make_unique<MujocoPlant>(s);
  throw std::invalid_argument("unknown plant '" + s.plant.type + "' (valid: " + valid + ")");
}

}  // namespace wmr
