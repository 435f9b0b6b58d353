// The rectified view (render/rectifier.h) against OpenCV's own undistortion map, a part remapped as the
// whole, and the tracker reading through it markers that a strong distortion warps.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/camera.h"
#include "render/rectifier.h"
#include "render/rendered_source.h"
#include "render/renderer.h"
#include "render/tracker.h"
#include "render/tracker_bench.h"
#include "tests/render/render_fixtures.h"

using namespace alight;

using testing::FoldingCamera;

TEST_CASE("the rectified view's map is OpenCV's undistortion map, and a part is remapped as the whole",
          "[render][rectifier]") {
  for (const engine::CameraSpec& spec : {testing::ShippedCamera(true), FoldingCamera()}) {
    const engine::CameraModel model(spec);
    const render::Rectifier rect(model);
    INFO(spec.width << "x" << spec.height << ": view " << rect.size());
    const cv::Matx33d K(spec.fx, 0, spec.cx, 0, spec.fy, spec.cy, 0, 0, 1);
    cv::Mat map_x, map_y;
    cv::initUndistortRectifyMap(K, cv::Vec<double, 5>(spec.distortion.data()), cv::noArray(), rect.K(), rect.size(),
                                CV_32FC1, map_x, map_y);
    double worst = 0.0;
    int imaged = 0;
    for (int v = 0; v < rect.size().height; ++v)
      for (int u = 0; u < rect.size().width; ++u) {
        cv::Point2d s;
        if (!rect.ToSource(cv::Point2d(u, v), &s)) continue;
        ++imaged;
        worst = std::max(worst, std::hypot(s.x - map_x.at<float>(v, u), s.y - map_y.at<float>(v, u)));
      }
    INFO(imaged << " imaged, worst " << worst << " px from OpenCV's map");
    CHECK(imaged > rect.size().area() / 2);
    CHECK(worst < 1e-3);  // OpenCV's map is in float

    // A source image, and a part of the view remapped from only the source pixels it reads (the rest
    // noise): the same pixels as the whole's.
    cv::Mat source(spec.height, spec.width, CV_8UC3);
    cv::randu(source, cv::Scalar::all(0), cv::Scalar::all(255));
    cv::GaussianBlur(source, source, cv::Size(7, 7), 2.0);
    cv::Mat whole(rect.size(), CV_8UC3);
    rect.Remap(source, cv::Rect(cv::Point(0, 0), rect.size()), &whole);
    // An inner part, and one across the view's corner (past the image's edge, and the fold's circle
    // for the folding lens).
    const cv::Size v = rect.size();
    for (const cv::Rect& r :
         {cv::Rect(v.width / 5, v.height / 3, v.width / 4, v.height / 5), cv::Rect(0, 0, v.width / 3, v.height / 3)}) {
      INFO("part " << r);
      const cv::Rect read = rect.SourceOf(r);
      REQUIRE(!read.empty());
      cv::Mat scrambled(source.size(), CV_8UC3), part(v, CV_8UC3, cv::Scalar::all(7));
      cv::randu(scrambled, cv::Scalar::all(0), cv::Scalar::all(255));
      source(read).copyTo(scrambled(read));
      rect.Remap(scrambled, r, &part);
      CHECK(cv::norm(whole(r), part(r), cv::NORM_INF) == 0.0);
    }
    // And OpenCV's remap over its own map, the image's edge replicated beyond it, within a grey level
    // or two (its map is float), wherever the camera images (inside the fold: past it OpenCV's map
    // folds back into the image, and the view is black).
    cv::Mat opencv;
    cv::remap(source, opencv, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::Mat diff, imaged_mask(v, CV_8UC1, cv::Scalar(0));
    cv::absdiff(whole, opencv, diff);
    int past_edge = 0;
    for (int y = 0; y < v.height; ++y)
      for (int x = 0; x < v.width; ++x) {
        cv::Point2d s;
        if (!rect.ToSource(cv::Point2d(x, y), &s)) continue;
        imaged_mask.at<uchar>(y, x) = 255;
        past_edge += s.x < 0 || s.y < 0 || s.x > spec.width - 1 || s.y > spec.height - 1;
      }
    INFO(past_edge << " imaged view pixels past the image's edge");
    // Past the image's edge only where the fold's circle reaches beyond it (not the folding lens's).
    CHECK((past_edge > 0) == (model.DistortedFoldRadius() * spec.fx > spec.cx));
    CHECK(cv::norm(diff, cv::NORM_INF, imaged_mask) <= 2.0);
  }
}

TEST_CASE("through the rectified view the tracker reads the markers a strong distortion warps", "[render][rectifier]") {
  const engine::CameraSpec spec = FoldingCamera();
  const engine::CameraModel model(spec);
  engine::PadSpec pad;  // scenarios/library/truck_gusts.yaml's: one 1.2 m marker on a 1.5 m pad
  pad.size = 1.5;
  pad.markers = {engine::MarkerSpec{16, 1.2, Eigen::Vector2d::Zero()}};
  render::Renderer renderer(&testing::Context(), spec, render::Appearance{});
  render::PadTracker tracker(pad, spec);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> height(1.2, 3.0);
  int expected = 0, read = 0, surprise = 0;
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    // The pad anywhere out to the image's corners (the fold cuts them).
    const render::PadView v = render::RandomPadView(height(rng), 1.6, spec, pad, rng);
    Eigen::Vector2d truth;
    const bool in_view = model.Project(v.pad_W, v.scene.camera_W, v.scene.yaw, &truth);
    const engine::PadVisibility seen =
        in_view ? engine::VisiblePad(model, pad, v.pad_W, v.R_WP, v.scene.camera_W, v.scene.yaw)
                : engine::PadVisibility{};
    tracker.Reset();
    const render::Detection d = tracker.Track(renderer.Render(v.scene));
    const bool marker = d.found && d.method == render::Detection::Method::kMarker;
    if (seen.kind == engine::FixKind::kMarker) {
      ++expected;
      read += marker;
      if (marker) worst = std::max(worst, (d.center_px - truth).norm());
    } else {
      surprise += marker;
    }
  }
  INFO(expected << " views with a readable marker (the oracle), " << read << " read, worst centre error " << worst
                << " px; " << surprise << " read where the oracle says not");
  // Read in the image itself (before the rectified view): 45 of 59, worst 1.75 px off. Through it:
  // 55 of 59, worst 0.35 px; the oracle's rule misses 5 the tracker reads (near the fold).
  CHECK(expected >= 40);
  CHECK(read >= 0.9 * expected);
  CHECK(worst < 1.0);
  CHECK(surprise <= 0.15 * expected);
}

TEST_CASE("through the rectified view a ring fix sits at the centre's image, and a part's detection is the whole's",
          "[render][rectifier]") {
  const engine::CameraSpec spec = FoldingCamera();
  const engine::CameraModel model(spec);
  render::Renderer renderer(&testing::Context(), spec, render::Appearance{});
  // A 1.5 m pad with a marker too small to read from 4-6 m (2 px): its ring alone, anywhere the
  // fold leaves it whole. Under this distortion the imaged outline's diagonals cross up to a few
  // pixels from the centre's image; in the rectified view they cross at it.
  engine::PadSpec ring_only;
  ring_only.size = 1.5;
  ring_only.markers = {engine::MarkerSpec{16, 0.1, Eigen::Vector2d::Zero()}};
  render::PadTracker ring_tracker(ring_only, spec);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> height(4.0, 6.0);
  int colour = 0;
  double worst = 0.0;
  for (int k = 0; k < 60; ++k) {
    const render::PadView v = render::RandomPadView(height(rng), 1.4, spec, ring_only, rng);
    Eigen::Vector2d truth;
    if (!model.Project(v.pad_W, v.scene.camera_W, v.scene.yaw, &truth)) continue;
    ring_tracker.Reset();
    const render::Detection d = ring_tracker.Track(renderer.Render(v.scene));
    if (!d.found) continue;
    REQUIRE(d.method == render::Detection::Method::kColour);
    ++colour;
    worst = std::max(worst, (d.center_px - truth).norm());
  }
  INFO(colour << " ring fixes, worst " << worst << " px from the centre's image");
  CHECK(colour >= 20);
  CHECK(worst < 1.5);  // 1.09 px, of 1 px a fix (kColourSigmaPx)

  // A descent toward the truck's pad, tracked from parts of frames (the search region first) and from
  // whole frames: the same detections, bit for bit.
  engine::PadSpec pad;
  pad.size = 1.5;
  pad.markers = {engine::MarkerSpec{16, 1.2, Eigen::Vector2d::Zero()}};
  render::PadTracker parts(pad, spec), wholes(pad, spec);
  cv::Mat part_image, whole_image;
  int found = 0;
  for (int k = 0; k < 40; ++k) {
    const double h = 10.0 - 0.22 * k;
    render::RenderScene s = render::RandomPadView(h, 0.0, spec, pad, rng).scene;
    s.camera_W += Eigen::Vector3d(0.02 * h * std::sin(0.3 * k), 0.5 + 0.03 * k, 0.0);  // drifting off the axis
    const render::Detection a = render::DrawAndTrack(renderer, parts, s, /*partial=*/true, &part_image);
    const render::Detection b = render::DrawAndTrack(renderer, wholes, s, /*partial=*/false, &whole_image);
    INFO("frame " << k << " at " << h << " m");
    REQUIRE(a.found == b.found);
    found += a.found;
    CHECK(a.method == b.method);
    CHECK(a.center_px == b.center_px);
    CHECK(a.box == b.box);
    CHECK(a.px_sigma == b.px_sigma);
  }
  CHECK(found >= 30);
}
