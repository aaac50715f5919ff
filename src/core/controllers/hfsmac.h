// HFSMAC baseline: hierarchical fuzzy sliding-mode adaptive control with PI-type first-layer
// surfaces and Fourier-series approximation of the lumped uncertainty, rebuilt as a faithful
// member of the family of Wu and Karkoub (Int. J. Fuzzy Systems, 2019), whose equations and
// gains are not available here (docs/paper-notes.md section 7). No observer in the family: the Fourier
// series is its uncertainty estimator; with use_observer (for the factorial comparison) the
// FTDO estimate dhat is compensated beside fhat in a_x, a_y and u2.
//
// First layer, PI-type surfaces (I_e = integral of e1):
//   sigma_x = e2x + lp_x e1x + li_x I_ex,   sigma_y = e2y + lp_y e1y + li_y I_ey
//   sigma_x' = e2x' + lp_x e2x + li_x e1x
// Lumped uncertainty per axis by a truncated Fourier series in time (function approximation
// technique, Huang and Chien):
//   fhat(t) = W^T z(t),  z = [1, cos(w0 t), sin(w0 t), ..., cos(N w0 t), sin(N w0 t)]
// Equivalent accelerations (g times u_eq, as in hierarchy.h):
//   a_x = xd'' - f1 - fhat_x - lp_x e2x - li_x e1x,   a_y likewise
// Second layer s1 = eta1 sigma_x + eta2 sigma_y with the fuzzy reaching law
//   s1' = -k1 s1 - k2 F(s1 / phi_s1)
// Heading, PI-type surface s2 = e2t + lp_t e1t + li_t I_et, and
//   u2 = (1/g)[thetad'' - fhat_t - lp_t e2t - li_t e1t - k1s2 s2 - k2s2 F(s2 / phi_s2)]
// Adaptation from V = s1^2/2 + s2^2/2 + sum W~^T W~ /(2 gamma) (s1' contains
// eta1 (d_x - fhat_x) + eta2 (d_y - fhat_y)):
//   W_x' = gamma (eta1 s1 z - leak W_x),  W_y' = gamma (eta2 s1 z - leak W_y),
//   W_t' = gamma (s2 z - leak W_t)
// with sigma-modification leakage, and two standard remedies of adaptive control (Ioannou and
// Sun, Robust Adaptive Control, ch. 8), both on by default:
// - projection: each axis' weight vector is projected onto the ball |W| <= estimate_max /
//   sqrt(N + 1) (estimate_max_theta for the heading), so |fhat| <= |W| |z| <= estimate_max,
//   since |z| = sqrt(N + 1); the per-weight clip it replaces let |fhat| reach (2N + 1) w_max;
// - no adaptation while a wheel saturates (freeze_when_saturated): the step computed in
//   Compute is applied in Applied() only if the commanded torques were realised, so the
//   estimator does not learn the actuator limit as a disturbance.
//
// The fuzzy switching F: one input (s normalised by phi), five triangular membership
// functions NB, NS, ZE, PS, PB centred at -1, -0.5, 0, 0.5, 1 (half-width 0.5; the outer two
// saturate beyond +-1), rules "IF s is X THEN F is X" with singleton consequents -1, -0.8, 0,
// 0.8, 1, centre-of-gravity defuzzification. With triangular sets that overlap by halves the
// result is piecewise linear: slope 1.6 for |s| < 0.5, 0.4 up to |s| = 1, saturated at +-1
// beyond: a boundary layer with a steep core, odd and continuous.
#pragma once

#include <vector>

#include "controller.h"
#include "hierarchy.h"

namespace wmr {

struct HfsmacParams {
  double lp_x = 2.0, li_x = 1.0;  // [1/s], [1/s^2]: s^2 + lp s + li critically damped
  double lp_y = 2.0, li_y = 1.0;
  SecondLayerParams second_layer;        // k1_s1, k2_s1 (fuzzy gain), weights
  double phi_s1 = 0.1;            // fuzzy input scale of s1
  double lp_t = 4.0, li_t = 4.0;  // heading PI surface, critically damped
  double k1_s2 = 4.0;             // [1/s]
  double k2_s2 = 0.5;             // [rad/s^2] fuzzy gain
  double phi_s2 = 0.1;
  int harmonics = 10;             // N
  double base_omega = 0.5;        // w0 [rad/s]: harmonics up to N w0 = 5 rad/s
  double gamma = 2.0;             // adaptation rate
  double leak = 0.01;             // sigma-modification
  double estimate_max = 5.0;        // |fhat_x|, |fhat_y| bound [m/s^2] (the wheels give at most ~6.8)
  double estimate_max_theta = 20.0; // |fhat_theta| bound [rad/s^2] (at most ~34 from the wheels)
  bool freeze_when_saturated = true;
  bool use_observer = false;        // the FTDO estimate is compensated too (the family has none)
  double integral_limit = 1.0;    // anti-windup bound on each integral of e1 [m s], [rad s]

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(lp_x), Positive(), "1/s");
    a.Num(WMR_NVP(li_x), NonNegative(), "1/s^2");
    a.Num(WMR_NVP(lp_y), Positive(), "1/s");
    a.Num(WMR_NVP(li_y), NonNegative(), "1/s^2");
    a.Section(WMR_NVP(second_layer));
    a.Num(WMR_NVP(phi_s1), Positive(), "", "fuzzy input scale of s1");
    a.Num(WMR_NVP(lp_t), Positive(), "1/s");
    a.Num(WMR_NVP(li_t), NonNegative(), "1/s^2");
    a.Num(WMR_NVP(k1_s2), Positive(), "1/s");
    a.Num(WMR_NVP(k2_s2), NonNegative(), "rad/s^2");
    a.Num(WMR_NVP(phi_s2), Positive(), "", "fuzzy input scale of s2");
    a.Int(WMR_NVP(harmonics), 0, 100);
    a.Num(WMR_NVP(base_omega), Positive(), "rad/s");
    a.Num(WMR_NVP(gamma), NonNegative(), "", "adaptation rate");
    a.Num(WMR_NVP(leak), NonNegative(), "", "sigma-modification");
    a.Num(WMR_NVP(estimate_max), Positive(), "m/s^2", "bound of |fhat_x|, |fhat_y| (weight projection)");
    a.Num(WMR_NVP(estimate_max_theta), Positive(), "rad/s^2", "bound of |fhat_theta|");
    a.Bool(WMR_NVP(freeze_when_saturated));
    a.Bool(WMR_NVP(use_observer));
    a.Num(WMR_NVP(integral_limit), Positive(), "m s or rad s", "anti-windup bound on each integral of e1");
  }
};

// The fuzzy switching function F(s) (header comment).
double FuzzySwitch(double s);

class Hfsmac final : public Controller {
 public:
  using Params = HfsmacParams;
  static constexpr const char* kName = "hfsmac";
  static constexpr const char* kLabel = "HFSMAC";
  static constexpr const char* kColor = "#0072b2";  // Okabe-Ito blue
  static constexpr const char* kSummary = "hierarchical fuzzy sliding mode with a Fourier-series adaptive estimator (baseline)";
  // searched by tools/tune.py, log-uniform around each default (configs/TUNING.md)
  static constexpr const char* kTuned[] = {"lp_x", "li_x", "lp_y", "li_y", "second_layer.k1_s1", "second_layer.k2_s1", "lp_t", "li_t", "k1_s2", "k2_s2", "gamma", "leak"};

  Hfsmac(const Params& p, const RobotParams& nominal);
  std::string Name() const override { return kName; }
  Inputs Compute(const ControlContext& c) override;
  bool UsesObserver() const override { return p_.use_observer; }
  void Applied(const Inputs& applied) override;
  double SecondLayerDenominator() const override { return den_ratio_; }
  void Log(LogWriter& w) const override;

 private:
  double den_ratio_ = std::numeric_limits<double>::quiet_NaN();
  HfsmacParams p_;
  RobotParams robot_;
  std::vector<double> z_, w_[3];  // basis and weights per axis
  double integral_[3] = {0, 0, 0};
  double fhat_[3] = {0, 0, 0};
  double s1_ = 0, s2_ = 0;
  std::vector<double> dw_[3];    // this step's adaptation, applied in Applied()
  Inputs commanded_{0, 0};
};

}  // namespace wmr
