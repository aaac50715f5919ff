#include "actuator.h"

#include <cmath>

#include "mathutil.h"

namespace wmr {

Actuator::Actuator(const ActuationSpec& spec, double physics_step)
    : line_(static_cast<std::size_t>(spec.delay > 0 ? StepRatio(spec.delay, physics_step) : 0)),
      max_change_(spec.rate_limit * physics_step), lag_(spec.time_constant > 0),
      limited_(std::isfinite(spec.rate_limit)) {
  if (lag_) alpha_ = -std::expm1(-physics_step / spec.time_constant);
}

WheelTorques Actuator::Step(const WheelTorques& command) {
  WheelTorques c = command;
  if (!line_.empty()) {
    c = line_[next_];
    line_[next_] = command;
    next_ = (next_ + 1) % line_.size();
  }
  double* y[2] = {&y_.right, &y_.left};
  const double in[2] = {c.right, c.left};
  for (int w = 0; w < 2; ++w) {
    const double target = lag_ ? *y[w] + (in[w] - *y[w]) * alpha_ : in[w];
    *y[w] = limited_ ? *y[w] + Clamp(target - *y[w], -max_change_, max_change_) : target;
  }
  return y_;
}

}  // namespace wmr
