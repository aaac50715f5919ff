// Reference trajectories: the paper's line and sine (section 3.1, eq. (47)), plus circle,
// Gerono figure-eight, a C2 spline through waypoints and a lane change (an S curve). Each gives position with its first
// three derivatives analytically; the heading and its derivatives follow from them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "types.h"

namespace wmr {

enum class RefKind { kLine, kSine, kCircle, kLemniscate, kWaypoints, kLaneChange };

struct ReferenceSpec {
  RefKind type = RefKind::kLine;
  // line: p(t) = p0 + v t
  double x0 = 0, y0 = 0;   // [m] start point (line, sine)
  double vx = 0.25, vy = 0.25;  // [m/s] velocity (line); vx also the sine's forward speed
  // sine: x = x0 + vx t, y = y0 + amplitude sin(omega t)
  double amplitude = 0.25;  // [m]
  double omega = 0.2 * 3.14159265358979323846;  // [rad/s] (sine, circle, lemniscate)
  // circle: centre + radius (cos, sin)(phase + omega t); lemniscate: x = cx + a sin(omega t),
  // y = cy + (a/2) sin(2 omega t)
  double cx = 0, cy = 0;   // [m]
  double radius = 1.0;     // [m] circle radius, lemniscate half-width a
  double phase = 0;        // [rad]
  // waypoints: natural cubic spline through the points, parametrised by chord length,
  // travelled at `speed` chord-metres per second
  std::vector<std::array<double, 2>> points;  // [m]
  double speed = 0.2;                         // [m/s] (also the lane change's)
  // lane change: a line from (x0, y0) along `heading` at `speed`, shifted sideways by `offset`
  // (positive to the left) over [start, start + change_time] with the C3 smoothstep
  // sigma(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7 (velocity, acceleration and jerk
  // continuous, so the heading and its rate are too)
  double heading = 0;       // [rad]
  double offset = 0.5;      // [m]
  double start = 5.0;       // [s]
  double change_time = 4.0;  // [s]

  template <class A>
  void Serialize(A& a) {
    a.Enum(WMR_NVP(type), RefKinds());
    switch (type) {
      case RefKind::kLine:
        a.Num(WMR_NVP(x0), Magnitude(), "m");
        a.Num(WMR_NVP(y0), Magnitude(), "m");
        a.Num(WMR_NVP(vx), Magnitude(), "m/s");
        a.Num(WMR_NVP(vy), Magnitude(), "m/s");
        break;
      case RefKind::kSine:
        a.Num(WMR_NVP(x0), Magnitude(), "m");
        a.Num(WMR_NVP(y0), Magnitude(), "m");
        a.Num(WMR_NVP(vx), Positive(), "m/s");
        a.Num(WMR_NVP(amplitude), Magnitude(), "m");
        a.Num(WMR_NVP(omega), Magnitude(), "rad/s");
        break;
      case RefKind::kCircle:
        a.Num(WMR_NVP(cx), Magnitude(), "m");
        a.Num(WMR_NVP(cy), Magnitude(), "m");
        a.Num(WMR_NVP(radius), Positive(), "m");
        a.Num(WMR_NVP(omega), Magnitude(), "rad/s", "positive = counter-clockwise");
        a.Num(WMR_NVP(phase), Magnitude(), "rad", "start angle on the circle");
        break;
      case RefKind::kLemniscate:
        a.Num(WMR_NVP(cx), Magnitude(), "m");
        a.Num(WMR_NVP(cy), Magnitude(), "m");
        a.Num(WMR_NVP(radius), Positive(), "m", "half-width a: x = a sin(wt), y = a/2 sin(2wt)");
        a.Num(WMR_NVP(omega), Magnitude(), "rad/s");
        a.Num(WMR_NVP(phase), Magnitude(), "rad");
        break;
      case RefKind::kWaypoints:
        a.Points(WMR_NVP(points));
        a.Num(WMR_NVP(speed), Positive(), "m/s", "along the chord-length parameter");
        break;
      case RefKind::kLaneChange:
        a.Num(WMR_NVP(x0), Magnitude(), "m");
        a.Num(WMR_NVP(y0), Magnitude(), "m");
        a.Num(WMR_NVP(heading), Magnitude(), "rad", "direction of travel");
        a.Num(WMR_NVP(speed), Positive(), "m/s");
        a.Num(WMR_NVP(offset), Magnitude(), "m", "sideways shift, positive to the left");
        a.Num(WMR_NVP(start), NonNegative(), "s", "the shift begins");
        a.Num(WMR_NVP(change_time), Positive(), "s", "the shift takes");
        break;
    }
  }
  static const Names<RefKind>& RefKinds() {
    static const Names<RefKind> kinds = {{"line", RefKind::kLine},
                                         {"sine", RefKind::kSine},
                                         {"circle", RefKind::kCircle},
                                         {"lemniscate", RefKind::kLemniscate},
                                         {"waypoints", RefKind::kWaypoints},
                                         {"lane_change", RefKind::kLaneChange}};
    return kinds;
  }
};

// Position and derivatives of the reference point, before the heading is derived.
struct PathSample {
  double p[2], d1[2], d2[2], d3[2];
};

class Reference {
 public:
  explicit Reference(const ReferenceSpec& spec);
  // Sample at time t. Heading is atan2(yd', xd') in (-pi, pi]; use HeadingUnwrapper for a
  // continuous angle.
  RefSample Sample(double t) const;
  PathSample Path(double t) const;
  // Time at which the path ends (infinity for unbounded references).
  double EndTime() const;

 private:
  ReferenceSpec spec_;
  // waypoint spline: knots s_i (chord length) and second derivatives per coordinate
  std::vector<double> s_;
  std::vector<double> m_[2];
};

// Second derivatives of the natural cubic spline through the knots `s` (increasing) and
// coordinate `c` of `points`, in O(n) (reference.cc derives it).
std::vector<double> NaturalSplineMoments(const std::vector<double>& s,
                                         const std::vector<std::array<double, 2>>& points, int c);

// Heading from velocity, acceleration and jerk of the path:
//   theta = atan2(y', x'),  theta' = (x'y'' - y'x'')/(x'^2 + y'^2),
//   theta'' = (x'y''' - y'x''')/n - 2 (x'y'' - y'x'')(x'x'' + y'y'')/n^2,  n = x'^2 + y'^2.
RefSample WithHeading(const PathSample& s);

// Keeps a sampled heading continuous across the +-pi cut.
class HeadingUnwrapper {
 public:
  double operator()(double wrapped);
  void Reset() { started_ = false; }

 private:
  bool started_ = false;
  double last_ = 0;
};

}  // namespace wmr
