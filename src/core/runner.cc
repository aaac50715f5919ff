#include "runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <locale>
#include <sstream>
#include <stdexcept>

#include "controller.h"
#include "disturbance.h"
#include "guidance.h"
#include "mathutil.h"
#include "observer.h"
#include "reference.h"
#include "stages.h"

namespace wmr {

namespace {
std::atomic<int> g_stop{0};
static_assert(std::atomic<int>::is_always_lock_free, "RequestStop must be async-signal-safe");
}  // namespace

void RequestStop(int signal_number) { g_stop.store(signal_number, std::memory_order_relaxed); }
int StopRequested() { return g_stop.load(std::memory_order_relaxed); }
void ClearStop() { g_stop.store(0, std::memory_order_relaxed); }

bool StoppedFromOutside(const std::string& failure) {
  return failure.rfind(kInterruptedBySignal, 0) == 0 || failure == kStoppedByListener;
}

namespace {
// What one row of the log is made of.
struct RowInputs {
  const StepInfo& step;  // t, state, reference, error, applied torques, disturbance
  const Inputs& command;
  bool saturated;
  const Vec3& dhat;
};
struct BaseColumn {
  const char* name;
  double (*value)(const RowInputs&);
};
// The base columns of timeseries.csv, each with its value: one list, so names and values
// cannot fall out of step.
const BaseColumn kBaseColumns[] = {
    {"t", [](const RowInputs& r) { return r.step.t; }},
    {"x", [](const RowInputs& r) { return r.step.state.x; }},
    {"y", [](const RowInputs& r) { return r.step.state.y; }},
    {"theta", [](const RowInputs& r) { return r.step.state.theta; }},
    {"xd", [](const RowInputs& r) { return r.step.ref.x; }},
    {"yd", [](const RowInputs& r) { return r.step.ref.y; }},
    {"thetad", [](const RowInputs& r) { return r.step.ref.theta; }},
    {"ex", [](const RowInputs& r) { return r.step.error[0]; }},
    {"ey", [](const RowInputs& r) { return r.step.error[1]; }},
    {"etheta", [](const RowInputs& r) { return r.step.error[2]; }},
    {"vx", [](const RowInputs& r) { return r.step.state.xdot; }},
    {"vy", [](const RowInputs& r) { return r.step.state.ydot; }},
    {"omega", [](const RowInputs& r) { return r.step.state.thetadot; }},
    {"u1", [](const RowInputs& r) { return r.command.u1; }},
    {"u2", [](const RowInputs& r) { return r.command.u2; }},
    {"tau_r", [](const RowInputs& r) { return r.step.applied.right; }},
    {"tau_l", [](const RowInputs& r) { return r.step.applied.left; }},
    {"saturated", [](const RowInputs& r) { return r.saturated ? 1.0 : 0.0; }},
    {"dx", [](const RowInputs& r) { return r.step.disturbance[0]; }},
    {"dy", [](const RowInputs& r) { return r.step.disturbance[1]; }},
    {"dtheta", [](const RowInputs& r) { return r.step.disturbance[2]; }},
    {"dhat_x", [](const RowInputs& r) { return r.dhat[0]; }},
    {"dhat_y", [](const RowInputs& r) { return r.dhat[1]; }},
    {"dhat_theta", [](const RowInputs& r) { return r.dhat[2]; }},
};
}  // namespace

const std::vector<std::string>& BaseColumns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c;
    for (const auto& b : kBaseColumns) c.push_back(b.name);
    return c;
  }();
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
  p.wheel_angles = s.sensors.encoder_ticks > 0;
  return std::make_unique<AnalyticPlant>(p, InitialState(s));
}

namespace {
std::string Fmt(double v) {
  std::ostringstream o;
  o.imbue(std::locale::classic());  // a decimal point whatever the process's locale
  o.precision(6);
  o << v;
  return o.str();
}

// First bad quantity of the state, or empty; *reason says which kind.
std::string CheckState(const State& s, const Vec3& e, double t, double dt, const LimitsSpec& lim,
                       FailureReason* reason) {
  *reason = FailureReason::kDivergence;
  const double q[6] = {s.x, s.y, s.theta, s.xdot, s.ydot, s.thetadot};
  static const char* names[6] = {"x", "y", "theta", "xdot", "ydot", "thetadot"};
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(q[i])) return std::string(names[i]) + " is not finite";
  const double pe = std::hypot(e[0], e[1]);
  if (pe > lim.max_position_error) {
    *reason = FailureReason::kLostTrack;
    return "position error " + Fmt(pe) + " m exceeds limits.max_position_error " + Fmt(lim.max_position_error);
  }
  // from the primary index's first sample on (metrics.cc's half-step rule)
  if (lim.lost_track_error > 0 && pe > lim.lost_track_error && t >= kPrimaryIndex.from - 0.5 * dt) {
    *reason = FailureReason::kLostTrack;
    return "position error " + Fmt(pe) + " m exceeds limits.lost_track_error " + Fmt(lim.lost_track_error) +
           " after the settling allowance (" + Fmt(kPrimaryIndex.from) + " s)";
  }
  const double sp = std::hypot(s.xdot, s.ydot);
  if (sp > lim.max_speed) return "speed " + Fmt(sp) + " m/s exceeds limits.max_speed " + Fmt(lim.max_speed);
  if (std::abs(s.thetadot) > lim.max_speed)
    return "yaw rate " + Fmt(s.thetadot) + " rad/s exceeds limits.max_speed " + Fmt(lim.max_speed);
  return {};
}
}  // namespace

namespace {

// One run of the closed loop (runner.h): the state the loop carries between steps. A physics
// step k is split where the controller runs: BeginStep (measure, check), PrepareControl (what the
// controller sees), then, with the inputs, CompleteControl (saturate, hold, observe) and EndStep
// (log, accumulate, step the plant).
class ClosedLoop {
 public:
  ClosedLoop(const Scenario& s, Plant& plant, Controller& controller, StepListener* listener, RowSink* sink)
      : s_(s), plant_(plant), controller_(controller), listener_(listener), sink_(sink),
        dt_(s.time.physics_step), n_steps_(StepRatio(s.time.duration, dt_)),
        n_ctrl_(StepRatio(s.time.control_period, dt_)), n_log_(StepRatio(s.time.log_period, dt_)),
        control_period_(n_ctrl_ * dt_), reference_(s.reference), disturbance_(s.disturbances), observer_(s.observer),
        metrics_(s.metrics.settling_band), window_(s.metrics.settling_band),
        window_k_(std::lround(s.metrics.window_start / dt_)), stages_(MakeStages(s, control_period_, dt_)),
        sensing_(!stages_.sensing.empty()) {}

  void Start() {
    wall0_ = std::chrono::steady_clock::now();
    res_.scenario = s_.name;
    res_.controller = controller_.Name();
    res_.plant = plant_.Name();
    res_.has_window = s_.metrics.window_start > 0 && s_.metrics.window_start < s_.time.duration;
    res_.window_start = s_.metrics.window_start;
    SetUpLog();
    Advance();
  }

  bool Pending() const { return pending_; }
  const ControlContext& Context() const { return context_; }

  void Apply(const Inputs& u) {
    pending_ = false;
    if (!CompleteControl(u) || !EndStep(k_)) return;
    ++k_;
    Advance();
  }

  RunResult Finish() {
    if (sink_) {
      sink_->Rows(res_.rows.data(), res_.RowCount());
      res_.rows = {};
    }
    res_.metrics = metrics_.Finish();
    if (res_.has_window) res_.window = window_.Finish();
    res_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    outcome_ = {res_.complete, res_.failure, res_.reason, res_.failure_time};
    finished_ = true;
    return std::move(res_);
  }

  SteppedRun::Now Snapshot() const {
    const Outcome o = finished_ ? outcome_ : Outcome{res_.complete, res_.failure, res_.reason, res_.failure_time};
    return {t_, x_, sensing_ && observer_started_ ? meas_ : x_, ref_, e_, dhat_used_, command_, applied_,
            saturated_, o.complete, o.failure, o.reason, o.failure_time};
  }

 private:
  // Physics steps from k_ on, until a control instant waits for its inputs or the run ends.
  void Advance() {
    for (; k_ <= n_steps_; ++k_) {
      if (!BeginStep(k_)) return;
      if (k_ % n_ctrl_ == 0 && k_ < n_steps_) {
        PrepareControl();
        pending_ = true;
        return;
      }
      if (!EndStep(k_)) return;
    }
  }

  void SetUpLog() {
    res_.columns = BaseColumns();
    const auto ctrl_cols = LogNames(controller_);
    n_ctrl_cols_ = ctrl_cols.size();
    const auto plant_cols = plant_.ExtraColumns();
    n_plant_cols_ = plant_cols.size();
    res_.columns.insert(res_.columns.end(), ctrl_cols.begin(), ctrl_cols.end());
    res_.columns.insert(res_.columns.end(), plant_cols.begin(), plant_cols.end());
    // a stage exists only when on, so a default log keeps its columns
    for (const auto& st : stages_.sensing) res_.columns.insert(res_.columns.end(), st->Columns().begin(), st->Columns().end());
    for (const auto& st : stages_.actuation)
      res_.columns.insert(res_.columns.end(), st->Columns().begin(), st->Columns().end());
    n_cols_ = res_.columns.size();
    // in memory: the whole log reserved up front (bounded: a longer one grows); with a sink, one chunk
    const std::size_t total_rows = static_cast<std::size_t>(n_steps_ / n_log_ + 1);
    constexpr std::size_t kMaxReserveRows = std::size_t{1} << 20;
    res_.rows.reserve(std::min(total_rows, sink_ ? kSinkChunk : kMaxReserveRows) * n_cols_);
    if (sink_) sink_->Columns(res_.columns);
  }

  // The start of physics step k: measure and check; false when the run ends here.
  bool BeginStep(long k) {
    t_ = k * dt_;
    x_ = plant_.Measure();
    ref_ = reference_.Sample(t_);
    ref_.theta = unwrap_(ref_.theta);
    e_ = {x_.x - ref_.x, x_.y - ref_.y, WrapAngle(x_.theta - ref_.theta)};

    if (const int sig = StopRequested()) return Fail(FailureReason::kSignal, kInterruptedBySignal + std::to_string(sig), t_);
    if (listener_ && listener_->WantsStop()) return Fail(FailureReason::kListener, kStoppedByListener, t_);
    FailureReason why;
    if (std::string bad = CheckState(x_, e_, t_, dt_, s_.limits, &why); !bad.empty()) return Fail(why, bad, t_);
    return true;
  }

  // The rest of step k once its inputs are held; false when the run ends here.
  bool EndStep(long k) {
    at_wheels_ = applied_;
    for (const auto& st : stages_.actuation) at_wheels_ = st->Step(at_wheels_, StageCtx());
    if (observe_applied_) {  // the oracle: the torque that acts over this control period (observer.h)
      observer_.Update(s_.robot, Seen(), FromWheels(at_wheels_), control_period_);
      observe_applied_ = false;
    }
    const Vec3 d = disturbance_.At(t_);
    const StepInfo info{t_, x_, ref_, e_, applied_, d};
    if (k % n_log_ == 0 && !LogRow({info, command_, saturated_, dhat_used_})) return false;
    if (listener_) listener_->OnStep(info);
    if (k == n_steps_) return false;
    metrics_.Add(t_, dt_, e_, applied_, saturated_);
    if (res_.has_window && k >= window_k_) window_.Add(t_, dt_, e_, applied_, saturated_);
    plant_.Step(at_wheels_, d, dt_);
    if (std::string f = plant_.Failure(); !f.empty()) return Fail(plant_.FailureKind(), f, t_ + dt_);
    return true;
  }

  // What the controller sees: the measurement of the true state (sensors.h), the guided
  // reference, and the estimate from before this step's update (the observer starts from the
  // first measurement).
  void PrepareControl() {
    if (sensing_) {
      meas_ = x_;
      const StageContext ctx = StageCtx();
      for (const auto& st : stages_.sensing) meas_ = st->Read(meas_, ctx);
    }
    const State& m = Seen();
    if (!observer_started_) observer_.Reset(m);
    observer_started_ = true;
    context_.t = t_;
    context_.dt = control_period_;
    context_.state = m;
    context_.ref = LateralGuidance(ref_, m, s_.guidance.lateral_gain);
    context_.reference = &reference_;
    dhat_used_ = observer_.Estimate();
    if (controller_.UsesObserver()) context_.dhat = dhat_used_;
  }

  // The controller's inputs saturated and held; the observer then advances with the torques
  // commanded (or, observer.input applied, with the torques at the wheels, once the actuator has
  // stepped).
  bool CompleteControl(const Inputs& u) {
    command_ = u;
    res_.second_layer_den_min = std::fmin(res_.second_layer_den_min, controller_.SecondLayerDenominator());
    if (!std::isfinite(command_.u1) || !std::isfinite(command_.u2))
      return Fail(FailureReason::kController, std::string("controller output ") + (std::isfinite(command_.u1) ? "u2" : "u1") + " is not finite", t_);
    const double lim = s_.robot.torque_limit;
    const WheelTorques want = ToWheels(command_);
    applied_ = {Clamp(want.right, -lim, lim), Clamp(want.left, -lim, lim)};
    saturated_ = applied_.right != want.right || applied_.left != want.left;
    const Inputs u_applied = FromWheels(applied_);
    controller_.Applied(u_applied);
    if (s_.observer.input == FtdoInput::kApplied) observe_applied_ = true;  // once the actuator has stepped
    else observer_.Update(s_.robot, Seen(), u_applied, control_period_);
    return true;
  }
  // False (the run stops, the row dropped) when the controller logs other than its columns.
  bool LogRow(const RowInputs& in) {
    if (sink_ && res_.rows.size() == kSinkChunk * n_cols_) {
      sink_->Rows(res_.rows.data(), kSinkChunk);
      res_.rows.clear();  // keeps its capacity
    }
    const std::size_t base = res_.rows.size();
    res_.rows.resize(base + n_cols_);
    double* row = &res_.rows[base];
    for (const auto& b : kBaseColumns) *row++ = b.value(in);
    LogWriter w(row, n_ctrl_cols_);
    controller_.Log(w);
    if (w.count() != n_ctrl_cols_) {
      res_.rows.resize(base);
      return Fail(FailureReason::kController, "controller " + controller_.Name() + " logged " + std::to_string(w.count()) + " values for its " +
                      std::to_string(n_ctrl_cols_) + " columns",
                  in.step.t);
    }
    plant_.ExtraValues(in.step.disturbance, row + n_ctrl_cols_);
    row += n_ctrl_cols_ + n_plant_cols_;
    for (const auto& st : stages_.sensing) {
      st->Log(row);
      row += st->Columns().size();
    }
    for (const auto& st : stages_.actuation) {
      st->Log(row);
      row += st->Columns().size();
    }
    return true;
  }

  // What the controller and the FTDO see: the sensing stages' last reading, or the truth.
  const State& Seen() const { return sensing_ ? meas_ : x_; }
  StageContext StageCtx() const { return {t_, x_, plant_.WheelAngles(), plant_.WheelSpeeds()}; }

  bool Fail(FailureReason reason, const std::string& why, double t) {
    res_.complete = false;
    res_.failure = why;
    res_.reason = reason;
    res_.failure_time = t;
    return false;
  }

  const Scenario& s_;
  Plant& plant_;
  Controller& controller_;
  StepListener* listener_;
  RowSink* sink_;
  const double dt_;
  const long n_steps_, n_ctrl_, n_log_;
  const double control_period_;  // [s] n_ctrl_ physics steps
  const Reference reference_;
  const Disturbance disturbance_;
  Ftdo observer_;
  HeadingUnwrapper unwrap_;
  MetricsAccumulator metrics_, window_;
  const long window_k_;
  RunResult res_;
  struct Outcome {
    bool complete;
    std::string failure;
    FailureReason reason;
    double failure_time;
  } outcome_{true, {}, FailureReason::kNone, 0};  // res_'s, once Finish has handed it over
  bool finished_ = false;
  std::chrono::steady_clock::time_point wall0_;
  long k_ = 0;               // the physics step under way
  bool pending_ = false;     // step k_ waits for its inputs
  double t_ = 0;             // of step k_: time, true state, reference (theta unwrapped), error
  State x_;
  RefSample ref_;
  Vec3 e_{0, 0, 0};
  ControlContext context_;
  std::size_t n_ctrl_cols_ = 0, n_plant_cols_ = 0, n_cols_ = 0;
  Inputs command_;        // controller output (before saturation)
  WheelTorques applied_;  // held torques
  bool saturated_ = false;
  Vec3 dhat_used_{0, 0, 0};
  bool observer_started_ = false;
  bool observe_applied_ = false;  // observer.input applied: update after the actuator's step
  Stages stages_;         // between controller and plant (stages.h), in order
  const bool sensing_;    // a sensing stage is on: the controller sees meas_, not the truth
  State meas_;            // what the controller saw last
  WheelTorques at_wheels_;  // after the actuation stages (the held torques without one)
};

}  // namespace

class SteppedRun::Loop : public ClosedLoop {
 public:
  using ClosedLoop::ClosedLoop;
};

SteppedRun::SteppedRun(const Scenario& s, Plant& plant, Controller& controller, StepListener* listener, RowSink* sink)
    : loop_(std::make_unique<Loop>(s, plant, controller, listener, sink)) {}
SteppedRun::~SteppedRun() = default;
void SteppedRun::Start() { loop_->Start(); }
bool SteppedRun::Pending() const { return loop_->Pending(); }
const ControlContext& SteppedRun::Context() const { return loop_->Context(); }
void SteppedRun::Apply(const Inputs& u) {
  if (!loop_->Pending()) throw std::logic_error("SteppedRun::Apply: no control instant is pending");
  loop_->Apply(u);
}
SteppedRun::Now SteppedRun::Snapshot() const { return loop_->Snapshot(); }
RunResult SteppedRun::Finish() { return loop_->Finish(); }

// The closed loop is the stepped run driven by its own controller.
RunResult Simulate(const Scenario& s, Plant& plant, Controller& controller, StepListener* listener,
                   RowSink* sink) {
  ClosedLoop loop(s, plant, controller, listener, sink);
  loop.Start();
  while (loop.Pending()) loop.Apply(controller.Compute(loop.Context()));
  return loop.Finish();
}

}  // namespace wmr
