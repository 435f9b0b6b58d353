// A flight log in alight's terms (W: X east, Y north, Z up; B: X nose, Y left, Z up; SI units), on one
// time base: what every reader (PX4 ULog, CSV) produces and what the fitter and replay consume.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace alight::logs {

/// How the logged motor commands relate to rotor speed.
enum class CommandKind {
  kNone,        ///< no commands logged
  kRpm,         ///< desired rotor speed [rpm] (alight's own logs: rpm_cmd_i)
  kNormalised,  ///< a normalised command in [0, 1] (PX4 actuator_motors / actuator_outputs mapped from PWM)
  kPwm,         ///< a log config's only: PWM [us], which the CSV reader maps to kNormalised by the PWM range
};

/// Samples on one increasing time base `t`; a channel is either empty (not in the log) or has one
/// entry per sample. Readers resample other topics onto `t` (linear, quaternions by slerp) and mark
/// samples they could not fill as NaN.
struct FlightData {
  std::string source;                    ///< the file it came from (for messages)
  int rotors = 0;                        ///< motor count (0 when no motor channel)
  std::vector<double> t;                 ///< [s] from the start of the log
  std::vector<Eigen::Vector3d> p_W;      ///< [m] position
  std::vector<Eigen::Vector3d> v_W;      ///< [m/s] velocity
  std::vector<Eigen::Quaterniond> q_WB;  ///< attitude, rotates B into W
  std::vector<Eigen::Vector3d> w_B;      ///< [rad/s] body rates p, q, r
  std::vector<Eigen::Vector3d> acc_B;    ///< [m/s^2] specific force in B (what an accelerometer measures)
  std::vector<Eigen::VectorXd> rpm;      ///< [rpm] measured rotor speeds (e.g. esc_status), `rotors` each
  CommandKind command_kind = CommandKind::kNone;
  std::vector<Eigen::VectorXd> command;  ///< motor commands, `rotors` each, in the unit of command_kind
  std::vector<double> battery_v;         ///< [V] battery voltage
  std::vector<bool> armed;               ///< vehicle armed / motors enabled (empty: unknown, assume armed)

  size_t size() const { return t.size(); }
  double duration() const { return t.empty() ? 0.0 : t.back() - t.front(); }
  /// Throws std::runtime_error naming `source` when a non-empty channel's length differs from t's,
  /// t is not strictly increasing, or a vector channel has the wrong number of rotors.
  void CheckConsistent() const;
};

}  // namespace alight::logs
