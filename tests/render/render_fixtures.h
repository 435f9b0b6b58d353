// What the rendered-pipeline tests share: the shipped camera and one EGL context for the process.
#pragma once

#include <cmath>
#include <cstdlib>

#include <opencv2/core.hpp>

#include "engine/scenario.h"
#include "render/egl_context.h"

namespace alight::testing {

/// scenarios/library/base.yaml's camera: 640x480, 78 deg; with distortion, a mild barrel.
inline engine::CameraSpec ShippedCamera(bool distortion) {
  engine::CameraSpec c;
  c.fx = c.fy = 320.0 / std::tan(39.0 * M_PI / 180.0);
  c.cx = 319.5;
  c.cy = 239.5;
  if (distortion) c.distortion = {-0.12, 0.03, 0.0005, -0.0005, 0.0};
  return c;
}

/// 320x240 at 120 deg with a polynomial that folds over inside the image (k1 -0.3, k2 0.09, k3 -0.01:
/// scenarios/probes/lowres_fisheye_truck.yaml's camera).
inline engine::CameraSpec FoldingCamera() {
  engine::CameraSpec c;
  c.width = 320;
  c.height = 240;
  c.fx = c.fy = 160.0 / std::tan(60.0 * M_PI / 180.0);
  c.cx = 159.5;
  c.cy = 119.5;
  c.distortion = {-0.3, 0.09, 0.0, 0.0, -0.01};
  return c;
}

/// One headless context for the whole test process (OpenCV on one thread, as the tools run it).
inline render::EglContext& Context() {
  static render::EglContext* context = [] {
    unsetenv("DISPLAY");
    cv::setNumThreads(1);
    return new render::EglContext();
  }();
  return *context;
}

}  // namespace alight::testing
