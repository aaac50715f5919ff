// References: analytic derivatives against central finite differences, and the paper's
// formulas reproduced.
#include "reference.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include <cmath>

#include "mathutil.h"

namespace wmr {
namespace {

struct Case {
  const char* name;
  ReferenceSpec spec;
  friend void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }
};

ReferenceSpec Kind(RefKind k) {
  ReferenceSpec s;
  s.type = k;
  if (k == RefKind::kSine) {
    s.x0 = 1; s.y0 = 1; s.vx = 0.2; s.amplitude = 0.25; s.omega = 0.2 * kPi;
  }
  if (k == RefKind::kCircle) { s.radius = 1.5; s.omega = 0.3; s.phase = 0.4; }
  if (k == RefKind::kLemniscate) { s.radius = 2.0; s.omega = 0.25; }
  if (k == RefKind::kLaneChange) {
    s.x0 = 0.5; s.y0 = -1; s.heading = 2.3; s.speed = 0.4; s.offset = -0.6; s.start = 2.0; s.change_time = 3.5;
  }
  if (k == RefKind::kWaypoints) {
    s.points = {{0, 0}, {1, 0.5}, {2, 0}, {3, 1}, {2.5, 2}};
    s.speed = 0.3;
  }
  return s;
}

class ReferenceDerivatives : public testing::TestWithParam<Case> {};

TEST_P(ReferenceDerivatives, MatchFiniteDifferences) {
  const Reference ref(GetParam().spec);
  // h = 1e-5 s: central differences have truncation error ~h^2 * |f'''| ~ 1e-10 and rounding
  // ~eps/h ~ 1e-11, so 1e-6 is a safe bound for every signal here.
  const double h = 1e-5, tol = 1e-6;
  const double end = std::min(ref.EndTime(), 30.0);
  for (double t = 0.37; t < end - 0.01; t += 1.13) {
    const RefSample a = ref.Sample(t - h), b = ref.Sample(t + h), c = ref.Sample(t);
    EXPECT_NEAR((b.x - a.x) / (2 * h), c.dx, tol) << "t=" << t;
    EXPECT_NEAR((b.y - a.y) / (2 * h), c.dy, tol) << "t=" << t;
    EXPECT_NEAR((b.dx - a.dx) / (2 * h), c.ddx, tol) << "t=" << t;
    EXPECT_NEAR((b.dy - a.dy) / (2 * h), c.ddy, tol) << "t=" << t;
    EXPECT_NEAR(WrapAngle(b.theta - a.theta) / (2 * h), c.dtheta, tol) << "t=" << t;
    EXPECT_NEAR((b.dtheta - a.dtheta) / (2 * h), c.ddtheta, tol) << "t=" << t;
    const PathSample pa = ref.Path(t - h), pb = ref.Path(t + h), pc = ref.Path(t);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR((pb.d2[i] - pa.d2[i]) / (2 * h), pc.d3[i], tol) << "t=" << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, ReferenceDerivatives,
                         testing::Values(Case{"line", Kind(RefKind::kLine)}, Case{"sine", Kind(RefKind::kSine)},
                                         Case{"circle", Kind(RefKind::kCircle)},
                                         Case{"lemniscate", Kind(RefKind::kLemniscate)},
                                         Case{"waypoints", Kind(RefKind::kWaypoints)},
                                         Case{"lane_change", Kind(RefKind::kLaneChange)}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Reference, PaperLine) {
  const Reference ref(Kind(RefKind::kLine));  // defaults: 0.25 t, 0.25 t
  for (double t : {0.0, 3.0, 17.5}) {
    const RefSample s = ref.Sample(t);
    EXPECT_DOUBLE_EQ(s.x, 0.25 * t);
    EXPECT_DOUBLE_EQ(s.y, 0.25 * t);
    EXPECT_DOUBLE_EQ(s.theta, kPi / 4);
    EXPECT_EQ(s.dtheta, 0.0);
  }
}

TEST(Reference, PaperSineEq47) {
  const Reference ref(Kind(RefKind::kSine));
  for (double t : {0.0, 1.3, 4.9, 12.0}) {
    const RefSample s = ref.Sample(t);
    EXPECT_NEAR(s.x, 1 + 0.2 * t, 1e-15);
    EXPECT_NEAR(s.y, 1 + 0.25 * std::sin(0.2 * kPi * t), 1e-15);
    EXPECT_NEAR(s.theta, std::atan(0.25 * kPi * std::cos(0.2 * kPi * t)), 1e-15);
  }
}

TEST(Reference, WaypointSplinePassesThroughPoints) {
  const ReferenceSpec spec = Kind(RefKind::kWaypoints);
  const Reference ref(spec);
  double s = 0;
  for (std::size_t i = 0; i < spec.points.size(); ++i) {
    if (i) s += std::hypot(spec.points[i][0] - spec.points[i - 1][0], spec.points[i][1] - spec.points[i - 1][1]);
    const RefSample r = ref.Sample(s / spec.speed);
    EXPECT_NEAR(r.x, spec.points[i][0], 1e-12);
    EXPECT_NEAR(r.y, spec.points[i][1], 1e-12);
  }
}

TEST(Reference, LaneChangeShiftsSidewaysSmoothly) {
  // heading pi/2 (north), offset 0.6 to the left (west) over [2, 5.5] s at 0.4 m/s
  ReferenceSpec spec = Kind(RefKind::kLaneChange);
  spec.heading = kPi / 2;
  spec.offset = 0.6;
  const Reference ref(spec);
  for (double t : {0.0, 1.0, 2.0}) {  // before: the line itself, heading along it
    const RefSample s = ref.Sample(t);
    EXPECT_NEAR(s.x, 0.5, 1e-12);
    EXPECT_NEAR(s.y, -1 + 0.4 * t, 1e-12);
    EXPECT_NEAR(s.theta, kPi / 2, 1e-12);
  }
  const RefSample mid = ref.Sample(2.0 + 3.5 / 2);  // halfway: half the shift, at the steepest
  EXPECT_NEAR(mid.x, 0.5 - 0.3, 1e-12);
  // sigma'(1/2) = 140 / 64 per change_time: the sideways speed there
  EXPECT_NEAR(mid.dx, -0.6 * 140.0 / 64.0 / 3.5, 1e-12);
  EXPECT_NEAR(mid.ddx, 0.0, 1e-12);
  for (double t : {5.5, 8.0, 20.0}) {  // after: the shifted line, heading along it again
    const RefSample s = ref.Sample(t);
    EXPECT_NEAR(s.x, 0.5 - 0.6, 1e-12);
    EXPECT_NEAR(s.y, -1 + 0.4 * t, 1e-12);
    EXPECT_NEAR(s.theta, kPi / 2, 1e-12);
    EXPECT_NEAR(s.dtheta, 0.0, 1e-12);
  }
  // jerk continuous at the ends of the shift (the C3 smoothstep): d3 -> 0 there
  EXPECT_NEAR(ref.Path(2.0 + 1e-6).d3[0], 0.0, 1e-5);  // its peak is about 3
  EXPECT_NEAR(ref.Path(5.5 - 1e-6).d3[0], 0.0, 1e-5);
}

TEST(Reference, UnwrapperIsContinuous) {
  // A circle turns through +-pi every lap; the unwrapped heading must grow linearly.
  ReferenceSpec spec = Kind(RefKind::kCircle);
  const Reference ref(spec);
  HeadingUnwrapper u;
  const double th0 = u(ref.Sample(0).theta);
  for (double t = 0.01; t < 60; t += 0.01) {
    EXPECT_NEAR(u(ref.Sample(t).theta) - th0, spec.omega * t, 1e-9);
  }
}

// The O(n) spline solve (NaturalSplineMoments) equals the dense solution, LU with partial
// pivoting on the full (n-2) x (n-2) matrix, bit for bit: random knots and points, n = 3 .. 40.
TEST(Reference, SplineMomentsEqualTheDenseSolutionBitForBit) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> chord(0.01, 3.0), coord(-5.0, 5.0);
  for (int n = 3; n <= 40; ++n)
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> s(n, 0.0);
      std::vector<std::array<double, 2>> pts(n);
      for (int i = 0; i < n; ++i) {
        if (i) s[i] = s[i - 1] + chord(rng);
        pts[i] = {coord(rng), coord(rng)};
      }
      for (int c = 0; c < 2; ++c) {
        Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n - 2, n - 2);
        Eigen::VectorXd rhs(n - 2);
        for (int i = 1; i < n - 1; ++i) {
          const double h0 = s[i] - s[i - 1], h1 = s[i + 1] - s[i];
          a(i - 1, i - 1) = 2.0 * (h0 + h1);
          if (i > 1) a(i - 1, i - 2) = h0;
          if (i < n - 2) a(i - 1, i) = h1;
          rhs(i - 1) = 6.0 * ((pts[i + 1][c] - pts[i][c]) / h1 - (pts[i][c] - pts[i - 1][c]) / h0);
        }
        const Eigen::VectorXd dense = a.partialPivLu().solve(rhs);
        const std::vector<double> m = NaturalSplineMoments(s, pts, c);
        ASSERT_EQ(m.size(), static_cast<std::size_t>(n));
        EXPECT_EQ(m.front(), 0.0);
        EXPECT_EQ(m.back(), 0.0);
        for (int i = 1; i < n - 1; ++i) EXPECT_EQ(m[i], dense(i - 1)) << "n " << n << " trial " << trial << " i " << i;
      }
    }
}

// 200000 waypoints (the dense matrix would take 320 GB): the spline is built and passes through
// its points; a sample near the end finds its segment (no scan from the start).
TEST(Reference, ManyWaypointsBuildAndPassThroughTheirPoints) {
  ReferenceSpec spec = Kind(RefKind::kWaypoints);
  spec.points.clear();
  for (int i = 0; i < 200000; ++i) spec.points.push_back({0.1 * i, 0.05 * std::sin(0.3 * i)});
  const Reference ref(spec);
  double s = 0;
  for (std::size_t i = 1; i < spec.points.size(); ++i)
    s += std::hypot(spec.points[i][0] - spec.points[i - 1][0], spec.points[i][1] - spec.points[i - 1][1]);
  const RefSample end = ref.Sample(s / spec.speed);
  EXPECT_NEAR(end.x, spec.points.back()[0], 1e-9);
  EXPECT_NEAR(end.y, spec.points.back()[1], 1e-9);
}

}  // namespace
}  // namespace wmr
