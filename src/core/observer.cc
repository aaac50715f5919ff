#include "observer.h"

#include <cmath>

#include "mathutil.h"

namespace wmr {

Ftdo::Ftdo(const FtdoParams& p) : p_(p), l13_(std::cbrt(p.lq)), l12_(std::sqrt(p.lq)) {}

void Ftdo::Reset(const State& s) {
  y0_ = {s.xdot, s.ydot, s.thetadot};
  y1_ = {0, 0, 0};
  y2_ = {0, 0, 0};
}

void Ftdo::Update(const RobotParams& nominal, const State& s, const Inputs& applied, double tau) {
  const Vec3 v{s.xdot, s.ydot, s.thetadot};
  const Vec3 known = KnownAccel(NominalTerms(nominal, s), applied);
  const double l13 = l13_, l12 = l12_;
  const int n = p_.substeps < 1 ? 1 : p_.substeps;
  const double h = tau / n;
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) {
      const double e0 = y0_[i] - v[i];
      const double g0 = -p_.xi1 * l13 * std::cbrt(e0 * e0) * Sign(e0) + y1_[i];  // |e|^(2/3) sign(e)
      const double e01 = y1_[i] - g0;
      const double g1 = -p_.xi2 * l12 * std::sqrt(std::abs(e01)) * Sign(e01) + y2_[i];
      const double g2 = -p_.xi3 * p_.lq * Sign(y2_[i] - g1);
      double dy0 = h * (g0 + known[i]);
      if (p_.discretization == FtdoDiscretization::kHomogeneous) dy0 += 0.5 * h * h * y2_[i];
      y0_[i] += dy0;
      y1_[i] += h * g1;
      y2_[i] += h * g2;
    }
  }
}

}  // namespace wmr
