// The deck's vertical motion under the UAV, and its prediction: what a heave-aware descent needs
// (guidance/descent.h). Shared by every pilot through the terminal guidance (guidance/handoff.h); the
// true-state bound runs the same filter on the true heights.
//
// Measurement: the deck's height in the UAV's own dead-reckoned vertical frame, y = z_u - range, with
// z_u the integral of the UAV's measured climb rate (o.climb) since the first step: its drift (the
// climb noise integrated) is millimetres over an episode, far below the heave.
// State x = [m, z, v]: the deck's mean level m [m] (a slow random walk), its heave about it z [m] and
// the heave rate v [m/s]; y = m + z. The heave follows a lightly damped oscillator driven by white
// acceleration, z'' = -w0^2 z - 2 zeta w0 z' + n, whose natural frequency w0 is the dominant heave
// period's: the best single sinusoid (plus a linear trend) fitted by least squares to the last
// `window` seconds of heights, scanned over [min_period, max_period] and kept when it explains
// `min_fit_share` of the variance at `min_amplitude` or more (boats). Without one (trucks, fixed pads)
// w0 = 0 and the model is constant heave rate (the deck's vertical speed a random walk, ~0).
// The prediction (of the heave rate) propagates the mean of that model: over a second or two it follows
// the wave.
// Ranges that fall far below the deck (the ray missed it: water, road) are rejected; heights that jump
// up (the deck came under the ray) restart the filter after `reset_after` in a row.
// The same heights also give the deck's vibration (VibrationSpeed): a road's shaking at 1.5-8 Hz,
// too fast for any descent to follow, which the flare allows for (guidance/descent.h).
#pragma once

#include <deque>

#include <Eigen/Core>

#include "engine/observation.h"
#include "engine/scenario.h"

namespace alight::guidance {

struct DeckHeaveParams {
  /// [m^2/s^3] spectral density of the heave model's white acceleration, and [m^2/s] of the mean
  /// level's random walk. A sea's heave is not one tone: its amplitude and level drift from one wave
  /// group to the next. Measured on 6 episodes of boat_sea_state_5 (tests/learning/test_deck_motion.cc),
  /// the heave rate 1 s ahead: 0.56 m/s RMS with (0.5, 0.001), 0.44 with (2, 0.05), the rate now
  /// 0.13 either way; extrapolating the true rate with its true derivative gives 0.48, holding it 0.66.
  double accel_psd = 2.0;
  double mean_psd = 0.05;
  /// [m] floor of the height's sigma (the scenario's rangefinder noise when larger).
  double min_sigma = 0.01;
  /// Gate: a height whose innovation exceeds gate_sigma sigmas and gate_floor [m] is not used.
  double gate_sigma = 4.0;
  double gate_floor = 0.2;
  /// Heights above the estimate (the deck came under the ray, or rose unseen) restart the filter after
  /// this many gated in a row; heights below it (the ray missed the deck) only after `miss_hold`.
  int reset_after = 5;
  double miss_hold = 5.0;  ///< [s]
  /// The period fit: history [s], refit interval [s], period range [s], the share of the detrended
  /// variance a sinusoid must explain and its least amplitude [m]; the history must span
  /// min_cycles of the period.
  double window = 30.0;
  double refit_every = 0.5;
  double min_period = 2.0;
  double max_period = 20.0;
  double min_fit_share = 0.5;
  double min_amplitude = 0.05;
  double min_cycles = 0.75;
  /// [-] damping ratio of the heave oscillator: a sea's heave is narrow-band, not a pure tone.
  double damping = 0.1;
  /// The vibration estimate (VibrationSpeed): the spread of the deck's vertical speed about the
  /// window's mean rate, from consecutive heights no more than vibration_gap [s] apart (from a
  /// scenario: at least two pilot periods) over the last vibration_window [s], less what the
  /// rangefinder's noise explains.
  double vibration_window = 20.0;
  double vibration_gap = 0.1;
};

class DeckHeaveFilter {
 public:
  using Vector3d = Eigen::Vector3d;
  using Matrix3d = Eigen::Matrix3d;

  explicit DeckHeaveFilter(const engine::Scenario& scenario, DeckHeaveParams params = {});
  DeckHeaveFilter(double range_sigma, DeckHeaveParams params);

  /// Per pilot step, from what the UAV measures: its climb rate and the rangefinder (NaN: no return).
  void Update(const engine::Observation& o);
  /// Per pilot step, from the truth: the UAV's and the deck's heights [m] (the true-state bound).
  void UpdateTruth(double t, double uav_z, double deck_z);

  /// Whether a height has been taken; the estimates below are zero before.
  bool Ready() const { return initialised_; }
  /// [m] the UAV above the deck now (the estimated deck under it).
  double Height() const { return z_u_ - (x_[0] + x_[1]); }
  /// [m/s] the deck's vertical speed now, and predicted tau [s] ahead (up positive).
  double Velocity() const { return x_[2]; }
  double PredictVelocity(double tau) const;
  /// [s] the dominant heave period in use, 0 without one.
  double Period() const { return period_; }
  /// [m/s] the RMS of the deck's vertical speed about its mean rate: a road's vibration, too fast for
  /// the descent to follow (1.5-8 Hz on a truck). From the heights' first differences over the last
  /// vibration_window: their variance about the mean rate, less the measurement noise's share and two
  /// standard errors of it (so that noise alone reads 0 but 2.3 % of the time), over the steps' time.
  /// On truck_50kmh at a 20 Hz pilot step, 2 cm range noise, it reads 0.43 m/s where the deck's true
  /// RMS is 0.46 (tests/learning/test_deck_vibration.cc). 0 on a deck with a heave period, and until
  /// the window holds 10 differences.
  double VibrationSpeed() const;
  /// The state [m, z, v] and its covariance.
  const Vector3d& State() const { return x_; }
  const Matrix3d& Covariance() const { return P_; }
  int Rejected() const { return rejected_; }
  int Resets() const { return resets_; }

 private:
  /// sigma: the height's sigma for the filter; noise: the measurement's own (0 for the truth).
  void Step(double t, double y, double sigma, double noise);
  void Predict(double dt);
  void Initialise(double y, double sigma);
  void Refit(double t);
  Eigen::Matrix2d Transition(double dt) const;  // of (z, v) over dt

  DeckHeaveParams p_;
  double range_sigma_, range_noise_;
  Vector3d x_ = Vector3d::Zero();
  Matrix3d P_ = Matrix3d::Zero();
  bool initialised_ = false, stepped_ = false;
  double z_u_ = 0.0, last_t_ = 0.0, last_climb_ = 0.0, last_fit_t_ = -1e9, last_good_t_ = 0.0;
  double omega_ = 0.0, period_ = 0.0;
  int above_in_a_row_ = 0, rejected_ = 0, resets_ = 0;
  struct Sample {
    double t, y;
  };
  std::deque<Sample> history_;
  struct Difference {
    double t, d, dt, noise2;  // the height's change [m] over dt [s]; twice the measurement's variance
  };
  std::deque<Difference> differences_;
  double last_y_ = 0.0, last_y_t_ = -1e9;
};

}  // namespace alight::guidance
