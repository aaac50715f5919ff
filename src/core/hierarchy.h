// Second layer of hierarchical sliding mode control for the underactuated position
// subsystem, eq. (19)-(24), shared by every hierarchical controller.
//
// Given first-layer surfaces sigma_x, sigma_y and the equivalent accelerations
//   a_x = g1 u_eq^x,  a_y = g2 u_eq^y          (eq. (17) multiplied out: no division by g1, g2)
// the second-layer surface s1 = eta1 sigma_x + eta2 sigma_y with reaching law
// s1' = -k1 s1 - k2 sw(s1) (22) gives the law (24):
//
//   u1 = [eta1 a_x + eta2 a_y - eta1' sigma_x - eta2' sigma_y - k1 s1 - k2 sw(s1)]
//        / (eta1 g1 + eta2 g2)
//
// The eta' terms are zero for the paper's constant weights. With `heading_aligned` the weights
// are eta (cos theta_d, sin theta_d) (an extension, docs/paper-notes.md section 3): the denominator stays
// near eta cos(theta - theta_d)/(r m) > 0 on any path, and eta' = eta theta_d' (-sin, cos).
// The denominator is kept at least `min_denominator` * |eta| / (r m) in magnitude, sign kept,
// where the weights are nearly perpendicular to the heading.
#pragma once

#include "mathutil.h"
#include "model.h"

namespace wmr {

struct SecondLayerParams {
  double eta1 = 1.0;  // [-]
  double eta2 = 1.0;  // [-]
  bool heading_aligned = false;
  double k1_s1 = 2.0;  // [1/s]
  double k2_s1 = 0.5;  // [m/s^2]
  double min_denominator = 0.1;  // [-] fraction of |eta|/(r m)

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(eta1), Positive());
    a.Num(WMR_NVP(eta2), Positive());
    a.Bool(WMR_NVP(heading_aligned));
    a.Num(WMR_NVP(k1_s1), Positive(), "1/s");
    a.Num(WMR_NVP(k2_s1), NonNegative(), "m/s^2");
    a.Num(WMR_NVP(min_denominator), OpenUnit(), "", "fraction of |eta|/(r m)");
  }
};

struct SecondLayerOut {
  double u1;          // [N m]
  double s1;          // second-layer surface
  double eta1, eta2;  // weights used (heading-aligned ones vary)
  // |eta1 g1 + eta2 g2| / (|eta| |g|) before the floor: |cos| of the angle between the weights
  // and the heading, 1 when aligned; u1 is amplified by its inverse relative to aligned weights
  double den_ratio;
};

// sw: the switching function of the reaching law (Switching, or any callable double -> double).
template <class Sw>
inline SecondLayerOut SecondLayer(const SecondLayerParams& p, const Sw& sw,
                                  const ModelTerms& m, double theta_d, double dtheta_d,
                                  double sigma_x, double sigma_y, double a_x, double a_y) {
  double e1 = p.eta1, e2 = p.eta2, de1 = 0.0, de2 = 0.0;
  if (p.heading_aligned) {
    const double eta = std::hypot(p.eta1, p.eta2);
    e1 = eta * std::cos(theta_d);
    e2 = eta * std::sin(theta_d);
    de1 = -e2 * dtheta_d;
    de2 = e1 * dtheta_d;
  }
  const double s1 = e1 * sigma_x + e2 * sigma_y;                                 // (19)
  const double num = e1 * a_x + e2 * a_y - de1 * sigma_x - de2 * sigma_y - p.k1_s1 * s1 - p.k2_s1 * sw(s1);
  double den = e1 * m.g1 + e2 * m.g2;
  // |g1|, |g2| scale is 1/(r m): cos/(r m), sin/(r m)
  const double scale = std::hypot(m.g1, m.g2);
  const double norm = std::hypot(e1, e2) * scale;
  const double ratio = norm > 0 ? std::abs(den) / norm : 0.0;
  const double floor = p.min_denominator * norm;
  if (std::abs(den) < floor) den = den < 0 ? -floor : floor;
  return {num / den, s1, e1, e2, ratio};                                           // (24)
}

}  // namespace wmr
