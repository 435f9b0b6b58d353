// Camera projection through OpenCV and the oracle's timing.
#include "engine/camera.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "engine/appearance.h"

namespace alight::engine {

namespace {

// d(r_d)/dr of the radial polynomial, in s = r^2: 1 + 3 k1 s + 5 k2 s^2 + 7 k3 s^3.
double RadialSlope(const std::array<double, 5>& d, double s) {
  return 1.0 + s * (3.0 * d[0] + s * (5.0 * d[1] + s * 7.0 * d[4]));
}

}  // namespace

CameraModel::CameraModel(const CameraSpec& spec)
    : spec_(spec),
      fold_r_(std::numeric_limits<double>::infinity()),
      fold_r2_(fold_r_),
      fold_rd_(fold_r_),
      distorted_(std::any_of(spec.distortion.begin(), spec.distortion.end(), [](double d) { return d != 0.0; })) {
  // The first s = r^2 where the slope reaches 0: a scan to r = 25 (88 deg off the axis; the renderer
  // needs the fold even where Project's margin rejects points first), then bisection.
  const auto& d = spec_.distortion;
  if (d[0] == 0.0 && d[1] == 0.0 && d[4] == 0.0) return;  // no radial term: the slope is 1 everywhere
  constexpr double last = 625.0, step = 0.01;
  for (double s = step; s <= last + step; s += step) {
    if (RadialSlope(d, s) > 0.0) continue;
    double lo = s - step, hi = s;
    for (int i = 0; i < 60; ++i) (RadialSlope(d, 0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
    fold_r_ = std::sqrt(lo);
    fold_r2_ = lo;
    fold_rd_ = fold_r_ * (1.0 + lo * (d[0] + lo * (d[1] + lo * d[4])));
    break;
  }
}

Eigen::Matrix3d CameraModel::CameraToWorld(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R;
  // Columns: x_I = -Y_heading (right), y_I = -X_heading (aft, image down), z_I = -Z_W.
  R << s, -c, 0, -c, -s, 0, 0, 0, -1;
  return R;
}

bool CameraModel::Project(const Eigen::Vector3d& p_W, const Eigen::Vector3d& cam_W, double yaw,
                          Eigen::Vector2d* px) const {
  const Eigen::Vector3d p_I = CameraToWorld(yaw).transpose() * (p_W - cam_W);
  if (!(p_I.z() > 1e-6)) return false;
  // Reject points far outside the ideal image first: the distortion polynomial folds far-off points back.
  const double xn = p_I.x() / p_I.z(), yn = p_I.y() / p_I.z();
  const double margin = kProjectMargin;
  if (spec_.fx * xn + spec_.cx < -margin * spec_.width || spec_.fx * xn + spec_.cx > (1 + margin) * spec_.width ||
      spec_.fy * yn + spec_.cy < -margin * spec_.height || spec_.fy * yn + spec_.cy > (1 + margin) * spec_.height)
    return false;
  // OpenCV's model (cv::projectPoints, Brown-Conrady k1, k2, p1, p2, k3), written out: the test
  // checks it against cv::projectPoints itself. Inline because this runs at the camera rate per UAV.
  const auto& d = spec_.distortion;
  const double r2 = xn * xn + yn * yn;
  if (r2 >= fold_r2_) return false;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = xn * radial + 2.0 * d[2] * xn * yn + d[3] * (r2 + 2.0 * xn * xn);
  const double yd = yn * radial + d[2] * (r2 + 2.0 * yn * yn) + 2.0 * d[3] * xn * yn;
  *px = Eigen::Vector2d(spec_.fx * xd + spec_.cx, spec_.fy * yd + spec_.cy);
  // Inside the image: pixel centres from 0 to width - 1, so the border runs from -0.5 to width - 0.5.
  return px->x() >= -0.5 && px->x() <= spec_.width - 0.5 && px->y() >= -0.5 && px->y() <= spec_.height - 0.5;
}

double MarkerCellWarp(const CameraModel& camera, const PadSpec& pad, int marker, const Eigen::Vector3d& pad_W,
                      const Eigen::Matrix3d& R_WP, const Eigen::Vector3d& cam_W, double yaw) {
  const std::array<Eigen::Vector2d, 4> c = pad.MarkerCorners(marker);
  auto at = [&](double u, double v) {  // the marker's point (u, v) in [0, 1]^2, from corner 0 along 0-1 and 0-3
    const Eigen::Vector2d q = c[0] + u * (c[1] - c[0]) + v * (c[3] - c[0]);
    return Eigen::Vector3d(pad_W + R_WP * Eigen::Vector3d(q.x(), q.y(), 0.0));
  };
  std::array<Eigen::Vector2d, 4> px;
  const std::array<Eigen::Vector2d, 4> unit{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1),
                                            Eigen::Vector2d(0, 1)};
  for (int k = 0; k < 4; ++k)
    if (!camera.Project(at(unit[k].x(), unit[k].y()), cam_W, yaw, &px[k])) return -1.0;
  // The homography of the unit square onto the imaged corners (h33 = 1: eight equations, eight unknowns).
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const double x = unit[k].x(), y = unit[k].y(), X = px[k].x(), Y = px[k].y();
    A.row(2 * k) << x, y, 1, 0, 0, 0, -x * X, -y * X;
    A.row(2 * k + 1) << 0, 0, 0, x, y, 1, -x * Y, -y * Y;
    b(2 * k) = X;
    b(2 * k + 1) = Y;
  }
  const Eigen::Matrix<double, 8, 1> h = A.fullPivLu().solve(b);
  const int cells = std::max(1, MarkerBits(pad.dictionary)) + 2;
  const double cell_px =
      0.25 * ((px[1] - px[0]).norm() + (px[2] - px[1]).norm() + (px[3] - px[2]).norm() + (px[0] - px[3]).norm()) /
      cells;
  double worst = 0.0;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      const double u = (i + 0.5) / cells, v = (j + 0.5) / cells;
      Eigen::Vector2d imaged;
      if (!camera.Project(at(u, v), cam_W, yaw, &imaged)) return -1.0;
      const double w = h(6) * u + h(7) * v + 1.0;
      const Eigen::Vector2d mapped((h(0) * u + h(1) * v + h(2)) / w, (h(3) * u + h(4) * v + h(5)) / w);
      worst = std::max(worst, (imaged - mapped).norm());
    }
  return worst / cell_px;
}

PadVisibility VisiblePad(const CameraModel& camera, const PadSpec& pad, const Eigen::Vector3d& pad_W,
                         const Eigen::Matrix3d& R_WP, const Eigen::Vector3d& cam_W, double yaw) {
  const CameraSpec& c = camera.spec();
  // The square's four corners (pad axes) in the image, whole with the margin; its shortest side [px].
  // Beyond a distortion's fold the image is black (CameraModel::FoldRadius), a border too, and one a
  // marker merges with: its white quiet zone (quiet, a share of its side) must lie inside it as well.
  std::array<Eigen::Vector2d, 4> px;  // the last square's corners in the image
  auto whole = [&](const std::array<Eigen::Vector2d, 4>& corners, double quiet, double* side) {
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = pad_W + R_WP * Eigen::Vector3d(corners[k].x(), corners[k].y(), 0.0);
      if (!camera.Project(p, cam_W, yaw, &px[k])) return false;
      if (px[k].x() < kMarkerBorderPx || px[k].y() < kMarkerBorderPx || px[k].x() > c.width - 1 - kMarkerBorderPx ||
          px[k].y() > c.height - 1 - kMarkerBorderPx)
        return false;
    }
    *side = 1e30;
    for (int k = 0; k < 4; ++k) *side = std::min(*side, (px[k] - px[(k + 1) % 4]).norm());
    for (const Eigen::Vector2d& q : px)
      if (camera.InsideFoldPx(q.x(), q.y()) < kMarkerBorderPx + quiet * *side) return false;
    return true;
  };
  PadVisibility v;
  for (int i = 0; i < static_cast<int>(pad.markers.size()); ++i) {
    double side = 0.0;
    if (!whole(pad.MarkerCorners(i), kQuietZoneShare, &side) || side < kMinMarkerSidePx) continue;
    // Distortion bends the marker away from the homography its reading assumes (none without it).
    if (camera.distorted()) {
      const double warp = MarkerCellWarp(camera, pad, i, pad_W, R_WP, cam_W, yaw);
      if (warp < 0.0 || warp > kMaxCellWarp) continue;  // < 0: a cell centre not imaged
    }
    ++v.markers;
    v.kind = FixKind::kMarker;
    v.marker_side_px = std::max(v.marker_side_px, side);
  }
  if (v.kind == FixKind::kMarker) return v;
  const double h = pad.size / 2;
  double side = 0.0;
  const std::array<Eigen::Vector2d, 4> outline{Eigen::Vector2d(-h, h), Eigen::Vector2d(h, h), Eigen::Vector2d(h, -h),
                                               Eigen::Vector2d(-h, -h)};
  if (whole(outline, 0.0, &side) && side >= kMinOutlineSidePx) {
    v.kind = FixKind::kColour;
    // The diagonals 0-2 and 1-3: p0 + t (p2 - p0) = p1 + u (p3 - p1).
    const Eigen::Vector2d d02 = px[2] - px[0], d13 = px[3] - px[1], r = px[1] - px[0];
    const double den = d02.x() * d13.y() - d02.y() * d13.x();
    const double t = std::abs(den) > 1e-12 ? (r.x() * d13.y() - r.y() * d13.x()) / den : 0.5;
    v.outline_centre_px = px[0] + t * d02;
  }
  return v;
}

OracleCamera::OracleCamera(const CameraSpec& spec, const PadSpec& pad, std::uint64_t seed,
                           const AppearanceSpec& appearance)
    : model_(spec),
      pad_(pad),
      appearance_(appearance),
      rng_(seed),
      own_rng_(
          common::Mix64(seed ^ common::Mix64(static_cast<std::uint64_t>(std::max(0, spec.tracker_error.stream))))) {
  queue_.resize(static_cast<size_t>(std::ceil(spec.latency * spec.rate)) + 2);
}

void OracleCamera::TakeFrame(double t, const Eigen::Vector3d& pad_W, const Eigen::Matrix3d& R_WP,
                             const Eigen::Vector3d& cam_W, double yaw) {
  const CameraSpec& s = model_.spec();
  ++next_frame_;
  ++frames_;
  PadMeasurement m;
  m.t_frame = t;
  Eigen::Vector2d px;
  in_view_ = model_.Project(pad_W, cam_W, yaw, &px);
  const FrameDraws d = Draw();
  // The tracker model's draws: the camera's own (stream 0), or its own stream's (TrackerErrorModel::stream).
  const bool apart = s.tracker_error.stream > 0;
  const FrameDraws own = apart ? DrawOwn() : d;
  const PadVisibility seen = in_view_ ? VisiblePad(model_, pad_, pad_W, R_WP, cam_W, yaw) : PadVisibility{};
  // The tracker's own misses and error (the fitted model), beside the configured noise and dropouts.
  const Eigen::Vector3d ray_I = CameraModel::CameraToWorld(yaw).transpose() * (pad_W - cam_W);
  const double tan_view = ray_I.z() > 0 ? ray_I.head<2>().norm() / ray_I.z() : 0.0;
  const bool missed = seen.kind == FixKind::kMarker && own.miss_draw < s.tracker_error.MissRate(seen.marker_side_px);
  if (seen.kind != FixKind::kNone && !d.dropped && !missed) {
    PadFix& f = m.fix;
    f.kind = seen.kind;
    const double base =
        seen.kind == FixKind::kColour ? kOutlineSigmaPx : s.tracker_error.Sigma(seen.marker_side_px, tan_view);
    f.px_sigma = std::hypot(base, s.pixel_noise);
    // [px] the error: of the combined sigma from one draw, or the pixel noise and the tracker's apart.
    const Eigen::Vector2d e = apart ? Eigen::Vector2d(s.pixel_noise * d.n + base * own.n) : f.px_sigma * d.n;
    // A colour fix is where the tracker puts the ring's centre (the same as px without distortion).
    f.px = (seen.kind == FixKind::kColour && model_.distorted() ? seen.outline_centre_px : px) + e;
    if (seen.kind == FixKind::kMarker) {
      // The marker's pose, a monocular one: the ray of the fix's pixel times a depth read from the
      // marker's apparent size (TrackerErrorModel::DepthSigma), so that the depth's error moves the pad
      // along the ray: sideways by the ray's slope of it, as the tracker's pose does.
      const Eigen::Vector3d& p_I = ray_I;  // the true pad centre in I
      const double z = p_I.z();
      const double sigma_z = s.tracker_error.DepthSigma(z, seen.marker_side_px, f.px_sigma);
      // Its mean: the light's (a clipped white shrinks the marker), from the pad's white as rendered.
      const double white = WhiteLevel(s, appearance_, R_WP.col(2), pad_W, cam_W, yaw);
      const double bias_z = s.tracker_error.DepthBias(z, seen.marker_side_px, white);
      const Eigen::Vector3d ray(p_I.x() / z + e.x() / s.fx, p_I.y() / z + e.y() / s.fy, 1.0);
      f.has_pose = true;
      f.pad_I = (z + bias_z + sigma_z * own.n_z) * ray;
      // Its covariance to first order: the pixel's error across the ray at the depth, the depth's along it.
      const Eigen::Vector3d across(std::pow(f.px_sigma * z / s.fx, 2), std::pow(f.px_sigma * z / s.fy, 2), 0.0);
      f.cov_I = Eigen::Matrix3d(across.asDiagonal()) + sigma_z * sigma_z * ray * ray.transpose();
    }
  }
  true_px_ = in_view_ ? px : Eigen::Vector2d(std::nan(""), std::nan(""));
  m.t_ready = t + s.latency;
  Push(m);
}

void OracleCamera::TakeProcessedFrame(double t, const Eigen::Vector3d& pad_W, const Eigen::Vector3d& cam_W, double yaw,
                                      const PadFix& fix, double processing_time) {
  ++next_frame_;
  ++frames_;
  const CameraSpec& s = model_.spec();
  Eigen::Vector2d truth;
  in_view_ = model_.Project(pad_W, cam_W, yaw, &truth);
  true_px_ = in_view_ ? truth : Eigen::Vector2d(std::nan(""), std::nan(""));
  PadMeasurement m;
  m.t_frame = t;
  m.t_ready = t + s.latency + std::max(0.0, processing_time);
  // The configured noise and dropouts are the camera's, whatever made the fix: the same draws as the
  // oracle's frame would take (frame k of either source sees the same noise and drops).
  const FrameDraws d = Draw();
  if (fix.found() && !d.dropped) {
    m.fix = fix;
    if (s.pixel_noise > 0.0) {
      PadFix& f = m.fix;
      f.px += s.pixel_noise * d.n;
      f.px_sigma = std::hypot(fix.px_sigma, s.pixel_noise);
      if (f.has_pose) {
        // The pixel error carried to metres at the fix's depth, as the oracle's is.
        const double z = f.pad_I.z(), ex = s.pixel_noise * z / s.fx, ey = s.pixel_noise * z / s.fy;
        f.pad_I.x() += ex * d.n.x();
        f.pad_I.y() += ey * d.n.y();
        f.cov_I(0, 0) += ex * ex;
        f.cov_I(1, 1) += ey * ey;
      }
    }
  }
  Push(m);
}

OracleCamera::FrameDraws OracleCamera::Draw() {
  // Drawn every frame, in this order, so the stream depends neither on visibility nor on the source.
  FrameDraws d;
  d.n.x() = rng_.Normal();
  d.n.y() = rng_.Normal();
  d.n_z = rng_.Normal();
  d.dropped = rng_.Uniform() < model_.spec().dropout;
  d.miss_draw = rng_.Uniform();
  return d;
}

OracleCamera::FrameDraws OracleCamera::DrawOwn() {
  FrameDraws d;
  d.n.x() = own_rng_.Normal();
  d.n.y() = own_rng_.Normal();
  d.n_z = own_rng_.Normal();
  d.miss_draw = own_rng_.Uniform();
  return d;
}

void OracleCamera::Push(const PadMeasurement& m) {
  if (size_ == queue_.size()) {  // full: a frame waits longer than the queue was sized for; grow
    std::vector<PadMeasurement> bigger(queue_.size() * 2);
    for (size_t i = 0; i < size_; ++i) bigger[i] = queue_[(head_ + i) % queue_.size()];
    queue_ = std::move(bigger);
    head_ = 0;
  }
  queue_[(head_ + size_) % queue_.size()] = m;
  ++size_;
}

void OracleCamera::Deliver(double t) {
  while (size_ > 0 && queue_[head_].t_ready <= t + 1e-9) {
    latest_ = queue_[head_];
    head_ = (head_ + 1) % queue_.size();
    --size_;
  }
}

}  // namespace alight::engine
