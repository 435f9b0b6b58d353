// CalibrationConfig defaults, parameter names and validation.
#include "calibration/calibration_config.h"

#include <cmath>

namespace alight::calibration {

using common::FieldError;
using common::FormatValue;

const std::array<const char*, kParameterCount>& ParameterNames() {
  static const std::array<const char*, kParameterCount> names = {
      "k_thrust",        "k_moment", "mass",       "inertia_x",  "inertia_y",  "inertia_z",
      "drag_x",          "drag_y",   "drag_z",     "rotor_drag", "hub_height", "motor_gain",
      "motor_gain_down", "delay",    "command_a0", "command_a1", "command_a2"};
  return names;
}

const std::array<const char*, kParameterCount>& ParameterUnits() {
  static const std::array<const char*, kParameterCount> units = {
      "N/rpm^2",     "N m/rpm^2", "kg",  "kg m^2", "kg m^2", "kg m^2", "N/(m/s)", "N/(m/s)", "N/(m/s)",
      "N/(rpm m/s)", "m",         "1/s", "1/s",    "s",      "rpm",    "rpm",     "rpm"};
  return units;
}

std::array<ParameterSpec, kParameterCount> DefaultParameters() {
  std::array<ParameterSpec, kParameterCount> p{};
  for (int id : {kKThrust, kKMoment, kInertiaX, kInertiaY, kInertiaZ, kMotorGain}) p[id].fit = true;
  // Physical bounds: what no fit may cross.
  for (int id : {kKThrust, kMass, kInertiaX, kInertiaY, kInertiaZ, kMotorGain, kMotorGainDown}) p[id].lower = 0.0;
  for (int id : {kDragX, kDragY, kDragZ, kRotorDrag, kKMoment, kDelay}) p[id].lower = 0.0;
  p[kDelay].upper = 0.5;
  return p;
}

CalibrationConfig DefaultCalibrationConfig() {
  CalibrationConfig c;
  c.parameters = DefaultParameters();
  return c;
}

std::optional<common::FieldError> Validate(const CalibrationConfig& c) {
  if (auto e = logs::Validate(c.log)) {
    e->field = "log." + e->field;
    return e;
  }
  for (int id = 0; id < kParameterCount; ++id) {
    const ParameterSpec& s = c.parameters[id];
    const std::string name = std::string("parameters.") + ParameterNames()[id];
    for (const auto& [v, what] :
         {std::pair{s.initial, ".initial"}, std::pair{s.lower, ".lower"}, std::pair{s.upper, ".upper"}})
      if (v && !std::isfinite(*v)) return common::FieldError{name + what, common::FormatValue(*v), "must be finite"};
    if (s.lower && s.upper && !(*s.lower < *s.upper))
      return common::FieldError{name + ".lower", common::FormatValue(*s.lower),
                                "must be < upper (" + common::FormatValue(*s.upper) + ")"};
    if (s.initial && s.lower && *s.initial < *s.lower)
      return common::FieldError{name + ".initial", common::FormatValue(*s.initial),
                                "must be >= lower (" + common::FormatValue(*s.lower) + ")"};
    if (s.initial && s.upper && *s.initial > *s.upper)
      return common::FieldError{name + ".initial", common::FormatValue(*s.initial),
                                "must be <= upper (" + common::FormatValue(*s.upper) + ")"};
  }
  if (c.parameters[kDelay].lower && *c.parameters[kDelay].lower < 0.0)
    return common::FieldError{"parameters.delay.lower", common::FormatValue(*c.parameters[kDelay].lower),
                              "must be >= 0 (a response cannot precede its command)"};
  if (auto e = common::Positive("weights.specific_force", c.sigma_specific_force)) return e;
  if (auto e = common::Positive("weights.angular_acceleration", c.sigma_angular_acceleration)) return e;
  if (auto e = common::Positive("weights.rpm", c.sigma_rpm)) return e;
  if (auto e = common::Positive("loss.scale", c.loss.scale)) return e;
  if (auto e = common::Positive("derivative_half_span", c.derivative_half_span)) return e;
  if (auto e = common::Positive("motor_window", c.motor_window)) return e;
  if (c.time_range && !((*c.time_range)[0] < (*c.time_range)[1]))
    return common::FieldError{"segments.time_range",
                              common::FormatValue((*c.time_range)[0]) + ", " + common::FormatValue((*c.time_range)[1]),
                              "must be [start, end] with start < end"};
  if (auto e = common::NonNegative("segments.min_thrust_to_weight", c.min_thrust_to_weight)) return e;
  if (!(c.saturation_margin >= 0.0 && c.saturation_margin < 0.5))
    return common::FieldError{"segments.saturation_margin", common::FormatValue(c.saturation_margin),
                              "must be in [0, 0.5)"};
  if (c.max_iterations < 1)
    return common::FieldError{"solver.max_iterations", std::to_string(c.max_iterations), "must be >= 1"};
  if (c.threads < 1) return common::FieldError{"solver.threads", std::to_string(c.threads), "must be >= 1"};
  if (auto e = common::Positive("identifiability.max_relative_std", c.max_relative_std)) return e;
  if (auto e = common::Positive("uncertainty.window", c.uncertainty_window)) return e;
  if (auto e = common::Positive("uncertainty.model_error_sigmas", c.model_error_sigmas)) return e;
  return std::nullopt;
}

}  // namespace alight::calibration
