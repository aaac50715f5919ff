// Lateral-error guidance (an extension beyond the paper, docs/paper-notes.md section 3; off by default).
//
// u1 is one input for two outputs and s1 only sees errors along (eta1, eta2), so with the
// heading tracking theta_d exactly, an offset across the path is never corrected. A common
// guidance law steers the heading reference towards the path:
//   e_lat     = -ex sin(theta_d) + ey cos(theta_d)          (> 0: left of the path)
//   theta_ref = theta_d - atan(k e_lat)
//   theta_ref' = theta_d' - k e_lat' / (1 + (k e_lat)^2)
//   e_lat'    = -e2x sin(theta_d) + e2y cos(theta_d) - theta_d' (ex cos(theta_d) + ey sin(theta_d))
// theta_ref'' keeps theta_d'' only: the neglected term depends on the accelerations (hence on u)
// and is left to the heading loop's robustness term. The runner applies this to the reference
// every controller sees; the tracking errors in the metrics stay those against theta_d.
#pragma once

#include <cmath>

#include "types.h"

namespace wmr {

inline RefSample LateralGuidance(const RefSample& r, const State& s, double k) {
  if (k == 0.0) return r;
  const double c = std::cos(r.theta), sn = std::sin(r.theta);
  const double ex = s.x - r.x, ey = s.y - r.y, e2x = s.xdot - r.dx, e2y = s.ydot - r.dy;
  const double lat = -ex * sn + ey * c;
  const double dlat = -e2x * sn + e2y * c - r.dtheta * (ex * c + ey * sn);
  RefSample out = r;
  out.theta = r.theta - std::atan(k * lat);
  out.dtheta = r.dtheta - k * dlat / (1.0 + k * k * lat * lat);
  return out;
}

}  // namespace wmr
