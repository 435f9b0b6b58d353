// Tracker tests (with render/tracker.cc): synthetic pads warped into textured backgrounds with a
// known homography, so the true pad centre in the image is known exactly. "[.][tracker_bench]" measures.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "render/tracker.h"

namespace alight::render {
namespace {

using Method = Detection::Method;

// What the pad looks like, in pad sides (the marker is 0.8): the orange ring runs from ring_inner to
// ring_outer, white inside it. The default is the renderer's pad (renderer.cc): a ring 0.06 wide at the
// pad's edge and a white margin of only 0.04 around the marker.
struct PadLook {
  std::string dictionary = "DICT_4X4_50";
  int marker_id = 0;
  bool ring = true;
  double ring_inner = 0.88, ring_outer = 1.0;
};

// Where the pad lands in the image.
struct Pose {
  cv::Point2d centre{320, 240};  // [px] roughly (the perspective jitter moves it)
  double marker_px = 100;        // [px] marker side
  double angle = 0;              // [rad] in-plane rotation
  double perspective = 0;        // corner jitter, a fraction of the pad's side
};

// How the image is degraded.
struct Look {
  enum class Ground { kGrass, kAsphalt, kWater };
  Ground ground = Ground::kGrass;
  double light = 1.0;  // [-] multiplies the image
  double blur = 0;     // [px] Gaussian sigma
  double noise = 0;    // [grey levels] Gaussian std
  double haze = 0;     // [-] blend toward the renderer's fog colour (its haze 1 gives 0.28 at 10 m)
};

struct Frame {
  cv::Mat bgr;
  Eigen::Vector2d centre;  // [px] the true pad centre
};

const cv::Scalar kOrange(0, 110, 255);  // BGR, the renderer's
constexpr int kSuper = 2;               // the pad is drawn at kSuper x the resolution, then area-averaged down

// A textured ground at kSuper x the image size, made once per size and ground.
const cv::Mat& Background(cv::Size size, Look::Ground ground) {
  static std::map<std::tuple<int, int, int>, cv::Mat> cache;
  const auto key = std::make_tuple(size.width, size.height, static_cast<int>(ground));
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const cv::Size hi(size.width * kSuper, size.height * kSuper);
  cv::RNG rng(1234 + static_cast<int>(ground));
  // Brightness varies at two scales, colour a little: like a ground texture, not independent channels.
  cv::Scalar base, tint;
  double low = 0, fine = 0;
  switch (ground) {
    case Look::Ground::kGrass:
      base = {40, 115, 50};
      tint = {6, 10, 8};
      low = 0.25;
      fine = 0.2;
      break;
    case Look::Ground::kAsphalt:
      base = {95, 95, 100};
      tint = {4, 4, 4};
      low = 0.15;
      fine = 0.18;
      break;
    case Look::Ground::kWater:
      base = {120, 80, 30};
      tint = {8, 6, 4};
      low = 0.15;
      fine = 0.06;
      break;
  }
  cv::Mat coarse(size.height / 16, size.width / 16, CV_32FC1), detail(hi, CV_32FC1), gain;
  rng.fill(coarse, cv::RNG::NORMAL, 0, low);
  cv::resize(coarse, gain, hi, 0, 0, cv::INTER_CUBIC);
  rng.fill(detail, cv::RNG::NORMAL, 0, fine);
  cv::GaussianBlur(detail, detail, cv::Size(0, 0), 1.2);
  gain += detail + 1.0;
  cv::Mat channels[3], colour_coarse(size.height / 16, size.width / 16, CV_32FC3), colour, img;
  for (int k = 0; k < 3; ++k) channels[k] = gain * base[k];
  cv::merge(channels, 3, img);
  rng.fill(colour_coarse, cv::RNG::NORMAL, cv::Scalar::all(0), tint);
  cv::resize(colour_coarse, colour, hi, 0, 0, cv::INTER_CUBIC);
  img += colour;
  img.convertTo(img, CV_8UC3);
  return cache.emplace(key, img).first->second;
}

// The flat pad (DICT_4X4_50 or DICT_5X5_100): orange ring, white square, marker of marker_flat_px pixels.
cv::Mat FlatPad(const PadLook& pad, int marker_flat_px) {
  const auto dict = cv::aruco::getPredefinedDictionary(pad.dictionary == "DICT_4X4_50" ? cv::aruco::DICT_4X4_50
                                                                                       : cv::aruco::DICT_5X5_100);
  const double outer = pad.ring ? pad.ring_outer : 1.0, white = pad.ring ? pad.ring_inner : outer;
  const int margin = static_cast<int>(std::lround((outer / 0.8 - 1.0) / 2.0 * marker_flat_px));
  const int n = marker_flat_px + 2 * margin;
  cv::Mat flat(n, n, CV_8UC3, pad.ring ? kOrange : cv::Scalar::all(255));
  const int white_margin = static_cast<int>(std::lround((outer - white) / 0.8 / 2.0 * marker_flat_px));
  flat(cv::Rect(white_margin, white_margin, n - 2 * white_margin, n - 2 * white_margin)).setTo(cv::Scalar::all(255));
  cv::Mat marker;
  cv::aruco::drawMarker(dict, pad.marker_id, marker_flat_px, marker, 1);
  cv::cvtColor(marker, marker, cv::COLOR_GRAY2BGR);
  marker.copyTo(flat(cv::Rect(margin, margin, marker_flat_px, marker_flat_px)));
  return flat;
}

// The ground at the image size (area-averaged), and unit Gaussian noise a little larger than the
// image (each frame takes a random window of it): made once per size.
const cv::Mat& SmallBackground(cv::Size size, Look::Ground ground) {
  static std::map<std::tuple<int, int, int>, cv::Mat> cache;
  const auto key = std::make_tuple(size.width, size.height, static_cast<int>(ground));
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  cv::Mat small;
  cv::resize(Background(size, ground), small, size, 0, 0, cv::INTER_AREA);
  return cache.emplace(key, small).first->second;
}
constexpr int kNoiseMargin = 64;
const cv::Mat& UnitNoise(cv::Size size) {
  static std::map<std::pair<int, int>, cv::Mat> cache;
  auto it = cache.find({size.width, size.height});
  if (it != cache.end()) return it->second;
  cv::Mat noise(size.height + kNoiseMargin, size.width + kNoiseMargin, CV_32FC3);
  cv::RNG(99).fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(1));
  return cache.emplace(std::make_pair(size.width, size.height), noise).first->second;
}

// One image of the pad at `pose` (no pad when pose is null), `size` pixels, degraded by `look`. The pad
// is warped into the ground at kSuper x the resolution, then area-averaged (only its own region).
Frame MakeFrame(const PadLook& pad, const Pose* pose, const Look& look, std::mt19937_64& rng,
                cv::Size size = {640, 480}) {
  Frame frame;
  frame.bgr = SmallBackground(size, look.ground).clone();
  frame.centre = {-1, -1};
  if (pose) {
    const int cells = (pad.dictionary == "DICT_4X4_50" ? 4 : 5) + 2;
    const int ppc = std::max(6, static_cast<int>(std::lround(kSuper * pose->marker_px / cells)));
    const cv::Mat flat = FlatPad(pad, cells * ppc);
    const double n = flat.cols, scale = pose->marker_px / (cells * ppc);
    // Output corners of the flat image's outer edge (pixel-centre coordinates: -0.5 .. n - 0.5).
    const double half = 0.5 * n * scale;
    std::uniform_real_distribution<double> jitter(-pose->perspective, pose->perspective);
    const double c = std::cos(pose->angle), s = std::sin(pose->angle);
    std::vector<cv::Point2f> src, dst;
    const double sx[] = {-1, 1, 1, -1}, sy[] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      src.emplace_back(static_cast<float>(sx[k] > 0 ? n - 0.5 : -0.5), static_cast<float>(sy[k] > 0 ? n - 0.5 : -0.5));
      const double x = sx[k] * half + jitter(rng) * 2 * half, y = sy[k] * half + jitter(rng) * 2 * half;
      dst.emplace_back(static_cast<float>(pose->centre.x + c * x - s * y),
                       static_cast<float>(pose->centre.y + s * x + c * y));
    }
    const cv::Matx33d h_out = cv::getPerspectiveTransform(src, dst);  // flat -> output pixels
    const cv::Vec3d m = h_out * cv::Vec3d(0.5 * (n - 1), 0.5 * (n - 1), 1);
    frame.centre = {m[0] / m[2], m[1] / m[2]};
    // Output pixel x is the average of high-resolution pixels kSuper x .. kSuper x + kSuper - 1.
    const double o = 0.5 * (kSuper - 1);
    const cv::Matx33d up(kSuper, 0, o, 0, kSuper, o, 0, 0, 1);
    const cv::Rect out = (cv::boundingRect(dst) + cv::Point(-2, -2) + cv::Size(5, 5)) & cv::Rect(cv::Point(), size);
    if (out.area() > 0) {
      const cv::Rect hi_rect(out.x * kSuper, out.y * kSuper, out.width * kSuper, out.height * kSuper);
      cv::Mat hi = Background(size, look.ground)(hi_rect).clone();
      const cv::Matx33d shift(1, 0, -hi_rect.x, 0, 1, -hi_rect.y, 0, 0, 1);
      cv::warpPerspective(flat, hi, cv::Mat(shift * up * h_out), hi.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
      cv::Mat region = frame.bgr(out);
      cv::resize(hi, region, out.size(), 0, 0, cv::INTER_AREA);
    }
  }
  if (look.haze > 0) {
    const cv::Mat fog(frame.bgr.size(), CV_8UC3, cv::Scalar(219, 209, 199));  // BGR of renderer.cc's kFogColour
    cv::addWeighted(frame.bgr, 1 - look.haze, fog, look.haze, 0, frame.bgr);
  }
  if (look.light != 1.0) frame.bgr.convertTo(frame.bgr, -1, look.light);
  if (look.blur > 0) cv::GaussianBlur(frame.bgr, frame.bgr, cv::Size(0, 0), look.blur);
  if (look.noise > 0) {
    std::uniform_int_distribution<int> offset(0, kNoiseMargin);
    const cv::Mat noise = UnitNoise(size)(cv::Rect(cv::Point(offset(rng), offset(rng)), size));
    cv::Mat sum;
    frame.bgr.convertTo(sum, CV_32FC3);
    cv::scaleAdd(noise, look.noise, sum, sum);
    sum.convertTo(frame.bgr, CV_8UC3);
  }
  return frame;
}

// A random pose with the whole pad (ring included, pad_side marker sides) inside the image.
Pose RandomPose(double marker_px, std::mt19937_64& rng, cv::Size size = {640, 480}, double perspective = 0.04,
                double pad_side = 1.25) {
  Pose p;
  p.marker_px = marker_px;
  p.perspective = perspective;
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  p.angle = angle(rng);
  // The rotated pad's half-diagonal, plus the jitter, must fit.
  const double r = 0.5 * pad_side * marker_px * std::sqrt(2.0) * (1 + 2 * perspective) + 2;
  const double mx = std::max(0.0, size.width / 2.0 - r), my = std::max(0.0, size.height / 2.0 - r);
  std::uniform_real_distribution<double> ux(-mx, mx), uy(-my, my);
  p.centre = {size.width / 2.0 + ux(rng), size.height / 2.0 + uy(rng)};
  if (r > size.height / 2.0) p.angle = std::fmod(p.angle, 0.15);  // a big pad only fits nearly upright
  return p;
}

double Error(const Detection& d, const Frame& f) { return (d.center_px - f.centre).norm(); }

double Rms(const std::vector<double>& e) {
  double s = 0;
  for (double x : e) s += x * x;
  return e.empty() ? 0 : std::sqrt(s / e.size());
}

double Percentile(std::vector<double> e, double q) {
  if (e.empty()) return 0;
  std::sort(e.begin(), e.end());
  return e[std::min(e.size() - 1, static_cast<size_t>(q * (e.size() - 1) + 0.5))];
}

// Barrel lens distortion (Brown-Conrady k1, k2) of a 640x480 image with f = 395 px: the remap from
// each distorted pixel to its undistorted source, and the distorted position of a point.
struct Lens {
  cv::Matx33d k{395, 0, 319.5, 0, 395, 239.5, 0, 0, 1};
  cv::Vec<double, 5> d{-0.25, 0.06, 0, 0, 0};
  cv::Mat map_x, map_y;
  Lens() {
    std::vector<cv::Point2f> pixels, sources;
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x) pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
    cv::undistortPoints(pixels, sources, k, d, cv::noArray(), k);
    map_x.create(480, 640, CV_32FC1);
    map_y.create(480, 640, CV_32FC1);
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x) {
        map_x.at<float>(y, x) = sources[y * 640 + x].x;
        map_y.at<float>(y, x) = sources[y * 640 + x].y;
      }
  }
  Eigen::Vector2d Distort(const Eigen::Vector2d& p) const {
    const double x = (p.x() - k(0, 2)) / k(0, 0), y = (p.y() - k(1, 2)) / k(1, 1), r2 = x * x + y * y;
    const double g = 1 + d[0] * r2 + d[1] * r2 * r2;
    return {k(0, 0) * x * g + k(0, 2), k(1, 1) * y * g + k(1, 2)};
  }
};

}  // namespace

TEST_CASE("the marker path is sub-pixel accurate over random poses", "[tracker]") {
  cv::setNumThreads(1);
  std::mt19937_64 rng(1);
  PadTracker tracker("DICT_4X4_50", 0);
  std::uniform_real_distribution<double> log_width(std::log(30.0), std::log(300.0));
  std::vector<double> errors;
  int found = 0;
  for (int i = 0; i < 100; ++i) {
    const Pose pose = RandomPose(std::exp(log_width(rng)), rng);
    const Frame f = MakeFrame({}, &pose, {}, rng);
    tracker.Reset();
    const Detection d = tracker.Track(f.bgr);
    if (d.found && d.method == Method::kMarker) {
      ++found;
      errors.push_back(Error(d, f));
    }
  }
  INFO("RMS " << Rms(errors) << " px, p95 " << Percentile(errors, 0.95) << " px");
  CHECK(found == 100);
  CHECK(Rms(errors) < 0.5);
  CHECK(Percentile(errors, 0.95) < 0.8);
}

TEST_CASE("an upright marker's centre is not locked to the pixel grid", "[tracker]") {
  // A marker square to the pixel grid, at random sub-pixel positions: every sample along a side sees
  // the edge at the same phase, so an estimator biased toward pixel centres errs alike all along it
  // instead of averaging out. A parabola through the largest grey difference: 0.25 px RMS here (p95
  // 0.42); the step's centroid 0.044 (p95 0.07), the rest the test image's own 2x area sampling.
  cv::setNumThreads(1);
  std::mt19937_64 rng(11);
  PadTracker tracker("DICT_4X4_50", 0);
  std::uniform_real_distribution<double> side(60.0, 300.0), shift(-0.5, 0.5);
  std::vector<double> errors;
  for (int i = 0; i < 60; ++i) {
    Pose pose;
    pose.marker_px = side(rng);
    pose.centre = {320.0 + shift(rng), 240.0 + shift(rng)};
    const Frame f = MakeFrame({}, &pose, {}, rng);
    tracker.Reset();
    const Detection d = tracker.Track(f.bgr);
    REQUIRE(d.found);
    REQUIRE(d.method == Method::kMarker);
    errors.push_back(Error(d, f));
  }
  INFO("RMS " << Rms(errors) << " px, p95 " << Percentile(errors, 0.95) << " px");
  CHECK(Rms(errors) < 0.08);
  CHECK(Percentile(errors, 0.95) < 0.15);
}

TEST_CASE("the marker is found from 10 m down to 1 m, clean and with noise and blur", "[tracker]") {
  cv::setNumThreads(1);
  std::mt19937_64 rng(2);
  PadTracker tracker("DICT_4X4_50", 0);
  // A 0.8 m marker seen with f = 395 px from `altitude` metres.
  for (double altitude : {10.0, 8.0, 6.0, 4.0, 3.0, 2.0, 1.5, 1.0}) {
    const double width = 395.0 * 0.8 / altitude;
    for (const Look look :
         {Look{}, Look{Look::Ground::kGrass, 1.0, 0.8, 4.0}, Look{Look::Ground::kAsphalt, 0.5, 1.0, 6.0},
          Look{Look::Ground::kWater, 1.4, 0.6, 3.0}, Look{Look::Ground::kGrass, 0.8, 0.7, 3.0, 0.5}}) {
      for (int i = 0; i < 2; ++i) {
        const Pose pose = RandomPose(width, rng);
        const Frame f = MakeFrame({}, &pose, look, rng);
        tracker.Reset();
        const Detection d = tracker.Track(f.bgr);
        INFO("altitude " << altitude << " m, marker " << width << " px, light " << look.light << ", blur " << look.blur
                         << ", noise " << look.noise);
        REQUIRE(d.found);
        CHECK(d.method == Method::kMarker);
        CHECK(Error(d, f) < 1.0);
        CHECK(d.confidence >= 0.7);
        CHECK(d.box.contains(cv::Point(static_cast<int>(f.centre.x()), static_cast<int>(f.centre.y()))));
      }
    }
  }
}

TEST_CASE("other pad layouts (a ring outside a wider white square, no ring) and dictionaries work", "[tracker]") {
  cv::setNumThreads(1);
  std::mt19937_64 rng(3);
  PadLook outside;  // a white square 1.0 wide (a white margin of 0.1), the ring outside it up to 1.2
  outside.ring_inner = 1.0;
  outside.ring_outer = 1.2;
  PadLook bare;
  bare.ring = false;
  PadLook five;
  five.dictionary = "DICT_5X5_100";
  five.marker_id = 42;
  for (const PadLook& look : {outside, bare, five}) {
    PadTracker tracker(look.dictionary, look.marker_id);
    for (double width : {36.0, 80.0, 250.0}) {
      const Pose pose = RandomPose(width, rng, {640, 480}, 0.04, 1.5);
      const Frame f = MakeFrame(look, &pose, {Look::Ground::kGrass, 1.0, 0.7, 3.0}, rng);
      tracker.Reset();
      const Detection d = tracker.Track(f.bgr);
      INFO(look.dictionary << ", ring " << look.ring << " " << look.ring_inner << "-" << look.ring_outer << ", marker "
                           << width << " px");
      REQUIRE(d.found);
      CHECK(d.method == Method::kMarker);
      CHECK(Error(d, f) < 1.0);
    }
  }
}

TEST_CASE("a pad half out of the frame is refused, not guessed at the visible part's centre", "[tracker]") {
  cv::setNumThreads(1);
  std::mt19937_64 rng(4);
  PadTracker tracker("DICT_4X4_50", 0);
  // Upright, centred on the right edge: the pad is 1.25 x 120 = 150 px; x from 565 to 640 (pixel edges).
  Pose pose;
  pose.centre = {640, 200};
  pose.marker_px = 120;
  const Frame f = MakeFrame({}, &pose, {Look::Ground::kGrass, 0.8, 0.7, 3.0}, rng);
  // The ring alone is whole in no frame: its visible part's centre would be 38 px off; no fix.
  CHECK_FALSE(tracker.Track(f.bgr).found);

  // Rotated, half out at the top at dusk.
  tracker.Reset();
  pose.centre = {300, 0};
  pose.angle = 0.5;
  const Frame g = MakeFrame({}, &pose, {Look::Ground::kAsphalt, 0.35, 0.8, 4.0}, rng);
  CHECK_FALSE(tracker.Track(g.bgr).found);
}

TEST_CASE("the ring finds a pad whose marker is too small or too blurred to read", "[tracker]") {
  cv::setNumThreads(1);
  std::mt19937_64 rng(5);
  PadTracker tracker("DICT_4X4_50", 0);
  for (const auto& [width, look] : {std::pair{10.0, Look{}}, std::pair{40.0, Look{Look::Ground::kGrass, 1.0, 3.0, 2.0}},
                                    std::pair{12.0, Look{Look::Ground::kAsphalt, 0.6, 0.8, 3.0}},
                                    std::pair{30.0, Look{Look::Ground::kGrass, 0.8, 2.5, 3.0, 0.2}}}) {
    const Pose pose = RandomPose(width, rng);
    const Frame f = MakeFrame({}, &pose, look, rng);
    tracker.Reset();
    const Detection d = tracker.Track(f.bgr);
    INFO("marker " << width << " px, blur " << look.blur);
    REQUIRE(d.found);
    CHECK(d.method == Method::kColour);
    CHECK(d.confidence > 0.0);
    CHECK(d.confidence <= 0.5);
    CHECK(Error(d, f) < 0.1 * width + 1.0);
  }
}

TEST_CASE("no pad: lost", "[tracker]") {
  cv::setNumThreads(1);
  std::mt19937_64 rng(6);
  PadTracker tracker("DICT_4X4_50", 0);
  for (const Look look : {Look{}, Look{Look::Ground::kAsphalt, 1.5, 0, 8}, Look{Look::Ground::kWater, 0.3, 1, 6}}) {
    const Frame f = MakeFrame({}, nullptr, look, rng);
    const Detection d = tracker.Track(f.bgr);
    CHECK_FALSE(d.found);
    CHECK(d.method == Method::kNone);
    CHECK(d.confidence == 0.0);
  }
}

TEST_CASE("another marker id is not the pad, with or without a ring", "[tracker]") {
  cv::setNumThreads(1);
  std::mt19937_64 rng(7);
  PadTracker tracker("DICT_4X4_50", 0);
  PadLook other;
  other.marker_id = 7;
  // Without the ring nothing is orange: not found.
  other.ring = false;
  for (double width : {40.0, 150.0}) {
    const Pose pose = RandomPose(width, rng);
    CHECK_FALSE(tracker.Track(MakeFrame(other, &pose, {}, rng).bgr).found);
  }
  // With the ring: the ring holds a readable marker of another id, so it is another pad (decided: not
  // ours). Too small to read, the ring alone would be taken for the pad (kColour).
  other.ring = true;
  for (double width : {40.0, 150.0}) {
    const Pose pose = RandomPose(width, rng);
    tracker.Reset();
    CHECK_FALSE(tracker.Track(MakeFrame(other, &pose, {}, rng).bgr).found);
  }
}

TEST_CASE("continuity: a moving pad is tracked frame to frame, and found again far away", "[tracker]") {
  cv::setNumThreads(1);
  std::mt19937_64 rng(8);
  PadTracker tracker("DICT_4X4_50", 0);
  Pose pose;
  pose.marker_px = 60;
  pose.centre = {150, 150};
  const Look look{Look::Ground::kGrass, 1.0, 0.6, 3.0};
  std::vector<double> errors;
  for (int i = 0; i < 30; ++i) {
    pose.centre += cv::Point2d(8, 5);
    pose.angle += 0.03;
    pose.marker_px *= 1.02;
    const Frame f = MakeFrame({}, &pose, look, rng);
    const Detection d = tracker.Track(f.bgr);
    REQUIRE(d.found);
    CHECK(d.method == Method::kMarker);
    errors.push_back(Error(d, f));
  }
  CHECK(Rms(errors) < 0.5);

  // A big marker (searched at half resolution in its region, refined at full resolution).
  Pose big;
  big.marker_px = 200;
  big.centre = {300, 240};
  std::vector<double> big_errors;
  for (int i = 0; i < 12; ++i) {
    big.centre += cv::Point2d(3, -2);
    big.angle -= 0.02;
    const Frame f = MakeFrame({}, &big, look, rng);
    const Detection d = tracker.Track(f.bgr);
    REQUIRE(d.found);
    CHECK(d.method == Method::kMarker);
    big_errors.push_back(Error(d, f));
  }
  CHECK(Rms(big_errors) < 0.5);

  // A jump across the image without Reset: the search region misses, the whole image does not.
  pose.centre = {100, 380};
  pose.marker_px = 50;
  Frame f = MakeFrame({}, &pose, look, rng);
  Detection d = tracker.Track(f.bgr);
  REQUIRE(d.found);
  CHECK(Error(d, f) < 1.0);
  // Lost (an empty frame), then Reset and a detection elsewhere.
  CHECK_FALSE(tracker.Track(MakeFrame({}, nullptr, look, rng).bgr).found);
  tracker.Reset();
  pose.centre = {520, 120};
  f = MakeFrame({}, &pose, look, rng);
  d = tracker.Track(f.bgr);
  REQUIRE(d.found);
  CHECK(d.method == Method::kMarker);
  CHECK(Error(d, f) < 1.0);
}

TEST_CASE("lens distortion: the marker is found near the corners, its centre close to the distorted one", "[tracker]") {
  cv::setNumThreads(1);
  std::mt19937_64 rng(9);
  static const Lens lens;
  PadTracker tracker("DICT_4X4_50", 0);
  std::vector<double> errors;
  for (const cv::Point2d at : {cv::Point2d(320, 240), cv::Point2d(110, 90), cv::Point2d(530, 100),
                               cv::Point2d(520, 390), cv::Point2d(120, 380)}) {
    for (double width : {40.0, 90.0}) {
      Pose pose;
      pose.centre = at;
      pose.marker_px = width;
      pose.angle = 0.4;
      const Frame ideal = MakeFrame({}, &pose, {Look::Ground::kGrass, 1.0, 0.6, 2.0}, rng);
      Frame f;
      cv::remap(ideal.bgr, f.bgr, lens.map_x, lens.map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      f.centre = lens.Distort(ideal.centre);
      tracker.Reset();
      const Detection d = tracker.Track(f.bgr);
      INFO("at " << at << ", marker " << width << " px");
      REQUIRE(d.found);
      CHECK(d.method == Method::kMarker);
      errors.push_back(Error(d, f));
    }
  }
  INFO("RMS " << Rms(errors) << " px, max " << Percentile(errors, 1.0) << " px");
  CHECK(Percentile(errors, 1.0) < 1.0);
}

TEST_CASE("bad dictionaries, ids and images are rejected", "[tracker]") {
  REQUIRE_THROWS_AS(PadTracker("DICT_9X9_1", 0), std::invalid_argument);
  REQUIRE_THROWS_WITH(PadTracker("DICT_9X9_1", 0), Catch::Contains("DICT_9X9_1"));
  REQUIRE_THROWS_WITH(PadTracker("DICT_4X4_50", 50), Catch::Contains("marker id (50)"));
  REQUIRE_THROWS_AS(PadTracker("DICT_4X4_50", -1), std::invalid_argument);
  PadTracker tracker("DICT_4X4_50", 0);
  REQUIRE_THROWS_AS(tracker.Track(cv::Mat()), std::invalid_argument);
  REQUIRE_THROWS_AS(tracker.Track(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
}

// Measures accuracy by marker width, blur and method (docs/tracker.md): ./test_render "tracker accuracy"
TEST_CASE("tracker accuracy", "[.][tracker_bench]") {
  cv::setNumThreads(1);
  std::mt19937_64 rng(100);
  PadTracker tracker("DICT_4X4_50", 0);
  const Look noisy{Look::Ground::kGrass, 0.8, 0.8, 4.0};
  constexpr int kPoses = 200;
  std::printf("accuracy, 640x480, %d random poses per row (marker path; found = method kMarker)\n", kPoses);
  std::printf("%9s %9s | %6s %8s %8s | %6s %8s %8s\n", "marker px", "alt. m", "clean", "RMS px", "p95 px", "noisy",
              "RMS px", "p95 px");
  for (double altitude : {10.0, 8.0, 6.0, 4.0, 3.0, 2.0, 1.0}) {
    const double width = 395.0 * 0.8 / altitude;
    std::printf("%9.0f %9.1f |", width, altitude);
    for (const Look& look : {Look{}, noisy}) {
      std::vector<double> e;
      for (int i = 0; i < kPoses; ++i) {
        const Pose pose = RandomPose(width, rng);
        const Frame f = MakeFrame({}, &pose, look, rng);
        tracker.Reset();
        const Detection d = tracker.Track(f.bgr);
        if (d.found && d.method == Method::kMarker) e.push_back(Error(d, f));
      }
      std::printf(" %5.1f%% %8.3f %8.3f |", 100.0 * e.size() / kPoses, Rms(e), Percentile(e, 0.95));
    }
    std::printf("\n");
  }

  std::printf("accuracy, 320x240 (f = 197.5 px), 100 random poses per row, noisy\n");
  for (double altitude : {10.0, 8.0, 6.0, 4.0, 3.0, 2.0, 1.0}) {
    const double width = 197.5 * 0.8 / altitude;
    std::vector<double> e;
    for (int i = 0; i < 100; ++i) {
      const Pose pose = RandomPose(width, rng, {320, 240});
      const Frame f = MakeFrame({}, &pose, {Look::Ground::kGrass, 0.8, 0.6, 4.0}, rng, {320, 240});
      tracker.Reset();
      const Detection d = tracker.Track(f.bgr);
      if (d.found && d.method == Method::kMarker) e.push_back(Error(d, f));
    }
    std::printf("  marker %3.0f px (%4.1f m): %5.1f%% kMarker, RMS %.3f px, p95 %.3f px\n", width, altitude,
                100.0 * e.size() / 100, Rms(e), Percentile(e, 0.95));
  }

  std::printf("blur: marker path at 640x480 (noise 3), 100 random poses per row\n");
  for (double width : {16.0, 32.0, 80.0}) {
    for (double blur : {1.0, 1.5, 2.0, 3.0, 4.0}) {
      std::vector<double> e;
      int colour = 0;
      for (int i = 0; i < 100; ++i) {
        const Pose pose = RandomPose(width, rng);
        const Frame f = MakeFrame({}, &pose, {Look::Ground::kGrass, 1.0, blur, 3.0}, rng);
        tracker.Reset();
        const Detection d = tracker.Track(f.bgr);
        if (d.found && d.method == Method::kMarker) e.push_back(Error(d, f));
        colour += d.method == Method::kColour;
      }
      std::printf("  marker %3.0f px, blur %.1f px: %3zu%% kMarker (RMS %.3f px, p95 %.3f px), %3d%% kColour\n", width,
                  blur, e.size(), Rms(e), Percentile(e, 0.95), colour);
    }
  }

  std::printf("colour fallback accuracy (marker path skipped: unreadable tiny or blurred markers)\n");
  for (const auto& [width, blur] :
       {std::pair{10.0, 0.0}, std::pair{12.0, 1.0}, std::pair{24.0, 3.0}, std::pair{40.0, 3.0}, std::pair{80.0, 5.5}}) {
    std::vector<double> e;
    int colour = 0;
    for (int i = 0; i < 100; ++i) {
      const Pose pose = RandomPose(width, rng);
      const Frame f = MakeFrame({}, &pose, {Look::Ground::kGrass, 1.0, blur, 3.0}, rng);
      tracker.Reset();
      const Detection d = tracker.Track(f.bgr);
      if (d.found && d.method == Method::kColour) {
        ++colour;
        e.push_back(Error(d, f));
      }
    }
    std::printf("  marker %3.0f px, blur %.1f px: %3d%% kColour, RMS %.3f px, p95 %.3f px\n", width, blur, colour,
                Rms(e), Percentile(e, 0.95));
  }
}

// Measures time per frame (docs/tracker.md), beside OpenCV's detectMarkers with default parameters on the
// same images: ./test_render "tracker timing"
TEST_CASE("tracker timing", "[.][tracker_bench]") {
  cv::setNumThreads(1);
  using Clock = std::chrono::steady_clock;
  std::mt19937_64 rng(101);
  PadTracker tracker("DICT_4X4_50", 0);
  std::printf("time per frame (median of 200 calls over 20 frames; cv::setNumThreads(1))\n");
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const auto defaults = cv::aruco::DetectorParameters::create();
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(320, 240)}) {
    const double k = size.width / 640.0;
    struct Case {
      const char* name;
      double width;  // [px] at 640x480
      double blur;
      bool reset;
      bool pad;
    };
    for (const Case c : {Case{"whole image (Reset each frame)", 80, 0.6, true, true},
                         Case{"continuity (search region)", 80, 0.6, false, true},
                         Case{"continuity (search region)", 32, 0.6, false, true},
                         Case{"whole image (Reset each frame)", 250, 0.6, true, true},
                         Case{"continuity (search region)", 250, 0.6, false, true},
                         Case{"ring only (marker blurred), whole image", 60, 4.5, true, true},
                         Case{"no pad (whole image, then colour)", 0, 0.6, true, false}}) {
      Pose pose = RandomPose(std::max(1.0, c.width * k), rng, size);
      pose.perspective = 0.02;
      std::vector<Frame> frames;
      for (int i = 0; i < 20; ++i) {
        pose.centre += cv::Point2d(1.0, 0.5) * (i % 2 ? 1 : -1);
        frames.push_back(
            MakeFrame({}, c.pad ? &pose : nullptr, {Look::Ground::kGrass, 1.0, c.blur * k, 3.0}, rng, size));
      }
      std::vector<double> us, base_us;
      tracker.Reset();
      int found = 0, marker = 0;
      for (int i = 0; i < 200; ++i) {
        const cv::Mat& img = frames[i % frames.size()].bgr;
        if (c.reset) tracker.Reset();
        auto t0 = Clock::now();
        const Detection d = tracker.Track(img);
        us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        found += d.found;
        marker += d.method == Method::kMarker;
        // Baseline: OpenCV's detectMarkers with its default parameters on the same image.
        std::vector<std::vector<cv::Point2f>> corners;
        std::vector<int> ids;
        t0 = Clock::now();
        cv::aruco::detectMarkers(img, dict, corners, ids, defaults);
        base_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      }
      std::printf(
          "  %dx%d marker %3.0f px, %-40s %6.2f ms (p95 %5.2f), default detectMarkers %5.2f ms, found %3d/200 "
          "(marker %3d)\n",
          size.width, size.height, c.width * k, c.name, Percentile(us, 0.5) / 1000, Percentile(us, 0.95) / 1000,
          Percentile(base_us, 0.5) / 1000, found, marker);
    }
  }
}

}  // namespace alight::render
