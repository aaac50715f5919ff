// Metrics on synthetic signals with known answers.
#include "metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace wmr {
namespace {

TEST(Metrics, ConstantError) {
  // e = 0.1 on every axis for 10 s: ise = 0.01 * 10, iae = 0.1 * 10, rmse = 0.1.
  MetricsAccumulator m({0.05, 0.05, 0.05});
  const double dt = 0.01;
  for (int i = 0; i < 1000; ++i) m.Add(i * dt, dt, {0.1, -0.1, 0.1}, {1.0, 1.0}, false);
  const Metrics r = m.Finish();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(r.axis[a].ise, 0.1, 1e-12);
    EXPECT_NEAR(r.axis[a].iae, 1.0, 1e-12);
    EXPECT_NEAR(r.axis[a].rmse, 0.1, 1e-12);
    EXPECT_DOUBLE_EQ(r.axis[a].max_abs, 0.1);
    EXPECT_FALSE(r.axis[a].settling_time.has_value());  // outside the band at the end
  }
  EXPECT_NEAR(r.control_effort, 2.0 * 10.0, 1e-9);  // (1 + 1) N^2 m^2 for 10 s
  EXPECT_EQ(r.chattering, 0.0);
  EXPECT_NEAR(r.duration, 10.0, 1e-12);
}

TEST(Metrics, ExponentialDecaySettling) {
  // e = exp(-t): enters |e| <= 0.05 at t = ln 20 = 2.9957 s. With samples every 1 ms covering
  // [t, t + dt), the settling time is the end of the last sample outside: within one dt.
  MetricsAccumulator m({0.05, 0.05, 0.05});
  const double dt = 1e-3;
  for (int i = 0; i < 10000; ++i) {
    const double e = std::exp(-i * dt);
    m.Add(i * dt, dt, {e, 0.0, -e}, {0, 0}, false);
  }
  const Metrics r = m.Finish();
  ASSERT_TRUE(r.axis[0].settling_time.has_value());
  EXPECT_NEAR(*r.axis[0].settling_time, std::log(20.0), dt);
  EXPECT_NEAR(*r.axis[2].settling_time, std::log(20.0), dt);
  EXPECT_EQ(*r.axis[1].settling_time, 0.0);  // never outside
  // ise of exp(-t) on [0, 10] = (1 - e^-20)/2; the left rectangle rule overestimates by ~dt/2
  EXPECT_NEAR(r.axis[0].ise, 0.5, 1e-3);
}

TEST(Metrics, LeavingTheBandLaterMovesSettling) {
  MetricsAccumulator m({0.05, 0.05, 0.05});
  const double dt = 0.1;
  for (int i = 0; i < 100; ++i) {
    const double t = i * dt;
    const double e = (t >= 5.0 && t < 6.0) ? 0.2 : 0.0;  // a disturbance bump on [5, 6)
    m.Add(t, dt, {e, 0, 0}, {0, 0}, false);
  }
  EXPECT_NEAR(*m.Finish().axis[0].settling_time, 6.0, 1e-9);
}

TEST(Metrics, ChatteringIsTotalVariationPerSecond) {
  // tau_r alternates +-1 every step: |delta| = 2 per step, 99 steps in 1 s (100 samples).
  MetricsAccumulator m({1, 1, 1});
  const double dt = 0.01;
  for (int i = 0; i < 100; ++i) m.Add(i * dt, dt, {0, 0, 0}, {i % 2 ? 1.0 : -1.0, 0.0}, i % 2 == 0);
  const Metrics r = m.Finish();
  EXPECT_NEAR(r.chattering, 2.0 * 99 / 1.0, 1e-9);
  EXPECT_NEAR(r.saturation_fraction, 0.5, 1e-12);
}

TEST(Metrics, PositionIsEuclideanAndHeadingApart) {
  // (ex, ey) = (0.3, 0.4) for 10 s: |e| = 0.5, so position rmse = max = 0.5, iae = 5, ise = 2.5;
  // the heading error of 2 rad is in heading only.
  MetricsAccumulator m({0.05, 0.05, 0.05});
  const double dt = 0.01;
  for (int i = 0; i < 1000; ++i) m.Add(i * dt, dt, {0.3, -0.4, 2.0}, {0, 0}, false);
  const Metrics r = m.Finish();
  EXPECT_NEAR(r.position.rmse, 0.5, 1e-12);
  EXPECT_NEAR(r.position.iae, 5.0, 1e-9);
  EXPECT_NEAR(r.position.ise, 2.5, 1e-9);
  EXPECT_NEAR(r.position.max_abs, 0.5, 1e-12);
  EXPECT_NEAR(r.heading.rmse, 2.0, 1e-12);
  ASSERT_TRUE(r.primary.has_value());
  EXPECT_NEAR(*r.primary, 0.5, 1e-12);
}

TEST(Metrics, PrimaryIgnoresTheStartUp) {
  // |e| = 1 m before the settling allowance, (0.03, 0.04) -> 0.05 m after, 10 s in all: the primary
  // index is 0.05 exactly; the whole-run position rmse sqrt((1 * 5 + 0.0025 * 5) / 10) keeps the start.
  ASSERT_EQ(kPrimaryIndex.from, 5.0);
  MetricsAccumulator m({0.05, 0.05, 0.05});
  const double dt = 0.001;
  for (int i = 0; i < 10000; ++i) {
    const double t = i * dt;
    m.Add(t, dt, t < 5.0 ? Vec3{1.0, 0.0, 1.0} : Vec3{0.03, 0.04, 0.0}, {0, 0}, false);
  }
  const Metrics r = m.Finish();
  ASSERT_TRUE(r.primary.has_value());
  EXPECT_NEAR(*r.primary, 0.05, 1e-12);
  EXPECT_NEAR(r.position.rmse, std::sqrt(0.50125), 1e-9);
}

TEST(Metrics, PrimaryStartsAtTheSampleAtFiveSeconds) {
  // e = 1 on the samples before t = 5 s, 0 from the sample at 5 s on (k * dt in floating point
  // is not exactly 5): nothing of the start leaks in, the sample at 5 s is counted.
  const double dt = 0.001;
  MetricsAccumulator zero({1, 1, 1}), one({1, 1, 1});
  for (int i = 0; i < 6000; ++i) {
    zero.Add(i * dt, dt, i < 5000 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 0.0, 0.0}, {0, 0}, false);
    one.Add(i * dt, dt, i == 5000 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 0.0, 0.0}, {0, 0}, false);
  }
  EXPECT_EQ(*zero.Finish().primary, 0.0);
  EXPECT_NEAR(*one.Finish().primary, std::sqrt(dt / 1.0), 1e-12);  // one sample of 1 in 1 s
}

TEST(Metrics, PrimaryUnsetWhenTheRunEndsBeforeItsStart) {
  MetricsAccumulator m({1, 1, 1});
  for (int i = 0; i < 400; ++i) m.Add(i * 0.01, 0.01, {1, 1, 1}, {0, 0}, false);
  EXPECT_FALSE(m.Finish().primary.has_value());
}

TEST(Metrics, PositionSettlesWhenBothAxesHave) {
  // x leaves its band last at 3 s, y at 6 s: position settles at 6 s; y never settling leaves it unset.
  MetricsAccumulator m({0.05, 0.05, 0.05}), never({0.05, 0.05, 0.05});
  const double dt = 0.1;
  for (int i = 0; i < 100; ++i) {
    const double t = i * dt;
    m.Add(t, dt, {t < 2.95 ? 0.2 : 0.0, t < 5.95 ? 0.2 : 0.0, 0.0}, {0, 0}, false);
    never.Add(t, dt, {0.0, 0.2, 0.0}, {0, 0}, false);
  }
  const Metrics r = m.Finish();
  EXPECT_NEAR(*r.axis[0].settling_time, 3.0, 1e-9);
  EXPECT_NEAR(*r.position.settling_time, 6.0, 1e-9);
  EXPECT_FALSE(never.Finish().position.settling_time.has_value());
}

}  // namespace
}  // namespace wmr
