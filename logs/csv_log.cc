// CSV flight-log reader with a column map.
#include "logs/csv_log.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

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
      throw common::InputError(source_ + ":1: column '" + name + "' (from " + key + ") is not in the header (columns: " +
                               (all_.size() > 300 ? all_.substr(0, 300) + ", ..." : all_) + ")");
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

}  // namespace

FlightData ParseCsvLog(std::string_view text, const std::string& source, const LogConfig& config) {
  const int uav = config.uav;
  const ColumnMap& m = config.columns;
  const LogUnits& u = config.units;
  const bool ned = u.frame == LogFrame::kNedFrd;

  // Header.
  size_t pos = 0;
  auto next_line = [&](std::string_view* line) {
    if (pos >= text.size()) return false;
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    *line = text.substr(pos, end - pos);
    pos = end + 1;
    return true;
  };
  std::string_view line;
  if (!next_line(&line) || TrimView(line).empty())
    throw common::InputError(source + ":1: header (empty) must list the columns (docs/flight-log.md)");
  std::vector<std::string_view> fields;
  Split(line, &fields);
  const size_t width = fields.size();
  const Header h(fields, source);
  std::vector<std::string> names;
  for (auto f : fields) names.emplace_back(TrimView(f));

  const int c_t = h.Find(m.t, "log.columns.t");
  const bool opt = m.defaults;
  const auto c_p = FindAll(h, m.position, "log.columns.position", false);
  const auto c_v = FindAll(h, m.velocity, "log.columns.velocity", false);
  const auto c_q = FindAll(h, m.quaternion, "log.columns.quaternion", false);
  const auto c_e = FindAll(h, m.euler, "log.columns.euler", false);
  const auto c_w = FindAll(h, m.rates, "log.columns.rates", false);
  const auto c_a = FindAll(h, m.acc, "log.columns.acc", opt);
  if (c_q[0] < 0 && c_e[0] < 0)
    throw common::InputError(source + ":1: attitude (no quaternion or euler columns) is required: set log.columns.quaternion or log.columns.euler");
  if (c_w[0] < 0)
    throw common::InputError(source + ":1: body rates (no rates columns) are required: set log.columns.rates");
  const std::vector<std::string> rpm_names = m.rpm.empty() && opt ? Numbered(h, "rpm_") : m.rpm;
  const std::vector<std::string> cmd_names = m.command.empty() && opt ? Numbered(h, "rpm_cmd_") : m.command;
  std::vector<int> c_rpm, c_cmd;
  for (size_t i = 0; i < rpm_names.size(); ++i) c_rpm.push_back(h.Find(rpm_names[i], "log.columns.rpm[" + std::to_string(i) + "]"));
  for (size_t i = 0; i < cmd_names.size(); ++i) c_cmd.push_back(h.Find(cmd_names[i], "log.columns.command[" + std::to_string(i) + "]"));
  if (c_rpm.empty() && c_cmd.empty())
    throw common::InputError(source + ":1: motor columns (no rpm_N or rpm_cmd_N) are required: set log.columns.rpm or log.columns.command");
  if (!c_rpm.empty() && !c_cmd.empty() && c_rpm.size() != c_cmd.size())
    throw common::InputError(source + ":1: motor columns (" + std::to_string(c_rpm.size()) + " rpm, " +
                             std::to_string(c_cmd.size()) + " command) must be as many");
  const int rotors = static_cast<int>(std::max(c_rpm.size(), c_cmd.size()));
  if (!config.rotor_order.empty() && static_cast<int>(config.rotor_order.size()) != rotors)
    throw common::InputError(source + ":1: log.rotor_order (" + std::to_string(config.rotor_order.size()) +
                             " entries) must have one entry per motor column (" + std::to_string(rotors) + ")");
  const int c_bat = m.battery_v.empty() ? -1 : h.Find(m.battery_v, "log.columns.battery_v");
  const int c_arm = m.armed.empty() ? -1 : h.Find(m.armed, "log.columns.armed");
  const int c_uav = h.FindOptional("uav");

  FlightData d;
  d.source = source;
  d.rotors = rotors;
  d.command_kind = c_cmd.empty() ? CommandKind::kNone : config.command.kind;

  std::vector<double> row(width);
  int line_no = 1;
  double t0 = kNaN;
  Eigen::VectorXd rpm(rotors), cmd(rotors);
  auto rotor_index = [&](int i) { return config.rotor_order.empty() ? i : config.rotor_order[i] - 1; };
  while (next_line(&line)) {
    ++line_no;
    if (TrimView(line).empty()) continue;
    Split(line, &fields);
    if (fields.size() != width)
      throw common::InputError(source + ":" + std::to_string(line_no) + ": row (" + std::to_string(fields.size()) +
                               " fields) must have as many fields as the header (" + std::to_string(width) + ")");
    for (size_t i = 0; i < width; ++i)
      if (!ParseField(fields[i], &row[i]))
        throw common::InputError(source + ":" + std::to_string(line_no) + ": column '" + names[i] + "' (" +
                                 std::string(TrimView(fields[i])).substr(0, 40) + ") must be a number");
    if (c_uav >= 0 && row[c_uav] != uav) continue;
    const double t = row[c_t] * u.time_scale;
    if (!std::isfinite(t))
      throw common::InputError(source + ":" + std::to_string(line_no) + ": column '" + m.t + "' (" +
                               std::string(TrimView(fields[c_t])) + ") must be a finite time");
    if (std::isnan(t0)) t0 = t;
    if (!d.t.empty() && !(t - t0 > d.t.back()))
      throw common::InputError(source + ":" + std::to_string(line_no) + ": column '" + m.t + "' (" +
                               std::string(TrimView(fields[c_t])) + ") must increase from row to row");
    d.t.push_back(t - t0);
    auto vec3 = [&](const std::array<int, 3>& c, double scale) {
      return Eigen::Vector3d(row[c[0]] * scale, row[c[1]] * scale, row[c[2]] * scale);
    };
    if (c_p[0] >= 0) d.p_W.push_back(ned ? WorldFromNed(vec3(c_p, 1.0)) : vec3(c_p, 1.0));
    if (c_v[0] >= 0) d.v_W.push_back(ned ? WorldFromNed(vec3(c_v, 1.0)) : vec3(c_v, 1.0));
    if (c_q[0] >= 0) {
      Eigen::Quaterniond q(row[c_q[0]], row[c_q[1]], row[c_q[2]], row[c_q[3]]);
      q.normalize();
      if (ned) {
        // R_WB = T_ENU<-NED R_NED<-FRD T_FRD<-FLU
        Eigen::Matrix3d T_wn;
        T_wn << 0, 1, 0, 1, 0, 0, 0, 0, -1;
        const Eigen::Matrix3d T_bf = Eigen::Vector3d(1, -1, -1).asDiagonal();
        q = Eigen::Quaterniond(T_wn * q.toRotationMatrix() * T_bf).normalized();
      }
      if (q.w() < 0) q.coeffs() = -q.coeffs();
      d.q_WB.push_back(q);
    } else {
      d.q_WB.push_back(Eigen::Quaterniond(vehicles::RotationZXY<double>(vec3(c_e, u.angle_scale))));
    }
    d.w_B.push_back(ned ? BodyFromFrd(vec3(c_w, u.angle_scale)) : vec3(c_w, u.angle_scale));
    if (c_a[0] >= 0) d.acc_B.push_back(ned ? BodyFromFrd(vec3(c_a, 1.0)) : vec3(c_a, 1.0));
    if (!c_rpm.empty()) {
      for (int i = 0; i < rotors; ++i) rpm[rotor_index(i)] = row[c_rpm[i]] * u.rpm_scale;
      d.rpm.push_back(rpm);
    }
    if (!c_cmd.empty()) {
      const double scale = config.command.kind == CommandKind::kRpm ? u.rpm_scale : 1.0;
      for (int i = 0; i < rotors; ++i) cmd[rotor_index(i)] = row[c_cmd[i]] * scale;
      d.command.push_back(cmd);
    }
    if (c_bat >= 0) d.battery_v.push_back(row[c_bat]);
    if (c_arm >= 0) d.armed.push_back(row[c_arm] != 0.0);
  }
  // alight's rpm_cmd of row k drove the step ending at t_k: it was issued at t_(k-1).
  if (config.command.issued_previous_row && !d.command.empty()) {
    for (size_t k = 0; k + 1 < d.command.size(); ++k) d.command[k] = d.command[k + 1];
    d.command.back().setConstant(kNaN);
  }
  if (d.t.empty()) throw common::InputError(source + ": log has no rows" + (c_uav >= 0 ? " for uav " + std::to_string(uav) : std::string()));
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
