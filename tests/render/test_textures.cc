// The renderer's textures, checked without GL: OpenCV's own ArUco detector reads every marker of the
// pad texture with its id and its place, and the pad key tells apart pads that differ anywhere.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "render/aruco_dictionary.h"
#include "render/textures.h"

using namespace alight;

namespace {

engine::PadSpec NestedPad() {
  engine::PadSpec pad;
  pad.size = 1.0;
  pad.dictionary = "DICT_4X4_50";
  pad.markers = {{10, 0.8, Eigen::Vector2d::Zero()}, {20, 0.08, Eigen::Vector2d::Zero()}};
  return pad;
}

}  // namespace

TEST_CASE("The pad texture holds each marker, detectable, at its size and place", "[render][textures]") {
  engine::PadSpec pad = NestedPad();
  pad.markers = {{3, 0.2, Eigen::Vector2d(-0.13, 0.13)}, {7, 0.16, Eigen::Vector2d(0.15, -0.15)}};
  const cv::Mat rgba = render::BuildPadTexture(pad);
  REQUIRE(rgba.type() == CV_8UC4);
  REQUIRE(rgba.rows == rgba.cols);
  CHECK((rgba.cols & (rgba.cols - 1)) == 0);  // a power of two (whole mip levels)
  cv::Mat grey;
  cv::cvtColor(rgba, grey, cv::COLOR_RGBA2GRAY);
  std::vector<int> ids;
  std::vector<std::vector<cv::Point2f>> corners;
  cv::aruco::detectMarkers(grey, render::FindArucoDictionary(pad.dictionary), corners, ids);
  REQUIRE(ids.size() == 2);
  const double px_per_m = rgba.cols / pad.size;
  for (size_t i = 0; i < ids.size(); ++i) {
    const engine::MarkerSpec& m = ids[i] == 3 ? pad.markers[0] : pad.markers[1];
    REQUIRE((ids[i] == 3 || ids[i] == 7));
    cv::Point2f centre(0, 0);
    for (const cv::Point2f& c : corners[i]) centre += 0.25f * c;
    // Row 0 is toward +Y: the pad point (x, y) is at column (x + size/2), row (size/2 - y), in pixels.
    CHECK(centre.x == Approx((m.offset.x() + pad.size / 2) * px_per_m).margin(1.0));
    CHECK(centre.y == Approx((pad.size / 2 - m.offset.y()) * px_per_m).margin(1.0));
    CHECK(cv::norm(corners[i][0] - corners[i][1]) == Approx(m.size * px_per_m).margin(1.5));
  }
  // Beyond the quiet zones the field is white and the ring orange.
  const cv::Vec4b ring = rgba.at<cv::Vec4b>(1, rgba.cols / 2);
  CHECK(ring == cv::Vec4b(255, 110, 0, 255));
}

TEST_CASE("The pad key differs whenever the pad texture would", "[render][textures]") {
  const engine::PadSpec pad = NestedPad();
  CHECK(render::PadKey(pad) == render::PadKey(NestedPad()));
  engine::PadSpec other = pad;
  other.markers[1].offset.x() += 1e-9;  // below std::to_string's six decimals
  CHECK(render::PadKey(other) != render::PadKey(pad));
  other = pad;
  other.markers[1].id = 21;
  CHECK(render::PadKey(other) != render::PadKey(pad));
  other = pad;
  other.dictionary = "DICT_5X5_50";
  CHECK(render::PadKey(other) != render::PadKey(pad));
  other = pad;
  other.size = 1.0 + 1e-12;
  CHECK(render::PadKey(other) != render::PadKey(pad));
}

TEST_CASE("A pad with an unknown dictionary is refused with the key's name", "[render][textures]") {
  engine::PadSpec pad = NestedPad();
  pad.dictionary = "DICT_NOPE";
  CHECK_THROWS_WITH(render::BuildPadTexture(pad), Catch::Contains("pad.dictionary (DICT_NOPE)"));
}
