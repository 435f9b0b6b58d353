// Log summaries: topics and rates of a ULog, columns of a CSV, and which FlightData channels and fits
// they support.
#include "logs/log_info.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>

#include "common/csv.h"
#include "common/field_error.h"
#include "common/input_error.h"
#include "logs/csv_log.h"
#include "logs/ulog_flight_data.h"

namespace alight::logs {
namespace {

const char* const kChannels[] = {"p_W", "v_W", "q_WB", "w_B", "acc_B", "rpm", "command", "battery_v", "armed"};

// Samples with some finite value (a position with z valid but not x, y counts).
template <typename V>
size_t CountFinite(const std::vector<V>& v) {
  size_t n = 0;
  for (const V& x : v) {
    if constexpr (std::is_same_v<V, double>)
      n += std::isfinite(x);
    else if constexpr (std::is_same_v<V, Eigen::Quaterniond>)
      n += x.coeffs().allFinite();
    else
      n += x.array().isFinite().any();
  }
  return n;
}

// Samples with every value finite.
template <typename V>
size_t CountAllFinite(const std::vector<V>& v) {
  size_t n = 0;
  for (const V& x : v) n += x.allFinite();
  return n;
}

// Which fits the channels support, and what each lacks.
std::vector<std::string> Usable(const LogSummary& s) {
  std::set<std::string> have;
  for (const auto& c : s.channels)
    if (c.present) have.insert(c.channel);
  const auto has = [&](const char* c) { return have.count(c) > 0; };
  std::vector<std::string> out;
  const bool motors = has("command") || has("rpm");
  if (has("rpm") && has("command"))
    out.push_back("motor lag (motor_gain): rpm against command");
  else if (has("command"))
    out.push_back("motor lag (motor_gain): no rpm, so the fit has commands only (lag seen through the body rates)");
  else
    out.push_back("motor lag (motor_gain): not possible (no motor commands)");
  if (motors && has("acc_B"))
    out.push_back("thrust (k_thrust, mass): specific force acc_B against the motors");
  else if (motors && has("v_W"))
    out.push_back("thrust (k_thrust, mass): from v_W (no accelerometer)");
  else
    out.push_back("thrust (k_thrust, mass): not possible (needs motors and acc_B or v_W)");
  if (motors && has("w_B"))
    out.push_back("moments (inertia, k_moment, arm): body rates w_B against the motors");
  else
    out.push_back("moments (inertia, k_moment, arm): not possible (needs motors and w_B)");
  if (has("v_W") && has("q_WB"))
    out.push_back("drag: v_W with q_WB");
  else
    out.push_back("drag: not possible (needs v_W and q_WB)");
  if (!has("battery_v")) out.push_back("battery: no voltage (thrust sag with battery voltage not modelled)");
  if (!has("armed")) out.push_back("armed: unknown (every sample taken as armed)");
  return out;
}

void ChannelsFromFlightData(const FlightData& d, const std::vector<std::string>& notes, LogSummary* s) {
  const double span = d.duration();
  const auto add = [&](const char* name, size_t size, size_t finite) {
    LogChannelSummary c;
    c.channel = name;
    c.present = size > 0 && finite > 0;
    for (const std::string& n : notes)
      if (n.rfind(std::string(name) + ": ", 0) == 0) c.source = n.substr(std::strlen(name) + 2);
    if (c.present) {
      // The source's own rate when the note gives it, else the rate of the samples that are filled.
      const size_t hz = c.source.find(" Hz)");
      const size_t comma = c.source.rfind(", ", hz);
      if (hz != std::string::npos && comma != std::string::npos)
        c.rate_hz = std::atof(c.source.c_str() + comma + 2);
      else if (span > 0)
        c.rate_hz = finite / span;
    }
    s->channels.push_back(c);
  };
  add("p_W", d.p_W.size(), CountFinite(d.p_W));
  if (CountAllFinite(d.p_W) < CountFinite(d.p_W)) s->channels.back().source += "; some axes invalid (NaN) in places";
  add("v_W", d.v_W.size(), CountFinite(d.v_W));
  if (CountAllFinite(d.v_W) < CountFinite(d.v_W)) s->channels.back().source += "; some axes invalid (NaN) in places";
  add("q_WB", d.q_WB.size(), CountFinite(d.q_WB));
  add("w_B", d.w_B.size(), CountFinite(d.w_B));
  add("acc_B", d.acc_B.size(), CountFinite(d.acc_B));
  add("rpm", d.rpm.size(), CountFinite(d.rpm));
  add("command", d.command.size(), CountFinite(d.command));
  add("battery_v", d.battery_v.size(), CountFinite(d.battery_v));
  add("armed", d.armed.size(), d.armed.size());
}

}  // namespace

LogSummary SummariseUlog(const Ulog& log) {
  LogSummary s;
  s.path = log.source;
  s.format = "ulog";
  s.version = log.version;
  s.duration_s = (static_cast<double>(log.last_timestamp) - static_cast<double>(log.start_timestamp)) * 1e-6;
  for (const UlogTopic& t : log.topics) {
    if (t.size() == 0) continue;
    LogTopicSummary ts{t.name, t.multi_id, t.size(), 0.0};
    const auto stamps = t.Timestamps();
    if (stamps.size() >= 2 && stamps.back() > stamps.front())
      ts.rate_hz = (stamps.size() - 1) / ((stamps.back() - stamps.front()) * 1e-6);
    s.topics.push_back(ts);
  }
  s.info_keys = log.info.size();
  s.info_multiple_keys = log.info_multiple.size();
  s.parameters = log.parameters.size();
  s.parameter_changes = log.parameter_changes.size();
  s.default_parameters = log.default_parameters.size();
  s.dropouts = log.dropouts.size();
  for (const auto& d : log.dropouts) s.dropout_total_s += d.duration_ms * 1e-3;
  s.logged_messages = log.logged.size();
  s.warnings = log.warnings;
  try {
    std::vector<std::string> notes;
    const FlightData d = FlightDataFromUlog(log, {}, &notes);
    s.rotors = d.rotors;
    ChannelsFromFlightData(d, notes, &s);
    s.notes = notes;
  } catch (const common::InputError& e) {
    for (const char* c : kChannels) s.channels.push_back({c, false, "no time base", 0});
    s.notes.push_back(e.what());
  }
  s.usable = Usable(s);
  return s;
}

LogSummary SummariseCsvLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw common::InputError(path + ": cannot open");
  LogSummary s;
  s.path = path;
  s.format = "csv";
  std::string line;
  if (!std::getline(in, line)) throw common::InputError(path + ":1: no header row");
  s.columns = common::SplitCsvLine(line);
  int t_col = -1;
  for (size_t i = 0; i < s.columns.size(); ++i)
    if (s.columns[i] == "t") t_col = static_cast<int>(i);
  if (t_col < 0) throw common::InputError(path + ":1: column 't' (missing) is required");
  double first = NAN, last = NAN;
  size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (common::Trim(line).empty()) continue;
    const std::vector<std::string> f = common::SplitCsvLine(line);
    double t;
    if (static_cast<int>(f.size()) <= t_col || !common::ParseDouble(f[t_col], &t))
      throw common::InputError(path + ":" + std::to_string(line_no) + ": column 't' (" +
                               (static_cast<int>(f.size()) > t_col ? f[t_col] : std::string("missing")) +
                               ") must be a number");
    if (s.rows == 0) first = t;
    last = t;
    ++s.rows;
  }
  s.duration_s = s.rows ? last - first : 0;
  const double rate = s.rows >= 2 && s.duration_s > 0 ? (s.rows - 1) / s.duration_s : 0;
  const std::set<std::string> cols(s.columns.begin(), s.columns.end());
  const auto group = [&](const char* channel, std::vector<std::string> names) {
    bool all = true;
    std::string list;
    for (const auto& n : names) {
      all = all && cols.count(n);
      list += (list.empty() ? "" : ",") + n;
    }
    s.channels.push_back({channel, all, all ? list : "missing (" + list + ")", all ? rate : 0});
  };
  group("p_W", {"x", "y", "z"});
  group("v_W", {"vx", "vy", "vz"});
  group("q_WB", {"qw", "qx", "qy", "qz"});
  group("w_B", {"p", "q", "r"});
  group("acc_B", {"acc_x", "acc_y", "acc_z"});
  int rpm = 0, rpm_cmd = 0;
  while (cols.count("rpm_" + std::to_string(rpm + 1))) ++rpm;
  while (cols.count("rpm_cmd_" + std::to_string(rpm_cmd + 1))) ++rpm_cmd;
  s.rotors = std::max(rpm, rpm_cmd);
  s.channels.push_back(
      {"rpm", rpm > 0, rpm ? "rpm_1..rpm_" + std::to_string(rpm) : "missing (rpm_1..)", rpm ? rate : 0});
  s.channels.push_back({"command", rpm_cmd > 0,
                        rpm_cmd ? "rpm_cmd_1..rpm_cmd_" + std::to_string(rpm_cmd) + " [rpm]" : "missing (rpm_cmd_1..)",
                        rpm_cmd ? rate : 0});
  group("battery_v", {"battery_v"});
  group("armed", {"armed"});
  s.usable = Usable(s);
  return s;
}

namespace {

// "a, b, c" of the non-empty names.
template <typename C>
std::string Names(const C& names) {
  std::string s;
  for (const auto& n : names)
    if (!n.empty()) s += (s.empty() ? "" : ",") + n;
  return s;
}

}  // namespace

LogSummary SummariseCsvLog(const std::string& path, const LogConfig& config, const std::string& config_path) {
  const FlightData d = ReadCsvLog(path, config);
  LogSummary s;
  s.path = path;
  s.format = "csv";
  s.config = config_path;
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  for (const std::string& c : common::SplitCsvLine(header)) s.columns.push_back(common::Trim(c));
  s.rows = d.size();
  s.duration_s = d.duration();
  const double rate = s.rows >= 2 && s.duration_s > 0 ? double(s.rows - 1) / s.duration_s : 0.0;
  const ColumnMap& m = config.columns;
  const bool ned = config.units.frame == LogFrame::kNedFrd;
  auto add = [&](const char* channel, size_t finite, const std::string& columns, const std::string& how) {
    const bool present = finite > 0;
    s.channels.push_back({channel, present,
                          present ? columns + how : "missing" + (columns.empty() ? "" : " (" + columns + ")"),
                          present ? rate : 0.0});
  };
  const std::string frame = ned ? " (NED/FRD, converted)" : "";
  add("p_W", CountFinite(d.p_W), Names(m.position), frame);
  add("v_W", CountFinite(d.v_W), Names(m.velocity), frame);
  add("q_WB", CountFinite(d.q_WB), m.quaternion[0].empty() ? Names(m.euler) : Names(m.quaternion), frame);
  add("w_B", CountFinite(d.w_B), Names(m.rates), frame);
  add("acc_B", CountFinite(d.acc_B), Names(m.acc), frame);
  const std::string rotors = std::to_string(d.rotors);
  add("rpm", CountFinite(d.rpm), m.rpm.empty() ? "rpm_1..rpm_" + rotors : Names(m.rpm), " [rpm after units]");
  const auto& cmd = config.command;
  std::string how = " [" + std::string(common::NameOf(kCommandKindNames, cmd.kind));
  if (cmd.kind == CommandKind::kPwm)
    how += " " + common::FormatValue(cmd.pwm_range[0]) + ".." + common::FormatValue(cmd.pwm_range[1]) + " us";
  how += ", map " + common::FormatValue(cmd.coefficients[0]) + ", " + common::FormatValue(cmd.coefficients[1]) + ", " +
         common::FormatValue(cmd.coefficients[2]) + "]";
  add("command", CountFinite(d.command), m.command.empty() ? "rpm_cmd_1..rpm_cmd_" + rotors : Names(m.command), how);
  add("battery_v", CountFinite(d.battery_v), m.battery_v, "");
  add("armed", d.armed.size(), m.armed, "");
  s.rotors = d.rotors;
  s.usable = Usable(s);
  return s;
}

LogSummary SummariseLog(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw common::InputError(path + ": cannot open");
  char magic[7] = {};
  in.read(magic, sizeof magic);
  if (in.gcount() == 7 && std::memcmp(magic, "ULog\x01\x12\x35", 7) == 0) return SummariseUlog(ReadUlogFile(path));
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0) return SummariseCsvLog(path);
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".ulg") == 0) return SummariseUlog(ReadUlogFile(path));
  throw common::InputError(
      path + ": format (neither ULog magic nor a .csv name) must be a PX4 ULog or an alight CSV flight log");
}

std::string FormatLogSummary(const LogSummary& s) {
  std::string out;
  char b[512];
  const auto line = [&](const char* fmt, auto... args) {
    std::snprintf(b, sizeof b, fmt, args...);
    out += b;
    out += '\n';
  };
  if (s.format == "ulog") {
    line("%s: PX4 ULog version %d, duration %.1f s", s.path.c_str(), s.version, s.duration_s);
    line("info keys: %zu (+%zu multi), parameters: %zu (%zu changed in flight, %zu defaults)", s.info_keys,
         s.info_multiple_keys, s.parameters, s.parameter_changes, s.default_parameters);
    line("dropouts: %zu (%.3f s), logged messages: %zu", s.dropouts, s.dropout_total_s, s.logged_messages);
    line("topics: %zu", s.topics.size());
    line("  %-36s %5s %9s %9s", "name", "multi", "samples", "rate Hz");
    for (const auto& t : s.topics) line("  %-36s %5d %9zu %9.1f", t.name.c_str(), t.multi_id, t.samples, t.rate_hz);
  } else {
    line("%s: %s, %zu rows, duration %.3f s, rate %.1f Hz", s.path.c_str(),
         s.config.empty() ? "alight CSV flight log" : ("CSV flight log through the column map of " + s.config).c_str(),
         s.rows, s.duration_s, s.rows >= 2 && s.duration_s > 0 ? (s.rows - 1) / s.duration_s : 0.0);
    std::string cols;
    for (const auto& c : s.columns) cols += (cols.empty() ? "" : ", ") + c;
    out += "columns (" + std::to_string(s.columns.size()) + "): " + cols + "\n";
  }
  out += "what calibration can use:\n";
  for (const auto& c : s.channels) {
    if (c.present)
      line("  %-10s yes %8.1f Hz  %s", c.channel.c_str(), c.rate_hz, c.source.c_str());
    else
      line("  %-10s no               %s", c.channel.c_str(), c.source.c_str());
  }
  if (s.rotors) line("  rotors     %d", s.rotors);
  // The notes that are not one channel's source (time base, rotor count, why the conversion failed).
  for (const auto& n : s.notes) {
    bool channel = false;
    for (const char* c : kChannels) channel = channel || n.rfind(std::string(c) + ": ", 0) == 0;
    if (!channel || n.rfind("command: ", 0) == 0) out += "  note: " + n + "\n";
  }
  out += "fits:\n";
  for (const auto& u : s.usable) out += "  " + u + "\n";
  for (const auto& w : s.warnings) out += "warning: " + w + "\n";
  return out;
}

}  // namespace alight::logs
