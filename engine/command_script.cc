// Command script reader.
#include "engine/command_script.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>

#include "common/csv.h"
#include "common/input_error.h"

namespace alight::engine {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
const char* kAttitudeColumns[] = {"roll_deg", "pitch_deg", "yaw_deg", "climb_rate"};

}  // namespace

const UavCommand& CommandScript::At(double time) const {
  // Tolerate the rounding of k * dt against the script's decimal times.
  const auto it = std::upper_bound(t.begin(), t.end(), time + 1e-9);
  const size_t i = (it == t.begin()) ? 0 : static_cast<size_t>(it - t.begin()) - 1;
  return commands[i];
}

CommandScript ParseCommandScript(std::istream& in, const std::string& source, const vehicles::MulticopterModel& model) {
  const int n = model.RotorCount();
  const auto& p = model.params;
  auto fail = [&](int line, const std::string& what) { throw common::InputError(source + ":" + std::to_string(line) + ": " + what); };

  std::string text;
  int line_no = 0;
  std::vector<std::string> header;
  // Skip blank and '#' lines up to the header.
  while (std::getline(in, text)) {
    ++line_no;
    const std::string t = common::Trim(text);
    if (t.empty() || t[0] == '#') continue;
    header = common::SplitCsvLine(t);
    break;
  }
  if (header.empty()) throw common::InputError(source + ": no header row (expected t, then rpm_1..rpm_" + std::to_string(n) +
                                       " or roll_deg, pitch_deg, yaw_deg, climb_rate)");

  // Map each column to its slot: -1 is t, 0..n-1 rpm, 100..103 the attitude columns.
  const std::string expected = "expected t with rpm_1..rpm_" + std::to_string(n) +
                               ", or t, roll_deg, pitch_deg, yaw_deg, climb_rate";
  std::map<std::string, int> seen;
  std::vector<int> slot(header.size());
  int rpm_columns = 0, attitude_columns = 0;
  for (size_t c = 0; c < header.size(); ++c) {
    const std::string& h = header[c];
    if (seen.count(h)) fail(line_no, "column '" + h + "' appears twice");
    seen[h] = static_cast<int>(c);
    if (h == "t") {
      slot[c] = -1;
      continue;
    }
    int k = 0;
    if (h.rfind("rpm_", 0) == 0) {
      double idx = 0;
      if (!common::ParseDouble(h.substr(4), &idx) || idx != std::floor(idx) || idx < 1)
        fail(line_no, "column '" + h + "' unknown (" + expected + ")");
      if (idx > n)
        fail(line_no, "column '" + h + "' is beyond the " + std::to_string(n) + " rotors of vehicle '" + p.name + "'");
      slot[c] = static_cast<int>(idx) - 1;
      ++rpm_columns;
      continue;
    }
    for (k = 0; k < 4; ++k)
      if (h == kAttitudeColumns[k]) break;
    if (k == 4) fail(line_no, "column '" + h + "' unknown (" + expected + ")");
    slot[c] = 100 + k;
    ++attitude_columns;
  }
  if (!seen.count("t")) fail(line_no, "header has no column 't' (" + expected + ")");
  if (rpm_columns > 0 && attitude_columns > 0)
    fail(line_no, "header mixes rpm_ and attitude columns (" + expected + ")");
  CommandScript script;
  script.kind = rpm_columns > 0 ? CommandScript::Kind::kMotorSpeeds : CommandScript::Kind::kAttitude;
  if (rpm_columns > 0 && rpm_columns != n)
    fail(line_no, "header has " + std::to_string(rpm_columns) + " rpm_ columns, vehicle '" + p.name + "' has " +
                      std::to_string(n) + " rotors");
  if (rpm_columns == 0 && attitude_columns != 4) {
    for (const char* name : kAttitudeColumns)
      if (!seen.count(name)) fail(line_no, "header has no column '" + std::string(name) + "' (" + expected + ")");
  }

  const double max_tilt = p.controller.max_tilt_deg;
  while (std::getline(in, text)) {
    ++line_no;
    const std::string trimmed = common::Trim(text);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const auto fields = common::SplitCsvLine(trimmed);
    if (fields.size() != header.size())
      fail(line_no, "row has " + std::to_string(fields.size()) + " values, the header has " +
                        std::to_string(header.size()));
    double t = 0.0;
    Eigen::VectorXd rpm(n);
    vehicles::AttitudeCommand att;
    for (size_t c = 0; c < fields.size(); ++c) {
      double value = 0.0;
      if (!common::ParseDouble(fields[c], &value) || !std::isfinite(value))
        fail(line_no, header[c] + " (" + fields[c] + ") must be a finite number");
      const std::string v = fields[c];
      const int s = slot[c];
      if (s == -1) {
        if (value < 0.0) fail(line_no, "t (" + v + ") must be >= 0");
        if (!script.t.empty() && value <= script.t.back())
          fail(line_no, "t (" + v + ") must be greater than the previous row's (" + common::FormatValue(script.t.back()) + ")");
        t = value;
      } else if (s < 100) {
        if (value < 0.0 || value > p.rpm_max)
          fail(line_no, header[c] + " (" + v + ") must be in [0, rpm_max " + common::FormatValue(p.rpm_max) + "] of vehicle '" + p.name + "'");
        rpm[s] = value;
      } else if (s == 100 || s == 101) {
        if (std::abs(value) > max_tilt)
          fail(line_no, header[c] + " (" + v + ") must be within +-" + common::FormatValue(max_tilt) +
                            " (controller.max_tilt_deg of vehicle '" + p.name + "')");
        (s == 100 ? att.roll : att.pitch) = value * kDegToRad;
      } else if (s == 102) {
        att.yaw = value * kDegToRad;
      } else {
        att.climb_rate = value;
      }
    }
    script.t.push_back(t);
    script.commands.push_back(script.kind == CommandScript::Kind::kMotorSpeeds ? UavCommand::MotorSpeeds(rpm)
                                                                                : UavCommand::Attitude(att));
  }
  if (script.t.empty()) throw common::InputError(source + ": no command rows after the header");
  return script;
}

CommandScript LoadCommandScript(const std::string& path, const vehicles::MulticopterModel& model) {
  std::ifstream in(path);
  if (!in) throw common::InputError(path + ": cannot open the command script");
  return ParseCommandScript(in, path, model);
}

}  // namespace alight::engine
