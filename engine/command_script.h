// Command scripts (CSV): motor speeds or attitude-level commands over time (docs/command-script.md).
#pragma once

#include <istream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/world.h"
#include "vehicles/multicopter.h"

namespace alight::engine {

struct CommandScript {
  enum class Kind { kMotorSpeeds, kAttitude };
  Kind kind = Kind::kAttitude;
  std::vector<double> t;             ///< [s] row times, strictly increasing
  std::vector<UavCommand> commands;  ///< one a row, angles already in rad

  /// The command in force at time t [s]: the last row with t_i <= t (the first row before it).
  const UavCommand& At(double t) const;
  double EndTime() const { return t.back(); }
};

/// Reads a script for `model`; throws common::InputError "FILE:LINE: column (value) rule".
CommandScript LoadCommandScript(const std::string& path, const vehicles::MulticopterModel& model);
/// The same from a stream; `source` names it in messages.
CommandScript ParseCommandScript(std::istream& in, const std::string& source, const vehicles::MulticopterModel& model);

}  // namespace alight::engine
