#include "hsmc.h"

namespace wmr {

Inputs Hsmc::Compute(const ControlContext& c) {
  const State& s = c.state;
  const RefSample& r = c.ref;
  const ModelTerms m = NominalTerms(robot_, s);
  const TrackingErrors err(s, r);
  const double e1x = err.e1[0], e2x = err.e2[0], e1y = err.e1[1], e2y = err.e2[1];
  const double sx = e2x + p_.c1 * e1x, sy = e2y + p_.c4 * e1y;
  const double ax = r.ddx - m.f1 - c.dhat[0] - p_.c1 * e2x - p_.kx * p_.switching(sx);
  const double ay = r.ddy - m.f2 - c.dhat[1] - p_.c4 * e2y - p_.ky * p_.switching(sy);
  const SecondLayerOut pos = SecondLayer(p_.second_layer, p_.switching, m, r.theta, r.dtheta, sx, sy, ax, ay);
  den_ratio_ = pos.den_ratio;

  const double e1t = err.e1[2], e2t = err.e2[2];
  const double s2 = e2t + p_.c7 * e1t;
  const double u2 = (r.ddtheta - c.dhat[2] - p_.c7 * e2t - p_.k1_s2 * s2 - p_.k_theta * p_.switching(s2)) /
                    m.g_theta;
  s1_ = pos.s1;
  s2_ = s2;
  return {pos.u1, u2};
}

}  // namespace wmr
