// External disturbances d_x, d_y, d_theta of eq. (5): accelerations [m/s^2], [rad/s^2],
// each a sum of windows active on [start, end). Time t is absolute simulation time, so the
// paper's (48) "from t = 8 s" is a window starting at 8 with sin(3 t) etc. unshifted.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "types.h"

namespace wmr {

enum class Axis { kX = 0, kY = 1, kTheta = 2 };
enum class DisturbanceKind { kConstant, kSines, kRandomSines };
enum class Wave { kSin, kCos };

struct SineTerm {
  double amplitude = 0;  // [m/s^2] or [rad/s^2]
  double omega = 0;      // [rad/s]
  double phase = 0;      // [rad]
  Wave function = Wave::kSin;

  template <class A>
  void Serialize(A& a) {
    static const Names<Wave> waves = {{"sin", Wave::kSin}, {"cos", Wave::kCos}};
    a.Num(WMR_NVP(amplitude), Magnitude(), "m/s^2 or rad/s^2");
    a.Num(WMR_NVP(omega), Magnitude(), "rad/s");
    a.Num(WMR_NVP(phase), Magnitude(), "rad");
    a.Enum(WMR_NVP(function), waves);
  }
};

struct DisturbanceWindow {
  Axis axis = Axis::kX;
  double start = 0;                                         // [s]
  double end = std::numeric_limits<double>::infinity();     // [s], exclusive
  DisturbanceKind type = DisturbanceKind::kConstant;
  double value = 0;              // constant
  std::vector<SineTerm> terms;   // sines
  // random_sines: `count` terms with amplitude uniform in [0, amplitude], omega uniform in
  // [omega_min, omega_max] and phase uniform in [0, 2 pi), drawn from a mt19937_64 seeded
  // with `seed` (reproducible on any platform: the draw does not use <random> distributions).
  std::uint64_t seed = 1;
  int count = 3;
  double amplitude = 1.0;
  double omega_min = 0.5, omega_max = 5.0;

  template <class A>
  void Serialize(A& a) {
    static const Names<Axis> axes = {{"x", Axis::kX}, {"y", Axis::kY}, {"theta", Axis::kTheta}};
    a.Enum(WMR_NVP(axis), axes);
    a.Num(WMR_NVP(start), NonNegative(), "s");
    a.Num(WMR_NVP(end), PositiveOrInf(), "s", "exclusive; .inf = until the end");
    a.Enum(WMR_NVP(type), Types());
    switch (type) {
      case DisturbanceKind::kConstant:
        a.Num(WMR_NVP(value), Magnitude(), "m/s^2 or rad/s^2");
        break;
      case DisturbanceKind::kSines:
        a.List(WMR_NVP(terms), [](auto& sub, SineTerm& t) { t.Serialize(sub); });
        break;
      case DisturbanceKind::kRandomSines:
        a.Seed(WMR_NVP(seed));
        a.Int(WMR_NVP(count), 1, 1000);
        a.Num(WMR_NVP(amplitude), NonNegative(), "m/s^2 or rad/s^2", "per term at most");
        a.Num(WMR_NVP(omega_min), NonNegative(), "rad/s");
        a.Num(WMR_NVP(omega_max), NonNegative(), "rad/s");
        a.Require(omega_max >= omega_min, "omega_max", "must be >= omega_min (" + FormatDouble(omega_min) + ")",
                  "omega_min");
        break;
    }
    a.Require(end > start, "end", "must be after start (" + FormatDouble(start) + "), got " + FormatDouble(end), "start");
  }
  static const Names<DisturbanceKind>& Types() {
    static const Names<DisturbanceKind> kinds = {{"constant", DisturbanceKind::kConstant},
                                                 {"sines", DisturbanceKind::kSines},
                                                 {"random_sines", DisturbanceKind::kRandomSines}};
    return kinds;
  }
};

class Disturbance {
 public:
  explicit Disturbance(const std::vector<DisturbanceWindow>& windows);
  Vec3 At(double t) const;  // (d_x, d_y, d_theta)
  // Every window's terms after random draws are resolved (for reports and tests).
  const std::vector<DisturbanceWindow>& Resolved() const { return windows_; }

 private:
  std::vector<DisturbanceWindow> windows_;  // random windows resolved to sines
};

}  // namespace wmr
