// CalibrationConfig defaults, parameter names and validation.
#include "calibration/calibration_config.h"

#include <cmath>

namespace alight::calibration {

using vehicles::FieldError;
using vehicles::FormatValue;

const std::array<const char*, kParameterCount>& ParameterNames() {
  static const std::array<const char*, kParameterCount> names = {
      "k_thrust",   "k_moment",        "mass",  "inertia_x",  "inertia_y",  "inertia_z",  "drag_x",    "drag_y",
      "drag_z",     "motor_gain",      "motor_gain_down", "delay", "command_a0", "command_a1", "command_a2"};
  return names;
}

const std::array<const char*, kParameterCount>& ParameterUnits() {
  static const std::array<const char*, kParameterCount> units = {
      "N/rpm^2", "N m/rpm^2", "kg",  "kg m^2", "kg m^2", "kg m^2", "N/(m/s)", "N/(m/s)",
      "N/(m/s)", "1/s",       "1/s", "s",      "rpm",    "rpm",    "rpm"};
  return units;
}

std::array<ParameterSpec, kParameterCount> DefaultParameters() {
  std::array<ParameterSpec, kParameterCount> p{};
  for (int id : {kKThrust, kKMoment, kInertiaX, kInertiaY, kInertiaZ, kMotorGain}) p[id].fit = true;
  // Physical bounds: what no fit may cross.
  for (int id : {kKThrust, kMass, kInertiaX, kInertiaY, kInertiaZ, kMotorGain, kMotorGainDown}) p[id].lower = 0.0;
  for (int id : {kDragX, kDragY, kDragZ, kKMoment, kDelay}) p[id].lower = 0.0;
  p[kDelay].upper = 0.5;
  return p;
}

CalibrationConfig DefaultCalibrationConfig() {
  CalibrationConfig c;
  c.parameters = DefaultParameters();
  return c;
}

std::optional<FieldError> Validate(const CalibrationConfig& c) {
  using vehicles::Positive;
  if (auto e = Positive("log.units.time_scale", c.log.units.time_scale)) return e;
  if (auto e = Positive("log.units.angle_scale", c.log.units.angle_scale)) return e;
  if (auto e = Positive("log.units.rpm_scale", c.log.units.rpm_scale)) return e;
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(c.log.command.coefficients[i]))
      return FieldError{"log.command.coefficients[" + std::to_string(i) + "]", "non-finite", "must be finite"};
  const auto& order = c.log.rotor_order;
  for (size_t i = 0; i < order.size(); ++i) {
    if (order[i] < 1 || order[i] > static_cast<int>(order.size()))
      return FieldError{"log.rotor_order[" + std::to_string(i) + "]", std::to_string(order[i]),
                        "must be in [1, " + std::to_string(order.size()) + "]"};
    for (size_t j = 0; j < i; ++j)
      if (order[j] == order[i])
        return FieldError{"log.rotor_order[" + std::to_string(i) + "]", std::to_string(order[i]),
                          "appears twice (each rotor once)"};
  }
  if (c.log.units.frame == LogFrame::kNedFrd && c.log.columns.quaternion[0].empty())
    return FieldError{"log.columns.quaternion", "empty", "is required with frame ned_frd (Euler angles are read in alight's Z-X-Y order only)"};
  for (int id = 0; id < kParameterCount; ++id) {
    const ParameterSpec& s = c.parameters[id];
    const std::string name = std::string("parameters.") + ParameterNames()[id];
    for (const auto& [v, what] : {std::pair{s.initial, ".initial"}, std::pair{s.lower, ".lower"}, std::pair{s.upper, ".upper"}})
      if (v && !std::isfinite(*v)) return FieldError{name + what, FormatValue(*v), "must be finite"};
    if (s.lower && s.upper && !(*s.lower < *s.upper))
      return FieldError{name + ".lower", FormatValue(*s.lower), "must be < upper (" + FormatValue(*s.upper) + ")"};
    if (s.initial && s.lower && *s.initial < *s.lower)
      return FieldError{name + ".initial", FormatValue(*s.initial), "must be >= lower (" + FormatValue(*s.lower) + ")"};
    if (s.initial && s.upper && *s.initial > *s.upper)
      return FieldError{name + ".initial", FormatValue(*s.initial), "must be <= upper (" + FormatValue(*s.upper) + ")"};
  }
  if (c.parameters[kDelay].lower && *c.parameters[kDelay].lower < 0.0)
    return FieldError{"parameters.delay.lower", FormatValue(*c.parameters[kDelay].lower), "must be >= 0 (a response cannot precede its command)"};
  if (c.log.command.kind == CommandKind::kRpm)
    for (int id : {kCommandA0, kCommandA1, kCommandA2})
      if (c.parameters[id].fit)
        return FieldError{std::string("parameters.") + ParameterNames()[id] + ".fit", "true",
                          "needs log.command.kind normalised (rpm commands need no map)"};
  if (auto e = Positive("weights.specific_force", c.sigma_specific_force)) return e;
  if (auto e = Positive("weights.angular_acceleration", c.sigma_angular_acceleration)) return e;
  if (auto e = Positive("weights.rpm", c.sigma_rpm)) return e;
  if (auto e = Positive("loss.scale", c.loss.scale)) return e;
  if (auto e = Positive("derivative_half_span", c.derivative_half_span)) return e;
  if (auto e = Positive("motor_window", c.motor_window)) return e;
  if (c.time_range && !((*c.time_range)[0] < (*c.time_range)[1]))
    return FieldError{"segments.time_range", FormatValue((*c.time_range)[0]) + ", " + FormatValue((*c.time_range)[1]),
                      "must be [start, end] with start < end"};
  if (auto e = vehicles::NonNegative("segments.min_thrust_to_weight", c.min_thrust_to_weight)) return e;
  if (!(c.saturation_margin >= 0.0 && c.saturation_margin < 0.5))
    return FieldError{"segments.saturation_margin", FormatValue(c.saturation_margin), "must be in [0, 0.5)"};
  if (c.max_iterations < 1) return FieldError{"solver.max_iterations", std::to_string(c.max_iterations), "must be >= 1"};
  if (c.threads < 1) return FieldError{"solver.threads", std::to_string(c.threads), "must be >= 1"};
  if (auto e = Positive("identifiability.max_relative_std", c.max_relative_std)) return e;
  return std::nullopt;
}

}  // namespace alight::calibration
