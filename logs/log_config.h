// LogConfig: how to read a flight log (the CSV column map, units, frames, how commands map to rotor
// speed, rotor order). Plain structs with their Validate(); calibrate's config holds one as `log`.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "common/field_error.h"
#include "logs/flight_data.h"

namespace alight::logs {

/// Frame convention of a log's vectors.
enum class LogFrame {
  kEnuFlu,  ///< alight's: W = X east, Y north, Z up; B = X nose, Y left, Z up
  kNedFrd,  ///< PX4's: W = X north, Y east, Z down; B = X nose, Y right, Z down
};
inline constexpr auto kLogFrameNames = std::to_array<common::EnumName<LogFrame>>(
    {{LogFrame::kEnuFlu, "enu_flu", "alight's"}, {LogFrame::kNedFrd, "ned_frd", "PX4's"}});

/// The CSV column map: which column holds which signal, in which unit. Empty names: not in the log.
/// The default is alight's own flight log (docs/flight-log.md).
struct ColumnMap {
  std::string t = "t";
  std::array<std::string, 3> position{"x", "y", "z"};
  std::array<std::string, 3> velocity{"vx", "vy", "vz"};
  std::array<std::string, 4> quaternion{"qw", "qx", "qy", "qz"};  ///< (w, x, y, z), B into W
  std::array<std::string, 3> euler{};  ///< roll, pitch, yaw; used when quaternion is empty (kEnuFlu only)
  std::array<std::string, 3> rates{"p", "q", "r"};
  std::array<std::string, 3> acc{"acc_x", "acc_y", "acc_z"};  ///< specific force in B; optional
  std::vector<std::string> rpm;      ///< measured rotor speeds; empty: rpm_1..rpm_N when present
  std::vector<std::string> command;  ///< motor commands; empty: rpm_cmd_1..rpm_cmd_N when present
  std::string battery_v;             ///< optional
  std::string armed;                 ///< optional; non-zero = armed
  bool defaults = true;              ///< the alight layout: acc, rpm and command columns are optional, found by name
};

/// Units and conventions of the columns.
struct LogUnits {
  double time_scale = 1.0;   ///< [s per file unit] 1e-3 for ms, 1e-6 for us
  double angle_scale = 1.0;  ///< [rad per file unit] pi/180 for degrees (euler and rates)
  double rpm_scale = 1.0;    ///< [rpm per file unit] 60/(2 pi) for rad/s
  LogFrame frame = LogFrame::kEnuFlu;
};

/// The command kinds a log config may name (`command.kind`; kNone is no choice: it means no commands).
inline constexpr auto kCommandKindNames = std::to_array<common::EnumName<CommandKind>>(
    {{CommandKind::kRpm, "rpm"},
     {CommandKind::kNormalised, "normalised"},
     {CommandKind::kPwm, "pwm"},
     {.value = CommandKind::kNormalised, .name = "normalized", .alias = true}});

/// How logged commands become desired rotor speed: rpm = a0 + a1 u + a2 u^2 for every kind, u the rpm
/// command [rpm], the normalised one in [0, 1], or the PWM one mapped to [0, 1] by pwm_range.
struct CommandMap {
  CommandKind kind = CommandKind::kRpm;
  std::array<double, 3> coefficients{0.0, 1.0, 0.0};  ///< [rpm], [rpm], [rpm]; the identity by default
  /// [us] kPwm: PWM_MAIN_MIN and PWM_MAIN_MAX, the pulse widths of u = 0 and u = 1
  std::array<double, 2> pwm_range{1000.0, 2000.0};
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

/// The first rule the log config breaks ("units.time_scale (0) must be a finite value > 0": paths
/// relative to the config's `log` key), or nullopt.
std::optional<common::FieldError> Validate(const LogConfig& config);

}  // namespace alight::logs
