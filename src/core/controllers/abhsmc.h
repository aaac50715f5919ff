// ABHSMC baseline: adaptive backstepping hierarchical sliding mode control, rebuilt as a
// faithful member of the family of the Electronics 2023, 12(11), 2345 paper, whose equations
// and gains are not available here (docs/paper-notes.md section 7): backstepping for the heading,
// hierarchical SMC for position, and RBF neural networks estimating the lumped uncertainty
// with adaptive weights and adaptive activation widths. No observer in the family; with
// use_observer (for the factorial comparison) the FTDO estimate dhat is compensated beside
// the networks' fhat in a_x, a_y and u2.
//
// Position, hierarchical SMC with linear first-layer surfaces:
//   sigma_x = e2x + c1 e1x,  sigma_y = e2y + c4 e1y
//   a_x = xd'' - f1 - fhat_x - c1 e2x,   a_y = yd'' - f2 - fhat_y - c4 e2y
//   second layer (hierarchy.h): s1 = eta1 sigma_x + eta2 sigma_y, s1' = -k1 s1 - k2 sw(s1)
// Heading, backstepping:
//   z1 = e1t,  alpha = thetad' - cb1 z1,  z2 = thetadot - alpha = e2t + cb1 z1
//   u2 = (1/g) [thetad'' - cb1 e2t - z1 - cb2 z2 - fhat_t - ks sw(z2)]
//   V = z1^2/2 + z2^2/2  ->  V' = -cb1 z1^2 - cb2 z2^2 + z2 (d_t - fhat_t) - ks z2 sw(z2)
// RBF networks, one per axis i in (x, y, theta), inputs q_i = (e1_i / e_scale_i, e2_i / v_scale_i):
//   fhat_i = sum_j W_ij h_ij,  h_ij = exp(-|q_i - c_j|^2 / (2 b_ij^2))
//   centres c_j on a grid x grid lattice over [-1, 1]^2; initial widths b0; W = 0
// Adaptation (Euler, sigma-modification, projection):
//   W_i' = gamma (r_i h_i - leak W_i),  r_x = eta1 s1, r_y = eta2 s1, r_theta = z2
//   b_ij' = gamma_b r_i W_ij h_ij |q_i - c_j|^2 / b_ij^3     (gradient of fhat in b)
//   W clipped to [-w_max, w_max], b to [b_min, b_max].
#pragma once

#include <vector>

#include "controller.h"
#include "hierarchy.h"

namespace wmr {

struct AbhsmcParams {
  double c1 = 2.0, c4 = 2.0;   // [1/s]
  SecondLayerParams second_layer;
  double cb1 = 3.0, cb2 = 3.0;  // backstepping gains [1/s]
  double ks = 0.5;              // robust heading gain [rad/s^2]
  Switching switching;
  int grid = 5;                 // nodes per input dimension (grid^2 nodes per axis)
  double e_scale = 0.5;         // [m] position error at the lattice edge
  double v_scale = 0.5;         // [m/s]
  double theta_scale = 0.5;     // [rad]
  double omega_scale = 1.0;     // [rad/s]
  double width = 0.5;           // initial b (in scaled units)
  double gamma = 5.0;           // weight adaptation rate
  double gamma_b = 0.5;         // width adaptation rate
  double leak = 0.01;
  double w_max = 10.0;          // [m/s^2] or [rad/s^2]
  double b_min = 0.1, b_max = 2.0;
  bool use_observer = false;    // the FTDO estimate is compensated too (the family has none)

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(c1), Positive(), "1/s");
    a.Num(WMR_NVP(c4), Positive(), "1/s");
    a.Section(WMR_NVP(second_layer));
    a.Num(WMR_NVP(cb1), Positive(), "1/s");
    a.Num(WMR_NVP(cb2), Positive(), "1/s");
    a.Num(WMR_NVP(ks), NonNegative(), "rad/s^2");
    a.Section(WMR_NVP(switching));
    a.Int(WMR_NVP(grid), 1, 8);
    a.Num(WMR_NVP(e_scale), Positive(), "m");
    a.Num(WMR_NVP(v_scale), Positive(), "m/s");
    a.Num(WMR_NVP(theta_scale), Positive(), "rad");
    a.Num(WMR_NVP(omega_scale), Positive(), "rad/s");
    a.Num(WMR_NVP(width), Positive(), "", "initial RBF width b, in scaled units");
    a.Num(WMR_NVP(gamma), NonNegative(), "", "weight adaptation rate");
    a.Num(WMR_NVP(gamma_b), NonNegative(), "", "width adaptation rate");
    a.Num(WMR_NVP(leak), NonNegative());
    a.Num(WMR_NVP(w_max), Positive(), "m/s^2 or rad/s^2");
    a.Num(WMR_NVP(b_min), Positive());
    a.Num(WMR_NVP(b_max), Positive());
    a.Require(b_max >= b_min, "b_max", "must be >= b_min (" + FormatDouble(b_min) + "), got " + FormatDouble(b_max), "b_min");
    a.Bool(WMR_NVP(use_observer));
  }
};

class Abhsmc final : public Controller {
 public:
  using Params = AbhsmcParams;
  static constexpr const char* kName = "abhsmc";
  static constexpr const char* kLabel = "ABHSMC";
  static constexpr const char* kColor = "#009e73";  // Okabe-Ito bluish green
  static constexpr const char* kSummary = "adaptive backstepping hierarchical SMC with an RBF network estimator (baseline)";
  // searched by tools/tune.py, log-uniform around each default (configs/TUNING.md)
  static constexpr const char* kTuned[] = {"c1", "c4", "second_layer.k1_s1", "second_layer.k2_s1", "cb1", "cb2", "ks", "gamma", "gamma_b"};

  Abhsmc(const Params& p, const RobotParams& nominal);
  std::string Name() const override { return kName; }
  Inputs Compute(const ControlContext& c) override;
  bool UsesObserver() const override { return p_.use_observer; }
  double SecondLayerDenominator() const override { return den_ratio_; }
  void Log(LogWriter& w) const override;

 private:
  double den_ratio_ = std::numeric_limits<double>::quiet_NaN();
  AbhsmcParams p_;
  RobotParams robot_;
  std::vector<double> cx_, cy_;           // lattice centres
  std::vector<double> w_[3], b_[3];       // weights, widths per axis
  std::vector<double> h_, dist2_;         // scratch: activations, |q - c_j|^2 (3 x nodes)
  double fhat_[3] = {0, 0, 0};
  double s1_ = 0, z2_ = 0;
};

}  // namespace wmr
