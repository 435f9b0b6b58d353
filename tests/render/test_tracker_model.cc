// The tracker error model's fit (alight tracker fit) against a known synthetic law.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "render/tracker_model.h"

using namespace alight;

TEST_CASE("the error model's fit recovers a known synthetic error law", "[render][tracker_model]") {
  // sigma^2 = 0.2^2 + (0.6 x 12/side)^2 + (0.3 tan view)^2; misses 20 %, 5 %, 1 %, 0 % by side bin (the default edges).
  const double base = 0.2, size = 0.6, angle = 0.3, depth = 0.35;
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
      // The depth from the apparent size: a side 0.35 px off, at 1-12 m.
      s.depth_m = 1.0 + 11.0 * u(rng);
      s.pose_error_m = Eigen::Vector3d(0.0, 0.0, s.depth_m * depth * n(rng) / s.side_px);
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
  CHECK(fit.depth_frames > 150000);
  CHECK(fit.model.DepthSigma(6.0, 30.0, 0.5) == Approx(6.0 * depth / 30.0).epsilon(0.02));
  for (int k = 0; k < 4; ++k) {  // within four standard errors of a binomial share
    REQUIRE(fit.bin_frames[k] > 1000);
    CHECK(fit.model.miss_rate[k] == Approx(miss[k]).margin(4.0 * std::sqrt(0.25 / fit.bin_frames[k])));
  }
  // The model it describes gives those sigmas back.
  CHECK(fit.model.Sigma(12.0, 0.0) == Approx(std::hypot(base, size)).epsilon(0.1));
  CHECK(fit.model.MissRate(12.5) == Approx(0.2).margin(0.05));
  CHECK(fit.model.MissRate(100.0) == Approx(0.0).margin(0.015));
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
