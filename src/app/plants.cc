#include "plants.h"

#include <stdexcept>

#include "mujoco_plant.h"
#include "runner.h"
#include "scenario_yaml.h"

namespace wmr {

namespace {

// Validation sees the model: building the plant is the check (the contract, geometry, mass,
// inertia, the file itself), so `wmr validate` fails where `wmr run` would, at the key's line,
// with every problem of the model. With robot.from_model the model's robot comes first and the
// plant is checked with it.
ModelFacts CheckMujocoModel(const Scenario& s) {
  // one line per problem (MuJoCo's XML errors span several)
  auto tidy = [](const std::string& key, std::string msg) {
    for (char& c : msg)
      if (c == '\n') c = ' ';
    while (!msg.empty() && msg.back() == ' ') msg.pop_back();
    return std::make_pair(key, msg);
  };
  ModelFacts facts;
  Scenario checked = s;
  try {
    if (s.robot.from_model) {
      checked.robot = RobotFromModel(s);
      facts.derived = true;
      facts.robot = checked.robot;
    }
    MujocoPlant plant(checked);
  } catch (const ModelError& e) {
    for (const auto& p : e.problems()) facts.problems.push_back(tidy(p.key, p.message));
  } catch (const std::exception& e) {
    facts.problems.push_back(tidy("plant.model", MujocoModelPath(s) + ": " + e.what()));
  }
  return facts;
}

// Registered from this translation unit, which every binary using MakePlant links.
[[maybe_unused]] const bool kModelCheckRegistered = (SetModelCheck(CheckMujocoModel), true);

}  // namespace

std::vector<PlantInfo> PlantInfos() {
  std::vector<PlantInfo> out;
  for (const auto& p : PlantList()) out.push_back({p.name, p.summary, p.keys});
  return out;
}

std::vector<std::string> ModelContract() {
  return {"a body on a free joint, the base (plant.names.base), its frame x forward, y left, z up",
          "two hinge joints of the driven wheels (plant.names.wheel_right, wheel_left) on bodies fixed to the base, "
          "on one axle along the base's y axis, the right one at smaller y",
          "one collision geom per wheel body: a sphere, a cylinder or capsule along the axle, or a mesh (its "
          "farthest vertex from the axle is the radius); both of one radius",
          "a torque motor on each wheel joint (plant.names.actuator_right, actuator_left), found by name: "
          "no dynamics, no bias, a positive torque rolls its wheel forward (a mirrored axis is an error)",
          "optional: a site on the base at the axle midpoint (plant.names.reference_site; empty: the midpoint of "
          "the wheel joints), the reference point of eq. (5)",
          "optional: a sphere geom fixed to the base as the caster (plant.names.caster), only for "
          "plant.caster_rolling; a caster body with its own joints is accepted and rolls in MuJoCo",
          "MJCF that MuJoCo 2.2.2 compiles: a later version's element, attribute or value is named as such",
          "robot.from_model: true takes mass, yaw inertia about the reference point, wheel radius, half track "
          "and the centre-of-mass offset from the model (wmr validate --print shows them); without it the "
          "scenario's radius and half track must match the model and its mass and inertia are imposed on the base"};
}

// Each listed plant (plant_list.h) is built here.
std::unique_ptr<Plant> MakePlant(const Scenario& s) {
  if (s.plant.type == kAnalyticPlant) return MakeAnalyticPlant(s);
  if (s.plant.type == kMujocoPlant) return std::make_unique<MujocoPlant>(s);
  throw std::invalid_argument("unknown plant '" + s.plant.type + "' (valid: " + PlantNamesText() + ")");
}

}  // namespace wmr
