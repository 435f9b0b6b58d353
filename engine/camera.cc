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
  FindFold();
  FindRectifiedView();
}

void CameraModel::FindFold() {
  // The first s = r^2 where the slope reaches 0: a scan to r = 25 (88 deg off the axis; the renderer
  // needs the fold even where the rectified view ends first), then bisection.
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

void CameraModel::FindRectifiedView() {
  const CameraSpec& c = spec_;
  rectified_ = {c.width, c.height, c.cx, c.cy};
  if (!distorted_) return;
  // The pinhole pixels of the image's border (its outer edge, -0.5 to width - 0.5) and of the fold's
  // circle where they are imaged: their bounding box holds every imaged pixel's, the map being one to
  // one inside the fold.
  double lo_u = std::numeric_limits<double>::infinity(), hi_u = -lo_u, lo_v = lo_u, hi_v = -lo_u;
  auto add = [&](double u, double v) {
    const Eigen::Vector2d n = Undistort(u, v);
    const double pu = c.fx * n.x() + c.cx, pv = c.fy * n.y() + c.cy;
    lo_u = std::min(lo_u, pu), hi_u = std::max(hi_u, pu), lo_v = std::min(lo_v, pv), hi_v = std::max(hi_v, pv);
  };
  const double right = c.width - 0.5, bottom = c.height - 0.5;
  for (double u = -0.5; u <= right; u += 0.5)
    for (double v : {-0.5, bottom})
      if (InsideFoldPx(u, v) > 0.0) add(u, v);
  for (double v = -0.5; v <= bottom; v += 0.5)
    for (double u : {-0.5, right})
      if (InsideFoldPx(u, v) > 0.0) add(u, v);
  if (std::isfinite(fold_rd_))
    for (int k = 0; k < 2880; ++k) {
      const double a = 2.0 * M_PI * k / 2880, rd = fold_rd_ * (1.0 - 1e-9);
      const double u = c.fx * rd * std::cos(a) + c.cx, v = c.fy * rd * std::sin(a) + c.cy;
      if (u >= -0.5 && u <= right && v >= -0.5 && v <= bottom) add(u, v);
    }
  // Capped, then whole pixels: pixel i covers i - 0.5 to i + 0.5.
  const double gu = kRectifiedGrowth * c.width, gv = kRectifiedGrowth * c.height;
  const double first_u = std::floor(std::max(lo_u, -0.5 - gu) + 0.5),
               last_u = std::ceil(std::min(hi_u, right + gu) - 0.5);
  const double first_v = std::floor(std::max(lo_v, -0.5 - gv) + 0.5),
               last_v = std::ceil(std::min(hi_v, bottom + gv) - 0.5);
  rectified_.width = static_cast<int>(last_u - first_u) + 1;
  rectified_.height = static_cast<int>(last_v - first_v) + 1;
  rectified_.cx = c.cx - first_u;
  rectified_.cy = c.cy - first_v;
}

Eigen::Vector2d CameraModel::Distort(double xn, double yn) const {
  // OpenCV's model (cv::projectPoints, Brown-Conrady k1, k2, p1, p2, k3), written out: the test
  // checks it against cv::projectPoints itself. Inline in Project, which runs at the camera rate.
  const auto& d = spec_.distortion;
  const double r2 = xn * xn + yn * yn;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = xn * radial + 2.0 * d[2] * xn * yn + d[3] * (r2 + 2.0 * xn * xn);
  const double yd = yn * radial + d[2] * (r2 + 2.0 * yn * yn) + 2.0 * d[3] * xn * yn;
  return {spec_.fx * xd + spec_.cx, spec_.fy * yd + spec_.cy};
}

Eigen::Vector2d CameraModel::Undistort(double u, double v) const {
  const auto& d = spec_.distortion;
  const double xd = (u - spec_.cx) / spec_.fx, yd = (v - spec_.cy) / spec_.fy;
  const double rd = std::hypot(xd, yd);
  if (!distorted_ || rd == 0.0) return {xd, yd};
  // The radial part alone by bisection (r (1 + k1 r^2 + k2 r^4 + k3 r^6) grows from 0 to the fold),
  // then Newton's method on the whole model (the tangential terms are small).
  auto radial_of = [&](double r) {
    const double s = r * r;
    return r * (1.0 + s * (d[0] + s * (d[1] + s * d[4])));
  };
  double lo = 0.0, hi = std::isfinite(fold_r_) ? fold_r_ : 1.0;
  while (!std::isfinite(fold_r_) && radial_of(hi) < rd && hi < 1e6) hi *= 2.0;
  if (radial_of(hi) <= rd) return {xd / rd * hi, yd / rd * hi};
  // Newton's steps kept inside the bracket [lo, hi] (bisecting where one would leave it).
  double r = std::min(rd, 0.5 * (lo + hi));
  for (int i = 0; i < 100; ++i) {
    const double f = radial_of(r) - rd;
    if (f == 0.0) break;
    (f < 0.0 ? lo : hi) = r;
    const double slope = RadialSlope(d, r * r);
    double next = slope > 0.0 ? r - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - r);
    r = next;
    if (step <= 1e-15 * r || hi - lo <= 1e-15 * hi) break;
  }
  Eigen::Vector2d x(xd / rd * r, yd / rd * r);
  if (d[2] == 0.0 && d[3] == 0.0) return x;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x.squaredNorm();
    const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double slope = d[0] + r2 * (2.0 * d[1] + r2 * 3.0 * d[4]);  // d(radial)/d(r2)
    const Eigen::Vector2d f =
        (Distort(x.x(), x.y()) - Eigen::Vector2d(u, v)).cwiseQuotient(Eigen::Vector2d(spec_.fx, spec_.fy));
    Eigen::Matrix2d J;
    J(0, 0) = radial + 2.0 * x.x() * x.x() * slope + 2.0 * d[2] * x.y() + 6.0 * d[3] * x.x();
    J(0, 1) = 2.0 * x.x() * x.y() * slope + 2.0 * d[2] * x.x() + 2.0 * d[3] * x.y();
    J(1, 0) = J(0, 1);
    J(1, 1) = radial + 2.0 * x.y() * x.y() * slope + 6.0 * d[2] * x.y() + 2.0 * d[3] * x.x();
    const Eigen::Vector2d step = J.partialPivLu().solve(f);
    // A step that would leave the fold's disc (or go nowhere finite) is not taken.
    if (!step.allFinite() || (x - step).squaredNorm() >= fold_r2_) break;
    x -= step;
    if (step.norm() < 1e-14) break;
  }
  return x;
}

Eigen::Matrix3d CameraModel::CameraToWorld(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R;
  // Columns: x_I = -Y_heading (right), y_I = -X_heading (aft, image down), z_I = -Z_W.
  R << s, -c, 0, -c, -s, 0, 0, 0, -1;
  return R;
}

bool CameraModel::Project(const Eigen::Vector3d& p_W, const Eigen::Vector3d& cam_W, double yaw, Eigen::Vector2d* px,
                          Eigen::Vector2d* rectified_px) const {
  const Eigen::Vector3d p_I = CameraToWorld(yaw).transpose() * (p_W - cam_W);
  if (!(p_I.z() > 1e-6)) return false;
  // Points outside the rectified view first (the image itself without distortion): the tracker reads
  // nothing beyond it, and the distortion polynomial folds far-off points back.
  const double xn = p_I.x() / p_I.z(), yn = p_I.y() / p_I.z();
  const RectifiedView& r = rectified_;
  const double ru = spec_.fx * xn + r.cx, rv = spec_.fy * yn + r.cy;
  if (!(ru >= -0.5 && ru <= r.width - 0.5 && rv >= -0.5 && rv <= r.height - 0.5)) return false;
  if (xn * xn + yn * yn >= fold_r2_) return false;
  *px = distorted_ ? Distort(xn, yn) : Eigen::Vector2d(spec_.fx * xn + spec_.cx, spec_.fy * yn + spec_.cy);
  if (rectified_px) *rectified_px = {ru, rv};
  // Inside the image: pixel centres from 0 to width - 1, so the border runs from -0.5 to width - 0.5.
  return px->x() >= -0.5 && px->x() <= spec_.width - 0.5 && px->y() >= -0.5 && px->y() <= spec_.height - 0.5;
}

PadVisibility VisiblePad(const CameraModel& camera, const PadSpec& pad, const Eigen::Vector3d& pad_W,
                         const Eigen::Matrix3d& R_WP, const Eigen::Vector3d& cam_W, double yaw) {
  // The square's four corners (pad axes) whole in the image with the margin, and in the rectified
  // view where the tracker reads them (the image itself without distortion); its shortest side there
  // [px]. Beyond a distortion's fold the image is black (CameraModel::FoldRadius), a border too, and
  // one a marker merges with: its white quiet zone (quiet, a share of its side) must lie inside it
  // as well, in the rectified view (which stretches the image near the fold).
  auto shortest = [](const std::array<Eigen::Vector2d, 4>& q) {
    double side = 1e30;
    for (int k = 0; k < 4; ++k) side = std::min(side, (q[k] - q[(k + 1) % 4]).norm());
    return side;
  };
  auto whole = [&](const std::array<Eigen::Vector2d, 4>& corners, double quiet, double* side) {
    std::array<Eigen::Vector2d, 4> px, rpx;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = pad_W + R_WP * Eigen::Vector3d(corners[k].x(), corners[k].y(), 0.0);
      if (!camera.Project(p, cam_W, yaw, &px[k], &rpx[k]) || !camera.InsideImage(px[k], rpx[k], kMarkerBorderPx))
        return false;
    }
    *side = shortest(rpx);
    for (const Eigen::Vector2d& q : rpx)
      if (camera.InsideFoldRectifiedPx(q.x(), q.y()) < kMarkerBorderPx + quiet * *side) return false;
    return true;
  };
  PadVisibility v;
  for (int i = 0; i < static_cast<int>(pad.markers.size()); ++i) {
    double side = 0.0;
    if (!whole(pad.MarkerCorners(i), kQuietZoneShare, &side) || side < kMinMarkerSidePx) continue;
    ++v.markers;
    v.kind = FixKind::kMarker;
    v.marker_side_px = std::max(v.marker_side_px, side);
  }
  if (v.kind == FixKind::kMarker) return v;
  const double h = pad.size / 2;
  double side = 0.0;
  const std::array<Eigen::Vector2d, 4> outline{Eigen::Vector2d(-h, h), Eigen::Vector2d(h, h), Eigen::Vector2d(h, -h),
                                               Eigen::Vector2d(-h, -h)};
  if (whole(outline, 0.0, &side) && side >= kMinOutlineSidePx) v.kind = FixKind::kColour;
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
    // The tracker finds the ring's centre in the rectified view, where the diagonals of its outline
    // meet at the centre's image: px.
    f.px = px + e;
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
