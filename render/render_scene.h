// What the renderer draws for one frame: the camera and the world's visible state, in engine terms.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/scenario.h"

namespace alight::render {

/// Randomisable appearance (domain randomisation of the rendered images).
struct Appearance {
  enum class Ground { kGrass, kAsphalt, kWater };
  Ground ground = Ground::kGrass;
  double light_intensity = 1.0;                    ///< [-] 0.3 (dusk) to 1.5 (bright sun)
  Eigen::Vector3d sun_direction_W{0.3, 0.2, 1.0};  ///< toward the sun (normalised by the renderer)
  double haze = 0.0;                               ///< [-] 0: clear; 1: thick (fog blend with distance)
  double glare = 0.0;                              ///< [-] 0: none; 1: strong sun glare blob
  double image_noise = 0.0;                        ///< [grey levels] Gaussian noise std added to the image (8-bit)
  double blur = 0.0;                               ///< [px] Gaussian blur sigma (0: none)
  std::uint64_t seed = 0;                          ///< for texture details and image noise
};

/// One frame's state.
struct RenderScene {
  Eigen::Vector3d camera_W = {0, 0, 10};  ///< [m] camera (gimbal) position
  double yaw = 0.0;                       ///< [rad] the UAV's heading (the gimbal holds the camera level)
  engine::CarrierSpec::Kind carrier = engine::CarrierSpec::Kind::kPad;
  Eigen::Vector3d deck_W = Eigen::Vector3d::Zero();          ///< [m] deck top centre
  Eigen::Quaterniond q_WC = Eigen::Quaterniond::Identity();  ///< deck frame C in W
  Eigen::Vector2d deck_size = {2.0, 2.0};                    ///< [m] length (X_C), width (Y_C)
  double deck_thickness = 0.02;                              ///< [m]
  engine::PadSpec pad;                                       ///< size, offset on deck, marker
};

}  // namespace alight::render
