// Sample selection and the derived measurements of the fit.
#include "calibration/fit_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/input_error.h"
#include "vehicles/rigid_body.h"

namespace alight::calibration {
namespace {

constexpr double kMinDuration = 1.0;  // [s] of used samples
constexpr long long kMinSamples = 100;
// Ground contact: still (speed and rates below these) within kGroundBand of the log's lowest point for
// at least kGroundMinSeconds in a row, in a log that flies at least kGroundClearance above that point
// (a log that never leaves its lowest metre shows no ground). Not judged by thrust: the starting
// k_thrust may be 40 % off. A hover that still at the lowest point is dropped too; it excites nothing.
constexpr double kGroundStillSpeed = 0.1;  // [m/s]
constexpr double kGroundStillRate = 0.1;   // [rad/s]
constexpr double kGroundBand = 0.1;        // [m]
constexpr double kGroundMinSeconds = 0.2;  // [s]
constexpr double kGroundClearance = 1.0;   // [m]

bool AllFinite(const Eigen::VectorXd& v) { return v.allFinite(); }

// What "saturated" means for this log, for the too-short message.
std::string SaturationRule(logs::CommandKind kind, double margin) {
  const std::string pc = common::FormatValue(100.0 * margin) + " %";
  if (kind == logs::CommandKind::kNormalised)
    return "a command within " + pc + " of 0 or 1, or a measured speed within " + pc + " of rpm_max";
  return "a command, through log.command.map, within " + pc +
         " of the range of rpm_min or rpm_max, or a measured speed within " + pc + " of rpm_max";
}

// Rotor thrust over weight at sample k with the starting k_F: the measured speeds, or the commands
// through the starting map.
double ThrustToWeight(const logs::FlightData& d, long long k, const std::array<double, kParameterCount>& p,
                      bool commands_only) {
  double sum_rpm2 = 0.0;
  if (commands_only)
    for (int i = 0; i < d.rotors; ++i) sum_rpm2 += std::pow(MapCommand(p, d.command[k][i]), 2);
  else
    sum_rpm2 = d.rpm[k].squaredNorm();
  return p[kKThrust] * sum_rpm2 / (p[kMass] * vehicles::kGravity);
}

// Samples where the vehicle stands on the ground (needs position and velocity; all false without).
std::vector<char> GroundContact(const logs::FlightData& d, double dt) {
  const long long N = static_cast<long long>(d.size());
  std::vector<char> ground(N, 0);
  if (d.p_W.empty() || d.v_W.empty()) return ground;
  double z_floor = std::numeric_limits<double>::infinity(), z_top = -z_floor;
  for (const auto& x : d.p_W)
    if (std::isfinite(x.z())) {
      z_floor = std::min(z_floor, x.z());
      z_top = std::max(z_top, x.z());
    }
  if (!(z_top - z_floor >= kGroundClearance)) return ground;
  std::vector<char> still(N, 0);
  for (long long k = 0; k < N; ++k)
    still[k] = d.v_W[k].norm() < kGroundStillSpeed && d.w_B[k].norm() < kGroundStillRate &&
               d.p_W[k].z() < z_floor + kGroundBand;
  const long long min_run = std::max(1LL, static_cast<long long>(std::ceil(kGroundMinSeconds / dt)));
  for (long long k = 0; k < N;) {
    long long e = k;
    while (e < N && still[e]) ++e;
    if (e - k >= min_run)
      for (long long j = k; j < e; ++j) ground[j] = 1;
    k = std::max(e, k + 1);
  }
  return ground;
}

}  // namespace

FitSamples PrepareSamples(const logs::FlightData& d, const vehicles::MulticopterModel& model,
                          const CalibrationConfig& c, const std::array<double, kParameterCount>& p) {
  const std::string& src = d.source;
  const int n = model.RotorCount();
  const double rpm_max = model.params.rpm_max, rpm_min = model.params.rpm_min;
  if (d.size() < 3)
    throw common::InputError(src + ": log (" + std::to_string(d.size()) + " samples) is too short to fit");
  if (d.q_WB.empty()) throw common::InputError(src + ": attitude (quaternion) is missing: the fit needs it");
  if (d.w_B.empty()) throw common::InputError(src + ": body rates are missing: the fit needs them");
  if (d.rotors != n)
    throw common::InputError(src + ": motors (" + std::to_string(d.rotors) +
                             " in the log) must match the vehicle's rotors (" + std::to_string(n) + ", " +
                             model.params.name + ")");
  if (d.rpm.empty() && d.command.empty())
    throw common::InputError(src +
                             ": measured rotor speeds (rpm) and motor commands are missing: the fit needs one of them");
  const bool commands_only = d.rpm.empty();
  if (d.acc_B.empty() && d.v_W.empty())
    throw common::InputError(src +
                             ": specific force is missing: the log needs acc columns or velocity to differentiate");

  FitSamples s;
  SampleStats& st = s.stats;
  const long long N = static_cast<long long>(d.size());
  st.total = N;
  std::vector<double> steps(N - 1);
  for (long long k = 0; k + 1 < N; ++k) steps[k] = d.t[k + 1] - d.t[k];
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  st.dt = steps[steps.size() / 2];
  st.specific_force_source = d.acc_B.empty() ? "differentiated velocity" : "acc columns";
  st.rotor_speed_source = commands_only ? "commands through the motor model" : "measured";
  s.half_span = std::max(1, static_cast<int>(std::lround(c.derivative_half_span / st.dt)));
  const int h = s.half_span;

  // Per-sample checks; ok[k] = usable as a centre or a neighbour.
  const bool normalised = d.command_kind == logs::CommandKind::kNormalised;
  const double margin = c.saturation_margin;
  const std::vector<char> ground = GroundContact(d, st.dt);
  std::vector<char> ok(N, 1);
  for (long long k = 0; k < N; ++k) {
    const bool finite = d.q_WB[k].coeffs().allFinite() && d.w_B[k].allFinite() &&
                        (commands_only ? AllFinite(d.command[k]) : AllFinite(d.rpm[k])) &&
                        (d.acc_B.empty() ? d.v_W[k].allFinite() : d.acc_B[k].allFinite()) &&
                        (d.v_W.empty() || d.v_W[k].allFinite());
    if (!finite) {
      ok[k] = 0;
      ++st.non_finite;
      continue;
    }
    if (c.time_range && (d.t[k] < (*c.time_range)[0] || d.t[k] > (*c.time_range)[1])) {
      ok[k] = 0;
      ++st.outside_time_range;
      continue;
    }
    if (!d.armed.empty() && !d.armed[k]) {
      ok[k] = 0;
      ++st.disarmed;
      continue;
    }
    if (ThrustToWeight(d, k, p, commands_only) < c.min_thrust_to_weight) {
      ok[k] = 0;
      ++st.landed;
      continue;
    }
    if (ground[k]) {
      ok[k] = 0;
      ++st.ground_contact;
      continue;
    }
    bool saturated = !commands_only && d.rpm[k].maxCoeff() >= rpm_max * (1.0 - margin);
    if (!d.command.empty() && d.command[k].allFinite()) {
      for (int i = 0; i < n; ++i) {
        const double u = d.command[k][i];
        if (normalised) {
          saturated = saturated || u >= 1.0 - margin || u <= margin;
        } else {  // rpm commands, through the (starting) map as the fit reads them
          const double c_rpm = MapCommand(p, u);
          saturated = saturated || c_rpm >= rpm_max - margin * (rpm_max - rpm_min) ||
                      c_rpm <= rpm_min + margin * (rpm_max - rpm_min);
        }
      }
    }
    if (saturated) {
      ok[k] = 0;
      ++st.saturated;
    }
  }
  // A centre needs its whole central-difference span.
  std::vector<long long> bad(N + 1, 0);
  for (long long k = 0; k < N; ++k) bad[k + 1] = bad[k] + (ok[k] ? 0 : 1);
  auto span_ok = [&](long long a, long long b) { return a >= 0 && b < N && bad[b + 1] - bad[a] == 0; };
  const Eigen::Vector3d g_W(0.0, 0.0, vehicles::kGravity);
  // Rotor moments per unit k_F and per unit k_M, through the vehicle's own equations.
  vehicles::RigidBodyModel<double> unit_f = vehicles::RigidBodyModel<double>::FromModel(model), unit_m = unit_f;
  unit_f.k_thrust = 1.0;
  unit_f.k_moment = 0.0;
  unit_m.k_thrust = 0.0;
  unit_m.k_moment = 1.0;
  const bool rotor_drag = RotorDragInModel(c, p);
  // The span centred on k: its measurements, and (with measured speeds) the rotor terms.
  auto add_span = [&](long long k) {
    const double span_t = d.t[k + h] - d.t[k - h];
    Eigen::Vector3d acc = Eigen::Vector3d::Zero(), v_B = Eigen::Vector3d::Zero(), m_F = Eigen::Vector3d::Zero(),
                    m_M = Eigen::Vector3d::Zero(), prod = Eigen::Vector3d::Zero();
    double sum2 = 0.0, air = 0.0;
    RotorDragTerms drag_mean;
    std::vector<RotorDragTerms> drag_per_sample;
    for (long long j = k - h; j < k + h; ++j) {  // the samples whose step lies inside the span
      const Eigen::Matrix3d Rj = d.q_WB[j].toRotationMatrix();
      if (!d.acc_B.empty()) acc += d.acc_B[j];
      const Eigen::Vector3d v_Bj =
          d.v_W.empty() ? Eigen::Vector3d::Zero().eval() : Eigen::Vector3d(Rj.transpose() * d.v_W[j]);
      v_B += v_Bj;
      air += v_Bj.head<2>().norm();
      if (!commands_only) {
        sum2 += d.rpm[j].squaredNorm();
        m_F += vehicles::RotorWrench<double>(unit_f, d.rpm[j]).moment_B;
        m_M += vehicles::RotorWrench<double>(unit_m, d.rpm[j]).moment_B;
        if (rotor_drag) drag_mean += RotorDragTermsOf(unit_f, d.rpm[j], v_Bj, d.w_B[j]);
      } else if (rotor_drag) {
        for (int i = 0; i < n; ++i)
          drag_per_sample.push_back(RotorDragTermsOf(unit_f, Eigen::VectorXd::Unit(n, i), v_Bj, d.w_B[j]));
      }
      const Eigen::Vector3d& w = d.w_B[j];
      prod += Eigen::Vector3d(w[1] * w[2], w[0] * w[2], w[0] * w[1]);
    }
    const double inv = 1.0 / double(2 * h);
    s.air_speed.push_back(air * inv);
    if (rotor_drag && commands_only) s.rotor_drag_per_sample.push_back(std::move(drag_per_sample));
    if (rotor_drag && !commands_only) s.rotor_drag.push_back(drag_mean *= inv);
    const Eigen::Matrix3d R = d.q_WB[k].toRotationMatrix();
    s.index.push_back(static_cast<int>(k));
    s.w_dot_meas.push_back((d.w_B[k + h] - d.w_B[k - h]) / span_t);
    if (!d.acc_B.empty())
      s.f_meas.push_back(acc * inv);
    else
      s.f_meas.push_back(R.transpose() * ((d.v_W[k + h] - d.v_W[k - h]) / span_t + g_W));
    s.v_B.push_back(v_B * inv);
    s.products.push_back(prod * inv);
    if (commands_only) return;
    s.sum_rpm2.push_back(sum2 * inv);
    s.m_F.push_back(m_F * inv);
    s.m_M.push_back(m_M * inv);
  };
  if (!commands_only) {
    for (long long k = h; k + h < N; k += 2 * h) {
      if (!span_ok(k - h, k + h)) {
        k -= 2 * h - 1;  // slide by one sample until a whole span fits
        continue;
      }
      add_span(k);
    }
  } else {
    // Command windows: whole spans side by side, the motor model run in from the commands over
    // five time constants (at the slower starting gain) before each, plus the delay's history.
    const double k_slow = std::min(p[kMotorGain], p[kMotorGainDown]);
    if (!(k_slow > 0.0))
      throw common::InputError(src + ": motor_gain (" + common::FormatValue(k_slow) +
                               " 1/s at the start) must be > 0 to predict rotor speeds from the commands");
    s.commands_only = true;
    s.command_window_spans = std::max(1, static_cast<int>(std::lround(c.motor_window / (2 * h * st.dt))));
    s.command_warmup = static_cast<int>(std::ceil(5.0 / k_slow / st.dt));
    st.command_warmup = s.command_warmup;
    const double max_delay = c.parameters[kDelay].fit ? c.parameters[kDelay].upper.value_or(0.2) : p[kDelay];
    s.window_lead = static_cast<int>(std::ceil(max_delay / st.dt)) + 2;
    const long long W = 2LL * h * s.command_window_spans, before = s.window_lead + s.command_warmup;
    for (long long k = before; k + W < N;) {
      bool good = span_ok(k, k + W);
      for (long long j = k - before; good && j < k + W; ++j) good = d.command[j].allFinite();
      for (long long j = k - before; good && j < k + W; ++j)
        good = std::abs(d.t[j + 1] - d.t[j] - st.dt) <= 0.01 * st.dt;
      if (!good) {
        ++k;
        continue;
      }
      s.command_window_start.push_back(static_cast<int>(k));
      s.command_window_first.push_back(static_cast<int>(s.index.size()));
      for (int q = 0; q < s.command_window_spans; ++q) add_span(k + 2LL * h * q + h);
      k += W;
    }
    st.motor_windows = static_cast<int>(s.command_window_start.size());
  }
  st.used = static_cast<long long>(s.index.size()) * 2 * h;
  const double used_s = double(st.used) * st.dt;
  if (st.used < kMinSamples || used_s < kMinDuration)
    throw common::InputError(
        src + ": usable flight (" + std::to_string(st.used) + " samples, " + common::FormatValue(used_s) + " s of " +
        common::FormatValue(d.duration()) + " s: " + std::to_string(st.landed) + " landed, " +
        std::to_string(st.ground_contact) + " on the ground, " + std::to_string(st.saturated) + " saturated (" +
        SaturationRule(d.command_kind, c.saturation_margin) + "), " + std::to_string(st.non_finite) + " non-finite, " +
        std::to_string(st.disarmed) + " disarmed) must be at least " + common::FormatValue(kMinDuration) + " s");

  // Motor windows: uniform steps, finite commands over the lead, usable samples inside.
  if (!d.command.empty() && !commands_only) {
    s.window_steps = std::max(1, static_cast<int>(std::lround(c.motor_window / st.dt)));
    const double max_delay = c.parameters[kDelay].fit ? c.parameters[kDelay].upper.value_or(0.2) : p[kDelay];
    s.window_lead = static_cast<int>(std::ceil(max_delay / st.dt)) + 2;
    for (long long k = s.window_lead; k + s.window_steps < N;) {
      const long long a = k - s.window_lead, b = k + s.window_steps;
      bool good = span_ok(k, b);
      for (long long j = a; good && j <= b; ++j) good = d.command[j].allFinite();
      for (long long j = a; good && j < b; ++j) good = std::abs(d.t[j + 1] - d.t[j] - st.dt) <= 0.01 * st.dt;
      if (!good) {
        ++k;
        continue;
      }
      s.window_start.push_back(static_cast<int>(k));
      k += s.window_steps;
    }
    st.motor_windows = static_cast<int>(s.window_start.size());
  }
  return s;
}

}  // namespace alight::calibration
