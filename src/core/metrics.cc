#include "metrics.h"

#include <algorithm>
#include <cmath>

namespace wmr {

void MetricsAccumulator::Add(double t, double dt, const Vec3& e, const WheelTorques& tau,
                             bool saturated) {
  for (int i = 0; i < 3; ++i) {
    const double a = std::abs(e[i]);
    ise_[i] += e[i] * e[i] * dt;
    iae_[i] += a * dt;
    max_[i] = std::max(max_[i], a);
    last_outside_[i] = a > band_[i];
    if (last_outside_[i]) leave_[i] = t + dt;
  }
  const double p2 = e[0] * e[0] + e[1] * e[1];
  pos_ise_ += p2 * dt;
  pos_iae_ += std::sqrt(p2) * dt;
  pos_max_ = std::max(pos_max_, std::sqrt(p2));
  if (t >= kPrimaryIndex.from - 0.5 * dt) {  // half a step: t is k * dt in floating point
    primary_ise_ += p2 * dt;
    primary_time_ += dt;
    ++primary_n_;
    primary_sat_ += saturated ? 1 : 0;
  }
  effort_ += (tau.right * tau.right + tau.left * tau.left) * dt;
  if (n_ > 0) tv_ += std::abs(tau.right - last_tau_.right) + std::abs(tau.left - last_tau_.left);
  last_tau_ = tau;
  time_ += dt;
  ++n_;
  sat_ += saturated ? 1 : 0;
}

Metrics MetricsAccumulator::Finish() const {
  Metrics m;
  for (int i = 0; i < 3; ++i) {
    AxisMetrics& a = m.axis[i];
    a.ise = ise_[i];
    a.iae = iae_[i];
    a.max_abs = max_[i];
    a.rmse = time_ > 0 ? std::sqrt(ise_[i] / time_) : 0.0;
    if (n_ > 0 && !last_outside_[i]) a.settling_time = leave_[i];
  }
  m.position.ise = pos_ise_;
  m.position.iae = pos_iae_;
  m.position.max_abs = pos_max_;
  m.position.rmse = time_ > 0 ? std::sqrt(pos_ise_ / time_) : 0.0;
  if (m.axis[0].settling_time && m.axis[1].settling_time)
    m.position.settling_time = std::max(*m.axis[0].settling_time, *m.axis[1].settling_time);
  m.heading = m.axis[2];
  if (primary_time_ > 0) m.primary = std::sqrt(primary_ise_ / primary_time_);
  m.control_effort = effort_;
  m.chattering = time_ > 0 ? tv_ / time_ : 0.0;
  m.saturation_fraction = n_ > 0 ? static_cast<double>(sat_) / n_ : 0.0;
  m.saturation_fraction_settled = primary_n_ > 0 ? static_cast<double>(primary_sat_) / primary_n_ : 0.0;
  m.steps = n_;
  m.duration = time_;
  return m;
}

}  // namespace wmr
