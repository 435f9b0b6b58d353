// FieldError: what Validate() says is wrong with a parameter struct, naming the field, value and rule.
#pragma once

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

namespace alight::common {

/// A rejected parameter: `field` is a dotted path ("inertia[2]", "controller.roll.kp").
struct FieldError {
  std::string field;
  std::string value;
  std::string rule;
  /// "inertia[2] (-0.001) must be > 0"
  std::string Message() const { return field + " (" + value + ") " + rule; }
};

/// Shortest round-trip text of a number, for error messages.
inline std::string FormatValue(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// nullopt when v is finite and > 0, else "FIELD (v) must be a finite value > 0".
inline std::optional<FieldError> Positive(const std::string& field, double v) {
  if (!std::isfinite(v) || v <= 0.0) return FieldError{field, FormatValue(v), "must be a finite value > 0"};
  return std::nullopt;
}

/// nullopt when v is finite and >= 0, else "FIELD (v) must be a finite value >= 0".
inline std::optional<FieldError> NonNegative(const std::string& field, double v) {
  if (!std::isfinite(v) || v < 0.0) return FieldError{field, FormatValue(v), "must be a finite value >= 0"};
  return std::nullopt;
}

}  // namespace alight::common
