// The pad's white as the renderer shades it (render/renderer.cc's shaders, restated on the CPU).
#include "engine/appearance.h"

#include <algorithm>
#include <cmath>

#include "engine/camera.h"

namespace alight::engine {

double WhiteLevel(const CameraSpec& camera, const AppearanceSpec& a, const Eigen::Vector3d& normal_W,
                  const Eigen::Vector3d& p_W, const Eigen::Vector3d& cam_W, double yaw) {
  const Eigen::Vector3d sun = a.sun_direction.norm() > 0 ? a.sun_direction.normalized() : Eigen::Vector3d::UnitZ();
  const double shade = kAmbientLight + (1.0 - kAmbientLight) * std::max(normal_W.normalized().dot(sun), 0.0);
  double grey = a.light * shade;
  if (a.haze > 0) {
    const double fog = 1.0 - std::exp(-a.haze / kHazeDistance * (p_W - cam_W).norm());
    const double fog_grey = 0.299 * kFogColour[0] + 0.587 * kFogColour[1] + 0.114 * kFogColour[2];
    grey += fog * (fog_grey * a.light - grey);
  }
  if (a.glare > 0) {
    // The blob's centre: the sun's reflection off level ground, in the ideal pinhole (as the renderer).
    const Eigen::Matrix3d R_IW = CameraModel::CameraToWorld(yaw).transpose();
    const Eigen::Vector3d sun_I = R_IW * Eigen::Vector3d(sun.x(), sun.y(), -sun.z());
    const Eigen::Vector3d p_I = R_IW * (p_W - cam_W);
    if (sun_I.z() > 1e-3 && p_I.z() > 1e-6) {
      const Eigen::Vector2d d(camera.fx * (p_I.x() / p_I.z() - sun_I.x() / sun_I.z()),
                              camera.fy * (p_I.y() / p_I.z() - sun_I.y() / sun_I.z()));
      const double radius = kGlareRadiusShare * std::max(camera.width, camera.height);
      grey += a.glare * std::exp(-d.squaredNorm() / (radius * radius));
    }
  }
  return grey;
}

}  // namespace alight::engine
