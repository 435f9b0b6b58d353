// Rotor layouts, validation and compilation of multicopter parameters.
#include "vehicles/multicopter.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace alight::vehicles {
namespace {

std::vector<Rotor> Ring(int n, double first_deg, double radius) {
  std::vector<Rotor> rotors(n);
  for (int i = 0; i < n; ++i) {
    const double a = (first_deg + 360.0 * i / n) * std::numbers::pi / 180.0;
    // Snap the 1e-17 residue of cos(90 deg) to zero so the plus mixer is exactly equation (8).
    auto snap = [radius](double c) { return std::abs(c) < 1e-12 ? 0.0 : radius * c; };
    rotors[i].p_B = Eigen::Vector3d(snap(std::cos(a)), snap(std::sin(a)), 0.0);
    rotors[i].spin = (i % 2 == 0) ? 1 : -1;
  }
  return rotors;
}

std::optional<common::FieldError> ValidatePid(const std::string& field, const PidGains& g) {
  if (auto e = common::NonNegative(field + ".kp", g.kp)) return e;
  if (auto e = common::NonNegative(field + ".ki", g.ki)) return e;
  if (auto e = common::NonNegative(field + ".kd", g.kd)) return e;
  if (auto e = common::NonNegative(field + ".i_limit", g.i_limit)) return e;
  if (auto e = common::NonNegative(field + ".out_limit", g.out_limit)) return e;
  return std::nullopt;
}

std::optional<common::FieldError> ValidateController(const ControllerParams& c) {
  if (auto e = ValidatePid("controller.roll", c.roll)) return e;
  if (auto e = ValidatePid("controller.pitch", c.pitch)) return e;
  if (auto e = ValidatePid("controller.yaw", c.yaw)) return e;
  if (auto e = common::NonNegative("controller.climb_kp", c.climb_kp)) return e;
  if (auto e = common::NonNegative("controller.climb_ki", c.climb_ki)) return e;
  if (auto e = common::NonNegative("controller.climb_i_limit", c.climb_i_limit)) return e;
  if (auto e = common::NonNegative("controller.altitude_kp", c.altitude_kp)) return e;
  if (!std::isfinite(c.max_tilt_deg) || c.max_tilt_deg <= 0.0 || c.max_tilt_deg >= 80.0)
    return common::FieldError{"controller.max_tilt_deg", common::FormatValue(c.max_tilt_deg), "must be in (0, 80)"};
  return std::nullopt;
}

}  // namespace

std::optional<FrameType> ParseFrameType(const std::string& name) { return common::FromName(kFrameTypeNames, name); }

std::string FrameTypeName(FrameType frame) { return std::string(common::NameOf(kFrameTypeNames, frame)); }

std::vector<Rotor> RotorLayout(const MulticopterParams& params) {
  switch (params.frame) {
    case FrameType::kPlus: return Ring(4, 0.0, params.arm_length);
    case FrameType::kX: return Ring(4, 45.0, params.arm_length);
    case FrameType::kHexaX: return Ring(6, 30.0, params.arm_length);
    case FrameType::kCustom: return params.rotors;
  }
  return {};
}

std::optional<common::FieldError> Validate(const MulticopterParams& p) {
  if (auto e = common::Positive("mass", p.mass)) return e;
  if (auto e = common::Positive("arm_length", p.arm_length)) return e;
  for (int i = 0; i < 3; ++i)
    if (auto e = common::Positive("inertia[" + std::to_string(i) + "]", p.inertia[i])) return e;
  // A real body's principal moments obey the triangle inequality.
  for (int i = 0; i < 3; ++i) {
    const double others = p.inertia[(i + 1) % 3] + p.inertia[(i + 2) % 3];
    if (p.inertia[i] > others * (1.0 + 1e-9))
      return common::FieldError{
          "inertia[" + std::to_string(i) + "]", common::FormatValue(p.inertia[i]),
          "must be <= the sum of the other two moments (" + common::FormatValue(others) + ") for a physical body"};
  }
  if (auto e = common::Positive("k_thrust", p.k_thrust)) return e;
  if (auto e = common::NonNegative("k_moment", p.k_moment)) return e;
  if (auto e = common::Positive("motor_gain", p.motor_gain)) return e;
  if (auto e = common::NonNegative("rpm_min", p.rpm_min)) return e;
  if (auto e = common::Positive("rpm_max", p.rpm_max)) return e;
  if (p.rpm_min >= p.rpm_max)
    return common::FieldError{"rpm_min", common::FormatValue(p.rpm_min),
                              "must be < rpm_max (" + common::FormatValue(p.rpm_max) + ")"};
  for (int i = 0; i < 3; ++i)
    if (auto e = common::NonNegative("drag.linear[" + std::to_string(i) + "]", p.drag_linear[i])) return e;
  if (auto e = common::NonNegative("rotor_drag", p.rotor_drag)) return e;
  if (!std::isfinite(p.hub_height) || std::abs(p.hub_height) > p.arm_length)
    return common::FieldError{"hub_height", common::FormatValue(p.hub_height),
                              "must be a finite value within +-arm_length (" + common::FormatValue(p.arm_length) + ")"};
  if (p.frame == FrameType::kCustom) {
    if (p.rotors.size() < 3)
      return common::FieldError{"rotors", std::to_string(p.rotors.size()) + " rotors",
                                "a custom frame needs at least 3"};
    for (size_t i = 0; i < p.rotors.size(); ++i) {
      const std::string f = "rotors[" + std::to_string(i) + "]";
      if (!p.rotors[i].p_B.allFinite()) return common::FieldError{f + ".position", "non-finite", "must be finite"};
      if (p.rotors[i].spin != 1 && p.rotors[i].spin != -1)
        return common::FieldError{f + ".spin", std::to_string(p.rotors[i].spin), "must be +1 or -1"};
    }
  } else if (!p.rotors.empty()) {
    return common::FieldError{"rotors", std::to_string(p.rotors.size()) + " rotors",
                              "is only allowed with frame: custom (frame is " + FrameTypeName(p.frame) + ")"};
  }
  // The vehicle must be able to hover inside its motor range.
  const double n = static_cast<double>(RotorLayout(p).size());
  const double hover = std::sqrt(p.mass * kGravity / (n * p.k_thrust));
  if (hover >= p.rpm_max)
    return common::FieldError{"mass", common::FormatValue(p.mass),
                              "needs a hover speed of " + common::FormatValue(std::round(hover)) +
                                  " rpm, not below rpm_max (" + common::FormatValue(p.rpm_max) + ")"};
  if (hover <= p.rpm_min)
    return common::FieldError{"mass", common::FormatValue(p.mass),
                              "needs a hover speed of " + common::FormatValue(std::round(hover)) +
                                  " rpm, not above rpm_min (" + common::FormatValue(p.rpm_min) + ")"};
  return ValidateController(p.controller);
}

MulticopterModel Compile(const MulticopterParams& params) {
  if (auto e = Validate(params)) throw std::invalid_argument(e->Message());
  MulticopterModel m;
  m.params = params;
  m.rotors = RotorLayout(params);
  const int n = m.RotorCount();
  m.mixer.resize(n, 4);
  for (int i = 0; i < n; ++i) {
    m.mixer(i, 0) = 1.0;
    m.mixer(i, 1) = m.rotors[i].p_B.y() / params.arm_length;
    m.mixer(i, 2) = -m.rotors[i].p_B.x() / params.arm_length;
    m.mixer(i, 3) = m.rotors[i].spin;
  }
  m.hover_rpm = std::sqrt(params.mass * kGravity / (n * params.k_thrust));
  return m;
}

}  // namespace alight::vehicles
