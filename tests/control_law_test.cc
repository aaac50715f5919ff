// Each control law at fixed states against values derived by hand from its header's equations
// (paper equation numbers in comments). The expected values never call the helpers the laws use
// (NominalTerms, SecondLayer, Terminal, Power, Switching, FuzzySwitch): a wrong sign or term in
// a law or in a shared helper shows up here as a mismatch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "abhsmc.h"
#include "ahftsmc.h"
#include "controller_registry.h"
#include "hfsmac.h"
#include "hsmc.h"
#include "law_support.h"
#include "runner.h"
#include "scenario_yaml.h"
#include "test_support.h"

namespace wmr {
namespace {

// Robot(), its constants kM, kJ, kR, kL, kRm, kGt, and kTol, kDt, Ctx, Logged: law_support.h.
using namespace test;

Switching Tanh(double boundary) {
  Switching s;
  s.type = SwitchKind::kTanh;
  s.boundary = boundary;
  return s;
}

// Constant weights (the paper's are eta1 = eta2 = 1), so eta' = 0 in (24).
SecondLayerParams Layer(double eta1 = 1.0, double eta2 = 1.0) {
  SecondLayerParams p;
  p.eta1 = eta1;
  p.eta2 = eta2;
  p.heading_aligned = false;
  p.k1_s1 = 2.0;
  p.k2_s1 = 0.5;
  p.min_denominator = 0.1;
  return p;
}

HsmcParams HsmcGains() {
  HsmcParams p;
  p.c1 = 2.5;
  p.c4 = 1.5;
  p.kx = 0.3;
  p.ky = 0.2;
  p.second_layer = Layer();
  p.c7 = 4.0;
  p.k1_s2 = 3.0;
  p.k_theta = 0.6;
  p.switching = Tanh(0.1);
  p.use_observer = true;
  return p;
}

AhftsmcParams AhftsmcGains() {
  AhftsmcParams p;
  p.c1 = 2.0, p.c2 = 2.5, p.c3 = 2.5;
  p.c4 = 1.8, p.c5 = 2.2, p.c6 = 2.4;
  p.alpha_x = 2.1, p.beta_x = 0.7;
  p.alpha_y = 1.8, p.beta_y = 0.6;
  p.kx = 0.5, p.ky = 0.4;
  p.second_layer = Layer();
  p.c7 = 4.0, p.c8 = 1.2, p.c9 = 1.1;
  p.alpha_theta = 2.1, p.beta_theta = 0.7;
  p.k1_s2 = 4.0;
  p.k_theta = 0.5;
  p.phi = 0.02;
  p.switching = Tanh(0.5);  // wide boundary: sw' is not negligible, so the c_i laws move visibly
  p.use_observer = true;
  p.adaptation.enabled = true;
  p.adaptation.rate = 0.5;
  p.adaptation.bound_ratio = 10.0;
  p.adaptation.jacobian = JacobianEstimate::kDifference;
  return p;
}

HfsmacParams HfsmacGains() {
  HfsmacParams p;
  p.lp_x = 2.0, p.li_x = 1.0;
  p.lp_y = 1.5, p.li_y = 0.5;
  p.second_layer = Layer(1.0, 0.6);  // unequal weights: a swapped eta1/eta2 shows
  p.phi_s1 = 1.0;             // fuzzy input inside its linear core (slope 1.6)
  p.lp_t = 4.0, p.li_t = 4.0;
  p.k1_s2 = 4.0;
  p.k2_s2 = 0.5;
  p.phi_s2 = 1.0;
  p.harmonics = 3;
  p.base_omega = 0.5;
  p.gamma = 2.0;
  p.leak = 0.01;
  p.integral_limit = 1.0;
  return p;
}

AbhsmcParams AbhsmcGains() {
  AbhsmcParams p;
  p.c1 = 2.0, p.c4 = 1.5;
  p.second_layer = Layer(1.0, 0.6);
  p.cb1 = 3.0, p.cb2 = 3.0;
  p.ks = 0.5;
  p.switching = Tanh(0.1);
  p.grid = 1;  // one node at the origin: the network is written out by hand below
  p.e_scale = 0.5, p.v_scale = 0.5, p.theta_scale = 0.5, p.omega_scale = 1.0;
  p.width = 0.5;
  p.gamma = 5.0;
  p.gamma_b = 200.0;  // large, so the width's motion changes fhat well above rounding
  p.leak = 0.01;
  p.w_max = 10.0;
  p.b_min = 0.1, p.b_max = 2.0;
  return p;
}

// One control step as the runner does it: Compute, then Applied with the inputs realised
// (unsaturated here), which is where some laws commit their adaptation step.
Inputs Step(Controller& c, const ControlContext& ctx) {
  const Inputs u = c.Compute(ctx);
  c.Applied(u);
  return u;
}

// A unicycle-consistent reference at (x0, y0), heading th, speed v, acceleration a, yaw rate w,
// yaw acceleration al, and the state exactly on it (all errors zero).
struct OnPath {
  RefSample ref;
  State state;
};
OnPath Unicycle(double x0, double y0, double th, double v, double a, double w, double al) {
  OnPath p;
  const double c = std::cos(th), s = std::sin(th);
  p.ref = {x0, y0, th, v * c, v * s, w, a * c - v * w * s, a * s + v * w * c, al};
  p.state = {x0, y0, th, v * c, v * s, w};
  return p;
}

// ---------------------------------------------------------------------------------------------
// Zero error, zero estimate: u is the equivalent control.
// On the path f1 = -w v sin, f2 = w v cos (11)-(12), so xd'' - f1 = a cos, yd'' - f2 = a sin and
// with sigma = s1 = 0, (24) gives u1 = (a cos + a sin) / ((cos + sin)/(r m)) = r m a; the heading
// law gives u2 = thetad'' / g_theta = (r J / L) thetad''. A straight line at constant speed
// (a = w = al = 0) gives u1 = u2 = 0.
void ExpectEquivalentControl(const std::function<std::unique_ptr<Controller>()>& make) {
  {
    const OnPath p = Unicycle(0.5, 0.5, kPi / 4, 0.25 * std::sqrt(2.0), 0, 0, 0);  // the paper's line
    auto c = make();
    const Inputs u = Step(*c, Ctx(p.state, p.ref));
    EXPECT_NEAR(u.u1, 0.0, kTol) << c->Name() << " line";
    EXPECT_NEAR(u.u2, 0.0, kTol) << c->Name() << " line";
  }
  {
    const double a = 0.2, al = 0.1;
    const OnPath p = Unicycle(1.0, -0.3, 0.4, 0.3, a, 0.5, al);
    auto c = make();
    const Inputs u = Step(*c, Ctx(p.state, p.ref));
    EXPECT_NEAR(u.u1, kRm * a, kTol) << c->Name() << " turning";               // 0.1755 N m
    EXPECT_NEAR(u.u2, kR * kJ / kL * al, kTol) << c->Name() << " turning";     // 0.017727 N m
  }
}

TEST(EquivalentControl, Hsmc) {
  ExpectEquivalentControl([] { return std::make_unique<Hsmc>(HsmcGains(), Robot()); });
}
TEST(EquivalentControl, Ahftsmc) {
  ExpectEquivalentControl([] { return std::make_unique<Ahftsmc>(AhftsmcGains(), Robot()); });
}
TEST(EquivalentControl, Hfsmac) {
  ExpectEquivalentControl([] { return std::make_unique<Hfsmac>(HfsmacGains(), Robot()); });
}
TEST(EquivalentControl, Abhsmc) {
  ExpectEquivalentControl([] { return std::make_unique<Abhsmc>(AbhsmcGains(), Robot()); });
}

// ---------------------------------------------------------------------------------------------
// A non-trivial fixed state: every error nonzero, turning reference, nonzero d-hat.
//   e1 = (0.05, -0.01, 0.05), e2 = (0.03, 0.20, -0.45); heading 0.35 rad (cos + sin = 1.28, far
//   from the zero of (24)'s denominator at 3 pi / 4 with eta1 = eta2 = 1).
RefSample FixedRef() { return {1.0, 0.5, 0.30, 0.28, 0.09, 0.9, 0.05, 0.08, -0.2}; }
State FixedState() { return {1.05, 0.49, 0.35, 0.31, 0.29, 0.45}; }
const Vec3 kDhat{0.4, -0.3, 0.2};

// Known terms (11)-(12) at FixedState, written out.
struct Terms {
  double f1, g1, f2, g2;
};
Terms FixedTerms(const State& s = FixedState()) {
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  const double v = s.xdot * c + s.ydot * sn;
  return {-s.thetadot * v * sn, c / kRm, s.thetadot * v * c, sn / kRm};
}

TEST(HsmcLaw, FixedStateMatchesHandDerivation) {
  const HsmcParams p = HsmcGains();
  Hsmc ctl(p, Robot());
  const State s = FixedState();
  const RefSample r = FixedRef();
  const Inputs u = Step(ctl, Ctx(s, r, kDhat));

  const double e1x = s.x - r.x, e1y = s.y - r.y, e1t = s.theta - r.theta;
  const double e2x = s.xdot - r.dx, e2y = s.ydot - r.dy, e2t = s.thetadot - r.dtheta;
  const Terms m = FixedTerms();
  const double b = 0.1;
  const double sx = e2x + 2.5 * e1x, sy = e2y + 1.5 * e1y;                       // linear first layer
  const double ax = r.ddx - m.f1 - kDhat[0] - 2.5 * e2x - 0.3 * std::tanh(sx / b);  // (17)
  const double ay = r.ddy - m.f2 - kDhat[1] - 1.5 * e2y - 0.2 * std::tanh(sy / b);
  const double s1 = sx + sy;                                                      // (19), eta = 1
  const double u1 = (ax + ay - 2.0 * s1 - 0.5 * std::tanh(s1 / b)) / (m.g1 + m.g2);  // (24)
  const double s2 = e2t + 4.0 * e1t;
  const double u2 = (kR * kJ / kL) * (r.ddtheta - kDhat[2] - 4.0 * e2t - 3.0 * s2 - 0.6 * std::tanh(s2 / b));

  EXPECT_NEAR(Logged(ctl, "s1"), s1, kTol);
  EXPECT_NEAR(Logged(ctl, "s2"), s2, kTol);
  EXPECT_NEAR(u.u1, u1, kTol);
  EXPECT_NEAR(u.u2, u2, kTol);
}

// e1_theta is wrapped (13): a reference a full turn ahead (theta_d unwrapped) is the same
// error, so the same inputs (g1, g2 use the measured heading; weights are constant).
TEST(HsmcLaw, HeadingErrorIsWrapped) {
  const State s = FixedState();
  RefSample r = FixedRef();
  Hsmc a(HsmcGains(), Robot()), b(HsmcGains(), Robot());
  const Inputs u = Step(a, Ctx(s, r, kDhat));
  r.theta += 2 * kPi;
  const Inputs w = Step(b, Ctx(s, r, kDhat));
  EXPECT_NEAR(w.u1, u.u1, 1e-12);
  EXPECT_NEAR(w.u2, u.u2, 1e-12);
  EXPECT_NEAR(Logged(b, "s2"), (s.thetadot - r.dtheta) + 4.0 * 0.05, 1e-12);  // e1t = 0.05
}

// sig^a(e) = |e|^a sign(e) and its slope a |e|^(a-1); T_b(e) = sig^b(e) outside |e| < phi,
// t1 e + t2 e |e| inside (t1 = (2 - b) phi^(b-1), t2 = (b - 1) phi^(b-2)), slope t1 + 2 t2 |e|.
double SigA(double e, double a) { return std::pow(std::abs(e), a) * (e > 0 ? 1.0 : -1.0); }
double SigASlope(double e, double a) { return a * std::pow(std::abs(e), a - 1.0); }
double TB(double e, double b, double phi) {
  if (std::abs(e) >= phi) return SigA(e, b);
  return (2 - b) * std::pow(phi, b - 1) * e + (b - 1) * std::pow(phi, b - 2) * e * std::abs(e);
}
double TBSlope(double e, double b, double phi) {
  if (std::abs(e) >= phi) return SigASlope(e, b);
  return (2 - b) * std::pow(phi, b - 1) + 2 * (b - 1) * std::pow(phi, b - 2) * std::abs(e);
}

TEST(AhftsmcLaw, FixedStateMatchesHandDerivation) {
  const AhftsmcParams p = AhftsmcGains();
  Ahftsmc ctl(p, Robot());
  const State s = FixedState();
  const RefSample r = FixedRef();
  const Inputs u = Step(ctl, Ctx(s, r, kDhat));

  const double e1x = s.x - r.x, e1y = s.y - r.y, e1t = s.theta - r.theta;
  const double e2x = s.xdot - r.dx, e2y = s.ydot - r.dy, e2t = s.thetadot - r.dtheta;
  const Terms m = FixedTerms();
  const double b = 0.5, phi = 0.02;
  // (15): e1x = 0.05 lies outside the patch, e1y = -0.01 inside it
  const double sx = e2x + 2.0 * e1x + 2.5 * SigA(e1x, 2.1) + 2.5 * TB(e1x, 0.7, phi);
  const double sy = e2y + 1.8 * e1y + 2.2 * SigA(e1y, 1.8) + 2.4 * TB(e1y, 0.6, phi);
  // (17) times g, with the chain-rule factor e2 of (16)
  const double ax = r.ddx - m.f1 - kDhat[0] -
                    (2.0 + 2.5 * SigASlope(e1x, 2.1) + 2.5 * TBSlope(e1x, 0.7, phi)) * e2x -
                    0.5 * std::tanh(sx / b);
  const double ay = r.ddy - m.f2 - kDhat[1] -
                    (1.8 + 2.2 * SigASlope(e1y, 1.8) + 2.4 * TBSlope(e1y, 0.6, phi)) * e2y -
                    0.4 * std::tanh(sy / b);
  const double s1 = sx + sy;                                                         // (19)
  const double u1 = (ax + ay - 2.0 * s1 - 0.5 * std::tanh(s1 / b)) / (m.g1 + m.g2);  // (24)
  // (29), (32)
  const double s2 = e2t + 4.0 * e1t + 1.2 * SigA(e1t, 2.1) + 1.1 * TB(e1t, 0.7, phi);
  const double u2 = (kR * kJ / kL) *
                    (r.ddtheta - kDhat[2] - (4.0 + 1.2 * SigASlope(e1t, 2.1) + 1.1 * TBSlope(e1t, 0.7, phi)) * e2t -
                     4.0 * s2 - 0.5 * std::tanh(s2 / b));

  EXPECT_NEAR(Logged(ctl, "sigma_x"), sx, kTol);
  EXPECT_NEAR(Logged(ctl, "sigma_y"), sy, kTol);
  EXPECT_NEAR(Logged(ctl, "s1"), s1, kTol);
  EXPECT_NEAR(Logged(ctl, "s2"), s2, kTol);
  EXPECT_NEAR(u.u1, u1, kTol);
  EXPECT_NEAR(u.u2, u2, kTol);
}

// (24)'s denominator (cos + sin)/(r m) vanishes at theta = 3 pi/4 with eta1 = eta2 = 1. There
// hierarchy.h floors |den| at min_denominator |eta| / (r m) = 0.1 sqrt(2) / (r m), sign kept.
TEST(HsmcLaw, SecondLayerDenominatorFloorKeepsItsSign) {
  const double ddx = 0.2, ddy = 0.1;  // at rest, zero error: num of (24) = ddx + ddy
  auto u1_at = [&](double th) {
    Hsmc ctl(HsmcGains(), Robot());
    const RefSample r{0.3, 0.4, th, 0, 0, 0, ddx, ddy, 0};
    const State s{0.3, 0.4, th, 0, 0, 0};
    return Step(ctl, Ctx(s, r)).u1;
  };
  const double floor = 0.1 * std::sqrt(2.0) / kRm;
  // cos + sin = sqrt(2) sin(theta + pi/4): +0.0141 just before 3 pi/4, -0.0141 just after
  EXPECT_NEAR(u1_at(3 * kPi / 4 - 0.01), (ddx + ddy) / floor, 1e-10);
  EXPECT_NEAR(u1_at(3 * kPi / 4 + 0.01), -(ddx + ddy) / floor, 1e-10);
  // away from it, no floor: |cos + sin| = 0.418 > 0.141
  const double th = 3 * kPi / 4 - 0.3;
  EXPECT_NEAR(u1_at(th), (ddx + ddy) * kRm / (std::cos(th) + std::sin(th)), 1e-10);
}

// ---------------------------------------------------------------------------------------------
// The FTDO estimate enters with the sign that cancels it: a_x = ... - dhat_x, so u1 changes by
// -dhat_x / (g1 + g2), which lowers the x acceleration g1 u1; likewise y; u2 changes by
// -dhat_theta / g_theta, which cancels dhat_theta exactly.
void ExpectObserverCancels(const std::function<std::unique_ptr<Controller>()>& make) {
  const State s = FixedState();
  const RefSample r = FixedRef();
  const Terms m = FixedTerms();
  const Inputs u0 = Step(*make(), Ctx(s, r));
  const double d = 0.5;

  const Inputs ux = Step(*make(), Ctx(s, r, {d, 0, 0}));
  EXPECT_NEAR(ux.u1 - u0.u1, -d / (m.g1 + m.g2), 1e-12);
  EXPECT_LT(m.g1 * (ux.u1 - u0.u1), 0.0) << "dhat_x > 0 must lower the x acceleration";
  EXPECT_NEAR(ux.u2, u0.u2, 1e-12);

  const Inputs uy = Step(*make(), Ctx(s, r, {0, d, 0}));
  EXPECT_NEAR(uy.u1 - u0.u1, -d / (m.g1 + m.g2), 1e-12);
  EXPECT_LT(m.g2 * (uy.u1 - u0.u1), 0.0) << "dhat_y > 0 must lower the y acceleration";

  const Inputs ut = Step(*make(), Ctx(s, r, {0, 0, d}));
  EXPECT_NEAR(ut.u2 - u0.u2, -d * kR * kJ / kL, 1e-12);
  EXPECT_NEAR(kGt * (ut.u2 - u0.u2), -d, 1e-12);  // cancels the estimate on theta''
  EXPECT_NEAR(ut.u1, u0.u1, 1e-12);
}

TEST(ObserverSign, HsmcCancelsDhat) {
  ExpectObserverCancels([] { return std::make_unique<Hsmc>(HsmcGains(), Robot()); });
}
TEST(ObserverSign, AhftsmcCancelsDhat) {
  ExpectObserverCancels([] { return std::make_unique<Ahftsmc>(AhftsmcGains(), Robot()); });
}

// The laws read ControlContext::dhat as given; the runner zeroes it unless UsesObserver()
// (controller.h). This wrapper records what the runner hands in.
class DhatRecorder final : public Controller {
 public:
  explicit DhatRecorder(std::unique_ptr<Controller> inner) : inner_(std::move(inner)) {}
  std::string Name() const override { return inner_->Name(); }
  Inputs Compute(const ControlContext& c) override {
    ++calls;
    for (double v : c.dhat) max_abs_dhat = std::max(max_abs_dhat, std::abs(v));
    return inner_->Compute(c);
  }
  bool UsesObserver() const override { return inner_->UsesObserver(); }
  void Applied(const Inputs& u) override { inner_->Applied(u); }
  void Log(LogWriter& w) const override { inner_->Log(w); }
  long calls = 0;
  double max_abs_dhat = 0;

 private:
  std::unique_ptr<Controller> inner_;
};

struct DhatSeen {
  long calls;
  double handed, logged;  // max |dhat| handed to the law, max |dhat_x| logged
};
DhatSeen RunLine(const std::string& controller, std::vector<std::string> sets) {
  // the paper's line with d = (1.2, +1.2) m/s^2 from t = 5 s: along the path (the paper's
  // (1.2, -1.2) is lateral, absorbed by the wheels, and leaves d-hat near zero)
  sets.push_back("disturbances.1.value=1.2");
  sets.push_back("controller=" + controller);
  sets.push_back("time.duration=6");
  const Scenario s = Paper("line", sets);
  auto plant = MakeAnalyticPlant(s);
  DhatRecorder rec(MakeController(s));
  const RunResult r = Simulate(s, *plant, rec);
  EXPECT_TRUE(r.complete) << r.failure;
  const auto col = r.Column("dhat_x");
  EXPECT_FALSE(col.empty());
  double logged = 0;
  for (double v : col) logged = std::max(logged, std::abs(v));
  return {rec.calls, rec.max_abs_dhat, logged};
}

TEST(ObserverSign, DhatIgnoredWhenObserverOff) {
  // hsmc's default is use_observer = false
  EXPECT_FALSE(Hsmc(HsmcParams{}, Robot()).UsesObserver());
  const DhatSeen off = RunLine("hsmc", {});
  ASSERT_GT(off.calls, 0);
  EXPECT_GT(off.logged, 0.5);          // the estimate exists ...
  EXPECT_EQ(off.handed, 0.0);          // ... but never reaches the law
  const DhatSeen on = RunLine("hsmc", {"controllers.hsmc.use_observer=true"});
  EXPECT_GT(on.handed, 0.5);
  const DhatSeen a_off = RunLine("ahftsmc", {"controllers.ahftsmc.use_observer=false"});
  EXPECT_GT(a_off.logged, 0.5);
  EXPECT_EQ(a_off.handed, 0.0);
}

// ---------------------------------------------------------------------------------------------
// AHFTSMC adaptation (33)-(36), one Euler step of dt, from the header:
//   k' = w J (1/g) e1 sw(sigma),  c_i' = w J (1/g) k sw'(sigma) e1 dsigma/dc_i
// 1/g regularised g/(g^2 + delta^2), delta = min_denominator/(r m); 1/g_theta exact;
// sw' = sech^2(s/b)/b; first step: J = sign(g) (+1 at heading 0.35 on every axis).
// At FixedState: x: e1 > 0, sigma_x > 0 -> kx up; y: e1 < 0, sigma_y > 0 -> ky down;
// theta: e1 > 0, s2 < 0 -> k_theta down; every c_i up (e1 dsigma/dc_i >= 0, J/g > 0).
struct AxisStep {
  double c[3], k;
};
AxisStep AhftsmcAxisStep(const double c[3], double k, double J, double inv_g, double e1, double sigma,
                         const double dsig_dc[3], double rate, double b) {
  const double swp = 1.0 / (b * std::cosh(sigma / b) * std::cosh(sigma / b));
  AxisStep out;
  for (int i = 0; i < 3; ++i) out.c[i] = c[i] + kDt * rate * J * inv_g * k * swp * e1 * dsig_dc[i];  // (35)
  out.k = k + kDt * rate * J * inv_g * e1 * std::tanh(sigma / b);                                     // (35)
  return out;
}

const char* const kGainNames[12] = {"c1", "c2", "c3", "c4", "c5", "c6", "c7", "c8", "c9", "kx", "ky", "k_theta"};

TEST(AhftsmcAdaptation, OneStepMovesEachGainAsTheLawSays) {
  const AhftsmcParams p = AhftsmcGains();
  Ahftsmc ctl(p, Robot());
  const State s = FixedState();
  const RefSample r = FixedRef();
  Step(ctl, Ctx(s, r, kDhat));

  const double e1x = s.x - r.x, e1y = s.y - r.y, e1t = s.theta - r.theta;
  const double e2x = s.xdot - r.dx, e2y = s.ydot - r.dy, e2t = s.thetadot - r.dtheta;
  const Terms m = FixedTerms();
  const double phi = 0.02, b = 0.5, delta = 0.1 / kRm;
  const double sx = e2x + 2.0 * e1x + 2.5 * SigA(e1x, 2.1) + 2.5 * TB(e1x, 0.7, phi);
  const double sy = e2y + 1.8 * e1y + 2.2 * SigA(e1y, 1.8) + 2.4 * TB(e1y, 0.6, phi);
  const double s2 = e2t + 4.0 * e1t + 1.2 * SigA(e1t, 2.1) + 1.1 * TB(e1t, 0.7, phi);
  ASSERT_GT(sx, 0);
  ASSERT_GT(sy, 0);
  ASSERT_LT(s2, 0);

  const double cx[3] = {2.0, 2.5, 2.5}, cy[3] = {1.8, 2.2, 2.4}, ct[3] = {4.0, 1.2, 1.1};
  const double dx[3] = {e1x, SigA(e1x, 2.1), TB(e1x, 0.7, phi)};
  const double dy[3] = {e1y, SigA(e1y, 1.8), TB(e1y, 0.6, phi)};
  const double dt_[3] = {e1t, SigA(e1t, 2.1), TB(e1t, 0.7, phi)};
  const AxisStep X = AhftsmcAxisStep(cx, 0.5, +1, m.g1 / (m.g1 * m.g1 + delta * delta), e1x, sx, dx, 0.5, b);
  const AxisStep Y = AhftsmcAxisStep(cy, 0.4, +1, m.g2 / (m.g2 * m.g2 + delta * delta), e1y, sy, dy, 0.5, b);
  const AxisStep T = AhftsmcAxisStep(ct, 0.5, +1, kR * kJ / kL, e1t, s2, dt_, 0.5, b);
  const double want[12] = {X.c[0], X.c[1], X.c[2], Y.c[0], Y.c[1], Y.c[2], T.c[0], T.c[1], T.c[2], X.k, Y.k, T.k};
  const double init[12] = {2.0, 2.5, 2.5, 1.8, 2.2, 2.4, 4.0, 1.2, 1.1, 0.5, 0.4, 0.5};
  const int direction[12] = {+1, +1, +1, +1, +1, +1, +1, +1, +1, +1, -1, -1};
  for (int i = 0; i < 12; ++i) {
    const double got = Logged(ctl, kGainNames[i]);
    EXPECT_NEAR(got, want[i], kTol) << kGainNames[i];
    EXPECT_GT(direction[i] * (got - init[i]), 1e-9) << kGainNames[i] << " moved the wrong way";
  }
  EXPECT_EQ(Logged(ctl, "jac_x"), 1.0);
  EXPECT_EQ(Logged(ctl, "jac_y"), 1.0);
  EXPECT_EQ(Logged(ctl, "jac_theta"), 1.0);
}

// J = sign(dq / du_eq) from the last step's differences. Step 2 moves x by +0.01 (errors
// unchanged) while xd'' drops from +2 to -2, so a_x, and u_eq^x = a_x / g1 (g1 > 0), drop by
// about 4: J_x = -1, and the x gains now move down (c_i always for e1 != 0; kx since e1x and
// sigma_x are both > 0). y and theta did not move: their J is held at +1.
TEST(AhftsmcAdaptation, DifferenceJacobianReversesTheGradient) {
  const AhftsmcParams p = AhftsmcGains();
  Ahftsmc ctl(p, Robot());
  State s = FixedState();
  RefSample r = FixedRef();
  r.ddx = 2.0;
  Step(ctl, Ctx(s, r));
  double after1[12];
  for (int i = 0; i < 12; ++i) after1[i] = Logged(ctl, kGainNames[i]);
  s.x += 0.01;
  r.x += 0.01;
  r.ddx = -2.0;
  Step(ctl, Ctx(s, r));

  EXPECT_EQ(Logged(ctl, "jac_x"), -1.0);
  EXPECT_EQ(Logged(ctl, "jac_y"), 1.0);
  EXPECT_EQ(Logged(ctl, "jac_theta"), 1.0);
  for (int i : {0, 1, 2, 9}) EXPECT_LT(Logged(ctl, kGainNames[i]) - after1[i], -1e-9) << kGainNames[i];

  // exact step 2 on x: sigma_x from the gains of step 1, J = -1
  const double e1x = s.x - r.x, e2x = s.xdot - r.dx, phi = 0.02, b = 0.5, delta = 0.1 / kRm;
  const Terms m = FixedTerms(s);
  const double sx = e2x + after1[0] * e1x + after1[1] * SigA(e1x, 2.1) + after1[2] * TB(e1x, 0.7, phi);
  const double dx[3] = {e1x, SigA(e1x, 2.1), TB(e1x, 0.7, phi)};
  const AxisStep X = AhftsmcAxisStep(after1, after1[9], -1, m.g1 / (m.g1 * m.g1 + delta * delta), e1x, sx, dx, 0.5, b);
  EXPECT_NEAR(Logged(ctl, "c1"), X.c[0], kTol);
  EXPECT_NEAR(Logged(ctl, "kx"), X.k, kTol);
}

TEST(AhftsmcAdaptation, DisabledMovesNothing) {
  AhftsmcParams p = AhftsmcGains();
  p.adaptation.enabled = false;
  Ahftsmc ctl(p, Robot());
  State s = FixedState();
  RefSample r = FixedRef();
  for (int k = 0; k < 3; ++k) {
    Step(ctl, Ctx(s, r, kDhat));
    s.x += 0.02;
    s.ydot -= 0.1;
    r.ddx += 1.0;
  }
  const double init[12] = {2.0, 2.5, 2.5, 1.8, 2.2, 2.4, 4.0, 1.2, 1.1, 0.5, 0.4, 0.5};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(Logged(ctl, kGainNames[i]), init[i]) << kGainNames[i];
}

// ---------------------------------------------------------------------------------------------
// HFSMAC: W' = gamma (drive z - leak W), drive = (eta1 s1, eta2 s1, s2), W = 0 at start. After
// one Euler step at time t, W = dt gamma drive z(t), so at the same t the logged estimate is
// fhat = W^T z = dt gamma drive |z|^2 with |z|^2 = 1 + N (cos^2 + sin^2 per harmonic).
// At FixedState s1 > 0 and s2 < 0: fhat_x, fhat_y go up, fhat_theta down.
// Step 2's inputs then follow the header with that fhat and the integral I = dt e1.
double Fuzzy(double x) {  // header: slope 1.6 on |x| < 0.5, 0.4 up to 1, +-1 beyond
  const double a = std::abs(x), sg = x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0);
  if (a < 0.5) return 1.6 * x;
  if (a < 1.0) return sg * (0.8 + 0.4 * (a - 0.5));
  return sg;
}

TEST(HfsmacLaw, FourierWeightsFollowTheSlidingVariablesAndCancel) {
  const HfsmacParams p = HfsmacGains();
  Hfsmac ctl(p, Robot());
  const State s = FixedState();
  const RefSample r = FixedRef();
  Step(ctl, Ctx(s, r));
  EXPECT_EQ(Logged(ctl, "fhat_x"), 0.0);  // W = 0 before the first update
  const Inputs u = Step(ctl, Ctx(s, r));

  const double e1x = s.x - r.x, e1y = s.y - r.y, e1t = s.theta - r.theta;
  const double e2x = s.xdot - r.dx, e2y = s.ydot - r.dy, e2t = s.thetadot - r.dtheta;
  const double eta1 = 1.0, eta2 = 0.6, gamma = 2.0, n = 3;
  // step 1: integrals zero
  const double s1_1 = eta1 * (e2x + 2.0 * e1x) + eta2 * (e2y + 1.5 * e1y);
  const double s2_1 = e2t + 4.0 * e1t;
  ASSERT_GT(s1_1, 0);
  ASSERT_LT(s2_1, 0);
  const double fx = kDt * gamma * eta1 * s1_1 * (1 + n);
  const double fy = kDt * gamma * eta2 * s1_1 * (1 + n);
  const double ft = kDt * gamma * s2_1 * (1 + n);
  EXPECT_NEAR(Logged(ctl, "fhat_x"), fx, kTol);
  EXPECT_NEAR(Logged(ctl, "fhat_y"), fy, kTol);
  EXPECT_NEAR(Logged(ctl, "fhat_theta"), ft, kTol);
  EXPECT_GT(Logged(ctl, "fhat_x"), 0.0);
  EXPECT_GT(Logged(ctl, "fhat_y"), 0.0);
  EXPECT_LT(Logged(ctl, "fhat_theta"), 0.0);

  // step 2: PI surfaces with I = dt e1, fuzzy reaching laws, fhat subtracted
  const Terms m = FixedTerms();
  const double sx = e2x + 2.0 * e1x + 1.0 * kDt * e1x, sy = e2y + 1.5 * e1y + 0.5 * kDt * e1y;
  const double s1 = eta1 * sx + eta2 * sy;
  const double ax = r.ddx - m.f1 - fx - 2.0 * e2x - 1.0 * e1x;
  const double ay = r.ddy - m.f2 - fy - 1.5 * e2y - 0.5 * e1y;
  const double u1 = (eta1 * ax + eta2 * ay - 2.0 * s1 - 0.5 * Fuzzy(s1 / 1.0)) / (eta1 * m.g1 + eta2 * m.g2);
  const double s2 = e2t + 4.0 * e1t + 4.0 * kDt * e1t;
  const double u2 = (kR * kJ / kL) * (r.ddtheta - ft - 4.0 * e2t - 4.0 * e1t - 4.0 * s2 - 0.5 * Fuzzy(s2 / 1.0));
  EXPECT_NEAR(Logged(ctl, "s1"), s1, kTol);
  EXPECT_NEAR(Logged(ctl, "s2"), s2, kTol);
  EXPECT_NEAR(u.u1, u1, kTol);
  EXPECT_NEAR(u.u2, u2, kTol);
}

// Header: with freeze_when_saturated (default on) the step is not applied when the realised
// inputs differ from the commanded ones: the weights, hence fhat, stay zero.
TEST(HfsmacLaw, SaturatedStepLeavesTheWeights) {
  Hfsmac ctl(HfsmacGains(), Robot());
  const ControlContext c = Ctx(FixedState(), FixedRef());
  const Inputs u = ctl.Compute(c);
  ctl.Applied({0.5 * u.u1, u.u2});  // u1 clipped by the wheels
  ctl.Compute(c);
  EXPECT_EQ(Logged(ctl, "fhat_x"), 0.0);
  EXPECT_EQ(Logged(ctl, "fhat_y"), 0.0);
  EXPECT_EQ(Logged(ctl, "fhat_theta"), 0.0);
}

TEST(HfsmacLaw, FuzzySwitchIsThePiecewiseLinearOfTheHeader) {
  for (double x : {-1.7, -0.8, -0.3, 0.0, 0.2, 0.49, 0.51, 0.9, 1.0, 3.0})
    EXPECT_NEAR(FuzzySwitch(x), Fuzzy(x), kTol) << x;
}

// ---------------------------------------------------------------------------------------------
// ABHSMC with one RBF node at the origin, the header's laws written out for one axis:
//   fhat = W h, h = exp(-d2 / (2 b^2)), d2 = |q|^2, q = (e1 / e_scale, e2 / v_scale)
//   W' = gamma (r h - leak W),  b' = gamma_b r W h d2 / b^3   (both from the same h, W, b)
// The width moves only once W != 0, and grows where r W > 0 (r of the same sign as the step
// that built W), shrinks where r W < 0.
struct Node {
  double w = 0, b = 0.5, gamma = 5.0, gamma_b = 200.0, leak = 0.01;
  double Step(double q0, double q1, double r) {  // returns fhat before the update
    const double d2 = q0 * q0 + q1 * q1, h = std::exp(-d2 / (2 * b * b)), f = w * h;
    const double dw = gamma * (r * h - leak * w), db = gamma_b * r * w * h * d2 / (b * b * b);
    w += kDt * dw;
    b += kDt * db;
    return f;
  }
};

// Velocity errors reversed: s1 < 0 and z2 > 0 where FixedState has s1 > 0, z2 < 0.
State Reversed() { return {1.05, 0.49, 0.35, 0.28 - 0.5, 0.09 - 0.5, 0.9 + 0.45}; }

struct Drives {
  double s1, z2;
  double q[3][2];
};
Drives AbhsmcDrives(const State& s, const RefSample& r) {
  const double e1[3] = {s.x - r.x, s.y - r.y, s.theta - r.theta};
  const double e2[3] = {s.xdot - r.dx, s.ydot - r.dy, s.thetadot - r.dtheta};
  Drives d;
  d.s1 = 1.0 * (e2[0] + 2.0 * e1[0]) + 0.6 * (e2[1] + 1.5 * e1[1]);  // (19), eta = (1, 0.6)
  d.z2 = e2[2] + 3.0 * e1[2];
  const double sc1[3] = {0.5, 0.5, 0.5}, sc2[3] = {0.5, 0.5, 1.0};
  for (int a = 0; a < 3; ++a) d.q[a][0] = e1[a] / sc1[a], d.q[a][1] = e2[a] / sc2[a];
  return d;
}

// Runs the controller and the hand network over the given states; checks fhat at every step.
void ExpectRbfSequence(const std::vector<State>& states, bool width_grows) {
  Abhsmc ctl(AbhsmcGains(), Robot());
  const RefSample r = FixedRef();
  Node hand[3], frozen[3];  // frozen: the same with the width held, to show the width matters
  for (auto& f : frozen) f.gamma_b = 0;
  const char* names[3] = {"fhat_x", "fhat_y", "fhat_theta"};
  for (std::size_t k = 0; k < states.size(); ++k) {
    Step(ctl, Ctx(states[k], r));
    const Drives d = AbhsmcDrives(states[k], r);
    const double drive[3] = {1.0 * d.s1, 0.6 * d.s1, d.z2};
    for (int a = 0; a < 3; ++a) {
      const double b_before = hand[a].b;
      const double want = hand[a].Step(d.q[a][0], d.q[a][1], drive[a]);
      const double without = frozen[a].Step(d.q[a][0], d.q[a][1], drive[a]);
      EXPECT_NEAR(Logged(ctl, names[a]), want, kTol) << names[a] << " step " << k;
      // premise of the case: b first moves at step 2 (W = 0 before), in the named direction
      if (k == 1) {
        ASSERT_EQ(hand[a].b > b_before, width_grows) << names[a];
      }
      // the check has teeth: by the last step the width's motion changes fhat well above kTol
      if (k + 1 == states.size()) {
        EXPECT_GT(std::abs(want - without), 1e3 * kTol) << names[a];
      }
    }
  }
}

TEST(AbhsmcLaw, RbfWidthsGrowWhileTheDriveKeepsItsSign) {
  // FixedState three times: W builds with the drive's sign, then r W > 0 widens every node
  ExpectRbfSequence({FixedState(), FixedState(), FixedState()}, true);
}
TEST(AbhsmcLaw, RbfWidthsShrinkWhenTheDriveReverses) {
  // W built at FixedState, then the drive reverses: r W < 0 narrows every node
  ExpectRbfSequence({FixedState(), Reversed(), Reversed()}, false);
}

// Step 1 (W = 0) from the header; step 2 at the same state differs only by the estimate,
// which enters with the cancelling sign: u1 by -(eta1 fhat_x + eta2 fhat_y)/(eta1 g1 + eta2 g2),
// u2 by -fhat_theta / g_theta. W_x, W_y > 0 since s1 > 0; W_theta < 0 since z2 < 0.
TEST(AbhsmcLaw, FixedStateAndEstimateCancels) {
  Abhsmc ctl(AbhsmcGains(), Robot());
  const State s = FixedState();
  const RefSample r = FixedRef();
  const Inputs u_1 = Step(ctl, Ctx(s, r));

  const double e1x = s.x - r.x, e1y = s.y - r.y, e1t = s.theta - r.theta;
  const double e2x = s.xdot - r.dx, e2y = s.ydot - r.dy, e2t = s.thetadot - r.dtheta;
  const Terms m = FixedTerms();
  const double eta1 = 1.0, eta2 = 0.6, b = 0.1;
  const double s1 = eta1 * (e2x + 2.0 * e1x) + eta2 * (e2y + 1.5 * e1y);
  const double ax = r.ddx - m.f1 - 2.0 * e2x, ay = r.ddy - m.f2 - 1.5 * e2y;
  const double den = eta1 * m.g1 + eta2 * m.g2;
  EXPECT_NEAR(u_1.u1, (eta1 * ax + eta2 * ay - 2.0 * s1 - 0.5 * std::tanh(s1 / b)) / den, kTol);  // (24)
  const double z1 = e1t, z2 = e2t + 3.0 * z1;
  EXPECT_NEAR(u_1.u2, (kR * kJ / kL) * (r.ddtheta - 3.0 * e2t - z1 - 3.0 * z2 - 0.5 * std::tanh(z2 / b)), kTol);
  EXPECT_NEAR(Logged(ctl, "s1"), s1, kTol);
  EXPECT_NEAR(Logged(ctl, "z2"), z2, kTol);

  const Inputs u_2 = Step(ctl, Ctx(s, r));
  const double fx = Logged(ctl, "fhat_x"), fy = Logged(ctl, "fhat_y"), ft = Logged(ctl, "fhat_theta");
  EXPECT_GT(fx, 0.0);
  EXPECT_GT(fy, 0.0);
  EXPECT_LT(ft, 0.0);
  EXPECT_NEAR(u_2.u1 - u_1.u1, -(eta1 * fx + eta2 * fy) / den, kTol);
  EXPECT_NEAR(u_2.u2 - u_1.u2, -ft / kGt, kTol);
}

}  // namespace
}  // namespace wmr
