// libFuzzer target for the CSV flight-log reader through its column maps: the bytes are a CSV log,
// read as alight's own layout, through a PX4-style column map (NED/FRD, us, degrees, rpm columns and
// normalised commands) and through one with PWM commands and Euler angles, and summarised by
// `log info`. Bad input must end as common::InputError with a one-line message; anything else escaping
// (or a sanitizer report, a hang, an inconsistent FlightData) is a finding. See scripts/fuzz --target csv.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "common/input_error.h"
#include "logs/csv_log.h"

namespace {

namespace c = alight::logs;

[[noreturn]] void Finding(const std::string& what) {
  std::fprintf(stderr, "csv_fuzzer: %s\n", what.c_str());
  std::abort();
}

// The three column maps every input is read through.
c::LogConfig Alight() { return c::LogConfig{}; }

c::LogConfig Px4() {
  c::LogConfig l;
  l.columns.defaults = false;
  l.columns.t = "timestamp";
  l.columns.position = {"x", "y", "z"};
  l.columns.velocity = {"vx", "vy", "vz"};
  l.columns.quaternion = {"q0", "q1", "q2", "q3"};
  l.columns.rates = {"gx", "gy", "gz"};
  l.columns.acc = {"ax", "ay", "az"};
  l.columns.rpm = {"w1", "w2", "w3", "w4"};
  l.columns.command = {"c1", "c2", "c3", "c4"};
  l.columns.armed = "armed";
  l.units.time_scale = 1e-6;
  l.units.frame = c::LogFrame::kNedFrd;
  l.command.kind = c::CommandKind::kNormalised;
  l.command.issued_previous_row = false;
  l.rotor_order = {1, 3, 4, 2};
  return l;
}

c::LogConfig Pwm() {
  c::LogConfig l;
  l.columns.defaults = false;
  l.columns.t = "t";
  l.columns.position = {"", "", ""};
  l.columns.velocity = {"vx", "vy", "vz"};
  l.columns.quaternion = {"", "", "", ""};
  l.columns.euler = {"roll", "pitch", "yaw"};
  l.columns.rates = {"p", "q", "r"};
  l.columns.acc = {"", "", ""};
  l.columns.command = {"m1", "m2", "m3", "m4"};
  l.columns.battery_v = "v";
  l.units.angle_scale = 3.14159265358979 / 180.0;
  l.command.kind = c::CommandKind::kPwm;
  l.command.pwm_range = {1000.0, 2000.0};
  return l;
}

void Read(std::string_view text, const c::LogConfig& config) {
  try {
    const c::FlightData d = c::ParseCsvLog(text, "fuzz.csv", config);
    d.CheckConsistent();
    if (d.size() == 0) Finding("a log without rows was accepted");
  } catch (const alight::common::InputError& e) {
    const std::string m = e.what();
    if (m.find_first_of("\n\r") != std::string::npos) Finding("a message spans lines: " + m);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const c::LogConfig alight = Alight(), px4 = Px4(), pwm = Pwm();
  Read(text, alight);
  Read(text, px4);
  Read(text, pwm);
  return 0;
}
