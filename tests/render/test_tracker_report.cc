// The tracker's error by depth (alight tracker error) from frames of known errors, and the render
// log's frames as ReadTrackerSamples reads them.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "render/tracker_report.h"
#include "tests/common/temp_dir.h"

using namespace alight;
using engine::FixKind;

namespace {

render::TrackerSample Frame(double depth, FixKind rule, FixKind tracked, double px_error = 0.0,
                            Eigen::Vector3d pose_error = Eigen::Vector3d::Constant(NAN)) {
  render::TrackerSample s;
  s.depth_m = depth;
  s.side_px = rule == FixKind::kMarker ? 80.0 / depth : 0.0;  // the rule's largest whole marker
  s.oracle_kind = rule;
  s.tracked_kind = tracked;
  s.error_px = {px_error * 0.6, px_error * 0.8};  // |e| = px_error
  s.pose_error_m = pose_error;
  return s;
}

}  // namespace

TEST_CASE("the tracker's error by depth counts fixes against the rule and takes the errors' quantiles",
          "[render][tracker_report]") {
  std::vector<render::TrackerSample> samples;
  // 2-3 m: ten read markers with errors 1..10 px and poses 3 cm off sideways and 4 cm in depth.
  for (int i = 1; i <= 10; ++i)
    samples.push_back(Frame(2.5, FixKind::kMarker, FixKind::kMarker, i, Eigen::Vector3d(0.03, 0.0, -0.04)));
  // ... and one read marker whose true centre is out of the image: no pixel error to count.
  samples.push_back(Frame(2.5, FixKind::kMarker, FixKind::kMarker, 0.0, Eigen::Vector3d(0.03, 0.0, -0.04)));
  samples.back().error_px = Eigen::Vector2d::Constant(NAN);
  // 0-1 m: a readable marker refused, a cut pad refused (agreement), a colour fix where the rule saw none.
  samples.push_back(Frame(0.5, FixKind::kMarker, FixKind::kNone));
  samples.push_back(Frame(0.4, FixKind::kNone, FixKind::kNone));
  samples.push_back(Frame(0.3, FixKind::kNone, FixKind::kColour, 50.0));
  // Behind the camera or without a depth: left out.
  samples.push_back(Frame(NAN, FixKind::kMarker, FixKind::kMarker, 1.0));
  samples.push_back(Frame(-1.0, FixKind::kMarker, FixKind::kMarker, 1.0));

  const auto bands = render::TrackerErrorBands(samples, render::BandBy::kDepth, 1.0);
  REQUIRE(bands.size() == 3);  // 0-1, 2-3 (1-2 is empty) and the whole log
  const render::TrackerErrorBand& near = bands[0];
  CHECK(near.from == 0.0);
  CHECK(near.to == 1.0);
  CHECK(near.frames == 3);
  CHECK(near.rule_marker == 1);
  CHECK(near.refused == 2);
  CHECK(near.colour == 1);
  CHECK(near.agree == 1);
  CHECK(near.px_frames == 0);  // a colour fix is not a marker's error
  const render::TrackerErrorBand& mid = bands[1];
  CHECK(mid.from == 2.0);
  CHECK(mid.frames == 11);
  CHECK(mid.agree == 11);
  CHECK(mid.px_frames == 10);
  CHECK(mid.px_median == Approx(5.0));
  CHECK(mid.px_p90 == Approx(9.0));
  CHECK(mid.px_max == Approx(10.0));
  CHECK(mid.px_rms == Approx(std::sqrt(385.0 / 10)));  // 1^2 + ... + 10^2 = 385
  CHECK(mid.pose_frames == 11);
  CHECK(mid.xy_rms_m == Approx(0.03));
  CHECK(mid.z_rms_m == Approx(0.04));
  const render::TrackerErrorBand& all = bands[2];
  CHECK(std::isinf(all.to));
  CHECK(all.frames == 14);
  CHECK(all.agree == 12);

  const std::string table = render::TrackerErrorTable(bands, render::BandBy::kDepth, false);
  CHECK_THAT(table, Catch::Contains("2.0-3.0") && Catch::Contains("all"));
  const std::string json = render::TrackerErrorTable(bands, render::BandBy::kDepth, true);
  CHECK(json.find("nan") == std::string::npos);
  CHECK_THAT(json, Catch::Contains("\"px_rms\": null") && Catch::Contains("\"to_m\": null"));

  // Bands of 5 m hold the same frames in one band below the whole log.
  const auto wide = render::TrackerErrorBands(samples, render::BandBy::kDepth, 5.0);
  REQUIRE(wide.size() == 2);
  CHECK(wide[0].frames == 14);

  // By the marker's side: the eleven at 2.5 m (32 px) and the refused one at 0.5 m (160 px); frames
  // whose rule sees no whole marker are left out.
  const auto by_side = render::TrackerErrorBands(samples, render::BandBy::kSide, 10.0);
  REQUIRE(by_side.size() == 3);
  CHECK(by_side[0].from == 30.0);
  CHECK(by_side[0].frames == 11);
  CHECK(by_side[1].from == 160.0);
  CHECK(by_side[1].refused == 1);
  CHECK(by_side[2].frames == 12);
  CHECK_THAT(render::TrackerErrorTable(by_side, render::BandBy::kSide, true), Catch::Contains("\"from_px\": 30"));
}

TEST_CASE("a render log's frames are read once each, with their kinds, depth and pose error",
          "[render][tracker_report]") {
  const testing::TempDir dir("tracker_report");
  const std::string path = dir.File("log.csv");
  const std::string header =
      "t,oracle_dx_px,oracle_dy_px,track_dx_px,track_dy_px,track_fix,oracle_fix,marker_side_px,view_angle_deg,"
      "true_x_m,true_y_m,true_z_m,track_x_m,track_y_m,track_z_m\n";
  {
    std::ofstream f(path);
    f << header << "0,1,2,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan\n"  // before the first frame
      << "0.001,1,2,1.5,2,1,1,40,10,0.1,0.2,3,0.11,0.2,3.05\n"
      << "0.002,1,2,1.5,2,1,1,40,10,0.1,0.2,3,0.11,0.2,3.05\n"  // the same frame: counted once
      << "0.033,nan,nan,nan,nan,0,0,nan,nan,nan,nan,nan,nan,nan,nan\n";
  }
  const auto s = render::ReadTrackerSamples(path);
  REQUIRE(s.size() == 2);
  CHECK(s[0].tracked_kind == FixKind::kMarker);
  CHECK(s[0].oracle_kind == FixKind::kMarker);
  CHECK(s[0].error_px.x() == Approx(0.5));
  CHECK(s[0].depth_m == 3.0);
  CHECK(s[0].pose_error_m.x() == Approx(0.01));
  CHECK(s[0].pose_error_m.z() == Approx(0.05));
  CHECK(s[1].tracked_kind == FixKind::kNone);
  CHECK(std::isnan(s[1].depth_m));
  CHECK_FALSE(s[1].pose_error_m.allFinite());

  CHECK(std::isnan(s[0].white));  // a log from before pad_white: read as unclipped

  // With the pad's white (alight render's pad_white column), read; a bad value names its row.
  {
    std::ofstream f(path);
    f << "t,oracle_dx_px,oracle_dy_px,track_dx_px,track_dy_px,track_fix,oracle_fix,marker_side_px,view_angle_deg,"
         "true_x_m,true_y_m,true_z_m,track_x_m,track_y_m,track_z_m,pad_white\n"
      << "0.001,1,2,1.5,2,1,1,40,10,0.1,0.2,3,0.11,0.2,3.05,1.25\n"
      << "0.033,1,2,1.6,2,1,1,40,10,0.1,0.2,3,0.11,0.2,3.05,oops\n";
  }
  CHECK_THROWS_WITH(render::ReadTrackerSamples(path), path + ":3: pad_white (oops) is not a number");
  {
    std::ofstream f(path);
    f << "t,oracle_dx_px,oracle_dy_px,track_dx_px,track_dy_px,track_fix,oracle_fix,marker_side_px,view_angle_deg,"
         "true_x_m,true_y_m,true_z_m,track_x_m,track_y_m,track_z_m,pad_white\n"
      << "0.001,1,2,1.5,2,1,1,40,10,0.1,0.2,3,0.11,0.2,3.05,1.25\n";
  }
  const auto w = render::ReadTrackerSamples(path);
  REQUIRE(w.size() == 1);
  CHECK(w[0].white == 1.25);

  {
    std::ofstream f(path);
    f << header << "0.001,1,2,1.5,2,7,1,40,10,0.1,0.2,3,0.11,0.2,3.05\n";
  }
  CHECK_THROWS_WITH(render::ReadTrackerSamples(path),
                    path + ":2: track_fix (7) must be 0 (none), 1 (marker) or 2 (colour)");
}
