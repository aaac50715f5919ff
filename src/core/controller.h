// Controller interface. A controller sees the measured state, a reference sample and the
// observer's estimate, and returns the drive and steer inputs u1, u2 of eq. (5). It knows
// nothing of the plant. Adaptive state is explicit and exposed for logging.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "types.h"

namespace wmr {

struct ControlContext {
  double t = 0;      // [s]
  double dt = 0;     // [s] control period
  State state;
  RefSample ref;     // theta_d unwrapped
  Vec3 dhat{0, 0, 0};  // FTDO estimate before this step's update; zero if unused
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string Name() const = 0;
  virtual Inputs Compute(const ControlContext& c) = 0;
  // True when the law uses the observer's d-hat (the runner passes zeros otherwise).
  virtual bool UsesObserver() const = 0;
  // Called after saturation with the inputs actually applied (for adaptive laws).
  virtual void Applied(const Inputs& /*applied*/) {}
  virtual std::vector<std::string> LogColumns() const { return {}; }
  virtual void LogValues(double* /*out*/) const {}
};

}  // namespace wmr
