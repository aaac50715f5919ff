// FTDO (7) alone on the analytic plant (exact constraint, nominal parameters, so the model is
// exact) driven by a known input: a feedforward that cancels the disturbance's effect on speed
// and yaw (so the robot stays at walking speed for the whole test) plus slow oscillations.
// d-hat must converge to the disturbance that acts, d_eff (the lateral part of d is absorbed
// by the wheels), on x and y, and to d_theta.
#include "observer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "analytic_plant.h"
#include "disturbance.h"

namespace wmr {
namespace {

struct Outcome {
  double worst_after;  // max |dhat - d| over all axes after t_conv
};

// Runs plant + observer for `duration` with observer period tau (= physics step) and reports
// the worst estimation error after t_conv, skipping `skip` seconds after each jump time.
Outcome RunObserver(const std::function<Vec3(double)>& d, double tau, double t_conv, double duration,
                    FtdoParams fp = {}, std::vector<double> jumps = {}, double skip = 0) {
  AnalyticPlantParams pp;
  const RobotParams& rb = pp.robot;
  AnalyticPlant plant(pp, {0, 0, 0.1, 0.3 * std::cos(0.1), 0.3 * std::sin(0.1), 0});
  Ftdo obs(fp);
  obs.Reset(plant.Measure());
  double worst = 0;
  const long n = std::lround(duration / tau);
  for (long k = 0; k < n; ++k) {
    const double t = k * tau;
    const State s = plant.Measure();
    const Vec3 dt = d(t);
    const double along = dt[0] * std::cos(s.theta) + dt[1] * std::sin(s.theta);
    const Inputs u{-rb.wheel_radius * rb.mass * along + 0.5 * std::sin(0.5 * t),
                   -rb.wheel_radius * rb.inertia / rb.half_track * dt[2] + 0.05 * std::sin(0.3 * t)};
    const Vec3 dhat = obs.Estimate();  // estimate available at t
    double extra[3];
    plant.ExtraValues(dt, extra);
    const Vec3 acting{extra[1], extra[2], dt[2]};
    bool near_jump = false;
    for (double j : jumps) near_jump |= t >= j && t < j + skip;
    if (t >= t_conv && !near_jump)
      for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(dhat[i] - acting[i]));
    obs.Update(pp.robot, s, u, tau);
    plant.Step(ToWheels(u), dt, tau);
  }
  return {worst};
}

Vec3 Paper48(double t) {
  return {0.5 * std::sin(3 * t) + 0.8 * std::cos(2 * t),
          -1.2 * std::cos(3 * t) + 0.2 * std::sin(5 * t) - 0.5 * std::cos(2 * t), 0.3 * std::sin(t)};
}

TEST(Ftdo, ConstantDisturbance) {
  const auto d = [](double) { return Vec3{1.2, -1.2, 0.5}; };
  // measured 1.5e-3 at tau = 1 ms (0.1 % of the step), converged in about 0.5 s
  const Outcome o = RunObserver(d, 1e-3, 1.0, 5.0);
  EXPECT_LT(o.worst_after, 5e-3);
}

TEST(Ftdo, StepDisturbance) {
  const auto d = [](double t) { return t < 2.0 ? Vec3{0, 0, 0} : Vec3{1.2, -1.2, 0.5}; };
  const Outcome o = RunObserver(d, 1e-3, 0.0, 6.0, {}, {0.0, 2.0}, 1.0);
  EXPECT_LT(o.worst_after, 5e-3);  // measured 1.7e-3: the step is a transient, then as constant
}

TEST(Ftdo, PaperSinusoid48) {
  const Outcome o = RunObserver(Paper48, 1e-3, 1.0, 10.0);
  // measured 4.1e-3 (0.2 % of the 1.9 m/s^2 amplitude): about one control period of lag,
  // tau |d'| with |d_y'| <= 5.6 m/s^3
  EXPECT_LT(o.worst_after, 0.015);
}

// The estimation error after convergence scales with the observer period (measured: about
// linear in tau for both discretisations, 17.5e-3 at 4 ms down to 2.0e-3 at 0.5 ms; the O(tau)
// part is the one-step lag and the sampled feedforward, which the homogeneous Taylor term does
// not remove).
TEST(Ftdo, BandShrinksWithTheStep) {
  for (auto disc : {FtdoDiscretization::kEuler, FtdoDiscretization::kHomogeneous}) {
    FtdoParams fp;
    fp.discretization = disc;
    double prev = 1e9;
    for (double tau : {4e-3, 2e-3, 1e-3, 5e-4}) {
      const double w = RunObserver(Paper48, tau, 1.0, 10.0, fp).worst_after;
      EXPECT_LT(w, 0.7 * prev) << "tau " << tau;  // halving tau must cut the band by > 30 %
      prev = w;
    }
  }
}

}  // namespace
}  // namespace wmr
