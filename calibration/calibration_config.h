// CalibrationConfig: how to read a log (the CSV column map, units, frames, command kind) and what to
// fit (each parameter fitted, fixed or bounded; weights, robust loss, segment selection). Plain structs.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "calibration/flight_data.h"
#include "vehicles/field_error.h"

namespace alight::calibration {

/// Frame convention of a log's vectors.
enum class LogFrame {
  kEnuFlu,  ///< alight's: W = X east, Y north, Z up; B = X nose, Y left, Z up
  kNedFrd,  ///< PX4's: W = X north, Y east, Z down; B = X nose, Y right, Z down
};

/// The CSV column map: which column holds which signal, in which unit. Empty names: not in the log.
/// The default is alight's own flight log (docs/flight-log.md).
struct ColumnMap {
  std::string t = "t";
  std::array<std::string, 3> position{"x", "y", "z"};
  std::array<std::string, 3> velocity{"vx", "vy", "vz"};
  std::array<std::string, 4> quaternion{"qw", "qx", "qy", "qz"};  ///< (w, x, y, z), B into W
  std::array<std::string, 3> euler{};   ///< roll, pitch, yaw; used when quaternion is empty (kEnuFlu only)
  std::array<std::string, 3> rates{"p", "q", "r"};
  std::array<std::string, 3> acc{"acc_x", "acc_y", "acc_z"};  ///< specific force in B; optional
  std::vector<std::string> rpm;      ///< measured rotor speeds; empty: rpm_1..rpm_N when present
  std::vector<std::string> command;  ///< motor commands; empty: rpm_cmd_1..rpm_cmd_N when present
  std::string battery_v;             ///< optional
  std::string armed;                 ///< optional; non-zero = armed
  bool defaults = true;  ///< the alight layout: acc, rpm and command columns are optional, found by name
};

/// Units and conventions of the columns.
struct LogUnits {
  double time_scale = 1.0;   ///< [s per file unit] 1e-3 for ms, 1e-6 for us
  double angle_scale = 1.0;  ///< [rad per file unit] pi/180 for degrees (euler and rates)
  double rpm_scale = 1.0;    ///< [rpm per file unit] 60/(2 pi) for rad/s
  LogFrame frame = LogFrame::kEnuFlu;
};

/// How logged commands become desired rotor speed: rpm = a0 + a1 u + a2 u^2 for normalised commands.
struct CommandMap {
  CommandKind kind = CommandKind::kRpm;
  std::array<double, 3> coefficients{0.0, 1.0, 0.0};  ///< [rpm], [rpm], [rpm]; identity for kRpm
  /// Commands in row k are those that drove the step that ended at t_k (alight's logs): the reader
  /// moves each command one row earlier, to the time it was issued.
  bool issued_previous_row = true;
};

/// Where the log is and how to read it.
struct LogConfig {
  ColumnMap columns;
  LogUnits units;
  CommandMap command;
  std::vector<int> rotor_order;  ///< log motor i (1-based) is vehicle rotor rotor_order[i-1]; empty: same
  int uav = 0;                   ///< with a `uav` column (scenario logs): the UAV whose rows are read
};

/// One fitted quantity: fitted or held, where it starts, and its bounds (physical units).
struct ParameterSpec {
  bool fit = false;
  std::optional<double> initial;  ///< default: the vehicle file's value
  std::optional<double> lower;
  std::optional<double> upper;
};

/// Every quantity the fit knows, in ParameterSpec order of `ParameterNames()`.
enum ParameterId {
  kKThrust, kKMoment, kMass, kInertiaX, kInertiaY, kInertiaZ, kDragX, kDragY, kDragZ,
  kMotorGain, kMotorGainDown, kDelay, kCommandA0, kCommandA1, kCommandA2, kParameterCount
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

/// Everything calibrate reads from --config; the defaults calibrate an alight log of a vehicle whose
/// mass is known.
struct CalibrationConfig {
  LogConfig log;
  std::array<ParameterSpec, kParameterCount> parameters;  ///< default: see DefaultParameters()
  /// Stated standard deviations (the residuals are divided by them).
  double sigma_specific_force = 0.05;       ///< [m/s^2]
  double sigma_angular_acceleration = 0.5;  ///< [rad/s^2]
  double sigma_rpm = 10.0;                  ///< [rpm]
  RobustLoss loss;
  double derivative_half_span = 0.01;   ///< [s] h: residuals are span means over 2h, spans side by side
  double motor_window = 0.1;            ///< [s] multiple-shooting window of the motor model
  std::optional<std::array<double, 2>> time_range;  ///< [s] only this part of the log
  double min_thrust_to_weight = 0.3;    ///< [-] below this (at the initial k_thrust) a sample is "landed"
  double saturation_margin = 0.01;      ///< [-] commands within this fraction of the range ends are "saturated"
  int max_iterations = 100;
  int threads = 1;
  double max_relative_std = 0.1;  ///< [-] a fitted parameter with std / |value| above this is "not excited"
  bool plots = true;              ///< PNG plots through gnuplot
};

/// The fitted set by default: k_thrust, k_moment, inertia, motor_gain (mass held: see docs/calibration.md).
std::array<ParameterSpec, kParameterCount> DefaultParameters();
CalibrationConfig DefaultCalibrationConfig();

/// The first rule the config breaks ("parameters.delay.lower (-1) must be >= 0"), or nullopt.
std::optional<vehicles::FieldError> Validate(const CalibrationConfig& config);

}  // namespace alight::calibration
