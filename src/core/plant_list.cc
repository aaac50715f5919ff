#include "plant_list.h"

namespace wmr {

const std::vector<PlantEntry>& PlantList() {
  static const std::vector<PlantEntry> list = {
      {kAnalyticPlant,
       "the paper's model, eq. (5), integrated with RK4 (exact or as-printed constraint force; with "
       "robot.com_offset the Fierro-Lewis coupling of an offset centre of mass)",
       false,
       {"plant.type", "plant.constraint", "robot.com_offset", "robot.from_model", "uncertainty.mass_scale",
        "uncertainty.inertia_scale"}},
      {kMujocoPlant,
       "MuJoCo contact physics: wheels on a floor with friction, a passive caster; any model keeping the contract below",
       true,
       {"plant.type", "plant.model", "plant.names.*", "plant.disturbance_point", "plant.wheel_friction",
        "plant.caster_rolling", "robot.from_model", "uncertainty.mass_scale", "uncertainty.inertia_scale"}},
  };
  return list;
}

const PlantEntry* FindPlant(const std::string& name) {
  for (const auto& p : PlantList())
    if (name == p.name) return &p;
  return nullptr;
}

std::vector<std::string> PlantNames() {
  std::vector<std::string> out;
  for (const auto& p : PlantList()) out.push_back(p.name);
  return out;
}

std::string PlantNamesText() {
  std::string s;
  for (const auto& p : PlantList()) s += (s.empty() ? "" : ", ") + std::string(p.name);
  return s;
}

bool IsContactPlant(const std::string& name) {
  const PlantEntry* p = FindPlant(name);
  return p && p->contact;
}

}  // namespace wmr
