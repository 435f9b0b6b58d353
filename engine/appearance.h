// The renderer's light model, in engine terms: the constants render/renderer.cc shades with, and the
// grey level it gives the pad's white, which the oracle's tracker error model reads (an 8-bit image
// clips what is brighter than 1, and a clipped edge reads toward its dark side: docs/tracker.md).
#pragma once

#include <Eigen/Core>

#include "engine/scenario.h"

namespace alight::engine {

inline constexpr double kAmbientLight = 0.35;      ///< [-] share of the light that is ambient (the rest: n . sun)
inline constexpr double kHazeDistance = 30.0;      ///< [m] at haze 1, 1 - 1/e of the fog colour at this distance
inline constexpr double kGlareRadiusShare = 0.35;  ///< the glare blob's 1/e radius, a share of the image's longer side
inline constexpr float kFogColour[3] = {0.78f, 0.82f, 0.86f};  ///< RGB, times the light

/// [-] the grey level (1: 255 before the clip) the renderer gives a white surface whose outward
/// normal is normal_W, at p_W [m] seen from cam_W [m] with heading yaw [rad] through camera: the
/// light times the face's shade (ambient plus diffuse), blended toward the fog by the haze over the
/// distance, plus the glare blob at the sun's reflection off level ground. Grey by OpenCV's weights.
double WhiteLevel(const CameraSpec& camera, const AppearanceSpec& appearance, const Eigen::Vector3d& normal_W,
                  const Eigen::Vector3d& p_W, const Eigen::Vector3d& cam_W, double yaw);

/// [-] the share of a dark-to-white edge's ramp above the 8-bit clip: 1 - 1 / white from white 1 up.
inline double ClipShare(double white) { return white > 1.0 ? 1.0 - 1.0 / white : 0.0; }

}  // namespace alight::engine
