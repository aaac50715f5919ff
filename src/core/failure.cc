#include "failure.h"

#include <utility>

namespace wmr {

namespace {
const std::pair<FailureReason, const char*> kNames[] = {
    {FailureReason::kNone, ""},
    {FailureReason::kWheelSlip, "wheel_slip"},
    {FailureReason::kTipOver, "tip_over"},
    {FailureReason::kAirborne, "airborne"},
    {FailureReason::kDivergence, "divergence"},
    {FailureReason::kLostTrack, "lost_track"},
    {FailureReason::kEngine, "engine"},
    {FailureReason::kController, "controller"},
    {FailureReason::kSignal, "signal"},
    {FailureReason::kListener, "listener"},
};

bool Has(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }
}  // namespace

const char* FailureReasonName(FailureReason r) {
  for (const auto& [reason, name] : kNames)
    if (reason == r) return name;
  return "";
}

bool ParseFailureReason(const std::string& name, FailureReason* out) {
  for (const auto& [reason, n] : kNames)
    if (reason != FailureReason::kNone && name == n) {
      *out = reason;
      return true;
    }
  return false;
}

FailureReason ClassifyFailureText(const std::string& f) {
  if (f.rfind("interrupted by signal ", 0) == 0) return FailureReason::kSignal;
  if (f == "stopped by its listener") return FailureReason::kListener;
  if (Has(f, "lost ground contact")) return FailureReason::kAirborne;  // before reasons, every lift-off or roll-over
  if (Has(f, "MuJoCo")) return FailureReason::kEngine;
  if (Has(f, "max_position_error") || Has(f, "lost_track_error")) return FailureReason::kLostTrack;
  if (Has(f, "controller")) return FailureReason::kController;
  return FailureReason::kDivergence;
}

}  // namespace wmr
