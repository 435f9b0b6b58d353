// The camera model against OpenCV's own projection, the gimbal's frame, and the oracle's timing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/appearance.h"
#include "engine/camera.h"

using namespace alight;

namespace {
engine::CameraSpec Spec() {
  engine::CameraSpec c;
  c.fx = 400.0;
  c.fy = 410.0;
  c.cx = 319.5;
  c.cy = 239.5;
  c.distortion = {-0.12, 0.03, 0.001, -0.0015, -0.004};
  return c;
}

// 320x240 at 120 deg (the probe scenarios/probes/lowres_fisheye_truck.yaml's camera), without distortion.
engine::CameraSpec WideSpec() {
  engine::CameraSpec c;
  c.width = 320;
  c.height = 240;
  c.fx = c.fy = 160.0 / std::tan(60.0 * M_PI / 180.0);
  c.cx = 159.5;
  c.cy = 119.5;
  return c;
}
}  // namespace

TEST_CASE("the projection is OpenCV's, distortion included", "[engine][camera]") {
  const engine::CameraSpec spec = Spec();
  const engine::CameraModel cam(spec);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const cv::Matx33d K(spec.fx, 0, spec.cx, 0, spec.fy, spec.cy, 0, 0, 1);
  const cv::Vec<double, 5> dist(spec.distortion[0], spec.distortion[1], spec.distortion[2], spec.distortion[3],
                                spec.distortion[4]);
  int compared = 0;
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d cam_W(u(rng) * 5, u(rng) * 5, 5 + 5 * (u(rng) + 1));
    const double yaw = 3.2 * u(rng);
    const Eigen::Vector3d p_W(cam_W.x() + 6 * u(rng), cam_W.y() + 6 * u(rng), 0.0);
    Eigen::Vector2d px;
    if (!cam.Project(p_W, cam_W, yaw, &px)) continue;
    const Eigen::Vector3d p_I = engine::CameraModel::CameraToWorld(yaw).transpose() * (p_W - cam_W);
    std::vector<cv::Point2d> out;
    cv::projectPoints(std::vector<cv::Point3d>{{p_I.x(), p_I.y(), p_I.z()}}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K,
                      dist, out);
    worst = std::max(worst, (px - Eigen::Vector2d(out[0].x, out[0].y)).norm());
    ++compared;
  }
  INFO(compared << " points, worst difference " << worst << " px");
  CHECK(compared > 500);
  CHECK(worst < 1e-9);
}

TEST_CASE("a distortion that folds over images nothing beyond its fold", "[engine][camera]") {
  // k1 -0.3, k2 0.09, k3 -0.01 (a pinhole model pushed to 120 deg): r_d = r (1 + k1 r^2 + k2 r^4 + k3 r^6)
  // peaks where 1 - 0.9 s + 0.45 s^2 - 0.07 s^3 = 0 (s = r^2; numpy.roots: s = 4.1652), at r = 2.0409,
  // r_d = 1.2025.
  engine::CameraSpec spec = WideSpec();
  spec.distortion = {-0.3, 0.09, 0.0, 0.0, -0.01};
  const engine::CameraModel cam(spec);
  const double s = cam.FoldRadius() * cam.FoldRadius();
  CHECK(1.0 - 0.9 * s + 0.45 * s * s - 0.07 * s * s * s == Approx(0.0).margin(1e-9));
  CHECK(cam.FoldRadius() == Approx(2.0409).margin(1e-4));
  CHECK(cam.DistortedFoldRadius() == Approx(1.2025).margin(1e-4));
  // Straight down from 10 m, points along the image's x axis at 0.9 and 1.1 of the fold radius: the
  // first is imaged where cv::projectPoints puts it, the second (which the polynomial folds back to
  // r_d = 1.19, inside the image) is not imaged at all.
  const Eigen::Vector3d cam_W(0, 0, 10);
  const cv::Matx33d K(spec.fx, 0, spec.cx, 0, spec.fy, spec.cy, 0, 0, 1);
  for (const double share : {0.9, 1.1}) {
    const double r = share * cam.FoldRadius();
    // Image x is -Y of the heading frame at yaw 0: a point at -Y_W r z lies at x_I = r z.
    const Eigen::Vector3d p_W(0, -r * 10, 0);
    Eigen::Vector2d px;
    const bool imaged = cam.Project(p_W, cam_W, 0.0, &px);
    std::vector<cv::Point2d> out;
    cv::projectPoints(std::vector<cv::Point3d>{{r * 10, 0, 10}}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K,
                      cv::Vec<double, 5>(-0.3, 0.09, 0, 0, -0.01), out);
    INFO("share " << share << ": OpenCV's pixel " << out[0]);
    CHECK(out[0].x < spec.width - 1);  // the polynomial puts both inside the image
    CHECK(imaged == (share < 1.0));
    if (imaged) CHECK(px.x() == Approx(out[0].x).margin(1e-9));
  }
  // Distortions that never fold (the shipped cameras have none; k1 -0.1, k2 0.02: the slope
  // 1 - 0.3 s + 0.1 s^2 has no real root), and one that folds far outside its image (Spec(): at r = 2.07,
  // 830 px out, beyond the rectified view, where Project has already rejected points).
  engine::CameraSpec mild;
  mild.distortion = {-0.1, 0.02, 0.0, 0.0, 0.0};
  CHECK(std::isinf(engine::CameraModel(mild).FoldRadius()));
  CHECK(engine::CameraModel(Spec()).FoldRadius() == Approx(2.0734).margin(1e-3));
  CHECK(std::isinf(engine::CameraModel(engine::CameraSpec{}).FoldRadius()));
}

TEST_CASE("Undistort inverts Distort as cv::undistortPoints does, and the rectified view holds every imaged pixel",
          "[engine][camera]") {
  engine::CameraSpec folding = WideSpec(), pincushion = Spec(), folding_tangential = WideSpec();
  folding.distortion = {-0.3, 0.09, 0.0, 0.0, -0.01};
  pincushion.distortion = {0.15, 0.02, 0.002, -0.002, 0.0};
  folding_tangential.distortion = {-0.3, 0.09, 0.003, -0.002, -0.01};  // Newton's 2-D steps near the fold
  for (const engine::CameraSpec& spec : {Spec(), folding, pincushion, folding_tangential}) {
    const engine::CameraModel cam(spec);
    const cv::Matx33d K(spec.fx, 0, spec.cx, 0, spec.fy, spec.cy, 0, 0, 1);
    const cv::Vec<double, 5> D(spec.distortion.data());
    const engine::RectifiedView& view = cam.rectified();
    const bool tangential = spec.distortion[2] != 0.0 || spec.distortion[3] != 0.0;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-0.5, spec.width - 0.5), v(-0.5, spec.height - 0.5);
    double worst_inverse = 0, worst_opencv = 0;
    int imaged = 0, held = 0;
    for (int k = 0; k < 4000; ++k) {
      const cv::Point2d px(u(rng), v(rng));
      // OpenCV's iteration does not converge at the fold; with tangential terms the fold's circle is
      // only near the imaged region's edge (a pixel a few px inside it may have no preimage).
      if (cam.InsideFoldPx(px.x, px.y) <= (tangential ? 8.0 : 0.5)) continue;
      ++imaged;
      const Eigen::Vector2d n = cam.Undistort(px.x, px.y);
      worst_inverse = std::max(worst_inverse, (cam.Distort(n.x(), n.y()) - Eigen::Vector2d(px.x, px.y)).norm());
      std::vector<cv::Point2d> und;
      cv::undistortPoints(std::vector<cv::Point2d>{px}, und, K, D, cv::noArray(), cv::noArray(),
                          cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-14));
      worst_opencv = std::max(worst_opencv, std::hypot(und[0].x - n.x(), und[0].y - n.y()) * spec.fx);
      // Its pixel in the rectified view, which holds it unless capped (kRectifiedGrowth).
      const double ru = spec.fx * n.x() + view.cx, rv = spec.fy * n.y() + view.cy;
      held += ru >= -0.5 && ru <= view.width - 0.5 && rv >= -0.5 && rv <= view.height - 0.5;
    }
    INFO(spec.width << "x" << spec.height << ": " << imaged << " pixels, inverse " << worst_inverse
                    << " px, against OpenCV " << worst_opencv << " px; view " << view.width << "x" << view.height
                    << " at (" << view.cx << ", " << view.cy << "), " << held << " held");
    CHECK(imaged > 1000);
    CHECK(worst_inverse < 1e-6);
    CHECK(worst_opencv < 1e-4);
    CHECK(held == imaged);
    // The view's extent against OpenCV's: the image's border pixels undistorted by cv::undistortPoints
    // (those inside the fold; the folding lens's view is the fold's disc, 2 FoldRadius fx across).
    std::vector<cv::Point2d> border, und;
    for (double x = -0.5; x <= spec.width - 0.5; x += 0.5)
      for (double y : {-0.5, spec.height - 0.5}) border.emplace_back(x, y);
    for (double y = -0.5; y <= spec.height - 0.5; y += 0.5)
      for (double x : {-0.5, spec.width - 0.5}) border.emplace_back(x, y);
    std::erase_if(border, [&](const cv::Point2d& q) { return cam.InsideFoldPx(q.x, q.y) <= 0.0; });
    if (!border.empty())
      cv::undistortPoints(border, und, K, D, cv::noArray(), K,
                          cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-14));
    double lo_u = 1e9, hi_u = -1e9, lo_v = 1e9, hi_v = -1e9;
    for (const cv::Point2d& q : und)
      lo_u = std::min(lo_u, q.x), hi_u = std::max(hi_u, q.x), lo_v = std::min(lo_v, q.y), hi_v = std::max(hi_v, q.y);
    const bool folds = std::isfinite(cam.FoldRadius()) && cam.DistortedFoldRadius() * spec.fx < spec.cx &&
                       cam.DistortedFoldRadius() * spec.fy < spec.cy;
    const double width = folds ? 2 * cam.FoldRadius() * spec.fx : hi_u - lo_u;
    const double height = folds ? 2 * cam.FoldRadius() * spec.fy : hi_v - lo_v;
    INFO("OpenCV's extent " << width << " x " << height << " px");
    // Whole pixels around the extent: 0 to 2 px more (the fold's disc is no circle with tangential terms).
    if (!(folds && tangential)) {
      CHECK(view.width - width > -0.01);
      CHECK(view.width - width < 2.0);
      CHECK(view.height - height > -0.01);
      CHECK(view.height - height < 2.0);
    }
    // Barrel distortion: the view is larger than the image, about the same point; pincushion: smaller.
    const bool barrel = spec.distortion[0] < 0;
    CHECK((view.width > spec.width) == barrel);
    CHECK((view.height > spec.height) == barrel);
    if (!tangential) CHECK(view.cx - spec.cx == Approx((view.width - spec.width) / 2.0).margin(2.0));
  }
  // Without distortion the view is the image.
  engine::CameraSpec pinhole = Spec();
  pinhole.distortion = {0, 0, 0, 0, 0};
  const engine::CameraModel pinhole_model(pinhole);
  const engine::RectifiedView& view = pinhole_model.rectified();
  CHECK(view.width == pinhole.width);
  CHECK(view.height == pinhole.height);
  CHECK(view.cx == pinhole.cx);
  CHECK(view.cy == pinhole.cy);
}

TEST_CASE("the oracle measures a distorted marker's side in the rectified view, where the tracker reads it",
          "[engine][camera]") {
  engine::PadSpec pad;
  pad.size = 1.5;
  pad.markers = {engine::MarkerSpec{16, 1.2, Eigen::Vector2d::Zero()}};
  const Eigen::Matrix3d R_WP = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d cam_W(0.1, 0.2, 6.0), pad_W(1.5, -1.0, 0.0);
  const engine::CameraSpec spec = Spec();
  const engine::CameraModel cam(spec);
  const engine::PadVisibility v = engine::VisiblePad(cam, pad, pad_W, R_WP, cam_W, 0.2);
  REQUIRE(v.kind == engine::FixKind::kMarker);
  // The corners through OpenCV's pinhole (no distortion): the shortest side.
  const std::array<Eigen::Vector2d, 4> c = pad.MarkerCorners(0);
  std::vector<cv::Point3d> corners;
  for (const Eigen::Vector2d& q : c) {
    const Eigen::Vector3d p_I = engine::CameraModel::CameraToWorld(0.2).transpose() *
                                (pad_W + R_WP * Eigen::Vector3d(q.x(), q.y(), 0.0) - cam_W);
    corners.emplace_back(p_I.x(), p_I.y(), p_I.z());
  }
  std::vector<cv::Point2d> pinhole, imaged;
  const cv::Matx33d K(spec.fx, 0, spec.cx, 0, spec.fy, spec.cy, 0, 0, 1);
  cv::projectPoints(corners, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::noArray(), pinhole);
  cv::projectPoints(corners, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::Vec<double, 5>(spec.distortion.data()),
                    imaged);
  double side = 1e30, imaged_side = 1e30;
  for (int k = 0; k < 4; ++k) {
    side = std::min(side, cv::norm(pinhole[k] - pinhole[(k + 1) % 4]));
    imaged_side = std::min(imaged_side, cv::norm(imaged[k] - imaged[(k + 1) % 4]));
  }
  INFO("rectified side " << side << " px, imaged " << imaged_side << " px, oracle " << v.marker_side_px);
  CHECK(v.marker_side_px == Approx(side).margin(1e-6));
  CHECK(std::abs(side - imaged_side) > 0.5);  // the two differ: the test tells them apart
}

TEST_CASE("a distorted oracle's outline fixes scatter about the centre's image (the tracker reads it rectified)",
          "[engine][camera]") {
  engine::CameraSpec spec = Spec();
  spec.rate = 30.0;
  spec.latency = 0.0;
  spec.pixel_noise = 0.0;
  engine::PadSpec pad;
  pad.size = 1.5;
  pad.markers = {engine::MarkerSpec{16, 0.2, Eigen::Vector2d::Zero()}};  // unread: outline fixes only
  const Eigen::Matrix3d R_WP = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d cam_W(0, 0, 10), pad_W(2.5, -1.5, 0.0);
  const engine::CameraModel model(spec);
  const engine::PadVisibility v = engine::VisiblePad(model, pad, pad_W, R_WP, cam_W, 0.1);
  REQUIRE(v.kind == engine::FixKind::kColour);
  Eigen::Vector2d centre;
  REQUIRE(model.Project(pad_W, cam_W, 0.1, &centre));
  engine::OracleCamera cam(spec, pad, 5);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int fixes = 0;
  double last_frame = -1;
  for (int k = 0; k <= 200000; ++k) {
    cam.Update(k * 0.001, pad_W, R_WP, cam_W, 0.1);
    const auto& m = cam.Latest();
    if (m.t_frame == last_frame || !m.seen()) continue;
    last_frame = m.t_frame;
    REQUIRE(m.fix.kind == engine::FixKind::kColour);
    sum += m.fix.px;
    ++fixes;
  }
  const Eigen::Vector2d mean = sum / fixes;
  INFO(fixes << " fixes, mean " << mean.transpose() << ", centre " << centre.transpose());
  CHECK(fixes > 5000);
  CHECK((mean - centre).norm() < 0.05);  // 1 px per axis over 6,000 fixes: 0.013 px
}

TEST_CASE("the gimbal keeps the optical axis down and the image top along the nose", "[engine][camera]") {
  engine::CameraSpec spec = Spec();
  spec.distortion = {0, 0, 0, 0, 0};
  const engine::CameraModel cam(spec);
  const Eigen::Vector3d above(0, 0, 10);
  Eigen::Vector2d px;
  REQUIRE(cam.Project({0, 0, 0}, above, 0.3, &px));
  CHECK((px - Eigen::Vector2d(spec.cx, spec.cy)).norm() < 1e-9);
  // Heading east (yaw 0): a point ahead (+X) is above the centre, one to the left (+Y) left of it.
  REQUIRE(cam.Project({2, 0, 0}, above, 0.0, &px));
  CHECK(px.y() == Approx(spec.cy - spec.fy * 0.2));
  CHECK(px.x() == Approx(spec.cx));
  REQUIRE(cam.Project({0, 2, 0}, above, 0.0, &px));
  CHECK(px.x() == Approx(spec.cx - spec.fx * 0.2));
  // Heading north (yaw 90 deg): +Y is now ahead.
  REQUIRE(cam.Project({0, 2, 0}, above, M_PI / 2, &px));
  CHECK(px.y() == Approx(spec.cy - spec.fy * 0.2));
  // Behind the camera, or outside the frame: not seen.
  CHECK_FALSE(cam.Project({0, 0, 11}, above, 0.0, &px));
  CHECK_FALSE(cam.Project({0, 40, 0}, above, 0.0, &px));
}

TEST_CASE("the oracle delivers frames at the frame rate, after the latency, with noise and dropouts",
          "[engine][camera]") {
  engine::CameraSpec spec = Spec();
  spec.distortion = {0, 0, 0, 0, 0};
  spec.rate = 25.0;
  spec.latency = 0.1;
  spec.pixel_noise = 2.0;
  spec.dropout = 0.2;
  engine::OracleCamera cam(spec, engine::PadSpec{}, 9);
  int delivered = 0, seen = 0;
  double last_frame = -1, sum = 0, sum2 = 0;
  for (int k = 0; k <= 200000; ++k) {
    const double t = k * 0.001;
    cam.Update(t, {0, 0, 0}, Eigen::Matrix3d::Identity(), {0, 0, 10}, 0.0);
    const auto& m = cam.Latest();
    if (m.t_frame != last_frame && t >= 0.1) {
      ++delivered;
      CHECK(t - m.t_frame == Approx(0.1).margin(1e-9));  // exactly the latency
      if (m.seen()) {
        ++seen;
        const double e = m.fix.px.x() - spec.cx;
        sum += e;
        sum2 += e * e;
      }
      last_frame = m.t_frame;
    }
  }
  CHECK(delivered == Approx(200 * 25).margin(2));
  CHECK(double(seen) / delivered == Approx(0.8).margin(0.02));
  CHECK(std::sqrt(sum2 / seen - (sum / seen) * (sum / seen)) == Approx(2.0).epsilon(0.05));
}

TEST_CASE("a frame source's fixes get the camera's configured noise and dropouts, the oracle's draws",
          "[engine][camera]") {
  // The tracker's own error is in a source's fix; the scenario's pixel noise and dropouts are the
  // camera's and apply to either source, frame k of both seeing the same draws.
  engine::CameraSpec spec = Spec();
  spec.distortion = {0, 0, 0, 0, 0};
  spec.latency = 0.0;
  spec.pixel_noise = 1.5;
  spec.dropout = 0.25;
  spec.tracker_error.enabled = false;  // the oracle's error is then the configured noise alone
  engine::PadSpec pad;
  pad.markers = {engine::MarkerSpec{10, 0.8}};
  engine::OracleCamera oracle(spec, pad, 21), processed(spec, pad, 21);
  const Eigen::Vector3d pad_W(0.3, -0.2, 0.0), cam_W(0.0, 0.0, 8.0);
  int frames = 0, dropped = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = k / spec.rate;
    oracle.TakeFrame(t, pad_W, Eigen::Matrix3d::Identity(), cam_W, 0.3);
    oracle.Deliver(t);
    // An exact fix from the source, with an exact pose and a small tracker sigma of its own.
    engine::PadFix exact;
    exact.kind = engine::FixKind::kMarker;
    REQUIRE(processed.model().Project(pad_W, cam_W, 0.3, &exact.px));
    exact.px_sigma = 0.2;
    exact.has_pose = true;
    exact.pad_I = engine::CameraModel::CameraToWorld(0.3).transpose() * (pad_W - cam_W);
    exact.cov_I = Eigen::Matrix3d::Identity() * 1e-6;
    processed.TakeProcessedFrame(t, pad_W, cam_W, 0.3, exact, 0.0);
    processed.Deliver(t);
    const engine::PadMeasurement &a = oracle.Latest(), &b = processed.Latest();
    ++frames;
    REQUIRE(a.seen() == b.seen());
    if (!b.seen()) {
      ++dropped;
      continue;
    }
    CHECK((b.fix.px - a.fix.px).norm() < 1e-9);  // the same noise draw
    CHECK(b.fix.px_sigma == Approx(std::hypot(0.2, 1.5)));
    // The pose moves with the pixel: x by 1.5 n_x z / fx at the 8 m depth.
    const Eigen::Vector2d n = (b.fix.px - exact.px) / 1.5;
    CHECK(b.fix.pad_I.x() - exact.pad_I.x() == Approx(1.5 * n.x() * 8.0 / spec.fx).margin(1e-9));
    CHECK(b.fix.pad_I.y() - exact.pad_I.y() == Approx(1.5 * n.y() * 8.0 / spec.fy).margin(1e-9));
    CHECK(b.fix.cov_I(0, 0) == Approx(1e-6 + std::pow(1.5 * 8.0 / spec.fx, 2)));
  }
  CHECK(double(dropped) / frames == Approx(0.25).margin(0.06));
}

TEST_CASE("a redrawn tracker error keeps the camera's noise and dropouts and draws the model's error apart",
          "[engine][camera]") {
  // TrackerErrorModel::stream >= 1 (bench vision's oracle against itself): the pixel noise and the
  // dropouts are frame k's draws of the camera, as a frame source's fix gets them; the model's error
  // and misses come from the stream's own draws.
  engine::CameraSpec spec = Spec();
  spec.distortion = {0, 0, 0, 0, 0};
  spec.latency = 0.0;
  spec.pixel_noise = 0.5;
  spec.dropout = 0.2;
  spec.tracker_error.base_px = 0.3;
  spec.tracker_error.size_px = spec.tracker_error.angle_px = 0.0;
  spec.tracker_error.miss_rate = {0, 0, 0, 0};
  engine::PadSpec pad;
  pad.markers = {engine::MarkerSpec{10, 0.8}};
  engine::CameraSpec redrawn_spec = spec, other_spec = spec;
  redrawn_spec.tracker_error.stream = 1;
  other_spec.tracker_error.stream = 2;
  engine::OracleCamera oracle(spec, pad, 21), redrawn(redrawn_spec, pad, 21), other(other_spec, pad, 21);
  // With the noise alone (no model error) the redrawn stream flies exactly the oracle's fixes.
  engine::CameraSpec plain = spec, plain_redrawn = redrawn_spec;
  plain.tracker_error.base_px = plain_redrawn.tracker_error.base_px = 0.0;
  engine::OracleCamera noise(plain, pad, 21), noise_redrawn(plain_redrawn, pad, 21);
  const Eigen::Vector3d pad_W(0.3, -0.2, 0.0), cam_W(0.0, 0.0, 8.0);
  int frames = 0, seen = 0;
  double d2 = 0.0, cross = 0.0, e2 = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double t = k / spec.rate;
    for (engine::OracleCamera* c : {&oracle, &redrawn, &other, &noise, &noise_redrawn}) {
      c->TakeFrame(t, pad_W, Eigen::Matrix3d::Identity(), cam_W, 0.3);
      c->Deliver(t);
    }
    ++frames;
    const auto &a = oracle.Latest(), &b = redrawn.Latest(), &c = other.Latest();
    REQUIRE(a.seen() == b.seen());  // the camera's dropouts
    REQUIRE(a.seen() == c.seen());
    REQUIRE(noise.Latest().seen() == a.seen());
    if (!a.seen()) continue;
    ++seen;
    CHECK((noise_redrawn.Latest().fix.px - noise.Latest().fix.px).norm() < 1e-12);
    CHECK(b.fix.px_sigma == Approx(0.5830952));  // the reported sigma is the combined one, hypot(0.3, 0.5)
    // Streams 1 and 2 share the camera's 0.5 px noise: their difference is the model's error twice.
    const Eigen::Vector2d diff = b.fix.px - c.fix.px;
    d2 += diff.squaredNorm() / 2.0;
    // Each redrawn error has the oracle's total sigma.
    Eigen::Vector2d truth_px;
    REQUIRE(oracle.model().Project(pad_W, cam_W, 0.3, &truth_px));
    e2 += (b.fix.px - truth_px).squaredNorm() / 2.0;
    cross += (b.fix.px - truth_px).dot(a.fix.px - truth_px) / 2.0;
  }
  CHECK(double(seen) / frames == Approx(0.8).margin(0.03));
  CHECK(std::sqrt(d2 / seen) == Approx(std::sqrt(2.0) * 0.3).epsilon(0.05));
  CHECK(std::sqrt(e2 / seen) == Approx(std::hypot(0.3, 0.5)).epsilon(0.05));
  // The redrawn error shares the pixel noise with the oracle's one draw (0.583 n): covariance 0.5 * 0.583.
  CHECK(cross / seen == Approx(0.5 * std::hypot(0.3, 0.5)).epsilon(0.1));
}

TEST_CASE("the oracle's marker pose errs in depth by its law and along the ray, as a monocular pose does",
          "[engine][camera]") {
  engine::CameraSpec spec = Spec();
  spec.distortion = {0, 0, 0, 0, 0};
  spec.latency = 0.0;
  spec.tracker_error.base_px = 0.0;  // no pixel error: what errs is the depth alone
  spec.tracker_error.size_px = spec.tracker_error.angle_px = 0.0;
  spec.tracker_error.miss_rate = {0, 0, 0, 0};
  spec.tracker_error.depth_px = 0.4;
  spec.tracker_error.depth_bias_px = spec.tracker_error.depth_clip_px = 0.0;  // the scatter alone
  engine::PadSpec pad;
  pad.markers = {engine::MarkerSpec{10, 0.8}};
  engine::OracleCamera oracle(spec, pad, 5);
  const Eigen::Vector3d pad_W(1.5, -1.0, 0.0), cam_W(0.0, 0.0, 6.0);
  const Eigen::Vector3d p_I = engine::CameraModel::CameraToWorld(0.2).transpose() * (pad_W - cam_W);
  const engine::PadVisibility v =
      engine::VisiblePad(oracle.model(), pad, pad_W, Eigen::Matrix3d::Identity(), cam_W, 0.2);
  REQUIRE(v.kind == engine::FixKind::kMarker);
  const double sigma_z = p_I.z() * 0.4 / v.marker_side_px;
  double ez2 = 0.0;
  int n = 0;
  for (int k = 0; k < 3000; ++k) {
    oracle.TakeFrame(k / spec.rate, pad_W, Eigen::Matrix3d::Identity(), cam_W, 0.2);
    oracle.Deliver(k / spec.rate);
    const engine::PadFix& f = oracle.Latest().fix;
    REQUIRE(f.has_pose);
    const Eigen::Vector3d e = f.pad_I - p_I;
    CHECK(e.cross(p_I).norm() < 1e-9 * p_I.norm());  // along the ray: sideways by its slope
    ez2 += e.z() * e.z();
    ++n;
    CHECK(f.cov_I(0, 2) == Approx(p_I.x() / p_I.z() * sigma_z * sigma_z));
    CHECK(f.cov_I(2, 2) == Approx(sigma_z * sigma_z));
  }
  CHECK(std::sqrt(ez2 / n) == Approx(sigma_z).epsilon(0.05));
}

TEST_CASE("the oracle's marker pose reads long under a light that clips the pad's white", "[engine][camera]") {
  engine::CameraSpec spec = Spec();
  spec.distortion = {0, 0, 0, 0, 0};
  spec.latency = 0.0;
  spec.tracker_error.base_px = spec.tracker_error.size_px = spec.tracker_error.angle_px = 0.0;
  spec.tracker_error.miss_rate = {0, 0, 0, 0};
  spec.tracker_error.depth_px = 0.1;
  spec.tracker_error.depth_bias_px = 0.05;
  spec.tracker_error.depth_clip_px = 2.0;
  engine::PadSpec pad;
  pad.markers = {engine::MarkerSpec{10, 0.8}};
  const Eigen::Vector3d pad_W(0.5, -0.3, 0.0), cam_W(0.0, 0.0, 5.0);
  const double yaw = 0.2;
  const Eigen::Vector3d p_I = engine::CameraModel::CameraToWorld(yaw).transpose() * (pad_W - cam_W);
  struct Look {
    double light, glare, haze, roll;
  };
  // The last: a tilted deck in haze, with the glare: the white the oracle takes must be the pad's.
  for (const Look& l : {Look{0.7, 0, 0, 0}, Look{1.0, 0, 0, 0}, Look{1.4, 0, 0, 0}, Look{0.85, 0.4, 0.5, 0.2}}) {
    const double light = l.light;
    engine::AppearanceSpec look;
    look.light = light;
    look.glare = l.glare;
    look.haze = l.haze;
    const Eigen::Matrix3d R_WP = Eigen::AngleAxisd(l.roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
    engine::OracleCamera oracle(spec, pad, 9, look);
    const engine::PadVisibility v = engine::VisiblePad(oracle.model(), pad, pad_W, R_WP, cam_W, yaw);
    REQUIRE(v.kind == engine::FixKind::kMarker);
    const double white = engine::WhiteLevel(spec, look, R_WP.col(2), pad_W, cam_W, yaw);
    if (l.glare == 0) CHECK(white == Approx(light * (0.35 + 0.65 * Eigen::Vector3d(0.3, 0.2, 1.0).normalized().z())));
    double ez = 0.0;
    const int n = 2000;
    for (int k = 0; k < n; ++k) {
      oracle.TakeFrame(k / spec.rate, pad_W, R_WP, cam_W, yaw);
      oracle.Deliver(k / spec.rate);
      ez += oracle.Latest().fix.pad_I.z() - p_I.z();
    }
    // The mean: z (bias + clip x ClipShare) / side, 0 clip share up to a white of 1; the scatter's
    // standard error is z 0.1 / side / sqrt(n).
    const double expected = p_I.z() * (0.05 + 2.0 * engine::ClipShare(white)) / v.marker_side_px;
    INFO("light " << light << " white " << white);
    CHECK(ez / n == Approx(expected).margin(4.0 * p_I.z() * 0.1 / v.marker_side_px / std::sqrt(double(n))));
    // The default sun's shade is 0.96: the white clips under the brightest light, and with the glare.
    if (light > 1.2)
      CHECK(engine::ClipShare(white) > 0.2);
    else if (l.glare > 0)
      CHECK(engine::ClipShare(white) > 0.05);
    else
      CHECK(engine::ClipShare(white) == 0.0);
  }
}

TEST_CASE("without a fitted depth law the oracle's depth sigma is the older one", "[engine][camera]") {
  engine::TrackerErrorModel m;  // depth_px 0: a model file from before the depth law
  CHECK(m.DepthSigma(6.0, 30.0, 0.52) == Approx(6.0 * std::sqrt(2.0) * 0.52 / 30.0));
  CHECK(m.DepthSigma(6.0, 30.0, 0.01) == Approx(6.0 * std::sqrt(2.0) * 0.05 / 30.0));  // floored at 0.05 px
  m.depth_px = 0.36;
  CHECK(m.DepthSigma(6.0, 30.0, 0.52) == Approx(6.0 * 0.36 / 30.0));
  m.enabled = false;  // `tracker_error: none`: the pixel noise alone, the older law
  CHECK(m.DepthSigma(6.0, 30.0, 0.52) == Approx(6.0 * std::sqrt(2.0) * 0.52 / 30.0));
}
