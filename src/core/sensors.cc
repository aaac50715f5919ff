#include "sensors.h"

#include <cmath>
#include <limits>

#include "numeric_text.h"

namespace wmr {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

Sensors::Sensors(const SensorsSpec& spec, const RobotParams& robot, double control_period)
    : spec_(spec), robot_(robot), period_(control_period), gen_(spec.seed) {}

double Sensors::Gauss(double std) {
  if (!(std > 0)) return 0;  // no draw: an exact quantity leaves the others' sequence unchanged
  const double u1 = 1.0 - Uniform01(gen_), u2 = Uniform01(gen_);
  return std * std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

State Sensors::Read(const State& truth, const std::array<double, 2>& wheels) {
  State m = truth;
  m.x += Gauss(spec_.position_std);
  m.y += Gauss(spec_.position_std);
  m.theta += Gauss(spec_.heading_std);
  if (spec_.encoder_ticks > 0) {
    const double per_tick = kTwoPi / spec_.encoder_ticks, r = robot_.wheel_radius;
    std::array<double, 2> rate{};
    const bool finite = std::isfinite(wheels[0]) && std::isfinite(wheels[1]) && std::isfinite(truth.xdot) &&
                        std::isfinite(truth.ydot) && std::isfinite(truth.thetadot) && std::isfinite(truth.theta);
    if (!finite) {  // no tick count (and no UB casting one); the runner stops on the true state
      m.xdot = m.ydot = m.thetadot = std::numeric_limits<double>::quiet_NaN();
      return m;
    }
    for (int w = 0; w < 2; ++w) {
      const long long now = static_cast<long long>(std::floor(wheels[w] / per_tick));
      // first read: the wheel as if it had turned at the true initial rate for one period
      if (!primed_) {
        const double v = truth.xdot * std::cos(truth.theta) + truth.ydot * std::sin(truth.theta);
        const double w0 = (v + (w == 0 ? 1 : -1) * robot_.half_track * truth.thetadot) / r;
        ticks_[w] = static_cast<long long>(std::floor((wheels[w] - w0 * period_) / per_tick));
      }
      rate[w] = (now - ticks_[w]) * per_tick / period_;
      ticks_[w] = now;
    }
    primed_ = true;
    const double v = 0.5 * r * (rate[0] + rate[1]);
    m.thetadot = 0.5 * r * (rate[0] - rate[1]) / robot_.half_track;
    m.xdot = v * std::cos(m.theta);
    m.ydot = v * std::sin(m.theta);
  }
  m.xdot += Gauss(spec_.velocity_std);
  m.ydot += Gauss(spec_.velocity_std);
  m.thetadot += Gauss(spec_.yaw_rate_std);
  return m;
}

}  // namespace wmr
