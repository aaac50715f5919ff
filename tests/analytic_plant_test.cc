// Analytic plant against closed-form solutions of eq. (5) with the corrected lambda.
#include "analytic_plant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace wmr {
namespace {

RobotParams Robot() { return RobotParams{}; }

AnalyticPlant Make(const State& s0, Constraint c = Constraint::kExact, double mass_scale = 1.0) {
  AnalyticPlantParams p;
  p.robot = Robot();
  p.constraint = c;
  p.mass_scale = mass_scale;
  return AnalyticPlant(p, s0);
}

void Drive(AnalyticPlant& p, const Inputs& u, const Vec3& d, double dt, int n) {
  for (int i = 0; i < n; ++i) p.Step(ToWheels(u), d, dt);
}

using test::Speed;

// Eq. (5) with the corrected lambda as the plant computed it before the offset existed, term for
// term: the paper's model the offset must leave alone.
AnalyticState PapersModel(const RobotParams& p, double m, double J, Constraint c, const AnalyticState& s,
                          const Inputs& u, const Vec3& d) {
  const double cs = std::cos(s[2]), sn = std::sin(s[2]);
  const double v = s[3] * cs + s[4] * sn;
  double lambda_over_m = -s[5] * v;
  if (c == Constraint::kExact) lambda_over_m -= d[0] * sn - d[1] * cs;
  return {s[3], s[4], s[5], lambda_over_m * sn + cs * u.u1 / (p.wheel_radius * m) + d[0],
          -lambda_over_m * cs + sn * u.u1 / (p.wheel_radius * m) + d[1], p.half_track * u.u2 / (p.wheel_radius * J) + d[2]};
}

TEST(AnalyticPlant, ZeroOffsetIsThePapersModelBitForBit) {
  // robot.com_offset = 0 (the default): the right-hand side equals eq. (5)'s exactly, for
  // states, inputs and disturbances spread over the paper's ranges, both constraint forms
  const RobotParams p = Robot();
  ASSERT_EQ(p.com_offset, 0.0);
  int n = 0;
  for (const Constraint c : {Constraint::kExact, Constraint::kAsPrinted})
    for (double th = -3.0; th <= 3.0; th += 0.7)
      for (double w = -2.0; w <= 2.0; w += 0.9) {
        const AnalyticState st{0.3, -1.2, th, 0.4 * std::cos(th + 0.1), 0.4 * std::sin(th + 0.1), w};
        const Inputs u{1.7 * w, -0.6 + th};
        const Vec3 d{1.2 * std::sin(th), -1.2, 0.3 * w};
        const AnalyticState a = ModelDerivative(p, 11.7, 0.39, c, st, u, d), b = PapersModel(p, 11.7, 0.39, c, st, u, d);
        for (int i = 0; i < 6; ++i) ASSERT_EQ(a[i], b[i]) << i;
        ++n;
      }
  EXPECT_EQ(n, 2 * 9 * 5);
}

TEST(AnalyticPlant, OffsetAddsTheFierroLewisTerms) {
  // m v' = u1/r + m d omega^2 and J omega' = L u2/r - m d v omega: along the heading the
  // acceleration gains d omega^2, the yaw acceleration -(m d / J) v omega
  RobotParams p = Robot();
  p.com_offset = 0.08;
  const double m = 9.0, J = 0.3, th = 0.6, v = 0.5, w = 0.8;
  const AnalyticState st{0, 0, th, v * std::cos(th), v * std::sin(th), w};
  const AnalyticState with = ModelDerivative(p, m, J, Constraint::kExact, st, {0.4, 0.1}, {0, 0, 0});
  const AnalyticState without = PapersModel(p, m, J, Constraint::kExact, st, {0.4, 0.1}, {0, 0, 0});
  EXPECT_NEAR(with[3] - without[3], std::cos(th) * 0.08 * w * w, 1e-15);
  EXPECT_NEAR(with[4] - without[4], std::sin(th) * 0.08 * w * w, 1e-15);
  EXPECT_NEAR(with[5] - without[5], -m * 0.08 * v * w / J, 1e-15);
  // no lateral acceleration of the reference point: the wheels still roll without slip
  const double lateral = (with[3] * std::sin(th) - with[4] * std::cos(th)) + v * w;
  EXPECT_NEAR(lateral, 0.0, 1e-15);
}

TEST(AnalyticPlant, ZeroInputKeepsSpeedAndYawRate) {
  // u = 0, d = 0: m v' = 0 and J theta'' = 0, so v and omega keep their initial values while
  // the robot drives a circle of radius v/omega.
  const double v0 = 0.5, w0 = 0.3;
  AnalyticPlant p = Make({0, 0, 0.2, v0 * std::cos(0.2), v0 * std::sin(0.2), w0});
  Drive(p, {0, 0}, {0, 0, 0}, 1e-3, 10000);
  const State s = p.Measure();
  EXPECT_NEAR(Speed(s), v0, 1e-9);  // RK4 at 1 ms on a smooth circle: error ~1e-12
  EXPECT_NEAR(s.thetadot, w0, 1e-12);
  EXPECT_NEAR(s.theta, 0.2 + w0 * 10.0, 1e-9);
}

TEST(AnalyticPlant, ConstantDriveGivesLinearSpeed) {
  // m v' = u1 / r  ->  v = u1 t / (r m), heading unchanged.
  const double u1 = 2.0, t = 2.0;
  AnalyticPlant p = Make({0, 0, 0.3, 0, 0, 0});
  Drive(p, {u1, 0}, {0, 0, 0}, 1e-3, 2000);
  const RobotParams r = Robot();
  EXPECT_NEAR(Speed(p.Measure()), u1 * t / (r.wheel_radius * r.mass), 1e-10);
  EXPECT_NEAR(p.Measure().theta, 0.3, 1e-15);
}

TEST(AnalyticPlant, MassScaleSlowsAcceleration) {
  const double u1 = 2.0, t = 2.0;
  AnalyticPlant p = Make({0, 0, 0, 0, 0, 0}, Constraint::kExact, 1.3);
  Drive(p, {u1, 0}, {0, 0, 0}, 1e-3, 2000);
  const RobotParams r = Robot();
  EXPECT_NEAR(Speed(p.Measure()), u1 * t / (r.wheel_radius * r.mass * 1.3), 1e-10);
}

TEST(AnalyticPlant, ConstantSteerGivesQuadraticHeading) {
  // J theta'' = L u2 / r  ->  theta = L u2 t^2 / (2 r J).
  const double u2 = 0.4, t = 3.0;
  AnalyticPlant p = Make({0, 0, 0, 0, 0, 0});
  Drive(p, {0, u2}, {0, 0, 0}, 1e-3, 3000);
  const RobotParams r = Robot();
  EXPECT_NEAR(p.Measure().theta, r.half_track * u2 * t * t / (2 * r.wheel_radius * r.inertia), 1e-10);
}

TEST(AnalyticPlant, ExactConstraintHoldsUnderLateralDisturbance) {
  // With lambda = -m thetadot v - m d_lat the lateral speed w obeys w' = 0. After 20 s of
  // varying drive, steer and a disturbance with a lateral component, w must stay at rounding
  // level; 1e-9 m/s allows for RK4's O(dt^4) drift of the unconstrained coordinates.
  AnalyticPlant p = Make({0, 0, 0, 0, 0, 0});
  const double dt = 1e-3;
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const double t = i * dt;
    p.Step(ToWheels({1.0 + std::sin(t), 0.3 * std::cos(0.7 * t)}), {1.2, -1.2, 0.1}, dt);
    double out[3];
    p.ExtraValues({1.2, -1.2, 0.1}, out);
    worst = std::max(worst, std::abs(out[0]));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(AnalyticPlant, AsPrintedSideSlipsAtDLat) {
  // Heading 0, no steering: d_lat = d_x sin(0) - d_y cos(0) = -d_y, and w' = d_lat exactly,
  // so w(t) = -d_y t: the documented defect of (5) as printed.
  AnalyticPlant p = Make({0, 0, 0, 0, 0, 0}, Constraint::kAsPrinted);
  Drive(p, {0, 0}, {0, -1.0, 0}, 1e-3, 5000);
  double out[3];
  p.ExtraValues({0, -1.0, 0}, out);
  EXPECT_NEAR(out[0], 5.0, 1e-9);
  EXPECT_NEAR(p.Measure().y, -0.5 * 25.0, 1e-9);
}

TEST(AnalyticPlant, ExactAbsorbsLateralAndKeepsAlongTrack) {
  // Exact constraint: only the along-heading part d_x cos + d_y sin accelerates the robot.
  AnalyticPlant p = Make({0, 0, 0, 0, 0, 0});
  Drive(p, {0, 0}, {0.5, -1.0, 0}, 1e-3, 2000);
  const State s = p.Measure();
  EXPECT_NEAR(s.xdot, 1.0, 1e-12);
  EXPECT_NEAR(s.ydot, 0.0, 1e-12);
}

}  // namespace
}  // namespace wmr
