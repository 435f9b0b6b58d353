// Replay windows through engine::World.
#include "calibration/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>

#include "calibration/fit_report.h"
#include "common/input_error.h"
#include "engine/flight_log.h"
#include "engine/world.h"
#include "vehicles/rigid_body.h"

namespace alight::calibration {
namespace {

bool Finite(const logs::FlightData& d, size_t k) {
  return d.p_W[k].allFinite() && d.v_W[k].allFinite() && d.q_WB[k].coeffs().allFinite() && d.w_B[k].allFinite() &&
         d.command[k].allFinite();
}

std::string Num(double v) {
  std::string s;
  if (!std::isfinite(v)) return "null";
  engine::AppendNumber(&s, v);
  return s;
}

/// [s] slack of the comparisons between log times and simulated times
constexpr double kTimeSlack = 1e-9;

// [rpm] a logged command through the options' map.
double CommandedRpm(const ReplayOptions& o, double u) {
  return o.command_map[0] + o.command_map[1] * u + o.command_map[2] * u * u;
}

// Throws unless the log has what a replay needs and is long enough; returns the longest horizon [s].
double CheckReplayInputs(const logs::FlightData& d, const vehicles::MulticopterModel& model, const ReplayOptions& o) {
  const std::string& src = d.source;
  if (d.v_W.empty() || d.q_WB.empty() || d.w_B.empty())
    throw common::InputError(src + ": replay needs velocity, attitude and body rates (position is optional)");
  if (d.command.empty())
    throw common::InputError(src + ": replay needs the motor commands (rpm_cmd or a command column map)");
  if (d.rotors != model.RotorCount())
    throw common::InputError(src + ": motors (" + std::to_string(d.rotors) + ") must match the vehicle's rotors (" +
                             std::to_string(model.RotorCount()) + ")");
  if (o.horizons.empty()) throw common::InputError("replay: horizons (none) must list at least one");
  const double h_max = *std::max_element(o.horizons.begin(), o.horizons.end());
  if (d.duration() < h_max)
    throw common::InputError(src + ": log (" + common::FormatValue(d.duration()) +
                             " s) is shorter than the longest horizon (" + common::FormatValue(h_max) + " s)");
  return h_max;
}

// The log with p_W integrated from v_W (trapezoidal, 0 at the first sample). A non-finite velocity
// breaks the track: position is NaN there, and restarts from 0 at the next finite velocity.
logs::FlightData WithIntegratedPosition(const logs::FlightData& d) {
  logs::FlightData out = d;
  out.p_W.assign(d.size(), Eigen::Vector3d::Constant(std::nan("")));
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  bool on = false;
  for (size_t k = 0; k < d.size(); ++k) {
    if (!d.v_W[k].allFinite()) {
      on = false;
      continue;
    }
    if (on)
      p += 0.5 * (d.t[k] - d.t[k - 1]) * (d.v_W[k] + d.v_W[k - 1]);
    else
      p.setZero();
    on = true;
    out.p_W[k] = p;
  }
  return out;
}

// The vehicle in the logged state of sample k, its rotors at the measured speeds (else the commanded).
engine::UavInitialState LoggedState(const logs::FlightData& d, const ReplayOptions& o, size_t k) {
  engine::UavInitialState init;
  init.p_W = d.p_W[k];
  init.v_W = d.v_W[k];
  init.euler = vehicles::EulerZXYFromRotation(d.q_WB[k].toRotationMatrix());
  init.w_B = d.w_B[k];
  init.rpm = Eigen::VectorXd(d.rotors);
  for (int i = 0; i < d.rotors; ++i)
    init.rpm[i] = !d.rpm.empty() && std::isfinite(d.rpm[k][i]) ? d.rpm[k][i] : CommandedRpm(o, d.command[k][i]);
  return init;
}

// [m, m/s, deg] the simulated position, velocity and attitude against the log sample at t_now (*kl: the
// log sample reached so far, moved on to the last one within tol of t_now); false when that sample is
// not near t_now or not finite.
bool ErrorAgainstLog(const logs::FlightData& d, const engine::World& world, double t_now, double tol, size_t* kl,
                     Eigen::Vector3d* err) {
  while (*kl + 1 < d.size() && d.t[*kl + 1] <= t_now + tol) ++*kl;
  const size_t k = *kl;
  if (std::abs(d.t[k] - t_now) > std::max(tol, 0.5 * (d.t[std::min(k + 1, d.size() - 1)] - d.t[k]) + kTimeSlack) ||
      !d.p_W[k].allFinite() || !d.v_W[k].allFinite() || !d.q_WB[k].coeffs().allFinite())
    return false;
  const engine::World::Motion m = world.UavMotion(0);
  const Eigen::Matrix3d R_rel = d.q_WB[k].toRotationMatrix().transpose() * m.R_WB;
  const double angle = std::acos(std::clamp((R_rel.trace() - 1.0) / 2.0, -1.0, 1.0));
  *err = {(m.p_W - d.p_W[k]).norm(), (m.v_W - d.v_W[k]).norm(), angle * 180.0 / std::numbers::pi};
  return true;
}

// One window: a fresh world from the logged state of sample k0, flown by the logged commands (each
// `o.delay` late) up to the longest horizon; errs gets the error at each horizon. False when the window
// meets a non-finite command, a failed step or no log sample to compare with.
bool ReplayWindow(const logs::FlightData& d, const std::shared_ptr<const vehicles::MulticopterModel>& model,
                  const ReplayOptions& o, const engine::WorldConfig& wc, double h_max, size_t k0,
                  std::vector<Eigen::Vector3d>* errs) {
  const double dt = wc.dt;
  const int steps = static_cast<int>(std::lround(h_max / dt));
  const double tol = 0.5 * dt + kTimeSlack;
  engine::World world(wc);
  const double ts = d.t[k0];
  world.AddUav(model, LoggedState(d, o, k0));
  Eigen::VectorXd rpm_des(d.rotors);
  size_t kc = k0, kl = k0;
  errs->assign(o.horizons.size(), Eigen::Vector3d::Constant(std::nan("")));
  for (int s = 0; s < steps; ++s) {
    const double t = ts + double(s) * dt - o.delay;
    while (kc + 1 < d.size() && d.t[kc + 1] <= t + kTimeSlack) ++kc;
    while (kc > 0 && d.t[kc] > t + kTimeSlack) --kc;  // a delay reaches back before the window
    if (!d.command[kc].allFinite()) return false;
    for (int i = 0; i < d.rotors; ++i) rpm_des[i] = CommandedRpm(o, d.command[kc][i]);
    world.SetCommand(0, engine::UavCommand::MotorSpeeds(rpm_des));
    if (!world.Step()) return false;
    const double t_now = ts + double(s + 1) * dt;
    for (size_t h = 0; h < o.horizons.size(); ++h) {
      if (std::lround(o.horizons[h] / dt) != s + 1) continue;
      if (!ErrorAgainstLog(d, world, t_now, tol, &kl, &(*errs)[h])) return false;
    }
  }
  return true;
}

// Sums of the squared errors over the windows, per horizon: position, velocity, attitude.
struct SquareSums {
  std::vector<double> p, v, a;
};

// Adds a window's errors to the sums and the maxima.
void AddWindow(const std::vector<Eigen::Vector3d>& errs, SquareSums* sums, ReplayResult* r) {
  ++r->windows;
  for (size_t h = 0; h < errs.size(); ++h) {
    HorizonError& e = r->horizons[h];
    ++e.windows;
    sums->p[h] += errs[h][0] * errs[h][0];
    sums->v[h] += errs[h][1] * errs[h][1];
    sums->a[h] += errs[h][2] * errs[h][2];
    e.position_max = std::max(e.position_max, errs[h][0]);
    e.velocity_max = std::max(e.velocity_max, errs[h][1]);
    e.attitude_max_deg = std::max(e.attitude_max_deg, errs[h][2]);
  }
}

}  // namespace

ReplayResult Replay(const logs::FlightData& log, std::shared_ptr<const vehicles::MulticopterModel> model,
                    const ReplayOptions& o) {
  const double h_max = CheckReplayInputs(log, *model, o);
  const bool integrated = log.p_W.empty();
  const logs::FlightData integrated_log = integrated ? WithIntegratedPosition(log) : logs::FlightData{};
  const logs::FlightData& d = integrated ? integrated_log : log;
  ReplayResult r;
  r.position_source = integrated ? "integrated from the logged velocity (the log has no position)" : "logged";
  r.vehicle = model->params.name;
  r.log = d.source;
  r.log_duration = d.duration();
  const size_t horizons = o.horizons.size();
  SquareSums sums{std::vector<double>(horizons), std::vector<double>(horizons), std::vector<double>(horizons)};
  r.horizons.resize(horizons);
  for (size_t i = 0; i < horizons; ++i) r.horizons[i].horizon = o.horizons[i];

  engine::WorldConfig wc;
  wc.ground_plane = false;  // the log's z need not be height above a flat ground
  std::vector<Eigen::Vector3d> errs;
  for (double t0 = d.t.front(); t0 + h_max <= d.t.back() + kTimeSlack; t0 += o.stride) {
    const size_t k0 = static_cast<size_t>(std::lower_bound(d.t.begin(), d.t.end(), t0 - kTimeSlack) - d.t.begin());
    if (k0 >= d.size() || !Finite(d, k0) || !ReplayWindow(d, model, o, wc, h_max, k0, &errs)) {
      ++r.skipped;
      continue;
    }
    AddWindow(errs, &sums, &r);
  }
  if (r.windows == 0) throw common::InputError(d.source + ": replay found no window of finite samples");
  for (size_t h = 0; h < horizons; ++h) {
    HorizonError& e = r.horizons[h];
    e.position_rms = std::sqrt(sums.p[h] / e.windows);
    e.velocity_rms = std::sqrt(sums.v[h] / e.windows);
    e.attitude_rms_deg = std::sqrt(sums.a[h] / e.windows);
  }
  return r;
}

namespace {

// [SI] the "value" of parameter `name` in a fit report (as fit_report.cc writes it: one object a line).
double ReportValue(const std::string& text, const std::string& source, const std::string& name) {
  const size_t at = text.find("{\"name\": \"" + name + "\"");
  const size_t end = at == std::string::npos ? at : text.find('}', at);
  const size_t v = at == std::string::npos ? at : text.find("\"value\": ", at);
  if (at == std::string::npos || v == std::string::npos || v > end)
    throw common::InputError(source + ": parameters." + name +
                             " (missing) must be in the fit's report (FITTED.report.json of alight calibrate)");
  const char* begin = text.c_str() + v + 9;
  char* stop = nullptr;
  const double value = std::strtod(begin, &stop);
  if (stop == begin || !std::isfinite(value))
    throw common::InputError(source + ": parameters." + name + ".value (" +
                             std::string(begin, std::min<size_t>(20, std::strlen(begin))) +
                             ") must be a finite number");
  return value;
}

}  // namespace

void ApplyFitReport(const std::string& text, const std::string& source, ReplayOptions* o) {
  o->delay = ReportValue(text, source, "delay");
  for (int a = 0; a < 3; ++a) o->command_map[a] = ReportValue(text, source, "command_a" + std::to_string(a));
}

std::string ReplayJson(const ReplayResult& r) {
  std::string j = "{\n  \"vehicle\": " + JsonString(r.vehicle) + ",\n  \"log\": " + JsonString(r.log) + ",\n";
  j += "  \"log_duration_s\": " + Num(r.log_duration) + ",\n  \"windows\": " + std::to_string(r.windows) +
       ",\n  \"skipped\": " + std::to_string(r.skipped) + ",\n  \"position_source\": " + JsonString(r.position_source) +
       ",\n  \"horizons\": [\n";
  for (size_t i = 0; i < r.horizons.size(); ++i) {
    const HorizonError& e = r.horizons[i];
    j += "    {\"horizon_s\": " + Num(e.horizon) + ", \"windows\": " + std::to_string(e.windows) +
         ", \"position_rms_m\": " + Num(e.position_rms) + ", \"position_max_m\": " + Num(e.position_max) +
         ", \"velocity_rms_m_s\": " + Num(e.velocity_rms) + ", \"velocity_max_m_s\": " + Num(e.velocity_max) +
         ", \"attitude_rms_deg\": " + Num(e.attitude_rms_deg) + ", \"attitude_max_deg\": " + Num(e.attitude_max_deg) +
         "}" + (i + 1 < r.horizons.size() ? ",\n" : "\n");
  }
  return j + "  ]\n}\n";
}

}  // namespace alight::calibration
