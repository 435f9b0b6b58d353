// The calibration fit: vehicle parameters from a flight log by Ceres least squares on the specific
// force, angular acceleration and motor-window residuals, with covariance and identifiability checks.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calibration/calibration_config.h"
#include "logs/flight_data.h"
#include "vehicles/multicopter.h"

namespace alight::calibration {

/// One parameter's outcome, in SI units (ParameterUnits()).
struct ParameterResult {
  bool fitted = false;
  double initial = 0.0;
  double value = 0.0;
  double std = 0.0;     ///< 1-sigma, scaled by the residuals' reduced chi-square; 0 when held
  bool excited = true;  ///< false: std / |value| above the config's max_relative_std
  /// 1-sigma of the robust (sandwich) covariance over time windows (fit_uncertainty.h); 0 when held or
  /// not computed. Unlike `std` it does not assume independent residuals of the stated weights.
  double robust_std = 0.0;
  // The two halves of the log fitted apart (FitResult::halves): value and its larger std in each.
  double slow = 0.0, slow_std = 0.0, fast = 0.0, fast_std = 0.0;
  bool halves_compared = false;
  bool model_error = false;  ///< the halves disagree beyond their uncertainty: "model error suspected"
  /// What the report states as the uncertainty: the largest of std, robust_std and, where the halves
  /// were compared, half their difference.
  double StatedStd() const;
};

/// RMS of one residual kind before and after the fit, in its physical unit.
struct ResidualStats {
  std::string name;  ///< "specific_force", "angular_acceleration", "rpm", "command_specific_force",
                     ///< "command_angular_acceleration"
  std::string unit;
  long long count = 0;  ///< scalar residuals
  double rms_before = 0.0;
  double rms_after = 0.0;
};

/// Logged against predicted signals over a stretch of the log, for the report's plots.
struct FitTrace {
  std::string name;  ///< e.g. "specific_force_z"
  std::string unit;
  std::vector<double> t, logged, before, after;
};

/// Which samples were used and why the others were not.
struct SampleStats {
  long long total = 0;
  long long used = 0;
  long long non_finite = 0;
  long long outside_time_range = 0;
  long long disarmed = 0;
  long long landed = 0;               ///< rotor thrust under min_thrust_to_weight of the weight
  long long ground_contact = 0;       ///< standing on the ground (still at the log's lowest point for 0.2 s)
  long long saturated = 0;            ///< a command or rotor speed at an end of its range
  double dt = 0.0;                    ///< [s] median sample step
  std::string specific_force_source;  ///< "acc columns" or "differentiated velocity"
  int motor_windows = 0;              ///< motor windows, or command windows for a log without measured speeds
  std::string rotor_speed_source;     ///< "measured" or "commands through the motor model"
  int command_warmup = 0;             ///< [samples] motor-model run-in before each command window (commands only)
};

struct FitResult {
  bool usable = false;
  std::string why;                      ///< when not usable: the reason, ready to print
  vehicles::MulticopterParams vehicle;  ///< the input vehicle with the fitted values (valid when usable)
  std::array<ParameterResult, kParameterCount> parameters;
  std::vector<ResidualStats> residuals;
  /// The residual families in the problem: "specific_force", "angular_acceleration" and "rpm" (motor
  /// windows) with measured rotor speeds; "command_windows" (CommandWindowResidual) without.
  std::vector<std::string> residual_families;
  std::vector<std::string> warnings;  ///< identifiability and model warnings
  /// How the log was split for the halves' comparison ("air speed below 2.3 m/s / above", "first / second
  /// half of the log"), or why it was not compared; `model_error` names the parameters flagged, and
  /// `model_error_family` the residual family that shows it (CompareHalves).
  std::string halves;
  std::vector<std::string> model_error;
  std::string model_error_family;
  double robust_window = 0.0;   ///< [s] the sandwich covariance's time windows
  std::vector<int> free;        ///< ParameterIds fitted, in correlation order
  Eigen::MatrixXd correlation;  ///< of the free parameters
  SampleStats samples;
  std::vector<FitTrace> traces;
  // Solver.
  int iterations = 0;
  double solve_seconds = 0.0;  ///< wall time of ceres::Solve
  double total_seconds = 0.0;  ///< preparing, solving, covariance
  long long residual_evaluations = 0;
  long long jacobian_evaluations = 0;
  long long residual_blocks = 0;
  std::string termination;        ///< Ceres's brief report
  double thrust_to_weight = 0.0;  ///< n k_F rpm_max^2 / (m g) with the fitted values
};

/// Fits `vehicle`'s parameters to `data` as `config` says. Throws common::InputError for a log that
/// cannot be fitted at all (missing channels, rotor count, too short); a solve that is not usable
/// (Ceres failed, or a parameter the log does not excite) returns usable = false with `why`.
FitResult Fit(const logs::FlightData& data, const vehicles::MulticopterParams& vehicle,
              const CalibrationConfig& config);

/// The vehicle with the values of the parameters the vehicle file holds (k_thrust, k_moment, mass,
/// inertia, drag, motor_gain; with up/down gains the vehicle file gets their mean).
vehicles::MulticopterParams ApplyParameters(const vehicles::MulticopterParams& vehicle,
                                            const std::array<double, kParameterCount>& values);

}  // namespace alight::calibration
