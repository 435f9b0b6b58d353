// Station keeping of waiting UAVs.
#include "engine/observation.h"

#include <algorithm>
#include <cmath>

#include "vehicles/multicopter.h"

namespace alight::engine {

PilotAction HoldAction(const Observation& o, double max_tilt, bool follow, double kp, double kd) {
  // Desired horizontal acceleration in W, then in the heading frame: pitch accelerates along the
  // nose (a_fwd = g tan theta), roll toward the right wing (a_left = -g tan phi).
  const Eigen::Vector3d target = follow ? Eigen::Vector3d(o.pad_W + o.start_offset) : o.hold_W;
  const Eigen::Vector3d target_v = follow ? o.pad_v_W : Eigen::Vector3d::Zero();
  const Eigen::Vector2d a = kp * (target - o.p_W).head<2>() - kd * (o.v_W - target_v).head<2>();
  const double c = std::cos(o.euler[2]), s = std::sin(o.euler[2]);
  const double a_fwd = c * a.x() + s * a.y(), a_left = -s * a.x() + c * a.y();
  PilotAction act;
  act.pitch = std::clamp(std::atan(a_fwd / vehicles::kGravity) / max_tilt, -1.0, 1.0);
  act.roll = std::clamp(-std::atan(a_left / vehicles::kGravity) / max_tilt, -1.0, 1.0);
  act.climb_rate = 0.0;
  return act;
}

}  // namespace alight::engine
