// The `rendered` observation source's interface: given what the camera sees, draw the frame and find
// the pad in it. render/ implements it (renderer + tracker); the engine itself never renders.
#pragma once

#include <Eigen/Core>

#include "engine/pad_fix.h"
#include "engine/scenario.h"
#include "vehicles/carrier_motion.h"

namespace alight::engine {

/// One camera frame to process.
struct FrameRequest {
  double t = 0.0;  ///< [s] exposure time
  int uav = 0;
  Eigen::Vector3d camera_W = Eigen::Vector3d::Zero();  ///< [m] gimbal position
  double yaw = 0.0;                                    ///< [rad] UAV heading
  vehicles::CarrierPose deck;                          ///< the deck's pose (top centre)
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();       ///< [m/s] body velocity, for overlays
};

/// What processing the frame found.
struct FrameResult {
  PadFix fix;  ///< kind kNone: not found (or refused)
  double confidence = 0.0;
  double processing_time = 0.0;  ///< [s] added to the camera's configured latency
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual FrameResult Process(const FrameRequest& request) = 0;
};

}  // namespace alight::engine
