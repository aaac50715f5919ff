// Closed loop on the analytic plant, both paper scenarios, every controller: finite
// everywhere, adaptive gains positive and bounded, errors enter the settling band and stay.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "ahftsmc.h"
#include "controller_registry.h"
#include "list.h"  // s.controllers.Get
#include "runner.h"
#include "scenario_yaml.h"
#include "test_support.h"

namespace wmr {
namespace {

using namespace test;  // Paper, RunAnalytic

struct Case {
  std::string scenario, controller;
  friend void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario << "/" << c.controller; }
};

class ClosedLoop : public testing::TestWithParam<Case> {};

TEST_P(ClosedLoop, PaperStructureStaysFiniteAndHeadingSettles) {
  const RunResult r = RunAnalytic(Paper(GetParam().scenario, GetParam().controller, {}));
  ASSERT_TRUE(r.complete) << r.failure;
  ASSERT_GT(r.RowCount(), 0u);  // an empty log would pass the loop below
  for (double v : r.rows) ASSERT_TRUE(std::isfinite(v));
  ASSERT_TRUE(r.metrics.axis[2].settling_time.has_value());
  // hfsmac's Fourier estimator replays the start-up transient one basis period (2 pi / w0 =
  // 12.6 s) later, so "settles" here means within the run, not quickly
  EXPECT_LT(*r.metrics.axis[2].settling_time, 16.0);
  // The paper's constant weights leave the position error along (1, -1), the null direction of
  // s1 = sigma_x + sigma_y, uncorrected (docs/model.md, results/ahftsmc.md): bounded, not settled.
  EXPECT_LT(r.metrics.axis[0].max_abs, 0.3);
  EXPECT_LT(r.metrics.axis[1].max_abs, 0.3);
}

// The documented extension (docs/paper-notes.md section 3: heading-aligned second layer and lateral
// guidance), each controller with the gains tuned for it: the factorial's extended cell.
TEST_P(ClosedLoop, WithGuidanceEveryAxisSettles) {
  const RunResult r = RunAnalytic(Factorial(GetParam().scenario, "extended-noftdo", GetParam().controller, {}));
  ASSERT_TRUE(r.complete) << r.failure;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(r.metrics.axis[i].settling_time.has_value()) << "axis " << i;
    EXPECT_LT(*r.metrics.axis[i].settling_time, 16.0) << "axis " << i;
  }
}

std::vector<Case> AllCases() {
  std::vector<Case> cases;
  for (const auto& c : ControllerNames())
    for (const char* sc : {"line", "sine"}) cases.push_back({sc, c});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Paper, ClosedLoop, testing::ValuesIn(AllCases()),
                         [](const auto& info) { return info.param.scenario + "_" + info.param.controller; });

TEST(Ahftsmc, AdaptiveGainsStayPositiveAndBounded) {
  // A high learning rate pushes gains to their projection bounds; they must stay inside.
  for (const char* sc : {"line", "sine"}) {
    const Scenario s = Paper(sc, "ahftsmc", {"controllers.ahftsmc.adaptation.rate=500"});
    const RunResult r = RunAnalytic(s);
    ASSERT_TRUE(r.complete) << r.failure;
    const AhftsmcParams& p = s.controllers.Get<Ahftsmc>();
    const double g0[12] = {p.c1, p.c2, p.c3, p.c4, p.c5, p.c6, p.c7, p.c8, p.c9, p.kx, p.ky, p.k_theta};
    const char* names[12] = {"c1", "c2", "c3", "c4", "c5", "c6", "c7", "c8", "c9", "kx", "ky", "k_theta"};
    bool moved = false;
    for (int i = 0; i < 12; ++i) {
      const auto col = r.Column(names[i]);
      ASSERT_FALSE(col.empty()) << names[i];
      for (double v : col) {
        ASSERT_GT(v, 0.0) << names[i];
        ASSERT_GE(v, g0[i] / p.adaptation.bound_ratio - 1e-12) << names[i];
        ASSERT_LE(v, g0[i] * p.adaptation.bound_ratio + 1e-12) << names[i];
      }
      moved |= col.back() != g0[i];
    }
    EXPECT_TRUE(moved) << "adaptation changed no gain";
  }
}

TEST(Ahftsmc, AdaptationOffKeepsGains) {
  const Scenario s = Paper("sine", "ahftsmc", {"controllers.ahftsmc.adaptation.enabled=false"});
  const RunResult r = RunAnalytic(s);
  ASSERT_TRUE(r.complete) << r.failure;
  const AhftsmcParams& p = s.controllers.Get<Ahftsmc>();
  const std::map<std::string, double> gains = {
      {"c1", p.c1}, {"c2", p.c2}, {"c3", p.c3}, {"c4", p.c4}, {"c5", p.c5}, {"c6", p.c6},
      {"c7", p.c7}, {"c8", p.c8}, {"c9", p.c9}, {"kx", p.kx}, {"ky", p.ky}, {"k_theta", p.k_theta}};
  // every logged column is either a non-adaptive signal or a gain with a known initial value:
  // a new adaptive column fails here until it is added to `gains`
  const std::set<std::string> signals = {"s1", "s2", "sigma_x", "sigma_y", "jac_x", "jac_y", "jac_theta"};
  std::size_t checked = 0;
  for (const auto& name : LogNames(*MakeController(s))) {
    if (signals.count(name)) continue;
    const auto g = gains.find(name);
    ASSERT_NE(g, gains.end()) << "unclassified controller column " << name;
    const auto col = r.Column(name);
    ASSERT_FALSE(col.empty()) << name;
    for (double v : col) ASSERT_EQ(v, g->second) << name;
    ++checked;
  }
  EXPECT_EQ(checked, gains.size());
}

TEST(Ahftsmc, ObserverImprovesRejectionOfThePaperDisturbance) {
  // Ablation, sine scenario (48) with +30 % mass and inertia, the extended structure with the gains
  // tuned for it with the FTDO: RMSE from the disturbance onset (metrics.window_start = 8 s) with
  // the FTDO must be below half that without it on x and y (measured: 2.1e-5 / 6.8e-6 m with,
  // 1.4e-4 / 8.9e-5 m without). The paper's constant-weight structure
  // is not used here: its uncorrected offset (see above) dominates the window RMSE.
  const RunResult on = RunAnalytic(Factorial("sine", "extended-ftdo", "ahftsmc", {}));
  const RunResult off = RunAnalytic(Factorial("sine", "extended-ftdo", "ahftsmc", {"controllers.ahftsmc.use_observer=false"}));
  ASSERT_TRUE(on.has_window && off.has_window);
  for (int i = 0; i < 2; ++i) EXPECT_LT(on.window.axis[i].rmse, 0.5 * off.window.axis[i].rmse) << "axis " << i;
}

TEST(Ftdo, EstimateFollowsTheInjectedDisturbanceInClosedLoop) {
  // Sine scenario without parametric error: after the onset transient the lumped disturbance
  // is the acting part d_eff only, and d-hat must follow it. Measured worst 1.3e-3 m/s^2 after
  // t = 9 s; 0.01 m/s^2 is 0.5 % of the disturbance's peak.
  const RunResult r =
      RunAnalytic(Paper("sine", "ahftsmc", {"uncertainty.mass_scale=1", "uncertainty.inertia_scale=1"}));
  const auto t = r.Column("t"), dh = r.Column("dhat_x"), de = r.Column("dx_eff");
  const auto dhy = r.Column("dhat_y"), dey = r.Column("dy_eff");
  ASSERT_TRUE(r.complete) << r.failure;
  ASSERT_FALSE(t.empty());
  for (const auto* c : {&dh, &de, &dhy, &dey}) ASSERT_EQ(c->size(), t.size());  // absent column: size 0
  double worst = 0;
  std::size_t compared = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > 9.0) {
      worst = std::max({worst, std::abs(dh[i] - de[i]), std::abs(dhy[i] - dey[i])});
      ++compared;
    }
  ASSERT_GT(compared, 0u);
  EXPECT_LT(worst, 0.01);
}

}  // namespace
}  // namespace wmr
