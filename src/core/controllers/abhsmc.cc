#include "abhsmc.h"

#include <cmath>

namespace wmr {

Abhsmc::Abhsmc(const AbhsmcParams& p, const RobotParams& nominal) : p_(p), robot_(nominal) {
  const int g = p_.grid < 1 ? 1 : p_.grid;
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      cx_.push_back(g == 1 ? 0.0 : -1.0 + 2.0 * i / (g - 1));
      cy_.push_back(g == 1 ? 0.0 : -1.0 + 2.0 * j / (g - 1));
    }
  const std::size_t n = cx_.size();
  for (int a = 0; a < 3; ++a) {
    w_[a].assign(n, 0.0);
    b_[a].assign(n, p_.width);
  }
  h_.assign(3 * n, 0.0);
  dist2_.assign(3 * n, 0.0);
}

void Abhsmc::Log(LogWriter& w) const {
  w("s1", s1_);
  w("z2", z2_);
  w.Axes("fhat", fhat_);
}

Inputs Abhsmc::Compute(const ControlContext& c) {
  const State& s = c.state;
  const RefSample& r = c.ref;
  const ModelTerms m = NominalTerms(robot_, s);
  const TrackingErrors err(s, r);
  const double* e1 = err.e1;
  const double* e2 = err.e2;
  const double scale1[3] = {p_.e_scale, p_.e_scale, p_.theta_scale};
  const double scale2[3] = {p_.v_scale, p_.v_scale, p_.omega_scale};
  const std::size_t n = cx_.size();

  // network outputs at the current errors (activations kept for the update below)
  for (int a = 0; a < 3; ++a) {
    const double q0 = e1[a] / scale1[a], q1 = e2[a] / scale2[a];
    double f = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double d2 = (q0 - cx_[j]) * (q0 - cx_[j]) + (q1 - cy_[j]) * (q1 - cy_[j]);
      const double h = std::exp(-d2 / (2 * b_[a][j] * b_[a][j]));
      dist2_[a * n + j] = d2;
      h_[a * n + j] = h;
      f += w_[a][j] * h;
    }
    fhat_[a] = f;
  }

  // position: hierarchical SMC with the RBF estimates
  const double sx = e2[0] + p_.c1 * e1[0], sy = e2[1] + p_.c4 * e1[1];
  const double ax = r.ddx - m.f1 - c.dhat[0] - fhat_[0] - p_.c1 * e2[0];
  const double ay = r.ddy - m.f2 - c.dhat[1] - fhat_[1] - p_.c4 * e2[1];
  const SecondLayerOut pos = SecondLayer(p_.second_layer, p_.switching, m, r.theta, r.dtheta, sx, sy, ax, ay);
  den_ratio_ = pos.den_ratio;

  // heading: backstepping
  const double z1 = e1[2], z2 = e2[2] + p_.cb1 * z1;
  const double u2 = (r.ddtheta - c.dhat[2] - p_.cb1 * e2[2] - z1 - p_.cb2 * z2 - fhat_[2] - p_.ks * p_.switching(z2)) / m.g_theta;

  // adaptation of weights and widths
  const double drive[3] = {pos.eta1 * pos.s1, pos.eta2 * pos.s1, z2};
  for (int a = 0; a < 3; ++a) {
    for (std::size_t j = 0; j < n; ++j) {
      const double h = h_[a * n + j], d2 = dist2_[a * n + j];
      const double bj = b_[a][j];
      const double db = p_.gamma_b * drive[a] * w_[a][j] * h * d2 / (bj * bj * bj);
      const double dw = p_.gamma * (drive[a] * h - p_.leak * w_[a][j]);
      w_[a][j] = Clamp(w_[a][j] + c.dt * dw, -p_.w_max, p_.w_max);
      b_[a][j] = Clamp(bj + c.dt * db, p_.b_min, p_.b_max);
    }
  }
  s1_ = pos.s1;
  z2_ = z2;
  return {pos.u1, u2};
}

}  // namespace wmr
