// One entry point for the logs calibrate and replay read: PX4 ULog (.ulg) or CSV (anything else).
#pragma once

#include <string>
#include <vector>

#include "logs/flight_data.h"
#include "logs/log_config.h"

namespace alight::logs {

/// Reads PATH as a ULog when it ends in ".ulg", else as a CSV log through config's column map; the
/// ULog reader's choices (topics, PWM range) go to `notes` when given. Throws common::InputError.
FlightData LoadFlightLog(const std::string& path, const LogConfig& config, std::vector<std::string>* notes = nullptr);

}  // namespace alight::logs
