#include "ahftsmc.h"

#include <cmath>

namespace wmr {

namespace {
// d sw / d s used by the gradient rules (see the header).
double SwitchSlope(const Switching& sw, double s) {
  const double b = sw.type == SwitchKind::kTanh ? sw.boundary : 1.0;
  const double c = std::cosh(s / b);
  return 1.0 / (c * c * b);
}

// Regularised 1/g: g / (g^2 + delta^2), bounded by 1/(2 delta).
double InvReg(double g, double delta) { return g / (g * g + delta * delta); }
}  // namespace

Ahftsmc::Ahftsmc(const AhftsmcParams& p, const RobotParams& nominal)
    : p_(p), robot_(nominal), tx_(p.beta_x, p.phi), ty_(p.beta_y, p.phi), tt_(p.beta_theta, p.phi) {
  const double init[kGains] = {p.c1, p.c2, p.c3, p.c4, p.c5, p.c6, p.c7, p.c8, p.c9, p.kx, p.ky, p.k_theta};
  for (int i = 0; i < kGains; ++i) k_[i] = k0_[i] = init[i];
}

void Ahftsmc::Log(LogWriter& w) const {
  w("s1", s1_);
  w("s2", s2_);
  w("sigma_x", sx_);
  w("sigma_y", sy_);
  for (int i = 0; i < kGains; ++i) w(kGainNames[i], k_[i]);
  w.Axes("jac", jac_);
}

void Ahftsmc::Adapt(int axis, double e1, double sigma, double sw, double inv_g, double dsig_dc[3], double q,
                    double ueq, double model_sign, double tau) {
  const AdaptationParams& a = p_.adaptation;
  // Jacobian sign estimate J = sign(Delta q / Delta u_eq)
  if (a.jacobian == JacobianEstimate::kModel || !have_last_) {
    jac_[axis] = model_sign;
  } else {
    const double dq = q - last_q_[axis], du = ueq - last_u_[axis];
    if (dq != 0.0 && du != 0.0) jac_[axis] = Sign(dq) * Sign(du);
  }
  last_q_[axis] = q;
  last_u_[axis] = ueq;
  if (!a.enabled) return;

  const Gain ks = kSwitch[axis];
  const double k = k_[ks];
  const double common = a.rate * jac_[axis] * inv_g;
  const double swp = SwitchSlope(p_.switching, sigma);
  double next[4];
  for (int i = 0; i < 3; ++i) next[i] = k_[kSurface[axis][i]] + tau * common * k * swp * e1 * dsig_dc[i];  // (35)
  next[3] = k + tau * common * e1 * sw;                                                                          // (35)
  const Gain idx[4] = {kSurface[axis][0], kSurface[axis][1], kSurface[axis][2], ks};
  for (int j = 0; j < 4; ++j) {
    const Gain i = idx[j];
    k_[i] = Clamp(next[j], k0_[i] / a.bound_ratio, k0_[i] * a.bound_ratio);  // projection
  }
}

Inputs Ahftsmc::Compute(const ControlContext& c) {
  const State& s = c.state;
  const RefSample& r = c.ref;
  const ModelTerms m = NominalTerms(robot_, s);
  const double* k = k_;  // the adaptive gains, by Gain

  // position: first layer (15), equivalent accelerations (17) times g
  const TrackingErrors err(s, r);
  const double e1x = err.e1[0], e2x = err.e2[0], e1y = err.e1[1], e2y = err.e2[1];
  const TerminalTerm px = Power(e1x, p_.alpha_x), tx = Terminal(e1x, tx_);
  const TerminalTerm py = Power(e1y, p_.alpha_y), ty = Terminal(e1y, ty_);
  const double sx = e2x + k[kC1] * e1x + k[kC2] * px.value + k[kC3] * tx.value;
  const double sy = e2y + k[kC4] * e1y + k[kC5] * py.value + k[kC6] * ty.value;
  // each switching value once: the law and its adaptation (35) share it
  const double swx = p_.switching(sx), swy = p_.switching(sy);
  const double ax = r.ddx - m.f1 - c.dhat[0] - (k[kC1] + k[kC2] * px.slope + k[kC3] * tx.slope) * e2x - k[kKx] * swx;
  const double ay = r.ddy - m.f2 - c.dhat[1] - (k[kC4] + k[kC5] * py.slope + k[kC6] * ty.slope) * e2y - k[kKy] * swy;
  const SecondLayerOut pos = SecondLayer(p_.second_layer, p_.switching, m, r.theta, r.dtheta, sx, sy, ax, ay);  // (24)
  den_ratio_ = pos.den_ratio;

  // heading (29), (32)
  const double e1t = err.e1[2], e2t = err.e2[2];
  const TerminalTerm pt = Power(e1t, p_.alpha_theta), tt = Terminal(e1t, tt_);
  const double s2 = e2t + k[kC7] * e1t + k[kC8] * pt.value + k[kC9] * tt.value;
  const double sw2 = p_.switching(s2);
  const double u2 = (r.ddtheta - c.dhat[2] - (k[kC7] + k[kC8] * pt.slope + k[kC9] * tt.slope) * e2t -
                     p_.k1_s2 * s2 - k[kKtheta] * sw2) /
                    m.g_theta;

  s1_ = pos.s1;
  s2_ = s2;
  sx_ = sx;
  sy_ = sy;

  // adaptation (35)-(36), applied from the next step on
  const double delta = p_.second_layer.min_denominator / (robot_.wheel_radius * robot_.mass);
  const double ig1 = InvReg(m.g1, delta), ig2 = InvReg(m.g2, delta), igt = 1.0 / m.g_theta;
  double dx_dc[3] = {e1x, px.value, tx.value};
  double dy_dc[3] = {e1y, py.value, ty.value};
  double dt_dc[3] = {e1t, pt.value, tt.value};
  Adapt(0, e1x, sx, swx, ig1, dx_dc, s.x, ax * ig1, Sign(m.g1), c.dt);
  Adapt(1, e1y, sy, swy, ig2, dy_dc, s.y, ay * ig2, Sign(m.g2), c.dt);
  Adapt(2, e1t, s2, sw2, igt, dt_dc, s.theta, u2, 1.0, c.dt);
  have_last_ = true;
  return {pos.u1, u2};
}

}  // namespace wmr
