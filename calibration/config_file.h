// The calibration config file (YAML, docs/calibration.md): the log's column map and what to fit,
// read strictly with "FILE:LINE: key (value) rule" messages.
#pragma once

#include <string>

#include "calibration/calibration_config.h"

namespace alight::calibration {

/// Parses and validates a calibration config's text; throws common::InputError naming `source`.
CalibrationConfig ParseCalibrationConfig(const std::string& text, const std::string& source);

/// Reads and parses PATH.
CalibrationConfig LoadCalibrationConfig(const std::string& path);

}  // namespace alight::calibration
