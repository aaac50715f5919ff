// Kanayama's kinematic tracking law (Kanayama, Kimura, Miyazaki, Noguchi, ICRA 1990) with
// Fierro and Lewis's backstepping from velocities to torques (J. Robotic Systems 14(3), 1997).
// The classic reference for nonholonomic tracking: it corrects offsets across the path by
// construction, which the paper's hierarchical SMC structure cannot.
//
// Robot-frame errors of the reference point, reference minus robot (Kanayama's sign; the base
// columns ex, ey, etheta are robot minus reference, world frame):
//   e_x =  cos(th) (x_r - x) + sin(th) (y_r - y)       (ahead of the robot > 0)
//   e_y = -sin(th) (x_r - x) + cos(th) (y_r - y)       (left of the robot > 0)
//   e_th = wrap(th_r - th)
// Reference speeds: v_r = |(x_r', y_r')|, w_r = th_r' = (x_r' y_r'' - y_r' x_r'')/v_r^2, and
// w_r' = th_r'' (RefSample carries both; reference.h computes th_r'' from the jerk), so the
// feedforward is analytic, no finite difference. Guard: for v_r < kMinRefSpeed the reference
// has no usable heading and w_r = w_r' = 0 (every feedback term below vanishes with v_r too).
// v_r' = (x_r' x_r'' + y_r' y_r'')/v_r, bounded by |p_r''|; at v_r = 0, |p_r''| (start from rest).
//
// Kinematics, v = x' cos + y' sin (forward), w = th', v_lat = x' sin - y' cos (0 under the
// no-slip constraint):
//   e_x'  =  w e_y + v_r cos(e_th) - v
//   e_y'  = -w e_x + v_r sin(e_th) + v_lat
//   e_th' =  w_r - w
// (computed exactly from the measured velocities, so also with slip). With lateral guidance
// (guidance.h, off in the paper's structure) the runner turns th_r and th_r' towards the path:
// e_th is then the error to that heading, which is no longer the direction of (x_r', y_r'):
// the error derivatives stay exact, the Lyapunov argument below does not cover that case.
//
// Kinematic law (Kanayama):
//   v_c = v_r cos(e_th) + kx e_x
//   w_c = w_r + v_r (ky e_y + kth sin(e_th))
// With V = (e_x^2 + e_y^2)/2 + (1 - cos(e_th))/ky and (v, w) = (v_c, w_c), v_lat = 0:
//   V' = e_x (v_r cos(e_th) - v) + e_y v_r sin(e_th) + sin(e_th) (w_r - w)/ky
//      = -kx e_x^2 - (kth/ky) v_r sin^2(e_th)  <= 0    (the w e_x e_y terms cancel)
// (convergence for v_r > 0 with v_r, w_r and their derivatives bounded). Linearised on a
// straight path the lateral error obeys e_y'' + v_r kth e_y' + v_r^2 ky e_y = 0: natural
// frequency v_r sqrt(ky), damping kth / (2 sqrt(ky)).
//
// Backstepping (Fierro-Lewis): velocity errors e_v = v_c - v, e_w = w_c - w. Then
//   V' = -kx e_x^2 - (kth/ky) v_r sin^2(e_th) + e_x e_v + sin(e_th) e_w / ky.
// Desired accelerations
//   a_v = v_c' + k4 e_v + kc e_x
//   a_w = w_c' + k5 e_w + kc sin(e_th)
// give e_v' = -k4 e_v - kc e_x, e_w' = -k5 e_w - kc sin(e_th), and with
//   W = V + e_v^2 / (2 kc) + e_w^2 / (2 kc ky)
//   W' = -kx e_x^2 - (kth/ky) v_r sin^2(e_th) - (k4/kc) e_v^2 - (k5/(kc ky)) e_w^2 <= 0.
// Fierro and Lewis print u = v_c' + K4 (v_c - v) with K4 diagonal, here diag(k4, k5): kc = 0.
// Chosen: kc > 0 by default, the cross terms that cancel e_x e_v and sin(e_th) e_w / ky, so one
// Lyapunov function covers the whole loop; kc = 0 keeps the published law (then a cascade:
// e_v, e_w decay exponentially on the nominal model and drive the kinematic loop as a
// vanishing input).
//   v_c' = v_r' cos(e_th) - v_r sin(e_th) e_th' + kx e_x'
//   w_c' = w_r' + v_r' (ky e_y + kth sin(e_th)) + v_r (ky e_y' + kth cos(e_th) e_th')
// use the error derivatives above (velocities only: no algebraic loop through u).
//
// Map to u1, u2 through model.h. v' = cos x'' + sin y'' + th' (-sin x' + cos y'); with
// x'' = f1 + g1 u1 + d_x, y'' = f2 + g2 u1 + d_y and f1 = -th' v sin, f2 = th' v cos:
//   cos f1 + sin f2 = -th' v sin cos + th' v sin cos = 0    (the f-terms cancel along the heading)
//   cos g1 + sin g2 = 1/(r m)
// so v' = u1/(r m) + d_v - th' v_lat, d_v = d_x cos + d_y sin; and w' = g_th u2 + d_th. Hence
//   u1 = r m (a_v + th' v_lat - dhat_v),   u2 = (a_w - dhat_th) / g_th
// with dhat_v = dhat_x cos(th) + dhat_y sin(th), dhat_th the FTDO estimate when use_observer
// (the runner passes zeros otherwise; the published law has no observer).
#pragma once

#include <string>
#include <vector>

#include "controller.h"
#include "mathutil.h"
#include "params.h"
#include "types.h"

namespace wmr {

// Defaults for the paper's speeds (v_r 0.2 to 0.35 m/s): lateral natural frequency
// v_r sqrt(ky) = 1.0 to 1.75 rad/s, critically damped (kth = 2 sqrt(ky)); the velocity loops
// (k4, k5) five times faster than kx; kc a mild cross term. Not tuned (tools/tune.py does that).
struct KanayamaParams {
  double kx = 2.0;    // [1/s] along-track error
  double ky = 25.0;   // [1/m^2] cross-track error
  double kth = 10.0;  // [1/m] heading error
  double k4 = 10.0;   // [1/s] forward-speed loop
  double k5 = 10.0;   // [1/s] yaw-rate loop
  double kc = 1.0;    // [1/s^2] backstepping cross terms, 0 = Fierro-Lewis as printed
  bool use_observer = false;

  template <class A>
  void Serialize(A& a) {
    a.Num(WMR_NVP(kx), Positive(), "1/s", "along-track error");
    a.Num(WMR_NVP(ky), Positive(), "1/m^2", "cross-track error");
    a.Num(WMR_NVP(kth), Positive(), "1/m", "heading error");
    a.Num(WMR_NVP(k4), Positive(), "1/s", "forward-speed loop");
    a.Num(WMR_NVP(k5), Positive(), "1/s", "yaw-rate loop");
    a.Num(WMR_NVP(kc), NonNegative(), "1/s^2", "backstepping cross terms, 0 = Fierro-Lewis as printed");
    a.Bool(WMR_NVP(use_observer));
  }
};

class Kanayama final : public Controller {
 public:
  using Params = KanayamaParams;
  static constexpr const char* kName = "kanayama";
  static constexpr const char* kLabel = "Kanayama + backstepping";
  static constexpr const char* kColor = "#e69f00";  // Okabe-Ito orange
  static constexpr const char* kSummary =
      "Kanayama's kinematic tracking law, backstepped to torques as Fierro and Lewis (no SMC)";
  static constexpr const char* kTuned[] = {"kx", "ky", "kth", "k4", "k5", "kc"};
  // Below this reference speed [m/s] the reference heading rate is not used (header comment).
  static constexpr double kMinRefSpeed = 1e-3;

  Kanayama(const Params& p, const RobotParams& nominal) : p_(p), robot_(nominal) {}
  std::string Name() const override { return kName; }
  Inputs Compute(const ControlContext& c) override;
  bool UsesObserver() const override { return p_.use_observer; }
  void Log(LogWriter& w) const override;

 private:
  Params p_;
  RobotParams robot_;
  // of the last Compute, for the log
  double ex_ = 0, ey_ = 0, eth_ = 0, vc_ = 0, wc_ = 0;
};

}  // namespace wmr
