// The tracker error model's fit (alight tracker fit) against a known synthetic law.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "render/tracker_model.h"

using namespace alight;

TEST_CASE("the error model's fit recovers a known synthetic error law", "[render][tracker_model]") {
  // sigma^2 = 0.2^2 + (0.6 x 12/side)^2 + (0.3 tan view)^2; misses 20 %, 5 %, 1 %, 0 % by side bin.
  const double base = 0.2, size = 0.6, angle = 0.3;
  const std::array<double, 4> miss = {0.2, 0.05, 0.01, 0.0};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  std::vector<render::TrackerSample> samples;
  for (int i = 0; i < 40000; ++i) {
    render::TrackerSample s;
    s.side_px = 12.0 * std::pow(20.0, u(rng));  // 12 to 240 px
    s.tan_view = std::tan(0.7 * u(rng));
    s.oracle_marker = true;
    const int bin = s.side_px < 16 ? 0 : s.side_px < 24 ? 1 : s.side_px < 48 ? 2 : 3;
    s.tracked_marker = u(rng) >= miss[bin];
    const double sigma =
        std::sqrt(base * base + std::pow(size * 12.0 / s.side_px, 2) + std::pow(angle * s.tan_view, 2));
    if (s.tracked_marker) s.error_px = {sigma * n(rng), sigma * n(rng)};
    samples.push_back(s);
  }
  // Frames the rule did not count readable take no part.
  for (int i = 0; i < 1000; ++i) samples.push_back(render::TrackerSample{});
  const render::TrackerFit fit = render::FitTrackerError(samples);
  CHECK(fit.frames == 41000);
  CHECK(fit.model.base_px == Approx(base).epsilon(0.1));
  CHECK(fit.model.size_px == Approx(size).epsilon(0.1));
  CHECK(fit.model.angle_px == Approx(angle).epsilon(0.1));
  for (int k = 0; k < 4; ++k) CHECK(fit.model.miss_rate[k] == Approx(miss[k]).margin(0.015));
  // The model it describes gives those sigmas back.
  CHECK(fit.model.Sigma(12.0, 0.0) == Approx(std::hypot(base, size)).epsilon(0.1));
  CHECK(fit.model.MissRate(13.0) == Approx(0.2).margin(0.015));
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
    s.oracle_marker = s.tracked_marker = true;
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
