// Between the controller's saturated command and the wheels (scenario `actuation:`), per wheel
// and per physics step h:
//   delayed:  c[k - n], n = delay / h (0 before the first command arrives)
//   lag:      y <- y + (c - y) (1 - exp(-h / T))   (exact for a first-order motor under ZOH)
//   rate:     the change of y over a step clipped to +-rate_limit h
// starting from zero torque. Each stage is skipped when it is off, so a pure delay reproduces
// the command exactly, n steps later.
#pragma once

#include <vector>

#include "scenario.h"
#include "types.h"

namespace wmr {

class Actuator {
 public:
  Actuator(const ActuationSpec& spec, double physics_step);
  // The torque at the wheels over this physics step, given this step's command.
  WheelTorques Step(const WheelTorques& command);

 private:
  std::vector<WheelTorques> line_;  // the last n commands, a ring
  std::size_t next_ = 0;
  double alpha_ = 1, max_change_;
  bool lag_, limited_;
  WheelTorques y_;
};

}  // namespace wmr
