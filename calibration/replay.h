// Replay: the Bullet simulation driven by a log's motor commands from the logged state, re-initialised
// every window, and its prediction error against the log as a function of the horizon.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "logs/flight_data.h"
#include "vehicles/multicopter.h"

namespace alight::calibration {

struct ReplayOptions {
  std::vector<double> horizons{0.1, 0.25, 0.5, 1.0};  ///< [s] where the error is measured
  double stride = 0.5;                                ///< [s] between window starts
  double delay = 0.0;                                 ///< [s] command-to-response delay (from a fit's report)
  std::array<double, 3> command_map{0.0, 1.0,
                                    0.0};  ///< rpm = a0 + a1 u + a2 u^2, every command kind (identity by default)
};

/// Prediction error at one horizon over all windows.
struct HorizonError {
  double horizon = 0.0;  ///< [s]
  int windows = 0;
  double position_rms = 0.0, position_max = 0.0;          ///< [m] |p_sim - p_log|
  double velocity_rms = 0.0, velocity_max = 0.0;          ///< [m/s]
  double attitude_rms_deg = 0.0, attitude_max_deg = 0.0;  ///< [deg] angle of R_log^T R_sim
};

struct ReplayResult {
  std::string vehicle;
  std::string log;
  int windows = 0;            ///< windows started
  int skipped = 0;            ///< window starts left out (non-finite log samples)
  double log_duration = 0.0;  ///< [s]
  /// "logged", or "integrated from the logged velocity (the log has no position)": what the position
  /// error is measured against
  std::string position_source;
  std::vector<HorizonError> horizons;
};

/// Runs the windows; throws common::InputError when the log lacks velocity, attitude, rates or motor
/// commands, or is shorter than the longest horizon. A log without position is replayed against the
/// position integrated from its velocity (trapezoidal, from 0 at its first sample; a non-finite
/// velocity leaves the position non-finite until the next finite one, so those windows are skipped).
ReplayResult Replay(const logs::FlightData& log, std::shared_ptr<const vehicles::MulticopterModel> model,
                    const ReplayOptions& options = {});

/// The fitted delay and command map of a fit's report (FITTED.report.json of alight calibrate), into
/// `options`, so that a replay flies the commands as the fit read them. `text` is the report, `source`
/// its path for messages; throws common::InputError naming the missing or malformed entry.
void ApplyFitReport(const std::string& text, const std::string& source, ReplayOptions* options);

/// The result as one JSON object.
std::string ReplayJson(const ReplayResult& result);

}  // namespace alight::calibration
