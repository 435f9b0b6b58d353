// The tracker's pad pose against the camera model's truth, through the renderer, over random poses
// from 12 m down to 0.3 m above the shipped nested pad (partly visible pads included), and the oracle's
// visibility rule against what the tracker read on the same frames.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <random>

#include "engine/camera.h"
#include "render/rendered_source.h"
#include "render/tracker_bench.h"
#include "tests/render/render_fixtures.h"

using namespace alight;

namespace {

using testing::Context;
using testing::ShippedCamera;

engine::PadSpec NestedPad() {  // scenarios/library/base.yaml
  engine::PadSpec p;
  p.size = 1.0;
  p.markers = {engine::MarkerSpec{10, 0.8}, engine::MarkerSpec{20, 0.08}};
  return p;
}

}  // namespace

TEST_CASE("the tracker's pad pose matches the truth from 12 m to 0.3 m, and refuses rather than guesses",
          "[render][pose]") {
  for (bool distortion : {false, true}) {
    const engine::CameraSpec camera = ShippedCamera(distortion);
    const engine::CameraModel model(camera);
    render::Renderer renderer(&Context(), camera, render::Appearance{});
    render::PadTracker tracker(NestedPad(), camera);
    std::mt19937_64 rng(distortion ? 12 : 11);
    // Heights log-uniform in [0.3, 12] m; a quarter of the poses put the pad centre near or past the border.
    int found = 0, refused = 0, wrong = 0, total = 0, pixel_only = 0;
    double err2_m = 0.0;
    for (int k = 0; k < 120; ++k) {
      const double h = 0.3 * std::pow(40.0, std::uniform_real_distribution<double>(0, 1)(rng));
      const double reach = k % 4 == 0 ? 1.3 : 0.7;
      const render::PadView s = render::RandomPadView(h, reach, camera, NestedPad(), rng);
      tracker.Reset();
      const render::Detection d = tracker.Track(renderer.Render(s.scene));
      ++total;
      if (!d.found) {
        ++refused;
        continue;
      }
      // A fix is a marker's (the nested pad's outline is never alone: a marker reads first); its pose
      // when the corners refine, else the pixel centre alone (the centred marker's, by symmetry).
      REQUIRE(d.method == render::Detection::Method::kMarker);
      ++found;
      Eigen::Vector2d truth_px;
      const bool centre_in_view = model.Project(s.pad_W, s.scene.camera_W, s.scene.yaw, &truth_px);
      if (centre_in_view) CHECK((d.center_px - truth_px).norm() < 1.0);
      if (!d.has_pose) {
        ++pixel_only;
        continue;
      }
      const double e = (d.pad_I - s.pad_I).head<2>().norm();
      INFO("h " << h << " m, pad_I " << s.pad_I.transpose() << ", tracked " << d.pad_I.transpose() << ", markers "
                << d.markers << ", reprojection " << d.reprojection_px << " px");
      // Depth within 2 % (a single far marker's size is read to a tenth of a pixel); horizontal error
      // within 2 cm plus that depth error carried along the ray; a wrong answer is counted.
      const double off_axis = s.pad_I.head<2>().norm();
      const bool ok = e < 0.02 + 0.02 * off_axis && std::abs(d.pad_I.z() - s.pad_I.z()) < 0.02 * h;
      wrong += !ok;
      CHECK(ok);
      // The covariance is honest: the error within 4 sigma (floored at 2 mm).
      const double sigma = std::sqrt(d.cov_I(0, 0) + d.cov_I(1, 1));
      CHECK(e < 4.0 * std::max(sigma, 0.002));
      err2_m += e * e;
    }
    INFO("distortion " << distortion << ": " << found << " fixes (" << pixel_only << " without a pose), " << refused
                       << " refused of " << total << ", RMS " << std::sqrt(err2_m / std::max(1, found)) << " m");
    CHECK(wrong == 0);
    CHECK(pixel_only < 0.1 * found);
    CHECK(found > 0.6 * total);  // most poses see a whole marker
    CHECK(refused > 0);          // some do not, and are refused
  }
}

TEST_CASE("the oracle's visibility rule agrees with what the tracker reads on the same frames", "[render][pose]") {
  const engine::CameraSpec camera = ShippedCamera(false);
  const engine::CameraModel model(camera);
  render::Renderer renderer(&Context(), camera, render::Appearance{});
  render::PadTracker tracker(NestedPad(), camera);
  std::mt19937_64 rng(5);
  int agree = 0, total = 0;
  for (int k = 0; k < 150; ++k) {
    const double h = 0.3 * std::pow(40.0, std::uniform_real_distribution<double>(0, 1)(rng));
    const render::PadView s = render::RandomPadView(h, k % 2 == 0 ? 1.2 : 0.8, camera, NestedPad(), rng);
    tracker.Reset();
    const render::Detection d = tracker.Track(renderer.Render(s.scene));
    const engine::PadVisibility v =
        engine::VisiblePad(model, s.scene.pad, s.pad_W, s.R_WP, s.scene.camera_W, s.scene.yaw);
    const bool tracked_marker = d.found && d.method == render::Detection::Method::kMarker;
    agree += tracked_marker == (v.kind == engine::FixKind::kMarker);
    ++total;
  }
  // Measured 98-99 % (the rest: markers just at the border margin or the size limit).
  INFO(agree << " of " << total << " agree");
  CHECK(agree >= 0.95 * total);
}
