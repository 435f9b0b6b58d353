// CalibrationConfig: how to read the log (logs::LogConfig) and what to fit (each parameter fitted,
// fixed or bounded; weights, robust loss, segment selection). Plain structs.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "common/field_error.h"
#include "logs/log_config.h"

namespace alight::calibration {

/// One fitted quantity: fitted or held, where it starts, and its bounds (physical units).
struct ParameterSpec {
  bool fit = false;
  std::optional<double> initial;  ///< default: the vehicle file's value
  std::optional<double> lower;
  std::optional<double> upper;
};

/// Every quantity the fit knows, in ParameterSpec order of `ParameterNames()`.
enum ParameterId {
  kKThrust,
  kKMoment,
  kMass,
  kInertiaX,
  kInertiaY,
  kInertiaZ,
  kDragX,
  kDragY,
  kDragZ,
  kRotorDrag,
  kHubHeight,
  kMotorGain,
  kMotorGainDown,
  kDelay,
  kCommandA0,
  kCommandA1,
  kCommandA2,
  kParameterCount
};

/// "k_thrust", "k_moment", "mass", "inertia_x", ..., "command_a2" (the config keys).
const std::array<const char*, kParameterCount>& ParameterNames();
/// SI unit of each parameter, for reports: "N/rpm^2", ...
const std::array<const char*, kParameterCount>& ParameterUnits();

/// Robust loss on each residual block, with its scale in units of the stated weight (sigma).
struct RobustLoss {
  enum class Kind { kNone, kHuber, kCauchy };
  Kind kind = Kind::kHuber;
  double scale = 3.0;  ///< [sigma] residuals beyond this are down-weighted
};
inline constexpr auto kRobustLossNames = std::to_array<common::EnumName<RobustLoss::Kind>>(
    {{RobustLoss::Kind::kHuber, "huber"}, {RobustLoss::Kind::kCauchy, "cauchy"}, {RobustLoss::Kind::kNone, "none"}});

/// Everything calibrate reads from --config; the defaults calibrate an alight log of a vehicle whose
/// mass is known.
struct CalibrationConfig {
  logs::LogConfig log;
  std::array<ParameterSpec, kParameterCount> parameters;  ///< default: see DefaultParameters()
  /// Stated standard deviations (the residuals are divided by them).
  double sigma_specific_force = 0.05;       ///< [m/s^2]
  double sigma_angular_acceleration = 0.5;  ///< [rad/s^2]
  double sigma_rpm = 10.0;                  ///< [rpm]
  RobustLoss loss;
  double derivative_half_span = 0.01;               ///< [s] h: residuals are span means over 2h, spans side by side
  double motor_window = 0.1;                        ///< [s] multiple-shooting window of the motor model
  std::optional<std::array<double, 2>> time_range;  ///< [s] only this part of the log
  double min_thrust_to_weight = 0.3;                ///< [-] below this (at the initial k_thrust) a sample is "landed"
  double saturation_margin = 0.01;  ///< [-] commands within this fraction of the range ends are "saturated"
  int max_iterations = 100;
  int threads = 1;
  double max_relative_std = 0.1;  ///< [-] a fitted parameter with std / |value| above this is "not excited"
  /// Honest uncertainty (fit_uncertainty.h): the robust covariance's time windows, and whether the two
  /// halves of the log (slow against fast flight) are fitted apart and compared.
  double uncertainty_window = 1.0;  ///< [s]
  bool compare_halves = true;
  double model_error_sigmas = 3.0;  ///< [std] halves further apart than this (and 2 % of the value) flag model error
  bool plots = true;                ///< PNG plots through gnuplot
};

/// The fitted set by default: k_thrust, k_moment, inertia, motor_gain (mass held: see docs/calibration.md).
std::array<ParameterSpec, kParameterCount> DefaultParameters();
CalibrationConfig DefaultCalibrationConfig();

/// The first rule the config breaks ("parameters.delay.lower (-1) must be >= 0"), or nullopt.
std::optional<common::FieldError> Validate(const CalibrationConfig& config);

}  // namespace alight::calibration
