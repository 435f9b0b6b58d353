// The tracker accuracy benchmark: random views by height, the pose against the truth.
#include "render/tracker_bench.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "engine/camera.h"
#include "render/egl_context.h"
#include "render/renderer.h"
#include "render/tracker.h"

namespace alight::render {

PadView RandomPadView(double h, double reach, const engine::CameraSpec& c, const engine::PadSpec& pad,
                      std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PadView v;
  // A deck 1 m above the ground, so that its tilt never dips it under the ground plane.
  v.scene.carrier = engine::CarrierSpec::Kind::kTruck;
  v.scene.deck_size = {2.0 * pad.size, 2.0 * pad.size};
  v.scene.deck_thickness = 0.1;
  v.scene.deck_W = {0, 0, 1.0};
  const double tilt = 3.0 * M_PI / 180.0;
  v.scene.q_WC = Eigen::AngleAxisd(tilt * u(rng), Eigen::Vector3d::UnitX()) *
                 Eigen::AngleAxisd(tilt * u(rng), Eigen::Vector3d::UnitY()) *
                 Eigen::AngleAxisd(M_PI * u(rng), Eigen::Vector3d::UnitZ());
  v.scene.pad = pad;
  v.scene.yaw = M_PI * u(rng);
  const double a = reach * u(rng) * (c.width / 2.0) / c.fx, b = reach * u(rng) * (c.height / 2.0) / c.fy;
  const Eigen::Matrix3d R_WI = engine::CameraModel::CameraToWorld(v.scene.yaw);
  v.pad_W = v.scene.deck_W;
  v.scene.camera_W = v.pad_W - R_WI * Eigen::Vector3d(a * h, b * h, h);
  v.R_WP = v.scene.q_WC.toRotationMatrix();
  v.pad_I = R_WI.transpose() * (v.pad_W - v.scene.camera_W);
  return v;
}

TrackerBenchResult RunTrackerBench(int views, std::uint64_t seed) {
  cv::setNumThreads(1);
  engine::CameraSpec camera;  // scenarios/library/base.yaml
  camera.fx = camera.fy = 320.0 / std::tan(39.0 * M_PI / 180.0);
  camera.cx = 319.5;
  camera.cy = 239.5;
  engine::PadSpec nested, single;
  nested.markers = {engine::MarkerSpec{10, 0.8}, engine::MarkerSpec{20, 0.08}};
  single.markers = {engine::MarkerSpec{10, 0.8}};
  EglContext& context = *ThreadEglContext();  // kept to the end (LeakSanitizer, docs/testing.md)
  Renderer renderer(&context, camera, Appearance{}), baseline_renderer(&context, camera, Appearance{});
  PadTracker tracker(nested, camera), baseline(single, camera);
  const engine::CameraModel model(camera);
  TrackerBenchResult result;
  result.platform = context.platform();
  std::mt19937_64 rng(seed);
  for (double h : {12.0, 8.0, 5.0, 3.0, 2.0, 1.5, 1.0, 0.6, 0.3}) {
    TrackerBenchRow row;
    row.height = h;
    std::vector<double> err;
    double px2 = 0.0, base_px2 = 0.0, depth2 = 0.0;
    for (int k = 0; k < views; ++k) {
      PadView v = RandomPadView(h, 0.5, camera, nested, rng);
      ++row.views;
      Eigen::Vector2d truth;
      model.Project(v.pad_W, v.scene.camera_W, v.scene.yaw, &truth);
      tracker.Reset();
      const Detection d = tracker.Track(renderer.Render(v.scene));
      if (d.found) {
        ++row.fixes;
        px2 += (d.center_px - truth).squaredNorm() / 2;
      }
      if (d.found && d.has_pose) {
        ++row.poses;
        err.push_back((d.pad_I - v.pad_I).head<2>().norm());
        depth2 += std::pow(d.pad_I.z() - v.pad_I.z(), 2);
      }
      v.scene.pad = single;
      baseline.Reset();
      const Detection b = baseline.Track(baseline_renderer.Render(v.scene));
      if (b.found) {
        ++row.baseline_fixes;
        base_px2 += (b.center_px - truth).squaredNorm() / 2;
      }
    }
    auto rms = [](double sum2, int n) { return n > 0 ? std::sqrt(sum2 / n) : NAN; };
    double e2 = 0.0;
    for (double e : err) e2 += e * e;
    row.rms_m = rms(e2, row.poses);
    std::sort(err.begin(), err.end());
    row.p95_m = err.empty() ? NAN : err[static_cast<size_t>(0.95 * (err.size() - 1))];
    row.rms_px = rms(px2, row.fixes);
    row.rms_depth = rms(depth2, row.poses);
    row.baseline_rms_px = rms(base_px2, row.baseline_fixes);
    result.rows.push_back(row);
  }
  return result;
}

std::vector<ReadLimitRow> RunReadLimitBench(int views, std::uint64_t seed) {
  cv::setNumThreads(1);
  engine::CameraSpec camera;  // scenarios/library/base.yaml
  camera.fx = camera.fy = 320.0 / std::tan(39.0 * M_PI / 180.0);
  camera.cx = 319.5;
  camera.cy = 239.5;
  const engine::CameraModel model(camera);
  EglContext& context = *ThreadEglContext();  // kept to the end (LeakSanitizer, docs/testing.md)
  Renderer renderer(&context, camera, Appearance{});
  std::vector<ReadLimitRow> rows;
  std::mt19937_64 rng(seed);
  for (const char* dictionary : {"DICT_4X4_50", "DICT_5X5_50", "DICT_6X6_50", "DICT_7X7_50"}) {
    // The shipped layouts' large marker (0.8 of the pad: a margin of 0.04 m) and a smaller one with the
    // renderer's full one-cell margin.
    for (double marker : {0.8, 0.5}) {
      engine::PadSpec pad;
      pad.size = 1.0;
      pad.dictionary = dictionary;
      pad.markers = {engine::MarkerSpec{3, marker}};
      ReadLimitRow row;
      row.dictionary = dictionary;
      row.marker_m = marker;
      const double cell = marker / (engine::MarkerBits(dictionary) + 2);
      row.margin_cells = std::min(cell, pad.size / 2 - pad.RingWidth() - marker / 2) / cell;
      PadTracker tracker(pad, camera);
      std::uniform_real_distribution<double> side(ReadLimitRow::kEdges.front(), ReadLimitRow::kEdges.back());
      for (int k = 0; k < views; ++k) {
        const PadView v = RandomPadView(camera.fx * marker / side(rng), 0.6, camera, pad, rng);
        const engine::PadVisibility seen =
            engine::VisiblePad(model, v.scene.pad, v.pad_W, v.R_WP, v.scene.camera_W, v.scene.yaw);
        if (seen.kind != engine::FixKind::kMarker) continue;
        const auto bin =
            std::upper_bound(ReadLimitRow::kEdges.begin(), ReadLimitRow::kEdges.end(), seen.marker_side_px) -
            ReadLimitRow::kEdges.begin() - 1;
        if (bin < 0 || bin >= static_cast<long>(row.views.size())) continue;
        tracker.Reset();
        const Detection d = tracker.Track(renderer.Render(v.scene));
        ++row.views[bin];
        row.read[bin] += d.found && d.method == Detection::Method::kMarker;
      }
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace alight::render
