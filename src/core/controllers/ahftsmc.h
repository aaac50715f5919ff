// The paper's controller: adaptive hierarchical fast-terminal sliding mode control (AHFTSMC),
// section 2.2, with the FTDO estimate (7) fed into the laws and neuro-adaptive ("specialised
// learning") tuning of the surface coefficients, (33)-(36).
//
// Position, underactuated (HFTSMC). Errors e1 = q - q_d, e2 = q' - q_d'.
//   (15) sigma_x = e2x + c1 e1x + c2 sig^ax(e1x) + c3 T_bx(e1x)
//        sigma_y = e2y + c4 e1y + c5 sig^ay(e1y) + c6 T_by(e1y)
//   T_b is sig^b with the C1 patch of math.h for |e| < phi (docs/paper-notes.md section 3).
//   (16) with the chain rule the paper omits:
//        sigma_x' = e2x' + c1 e2x + c2 ax |e1x|^(ax-1) e2x + c3 T_b'(e1x) e2x
//   (17) multiplied by g1 (no division by g1 = cos(theta)/(r m), which vanishes):
//        a_x = g1 u_eq^x = xd'' - f1 - dhat_x - c1 e2x - c2 ax|e1x|^(ax-1) e2x
//                         - c3 T_b'(e1x) e2x - kx sw(sigma_x)
//   (19), (22), (24): second layer, hierarchy.h.
//
// Heading, fully actuated (FTSMC), g = L/(r J):
//   (29) s2 = e2t + c7 e1t + c8 sig^at(e1t) + c9 T_bt(e1t)
//   (32) u2 = (1/g) [thetad'' - dhat_theta - c7 e2t - c8 at|e1t|^(at-1) e2t - c9 T_bt'(e1t) e2t
//                    - k1s2 s2 - k_theta sw(s2)]
//        ((30), (32) print |e1'| where e1 is meant, and omit the factor e2t).
//
// Adaptation, steepest descent on E = e1^2/2 per axis (33) with the chain rule (34):
//   dE/dc_i = e1 * J * du_eq/dsigma * dsigma/dc_i,  du_eq/dsigma = -(k/g) sw'(sigma)
//   dE/dk   = e1 * J * du_eq/dk,                     du_eq/dk     = -(1/g) sw(sigma)
// so, for x (35) and by the same pattern for y and theta ((36) is garbled in the source):
//   k_x' = w e1x J_x (1/g1) sw(sigma_x)
//   c_i' = w J_x (1/g1) k_x sw'(sigma_x) e1x dsigma_x/dc_i,
//          dsigma/dc1 = e1, dsigma/dc2 = sig^a(e1), dsigma/dc3 = T_b(e1)
// The products e1 * dsigma/dc_i are e1^2, |e1|^(a+1), e1 T_b(e1) >= 0: (35) prints an extra
// sign(e1) on the c2, c3 laws, which the chain rule does not give; it is not copied.
// Decisions the paper leaves open:
// - sw' is the derivative of the switching function in use: sech^2(s/b)/b for tanh with
//   boundary b; for sign, the paper's sech^2(s) (its gradient of tanh(s)).
// - J = sign(Delta q / Delta u_eq) from the last control step's differences (`difference`,
//   the paper's rule), held at its last value while either difference is zero, starting from
//   the model's sign(g); or `model`: J = sign(g) always. u_eq^x = a_x / g1 only enters through
//   its sign here: sign(Delta u_eq) is taken of the regularised a_x g1 / (g1^2 + delta^2).
// - 1/g1 and 1/g2 are regularised as g/(g^2 + delta^2), delta = min_denominator / (r m), so
//   the learning rate does not explode where cos(theta) or sin(theta) -> 0.
// - every adaptive gain is projected (clipped) after each Euler step onto
//   [g0 / bound_ratio, g0 * bound_ratio] around its initial value g0 > 0: positive, bounded.
#pragma once

#include "controller.h"
#include "hierarchy.h"

namespace wmr {

enum class JacobianEstimate { kDifference, kModel };

struct AdaptationParams {
  bool enabled = true;
  double rate = 0.5;         // omega, learning rate [-]
  double bound_ratio = 10.0; // gains stay within [g0/ratio, g0*ratio]
  JacobianEstimate jacobian = JacobianEstimate::kDifference;

  template <class A>
  void Serialize(A& a) {
    static const Names<JacobianEstimate> jacobians = {{"difference", JacobianEstimate::kDifference},
                                                      {"model", JacobianEstimate::kModel}};
    a.Bool(WMR_NVP(enabled));
    a.Num(WMR_NVP(rate), NonNegative(), "", "learning rate omega");
    a.Num(WMR_NVP(bound_ratio), AtLeastOne(), "", "gains stay in [g0/ratio, g0*ratio]");
    a.Enum(WMR_NVP(jacobian), jacobians);
  }
};

struct AhftsmcParams {
  // first layer, initial values c_{i,0}; Table 2 fixes c2 = c3 = c5 = c6 = 2.5, alpha_x = 2.1
  double c1 = 2.0, c2 = 2.5, c3 = 2.5;  // [1/s], [m^(1-ax)/s], [m^(1-bx)/s]
  double c4 = 2.0, c5 = 2.5, c6 = 2.5;
  double alpha_x = 2.1, beta_x = 0.7;   // alpha >= 1, 0.5 < beta < 1 (docs/paper-notes.md section 3)
  double alpha_y = 2.1, beta_y = 0.7;
  double kx = 0.5, ky = 0.5;            // k_{x,0}, k_{y,0} [m/s^2]
  SecondLayerParams second_layer;
  // heading; Table 2 fixes c8 = 1.2
  double c7 = 4.0, c8 = 1.2, c9 = 1.2;
  double alpha_theta = 2.1, beta_theta = 0.7;
  double k1_s2 = 4.0;                   // [1/s]
  double k_theta = 0.5;                 // k_{theta,0} [rad/s^2]
  double phi = 0.02;                    // singularity patch half-width [m] / [rad]
  Switching switching;
  bool use_observer = true;
  AdaptationParams adaptation;

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(c1), Positive(), "1/s", "initial value c1,0");
    a.Num(WMR_NVP(c2), Positive(), "m^(1-alpha_x)/s");
    a.Num(WMR_NVP(c3), Positive(), "m^(1-beta_x)/s");
    a.Num(WMR_NVP(c4), Positive(), "1/s");
    a.Num(WMR_NVP(c5), Positive(), "m^(1-alpha_y)/s");
    a.Num(WMR_NVP(c6), Positive(), "m^(1-beta_y)/s");
    a.Num(WMR_NVP(alpha_x), AtLeastOne());
    a.Num(WMR_NVP(beta_x), OpenUnit());
    a.Num(WMR_NVP(alpha_y), AtLeastOne());
    a.Num(WMR_NVP(beta_y), OpenUnit());
    a.Num(WMR_NVP(kx), Positive(), "m/s^2");
    a.Num(WMR_NVP(ky), Positive(), "m/s^2");
    a.Section(WMR_NVP(second_layer));
    a.Num(WMR_NVP(c7), Positive(), "1/s");
    a.Num(WMR_NVP(c8), Positive(), "rad^(1-alpha_theta)/s");
    a.Num(WMR_NVP(c9), Positive(), "rad^(1-beta_theta)/s");
    a.Num(WMR_NVP(alpha_theta), AtLeastOne());
    a.Num(WMR_NVP(beta_theta), OpenUnit());
    a.Num(WMR_NVP(k1_s2), Positive(), "1/s");
    a.Num(WMR_NVP(k_theta), Positive(), "rad/s^2");
    a.Num(WMR_NVP(phi), NonNegative(), "m or rad", "singularity patch half-width; 0 = off");
    a.Section(WMR_NVP(switching));
    a.Bool(WMR_NVP(use_observer));
    a.Section(WMR_NVP(adaptation));
  }
};

class Ahftsmc final : public Controller {
 public:
  using Params = AhftsmcParams;
  static constexpr const char* kName = "ahftsmc";
  static constexpr const char* kLabel = "AHFTSMC";
  static constexpr const char* kColor = "#d55e00";  // Okabe-Ito vermillion: the proposed law
  static constexpr const char* kSummary = "the paper's neuro-adaptive hierarchical fast-terminal SMC with the FTDO (proposed)";
  // searched by tools/tune.py, log-uniform around each default (configs/TUNING.md)
  static constexpr const char* kTuned[] = {"c1", "c4", "kx", "ky", "second_layer.k1_s1", "second_layer.k2_s1", "c7", "c9", "k1_s2", "k_theta", "adaptation.rate"};

  Ahftsmc(const Params& p, const RobotParams& nominal);
  std::string Name() const override { return kName; }
  Inputs Compute(const ControlContext& c) override;
  bool UsesObserver() const override { return p_.use_observer; }
  double SecondLayerDenominator() const override { return den_ratio_; }
  void Log(LogWriter& w) const override;

  // The adaptive gains, in log order; per axis (x, y, theta) three surface gains and a
  // switching gain: kSurface[axis][i], kSwitch[axis].
  enum Gain { kC1, kC2, kC3, kC4, kC5, kC6, kC7, kC8, kC9, kKx, kKy, kKtheta, kGains };
  static constexpr const char* kGainNames[kGains] = {"c1", "c2", "c3", "c4", "c5", "c6",
                                                     "c7", "c8", "c9", "kx", "ky", "k_theta"};
  static constexpr Gain kSurface[3][3] = {{kC1, kC2, kC3}, {kC4, kC5, kC6}, {kC7, kC8, kC9}};
  static constexpr Gain kSwitch[3] = {kKx, kKy, kKtheta};
  const double* Gains() const { return k_; }

 private:
  double den_ratio_ = std::numeric_limits<double>::quiet_NaN();
  // sw: the switching value sw(sigma) the law used
  void Adapt(int axis, double e1, double sigma, double sw, double inv_g, double dsig_dc[3], double q,
             double ueq_sign_value, double model_sign, double tau);

  AhftsmcParams p_;
  RobotParams robot_;
  TerminalShape tx_, ty_, tt_;  // terminal terms of x, y, theta
  double k_[kGains];   // current values, by Gain
  double k0_[kGains];  // initial values
  // per axis x, y, theta: last position and u_eq value for the Jacobian estimate
  double last_q_[3] = {0, 0, 0}, last_u_[3] = {0, 0, 0}, jac_[3] = {1, 1, 1};
  bool have_last_ = false;
  double s1_ = 0, s2_ = 0, sx_ = 0, sy_ = 0;
};

}  // namespace wmr
