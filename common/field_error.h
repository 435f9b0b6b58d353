// FieldError: what Validate() says is wrong with a parameter struct, naming the field, value and rule.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

namespace alight::common {

/// A rejected parameter: `field` is a dotted path ("inertia[2]", "controller.roll.kp").
struct FieldError {
  std::string field;
  std::string value;
  std::string rule;
  /// `value` is the field's own value (a range rule), not a description built from it: a file reader
  /// may show the text it read for the field instead ("1e3" rather than "1000").
  bool own_value = false;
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

/// nullopt when lo <= v <= hi (lo < v when lo_open), else "FIELD (v) must be in [lo, hi]" ("must be
/// >= lo" without an upper bound, "must be <= hi" without a lower one), as the field's own value.
inline std::optional<FieldError> InRange(const std::string& field, double v, double lo, double hi,
                                         bool lo_open = false) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const bool bad_lo = lo_open ? !(v > lo) : !(v >= lo);
  if (!bad_lo && !(v > hi)) return std::nullopt;
  std::string rule;
  if (hi == kInf)
    rule = std::string("must be ") + (lo_open ? "> " : ">= ") + FormatValue(lo);
  else if (lo == -kInf)
    rule = "must be <= " + FormatValue(hi);
  else
    rule = std::string("must be in ") + (lo_open ? "(" : "[") + FormatValue(lo) + ", " + FormatValue(hi) + "]";
  return FieldError{field, FormatValue(v), rule, true};
}

/// nullopt when lo <= v <= hi, else "FIELD (v) must be an integer in [lo, hi]", as the field's own value.
inline std::optional<FieldError> IntegerInRange(const std::string& field, int v, int lo, int hi) {
  if (v >= lo && v <= hi) return std::nullopt;
  return FieldError{field, std::to_string(v),
                    "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", true};
}

/// InRange for each element of a vector (anything with size() and []), named "FIELD[i]".
template <class Vector>
std::optional<FieldError> EachInRange(const std::string& field, const Vector& v, double lo, double hi) {
  for (int i = 0; i < static_cast<int>(v.size()); ++i)
    if (auto e = InRange(field + "[" + std::to_string(i) + "]", v[i], lo, hi)) return e;
  return std::nullopt;
}

/// A [low, high] pair: each in [lo, hi], then "FIELD (low, high) needs low <= high".
inline std::optional<FieldError> OrderedRange(const std::string& field, double low, double high, double lo, double hi) {
  if (auto e = InRange(field + "[0]", low, lo, hi)) return e;
  if (auto e = InRange(field + "[1]", high, lo, hi)) return e;
  if (low > high) return FieldError{field, FormatValue(low) + ", " + FormatValue(high), "needs low <= high", true};
  return std::nullopt;
}

}  // namespace alight::common
