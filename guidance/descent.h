// The heave-aware descent: the outer loop's climb-rate command, shared by every pilot (through the
// terminal guidance, guidance/handoff.h, and the true-state bound). Above match_height it is the
// task's constant descent, as the paper flies, held while the deck moves faster than approach_speed
// relative to the UAV (speed matching). Below it the UAV follows the deck's vertical motion
// (guidance/deck_heave.h, its predicted rate a loop lag ahead fed forward) less the task's descent
// rate, so that the speed relative to the deck stays the descent rate whatever the heave. On a deck
// with a dominant heave period it stops at hold_height, still following the deck, and commits only
// when the deck's predicted vertical speed at the predicted contact is within quiet_speed (a
// quiescent window, the ship-landing practice); it waits for one as long as the time limit allows.
// A flare slows the relative descent over the last flare_height. Decks without heave (trucks, pads)
// are committed at once: the descent then is the constant one, plus the (near-zero) deck rate.
#pragma once

#include "engine/observation.h"
#include "engine/scenario.h"
#include "guidance/deck_heave.h"

namespace alight::guidance {

struct DescentParams {
  double match_height = 3.0;  ///< [m] above the deck: below it the climb rate follows the deck
  double hold_height = 1.5;   ///< [m] wait here for a quiescent window (above the blind height)
  double hold_gain = 1.0;     ///< [1/s] hold: height error to climb rate
  /// [m/s] commit when the deck's predicted vertical speed at contact is within this: the limit's
  /// margin over the descent rate (1 - 0.5 m/s) less the prediction's error over ~3 s.
  double quiet_speed = 0.3;
  /// [s] the deck rate is fed forward this far ahead: the climb-rate loop's lag (the paper quad's
  /// PI on climb rate settles in ~0.3 s).
  double lag = 0.25;
  double flare_height = 0.3;  ///< [m] below this the relative descent slows ...
  double flare_rate = 0.2;    ///< [m/s] ... to this (never faster than the task's descent rate)
  /// The vibration-aware flare: over a deck whose vertical speed spreads by sigma_v about its mean
  /// rate (DeckHeaveFilter::VibrationSpeed: a road's vibration, too fast to follow), the flare's rate is
  /// at most the touchdown's vertical limit less vibration_sigmas sigma_v, and not below
  /// flare_rate_min. The deck is usually rising when the gear first meets it: at a descent v_u the
  /// contact speed v_u + v breaks the limit v_max about exp(-(v_max - v_u)^2 / (2 sigma_v^2)) of the
  /// time (Rice's up-crossings of a Gaussian speed). Too slow a flare costs drift instead.
  double vibration_sigmas = 3.0;
  double flare_rate_min = 0.1;
  /// Level-off: below level_height [m] above the deck the tilt is held within the touchdown limit
  /// less level_margin [deg]. The trim that holds a fast deck's airspeed (16 deg at 14 m/s for the
  /// paper quad) would otherwise meet the deck over the limit; levelling for the last ~0.4 s costs
  /// ~0.4 m/s of speed along the deck and a few centimetres, within their limits.
  double level_height = 0.2;
  double level_margin_deg = 4.0;
  /// The approach: above match_height the UAV descends only while the deck's speed relative to it is
  /// within approach_speed [m/s], and holds its height otherwise (speed matching before the descent:
  /// a UAV that starts behind a fast deck catches up with the larger view of its start height).
  /// Measured (200 episodes, docs/benchmarks.md): on truck_catch_up the PID lands 94 % without it,
  /// 96.5 % with it, the randomized policy 92 -> 96 % (under seed 24 instead of the file's: PID 85.5
  /// -> 92.5 %); 1 m/s also paused the descent in severe turbulence (PID there 60.5 -> 55.5 %),
  /// 1.5 m/s does not (60.5 %).
  double approach_speed = 1.5;
  /// [s] kept for the commit and the descent from the hold when waiting: the UAV commits regardless
  /// once less than the descent's time plus this is left of the episode.
  double reserve = 2.0;
};

class HeaveAwareDescent {
 public:
  explicit HeaveAwareDescent(const engine::Scenario& scenario, DescentParams params = {});

  /// The climb rate [m/s] at time t [s] from the deck's vertical estimate and the deck's horizontal
  /// speed relative to the UAV [m/s] (NaN: unknown, which does not hold the descent).
  double ClimbRate(double t, const DeckHeaveFilter& deck, double relative_speed);
  /// [rad] the largest tilt the guidance may command at the deck's estimated height now (infinity
  /// above level_height).
  double TiltLimit(const DeckHeaveFilter& deck) const;
  /// [m/s] the flare's relative descent rate over this deck now (the vibration-aware flare).
  double FlareRate(const DeckHeaveFilter& deck) const;
  /// Whether the descent has committed to touchdown (for logs and tests).
  bool Committed() const { return committed_; }
  const DescentParams& params() const { return p_; }

 private:
  DescentParams p_;
  double descent_rate_, time_limit_, level_tilt_, max_vertical_speed_;
  bool committed_ = false;
};

}  // namespace alight::guidance
