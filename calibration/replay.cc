// Replay windows through engine::World.
#include "calibration/replay.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "calibration/fit_report.h"
#include "engine/flight_log.h"
#include "common/input_error.h"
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

}  // namespace

ReplayResult Replay(const logs::FlightData& d, std::shared_ptr<const vehicles::MulticopterModel> model, const ReplayOptions& o) {
  const std::string& src = d.source;
  if (d.p_W.empty() || d.v_W.empty() || d.q_WB.empty() || d.w_B.empty())
    throw common::InputError(src + ": replay needs position, velocity, attitude and body rates");
  if (d.command.empty()) throw common::InputError(src + ": replay needs the motor commands (rpm_cmd or a command column map)");
  if (d.rotors != model->RotorCount())
    throw common::InputError(src + ": motors (" + std::to_string(d.rotors) + ") must match the vehicle's rotors (" +
                             std::to_string(model->RotorCount()) + ")");
  if (o.horizons.empty()) throw common::InputError("replay: horizons (none) must list at least one");
  const double h_max = *std::max_element(o.horizons.begin(), o.horizons.end());
  if (d.duration() < h_max)
    throw common::InputError(src + ": log (" + common::FormatValue(d.duration()) + " s) is shorter than the longest horizon (" +
                             common::FormatValue(h_max) + " s)");
  const auto map = [&](double u) { return o.command_map[0] + o.command_map[1] * u + o.command_map[2] * u * u; };

  ReplayResult r;
  r.vehicle = model->params.name;
  r.log = src;
  r.log_duration = d.duration();
  std::vector<double> sum_p(o.horizons.size()), sum_v(o.horizons.size()), sum_a(o.horizons.size());
  r.horizons.resize(o.horizons.size());
  for (size_t i = 0; i < o.horizons.size(); ++i) r.horizons[i].horizon = o.horizons[i];

  engine::WorldConfig wc;
  wc.ground_plane = false;  // the log's z need not be height above a flat ground
  const double dt = wc.dt;
  const int steps = static_cast<int>(std::lround(h_max / dt));
  const double tol = 0.5 * dt + 1e-9;
  for (double t0 = d.t.front(); t0 + h_max <= d.t.back() + 1e-9; t0 += o.stride) {
    const size_t k0 = static_cast<size_t>(std::lower_bound(d.t.begin(), d.t.end(), t0 - 1e-9) - d.t.begin());
    if (k0 >= d.size() || !Finite(d, k0)) {
      ++r.skipped;
      continue;
    }
    engine::World world(wc);
    engine::UavInitialState init;
    const double ts = d.t[k0];
    init.p_W = d.p_W[k0];
    init.v_W = d.v_W[k0];
    init.euler = vehicles::EulerZXYFromRotation(d.q_WB[k0].toRotationMatrix());
    init.w_B = d.w_B[k0];
    init.rpm = Eigen::VectorXd(d.rotors);
    for (int i = 0; i < d.rotors; ++i)
      init.rpm[i] = !d.rpm.empty() && std::isfinite(d.rpm[k0][i]) ? d.rpm[k0][i] : map(d.command[k0][i]);
    world.AddUav(model, init);
    Eigen::VectorXd rpm_des(d.rotors);
    size_t kc = k0, kl = k0;
    bool ok = true;
    std::vector<Eigen::Vector3d> errs(o.horizons.size(), Eigen::Vector3d::Constant(std::nan("")));
    for (int s = 0; s < steps && ok; ++s) {
      const double t = ts + double(s) * dt - o.delay;
      while (kc + 1 < d.size() && d.t[kc + 1] <= t + 1e-9) ++kc;
      while (kc > 0 && d.t[kc] > t + 1e-9) --kc;  // a delay reaches back before the window
      if (!d.command[kc].allFinite()) {
        ok = false;
        break;
      }
      for (int i = 0; i < d.rotors; ++i) rpm_des[i] = map(d.command[kc][i]);
      world.SetCommand(0, engine::UavCommand::MotorSpeeds(rpm_des));
      if (!world.Step()) {
        ok = false;
        break;
      }
      const double t_now = ts + double(s + 1) * dt;
      for (size_t h = 0; h < o.horizons.size(); ++h) {
        if (std::lround(o.horizons[h] / dt) != s + 1) continue;
        while (kl + 1 < d.size() && d.t[kl + 1] <= t_now + tol) ++kl;
        if (std::abs(d.t[kl] - t_now) > std::max(tol, 0.5 * (d.t[std::min(kl + 1, d.size() - 1)] - d.t[kl]) + 1e-9) ||
            !d.p_W[kl].allFinite() || !d.v_W[kl].allFinite() || !d.q_WB[kl].coeffs().allFinite()) {
          ok = false;
          break;
        }
        const engine::World::Motion m = world.UavMotion(0);
        const Eigen::Matrix3d R_rel = d.q_WB[kl].toRotationMatrix().transpose() * m.R_WB;
        const double angle = std::acos(std::clamp((R_rel.trace() - 1.0) / 2.0, -1.0, 1.0));
        errs[h] = {(m.p_W - d.p_W[kl]).norm(), (m.v_W - d.v_W[kl]).norm(), angle * 180.0 / std::numbers::pi};
      }
    }
    if (!ok) {
      ++r.skipped;
      continue;
    }
    ++r.windows;
    for (size_t h = 0; h < o.horizons.size(); ++h) {
      HorizonError& e = r.horizons[h];
      ++e.windows;
      sum_p[h] += errs[h][0] * errs[h][0];
      sum_v[h] += errs[h][1] * errs[h][1];
      sum_a[h] += errs[h][2] * errs[h][2];
      e.position_max = std::max(e.position_max, errs[h][0]);
      e.velocity_max = std::max(e.velocity_max, errs[h][1]);
      e.attitude_max_deg = std::max(e.attitude_max_deg, errs[h][2]);
    }
  }
  if (r.windows == 0) throw common::InputError(src + ": replay found no window of finite samples");
  for (size_t h = 0; h < o.horizons.size(); ++h) {
    HorizonError& e = r.horizons[h];
    e.position_rms = std::sqrt(sum_p[h] / e.windows);
    e.velocity_rms = std::sqrt(sum_v[h] / e.windows);
    e.attitude_rms_deg = std::sqrt(sum_a[h] / e.windows);
  }
  return r;
}

std::string ReplayJson(const ReplayResult& r) {
  std::string j = "{\n  \"vehicle\": " + JsonString(r.vehicle) + ",\n  \"log\": " + JsonString(r.log) + ",\n";
  j += "  \"log_duration_s\": " + Num(r.log_duration) + ",\n  \"windows\": " + std::to_string(r.windows) +
       ",\n  \"skipped\": " + std::to_string(r.skipped) + ",\n  \"horizons\": [\n";
  for (size_t i = 0; i < r.horizons.size(); ++i) {
    const HorizonError& e = r.horizons[i];
    j += "    {\"horizon_s\": " + Num(e.horizon) + ", \"windows\": " + std::to_string(e.windows) +
         ", \"position_rms_m\": " + Num(e.position_rms) + ", \"position_max_m\": " + Num(e.position_max) +
         ", \"velocity_rms_m_s\": " + Num(e.velocity_rms) + ", \"velocity_max_m_s\": " + Num(e.velocity_max) +
         ", \"attitude_rms_deg\": " + Num(e.attitude_rms_deg) + ", \"attitude_max_deg\": " + Num(e.attitude_max_deg) + "}" +
         (i + 1 < r.horizons.size() ? ",\n" : "\n");
  }
  return j + "  ]\n}\n";
}

}  // namespace alight::calibration
