// Kanayama + Fierro-Lewis backstepping (controllers/kanayama.h) at fixed states against values
// derived by hand from the header, the map to u1, u2 checked through model.h, and closed loops
// on the paper's scenarios. The expected values use the unicycle form of the error dynamics
// (v_r cos(e_th), v_r sin(e_th)); the law computes them from the world-frame velocities.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "kanayama.h"
#include "law_support.h"
#include "model.h"
#include "runner.h"
#include "scenario_yaml.h"
#include "test_support.h"

namespace wmr {
namespace {

// Robot(), its constants kM, kJ, kR, kL, kRm, kGt, and kTol, Ctx, Logged: law_support.h
// (Ctx's dt, 0.01 s, is not read by the law); Paper: test_support.h.
using namespace test;

// Gains unlike the defaults, so a swapped gain shows.
KanayamaParams Gains() {
  KanayamaParams p;
  p.kx = 1.5;
  p.ky = 20.0;
  p.kth = 8.0;
  p.k4 = 6.0;
  p.k5 = 9.0;
  p.kc = 0.7;
  p.use_observer = true;
  return p;
}

// A unicycle reference at (x0, y0), heading th, speed v, acceleration a, yaw rate w, yaw
// acceleration al; the sample is consistent (theta = atan2(dy, dx), dtheta = cross / v^2).
RefSample Unicycle(double x0, double y0, double th, double v, double a, double w, double al) {
  const double c = std::cos(th), s = std::sin(th);
  return {x0, y0, th, v * c, v * s, w, a * c - v * w * s, a * s + v * w * c, al};
}

// Forward speed v and lateral slip v_lat along heading th, yaw rate w.
State Moving(double x, double y, double th, double v, double v_lat, double w) {
  const double c = std::cos(th), s = std::sin(th);
  return {x, y, th, v * c + v_lat * s, v * s - v_lat * c, w};
}

// v' and w' the model gives for inputs u (no disturbance): cos x'' + sin y'' + th' (-sin x' +
// cos y'), and theta''.
void ModelAccel(const State& s, const Inputs& u, double* dv, double* dw) {
  const Vec3 a = KnownAccel(NominalTerms(Robot(), s), u);
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  *dv = c * a[0] + sn * a[1] + s.thetadot * (-sn * s.xdot + c * s.ydot);
  *dw = a[2];
}

// ---------------------------------------------------------------------------------------------
// On the reference, moving with it: every error and its derivative is zero, so v_c = v_r,
// w_c = w_r, v_c' = v_r' = a, w_c' = w_r' = al, and the inputs realise the reference
// accelerations: u1 = r m a = 0.1755 N m, u2 = al / g_theta = (r J / L) al = 0.017727 N m.
TEST(KanayamaLaw, OnTheReferenceGivesTheFeedforward) {
  const double v = 0.3, a = 0.2, w = 0.5, al = 0.1;
  const RefSample r = Unicycle(1.0, -0.3, 0.4, v, a, w, al);
  Kanayama ctl(Gains(), Robot());
  const Inputs u = ctl.Compute(Ctx(Moving(1.0, -0.3, 0.4, v, 0.0, w), r));
  EXPECT_NEAR(Logged(ctl, "ex_robot"), 0.0, kTol);
  EXPECT_NEAR(Logged(ctl, "ey_robot"), 0.0, kTol);
  EXPECT_NEAR(Logged(ctl, "etheta_robot"), 0.0, kTol);
  EXPECT_NEAR(Logged(ctl, "v_c"), v, kTol);
  EXPECT_NEAR(Logged(ctl, "w_c"), w, kTol);
  EXPECT_NEAR(u.u1, kRm * a, kTol);
  EXPECT_NEAR(u.u2, kR * kJ / kL * al, kTol);
  // the straight line at constant speed needs no torque
  Kanayama line(Gains(), Robot());
  const Inputs z = line.Compute(Ctx(Moving(0.5, 0.5, kPi / 4, 0.35, 0, 0), Unicycle(0.5, 0.5, kPi / 4, 0.35, 0, 0, 0)));
  EXPECT_NEAR(z.u1, 0.0, kTol);
  EXPECT_NEAR(z.u2, 0.0, kTol);
}

// Straight reference along +x at v_r = 0.3; the robot d = 0.1 m to its right (so the reference
// is to the robot's left: e_y = +0.1), heading 0, at v_r. Then e_x = e_th = 0 and every error
// derivative is zero; w_c = v_r ky e_y = 0.3 * 20 * 0.1 = 0.6 rad/s (turn left, towards it),
// v_c = v_r, a_v = 0, a_w = k5 w_c = 5.4 rad/s^2, u2 = 5.4 / g_theta > 0 (right wheel harder).
TEST(KanayamaLaw, LateralOffsetTurnsTowardsThePath) {
  const double vr = 0.3, d = 0.1;
  Kanayama ctl(Gains(), Robot());
  const Inputs u = ctl.Compute(Ctx(Moving(2.0, -d, 0.0, vr, 0, 0), Unicycle(2.0, 0.0, 0.0, vr, 0, 0, 0)));
  EXPECT_NEAR(Logged(ctl, "ey_robot"), d, kTol);
  EXPECT_NEAR(Logged(ctl, "v_c"), vr, kTol);
  EXPECT_NEAR(Logged(ctl, "w_c"), 0.6, kTol);
  EXPECT_NEAR(u.u1, 0.0, kTol);
  EXPECT_NEAR(u.u2, 9.0 * 0.6 / kGt, kTol);
  EXPECT_GT(u.u2, 0.0);
  // mirrored: the robot left of the path turns right
  Kanayama m(Gains(), Robot());
  const Inputs um = m.Compute(Ctx(Moving(2.0, d, 0.0, vr, 0, 0), Unicycle(2.0, 0.0, 0.0, vr, 0, 0, 0)));
  EXPECT_NEAR(um.u2, -u.u2, kTol);
}

// The robot on the reference point but headed phi = 0.2 rad to the right of it, moving at v_r
// along its own heading, w = 0 (reference straight along +x). e_x = e_y = 0, e_th = phi;
//   e_x' = v_r (cos phi - 1), e_y' = v_r sin phi, e_th' = 0
//   v_c = v_r cos phi,  w_c = v_r kth sin phi  (> 0: turn left, back onto the heading)
//   v_c' = kx v_r (cos phi - 1),  w_c' = v_r ky e_y' = ky v_r^2 sin phi
//   a_v = (kx + k4) v_r (cos phi - 1)  (< 0: slow down while misaligned)
//   a_w = (ky v_r^2 + k5 v_r kth + kc) sin phi
TEST(KanayamaLaw, HeadingOffsetTurnsBackAndSlows) {
  const double vr = 0.3, phi = 0.2;
  Kanayama ctl(Gains(), Robot());
  const Inputs u = ctl.Compute(Ctx(Moving(1.0, 1.0, -phi, vr, 0, 0), Unicycle(1.0, 1.0, 0.0, vr, 0, 0, 0)));
  EXPECT_NEAR(Logged(ctl, "etheta_robot"), phi, kTol);
  EXPECT_NEAR(Logged(ctl, "v_c"), vr * std::cos(phi), kTol);
  EXPECT_NEAR(Logged(ctl, "w_c"), vr * 8.0 * std::sin(phi), kTol);
  const double av = (1.5 + 6.0) * vr * (std::cos(phi) - 1.0);
  const double aw = (20.0 * vr * vr + 9.0 * vr * 8.0 + 0.7) * std::sin(phi);
  EXPECT_NEAR(u.u1, kRm * av, kTol);
  EXPECT_NEAR(u.u2, aw / kGt, kTol);
  EXPECT_LT(u.u1, 0.0);
  EXPECT_GT(u.u2, 0.0);
}

// A general state: every error nonzero, turning and accelerating reference, lateral slip
// v_lat = 0.02 m/s (which the constraint would forbid; the law's derivatives account for it).
RefSample FixedRef() { return Unicycle(1.0, 0.5, 0.3, 0.3, 0.1, 0.4, -0.2); }
State FixedState() { return Moving(1.05, 0.47, 0.45, 0.25, 0.02, 0.2); }

struct Hand {
  double ex, ey, eth, vc, wc, av, aw;
};
Hand HandDerivation(const KanayamaParams& p) {
  const RefSample r = FixedRef();
  const State s = FixedState();
  const double vr = 0.3, dvr = 0.1, wr = 0.4, dwr = -0.2, v = 0.25, v_lat = 0.02, w = 0.2;
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  Hand h;
  h.ex = c * (r.x - s.x) + sn * (r.y - s.y);
  h.ey = -sn * (r.x - s.x) + c * (r.y - s.y);
  h.eth = r.theta - s.theta;  // -0.15, no wrap needed
  const double dex = w * h.ey + vr * std::cos(h.eth) - v;
  const double dey = -w * h.ex + vr * std::sin(h.eth) + v_lat;
  const double deth = wr - w;
  h.vc = vr * std::cos(h.eth) + p.kx * h.ex;
  h.wc = wr + vr * (p.ky * h.ey + p.kth * std::sin(h.eth));
  const double dvc = dvr * std::cos(h.eth) - vr * std::sin(h.eth) * deth + p.kx * dex;
  const double dwc = dwr + dvr * (p.ky * h.ey + p.kth * std::sin(h.eth)) +
                     vr * (p.ky * dey + p.kth * std::cos(h.eth) * deth);
  h.av = dvc + p.k4 * (h.vc - v) + p.kc * h.ex;
  h.aw = dwc + p.k5 * (h.wc - w) + p.kc * std::sin(h.eth);
  return h;
}

// The inputs realise the desired (a_v, a_w) through the model: v' and w' computed from
// KnownAccel (model.h) with the law's u equal the hand-derived a_v, a_w.
TEST(KanayamaLaw, FixedStateRealisesTheDesiredAccelerations) {
  Kanayama ctl(Gains(), Robot());
  const State s = FixedState();
  const Inputs u = ctl.Compute(Ctx(s, FixedRef()));
  const Hand h = HandDerivation(Gains());
  EXPECT_NEAR(Logged(ctl, "ex_robot"), h.ex, kTol);
  EXPECT_NEAR(Logged(ctl, "ey_robot"), h.ey, kTol);
  EXPECT_NEAR(Logged(ctl, "etheta_robot"), h.eth, kTol);
  EXPECT_NEAR(Logged(ctl, "v_c"), h.vc, kTol);
  EXPECT_NEAR(Logged(ctl, "w_c"), h.wc, kTol);
  double dv, dw;
  ModelAccel(s, u, &dv, &dw);
  EXPECT_NEAR(dv, h.av, 1e-12);
  EXPECT_NEAR(dw, h.aw, 1e-12);
  // and directly: u1 = r m (a_v + w v_lat), u2 = a_w / g_theta
  EXPECT_NEAR(u.u1, kRm * (h.av + 0.2 * 0.02), 1e-12);
  EXPECT_NEAR(u.u2, h.aw / kGt, 1e-12);
}

// kc = 0 is Fierro-Lewis as printed: the inputs lose exactly kc e_x and kc sin(e_th).
TEST(KanayamaLaw, CrossTermsAreTheOnlyDifferenceAtKcZero) {
  KanayamaParams p = Gains();
  Kanayama with(p, Robot());
  p.kc = 0.0;
  Kanayama without(p, Robot());
  const Inputs a = with.Compute(Ctx(FixedState(), FixedRef()));
  const Inputs b = without.Compute(Ctx(FixedState(), FixedRef()));
  const Hand h = HandDerivation(Gains());
  EXPECT_NEAR(a.u1 - b.u1, kRm * 0.7 * h.ex, 1e-12);
  EXPECT_NEAR(a.u2 - b.u2, 0.7 * std::sin(h.eth) / kGt, 1e-12);
}

// A reference a full turn ahead (theta unwrapped) is the same heading error.
TEST(KanayamaLaw, HeadingErrorIsWrapped) {
  RefSample r = FixedRef();
  Kanayama a(Gains(), Robot()), b(Gains(), Robot());
  const Inputs u = a.Compute(Ctx(FixedState(), r));
  r.theta += 2 * kPi;
  const Inputs w = b.Compute(Ctx(FixedState(), r));
  EXPECT_NEAR(w.u1, u.u1, 1e-12);
  EXPECT_NEAR(w.u2, u.u2, 1e-12);
  EXPECT_NEAR(Logged(b, "etheta_robot"), -0.15, 1e-12);
}

// A reference at rest has no usable heading rate: w_r, w_r' are ignored (here deliberately
// nonzero), v_r' = |p_r''| = 0.5 (starting from rest along heading 0). Robot on it, at rest:
// every error zero, v_c = w_c = 0, a_v = v_r' = 0.5, a_w = 0.
TEST(KanayamaLaw, ReferenceAtRestIgnoresItsHeadingRate) {
  const RefSample r{0.3, 0.4, 0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 2.0};
  Kanayama ctl(Gains(), Robot());
  const Inputs u = ctl.Compute(Ctx(State{0.3, 0.4, 0.0, 0, 0, 0}, r));
  EXPECT_NEAR(u.u1, kRm * 0.5, kTol);
  EXPECT_EQ(u.u2, 0.0);
  EXPECT_EQ(Logged(ctl, "w_c"), 0.0);
}

// With use_observer the FTDO estimate is cancelled along the heading and on the yaw:
// u1 shifts by -r m (dhat_x cos th + dhat_y sin th), u2 by -dhat_th / g_theta, so the model's
// v' and w' shift by exactly -dhat_v and -dhat_th.
TEST(KanayamaLaw, ObserverShiftsByTheProjectedEstimate) {
  const State s = FixedState();
  const Vec3 dhat{0.4, -0.3, 0.2};
  Kanayama a(Gains(), Robot()), b(Gains(), Robot());
  ASSERT_TRUE(a.UsesObserver());
  const Inputs u0 = a.Compute(Ctx(s, FixedRef()));
  const Inputs u1 = b.Compute(Ctx(s, FixedRef(), dhat));
  const double dv_hat = 0.4 * std::cos(0.45) - 0.3 * std::sin(0.45);
  EXPECT_NEAR(u1.u1 - u0.u1, -kRm * dv_hat, 1e-12);
  EXPECT_NEAR(u1.u2 - u0.u2, -0.2 / kGt, 1e-12);
  double dv0, dw0, dv1, dw1;
  ModelAccel(s, u0, &dv0, &dw0);
  ModelAccel(s, u1, &dv1, &dw1);
  EXPECT_NEAR(dv1 - dv0, -dv_hat, 1e-12);
  EXPECT_NEAR(dw1 - dw0, -0.2, 1e-12);
  // the published law has none
  EXPECT_FALSE(Kanayama(KanayamaParams{}, Robot()).UsesObserver());
}

TEST(Kanayama, NamesItselfAndLogsItsErrors) {
  EXPECT_STREQ(Kanayama::kName, "kanayama");
  EXPECT_EQ(Kanayama(KanayamaParams{}, Robot()).Name(), "kanayama");
  EXPECT_EQ(LogNames(Kanayama(KanayamaParams{}, Robot())),
            (std::vector<std::string>{"ex_robot", "ey_robot", "etheta_robot", "v_c", "w_c"}));
}

// ---------------------------------------------------------------------------------------------
// Closed loop, analytic plant, the paper's scenarios (their disturbances; the sine with +30 %
// mass and inertia), default gains, constructed directly.
RunResult RunKanayama(const Scenario& s, KanayamaParams p = {}) {
  auto plant = MakeAnalyticPlant(s);
  Kanayama ctl(p, s.robot);
  return Simulate(s, *plant, ctl);
}

// Position error |(ex, ey)| at the start, at the end and its maximum over the last 5 s.
struct Tail {
  double start, end, last5;
};
Tail PositionTail(const RunResult& r) {
  const auto ex = r.Column("ex"), ey = r.Column("ey"), t = r.Column("t");
  Tail out{std::hypot(ex.front(), ey.front()), std::hypot(ex.back(), ey.back()), 0.0};
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t.back() - 5.0) out.last5 = std::max(out.last5, std::hypot(ex[i], ey[i]));
  return out;
}

RunResult Checked(const Scenario& s, const KanayamaParams& p = {}) {
  RunResult r = RunKanayama(s, p);
  EXPECT_TRUE(r.complete) << r.failure;
  EXPECT_GT(r.RowCount(), 1000u);
  for (double v : r.rows) EXPECT_TRUE(std::isfinite(v));
  std::cout.precision(4);
  std::cout << s.name << " (" << s.initial.x << ", " << s.initial.y << ")" << (p.use_observer ? " FTDO" : "")
            << ": rmse x " << r.metrics.axis[0].rmse << " y " << r.metrics.axis[1].rmse << " theta "
            << r.metrics.axis[2].rmse << ", |e| final " << std::setprecision(10) << PositionTail(r).end
            << ", max |e| last 5 s " << std::setprecision(4) << PositionTail(r).last5 << "\n";
  return r;
}

// The line: the paper's disturbance is perpendicular to the path, so the exact constraint
// absorbs it, and the model is nominal: after the transient nothing perturbs the loop and the
// error decays to rounding (measured <= 1e-9 m over the last 5 s from every start below). From
// (0, +-0.3), 0.21 m across the path, which the hierarchical SMC structure leaves uncorrected.
TEST(KanayamaClosedLoop, LineConvergesFromALateralOffset) {
  for (double y0 : {0.0, 0.3, -0.3}) {
    const RunResult r = Checked(Paper("line", {"initial.y=" + std::to_string(y0)}));
    const Tail e = PositionTail(r);
    EXPECT_NEAR(e.start, std::abs(y0), 1e-12);
    EXPECT_LT(e.last5, 1e-6) << "initial.y=" << y0;
    EXPECT_LT(std::abs(r.Column("etheta").back()), 1e-6) << "initial.y=" << y0;
  }
}

// The sine: the disturbance (48) has a component along the heading and the plant has +30 %
// mass and inertia; the law has no integral action, so without the FTDO a forced oscillation
// remains (measured 0.029 m over the last 5 s, inside the 0.05 m settling band) and it is the
// same from every start: the initial offset is forgotten (final |e| agree to 3e-9 m). With
// the FTDO compensated the residual is the estimation error (measured 3e-6 m).
TEST(KanayamaClosedLoop, SineConvergesFromALateralOffset) {
  // the paper's start (0.8, 0.8), and 0.3 m above and below the path's start (1, 1)
  const std::vector<std::vector<std::string>> starts = {
      {}, {"initial.x=1", "initial.y=1.3"}, {"initial.x=1", "initial.y=0.7"}};
  std::vector<double> finals;
  for (const auto& start : starts) {
    const Tail e = PositionTail(Checked(Paper("sine", start)));
    EXPECT_LT(e.last5, 0.05) << e.start;
    finals.push_back(e.end);
  }
  EXPECT_NEAR(finals[1], finals[0], 1e-6);
  EXPECT_NEAR(finals[2], finals[0], 1e-6);
  KanayamaParams p;
  p.use_observer = true;
  for (const auto& start : starts) EXPECT_LT(PositionTail(Checked(Paper("sine", start), p)).last5, 1e-4);
  // without the disturbance only the mass and inertia mismatch is left (measured 0.0012 m)
  EXPECT_LT(PositionTail(Checked(Paper("sine", {"disturbances=[]"}))).last5, 0.005);
}

}  // namespace
}  // namespace wmr
