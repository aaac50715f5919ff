// Conventional hierarchical SMC ("hsmc"): the paper's structure (19)-(24) with linear
// first-layer surfaces, and a linear SMC on the heading.
//
//   sigma_x = e2x + c1 e1x,  sigma_y = e2y + c4 e1y
//   a_x = xd'' - f1 - dhat_x - c1 e2x - kx sw(sigma_x)       (g1 u_eq^x, eq. (17) linear)
//   a_y = yd'' - f2 - dhat_y - c4 e2y - ky sw(sigma_y)
//   u1 from the second layer (hierarchy.h, eq. (24))
//   s2 = e2t + c7 e1t
//   u2 = (r J / L) [thetad'' - dhat_theta - c7 e2t - k1s2 s2 - k_theta sw(s2)]
// Errors e1 = q - q_d (heading wrapped to (-pi, pi]), e2 = q' - q_d'.
#pragma once

#include "controller.h"
#include "hierarchy.h"

namespace wmr {

struct HsmcParams {
  double c1 = 2.0, c4 = 2.0;       // [1/s]
  double kx = 0.0, ky = 0.0;       // [m/s^2] first-layer switching gains
  SecondLayerParams layer;
  double c7 = 4.0;                 // [1/s]
  double k1_s2 = 4.0;              // [1/s]
  double k_theta = 0.5;            // [rad/s^2]
  Switching sw;
  bool use_observer = false;
};

class Hsmc final : public Controller {
 public:
  Hsmc(const HsmcParams& p, const RobotParams& nominal) : p_(p), robot_(nominal) {}
  std::string Name() const override { return "hsmc"; }
  Inputs Compute(const ControlContext& c) override;
  bool UsesObserver() const override { return p_.use_observer; }
  double SecondLayerDenominator() const override { return den_ratio_; }
  std::vector<std::string> LogColumns() const override { return {"s1", "s2"}; }
  void LogValues(double* out) const override { out[0] = s1_; out[1] = s2_; }

 private:
  double den_ratio_ = std::numeric_limits<double>::quiet_NaN();
  HsmcParams p_;
  RobotParams robot_;
  double s1_ = 0, s2_ = 0;
};

}  // namespace wmr
