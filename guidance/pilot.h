// The pilot interface every pilot implements (the episode's pilot loop asks it once per pilot period)
// and the simple pilots: `hold` (keeps position over the start point), `follow` (keeps the start
// offset over the deck) and `script` (an attitude-level command script).
#pragma once

#include <string>

#include "engine/command_script.h"
#include "engine/observation.h"

namespace alight::guidance {

using engine::Observation;
using engine::PilotAction;

class Pilot {
 public:
  virtual ~Pilot() = default;
  virtual PilotAction Act(const Observation& observation) = 0;
  virtual std::string Name() const = 0;
};

/// Holds position over the start point and its altitude, from the true state (a PD law on position
/// error giving a desired acceleration, turned into roll and pitch). With `follow_carrier`, the point
/// held moves with the pad (pad + start offset): how a UAV waits for its turn over a moving deck.
class HoldPilot : public Pilot {
 public:
  /// max_tilt_deg: what the normalised action 1 means (the task's); gains [1/s^2], [1/s].
  explicit HoldPilot(double max_tilt_deg, bool follow_carrier = false, double kp = 1.0, double kd = 1.6);
  PilotAction Act(const Observation& observation) override;
  std::string Name() const override { return follow_ ? "follow" : "hold"; }

 private:
  double max_tilt_;
  bool follow_;
  double kp_, kd_;
};

/// Flies an attitude-level command script (docs/command-script.md) against time.
class ScriptPilot : public Pilot {
 public:
  ScriptPilot(engine::CommandScript script, double max_tilt_deg);
  PilotAction Act(const Observation& observation) override;
  std::string Name() const override { return "script"; }

 private:
  engine::CommandScript script_;
  double max_tilt_;
};

}  // namespace alight::guidance
