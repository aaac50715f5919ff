#include "plants.h"

#include <stdexcept>

#include "runner.h"

namespace wmr {

std::vector<std::string> PlantNames() { return {"analytic"}; }

std::unique_ptr<Plant> MakePlant(const Scenario& s) {
  if (s.plant.type == "analytic") return MakeAnalyticPlant(s);
  std::string valid;
  for (const auto& n : PlantNames()) valid += (valid.empty() ? "" : ", ") + n;
  if (s.plant.type == "mujoco")
    throw std::invalid_argument("the mujoco plant is not built yet (valid: " + valid + ")");
  throw std::invalid_argument("unknown plant '" + s.plant.type + "' (valid: " + valid + ")");
}

}  // namespace wmr
