// InputError: a bad input file, with a one-line message naming file, line or key, value and rule.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace alight::common {

/// Thrown by every file reader; what() is "FILE:LINE: key (value) rule", ready to print. Keys and
/// values are quoted from the file as they are, so control characters in them (a line break in a
/// quoted YAML string, a CR from a CRLF file) are written as escapes to keep the message one line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(OneLine(message)) {}
  explicit InputError(const char* message) : InputError(std::string(message)) {}

 private:
  static std::string OneLine(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (const char c : s) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '\n')
        out += "\\n";
      else if (c == '\r')
        out += "\\r";
      else if (c == '\t')
        out += "\\t";
      else if (u < 0x20 || u == 0x7f) {
        char hex[5];
        std::snprintf(hex, sizeof hex, "\\x%02x", u);
        out += hex;
      } else {
        out += c;
      }
    }
    return out;
  }
};

}  // namespace alight::common
