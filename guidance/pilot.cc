// The simple pilots.
#include "guidance/pilot.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace alight::guidance {

HoldPilot::HoldPilot(double max_tilt_deg, bool follow_carrier, double kp, double kd)
    : max_tilt_(max_tilt_deg * std::numbers::pi / 180.0), follow_(follow_carrier), kp_(kp), kd_(kd) {}

PilotAction HoldPilot::Act(const Observation& o) { return engine::HoldAction(o, max_tilt_, follow_, kp_, kd_); }

ScriptPilot::ScriptPilot(engine::CommandScript script, double max_tilt_deg)
    : script_(std::move(script)), max_tilt_(max_tilt_deg * std::numbers::pi / 180.0) {
  if (script_.kind != engine::CommandScript::Kind::kAttitude)
    throw std::invalid_argument("a pilot script must be attitude-level (t, roll_deg, pitch_deg, yaw_deg, climb_rate)");
}

PilotAction ScriptPilot::Act(const Observation& o) {
  const auto& c = script_.At(o.t).attitude;
  PilotAction act;
  act.roll = std::clamp(c.roll / max_tilt_, -1.0, 1.0);
  act.pitch = std::clamp(c.pitch / max_tilt_, -1.0, 1.0);
  act.yaw = c.yaw;
  act.climb_rate = c.climb_rate;
  return act;
}

}  // namespace alight::guidance
