// LogConfig validation.
#include "logs/log_config.h"

#include <cmath>

namespace alight::logs {

std::optional<common::FieldError> Validate(const LogConfig& c) {
  if (auto e = common::Positive("units.time_scale", c.units.time_scale)) return e;
  if (auto e = common::Positive("units.angle_scale", c.units.angle_scale)) return e;
  if (auto e = common::Positive("units.rpm_scale", c.units.rpm_scale)) return e;
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(c.command.coefficients[i]))
      return common::FieldError{"command.coefficients[" + std::to_string(i) + "]", "non-finite", "must be finite"};
  for (int i = 0; i < 2; ++i)
    if (auto e = common::Positive("command.pwm_range[" + std::to_string(i) + "]", c.command.pwm_range[i])) return e;
  if (!(c.command.pwm_range[0] < c.command.pwm_range[1]))
    return common::FieldError{
        "command.pwm_range",
        common::FormatValue(c.command.pwm_range[0]) + ", " + common::FormatValue(c.command.pwm_range[1]),
        "must be [min, max] in us with min < max"};
  const auto& order = c.rotor_order;
  for (size_t i = 0; i < order.size(); ++i) {
    if (order[i] < 1 || order[i] > static_cast<int>(order.size()))
      return common::FieldError{"rotor_order[" + std::to_string(i) + "]", std::to_string(order[i]),
                                "must be in [1, " + std::to_string(order.size()) + "]"};
    for (size_t j = 0; j < i; ++j)
      if (order[j] == order[i])
        return common::FieldError{"rotor_order[" + std::to_string(i) + "]", std::to_string(order[i]),
                                  "appears twice (each rotor once)"};
  }
  if (c.units.frame == LogFrame::kNedFrd && c.columns.quaternion[0].empty())
    return common::FieldError{"columns.quaternion", "empty",
                              "is required with frame ned_frd (Euler angles are read in alight's Z-X-Y order only)"};
  return std::nullopt;
}

}  // namespace alight::logs
