// Performance indices, streamed once per physics step (rectangle rule at step dt):
//   rmse = sqrt(ise / T),  ise = sum e^2 dt,  iae = sum |e| dt,  max_abs = max |e|
//   settling_time = first time after which |e| stays within the axis band until the end of
//                   the run (strict: a disturbance that pushes e out later moves it later);
//                   unset (null) if the last sample is outside the band.
//   control_effort = sum (tau_r^2 + tau_l^2) dt                 [N^2 m^2 s]
//   chattering     = (total variation of tau_r + that of tau_l) / T   [N m / s]
//   saturation_fraction = fraction of steps with either wheel at its limit
// Heading errors are wrapped to (-pi, pi] before they enter.
#pragma once

#include <optional>

#include "types.h"

namespace wmr {

struct AxisMetrics {
  double rmse = 0, ise = 0, iae = 0, max_abs = 0;
  std::optional<double> settling_time;
};

struct Metrics {
  AxisMetrics axis[3];  // x, y, theta
  double control_effort = 0;
  double chattering = 0;
  double saturation_fraction = 0;
  long steps = 0;
  double duration = 0;  // [s] simulated
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const Vec3& band) : band_(band) {}
  // One sample at time t covering [t, t + dt).
  void Add(double t, double dt, const Vec3& e, const WheelTorques& tau, bool saturated);
  Metrics Finish() const;

 private:
  Vec3 band_;
  double ise_[3] = {0, 0, 0}, iae_[3] = {0, 0, 0}, max_[3] = {0, 0, 0};
  double leave_[3] = {0, 0, 0};  // end of the last sample outside the band
  bool last_outside_[3] = {false, false, false};
  double effort_ = 0, tv_ = 0, time_ = 0;
  WheelTorques last_tau_;
  long n_ = 0, sat_ = 0;
};

}  // namespace wmr
