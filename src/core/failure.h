// Why a run stopped early, machine-readable, beside its human-readable failure text
// (RunResult::failure). metrics.json, results.jsonl, the sweep tables and the report count runs
// by it; its name (FailureReasonName) is what they write.
#pragma once

#include <string>

namespace wmr {

enum class FailureReason {
  kNone,        // complete
  kWheelSlip,   // a driven wheel slipped faster than limits.max_wheel_slip for limits.wheel_slip_time
  kTipOver,     // the chassis tilted beyond limits.max_tilt (rolled or pitched over), or rocked onto its caster
  kAirborne,    // no part of the robot touched the floor for kMaxAirborne (on its caster: kTipOver)
  kDivergence,  // a non-finite state, or a speed or yaw rate beyond limits.max_speed
  kLostTrack,   // the position error beyond limits.max_position_error, or lost_track_error after 5 s
  kEngine,      // the physics engine's warning or error (MuJoCo)
  kController,  // the controller's fault: a non-finite output, a wrong log, a Python law's exception
  kSignal,      // stopped from outside: a signal
  kListener,    // stopped from outside: its listener (the viewer's window closed)
};

// "wheel_slip", "tip_over", ...; "" for kNone.
const char* FailureReasonName(FailureReason r);
// The reason of `name` (FailureReasonName's), false if none is.
bool ParseFailureReason(const std::string& name, FailureReason* out);
// The reason of a failure text written before reasons were recorded (old results.jsonl lines):
// from its wording, as tools/report_lib.py classifies them.
FailureReason ClassifyFailureText(const std::string& failure);

}  // namespace wmr
