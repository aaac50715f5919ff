#include "linearise.h"

#include <cmath>

namespace wmr {

ModelJacobians AnalyticJacobians(const AnalyticPlantParams& p, const AnalyticPlant::Vec6& s, const Inputs& u,
                                 const Vec3& d) {
  const double m = p.robot.mass * p.mass_scale, J = p.robot.inertia * p.inertia_scale;
  const double r = p.robot.wheel_radius, L = p.robot.half_track;
  const double c = std::cos(s[2]), sn = std::sin(s[2]);
  const double v = s[3] * c + s[4] * sn, v_theta = -s[3] * sn + s[4] * c;
  const bool exact = p.constraint == Constraint::kExact;
  double lam = -s[5] * v;  // lambda / m
  if (exact) lam -= d[0] * sn - d[1] * c;
  // d(lambda/m)/d s_j for j = theta, xdot, ydot, thetadot
  const double dlam[4] = {-s[5] * v_theta - (exact ? d[0] * c + d[1] * sn : 0.0), -s[5] * c, -s[5] * sn, -v};
  ModelJacobians j;
  j.A[0][3] = j.A[1][4] = j.A[2][5] = 1.0;
  j.A[3][2] = dlam[0] * sn + lam * c - sn * u.u1 / (r * m);
  j.A[4][2] = -dlam[0] * c + lam * sn + c * u.u1 / (r * m);
  for (int k = 1; k < 4; ++k) {
    j.A[3][2 + k] = dlam[k] * sn;
    j.A[4][2 + k] = -dlam[k] * c;
  }
  j.B[3][0] = c / (r * m);
  j.B[4][0] = sn / (r * m);
  j.B[5][1] = L / (r * J);
  return j;
}

}  // namespace wmr
