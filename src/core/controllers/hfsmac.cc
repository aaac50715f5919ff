#include "hfsmac.h"

#include <cmath>

namespace wmr {

double FuzzySwitch(double s) {
  static const double centre[5] = {-1.0, -0.5, 0.0, 0.5, 1.0};
  static const double out[5] = {-1.0, -0.8, 0.0, 0.8, 1.0};
  const double x = Clamp(s, -1.0, 1.0);  // the outer sets are flat beyond +-1
  double num = 0, den = 0;
  for (int i = 0; i < 5; ++i) {
    const double mu = std::max(0.0, 1.0 - std::abs(x - centre[i]) / 0.5);  // triangle
    num += mu * out[i];
    den += mu;
  }
  return num / den;  // den = 1 on [-1, 1]: the sets form a partition of unity
}

Hfsmac::Hfsmac(const HfsmacParams& p, const RobotParams& nominal) : p_(p), robot_(nominal) {
  z_.assign(2 * p_.harmonics + 1, 0.0);
  for (auto& w : w_) w.assign(z_.size(), 0.0);
  for (auto& d : dw_) d.assign(z_.size(), 0.0);
}

void Hfsmac::Log(LogWriter& w) const {
  w("s1", s1_);
  w("s2", s2_);
  w.Axes("fhat", fhat_);
}

Inputs Hfsmac::Compute(const ControlContext& c) {
  const State& s = c.state;
  const RefSample& r = c.ref;
  const ModelTerms m = NominalTerms(robot_, s);
  const TrackingErrors err(s, r);
  const double* e1 = err.e1;
  const double* e2 = err.e2;

  // Fourier basis at t and the current estimates
  z_[0] = 1.0;
  for (int k = 1; k <= p_.harmonics; ++k) {
    z_[2 * k - 1] = std::cos(k * p_.base_omega * c.t);
    z_[2 * k] = std::sin(k * p_.base_omega * c.t);
  }
  for (int i = 0; i < 3; ++i) {
    double f = 0;
    for (std::size_t j = 0; j < z_.size(); ++j) f += w_[i][j] * z_[j];
    fhat_[i] = f;
  }

  const double lp[3] = {p_.lp_x, p_.lp_y, p_.lp_t}, li[3] = {p_.li_x, p_.li_y, p_.li_t};
  double sigma[3];
  for (int i = 0; i < 3; ++i) sigma[i] = e2[i] + lp[i] * e1[i] + li[i] * integral_[i];

  const double ax = r.ddx - m.f1 - c.dhat[0] - fhat_[0] - lp[0] * e2[0] - li[0] * e1[0];
  const double ay = r.ddy - m.f2 - c.dhat[1] - fhat_[1] - lp[1] * e2[1] - li[1] * e1[1];
  const auto fuzzy1 = [this](double v) { return FuzzySwitch(v / p_.phi_s1); };
  const SecondLayerOut pos = SecondLayer(p_.second_layer, fuzzy1, m, r.theta, r.dtheta, sigma[0], sigma[1], ax, ay);
  den_ratio_ = pos.den_ratio;

  const double s2 = sigma[2];
  const double u2 = (r.ddtheta - c.dhat[2] - fhat_[2] - lp[2] * e2[2] - li[2] * e1[2] - p_.k1_s2 * s2 -
                     p_.k2_s2 * FuzzySwitch(s2 / p_.phi_s2)) /
                    m.g_theta;

  // adaptation step (Euler), applied in Applied() from the next step; the integrals of e1
  const double drive[3] = {pos.eta1 * pos.s1, pos.eta2 * pos.s1, s2};
  for (int i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < z_.size(); ++j)
      dw_[i][j] = c.dt * p_.gamma * (drive[i] * z_[j] - p_.leak * w_[i][j]);
    integral_[i] = Clamp(integral_[i] + c.dt * e1[i], -p_.integral_limit, p_.integral_limit);
  }
  s1_ = pos.s1;
  s2_ = s2;
  commanded_ = {pos.u1, u2};
  return commanded_;
}

void Hfsmac::Applied(const Inputs& applied) {
  // saturated: the applied inputs differ from the commanded beyond the wheel split's rounding
  auto differs = [](double a, double b) { return std::abs(a - b) > 1e-9 * (1.0 + std::abs(b)); };
  if (p_.freeze_when_saturated && (differs(applied.u1, commanded_.u1) || differs(applied.u2, commanded_.u2))) return;
  const double radius = 1.0 / std::sqrt(p_.harmonics + 1.0);
  const double bound[3] = {p_.estimate_max * radius, p_.estimate_max * radius, p_.estimate_max_theta * radius};
  for (int i = 0; i < 3; ++i) {
    double norm2 = 0;
    for (std::size_t j = 0; j < z_.size(); ++j) {
      w_[i][j] += dw_[i][j];
      norm2 += w_[i][j] * w_[i][j];
    }
    if (norm2 > bound[i] * bound[i]) {  // projection onto the ball
      const double k = bound[i] / std::sqrt(norm2);
      for (double& w : w_[i]) w *= k;
    }
  }
}

}  // namespace wmr
