// The fast-terminal helpers of math.h: value and derivative against finite differences, the C1
// patch continuous at |e| = phi and bounded near e = 0.
#include <gtest/gtest.h>

#include <cmath>

#include "mathutil.h"

namespace wmr {
namespace {

TEST(Terminal, SlopeMatchesFiniteDifferences) {
  const double h = 1e-7;
  for (double b : {0.55, 0.7, 0.9})
    for (double phi : {0.0, 0.02, 0.1})
      for (double e : {-1.3, -0.3, -0.05, -0.01, 0.004, 0.03, 0.2, 2.0}) {
        if (phi == 0.0 && std::abs(e) < 0.02) continue;  // raw term: slope blows up near 0
        if (std::abs(std::abs(e) - phi) < 2 * h) continue;
        const double fd = (Terminal(e + h, b, phi).value - Terminal(e - h, b, phi).value) / (2 * h);
        // central differences: relative error ~ h^2 |f'''/f'| plus rounding eps/h
        EXPECT_NEAR(Terminal(e, b, phi).slope, fd, 1e-6 * (1 + std::abs(fd))) << b << " " << phi << " " << e;
      }
}

TEST(Terminal, OutsideThePatchItIsSigB) {
  EXPECT_DOUBLE_EQ(Terminal(0.5, 0.7, 0.02).value, std::pow(0.5, 0.7));
  EXPECT_DOUBLE_EQ(Terminal(-0.5, 0.7, 0.02).value, -std::pow(0.5, 0.7));
}

TEST(Terminal, PatchIsC1AtPhiAndBoundedAtZero) {
  const double b = 0.7, phi = 0.02, eps = 1e-12;
  const auto in = Terminal(phi - eps, b, phi), out = Terminal(phi + eps, b, phi);
  EXPECT_NEAR(in.value, out.value, 1e-10);
  EXPECT_NEAR(in.slope, out.slope, 1e-8);
  // at e = 0 the slope is t1 = (2 - b) phi^(b-1), finite, where the raw slope is infinite
  const auto zero = Terminal(0.0, b, phi);
  EXPECT_EQ(zero.value, 0.0);
  EXPECT_NEAR(zero.slope, (2 - b) * std::pow(phi, b - 1), 1e-12);
  for (double e = -phi; e <= phi; e += phi / 100) EXPECT_LE(Terminal(e, b, phi).slope, zero.slope + 1e-12);
}

TEST(Power, SlopeMatchesFiniteDifferences) {
  const double h = 1e-7;
  for (double a : {1.0, 1.5, 2.1})
    for (double e : {-1.3, -0.01, 0.2, 2.0}) {
      const double fd = (Power(e + h, a).value - Power(e - h, a).value) / (2 * h);
      EXPECT_NEAR(Power(e, a).slope, fd, 1e-6 * (1 + std::abs(fd)));
    }
  // at 0 the slope is 0 for a > 1 (|e|^a is C1 there; a difference quotient converges only as h^(a-1))
  EXPECT_EQ(Power(0.0, 1.5).slope, 0.0);
  EXPECT_EQ(Power(0.0, 1.0).slope, 1.0);
}

TEST(WrapAngle, IntoMinusPiPi) {
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2 * kPi, 1e-15);
}

}  // namespace
}  // namespace wmr
