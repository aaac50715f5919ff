// Jacobians of the analytic model (analytic_plant.h, eq. (5)) at a point, for state-space design
// (an LQR or an MPC; the Python module's wmr.model):
//   A = df/ds (6 x 6), B = df/du (6 x 2),  s = (x, y, theta, xdot, ydot, thetadot), u = (u1, u2)
// for either constraint force, with the mass and inertia of the parameters (nominal or scaled).
// With c = cos(theta), sn = sin(theta), v = xdot c + ydot sn, v_theta = dv/dtheta = -xdot sn + ydot c
// and lambda/m = -thetadot v (- d_lat under exact, d_lat = d_x sn - d_y c):
//   d(lambda/m)/dtheta    = -thetadot v_theta (- (d_x c + d_y sn) under exact)
//   d(lambda/m)/dxdot     = -thetadot c,   d(lambda/m)/dydot = -thetadot sn,   d(lambda/m)/dthetadot = -v
//   xddot = (lambda/m) sn + c u1/(r m) + d_x:
//     d/dtheta = d(lambda/m)/dtheta sn + (lambda/m) c - sn u1/(r m),  d/dq' = d(lambda/m)/dq' sn
//   yddot = -(lambda/m) c + sn u1/(r m) + d_y:
//     d/dtheta = -d(lambda/m)/dtheta c + (lambda/m) sn + c u1/(r m),  d/dq' = -d(lambda/m)/dq' c
//   B: d xddot/du1 = c/(r m), d yddot/du1 = sn/(r m), d thetaddot/du2 = L/(r J)
// The tests check both against central differences of AnalyticPlant::Derivative.
#pragma once

#include <array>

#include "analytic_plant.h"

namespace wmr {

struct ModelJacobians {
  std::array<std::array<double, 6>, 6> A{};  // A[i][j] = d f_i / d s_j
  std::array<std::array<double, 2>, 6> B{};  // B[i][k] = d f_i / d u_k
};

ModelJacobians AnalyticJacobians(const AnalyticPlantParams& p, const AnalyticPlant::Vec6& s, const Inputs& u,
                                 const Vec3& d);

}  // namespace wmr
