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
  SecondLayerParams second_layer;
  double c7 = 4.0;                 // [1/s]
  double k1_s2 = 4.0;              // [1/s]
  double k_theta = 0.5;            // [rad/s^2]
  Switching switching;
  bool use_observer = false;

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(c1), Positive(), "1/s");
    a.Num(WMR_NVP(c4), Positive(), "1/s");
    a.Num(WMR_NVP(kx), NonNegative(), "m/s^2");
    a.Num(WMR_NVP(ky), NonNegative(), "m/s^2");
    a.Section(WMR_NVP(second_layer));
    a.Num(WMR_NVP(c7), Positive(), "1/s");
    a.Num(WMR_NVP(k1_s2), Positive(), "1/s");
    a.Num(WMR_NVP(k_theta), NonNegative(), "rad/s^2");
    a.Section(WMR_NVP(switching));
    a.Bool(WMR_NVP(use_observer));
  }
};

class Hsmc final : public Controller {
 public:
  using Params = HsmcParams;
  static constexpr const char* kName = "hsmc";
  static constexpr const char* kLabel = "HSMC";
  static constexpr const char* kColor = "#cc79a7";  // Okabe-Ito reddish purple
  static constexpr const char* kSummary = "conventional hierarchical sliding mode control with linear surfaces (baseline)";
  // searched by tools/tune.py, log-uniform around each default (configs/TUNING.md)
  static constexpr const char* kTuned[] = {"c1", "c4", "second_layer.k1_s1", "second_layer.k2_s1", "c7", "k1_s2", "k_theta"};

  Hsmc(const Params& p, const RobotParams& nominal) : p_(p), robot_(nominal) {}
  std::string Name() const override { return kName; }
  Inputs Compute(const ControlContext& c) override;
  bool UsesObserver() const override { return p_.use_observer; }
  double SecondLayerDenominator() const override { return den_ratio_; }
  void Log(LogWriter& w) const override {
    w("s1", s1_);
    w("s2", s2_);
  }

 private:
  double den_ratio_ = std::numeric_limits<double>::quiet_NaN();
  HsmcParams p_;
  RobotParams robot_;
  double s1_ = 0, s2_ = 0;
};

}  // namespace wmr
