// Renderer tests (with render/renderer.cc): a headless context, deterministic frames, and the
// drawn pad where engine::CameraModel projects it (distortion included), without any tracker.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <GL/gl.h>
#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/appearance.h"
#include "engine/camera.h"
#include "render/egl_context.h"
#include "render/renderer.h"
#include "render/tracker.h"
#include "tests/render/render_fixtures.h"

using alight::engine::CameraModel;
using alight::engine::CameraSpec;
using alight::engine::CarrierSpec;
using alight::render::Appearance;
using alight::render::EglContext;
using alight::render::Renderer;
using alight::render::RenderScene;
using alight::testing::FoldingCamera;

namespace {

// One context for the whole executable, created with no X display.
EglContext& Context() {
  [[maybe_unused]] static const bool headless = [] {
    unsetenv("DISPLAY");
    unsetenv("ALIGHT_EGL_PLATFORM");
    return true;
  }();
  static EglContext context;
  return context;
}

CameraSpec Camera(int w, int h, bool distort) {
  CameraSpec c;
  c.width = w;
  c.height = h;
  c.fx = 0.75 * w;
  c.fy = 0.75 * w;
  c.cx = (w - 1) / 2.0 + 0.013 * w;  // off-centre on purpose
  c.cy = (h - 1) / 2.0 - 0.009 * h;
  if (distort) c.distortion = {-0.1, 0.02, 0.0008, -0.0005, 0.0};
  return c;
}

// A pad mat on grass with the camera h above it, the pad at deck_W with yaw psi.
RenderScene PadScene(const Eigen::Vector3d& camera_W, double yaw, const Eigen::Vector3d& deck_W, double psi) {
  RenderScene s;
  s.camera_W = camera_W;
  s.yaw = yaw;
  s.carrier = CarrierSpec::Kind::kPad;
  s.deck_W = deck_W;
  s.q_WC = Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()));
  s.deck_size = {2.0, 2.0};
  s.deck_thickness = 0.02;
  return s;
}

// The pad's outer square in W, n points per side, counter-clockwise in deck axes.
std::vector<Eigen::Vector3d> PadOutline(const RenderScene& s, int n) {
  std::vector<Eigen::Vector3d> out;
  const double h = s.pad.size / 2;
  const Eigen::Vector2d corners[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p = corners[k] + (corners[(k + 1) % 4] - corners[k]) * (double(i) / n) + s.pad.offset;
      out.push_back(s.deck_W + s.q_WC * Eigen::Vector3d(p.x(), p.y(), 0.0));
    }
  return out;
}

Eigen::Vector3d PadCentre(const RenderScene& s) {
  return s.deck_W + s.q_WC * Eigen::Vector3d(s.pad.offset.x(), s.pad.offset.y(), 0.0);
}

// Orange or white pixels (the pad's ring and field), the largest blob, holes (the marker) filled.
cv::Mat PadMask(const cv::Mat& bgr, std::vector<cv::Point>* contour_out) {
  cv::Mat hsv, orange, white;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(4, 120, 80), cv::Scalar(24, 255, 255), orange);
  cv::inRange(hsv, cv::Scalar(0, 0, 170), cv::Scalar(180, 50, 255), white);
  cv::Mat mask = orange | white;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::Mat filled = cv::Mat::zeros(bgr.size(), CV_8U);
  if (contours.empty()) return filled;
  size_t best = 0;
  for (size_t i = 1; i < contours.size(); ++i)
    if (cv::contourArea(contours[i]) > cv::contourArea(contours[best])) best = i;
  cv::drawContours(filled, contours, int(best), cv::Scalar(255), cv::FILLED);
  if (contour_out) *contour_out = contours[best];
  return filled;
}

// The pad's centroid with its edge pixels weighted by coverage: 1 inside the blob (eroded), and in a
// band around its edge the red channel's share between the mat's (54) and the orange ring's (245), as
// lit by the default Appearance (the pad lies on the dark mat).
Eigen::Vector2d SoftCentroid(const cv::Mat& bgr, const cv::Mat& mask) {
  cv::Mat inner, outer;
  cv::erode(mask, inner, cv::Mat(), cv::Point(-1, -1), 2);
  cv::dilate(mask, outer, cv::Mat(), cv::Point(-1, -1), 2);
  double m0 = 0, mx = 0, my = 0;
  for (int v = 0; v < bgr.rows; ++v)
    for (int u = 0; u < bgr.cols; ++u) {
      if (!outer.at<uchar>(v, u)) continue;
      const double w =
          inner.at<uchar>(v, u) ? 1.0 : std::clamp((bgr.at<cv::Vec3b>(v, u)[2] - 54.0) / (245.0 - 54.0), 0.0, 1.0);
      m0 += w;
      mx += w * u;
      my += w * v;
    }
  return {mx / m0, my / m0};
}

struct PadCheck {
  double centroid_error = 0;  // [px] soft centroid vs the model-projected outline's centroid
  double centre_error = 0;    // [px] soft centroid vs CameraModel::Project(pad centre)
  double area_ratio = 0;      // mask area / model outline area
  double corner_error = 0;    // [px] worst distance of a projected corner to the blob outline
};

// Renders s and compares the pad blob with the camera model's projection; false if the pad is not
// fully and comfortably inside the image (nothing compared).
bool CheckPad(Renderer& r, const CameraModel& model, const RenderScene& s, PadCheck* out) {
  std::vector<cv::Point2f> outline;
  for (const auto& p : PadOutline(s, 64)) {
    Eigen::Vector2d px;
    if (!model.Project(p, s.camera_W, s.yaw, &px)) return false;
    if (px.x() < 4 || px.y() < 4 || px.x() > model.spec().width - 5 || px.y() > model.spec().height - 5) return false;
    outline.emplace_back(float(px.x()), float(px.y()));
  }
  Eigen::Vector2d centre;
  REQUIRE(model.Project(PadCentre(s), s.camera_W, s.yaw, &centre));
  const cv::Moments mo = cv::moments(outline);
  const Eigen::Vector2d outline_centroid(mo.m10 / mo.m00, mo.m01 / mo.m00);

  const cv::Mat img = r.Render(s);
  std::vector<cv::Point> contour;
  const cv::Mat mask = PadMask(img, &contour);
  const cv::Moments mi = cv::moments(mask, true);
  REQUIRE(mi.m00 > 0);
  const Eigen::Vector2d soft_centroid = SoftCentroid(img, mask);
  out->centroid_error = (soft_centroid - outline_centroid).norm();
  out->centre_error = (soft_centroid - centre).norm();
  out->area_ratio = mi.m00 / std::abs(mo.m00);
  out->corner_error = 0;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2f c = outline[size_t(k) * 64];
    double best = 1e9;
    for (const cv::Point& p : contour) best = std::min(best, double(std::hypot(p.x - c.x, p.y - c.y)));
    out->corner_error = std::max(out->corner_error, best);
  }
  return true;
}

// Random poses with the pad in view: camera 2.5 to 12 m up, any heading, the pad anywhere.
std::vector<RenderScene> RandomPadScenes(int count, std::uint64_t seed, const CameraModel& model) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), height(2.5, 12.0);
  std::vector<RenderScene> out;
  while (int(out.size()) < count) {
    const double h = height(rng);
    RenderScene s =
        PadScene({u(rng) * 0.4 * h, u(rng) * 0.3 * h, h + 0.02}, M_PI * u(rng), {0.0, 0.0, 0.02}, M_PI * u(rng));
    s.pad.offset = {0.3 * u(rng), 0.3 * u(rng)};
    bool inside = true;
    for (const auto& p : PadOutline(s, 4)) {
      Eigen::Vector2d px;
      inside = inside && model.Project(p, s.camera_W, s.yaw, &px) && px.x() > 6 && px.y() > 6 &&
               px.x() < model.spec().width - 7 && px.y() < model.spec().height - 7;
    }
    if (inside) out.push_back(s);
  }
  return out;
}

// CPU time of the whole process (all threads, llvmpipe's included) [s].
double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

cv::Scalar MeanBgr(const cv::Mat& img) { return cv::mean(img); }

}  // namespace

TEST_CASE("the EGL context is headless and reports what it got", "[render]") {
  EglContext& context = Context();
  CHECK((context.platform() == "device" || context.platform() == "surfaceless"));
  const std::string info = context.Info();
  CHECK_THAT(info, Catch::Contains("GL_RENDERER: "));
  CHECK_THAT(info, Catch::Contains("GL_VERSION: "));
  CHECK_THAT(info, Catch::Contains("EGL_VERSION: "));
  REQUIRE_NOTHROW(alight::render::CheckGl("clean"));
  glEnable(0x1234);  // not a capability: GL_INVALID_ENUM
  REQUIRE_THROWS_WITH(alight::render::CheckGl("glEnable"), Catch::Contains("glEnable: GL error 0x0500"));
  REQUIRE_NOTHROW(alight::render::CheckGl("cleared"));
}

TEST_CASE("ALIGHT_EGL_PLATFORM forces a platform", "[render]") {
  Context();
  setenv("ALIGHT_EGL_PLATFORM", "surfaceless", 1);
  {
    EglContext forced;
    CHECK(forced.platform() == "surfaceless");
  }
  setenv("ALIGHT_EGL_PLATFORM", "device", 1);  // software devices allowed: Mesa offers one even on CPUs
  try {
    EglContext forced;
    CHECK(forced.platform() == "device");
  } catch (const std::runtime_error& e) {
    WARN("no EGL device platform here: " << e.what());
  }
  setenv("ALIGHT_EGL_PLATFORM", "bogus", 1);
  REQUIRE_THROWS_WITH(EglContext(), Catch::Contains("ALIGHT_EGL_PLATFORM (bogus)"));
  unsetenv("ALIGHT_EGL_PLATFORM");
  // The shared context still works after another one on the same display came and went.
  Renderer r(&Context(), Camera(64, 48, false), Appearance{});
  CHECK(r.Render(PadScene({0, 0, 5}, 0, {0, 0, 0.02}, 0)).size() == cv::Size(64, 48));
}

TEST_CASE("the same scene renders to the same image", "[render]") {
  Appearance a;
  a.image_noise = 3.0;
  a.blur = 0.8;
  a.haze = 0.3;
  a.glare = 0.3;
  a.seed = 7;
  Renderer r(&Context(), Camera(320, 240, true), a);
  const RenderScene s1 = PadScene({0.3, -0.2, 6.0}, 0.4, {0, 0, 0.02}, 0.2);
  const RenderScene s2 = PadScene({1.3, 0.8, 4.0}, -1.0, {0.5, 0, 0.02}, 0.7);
  const cv::Mat a1 = r.Render(s1);
  const cv::Mat b = r.Render(s2);
  const cv::Mat a2 = r.Render(s1);
  REQUIRE(a1.type() == CV_8UC3);
  REQUIRE(a1.size() == cv::Size(320, 240));
  CHECK(cv::norm(a1, a2, cv::NORM_INF) == 0);
  CHECK(cv::norm(a1, b, cv::NORM_L1) > 0);
  // Frames we still hold are ours: rendering again does not overwrite them.
  CHECK(a1.data != a2.data);
  // Another renderer with the same settings draws the same.
  Renderer r2(&Context(), Camera(320, 240, true), a);
  CHECK(cv::norm(a1, r2.Render(s1), cv::NORM_INF) == 0);
}

TEST_CASE("a part of the frame is drawn exactly as the whole frame draws it", "[render]") {
  Appearance a;
  a.image_noise = 3.0;
  a.blur = 1.1;
  a.haze = 0.3;
  a.glare = 0.3;
  a.seed = 3;
  for (const bool distort : {false, true}) {
    Renderer whole(&Context(), Camera(320, 240, distort), a), part(&Context(), Camera(320, 240, distort), a);
    const RenderScene s = PadScene({0.3, -0.2, 5.0}, 0.4, {0, 0, 0.02}, 0.2);
    const RenderScene other = PadScene({-1.1, 0.7, 3.0}, -0.9, {0.4, 0, 0.02}, 1.0);
    const cv::Mat full = whole.Render(s).clone();
    // Inside, at each border and corner, across the whole frame, reaching past it, a single pixel.
    for (const cv::Rect& r :
         {cv::Rect(100, 70, 90, 60), cv::Rect(0, 0, 40, 30), cv::Rect(250, 200, 70, 40), cv::Rect(0, 100, 320, 20),
          cv::Rect(-20, -10, 400, 300), cv::Rect(300, 10, 80, 50), cv::Rect(161, 121, 1, 1)}) {
      INFO("distortion " << distort << ", region " << r);
      const cv::Rect in = r & cv::Rect(0, 0, 320, 240);
      part.Render(other);  // every buffer holds another frame: nothing of s is left to reuse
      const cv::Mat got = part.Render(s, r);
      REQUIRE(got.size() == full.size());
      CHECK(cv::norm(got(in), full(in), cv::NORM_INF) == 0);
    }
    CHECK_NOTHROW(part.Render(s, cv::Rect(400, 300, 10, 10)));  // wholly outside: nothing to draw
  }
}

TEST_CASE("beyond a distortion's fold the image is black, and a part is drawn as the whole", "[render]") {
  // The folding camera of tests/engine/test_camera.cc: its polynomial folds at 1.2025 (normalised), 111 px
  // from the centre of a 320x240 image whose corners are 200 px out.
  const CameraSpec spec = FoldingCamera();
  const CameraModel model(spec);
  const double rd_px = model.DistortedFoldRadius() * spec.fx;
  Renderer whole(&Context(), spec, Appearance{}), part(&Context(), spec, Appearance{});
  const RenderScene s = PadScene({0.2, -0.1, 6.0}, 0.3, {0, 0, 0.02}, 0.2);
  const cv::Mat full = whole.Render(s).clone();
  // Grass alone (the pad's black cells are black too): every pixel inside the fold lit, none beyond.
  const cv::Mat grass = whole.Render(PadScene({0.2, -0.1, 6.0}, 0.3, {80, 80, 0.02}, 0.2)).clone();
  int black_out = 0, lit_in = 0, out = 0, in = 0;
  for (int v = 0; v < spec.height; ++v)
    for (int u = 0; u < spec.width; ++u) {
      const double r = std::hypot(u - spec.cx, v - spec.cy);
      const bool dark = grass.at<cv::Vec3b>(v, u) == cv::Vec3b(0, 0, 0);
      if (r > rd_px + 1.5) ++out, black_out += dark;
      if (r < rd_px - 1.5) ++in, lit_in += !dark;
    }
  INFO("fold at " << rd_px << " px: " << black_out << " of " << out << " pixels beyond it black, " << lit_in << " of "
                  << in << " inside it lit");
  CHECK(out > 20000);
  CHECK(black_out == out);
  CHECK(lit_in == in);
  // The pad inside the fold is where the model projects it.
  PadCheck c;
  REQUIRE(CheckPad(whole, model, s, &c));
  CHECK(c.centroid_error < 0.05);
  for (const cv::Rect& r : {cv::Rect(0, 0, 60, 50), cv::Rect(120, 90, 80, 60), cv::Rect(250, 100, 70, 40)}) {
    INFO("region " << r);
    const cv::Mat got = part.Render(s, r);
    CHECK(cv::norm(got(r), full(r), cv::NORM_INF) == 0);
  }
}

TEST_CASE("the tracker takes a distortion's fold for a border: a ring it cuts is refused", "[render][tracker]") {
  const CameraSpec spec = FoldingCamera();
  Renderer renderer(&Context(), spec, Appearance{});
  // A 1.5 m pad 4 m below with a marker too small to read (2.8 px): the ring alone (38 px a side).
  auto scene = [](double r) {  // the pad centre at undistorted radius r along the image's x axis
    RenderScene s = PadScene({0.0, 0.0, 4.02}, 0.0, {0.0, -4.0 * r, 0.02}, 0.0);
    s.pad.size = 1.5;
    s.pad.markers = {alight::engine::MarkerSpec{0, 0.12, Eigen::Vector2d::Zero()}};
    return s;
  };
  // Well inside the fold (r = 0.5: 43 px out) the ring is found; across it (r = 2: the fold is at 2.04,
  // the pad's outer half past it, black) it is refused, as one the image's edge cuts. (The tracker
  // reads in the rectified view, where the fold's circle is a border: Rectifier::Inside is the rule
  // for a ring the circle cuts whose visible part still looks whole.)
  for (const double r : {0.5, 2.0}) {
    const RenderScene s = scene(r);
    alight::render::PadTracker tracker(s.pad, spec);
    const cv::Mat image = renderer.Render(s).clone();
    const alight::render::Detection d = tracker.Track(image);
    INFO("pad at r = " << r << ": found " << d.found << " at " << d.center_px.transpose());
    CHECK(d.found == (r < 1.5));
    if (d.found) CHECK(d.method == alight::render::Detection::Method::kColour);
  }
}

TEST_CASE("the pad is drawn where the camera model projects it", "[render]") {
  for (bool distort : {false, true}) {
    DYNAMIC_SECTION((distort ? "with distortion" : "pinhole")) {
      const CameraSpec spec = Camera(640, 480, distort);
      const CameraModel model(spec);
      Renderer r(&Context(), spec, Appearance{});
      double worst_centroid = 0, worst_centre = 0, worst_corner = 0;
      int checked = 0;
      for (const RenderScene& s : RandomPadScenes(24, distort ? 11 : 12, model)) {
        PadCheck c;
        if (!CheckPad(r, model, s, &c)) continue;
        ++checked;
        CAPTURE(s.camera_W.transpose(), s.yaw, c.centroid_error, c.centre_error, c.area_ratio, c.corner_error);
        // The pad's centroid against the centroid of its outline as the model projects it (the
        // renderer's own error: 0.004 px worst without distortion, 0.016 px with, in 200 poses).
        CHECK(c.centroid_error < 0.05);
        // Against Project(pad centre): with distortion the centroid of the curved image of a square is
        // not the image of its centre (they are up to ~1.6 px apart near the corners at k1 = -0.1).
        CHECK(c.centre_error < (distort ? 2.0 : 0.05));
        // The thresholded blob (pixels more than ~20 % orange count): area and corners.
        CHECK(c.area_ratio == Approx(1.0).margin(0.06));
        CHECK(c.corner_error < 2.0);
        worst_centroid = std::max(worst_centroid, c.centroid_error);
        worst_centre = std::max(worst_centre, c.centre_error);
        worst_corner = std::max(worst_corner, c.corner_error);
      }
      CHECK(checked == 24);
    }
  }
}

TEST_CASE("ground variants and carriers render", "[render]") {
  const CameraSpec spec = Camera(320, 240, true);
  struct Case {
    Appearance::Ground ground;
    CarrierSpec::Kind carrier;
    double deck_height;
  };
  for (const Case& c : {Case{Appearance::Ground::kGrass, CarrierSpec::Kind::kPad, 0.02},
                        Case{Appearance::Ground::kAsphalt, CarrierSpec::Kind::kTruck, 1.4},
                        Case{Appearance::Ground::kWater, CarrierSpec::Kind::kBoat, 2.0}}) {
    Appearance a;
    a.ground = c.ground;
    a.haze = 0.2;
    Renderer r(&Context(), spec, a);
    // Ground only (the carrier far away): no holes from the distortion, the expected colour.
    RenderScene far = PadScene({0, 0, 8.0}, 0.3, {400, 400, c.deck_height}, 0);
    far.carrier = c.carrier;
    const cv::Mat ground = r.Render(far).clone();
    std::vector<cv::Mat> ch;
    cv::split(ground, ch);
    cv::Mat any = ch[0] | ch[1] | ch[2];
    CHECK(cv::countNonZero(any) == ground.rows * ground.cols);
    const cv::Scalar m = MeanBgr(ground);  // B, G, R
    if (c.ground == Appearance::Ground::kGrass) CHECK((m[1] > m[2] && m[1] > m[0]));
    if (c.ground == Appearance::Ground::kAsphalt) CHECK(std::abs(m[2] - m[1]) < 12);
    if (c.ground == Appearance::Ground::kWater) CHECK((m[0] > m[1] && m[0] > m[2]));
    // The carrier in view: it changes the image, and the pad's orange is there.
    RenderScene near = PadScene({0.5, 0.2, c.deck_height + 8.0}, 0.3, {0, 0, c.deck_height}, 0.4);
    near.carrier = c.carrier;
    near.deck_size = c.carrier == CarrierSpec::Kind::kPad ? Eigen::Vector2d(2, 2) : Eigen::Vector2d(4, 2.4);
    near.deck_thickness = c.carrier == CarrierSpec::Kind::kPad ? 0.02 : 0.15;
    const cv::Mat img = r.Render(near);
    CHECK(cv::norm(img, ground, cv::NORM_L1) > 0);
    std::vector<cv::Point> contour;
    CHECK(cv::countNonZero(PadMask(img, &contour)) > 100);
  }
}

TEST_CASE("a boat's deck in a wave's trough stays above the drawn sea", "[render]") {
  // The sea is a flat plane at z = 0 while the boat heaves and rolls with the waves: in sea state 5 its
  // deck top fell to -0.4 m, and the flat sea cut the deck and the pad off for 1.4 s of an episode.
  const CameraSpec spec = Camera(320, 240, true);
  Appearance a;
  a.ground = Appearance::Ground::kWater;
  Renderer r(&Context(), spec, a);
  auto boat = [](double deck_z) {  // the camera 5 m above the deck, the deck rolled 9 degrees
    RenderScene s = PadScene({0.3, 0.2, deck_z + 5.0}, 0.3, {0, 0, deck_z}, 0.4);
    s.carrier = CarrierSpec::Kind::kBoat;
    s.q_WC = s.q_WC * Eigen::Quaterniond(Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitX()));
    s.deck_size = {4.0, 2.4};
    s.deck_thickness = 0.15;
    return s;
  };
  const double riding = cv::countNonZero(PadMask(r.Render(boat(2.0)), nullptr));
  REQUIRE(riding > 100);
  for (double z : {0.1, -0.4, -1.5}) {
    CAPTURE(z);
    CHECK(cv::countNonZero(PadMask(r.Render(boat(z)), nullptr)) == Approx(riding).epsilon(0.02));
  }
}

TEST_CASE("a pad half out of the frame and a camera right above it render", "[render]") {
  const CameraSpec spec = Camera(320, 240, true);
  const CameraModel model(spec);
  Renderer r(&Context(), spec, Appearance{});
  // Yaw 0: image right is -Y_W. Put the pad centre on the image's right edge.
  const double h = 5.0;
  const double edge_y = -(spec.width - 1 - spec.cx) / spec.fx * h;  // pinhole; distortion moves it a bit
  RenderScene s = PadScene({0, -edge_y, h + 0.02}, 0.0, {0, 0, 0.02}, 0.0);
  const cv::Mat img = r.Render(s);
  std::vector<cv::Point> contour;
  const cv::Mat mask = PadMask(img, &contour);
  const cv::Rect box = cv::boundingRect(mask);
  CHECK(box.area() > 0);
  CHECK(box.x + box.width == spec.width);  // cut by the right edge
  // A camera 10 cm above the pad: all pad.
  const cv::Mat close = r.Render(PadScene({0.1, 0.1, 0.12}, 0.5, {0, 0, 0.02}, 0.0));
  CHECK(close.size() == cv::Size(spec.width, spec.height));
  // A pad spec the renderer cannot draw is refused with the field named.
  RenderScene bad = s;
  bad.pad.dictionary = "DICT_9X9_1";
  REQUIRE_THROWS_WITH(r.Render(bad), Catch::Contains("pad.marker.dictionary (DICT_9X9_1)"));
  bad = s;
  bad.pad.markers[0].size = 1.5;
  REQUIRE_THROWS_WITH(r.Render(bad), Catch::Contains("pad.marker.size (1.5)"));
  CameraSpec no_focal = spec;
  no_focal.fx = 0;
  REQUIRE_THROWS_WITH(Renderer(&Context(), no_focal, Appearance{}), Catch::Contains("camera.fx (0"));
}

TEST_CASE("ClearAndRead returns a uniform frame of the camera's size", "[render]") {
  Renderer r(&Context(), Camera(320, 240, true), Appearance{});
  const cv::Mat frame = r.Render(PadScene({0, 0, 4}, 0, {0, 0, 0.02}, 0)).clone();
  const cv::Mat held = r.Render(PadScene({0, 0, 4}, 0, {0, 0, 0.02}, 0));
  const cv::Mat empty = r.ClearAndRead();
  REQUIRE(empty.size() == cv::Size(320, 240));
  REQUIRE(empty.type() == CV_8UC3);
  cv::Mat first_pixel(empty.size(), CV_8UC3, cv::Scalar(empty.at<cv::Vec3b>(0, 0)));
  CHECK(cv::norm(empty, first_pixel, cv::NORM_INF) == 0);
  CHECK(cv::norm(held, frame, cv::NORM_INF) == 0);  // the held frame was not overwritten
}

// The oracle reads the pad white's grey level (engine::WhiteLevel) for the tracker error model's
// depth bias: it must be what the renderer draws, light, sun, tilt, haze and glare included.
TEST_CASE("engine::WhiteLevel is the grey the renderer gives the pad's white", "[render]") {
  struct Look {
    double light, haze, glare, roll_deg, height;
    Eigen::Vector3d sun;
  };
  const CameraSpec camera = Camera(640, 480, false);
  const CameraModel model(camera);
  int compared = 0;
  for (const Look& look : {Look{0.8, 0, 0, 0, 2, {0.3, 0.2, 1.0}}, Look{0.6, 0, 0, 0, 2, {1.0, 0.0, 0.5}},
                           Look{0.9, 0, 0, 15, 2, {0.3, 0.2, 1.0}}, Look{0.8, 1.0, 0, 0, 8, {0.3, 0.2, 1.0}},
                           Look{0.7, 0, 0.5, 0, 2, {0.3, 0.2, 1.0}}, Look{0.9, 0, 0.6, 0, 2, {-0.2, 0.35, 1.0}},
                           Look{0.9, 0, 0.15, 0, 2, {0.3, 0.2, 1.0}}}) {
    Appearance a;
    a.light_intensity = look.light;
    a.sun_direction_W = look.sun;
    a.haze = look.haze;
    a.glare = look.glare;
    alight::engine::AppearanceSpec spec;
    spec.light = look.light;
    spec.sun_direction = look.sun;
    spec.haze = look.haze;
    spec.glare = look.glare;
    Renderer r(&Context(), camera, a);
    // Raised off the ground, so that the tilted pad stays above it.
    RenderScene s = PadScene({0.3, -0.2, 0.5 + look.height}, 0.4, {0, 0, 0.5}, 0.2);
    s.q_WC = s.q_WC * Eigen::AngleAxisd(look.roll_deg * M_PI / 180, Eigen::Vector3d::UnitX());
    if (look.height > 4) {  // a pad as large for the far camera: its white band some 7 px wide
      s.pad.size = 3.0;
      s.pad.markers[0].size = 2.4;
      s.deck_size = {3.0, 3.0};
    }
    cv::Mat grey;
    cv::cvtColor(r.Render(s), grey, cv::COLOR_BGR2GRAY);
    // The middle of the white band between the marker and the orange ring, on each side.
    const double mid = (s.pad.LargestMarker() / 2 + (s.pad.size / 2 - s.pad.RingWidth())) / 2;
    const Eigen::Vector3d normal_W = s.q_WC * Eigen::Vector3d::UnitZ();
    for (const Eigen::Vector2d& p :
         {Eigen::Vector2d(mid, 0), Eigen::Vector2d(-mid, 0), Eigen::Vector2d(0, mid), Eigen::Vector2d(0, -mid)}) {
      const Eigen::Vector3d p_W = s.deck_W + s.q_WC * Eigen::Vector3d(p.x(), p.y(), 0.0);
      Eigen::Vector2d px;
      REQUIRE(model.Project(p_W, s.camera_W, s.yaw, &px));
      const int drawn = grey.at<uchar>(int(std::lround(px.y())), int(std::lround(px.x())));
      const double white = alight::engine::WhiteLevel(camera, spec, normal_W, p_W, s.camera_W, s.yaw);
      INFO("light " << look.light << " haze " << look.haze << " glare " << look.glare << " roll " << look.roll_deg
                    << " at (" << p.transpose() << "): drawn " << drawn << ", WhiteLevel " << white);
      CHECK(std::abs(drawn - std::min(255.0, 255.0 * white)) <= 2.0);
      ++compared;
    }
  }
  CHECK(compared == 28);
}

// Example frames for a look: `ALIGHT_RENDER_DUMP=/tmp/frames test_render "[render_dump]"`.
TEST_CASE("renderer example frames", "[.][render_dump]") {
  const char* dir = std::getenv("ALIGHT_RENDER_DUMP");
  if (dir == nullptr) return;
  struct Shot {
    const char* name;
    Appearance::Ground ground;
    CarrierSpec::Kind carrier;
    double deck_height, camera_height;
    bool effects;
  };
  for (const Shot& shot :
       {Shot{"grass_pad_10m", Appearance::Ground::kGrass, CarrierSpec::Kind::kPad, 0.02, 10, false},
        Shot{"grass_pad_3m_effects", Appearance::Ground::kGrass, CarrierSpec::Kind::kPad, 0.02, 3, true},
        Shot{"asphalt_truck_12m", Appearance::Ground::kAsphalt, CarrierSpec::Kind::kTruck, 1.4, 12, false},
        Shot{"water_boat_15m_effects", Appearance::Ground::kWater, CarrierSpec::Kind::kBoat, 2.0, 15, true},
        Shot{"water_boat_30m", Appearance::Ground::kWater, CarrierSpec::Kind::kBoat, 2.0, 30, false}}) {
    Appearance a;
    a.ground = shot.ground;
    if (shot.effects) {
      a.haze = 0.4;
      a.glare = 0.4;
      a.blur = 0.8;
      a.image_noise = 4.0;
      a.light_intensity = 0.8;
    }
    Renderer r(&Context(), Camera(640, 480, true), a);
    RenderScene s = PadScene({0.8, 0.5, shot.deck_height + shot.camera_height}, 0.3, {0, 0, shot.deck_height}, 0.5);
    s.carrier = shot.carrier;
    if (shot.carrier == CarrierSpec::Kind::kTruck) s.deck_size = {5.0, 2.4};
    if (shot.carrier == CarrierSpec::Kind::kBoat) s.deck_size = {8.0, 5.0};
    s.deck_thickness = shot.carrier == CarrierSpec::Kind::kPad ? 0.02 : 0.15;
    cv::imwrite(std::string(dir) + "/" + shot.name + ".png", r.Render(s));
  }
}

// Frames per second and the projection error over many poses: `test_render "[render_bench]"`.
TEST_CASE("renderer benchmark", "[.][render_bench]") {
  cv::setNumThreads(1);
  using Clock = std::chrono::steady_clock;
  std::printf("%s", Context().Info().c_str());
  for (auto [w, h] : {std::pair{320, 240}, std::pair{640, 480}}) {
    for (bool distort : {false, true}) {
      for (bool effects : {false, true}) {
        Appearance a;
        if (effects) {
          a.haze = 0.3;
          a.glare = 0.3;
          a.blur = 0.8;
          a.image_noise = 3.0;
        }
        const CameraSpec spec = Camera(w, h, distort);
        const auto t_build = Clock::now();
        Renderer r(&Context(), spec, a);
        const double build_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_build).count();
        // Best of 3 rounds of 200 frames (the machine is shared); img.release() so each frame reuses the
        // renderer's buffer.
        const int n = 200;
        cv::Mat img;
        for (int i = 0; i < 10; ++i) img = r.Render(PadScene({0.01 * i, 0, 6}, 0.01 * i, {0, 0, 0.02}, 0));
        double render_s = 1e9, render_cpu = 1e9, clear_s = 1e9;
        for (int round = 0; round < 3; ++round) {
          auto t0 = Clock::now();
          const double c0 = CpuSeconds();
          for (int i = 0; i < n; ++i) {
            img.release();
            img = r.Render(PadScene({0.01 * i, 0.005 * i, 6 - 0.01 * i}, 0.01 * i, {0, 0, 0.02}, 0));
          }
          render_s = std::min(render_s, std::chrono::duration<double>(Clock::now() - t0).count());
          render_cpu = std::min(render_cpu, CpuSeconds() - c0);
          t0 = Clock::now();
          for (int i = 0; i < n; ++i) {
            img.release();
            img = r.ClearAndRead();
          }
          clear_s = std::min(clear_s, std::chrono::duration<double>(Clock::now() - t0).count());
        }
        std::printf(
            "%dx%d distortion %-3s effects %-3s: Render %5.0f fps (%.2f ms, CPU %.2f ms), ClearAndRead %5.0f fps "
            "(%.2f ms), construction %.0f ms\n",
            w, h, distort ? "on" : "off", effects ? "on" : "off", n / render_s, 1e3 * render_s / n,
            1e3 * render_cpu / n, n / clear_s, 1e3 * clear_s / n, build_ms);
      }
    }
  }
  // Projection consistency over many poses.
  for (bool distort : {false, true}) {
    const CameraSpec spec = Camera(640, 480, distort);
    const CameraModel model(spec);
    Renderer r(&Context(), spec, Appearance{});
    double worst_centroid = 0, worst_centre = 0, worst_corner = 0, sum_centroid = 0, worst_area = 0;
    int n = 0;
    for (const RenderScene& s : RandomPadScenes(200, 99, model)) {
      PadCheck c;
      if (!CheckPad(r, model, s, &c)) continue;
      ++n;
      worst_centroid = std::max(worst_centroid, c.centroid_error);
      worst_centre = std::max(worst_centre, c.centre_error);
      worst_corner = std::max(worst_corner, c.corner_error);
      worst_area = std::max(worst_area, std::abs(c.area_ratio - 1));
      sum_centroid += c.centroid_error;
    }
    std::printf(
        "640x480 distortion %-3s, %d poses: centroid vs projected outline mean %.3f max %.3f px; vs "
        "Project(centre) max %.3f px; corners max %.2f px; area max %.2f%%\n",
        distort ? "on" : "off", n, sum_centroid / n, worst_centroid, worst_centre, worst_corner, 100 * worst_area);
  }
}

// Rendered evaluation runs one EGL context per thread, made and dropped as threads come and go; the
// display is shared, and its last user terminates it (render/egl_context.cc: initialised and counted
// under one lock). Also run by the sanitizer build (scripts/test --sanitize).
TEST_CASE("contexts made and dropped on several threads at once render what one thread renders", "[render][threads]") {
  Appearance a;
  a.image_noise = 2.0;
  a.haze = 0.2;
  a.seed = 3;
  const CameraSpec camera = Camera(160, 120, true);
  const RenderScene scene = PadScene({0.3, -0.2, 5.0}, 0.4, {0, 0, 0.02}, 0.2);
  cv::Mat reference;
  // The reference on a thread of its own: its context is the display's only user, so dropping it
  // terminates the display, and the threads below initialise it again, racing each other.
  std::thread([&] {
    EglContext context;
    Renderer r(&context, camera, a);
    reference = r.Render(scene).clone();
  }).join();
  REQUIRE(!reference.empty());

  constexpr int kThreads = 4, kRounds = 3, kFrames = 2;
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::string> errors(kThreads);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] {
      try {
        for (int round = 0; round < kRounds; ++round) {
          EglContext context;  // declared first: the renderer's GL objects go before their context
          Renderer r(&context, camera, a);
          for (int f = 0; f < kFrames; ++f) mismatches[t] += cv::norm(reference, r.Render(scene), cv::NORM_INF) != 0;
        }
      } catch (const std::exception& e) {
        errors[t] = e.what();
      }
    });
  for (auto& th : pool) th.join();
  for (int t = 0; t < kThreads; ++t) {
    INFO("thread " << t);
    CHECK(errors[t].empty());
    CHECK(mismatches[t] == 0);
  }
}
