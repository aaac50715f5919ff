// The nominal model's known terms, eq. (11)-(12) and (26), shared by the controllers and the
// observer. With the corrected constraint force lambda = -m thetadot v (docs/paper-notes.md section 1):
//   f1 = (lambda/m) sin(theta) = -thetadot v sin(theta),   g1 = cos(theta)/(r m)
//   f2 = -(lambda/m) cos(theta) = thetadot v cos(theta),    g2 = sin(theta)/(r m)
//   g_theta = L/(r J)
#pragma once

#include <cmath>

#include "types.h"

namespace wmr {

struct ModelTerms {
  double f1, g1, f2, g2, g_theta;
};

inline ModelTerms NominalTerms(const RobotParams& p, const State& s) {
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  const double v = s.xdot * c + s.ydot * sn;
  const double rm = p.wheel_radius * p.mass;
  return {-s.thetadot * v * sn, c / rm, s.thetadot * v * c, sn / rm,
          p.half_track / (p.wheel_radius * p.inertia)};
}

// Known acceleration f + g u per axis (x, y, theta).
inline Vec3 KnownAccel(const ModelTerms& m, const Inputs& u) {
  return {m.f1 + m.g1 * u.u1, m.f2 + m.g2 * u.u1, m.g_theta * u.u2};
}

}  // namespace wmr
