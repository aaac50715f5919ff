#include "kanayama.h"

#include <cmath>

namespace wmr {

Inputs Kanayama::Compute(const ControlContext& c) {
  const State& s = c.state;
  const RefSample& r = c.ref;
  const double cs = std::cos(s.theta), sn = std::sin(s.theta);
  const double v = s.xdot * cs + s.ydot * sn, w = s.thetadot;
  const double v_lat = s.xdot * sn - s.ydot * cs;

  // reference speeds
  const double vr = std::hypot(r.dx, r.dy);
  const double dvr = vr > 0.0 ? (r.dx * r.ddx + r.dy * r.ddy) / vr : std::hypot(r.ddx, r.ddy);
  const bool heading = vr >= kMinRefSpeed;
  const double wr = heading ? r.dtheta : 0.0, dwr = heading ? r.ddtheta : 0.0;

  // robot-frame errors and their derivatives along the measured motion
  const double dxw = r.x - s.x, dyw = r.y - s.y;
  const double ex = cs * dxw + sn * dyw, ey = -sn * dxw + cs * dyw;
  const double eth = WrapAngle(r.theta - s.theta);
  const double ce = std::cos(eth), se = std::sin(eth);
  const double dex = w * ey + (cs * r.dx + sn * r.dy) - v;   // = w e_y + v_r cos(e_th) - v
  const double dey = -w * ex + (-sn * r.dx + cs * r.dy) + v_lat;
  const double deth = wr - w;

  // Kanayama's kinematic law and its time derivative
  const double lat = p_.ky * ey + p_.kth * se;
  const double vc = vr * ce + p_.kx * ex;
  const double wc = wr + vr * lat;
  const double dvc = dvr * ce - vr * se * deth + p_.kx * dex;
  const double dwc = dwr + dvr * lat + vr * (p_.ky * dey + p_.kth * ce * deth);

  // backstepping: desired accelerations with the cross terms that cancel V's coupling
  const double av = dvc + p_.k4 * (vc - v) + p_.kc * ex;
  const double aw = dwc + p_.k5 * (wc - w) + p_.kc * se;

  // through the model: v' = u1/(r m) + d_v - w v_lat, w' = g_theta u2 + d_theta
  const double rm = robot_.wheel_radius * robot_.mass;
  const double g_theta = robot_.half_track / (robot_.wheel_radius * robot_.inertia);
  const double dhat_v = c.dhat[0] * cs + c.dhat[1] * sn;
  ex_ = ex, ey_ = ey, eth_ = eth, vc_ = vc, wc_ = wc;
  return {rm * (av + w * v_lat - dhat_v), (aw - c.dhat[2]) / g_theta};
}

void Kanayama::Log(LogWriter& w) const {
  w("ex_robot", ex_);
  w("ey_robot", ey_);
  w("etheta_robot", eth_);
  w("v_c", vc_);
  w("w_c", wc_);
}

}  // namespace wmr
