// FlightDataFromUlog: extract PX4 topics as time series, resample them onto the time base, convert frames.
#include "logs/ulog_flight_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <string>

#include "common/input_error.h"

namespace alight::logs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A topic's chosen fields as a time series: strictly increasing t [s], values dim per sample.
struct Series {
  std::string topic;
  int dim = 0;
  std::vector<double> t;
  std::vector<double> v;
  bool empty() const { return t.empty(); }
  const double* at(size_t i) const { return v.data() + i * dim; }
};

// The first of `alternatives` (each a list of field names) that the topic has in full.
Series Extract(const Ulog& log, const char* topic, const std::vector<std::vector<std::string>>& alternatives) {
  Series s;
  const UlogTopic* tp = log.Find(topic);
  if (!tp || tp->size() == 0 || tp->timestamp_field < 0) return s;
  for (const auto& names : alternatives) {
    std::vector<const UlogField*> fields;
    for (const std::string& n : names)
      if (const UlogField* f = tp->Find(n)) fields.push_back(f);
    if (names.empty() || fields.size() != names.size()) continue;
    s.topic = topic;
    s.dim = static_cast<int>(fields.size());
    const std::vector<std::uint64_t> ts = tp->Timestamps();
    s.t.reserve(ts.size());
    s.v.reserve(ts.size() * fields.size());
    for (size_t i = 0; i < ts.size(); ++i) {
      const double t = (static_cast<double>(ts[i]) - static_cast<double>(log.start_timestamp)) * 1e-6;
      if (!s.t.empty() && !(t > s.t.back())) continue;  // keep the time strictly increasing
      s.t.push_back(t);
      for (const UlogField* f : fields) s.v.push_back(tp->Value(i, *f));
    }
    return s;
  }
  return s;
}

// Sets the values of `series` columns to NaN where the topic's validity flag `flag` is 0.
void MaskInvalid(const Ulog& log, const char* topic, const char* flag, int first, int count, Series* s) {
  const UlogTopic* tp = log.Find(topic);
  const UlogField* f = tp ? tp->Find(flag) : nullptr;
  if (!f || s->empty()) return;
  // Extract dropped the samples with repeated timestamps; walk both in step by timestamp.
  const std::vector<std::uint64_t> ts = tp->Timestamps();
  size_t k = 0;
  for (size_t i = 0; i < ts.size() && k < s->t.size(); ++i) {
    const double t = (static_cast<double>(ts[i]) - static_cast<double>(log.start_timestamp)) * 1e-6;
    if (t != s->t[k]) continue;
    if (tp->Value(i, *f) == 0)
      for (int c = first; c < first + count; ++c) s->v[k * s->dim + c] = kNaN;
    ++k;
  }
}

enum class Mode { kLinear, kSlerp, kHold };

// Values of `s` at each time of `base` (dim per sample): interpolated between the neighbours when they
// are at most max_gap apart, else the nearest within max_gap/2, else NaN. kHold keeps the last value.
std::vector<double> Resample(const Series& s, const std::vector<double>& base, double max_gap, Mode mode) {
  std::vector<double> out(base.size() * s.dim, kNaN);
  if (s.empty()) return out;
  const size_t n = s.t.size();
  size_t j = 0;
  for (size_t i = 0; i < base.size(); ++i) {
    const double t = base[i];
    double* o = out.data() + i * s.dim;
    while (j + 1 < n && s.t[j + 1] <= t) ++j;
    const auto copy = [&](size_t k) { std::copy(s.at(k), s.at(k) + s.dim, o); };
    if (mode == Mode::kHold) {
      if (t >= s.t[0]) copy(j);
      continue;
    }
    if (t < s.t[0] || j + 1 >= n || s.t[j + 1] - s.t[j] > max_gap) {
      // Outside the series or across a gap: the nearest sample, when near.
      size_t k = t < s.t[0] ? 0 : j;
      if (t >= s.t[0] && j + 1 < n && s.t[j + 1] - t < t - s.t[j]) k = j + 1;
      if (std::abs(s.t[k] - t) <= 0.5 * max_gap) copy(k);
      continue;
    }
    const double a = (t - s.t[j]) / (s.t[j + 1] - s.t[j]);
    if (mode == Mode::kSlerp) {
      const double* p = s.at(j);
      const double* q = s.at(j + 1);
      const Eigen::Quaterniond qa(p[0], p[1], p[2], p[3]), qb(q[0], q[1], q[2], q[3]);
      const Eigen::Quaterniond r = qa.slerp(a, qb);
      o[0] = r.w();
      o[1] = r.x();
      o[2] = r.y();
      o[3] = r.z();
    } else {
      for (int c = 0; c < s.dim; ++c) o[c] = s.at(j)[c] + a * (s.at(j + 1)[c] - s.at(j)[c]);
    }
  }
  return out;
}

std::vector<std::string> Indexed(const std::string& pattern_before, int count, const std::string& after = "") {
  std::vector<std::string> v;
  for (int i = 0; i < count; ++i) v.push_back(pattern_before + "[" + std::to_string(i) + "]" + after);
  return v;
}

// How many of "name[0]", "name[1]", ... the topic has, in a row.
int CountIndexed(const Ulog& log, const char* topic, const std::string& name, const std::string& after = "") {
  const UlogTopic* tp = log.Find(topic);
  int n = 0;
  while (tp && n < 64 && tp->Find(name + "[" + std::to_string(n) + "]" + after)) ++n;
  return n;
}

// Rotor count from the parameters, or 0 when they do not say.
int RotorsFromParameters(const Ulog& log, std::string* why) {
  if (const auto n = log.Parameter("CA_ROTOR_COUNT"); n && *n >= 1 && *n <= 16) {
    *why = "CA_ROTOR_COUNT";
    return static_cast<int>(*n);
  }
  if (const auto t = log.Parameter("MAV_TYPE"); t && *t >= 0 && *t <= 255) {
    const int type = static_cast<int>(*t);
    const int rotors = type == 2 ? 4 : type == 13 ? 6 : type == 14 ? 8 : type == 15 ? 3 : type == 3 ? 2 : 0;
    if (rotors) {
      *why = "MAV_TYPE " + std::to_string(type);
      return rotors;
    }
  }
  return 0;
}

std::string Rate(const Series& s) {
  if (s.t.size() < 2) return "";
  char b[64];
  std::snprintf(b, sizeof b, " (%zu samples, %.0f Hz)", s.t.size(), (s.t.size() - 1) / (s.t.back() - s.t.front()));
  return b;
}

// The series with the most samples (two at least) of `candidates`: the time base.
const Series& TimeBase(const Ulog& log, std::initializer_list<const Series*> candidates) {
  const Series* base = nullptr;
  for (const Series* s : candidates)
    if (s->t.size() >= 2 && (!base || s->t.size() > base->t.size())) base = s;
  if (!base)
    throw common::InputError(log.source +
                             ": no vehicle_angular_velocity, sensor_combined or vehicle_attitude "
                             "samples: nothing to put flight data on");
  return *base;
}

// A 3-vector series on the time base, in W (from NED) or in B (from FRD).
std::vector<Eigen::Vector3d> ResampleVector(const Series& s, const std::vector<double>& base, double gap, bool ned) {
  const std::vector<double> r = Resample(s, base, gap, Mode::kLinear);
  const size_t n = base.size();
  std::vector<Eigen::Vector3d> out(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d v(r[3 * i], r[3 * i + 1], r[3 * i + 2]);
    out[i] = ned ? NedToW(v) : FrdToB(v);
  }
  return out;
}

// q_WB from vehicle_attitude.q, by slerp.
void AddAttitude(const Series& att, const UlogConversionOptions& options, FlightData* d,
                 std::vector<std::string>* note) {
  if (att.empty()) {
    note->push_back("q_WB: missing (no vehicle_attitude)");
    return;
  }
  const size_t n = d->t.size();
  const std::vector<double> r = Resample(att, d->t, options.max_gap_s, Mode::kSlerp);
  d->q_WB.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Quaterniond q(r[4 * i], r[4 * i + 1], r[4 * i + 2], r[4 * i + 3]);
    d->q_WB[i] = std::isnan(q.w()) ? q : NedFrdToWB(q.normalized());
  }
  note->push_back("q_WB: vehicle_attitude.q" + Rate(att));
}

// w_B from the first of vehicle_angular_velocity, the gyro and vehicle_attitude's rates that the log has.
void AddRates(const Series* rates, const UlogConversionOptions& options, FlightData* d,
              std::vector<std::string>* note) {
  if (!rates) {
    note->push_back("w_B: missing (no vehicle_angular_velocity or gyro)");
    return;
  }
  d->w_B = ResampleVector(*rates, d->t, options.max_gap_s, false);
  note->push_back("w_B: " + rates->topic + Rate(*rates));
}

// acc_B from the accelerometer.
void AddAcceleration(const Ulog& log, const UlogConversionOptions& options, FlightData* d,
                     std::vector<std::string>* note) {
  const Series acc = Extract(log, "sensor_combined", {Indexed("accelerometer_m_s2", 3)});
  if (acc.empty()) {
    note->push_back("acc_B: missing (no sensor_combined accelerometer)");
    return;
  }
  d->acc_B = ResampleVector(acc, d->t, options.max_gap_s, false);
  note->push_back("acc_B: sensor_combined.accelerometer_m_s2" + Rate(acc));
}

// p_W and v_W from vehicle_local_position, NaN where PX4 marks them invalid.
void AddPositionVelocity(const Ulog& log, const UlogConversionOptions& options, FlightData* d,
                         std::vector<std::string>* note) {
  Series pos = Extract(log, "vehicle_local_position", {{"x", "y", "z"}});
  Series vel = Extract(log, "vehicle_local_position", {{"vx", "vy", "vz"}});
  MaskInvalid(log, "vehicle_local_position", "xy_valid", 0, 2, &pos);
  MaskInvalid(log, "vehicle_local_position", "z_valid", 2, 1, &pos);
  MaskInvalid(log, "vehicle_local_position", "v_xy_valid", 0, 2, &vel);
  MaskInvalid(log, "vehicle_local_position", "v_z_valid", 2, 1, &vel);
  if (!pos.empty()) {
    d->p_W = ResampleVector(pos, d->t, options.slow_max_gap_s, true);
    note->push_back("p_W: vehicle_local_position" + Rate(pos));
  } else {
    note->push_back("p_W: missing (no vehicle_local_position)");
  }
  if (!vel.empty()) {
    d->v_W = ResampleVector(vel, d->t, options.slow_max_gap_s, true);
    note->push_back("v_W: vehicle_local_position" + Rate(vel));
  }
}

// Motor commands: actuator_motors (normalised), else actuator_outputs (PWM; *pwm true).
Series MotorCommands(const Ulog& log, bool* pwm) {
  Series cmd = Extract(log, "actuator_motors", {Indexed("control", CountIndexed(log, "actuator_motors", "control"))});
  *pwm = false;
  if (cmd.empty()) {
    cmd = Extract(log, "actuator_outputs", {Indexed("output", CountIndexed(log, "actuator_outputs", "output"))});
    *pwm = !cmd.empty();
  }
  return cmd;
}

// The leading channels that are used: finite (actuator_motors) or moving by more than 50 us (PWM).
int UsedChannels(const Series& cmd, bool pwm) {
  int used = 0;
  for (int c = 0; c < cmd.dim; ++c) {
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < cmd.t.size(); ++i) {
      const double v = cmd.at(i)[c];
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    if (!(pwm ? hi - lo > 50 : hi >= lo)) break;
    used = c + 1;
  }
  return used;
}

// The rotor count, and in *why where it came from: the options, else the parameters, else the channels
// that are used; at most the channels logged.
int Rotors(const Ulog& log, const UlogConversionOptions& options, const Series& cmd, bool pwm, std::string* why) {
  int rotors = options.rotors > 0 ? options.rotors : RotorsFromParameters(log, why);
  if (options.rotors > 0) *why = "the options";
  if (!cmd.empty() && rotors == 0) {
    rotors = UsedChannels(cmd, pwm);
    *why = pwm ? "the outputs that move" : "the finite controls";
  }
  return std::min(rotors, cmd.empty() ? rotors : cmd.dim);
}

// Map each channel's PWM [us] to [0, 1] with the logged range; returns the range, for the note.
std::string MapPwm(const Ulog& log, int rotors, Series* cmd) {
  std::string range = "1000..2000 us (default; no PWM_MAIN_MIN/MAX or PWM_MIN/MAX parameters)";
  std::vector<double> lo(rotors, 1000.0), hi(rotors, 2000.0);
  const auto global_lo = log.Parameter("PWM_MAIN_MIN") ? log.Parameter("PWM_MAIN_MIN") : log.Parameter("PWM_MIN");
  const auto global_hi = log.Parameter("PWM_MAIN_MAX") ? log.Parameter("PWM_MAIN_MAX") : log.Parameter("PWM_MAX");
  for (int c = 0; c < rotors; ++c) {
    const auto l = log.Parameter("PWM_MAIN_MIN" + std::to_string(c + 1));
    const auto h = log.Parameter("PWM_MAIN_MAX" + std::to_string(c + 1));
    if (l && h) {
      lo[c] = *l;
      hi[c] = *h;
      range = "PWM_MAIN_MINn..PWM_MAIN_MAXn per channel";
    } else if (global_lo && global_hi) {
      lo[c] = *global_lo;
      hi[c] = *global_hi;
      char text[64];
      std::snprintf(text, sizeof text, "%g..%g us", *global_lo, *global_hi);
      range = text + std::string(log.Parameter("PWM_MAIN_MIN") ? " (PWM_MAIN_MIN/MAX)" : " (PWM_MIN/MAX)");
    }
    if (!(hi[c] > lo[c])) {
      lo[c] = 1000.0;
      hi[c] = 2000.0;
    }
  }
  for (size_t i = 0; i < cmd->t.size(); ++i)
    for (int c = 0; c < rotors; ++c) {
      double& v = cmd->v[i * cmd->dim + c];
      v = (v - lo[c]) / (hi[c] - lo[c]);
    }
  return range;
}

// The motor commands in [0, 1] and the rotor count.
void AddCommands(const Ulog& log, const UlogConversionOptions& options, FlightData* d, std::vector<std::string>* note) {
  bool pwm = false;
  Series cmd = MotorCommands(log, &pwm);
  std::string why;
  const int rotors = Rotors(log, options, cmd, pwm, &why);
  if (cmd.empty() || rotors <= 0) {
    note->push_back("command: missing (no actuator_motors or actuator_outputs)");
    return;
  }
  if (pwm)
    note->push_back("command: actuator_outputs PWM mapped to [0, 1] with " + MapPwm(log, rotors, &cmd));
  else
    note->push_back("command: actuator_motors.control (normalised [0, 1])");
  note->push_back("rotors: " + std::to_string(rotors) + " (from " + why + ")");
  const size_t n = d->t.size();
  const std::vector<double> r = Resample(cmd, d->t, options.slow_max_gap_s, Mode::kLinear);
  d->rotors = rotors;
  d->command_kind = CommandKind::kNormalised;
  d->command.assign(n, Eigen::VectorXd(rotors));
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < rotors; ++c) d->command[i][c] = r[i * cmd.dim + c];
}

// Rotor speeds from the ESC telemetry, when it reports any.
void AddRotorSpeeds(const Ulog& log, const UlogConversionOptions& options, FlightData* d,
                    std::vector<std::string>* note) {
  const int esc_n = std::min(d->rotors, CountIndexed(log, "esc_status", "esc", ".esc_rpm"));
  const Series rpm = esc_n ? Extract(log, "esc_status", {Indexed("esc", esc_n, ".esc_rpm")}) : Series{};
  const bool rpm_nonzero = std::any_of(rpm.v.begin(), rpm.v.end(), [](double v) { return v != 0; });
  if (rpm.empty() || !rpm_nonzero) {
    note->push_back(rpm.empty() ? "rpm: missing (no esc_status)"
                                : "rpm: missing (esc_status reports 0 rpm throughout)");
    return;
  }
  const size_t n = d->t.size();
  const std::vector<double> r = Resample(rpm, d->t, options.slow_max_gap_s, Mode::kLinear);
  d->rpm.assign(n, Eigen::VectorXd(esc_n));
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < esc_n; ++c) d->rpm[i][c] = std::abs(r[i * esc_n + c]);
  note->push_back("rpm: esc_status.esc[i].esc_rpm" + Rate(rpm));
}

// battery_v from battery_status.
void AddBattery(const Ulog& log, const UlogConversionOptions& options, FlightData* d, std::vector<std::string>* note) {
  const Series bat = Extract(log, "battery_status", {{"voltage_v"}, {"voltage_filtered_v"}});
  if (bat.empty()) {
    note->push_back("battery_v: missing (no battery_status)");
    return;
  }
  d->battery_v = Resample(bat, d->t, options.battery_max_gap_s, Mode::kLinear);
  note->push_back("battery_v: battery_status" + Rate(bat));
}

// Armed: actuator_armed.armed, else vehicle_status.arming_state == 2 (ARMED); held between samples.
void AddArmed(const Ulog& log, FlightData* d, std::vector<std::string>* note) {
  Series arm = Extract(log, "actuator_armed", {{"armed"}});
  bool from_status = false;
  if (arm.empty()) {
    arm = Extract(log, "vehicle_status", {{"arming_state"}});
    from_status = !arm.empty();
  }
  if (arm.empty()) {
    note->push_back("armed: unknown (no actuator_armed or vehicle_status)");
    return;
  }
  const size_t n = d->t.size();
  const std::vector<double> r = Resample(arm, d->t, 0.0, Mode::kHold);
  d->armed.resize(n);
  for (size_t i = 0; i < n; ++i) d->armed[i] = from_status ? r[i] == 2.0 : r[i] == 1.0;
  note->push_back(std::string("armed: ") + (from_status ? "vehicle_status.arming_state" : "actuator_armed.armed"));
}

}  // namespace

Eigen::Vector3d NedToW(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
Eigen::Vector3d FrdToB(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

Eigen::Quaterniond NedFrdToWB(const Eigen::Quaterniond& q_ned_frd) {
  // R_WB = R_W_NED * R_NED_FRD * R_FRD_B: NED->W is a half turn about (1, 1, 0)/sqrt(2), FRD->B a half
  // turn about X.
  static const Eigen::Quaterniond q_w_ned(0.0, M_SQRT1_2, M_SQRT1_2, 0.0);
  static const Eigen::Quaterniond q_frd_b(0.0, 1.0, 0.0, 0.0);
  Eigen::Quaterniond q = q_w_ned * q_ned_frd * q_frd_b;
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

FlightData FlightDataFromUlog(const Ulog& log, const UlogConversionOptions& options, std::vector<std::string>* notes) {
  std::vector<std::string> local_notes;
  std::vector<std::string>& note = notes ? *notes : local_notes;
  FlightData d;
  d.source = log.source;

  // The candidates for rates and attitude; the time base is the one with the most samples.
  const Series av = Extract(log, "vehicle_angular_velocity", {Indexed("xyz", 3)});
  const Series gyro = Extract(log, "sensor_combined", {Indexed("gyro_rad", 3), Indexed("gyro_rad_s", 3)});
  const Series att = Extract(log, "vehicle_attitude", {Indexed("q", 4)});
  const Series att_rates = Extract(log, "vehicle_attitude", {{"rollspeed", "pitchspeed", "yawspeed"}});
  const Series& base = TimeBase(log, {&av, &gyro, &att});
  d.t = base.t;
  note.push_back("time base: " + base.topic + Rate(base));

  AddAttitude(att, options, &d, &note);
  const Series* rates = !av.empty() ? &av : !gyro.empty() ? &gyro : !att_rates.empty() ? &att_rates : nullptr;
  AddRates(rates, options, &d, &note);
  AddAcceleration(log, options, &d, &note);
  AddPositionVelocity(log, options, &d, &note);
  AddCommands(log, options, &d, &note);
  AddRotorSpeeds(log, options, &d, &note);
  AddBattery(log, options, &d, &note);
  AddArmed(log, &d, &note);
  d.CheckConsistent();
  return d;
}

}  // namespace alight::logs
