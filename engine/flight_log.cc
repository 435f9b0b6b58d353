// CSV flight log writer.
#include "engine/flight_log.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace alight::engine {

std::vector<std::string> FlightLogColumns(int rotors) {
  std::vector<std::string> c = {"t",  "x",  "y",    "z",     "vx",  "vy", "vz", "qw", "qx",
                                "qy", "qz", "roll", "pitch", "yaw", "p",  "q",  "r"};
  for (int i = 1; i <= rotors; ++i) c.push_back("rpm_" + std::to_string(i));
  for (int i = 1; i <= rotors; ++i) c.push_back("rpm_cmd_" + std::to_string(i));
  return c;
}

std::vector<std::string> SpecificForceColumns() { return {"acc_x", "acc_y", "acc_z"}; }

void AppendNumber(std::string* out, double v) {
  if (std::isnan(v)) {
    *out += "nan";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, r.ptr);
}

FlightLogWriter::FlightLogWriter(const std::string& path, int rotors, std::vector<std::string> extra_columns)
    : file_(path), rotors_(rotors), extra_(extra_columns.size()) {
  auto cols = FlightLogColumns(rotors);
  cols.insert(cols.end(), extra_columns.begin(), extra_columns.end());
  for (size_t i = 0; i < cols.size(); ++i) file_.stream() << (i ? "," : "") << cols[i];
  file_.stream() << '\n';
}

void FlightLogWriter::Append(double t, const UavSnapshot& s, const std::vector<double>& extra) {
  if (s.rpm.size() > rotors_ || s.rpm_cmd.size() != s.rpm.size() || extra.size() != extra_)
    throw std::logic_error("FlightLogWriter: row does not match the log's columns");
  line_.clear();
  const double fixed[] = {t,          s.p_W.x(),  s.p_W.y(),  s.p_W.z(),  s.v_W.x(),  s.v_W.y(),
                          s.v_W.z(),  s.q_WB.w(), s.q_WB.x(), s.q_WB.y(), s.q_WB.z(), s.euler[0],
                          s.euler[1], s.euler[2], s.w_B[0],   s.w_B[1],   s.w_B[2]};
  for (double v : fixed) {
    AppendNumber(&line_, v);
    line_ += ',';
  }
  const double nan = std::nan("");
  for (int i = 0; i < rotors_; ++i) {
    AppendNumber(&line_, i < s.rpm.size() ? s.rpm[i] : nan);
    line_ += ',';
  }
  for (int i = 0; i < rotors_; ++i) {
    AppendNumber(&line_, i < s.rpm_cmd.size() ? s.rpm_cmd[i] : nan);
    line_ += ',';
  }
  for (double v : extra) {
    AppendNumber(&line_, v);
    line_ += ',';
  }
  line_.back() = '\n';
  file_.stream() << line_;
  ++rows_;
}

void FlightLogWriter::Commit() { file_.Commit(); }

}  // namespace alight::engine
