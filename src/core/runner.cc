#include "runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <sstream>

#include "disturbance.h"
#include "guidance.h"
#include "mathutil.h"
#include "observer.h"
#include "reference.h"

namespace wmr {

namespace {
std::atomic<int> g_stop{0};
static_assert(std::atomic<int>::is_always_lock_free, "RequestStop must be async-signal-safe");
}  // namespace

void RequestStop(int signal_number) { g_stop.store(signal_number, std::memory_order_relaxed); }
int StopRequested() { return g_stop.load(std::memory_order_relaxed); }

const std::vector<std::string>& BaseColumns() {
  static const std::vector<std::string> cols = {
      "t",     "x",     "y",      "theta",  "xd",     "yd",         "thetad",     "ex",
      "ey",    "etheta", "vx",    "vy",     "omega",  "u1",         "u2",         "tau_r",
      "tau_l", "saturated", "dx", "dy",     "dtheta", "dhat_x",     "dhat_y",     "dhat_theta"};
  return cols;
}

std::vector<double> RunResult::Column(const std::string& name) const {
  std::vector<double> out;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c] != name) continue;
    for (std::size_t r = 0; r < RowCount(); ++r) out.push_back(rows[r * columns.size() + c]);
  }
  return out;
}

State InitialState(const Scenario& s) {
  const InitialSpec& i = s.initial;
  return {i.x, i.y, i.theta, i.v * std::cos(i.theta), i.v * std::sin(i.theta), i.omega};
}

std::unique_ptr<Plant> MakeAnalyticPlant(const Scenario& s) {
  AnalyticPlantParams p;
  p.robot = s.robot;
  p.mass_scale = s.uncertainty.mass_scale;
  p.inertia_scale = s.uncertainty.inertia_scale;
  p.constraint = s.plant.constraint;
  return std::make_unique<AnalyticPlant>(p, InitialState(s));
}

namespace {
std::string Fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

// First bad quantity of the state, or empty.
std::string CheckState(const State& s, const Vec3& e, const LimitsSpec& lim) {
  const double q[6] = {s.x, s.y, s.theta, s.xdot, s.ydot, s.thetadot};
  static const char* names[6] = {"x", "y", "theta", "xdot", "ydot", "thetadot"};
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(q[i])) return std::string(names[i]) + " is not finite";
  const double pe = std::hypot(e[0], e[1]);
  if (pe > lim.max_position_error)
    return "position error " + Fmt(pe) + " m exceeds limits.max_position_error " + Fmt(lim.max_position_error);
  const double sp = std::hypot(s.xdot, s.ydot);
  if (sp > lim.max_speed) return "speed " + Fmt(sp) + " m/s exceeds limits.max_speed " + Fmt(lim.max_speed);
  if (std::abs(s.thetadot) > lim.max_speed)
    return "yaw rate " + Fmt(s.thetadot) + " rad/s exceeds limits.max_speed " + Fmt(lim.max_speed);
  return {};
}
}  // namespace

RunResult Simulate(const Scenario& s, Plant& plant, Controller& controller, StepListener* listener,
                   RowSink* sink) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunResult res;
  res.scenario = s.name;
  res.controller = controller.Name();
  res.plant = plant.Name();

  const double dt = s.time.physics_step;
  const long n_steps = StepRatio(s.time.duration, dt);
  const long n_ctrl = StepRatio(s.time.control_period, dt);
  const long n_log = StepRatio(s.time.log_period, dt);
  const double tau = n_ctrl * dt;

  const Reference reference(s.reference);
  const Disturbance disturbance(s.disturbances);
  Ftdo observer(s.observer);
  observer.Reset(plant.Measure());
  HeadingUnwrapper unwrap;
  MetricsAccumulator metrics(s.metrics.settling_band), window(s.metrics.settling_band);
  res.has_window = s.metrics.window_start > 0 && s.metrics.window_start < s.time.duration;
  res.window_start = s.metrics.window_start;
  const long window_k = std::lround(s.metrics.window_start / dt);

  res.columns = BaseColumns();
  const std::size_t n_base = res.columns.size();
  const auto ctrl_cols = controller.LogColumns();
  const auto plant_cols = plant.ExtraColumns();
  res.columns.insert(res.columns.end(), ctrl_cols.begin(), ctrl_cols.end());
  res.columns.insert(res.columns.end(), plant_cols.begin(), plant_cols.end());
  const std::size_t n_cols = res.columns.size();
  // in memory: the whole log reserved up front (bounded: a longer one grows); with a sink, one chunk
  const std::size_t total_rows = static_cast<std::size_t>(n_steps / n_log + 1);
  constexpr std::size_t kMaxReserveRows = std::size_t{1} << 20;
  res.rows.reserve(std::min(total_rows, sink ? kSinkChunk : kMaxReserveRows) * n_cols);
  if (sink) sink->Columns(res.columns);

  Inputs command;        // controller output (before saturation)
  WheelTorques applied;  // held torques
  bool saturated = false;
  Vec3 dhat_used{0, 0, 0};
  const double lim = s.robot.torque_limit;

  for (long k = 0; k <= n_steps; ++k) {
    const double t = k * dt;
    const State x = plant.Measure();
    RefSample ref = reference.Sample(t);
    ref.theta = unwrap(ref.theta);
    const Vec3 e{x.x - ref.x, x.y - ref.y, WrapAngle(x.theta - ref.theta)};

    if (const int sig = StopRequested()) {
      res.complete = false;
      res.failure = "interrupted by signal " + std::to_string(sig);
      res.failure_time = t;
      break;
    }
    if (std::string bad = CheckState(x, e, s.limits); !bad.empty()) {
      res.complete = false;
      res.failure = bad;
      res.failure_time = t;
      break;
    }
    if (k % n_ctrl == 0 && k < n_steps) {
      ControlContext c;
      c.t = t;
      c.dt = tau;
      c.state = x;
      c.ref = LateralGuidance(ref, x, s.guidance.lateral_gain);
      dhat_used = observer.Estimate();
      if (controller.UsesObserver()) c.dhat = dhat_used;
      command = controller.Compute(c);
      res.second_layer_den_min = std::fmin(res.second_layer_den_min, controller.SecondLayerDenominator());
      if (!std::isfinite(command.u1) || !std::isfinite(command.u2)) {
        res.complete = false;
        res.failure = std::string("controller output ") + (std::isfinite(command.u1) ? "u2" : "u1") +
                      " is not finite";
        res.failure_time = t;
        break;
      }
      const WheelTorques want = ToWheels(command);
      applied = {Clamp(want.right, -lim, lim), Clamp(want.left, -lim, lim)};
      saturated = applied.right != want.right || applied.left != want.left;
      const Inputs u_applied = FromWheels(applied);
      controller.Applied(u_applied);
      observer.Update(s.robot, x, u_applied, tau);
    }
    const Vec3 d = disturbance.At(t);

    if (k % n_log == 0) {
      if (sink && res.rows.size() == kSinkChunk * n_cols) {
        sink->Rows(res.rows.data(), kSinkChunk);
        res.rows.clear();  // keeps its capacity
      }
      const std::size_t base = res.rows.size();
      res.rows.resize(base + n_cols);
      double* row = &res.rows[base];
      const double vals[] = {t,          x.x,        x.y,        x.theta,      ref.x,         ref.y,
                             ref.theta,  e[0],       e[1],       e[2],         x.xdot,        x.ydot,
                             x.thetadot, command.u1, command.u2, applied.right, applied.left, saturated ? 1.0 : 0.0,
                             d[0],       d[1],       d[2],       dhat_used[0], dhat_used[1],  dhat_used[2]};
      static_assert(sizeof(vals) / sizeof(vals[0]) == 24, "base columns");
      std::copy(vals, vals + n_base, row);
      controller.LogValues(row + n_base);
      plant.ExtraValues(d, row + n_base + ctrl_cols.size());
    }
    if (listener) listener->OnStep({t, x, ref, e, applied, d});
    if (k == n_steps) break;
    metrics.Add(t, dt, e, applied, saturated);
    if (res.has_window && k >= window_k) window.Add(t, dt, e, applied, saturated);
    plant.Step(applied, d, dt);
    if (std::string f = plant.Failure(); !f.empty()) {
      res.complete = false;
      res.failure = f;
      res.failure_time = t + dt;
      break;
    }
  }
  if (sink) {
    sink->Rows(res.rows.data(), res.RowCount());
    res.rows = {};
  }
  res.metrics = metrics.Finish();
  if (res.has_window) res.window = window.Finish();
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace wmr
