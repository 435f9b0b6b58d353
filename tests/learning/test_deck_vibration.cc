// The road-vibration estimate of the deck-heave filter (guidance/deck_heave.h) against a synthetic deck
// whose vertical speed is known, seen through a noisy rangefinder, and the vibration-aware flare built
// on it (guidance/descent.h); then both on two shipped trucks, whose vibration is the carrier model's.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "engine/episode.h"
#include "engine/observation.h"
#include "engine/scenario.h"
#include "guidance/baselines.h"
#include "guidance/deck_heave.h"
#include "guidance/descent.h"
#include "scenarios/scenario_file.h"
#include "tests/learning/guidance_fixtures.h"

using namespace alight;
using namespace alight::guidance;

namespace {

constexpr double kDt = 0.05;     // [s] a 20 Hz pilot step
constexpr double kNoise = 0.02;  // [m] the rangefinder's sigma

// A deck vibrating as a sum of sinusoids over 1.5-8 Hz (as vehicles/carrier_motion.h draws a road's)
// with the given RMS vertical speed, seen by a hovering UAV 2 m above it through the rangefinder for
// `seconds`; returns the filter's VibrationSpeed at the end.
double Estimate(double rms_speed, unsigned seed, double seconds = 25.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  std::normal_distribution<double> noise(0.0, kNoise);
  const std::vector<double> hz = {1.5, 2.4, 3.5, 4.8, 6.3, 8.0};
  // Equal speed amplitudes a_i w_i = A: the RMS speed is A sqrt(n / 2).
  const double a = rms_speed / std::sqrt(hz.size() / 2.0);
  std::vector<double> ph(hz.size());
  for (double& p : ph) p = phase(rng);
  DeckHeaveFilter deck(kNoise, DeckHeaveParams{});
  for (double t = 0.0; t < seconds; t += kDt) {
    double z = 0.0;
    for (size_t i = 0; i < hz.size(); ++i) z += a / (2.0 * M_PI * hz[i]) * std::sin(2.0 * M_PI * hz[i] * t + ph[i]);
    engine::Observation o;
    o.t = t;
    o.climb = 0.0;
    o.h = 2.0 - z + noise(rng);
    deck.Update(o);
  }
  return deck.VibrationSpeed();
}

}  // namespace

TEST_CASE("The deck-heave filter measures a road's vibration through the rangefinder's noise",
          "[learning][deck_motion]") {
  // 20 draws each: a still deck (the noise alone), a 50 km/h truck's 0.45 m/s and twice that.
  double still_max = 0.0, still_mean = 0.0;
  std::vector<double> truck, rough;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const double v = Estimate(0.0, seed);
    still_max = std::max(still_max, v);
    still_mean += v / 20.0;
    truck.push_back(Estimate(0.45, seed));
    rough.push_back(Estimate(0.9, seed));
  }
  CAPTURE(still_max, still_mean);
  // The flare slows where 3 sigma_v exceed 1 - 0.2 m/s: the noise alone never gets there.
  CHECK(still_max < 0.8 / 3.0);
  // The estimate is the excess over two standard errors of the noise's share, so it reads low by
  // about that much (measured 0.24-0.41 for 0.45, 0.74-0.83 for 0.9).
  for (double v : truck) {
    CAPTURE(v);
    CHECK(v > 0.2);
    CHECK(v < 0.5);
  }
  for (double v : rough) {
    CAPTURE(v);
    CHECK(v == Approx(0.8).margin(0.1));
  }
  SECTION("a heaving deck is the heave model's, not a vibration") {
    // Boat-like heave, 1 m at 8 s: its speed (0.79 m/s peak) is followed, not counted.
    DeckHeaveFilter deck(kNoise, DeckHeaveParams{});
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, kNoise);
    for (double t = 0.0; t < 40.0; t += kDt) {
      engine::Observation o;
      o.t = t;
      o.h = 2.0 - std::sin(2.0 * M_PI * t / 8.0) + noise(rng);
      deck.Update(o);
    }
    CHECK(deck.Period() > 0.0);
    CHECK(deck.VibrationSpeed() == 0.0);
  }
}

TEST_CASE("The flare slows over a vibrating deck, down to its floor", "[learning][deck_motion]") {
  engine::Scenario s;  // descent 0.5 m/s, touchdown limit 1 m/s
  HeaveAwareDescent descent(s);
  const DescentParams& p = descent.params();
  DeckHeaveFilter still(kNoise, DeckHeaveParams{});  // a still deck behind the rangefinder's noise
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, kNoise);
  for (double t = 0.0; t < 25.0; t += kDt) {
    engine::Observation o;
    o.t = t;
    o.h = 2.0 + noise(rng);
    still.Update(o);
  }
  CHECK(descent.FlareRate(still) == p.flare_rate);
  // Feed exact heights of a vibrating deck: the rate is the limit less 3 sigma_v, floored.
  for (double rms : {0.2, 0.3, 0.45}) {
    DeckHeaveFilter deck(0.0, DeckHeaveParams{});
    const double w = 2.0 * M_PI * 3.0, a = rms * std::sqrt(2.0) / w;  // one 3 Hz tone of that RMS speed
    for (double t = 0.0; t < 25.0; t += kDt) deck.UpdateTruth(t, 2.0, a * std::sin(w * t));
    const double sigma = deck.VibrationSpeed();
    CAPTURE(rms, sigma);
    CHECK(sigma == Approx(rms).epsilon(0.15));  // first differences at 20 Hz read a 3 Hz tone a little low
    const double expected =
        std::clamp(s.episode_spec.max_vertical_speed - p.vibration_sigmas * sigma, p.flare_rate_min, p.flare_rate);
    CHECK(descent.FlareRate(deck) == Approx(expected));
    // And the descent flies it in the flare (committed at once: no heave period), relative to the
    // deck's predicted rate.
    HeaveAwareDescent flying(s);
    for (double t = 25.0; t < 25.5; t += kDt) deck.UpdateTruth(t, 0.1 + a * std::sin(w * t), a * std::sin(w * t));
    const double climb = flying.ClimbRate(25.5, deck, 0.0);
    CHECK(flying.Committed());
    CHECK(climb == Approx(deck.PredictVelocity(p.lag) - flying.FlareRate(deck)));
  }
}

TEST_CASE("On the shipped trucks the vibration estimate reads the deck's own, and the flare follows",
          "[learning][deck_motion]") {
  // The PID baseline flies; the filter takes the episode's rangefinder and climb rate; the truth is the
  // pad's vertical speed (vehicles/carrier_motion.h: the vibration grows with the truck's speed).
  for (const auto& [file, slow] : {std::pair{"truck_50kmh.yaml", true}, std::pair{"truck_straight.yaml", false}}) {
    const engine::Scenario s = scenarios::LoadScenario(test::Library(file), 5, 0);
    engine::Episode ep(s);
    PidGuidancePilot pid(s);
    DeckHeaveFilter deck(s);
    const HeaveAwareDescent descent(s);
    double sum = 0.0, estimate = 0.0, flare = 0.0;
    int n = 0;
    while (!ep.Done()) {
      const engine::Observation o = ep.Observe(0);
      deck.Update(o);
      if (o.t > 5.0) {
        sum += o.pad_v_W.z() * o.pad_v_W.z();
        ++n;
      }
      if (std::isfinite(o.h) && o.h < 1.0 && estimate == 0.0) {  // where the flare's rate is chosen
        estimate = deck.VibrationSpeed();
        flare = descent.FlareRate(deck);
      }
      ep.SetAction(0, pid.Act(o), o);
      ep.AdvancePilotPeriod(-1);
    }
    const double truth = std::sqrt(sum / std::max(n, 1));
    CAPTURE(file, truth, estimate, flare);
    if (slow) {
      // Measured: the deck's RMS vertical speed 0.46 m/s at 14 m/s, read 0.43; the flare at its floor.
      CHECK(truth > 0.35);
      CHECK(estimate == Approx(truth).margin(0.15));
      CHECK(flare < descent.params().flare_rate);
    } else {
      CHECK(truth < 0.25);
      CHECK(flare == descent.params().flare_rate);
    }
  }
}
