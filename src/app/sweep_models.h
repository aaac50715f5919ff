// A sweep's MuJoCo models, held for its length.
#pragma once

#include <exception>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "mujoco_plant.h"
#include "sweep_draws.h"

namespace wmr::sweep {

// The MuJoCo models of a sweep with the MuJoCo plant, held (ModelPin) from before its validation
// to its end: the base's model and each plant.model a vary item chooses. Their identities go
// into sweep.json; every run compiles nothing of its own.
class ModelPins {
 public:
  ModelPins(const SweepSpec& spec, const BaseSource& source, const Scenario& base) {
    if (std::find(spec.plants.begin(), spec.plants.end(), "mujoco") == spec.plants.end()) return;
    std::set<std::string> paths{MujocoModelPath(base)};
    for (const auto& item : spec.vary)
      if (std::find(item.keys.begin(), item.keys.end(), "plant.model") != item.keys.end())
        for (const auto& choice : item.choices) {
          std::vector<std::string> sets = spec.sets;
          sets.push_back("plant.model=" + choice);
          sets.push_back("plant.type=analytic");  // the path as a run resolves it; the model is checked below
          try {
            paths.insert(MujocoModelPath(source.Parse(spec, sets)));
          } catch (const ConfigError&) {  // the draws' validation says what is wrong with it
          }
        }
    for (const auto& path : paths) {
      try {
        pins_.push_back(std::make_unique<ModelPin>(path));
      } catch (const ModelError&) {  // the draws' validation names a model it cannot read first
        if (!error_) error_ = std::current_exception();
      }
    }
  }
  // The identities, sorted; throws the error of a model that could not be held.
  std::vector<std::string> Identities() const {
    if (error_) std::rethrow_exception(error_);
    std::set<std::string> ids;
    for (const auto& pin : pins_) ids.insert(pin->identity());
    return {ids.begin(), ids.end()};
  }

 private:
  std::vector<std::unique_ptr<ModelPin>> pins_;
  std::exception_ptr error_;
};

}  // namespace wmr::sweep
