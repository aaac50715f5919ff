// Microbenchmarks (Google Benchmark) of the control laws, the observer and one plant step.
// `wmr bench` makes the paired, whole-loop measurements; these isolate the pieces.
//   build/bench/wmr_microbench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <mujoco/mujoco.h>

#include "controller_registry.h"
#include "mujoco_plant.h"
#include "observer.h"
#include "runner.h"
#include "scenario_yaml.h"

namespace wmr {
namespace {

Scenario Sine() { return LoadScenarioFile(std::string(WMR_SOURCE_DIR) + "/configs/paper/sine.yaml"); }

ControlContext Context(double t) {
  const Scenario s = Sine();
  const Reference ref(s.reference);
  ControlContext c;
  c.t = t;
  c.dt = 1e-3;
  c.ref = ref.Sample(t);
  c.state = {c.ref.x + 0.03, c.ref.y - 0.02, c.ref.theta + 0.01, c.ref.dx, c.ref.dy, c.ref.dtheta};
  return c;
}

void BM_Controller(benchmark::State& st, std::string name) {
  Scenario s = Sine();
  s.controller = name;
  auto c = MakeController(s);
  ControlContext ctx = Context(3.0);
  for (auto _ : st) {
    ctx.t += 1e-3;
    benchmark::DoNotOptimize(c->Compute(ctx));
  }
}
// one case per listed controller (controllers/list.h)
[[maybe_unused]] const bool kControllersRegistered = [] {
  for (const auto& name : ControllerNames())
    benchmark::RegisterBenchmark(("BM_Controller/" + name).c_str(), BM_Controller, name);
  return true;
}();

void BM_Ftdo(benchmark::State& st) {
  const Scenario s = Sine();
  Ftdo f(s.observer);
  const ControlContext ctx = Context(3.0);
  f.Reset(ctx.state);
  for (auto _ : st) {
    f.Update(s.robot, ctx.state, {0.1, 0.01}, 1e-3);
    benchmark::DoNotOptimize(f.Estimate());
  }
}
BENCHMARK(BM_Ftdo);

void BM_AnalyticStep(benchmark::State& st) {
  const Scenario s = Sine();
  auto p = MakeAnalyticPlant(s);
  for (auto _ : st) p->Step({0.1, 0.1}, {0.2, -0.1, 0.0}, 1e-3);
}
BENCHMARK(BM_AnalyticStep);

void BM_MujocoStep(benchmark::State& st) {
  Scenario s = Sine();
  s.plant.type = "mujoco";
  MujocoPlant p(s);
  for (auto _ : st) p.Step({0.02, 0.02}, {0.2, -0.1, 0.0}, 1e-3);
}
BENCHMARK(BM_MujocoStep);

void BM_BareMjStep(benchmark::State& st) {
  Scenario s = Sine();
  s.plant.type = "mujoco";
  MujocoPlant p(s);
  const mjModel* m = p.model();
  UniqueMjData d = p.CopyData();
  d->ctrl[0] = d->ctrl[1] = 0.02;
  for (auto _ : st) mj_step(m, d.get());
}
BENCHMARK(BM_BareMjStep);

}  // namespace
}  // namespace wmr

BENCHMARK_MAIN();
