// CSV flight logs: alight's own layout (docs/flight-log.md) or any layout through the config's column
// map (names, units, NED/FRD or ENU/FLU), converted to FlightData (W/B, SI) at the boundary.
#pragma once

#include <string>
#include <string_view>

#include "logs/flight_data.h"
#include "logs/log_config.h"

namespace alight::logs {

/// Reads PATH; throws common::InputError "FILE:LINE: column 'name' (value) rule" on a missing column,
/// a field that is not a number, a row of the wrong width or time that does not increase.
/// Vectors are converted to W (Z up) and B (Z up) when the log is NED/FRD; t starts at 0.
/// With a `uav` column (scenario logs) only the rows of UAV config.uav are read.
FlightData ReadCsvLog(const std::string& path, const LogConfig& config);

/// The same from the file's text; `source` names it in messages.
FlightData ParseCsvLog(std::string_view text, const std::string& source, const LogConfig& config);

}  // namespace alight::logs
