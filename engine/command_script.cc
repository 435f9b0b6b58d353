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

// Column slots (ScriptParser::MapColumns).
constexpr int kTimeSlot = -1;
constexpr int kRollSlot = 100, kPitchSlot = 101, kYawSlot = 102;

/// Reads one script: the header (each column mapped to its slot), its checks, then the rows. Every message
/// names the source and the line being read.
class ScriptParser {
 public:
  ScriptParser(std::istream& in, const std::string& source, const vehicles::MulticopterModel& model)
      : in_(in),
        source_(source),
        n_(model.RotorCount()),
        p_(model.params),
        expected_("expected t with rpm_1..rpm_" + std::to_string(n_) +
                  ", or t, roll_deg, pitch_deg, yaw_deg, climb_rate") {}

  CommandScript Parse() {
    ReadHeader();
    MapColumns();
    CheckColumns();
    ReadRows();
    if (script_.t.empty()) throw common::InputError(source_ + ": no command rows after the header");
    return std::move(script_);
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw common::InputError(source_ + ":" + std::to_string(line_no_) + ": " + what);
  }

  /// Skip blank and '#' lines up to the header.
  void ReadHeader() {
    std::string text;
    while (std::getline(in_, text)) {
      ++line_no_;
      const std::string t = common::Trim(text);
      if (t.empty() || t[0] == '#') continue;
      header_ = common::SplitCsvLine(t);
      break;
    }
    if (header_.empty())
      throw common::InputError(source_ + ": no header row (expected t, then rpm_1..rpm_" + std::to_string(n_) +
                               " or roll_deg, pitch_deg, yaw_deg, climb_rate)");
  }

  /// Map each column to its slot: -1 is t, 0..n-1 rpm, 100..103 the attitude columns.
  void MapColumns() {
    slot_.resize(header_.size());
    for (size_t c = 0; c < header_.size(); ++c) {
      const std::string& h = header_[c];
      if (seen_.count(h)) Fail("column '" + h + "' appears twice");
      seen_[h] = static_cast<int>(c);
      if (h == "t") {
        slot_[c] = kTimeSlot;
      } else if (h.rfind("rpm_", 0) == 0) {
        slot_[c] = RotorSlot(h);
        ++rpm_columns_;
      } else {
        slot_[c] = AttitudeSlot(h);
        ++attitude_columns_;
      }
    }
  }

  /// The slot of column "rpm_K": K - 1.
  int RotorSlot(const std::string& h) const {
    double idx = 0;
    if (!common::ParseDouble(h.substr(4), &idx) || idx != std::floor(idx) || idx < 1)
      Fail("column '" + h + "' unknown (" + expected_ + ")");
    if (idx > n_)
      Fail("column '" + h + "' is beyond the " + std::to_string(n_) + " rotors of vehicle '" + p_.name + "'");
    return static_cast<int>(idx) - 1;
  }

  /// The slot of an attitude column: 100 + its place in kAttitudeColumns.
  int AttitudeSlot(const std::string& h) const {
    int k = 0;
    for (k = 0; k < 4; ++k)
      if (h == kAttitudeColumns[k]) break;
    if (k == 4) Fail("column '" + h + "' unknown (" + expected_ + ")");
    return kRollSlot + k;
  }

  /// The header as a whole: t, and either every rotor's rpm_ column or the four attitude columns.
  void CheckColumns() {
    if (!seen_.count("t")) Fail("header has no column 't' (" + expected_ + ")");
    if (rpm_columns_ > 0 && attitude_columns_ > 0) Fail("header mixes rpm_ and attitude columns (" + expected_ + ")");
    script_.kind = rpm_columns_ > 0 ? CommandScript::Kind::kMotorSpeeds : CommandScript::Kind::kAttitude;
    if (rpm_columns_ > 0 && rpm_columns_ != n_)
      Fail("header has " + std::to_string(rpm_columns_) + " rpm_ columns, vehicle '" + p_.name + "' has " +
           std::to_string(n_) + " rotors");
    if (rpm_columns_ == 0 && attitude_columns_ != 4) {
      for (const char* name : kAttitudeColumns)
        if (!seen_.count(name)) Fail("header has no column '" + std::string(name) + "' (" + expected_ + ")");
    }
  }

  /// The rows after the header, blank and '#' lines skipped.
  void ReadRows() {
    std::string text;
    while (std::getline(in_, text)) {
      ++line_no_;
      const std::string trimmed = common::Trim(text);
      if (trimmed.empty() || trimmed[0] == '#') continue;
      ReadRow(common::SplitCsvLine(trimmed));
    }
  }

  /// One row: every value checked against its column's rule, then its command appended.
  void ReadRow(const std::vector<std::string>& fields) {
    if (fields.size() != header_.size())
      Fail("row has " + std::to_string(fields.size()) + " values, the header has " + std::to_string(header_.size()));
    double t = 0.0;
    Eigen::VectorXd rpm(n_);
    vehicles::AttitudeCommand att;
    for (size_t c = 0; c < fields.size(); ++c) {
      double value = 0.0;
      if (!common::ParseDouble(fields[c], &value) || !std::isfinite(value))
        Fail(header_[c] + " (" + fields[c] + ") must be a finite number");
      const std::string v = fields[c];
      const int s = slot_[c];
      if (s == kTimeSlot) {
        if (value < 0.0) Fail("t (" + v + ") must be >= 0");
        if (!script_.t.empty() && value <= script_.t.back())
          Fail("t (" + v + ") must be greater than the previous row's (" + common::FormatValue(script_.t.back()) + ")");
        t = value;
      } else if (s < kRollSlot) {
        if (value < 0.0 || value > p_.rpm_max)
          Fail(header_[c] + " (" + v + ") must be in [0, rpm_max " + common::FormatValue(p_.rpm_max) +
               "] of vehicle '" + p_.name + "'");
        rpm[s] = value;
      } else {
        StoreAttitude(c, v, value, &att);
      }
    }
    script_.t.push_back(t);
    script_.commands.push_back(script_.kind == CommandScript::Kind::kMotorSpeeds ? UavCommand::MotorSpeeds(rpm)
                                                                                 : UavCommand::Attitude(att));
  }

  /// Column c's value (text v) into the attitude command; roll and pitch within the vehicle's max tilt.
  void StoreAttitude(size_t c, const std::string& v, double value, vehicles::AttitudeCommand* att) const {
    const int s = slot_[c];
    const double max_tilt = p_.controller.max_tilt_deg;
    if (s == kRollSlot || s == kPitchSlot) {
      if (std::abs(value) > max_tilt)
        Fail(header_[c] + " (" + v + ") must be within +-" + common::FormatValue(max_tilt) +
             " (controller.max_tilt_deg of vehicle '" + p_.name + "')");
      (s == kRollSlot ? att->roll : att->pitch) = value * kDegToRad;
    } else if (s == kYawSlot) {
      att->yaw = value * kDegToRad;
    } else {
      att->climb_rate = value;
    }
  }

  std::istream& in_;
  const std::string& source_;
  const int n_;
  const vehicles::MulticopterParams& p_;
  const std::string expected_;
  int line_no_ = 0;
  std::vector<std::string> header_;
  std::map<std::string, int> seen_;
  std::vector<int> slot_;
  int rpm_columns_ = 0, attitude_columns_ = 0;
  CommandScript script_;
};

}  // namespace

const UavCommand& CommandScript::At(double time) const {
  // Tolerate the rounding of k * dt against the script's decimal times.
  const auto it = std::upper_bound(t.begin(), t.end(), time + 1e-9);
  const size_t i = (it == t.begin()) ? 0 : static_cast<size_t>(it - t.begin()) - 1;
  return commands[i];
}

CommandScript ParseCommandScript(std::istream& in, const std::string& source, const vehicles::MulticopterModel& model) {
  return ScriptParser(in, source, model).Parse();
}

CommandScript LoadCommandScript(const std::string& path, const vehicles::MulticopterModel& model) {
  std::ifstream in(path);
  if (!in) throw common::InputError(path + ": cannot open the command script");
  return ParseCommandScript(in, path, model);
}

}  // namespace alight::engine
