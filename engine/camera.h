// The gimbaled down-looking camera (paper Figs. 3-4) and the `oracle` observation source: the pad
// centre projected through the camera model (OpenCV's, distortion included), with the configured
// frame rate, latency, pixel noise and dropouts.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/random.h"
#include "engine/pad_fix.h"
#include "engine/scenario.h"

namespace alight::engine {

/// A distorted camera's rectified view: the pinhole camera with its focal lengths whose image holds
/// every pixel it images, up to this share of the image's width and height beyond each of its sides.
/// The tracker reads markers there (render/rectifier.h), and the oracle sees what it holds.
inline constexpr double kRectifiedGrowth = 0.5;

/// The rectified view's image (CameraModel::rectified): its size [px] and principal point [px]; its
/// focal lengths are the camera's, and it has no distortion. Without distortion, the camera's image.
struct RectifiedView {
  int width = 0, height = 0;
  double cx = 0.0, cy = 0.0;
};

/// The camera geometry: OpenCV's pinhole with Brown-Conrady distortion (the model of
/// cv::projectPoints, checked against it in tests/engine/test_camera.cc), on a roll-pitch gimbal.
class CameraModel {
 public:
  explicit CameraModel(const CameraSpec& spec);

  /// R_WI: the camera frame I (OpenCV: x right, y down, z the optical axis) in W, for UAV heading
  /// yaw [rad]. The gimbal cancels roll and pitch: z_I = -Z_W; the top of the image is the nose.
  static Eigen::Matrix3d CameraToWorld(double yaw);

  /// Projects p_W [m] seen from a camera at cam_W [m] with heading yaw [rad] to distorted pixel
  /// coordinates (OpenCV's, (0, 0) the centre of the top-left pixel). False when the point is behind
  /// the camera, lies outside the rectified view or beyond the distortion's fold (FoldRadius), or falls
  /// outside the image. rectified_px, if given: the point's pixel in the rectified view (set when true).
  bool Project(const Eigen::Vector3d& p_W, const Eigen::Vector3d& cam_W, double yaw, Eigen::Vector2d* px,
               Eigen::Vector2d* rectified_px = nullptr) const;

  /// The distorted pixel of the normalised image point (x/z, y/z): OpenCV's model, no bounds test.
  Eigen::Vector2d Distort(double xn, double yn) const;
  /// The normalised point (x/z, y/z) that Distort takes to pixel (u, v): its inverse inside the fold
  /// (a pixel beyond the fold's circle gives the point on the fold in its direction).
  Eigen::Vector2d Undistort(double u, double v) const;
  /// The rectified view: for a distorted camera, a pinhole image that holds every imaged pixel (capped
  /// by kRectifiedGrowth); otherwise the image itself.
  const RectifiedView& rectified() const { return rectified_; }

  /// Pixel deviation from the image centre [px] and its normalisation by half the width and height.
  Eigen::Vector2d Deviation(const Eigen::Vector2d& px) const { return {px.x() - spec_.cx, px.y() - spec_.cy}; }
  Eigen::Vector2d Normalised(const Eigen::Vector2d& deviation) const {
    return {deviation.x() / (spec_.width / 2.0), deviation.y() / (spec_.height / 2.0)};
  }

  /// The radial distortion's fold: the undistorted normalised radius r (x/z, y/z) at which the
  /// distorted radius r (1 + k1 r^2 + k2 r^4 + k3 r^6) stops growing, and that largest distorted
  /// radius. Beyond it the polynomial maps farther points back inward, over nearer ones: no lens
  /// images like that, so nothing beyond the fold is imaged (the renderer draws those pixels black,
  /// docs/scenario-format.md). Infinite when the polynomial never folds (no distortion, or e.g. k1 =
  /// -0.1, k2 = 0.02).
  double FoldRadius() const { return fold_r_; }
  double DistortedFoldRadius() const { return fold_rd_; }
  /// [px] How far the distorted pixel px lies inside the fold's circle (negative: past it), in units of
  /// the smaller focal length; infinite without a fold. The circle borders the image as its edge does.
  double InsideFoldPx(double u, double v) const {
    if (!std::isfinite(fold_rd_)) return fold_rd_;
    return (fold_rd_ - std::hypot((u - spec_.cx) / spec_.fx, (v - spec_.cy) / spec_.fy)) * std::min(spec_.fx, spec_.fy);
  }
  /// [px] The same for a pixel of the rectified view (rectified): how far inside the fold's circle
  /// there, in units of the smaller focal length.
  double InsideFoldRectifiedPx(double u, double v) const {
    if (!std::isfinite(fold_r_)) return fold_r_;
    return (fold_r_ - std::hypot((u - rectified_.cx) / spec_.fx, (v - rectified_.cy) / spec_.fy)) *
           std::min(spec_.fx, spec_.fy);
  }
  /// Whether a point imaged at px, at rectified_px in the rectified view, lies margin_px inside the
  /// view's border, the image's border and the fold's circle: where the tracker takes a marker's
  /// corner as whole (render/rectifier.h) and the oracle's visibility rule does too.
  bool InsideImage(const Eigen::Vector2d& px, const Eigen::Vector2d& rectified_px, double margin_px) const {
    auto within = [margin_px](const Eigen::Vector2d& q, int width, int height) {
      return q.x() >= margin_px && q.y() >= margin_px && q.x() <= width - 1 - margin_px &&
             q.y() <= height - 1 - margin_px;
    };
    return within(px, spec_.width, spec_.height) && within(rectified_px, rectified_.width, rectified_.height) &&
           InsideFoldPx(px.x(), px.y()) > margin_px;
  }
  /// Whether any distortion coefficient is non-zero.
  bool distorted() const { return distorted_; }

  const CameraSpec& spec() const { return spec_; }

 private:
  CameraSpec spec_;
  double fold_r_, fold_r2_, fold_rd_;
  bool distorted_;
  RectifiedView rectified_;
  void FindFold();
  void FindRectifiedView();
};

/// What a marker must be in the image to be read, for the tracker (render/tracker.cc) and the oracle's
/// visibility rule alike: whole, its corners this far inside the border, and its sides this long.
inline constexpr double kMarkerBorderPx = 2.0;    ///< [px]
inline constexpr double kMinMarkerSidePx = 12.0;  ///< [px]
/// A marker's white quiet zone, a share of its side: one cell of the largest cells (4x4 bits and the
/// border: 6 cells a side), and a half more for the corner's diagonal. Where the image ends in black
/// (a distortion's fold) the quiet zone must be inside it too, or the marker's border merges with it.
inline constexpr double kQuietZoneShare = 1.5 / 6.0;
/// The pad's outline (the colour fallback, far range) must be whole and at least this big (sqrt of its area).
inline constexpr double kMinOutlineSidePx = 9.0;  ///< [px]
/// [px] the oracle's error of a colour (outline) fix, per axis, before the configured pixel noise.
inline constexpr double kOutlineSigmaPx = 1.0;

/// What the camera can fix of the pad from where it is: the oracle's visibility rule. A marker fix
/// needs one of the pad's markers whole in the image and at least kMinMarkerSidePx a side; failing
/// that, an outline (colour) fix needs the whole pad in the image, small (no marker readable). Sides
/// are measured where the tracker reads them: in the rectified view (the image itself without distortion).
struct PadVisibility {
  FixKind kind = FixKind::kNone;
  double marker_side_px = 0.0;  ///< the largest whole marker's shortest side [px] (kMarker), rectified
  int markers = 0;              ///< whole, large-enough markers
};
/// pad_W: the pad centre; R_WP: pad axes (the deck's) in W.
PadVisibility VisiblePad(const CameraModel& camera, const PadSpec& pad, const Eigen::Vector3d& pad_W,
                         const Eigen::Matrix3d& R_WP, const Eigen::Vector3d& cam_W, double yaw);

/// One camera frame's result as the pilot receives it.
struct PadMeasurement {
  double t_frame = 0.0;  ///< [s] exposure time
  double t_ready = 0.0;  ///< [s] when the pilot gets it: exposure + latency (+ processing time)
  PadFix fix;            ///< the fix (noisy), kind kNone when not seen
  bool seen() const { return fix.found(); }
};

/// The `oracle` source for one UAV: takes a frame at each 1/rate, delivers it `latency` later. It fixes
/// the pad only where the tracker could (VisiblePad), with the configured pixel noise.
class OracleCamera {
 public:
  /// appearance: how the rendered images look, of which the oracle reads the pad white's level (the
  /// tracker error model's depth bias, TrackerErrorModel::DepthBias).
  OracleCamera(const CameraSpec& spec, const PadSpec& pad, std::uint64_t seed, const AppearanceSpec& appearance = {});

  /// Whether a frame is due at time t [s] (one at each k / rate).
  bool FrameDue(double t) const { return t + 1e-9 >= double(next_frame_) / model_.spec().rate; }
  /// Takes no frame before t (a waiting UAV's camera is off): the next is the first k / rate at or after t.
  void StartAt(double t) {
    next_frame_ = std::max(next_frame_, static_cast<long long>(std::ceil((t - 1e-9) * model_.spec().rate)));
  }
  /// Takes the due frame at t from the truth: the pad centre and axes (R_WP), the camera position, heading.
  void TakeFrame(double t, const Eigen::Vector3d& pad_W, const Eigen::Matrix3d& R_WP, const Eigen::Vector3d& cam_W,
                 double yaw);
  /// Records the due frame at t from a frame source's result instead of the oracle projection (the
  /// `rendered` source): the truth still decides InViewAtLastFrame(); processing_time [s] adds to the
  /// configured latency. The configured pixel noise and dropouts apply to the fix as to the oracle's,
  /// from the same draws (the tracker's own error and misses are in the fix already).
  void TakeProcessedFrame(double t, const Eigen::Vector3d& pad_W, const Eigen::Vector3d& cam_W, double yaw,
                          const PadFix& fix, double processing_time);
  /// The true (noise-free) pixel of the pad centre at the newest frame, when in view.
  const Eigen::Vector2d& TruePixelAtLastFrame() const { return true_px_; }
  /// Delivers the frames whose latency has passed by t (call every physics step, after TakeFrame).
  void Deliver(double t);
  /// FrameDue, TakeFrame if so, then Deliver.
  void Update(double t, const Eigen::Vector3d& pad_W, const Eigen::Matrix3d& R_WP, const Eigen::Vector3d& cam_W,
              double yaw) {
    if (FrameDue(t)) TakeFrame(t, pad_W, R_WP, cam_W, yaw);
    Deliver(t);
  }
  /// The newest measurement whose latency has passed by time t (seen = false before the first).
  const PadMeasurement& Latest() const { return latest_; }
  /// Whether the pad centre was inside the image at the newest frame (truth: no noise, no dropout,
  /// no latency), and whether any frame has been taken.
  bool InViewAtLastFrame() const { return in_view_; }
  bool HasFrame() const { return frames_ > 0; }
  const CameraModel& model() const { return model_; }

 private:
  CameraModel model_;
  PadSpec pad_;
  AppearanceSpec appearance_;
  common::Random rng_;
  std::vector<PadMeasurement> queue_;  // ring buffer of frames in flight
  size_t head_ = 0, size_ = 0;
  long long next_frame_ = 0;
  long long frames_ = 0;  // taken
  void Push(const PadMeasurement& m);
  // One frame's random numbers: the pixel noise (per axis, unit), the depth noise, the configured
  // dropout, the tracker-model miss.
  struct FrameDraws {
    Eigen::Vector2d n = Eigen::Vector2d::Zero();
    double n_z = 0.0;
    bool dropped = false;
    double miss_draw = 0.0;
  };
  FrameDraws Draw();
  FrameDraws DrawOwn();
  // The tracker model's own draws (TrackerErrorModel::stream >= 1): n, n_z and miss_draw as in
  // FrameDraws, drawn every frame; unused (and not drawn) with stream 0.
  common::Random own_rng_;
  PadMeasurement latest_;
  bool in_view_ = false;
  Eigen::Vector2d true_px_ = Eigen::Vector2d::Zero();
};

}  // namespace alight::engine
