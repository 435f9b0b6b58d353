// The shipped tracker error model file against the engine's compiled default, and the scenario key.
#include <catch2/catch.hpp>

#include <string>

#include "common/input_error.h"
#include "engine/scenario.h"
#include "scenarios/scenario_file.h"

using namespace alight;

TEST_CASE("models/tracker_error.yaml is the oracle's default model", "[scenarios][tracker_error]") {
  const engine::TrackerErrorModel file =
      scenarios::LoadTrackerError(std::string(ALIGHT_SOURCE_DIR) + "/models/tracker_error.yaml");
  const engine::TrackerErrorModel shipped = engine::ShippedTrackerError();
  CHECK(file.enabled);
  CHECK(file.base_px == Approx(shipped.base_px).margin(1e-4));
  CHECK(file.size_px == Approx(shipped.size_px).margin(1e-4));
  CHECK(file.angle_px == Approx(shipped.angle_px).margin(1e-4));
  CHECK(file.depth_px == Approx(shipped.depth_px).margin(1e-4));
  CHECK(file.depth_bias_px == Approx(shipped.depth_bias_px).margin(1e-4));
  CHECK(file.depth_clip_px == Approx(shipped.depth_clip_px).margin(1e-4));
  for (int k = 0; k < 4; ++k) {
    CHECK(file.miss_side_px[k] == shipped.miss_side_px[k]);
    CHECK(file.miss_rate[k] == Approx(shipped.miss_rate[k]).margin(1e-4));
  }
  CHECK(engine::CameraSpec{}.tracker_error.base_px == shipped.base_px);
}
