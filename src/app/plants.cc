#include "plants.h"

#include <stdexcept>

#include "mujoco_plant.h"
#include "runner.h"
#include "scenario_yaml.h"

namespace wmr {

namespace {

// Validation sees the model: building the plant is the check (geometry, mass, inertia, the
// file itself), so `wmr validate` fails where `wmr run` would, at the key's line.
std::vector<std::pair<std::string, std::string>> CheckMujocoModel(const Scenario& s) {
  // one line per problem (MuJoCo's XML errors span several)
  auto tidy = [](const std::string& key, std::string msg) {
    for (char& c : msg)
      if (c == '\n') c = ' ';
    while (!msg.empty() && msg.back() == ' ') msg.pop_back();
    return std::make_pair(key, msg);
  };
  try {
    MujocoPlant plant(s);
  } catch (const ModelError& e) {
    return {tidy(e.key(), e.what())};
  } catch (const std::exception& e) {
    return {tidy("plant.model", MujocoModelPath(s) + ": " + e.what())};
  }
  return {};
}

// Registered from this translation unit, which every binary using MakePlant links.
[[maybe_unused]] const bool kModelCheckRegistered = (SetModelCheck(CheckMujocoModel), true);

}  // namespace

std::vector<std::string> PlantNames() { return {"analytic", "mujoco"}; }

std::vector<PlantInfo> PlantInfos() {
  return {{"analytic", "the paper's model, eq. (5), integrated with RK4 (exact or as-printed constraint force)",
           {"plant.type", "plant.constraint", "uncertainty.mass_scale", "uncertainty.inertia_scale"}},
          {"mujoco", "MuJoCo contact physics: wheels on a floor with friction, a passive caster",
           {"plant.type", "plant.model", "plant.disturbance_point", "plant.wheel_friction", "plant.caster_rolling",
            "uncertainty.mass_scale", "uncertainty.inertia_scale"}}};
}

std::unique_ptr<Plant> MakePlant(const Scenario& s) {
  if (s.plant.type == "analytic") return MakeAnalyticPlant(s);
  std::string valid;
  for (const auto& n : PlantNames()) valid += (valid.empty() ? "" : ", ") + n;
  if (s.plant.type == "mujoco") return std::make_unique<MujocoPlant>(s);
  throw std::invalid_argument("unknown plant '" + s.plant.type + "' (valid: " + valid + ")");
}

}  // namespace wmr
