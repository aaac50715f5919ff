// Performance indices, streamed once per physics step (rectangle rule at step dt):
//   rmse = sqrt(ise / T),  ise = sum e^2 dt,  iae = sum |e| dt,  max_abs = max |e|
//   settling_time = first time after which |e| stays within the axis band until the end of
//                   the run (strict: a disturbance that pushes e out later moves it later);
//                   unset (null) if the last sample is outside the band.
//   control_effort = sum (tau_r^2 + tau_l^2) dt                 [N^2 m^2 s]
//   chattering     = (total variation of tau_r + that of tau_l) / T   [N m / s]
//   saturation_fraction = fraction of steps with either wheel at its limit (_settled: from 5 s)
//   position: the same of the Euclidean error |(ex, ey)| [m]; its settling time is the later of
//             x's and y's; heading: theta's [rad]. Metres and radians are never summed.
// Heading errors are wrapped to (-pi, pi] before they enter.
#pragma once

#include <optional>

#include "types.h"

namespace wmr {

struct AxisMetrics {
  double rmse = 0, ise = 0, iae = 0, max_abs = 0;
  std::optional<double> settling_time;
};

// The benchmark's primary index, declared here once (docs/benchmark.md): the RMS Euclidean
// position error sqrt(mean(ex^2 + ey^2)) over [from, end of the run].
// Why position alone: it is what a tracking task asks for in one unit (m); the heading follows
// the path's tangent once the position does, and adding radians to metres has no meaning.
// Why from 5 s (a declared settling allowance, the same for every scenario and controller):
// the start-up (a pi/4 heading error in the paper's scenarios, the start offsets of the suites)
// would otherwise dominate: in the paper's runs 99.6-100 % of the heading ISE accrues in the
// first 5 s. The paper's line disturbance begins at 5 s (the sine's at 8 s) and the suites start
// their step disturbances at 5 s or later, so the index spans every disturbance onset. The
// start-up itself is scored by the secondary indices (settling, whole-run RMSE).
struct PrimaryIndex {
  const char* name;
  const char* unit;
  double from;  // [s]
  const char* label;  // for tables
};
inline constexpr PrimaryIndex kPrimaryIndex{"position_rmse_settled", "m", 5.0, "position RMSE from 5 s"};

struct Metrics {
  AxisMetrics axis[3];  // x, y, theta
  AxisMetrics position;  // Euclidean (ex, ey)
  AxisMetrics heading;   // = axis[2]
  std::optional<double> primary;  // kPrimaryIndex; unset when no sample reaches its start
  double control_effort = 0;
  double chattering = 0;
  double saturation_fraction = 0;
  // the same over the primary index's span (from the settling allowance on): a controller that
  // drives its wheels at their limit while it tracks, not only while it starts up
  double saturation_fraction_settled = 0;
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
  double pos_ise_ = 0, pos_iae_ = 0, pos_max_ = 0;
  double primary_ise_ = 0, primary_time_ = 0;
  long primary_n_ = 0, primary_sat_ = 0;
  double effort_ = 0, tv_ = 0, time_ = 0;
  WheelTorques last_tau_;
  long n_ = 0, sat_ = 0;
};

}  // namespace wmr
