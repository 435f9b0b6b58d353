// HeaveAwareDescent: the climb-rate command over a heaving deck.
#include "guidance/descent.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace alight::guidance {
namespace {
constexpr double kHoldBand = 0.1;  // [m] "at the hold height": within this above it
}  // namespace

HeaveAwareDescent::HeaveAwareDescent(const engine::Scenario& s, DescentParams params)
    : p_(params),
      descent_rate_(s.episode_spec.descent_rate),
      time_limit_(s.episode_spec.time_limit),
      level_tilt_(std::max(0.0, s.episode_spec.max_tilt_at_touchdown_deg - params.level_margin_deg) * std::numbers::pi /
                  180.0),
      max_vertical_speed_(s.episode_spec.max_vertical_speed) {}

double HeaveAwareDescent::FlareRate(const DeckHeaveFilter& deck) const {
  const double nominal = std::min(p_.flare_rate, descent_rate_);
  const double room = max_vertical_speed_ - p_.vibration_sigmas * deck.VibrationSpeed();
  return std::min(nominal, std::max(room, std::min(p_.flare_rate_min, nominal)));
}

double HeaveAwareDescent::TiltLimit(const DeckHeaveFilter& deck) const {
  if (!deck.Ready() || deck.Height() > p_.level_height) return std::numeric_limits<double>::infinity();
  return level_tilt_;
}

double HeaveAwareDescent::ClimbRate(double t, const DeckHeaveFilter& deck, double relative_speed) {
  const bool matched = !(relative_speed > p_.approach_speed);  // NaN: unknown, descend
  if (!deck.Ready()) return matched ? -descent_rate_ : 0.0;
  const double h = deck.Height();
  if (!committed_ && h > p_.match_height) return matched ? -descent_rate_ : 0.0;
  const double follow = deck.PredictVelocity(p_.lag);
  const double flare = FlareRate(deck);
  const double rate = h < p_.flare_height ? flare : descent_rate_;
  if (!committed_) {
    // The contact, were the UAV to commit now: the rest of the way at the relative descent rate.
    const double to_contact =
        std::max(0.0, h - p_.flare_height) / descent_rate_ + std::min(h, p_.flare_height) / std::max(1e-3, flare);
    // Over a heaving deck the window is looked for from the hold height only: the prediction's
    // error grows with its horizon (from 3 m the contact would be 6 s ahead).
    const bool at_hold = h <= p_.hold_height + kHoldBand;
    if (deck.Period() <= 0.0 || (at_hold && std::abs(deck.PredictVelocity(to_contact)) <= p_.quiet_speed) ||
        t + to_contact + p_.reserve >= time_limit_)
      committed_ = true;
  }
  if (committed_) return follow - rate;
  if (h > p_.hold_height) return follow - descent_rate_;
  return follow + p_.hold_gain * (p_.hold_height - h);
}

}  // namespace alight::guidance
