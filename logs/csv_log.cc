// CSV flight-log reader with a column map.
#include "logs/csv_log.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "common/field_error.h"
#include "common/input_error.h"
#include "vehicles/rigid_body.h"

namespace alight::logs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string_view TrimView(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// A whole field as a double: empty and "nan" are NaN; a leading '+' is allowed.
bool ParseField(std::string_view s, double* v) {
  s = TrimView(s);
  if (s.empty()) {
    *v = kNaN;
    return true;
  }
  if (s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

void Split(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields->push_back(line.substr(start));
      return;
    }
    fields->push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

// Column lookup with messages naming the config key a name came from.
class Header {
 public:
  Header(std::vector<std::string_view> names, std::string source) : source_(std::move(source)) {
    for (size_t i = 0; i < names.size(); ++i) index_[std::string(TrimView(names[i]))] = static_cast<int>(i);
    for (const auto& [name, i] : index_) all_ += (all_.empty() ? "" : ", ") + name;
  }
  bool Has(const std::string& name) const { return index_.count(name) > 0; }
  // -1 for an empty name; throws for a name the header lacks.
  int Find(const std::string& name, const std::string& key) const {
    if (name.empty()) return -1;
    auto it = index_.find(name);
    if (it == index_.end())
      throw common::InputError(
          source_ + ":1: column '" + name + "' (from " + key +
          ") is not in the header (columns: " + (all_.size() > 300 ? all_.substr(0, 300) + ", ..." : all_) + ")");
    return it->second;
  }
  // -1 when absent, without an error.
  int FindOptional(const std::string& name) const {
    auto it = index_.find(name);
    return it == index_.end() ? -1 : it->second;
  }

 private:
  std::map<std::string, int> index_;
  std::string all_;
  std::string source_;
};

// "prefix1", "prefix2", ... for as long as the header has them.
std::vector<std::string> Numbered(const Header& h, const std::string& prefix) {
  std::vector<std::string> out;
  for (int i = 1; h.Has(prefix + std::to_string(i)); ++i) out.push_back(prefix + std::to_string(i));
  return out;
}

template <size_t N>
std::array<int, N> FindAll(const Header& h, const std::array<std::string, N>& names, const std::string& key,
                           bool optional) {
  std::array<int, N> idx;
  idx.fill(-1);
  bool any = false;
  for (const auto& n : names) any = any || !n.empty();
  if (!any) return idx;
  if (optional) {
    for (size_t i = 0; i < N; ++i) idx[i] = h.FindOptional(names[i]);
    for (int i : idx)
      if (i < 0) {
        idx.fill(-1);  // optional columns come all or none
        break;
      }
    return idx;
  }
  for (size_t i = 0; i < N; ++i) {
    idx[i] = h.Find(names[i], key + "[" + std::to_string(i) + "]");
    if (idx[i] < 0) throw common::InputError(key + "[" + std::to_string(i) + "] (empty) must name a column");
  }
  return idx;
}

// NED/FRD -> W/B (ENU/FLU) for world vectors and body vectors.
Eigen::Vector3d WorldFromNed(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
Eigen::Vector3d BodyFromFrd(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

// The lines of a text, split at '\n' (a '\r' before it stays; TrimView drops it).
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    *line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return true;
  }

 private:
  std::string_view text_;
  size_t pos_ = 0;
};

// Where each channel is in a row: column indices, -1 (or empty) for a channel the log lacks.
struct Columns {
  int t = -1;
  std::array<int, 3> p{}, v{}, e{}, w{}, a{};
  std::array<int, 4> q{};
  std::vector<int> rpm, cmd;
  int rotors = 0;
  int battery = -1, armed = -1, uav = -1;
};

// The header's columns for the config's column map; throws naming the key for one the header lacks,
// and for a log without attitude, body rates or motor columns.
Columns FindColumns(const Header& h, const LogConfig& config, const std::string& source) {
  const ColumnMap& m = config.columns;
  Columns c;
  c.t = h.Find(m.t, "log.columns.t");
  const bool opt = m.defaults;
  c.p = FindAll(h, m.position, "log.columns.position", false);
  c.v = FindAll(h, m.velocity, "log.columns.velocity", false);
  c.q = FindAll(h, m.quaternion, "log.columns.quaternion", false);
  c.e = FindAll(h, m.euler, "log.columns.euler", false);
  c.w = FindAll(h, m.rates, "log.columns.rates", false);
  c.a = FindAll(h, m.acc, "log.columns.acc", opt);
  if (c.q[0] < 0 && c.e[0] < 0)
    throw common::InputError(source +
                             ":1: attitude (no quaternion or euler columns) is required: set "
                             "log.columns.quaternion or log.columns.euler");
  if (c.w[0] < 0)
    throw common::InputError(source + ":1: body rates (no rates columns) are required: set log.columns.rates");
  const std::vector<std::string> rpm_names = m.rpm.empty() && opt ? Numbered(h, "rpm_") : m.rpm;
  const std::vector<std::string> cmd_names = m.command.empty() && opt ? Numbered(h, "rpm_cmd_") : m.command;
  for (size_t i = 0; i < rpm_names.size(); ++i)
    c.rpm.push_back(h.Find(rpm_names[i], "log.columns.rpm[" + std::to_string(i) + "]"));
  for (size_t i = 0; i < cmd_names.size(); ++i)
    c.cmd.push_back(h.Find(cmd_names[i], "log.columns.command[" + std::to_string(i) + "]"));
  if (c.rpm.empty() && c.cmd.empty())
    throw common::InputError(source +
                             ":1: motor columns (no rpm_N or rpm_cmd_N) are required: set log.columns.rpm "
                             "or log.columns.command");
  if (!c.rpm.empty() && !c.cmd.empty() && c.rpm.size() != c.cmd.size())
    throw common::InputError(source + ":1: motor columns (" + std::to_string(c.rpm.size()) + " rpm, " +
                             std::to_string(c.cmd.size()) + " command) must be as many");
  c.rotors = static_cast<int>(std::max(c.rpm.size(), c.cmd.size()));
  if (!config.rotor_order.empty() && static_cast<int>(config.rotor_order.size()) != c.rotors)
    throw common::InputError(source + ":1: log.rotor_order (" + std::to_string(config.rotor_order.size()) +
                             " entries) must have one entry per motor column (" + std::to_string(c.rotors) + ")");
  c.battery = m.battery_v.empty() ? -1 : h.Find(m.battery_v, "log.columns.battery_v");
  c.armed = m.armed.empty() ? -1 : h.Find(m.armed, "log.columns.armed");
  c.uav = h.FindOptional("uav");
  return c;
}

// Splits data line `line_no` into `row`, one number a column; throws unless it has the header's width
// (names.size()) and every field is a number.
void ParseRow(std::string_view line, const std::vector<std::string>& names, const std::string& source, int line_no,
              std::vector<std::string_view>* fields, std::vector<double>* row) {
  const size_t width = names.size();
  Split(line, fields);
  if (fields->size() != width)
    throw common::InputError(source + ":" + std::to_string(line_no) + ": row (" + std::to_string(fields->size()) +
                             " fields) must have as many fields as the header (" + std::to_string(width) + ")");
  for (size_t i = 0; i < width; ++i)
    if (!ParseField((*fields)[i], &(*row)[i]))
      throw common::InputError(source + ":" + std::to_string(line_no) + ": column '" + names[i] + "' (" +
                               std::string(TrimView((*fields)[i])).substr(0, 40) + ") must be a number");
}

// [s] the time of the row (its field `field`) from the first row's (*t0, set by the first row); throws
// unless it is finite and after the previous row's (times: those read so far).
double RowTime(double value, std::string_view field, const LogConfig& config, const std::string& source, int line_no,
               const std::vector<double>& times, double* t0) {
  const double t = value * config.units.time_scale;
  if (!std::isfinite(t))
    throw common::InputError(source + ":" + std::to_string(line_no) + ": column '" + config.columns.t + "' (" +
                             std::string(TrimView(field)) + ") must be a finite time");
  if (std::isnan(*t0)) *t0 = t;
  if (!times.empty() && !(t - *t0 > times.back()))
    throw common::InputError(source + ":" + std::to_string(line_no) + ": column '" + config.columns.t + "' (" +
                             std::string(TrimView(field)) + ") must increase from row to row");
  return t - *t0;
}

Eigen::Vector3d Vec3(const std::vector<double>& row, const std::array<int, 3>& c, double scale) {
  return Eigen::Vector3d(row[c[0]] * scale, row[c[1]] * scale, row[c[2]] * scale);
}

// q_WB of a row: its quaternion (normalised, converted from NED/FRD, w >= 0), else its Z-X-Y Euler angles.
Eigen::Quaterniond RowAttitude(const std::vector<double>& row, const Columns& c, const LogUnits& u) {
  if (c.q[0] < 0) return Eigen::Quaterniond(vehicles::RotationZXY<double>(Vec3(row, c.e, u.angle_scale)));
  Eigen::Quaterniond q(row[c.q[0]], row[c.q[1]], row[c.q[2]], row[c.q[3]]);
  q.normalize();
  if (u.frame == LogFrame::kNedFrd) {
    // R_WB = T_ENU<-NED R_NED<-FRD T_FRD<-FLU
    Eigen::Matrix3d T_wn;
    T_wn << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    const Eigen::Matrix3d T_bf = Eigen::Vector3d(1, -1, -1).asDiagonal();
    q = Eigen::Quaterniond(T_wn * q.toRotationMatrix() * T_bf).normalized();
  }
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

// A logged command in the unit the fit reads: rpm for rpm commands (log.units.rotor_speed), u in
// [0, 1] for normalised ones, and PWM [us] mapped to [0, 1] by log.command.pwm_range.
double CommandValue(double raw, const LogConfig& config) {
  switch (config.command.kind) {
    case CommandKind::kRpm: return raw * config.units.rpm_scale;
    case CommandKind::kPwm: {
      const auto& r = config.command.pwm_range;
      return (raw - r[0]) / (r[1] - r[0]);
    }
    default: return raw;
  }
}

// Normalised commands must lie in [0, 1], PWM ones in [0, 2 max] us: anything else is a wrong kind or
// range (raw PWM read as normalised is the common case), named with its column, row and the range.
void CheckCommandRange(const std::vector<double>& row, const Columns& c, const std::vector<std::string>& names,
                       const LogConfig& config, const std::string& source, int line_no) {
  const CommandKind kind = config.command.kind;
  if (kind != CommandKind::kNormalised && kind != CommandKind::kPwm) return;
  const auto& pwm = config.command.pwm_range;
  for (int col : c.cmd) {
    const double v = row[col];
    if (!std::isfinite(v)) continue;  // left out by the fit and counted there
    if (kind == CommandKind::kNormalised && (v < 0.0 || v > 1.0))
      throw common::InputError(source + ":" + std::to_string(line_no) + ": column '" + names[col] + "' (" +
                               common::FormatValue(v) +
                               ") must be in [0, 1] for log.command.kind normalised (PWM in us? set kind: pwm "
                               "and log.command.pwm_range [min, max]; rotor speeds? kind: rpm)");
    if (kind == CommandKind::kPwm && (v < 0.0 || v > 2.0 * pwm[1]))
      throw common::InputError(source + ":" + std::to_string(line_no) + ": column '" + names[col] + "' (" +
                               common::FormatValue(v) + ") must be a pulse width in [0, " +
                               common::FormatValue(2.0 * pwm[1]) + "] us for log.command.kind pwm (pwm_range " +
                               common::FormatValue(pwm[0]) + ".." + common::FormatValue(pwm[1]) + " us)");
  }
}

// Appends a row's channels to d in W/B and SI units, the motors in the vehicle's rotor order (rpm and
// cmd: scratch vectors of `rotors` entries, kept from row to row).
void AppendRow(const std::vector<double>& row, const Columns& c, const LogConfig& config, Eigen::VectorXd* rpm,
               Eigen::VectorXd* cmd, FlightData* d) {
  const LogUnits& u = config.units;
  const bool ned = u.frame == LogFrame::kNedFrd;
  auto rotor_index = [&](int i) { return config.rotor_order.empty() ? i : config.rotor_order[i] - 1; };
  if (c.p[0] >= 0) d->p_W.push_back(ned ? WorldFromNed(Vec3(row, c.p, 1.0)) : Vec3(row, c.p, 1.0));
  if (c.v[0] >= 0) d->v_W.push_back(ned ? WorldFromNed(Vec3(row, c.v, 1.0)) : Vec3(row, c.v, 1.0));
  d->q_WB.push_back(RowAttitude(row, c, u));
  d->w_B.push_back(ned ? BodyFromFrd(Vec3(row, c.w, u.angle_scale)) : Vec3(row, c.w, u.angle_scale));
  if (c.a[0] >= 0) d->acc_B.push_back(ned ? BodyFromFrd(Vec3(row, c.a, 1.0)) : Vec3(row, c.a, 1.0));
  if (!c.rpm.empty()) {
    for (int i = 0; i < c.rotors; ++i) (*rpm)[rotor_index(i)] = row[c.rpm[i]] * u.rpm_scale;
    d->rpm.push_back(*rpm);
  }
  if (!c.cmd.empty()) {
    for (int i = 0; i < c.rotors; ++i) (*cmd)[rotor_index(i)] = CommandValue(row[c.cmd[i]], config);
    d->command.push_back(*cmd);
  }
  if (c.battery >= 0) d->battery_v.push_back(row[c.battery]);
  if (c.armed >= 0) d->armed.push_back(row[c.armed] != 0.0);
}

// alight's rpm_cmd of row k drove the step ending at t_k: it was issued at t_(k-1).
void AlignCommands(const LogConfig& config, FlightData* d) {
  if (!config.command.issued_previous_row || d->command.empty()) return;
  for (size_t k = 0; k + 1 < d->command.size(); ++k) d->command[k] = d->command[k + 1];
  d->command.back().setConstant(kNaN);
}

}  // namespace

FlightData ParseCsvLog(std::string_view text, const std::string& source, const LogConfig& config) {
  // Header.
  Lines lines(text);
  std::string_view line;
  if (!lines.Next(&line) || TrimView(line).empty())
    throw common::InputError(source + ":1: header (empty) must list the columns (docs/flight-log.md)");
  std::vector<std::string_view> fields;
  Split(line, &fields);
  const Header h(fields, source);
  std::vector<std::string> names;
  for (auto f : fields) names.emplace_back(TrimView(f));
  const Columns c = FindColumns(h, config, source);

  FlightData d;
  d.source = source;
  d.rotors = c.rotors;
  d.command_kind = c.cmd.empty()                              ? CommandKind::kNone
                   : config.command.kind == CommandKind::kPwm ? CommandKind::kNormalised
                                                              : config.command.kind;
  std::vector<double> row(names.size());
  int line_no = 1;
  double t0 = kNaN;
  Eigen::VectorXd rpm(c.rotors), cmd(c.rotors);
  while (lines.Next(&line)) {
    ++line_no;
    if (TrimView(line).empty()) continue;
    ParseRow(line, names, source, line_no, &fields, &row);
    if (c.uav >= 0 && row[c.uav] != config.uav) continue;
    const double t = RowTime(row[c.t], fields[c.t], config, source, line_no, d.t, &t0);
    CheckCommandRange(row, c, names, config, source, line_no);
    d.t.push_back(t);
    AppendRow(row, c, config, &rpm, &cmd, &d);
  }
  AlignCommands(config, &d);
  if (d.t.empty())
    throw common::InputError(source + ": log has no rows" +
                             (c.uav >= 0 ? " for uav " + std::to_string(config.uav) : std::string()));
  d.CheckConsistent();
  return d;
}

FlightData ReadCsvLog(const std::string& path, const LogConfig& config) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw common::InputError(path + ": cannot read the log (it " +
                             (std::filesystem::exists(path, ec) ? "is not a regular file)" : "does not exist)"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw common::InputError(path + ": cannot open the log");
  std::ostringstream s;
  s << in.rdbuf();
  return ParseCsvLog(s.str(), path, config);
}

}  // namespace alight::logs
