// TrialLine and ParseTrialLine.
#include "learning/trial_line.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace alight::learning {
namespace {

constexpr const char* kMagic = "trial-v1";

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(s);
  while (std::getline(in, field, sep)) out.push_back(field);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

double ParseDouble(const std::string& s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size())
    throw std::invalid_argument(std::string("trial line: ") + what + " (" + s + ") is not a number");
  return v;
}

std::uint64_t ParseIndex(const std::string& s, const char* what) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || s[0] == '-' || end != s.c_str() + s.size())
    throw std::invalid_argument(std::string("trial line: ") + what + " (" + s + ") is not a non-negative integer");
  return v;
}

bool ParseFlag(const std::string& s, const char* what) {
  if (s != "0" && s != "1")
    throw std::invalid_argument(std::string("trial line: ") + what + " (" + s + ") is not 0 or 1");
  return s == "1";
}

}  // namespace

std::string TrialLine(const TrialResult& t) {
  std::string out = kMagic;
  auto add = [&out](const std::string& field) { out += '\t' + field; };
  add(std::to_string(t.episode));
  add(std::to_string(t.uav));
  add(t.end);
  add(t.success ? "1" : "0");
  add(t.touched_down ? "1" : "0");
  for (double v : {t.distance, t.vertical_speed, t.horizontal_speed, t.tilt_deg, t.time}) add(Num(v));
  add(t.target_lost ? "1" : "0");
  std::string missed;
  for (bool m : t.missed) missed += m ? '1' : '0';
  add(missed);
  add(Num(t.episode_return));
  add(Num(t.delay));
  add(t.appearance);
  std::string trajectory;
  for (const auto& p : t.trajectory) {
    if (!trajectory.empty()) trajectory += ';';
    trajectory += Num(p[0]) + ',' + Num(p[1]) + ',' + Num(p[2]) + ',' + Num(p[3]);
  }
  add(trajectory);
  return out;
}

TrialResult ParseTrialLine(const std::string& line) {
  const std::vector<std::string> f = Split(line, '\t');
  if (f.size() != 17 || f[0] != kMagic)
    throw std::invalid_argument("trial line: expected " + std::string(kMagic) + " and 16 tab-separated fields, got " +
                                std::to_string(f.size()) + " fields");
  TrialResult t;
  t.episode = ParseIndex(f[1], "episode");
  t.uav = static_cast<int>(ParseIndex(f[2], "uav"));
  t.end = f[3];
  t.success = ParseFlag(f[4], "success");
  t.touched_down = ParseFlag(f[5], "touched_down");
  t.distance = ParseDouble(f[6], "distance");
  t.vertical_speed = ParseDouble(f[7], "vertical_speed");
  t.horizontal_speed = ParseDouble(f[8], "horizontal_speed");
  t.tilt_deg = ParseDouble(f[9], "tilt_deg");
  t.time = ParseDouble(f[10], "time");
  t.target_lost = ParseFlag(f[11], "target_lost");
  if (f[12].size() != t.missed.size()) throw std::invalid_argument("trial line: missed (" + f[12] + ") is not 4 flags");
  for (size_t i = 0; i < t.missed.size(); ++i) t.missed[i] = ParseFlag(f[12].substr(i, 1), "missed");
  t.episode_return = ParseDouble(f[13], "return");
  t.delay = ParseDouble(f[14], "delay");
  t.appearance = f[15];
  if (!f[16].empty())
    for (const std::string& point : Split(f[16], ';')) {
      const std::vector<std::string> c = Split(point, ',');
      if (c.size() != 4) throw std::invalid_argument("trial line: trajectory point (" + point + ") is not t,x,y,z");
      t.trajectory.emplace_back(ParseDouble(c[0], "trajectory t"), ParseDouble(c[1], "trajectory x"),
                                ParseDouble(c[2], "trajectory y"), ParseDouble(c[3], "trajectory z"));
    }
  return t;
}

}  // namespace alight::learning
