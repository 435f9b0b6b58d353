// The tracker error model's fit (alight tracker fit) against a known synthetic law.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "engine/appearance.h"
#include "render/tracker_model.h"

using namespace alight;

TEST_CASE("the error model's fit recovers a known synthetic error law", "[render][tracker_model]") {
  // sigma^2 = 0.2^2 + (0.6 x 12/side)^2 + (0.3 tan view)^2; misses 20 %, 5 %, 1 %, 0 % by side bin (the default edges).
  // The depth: the side read 0.05 px short plus 1.5 px per unit clip share of the white, 0.35 px scatter.
  const double base = 0.2, size = 0.6, angle = 0.3, depth = 0.35, depth_bias = 0.05, depth_clip = 1.5;
  const std::array<double, 4> miss = {0.2, 0.05, 0.01, 0.0};
  const std::array<double, 4> edges = engine::TrackerErrorModel{}.miss_side_px;  // the fit's bins
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  std::vector<render::TrackerSample> samples;
  for (int i = 0; i < 200000; ++i) {
    render::TrackerSample s;
    s.side_px = 12.0 * std::pow(20.0, u(rng));  // 12 to 240 px
    s.tan_view = std::tan(0.7 * u(rng));
    s.oracle_kind = engine::FixKind::kMarker;
    int bin = 0;
    for (int k = 0; k < 4; ++k)
      if (s.side_px >= edges[k]) bin = k;
    s.tracked_kind = u(rng) >= miss[bin] ? engine::FixKind::kMarker : engine::FixKind::kNone;
    const double sigma =
        std::sqrt(base * base + std::pow(size * 12.0 / s.side_px, 2) + std::pow(angle * s.tan_view, 2));
    if (s.tracked_marker()) {
      s.error_px = {sigma * n(rng), sigma * n(rng)};
      // The depth from the apparent size at 1-12 m, under a white of grey level 0.5 to 1.6.
      s.depth_m = 1.0 + 11.0 * u(rng);
      s.white = 0.5 + 1.1 * u(rng);
      const double side_error = depth_bias + depth_clip * engine::ClipShare(s.white) + depth * n(rng);
      s.pose_error_m = Eigen::Vector3d(0.0, 0.0, s.depth_m * side_error / s.side_px);
    }
    samples.push_back(s);
  }
  // Frames the rule did not count readable take no part.
  for (int i = 0; i < 1000; ++i) samples.push_back(render::TrackerSample{});
  const render::TrackerFit fit = render::FitTrackerError(samples);
  CHECK(fit.frames == 201000);
  CHECK(fit.model.base_px == Approx(base).epsilon(0.1));
  CHECK(fit.model.size_px == Approx(size).epsilon(0.1));
  CHECK(fit.model.angle_px == Approx(angle).epsilon(0.1));
  CHECK(fit.model.depth_px == Approx(depth).epsilon(0.02));
  CHECK(fit.model.depth_bias_px == Approx(depth_bias).margin(0.01));
  CHECK(fit.model.depth_clip_px == Approx(depth_clip).epsilon(0.02));
  CHECK(fit.depth_frames > 150000);
  CHECK(fit.model.DepthSigma(6.0, 30.0, 0.5) == Approx(6.0 * depth / 30.0).epsilon(0.02));
  CHECK(fit.model.DepthBias(6.0, 30.0, 0.9) == Approx(6.0 * depth_bias / 30.0).margin(0.002));
  CHECK(fit.model.DepthBias(6.0, 30.0, 1.25) == Approx(6.0 * (depth_bias + 0.2 * depth_clip) / 30.0).epsilon(0.03));
  for (int k = 0; k < 4; ++k) {  // within four standard errors of a binomial share
    REQUIRE(fit.bin_frames[k] > 1000);
    CHECK(fit.model.miss_rate[k] == Approx(miss[k]).margin(4.0 * std::sqrt(0.25 / fit.bin_frames[k])));
  }
  // The model it describes gives those sigmas back.
  CHECK(fit.model.Sigma(12.0, 0.0) == Approx(std::hypot(base, size)).epsilon(0.1));
  CHECK(fit.model.MissRate(12.5) == Approx(0.2).margin(0.05));
  CHECK(fit.model.MissRate(100.0) == Approx(0.0).margin(0.015));
}

TEST_CASE("the depth law of logs without the pad's white is a mean and a scatter", "[render][tracker_model]") {
  // Older render logs have no pad_white: every frame reads as unclipped, the clip term is 0.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  std::vector<render::TrackerSample> samples;
  for (int i = 0; i < 20000; ++i) {
    render::TrackerSample s;
    s.side_px = 40.0;
    s.oracle_kind = s.tracked_kind = engine::FixKind::kMarker;
    s.error_px = {0.1 * n(rng), 0.1 * n(rng)};
    s.depth_m = 5.0;
    s.pose_error_m = Eigen::Vector3d(0.0, 0.0, 5.0 * (0.3 + 0.2 * n(rng)) / 40.0);
    samples.push_back(s);
  }
  const render::TrackerFit fit = render::FitTrackerError(samples);
  CHECK(fit.model.depth_clip_px == 0.0);
  CHECK(fit.model.depth_bias_px == Approx(0.3).margin(0.01));
  CHECK(fit.model.depth_px == Approx(0.2).epsilon(0.03));
  // A clip term that would come out negative (brighter reads longer) is left out: the mean alone.
  for (size_t i = 0; i < samples.size(); ++i) {
    samples[i].white = i % 2 ? 1.4 : 0.8;
    if (i % 2) samples[i].pose_error_m.z() -= 5.0 * 0.2 / 40.0;
  }
  const render::TrackerFit negative = render::FitTrackerError(samples);
  CHECK(negative.model.depth_clip_px == 0.0);
  CHECK(negative.model.depth_bias_px == Approx(0.2).margin(0.01));
}

TEST_CASE("the error model's fit keeps its coefficients non-negative", "[render][tracker_model]") {
  // Errors that shrink with the view angle: the best non-negative law has no angle term.
  std::vector<render::TrackerSample> samples;
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 5000; ++i) {
    render::TrackerSample s;
    s.side_px = 50;
    s.tan_view = (i % 10) * 0.1;
    s.oracle_kind = s.tracked_kind = engine::FixKind::kMarker;
    const double sigma = 0.5 - 0.3 * s.tan_view;
    s.error_px = {sigma * n(rng), sigma * n(rng)};
    samples.push_back(s);
  }
  const render::TrackerFit fit = render::FitTrackerError(samples);
  CHECK(fit.model.angle_px == 0.0);
  // One marker size: base and size terms are one column; their sum is the mean error (0.2-0.5 px).
  CHECK(fit.model.Sigma(50, 0.0) > 0.2);
  CHECK(fit.model.Sigma(50, 0.0) < 0.5);
}

TEST_CASE("frames marked miss-only count toward the miss rates and not the error law", "[render][tracker_model]") {
  std::vector<render::TrackerSample> samples;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 4000; ++i) {  // the law's flights: 0.3 px, every 50 px marker read
    render::TrackerSample s;
    s.side_px = 50;
    s.oracle_kind = s.tracked_kind = engine::FixKind::kMarker;
    s.error_px = {0.3 * n(rng), 0.3 * n(rng)};
    samples.push_back(s);
  }
  for (int i = 0; i < 1000; ++i) {  // miss-only flights: 2 px errors, and every 12.5 px marker missed
    render::TrackerSample s;
    s.side_px = i % 2 ? 50 : 12.5;
    s.oracle_kind = engine::FixKind::kMarker;
    s.tracked_kind = s.side_px > 20 ? engine::FixKind::kMarker : engine::FixKind::kNone;
    s.error_px = {2.0 * n(rng), 2.0 * n(rng)};
    s.in_law = false;
    samples.push_back(s);
  }
  const render::TrackerFit fit = render::FitTrackerError(samples);
  CHECK(fit.error_frames == 4000);
  CHECK(fit.model.base_px == Approx(0.3).epsilon(0.05));
  CHECK(fit.model.MissRate(12.5) == 1.0);
  CHECK(fit.bin_frames[0] == 500);
  CHECK(fit.model.MissRate(50.0) == 0.0);
}
