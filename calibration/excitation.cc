// Excitation flights: multisine commands through engine::World, with seeded sensor noise.
#include "calibration/excitation.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>

#include "engine/flight_log.h"
#include "engine/world.h"

namespace alight::calibration {
namespace {

constexpr double kPi = std::numbers::pi;

// A zero-mean sum of sines at incommensurate frequencies [Hz] with random phases, peak `amplitude`.
class Multisine {
 public:
  Multisine(std::initializer_list<double> hz, double amplitude, std::mt19937_64* rng) : hz_(hz) {
    std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
    for (size_t i = 0; i < hz_.size(); ++i) phase_.push_back(phase(*rng));
    amplitude_ = amplitude / double(hz_.size());
  }
  double operator()(double t) const {
    double v = 0.0;
    for (size_t i = 0; i < hz_.size(); ++i) v += std::sin(2.0 * kPi * hz_[i] * t + phase_[i]);
    return amplitude_ * v;
  }

 private:
  std::vector<double> hz_, phase_;
  double amplitude_ = 0.0;
};

}  // namespace

logs::FlightData SimulateExcitationFlight(std::shared_ptr<const vehicles::MulticopterModel> model,
                                          const ExcitationOptions& o) {
  std::mt19937_64 rng(o.seed);
  const double deg = kPi / 180.0;
  const Multisine roll({0.31, 0.73, 1.37, 2.11, 3.3}, o.tilt_deg * deg, &rng);
  const Multisine pitch({0.23, 0.61, 1.19, 1.93, 2.9}, o.tilt_deg * deg, &rng);
  const Multisine yaw({0.13, 0.37, 0.83}, o.yaw_deg * deg, &rng);
  const Multisine climb({0.17, 0.47, 1.1}, o.climb_rate, &rng);
  std::normal_distribution<double> unit(0.0, 1.0);
  auto noise3 = [&](double s) {
    return s > 0 ? Eigen::Vector3d(s * unit(rng), s * unit(rng), s * unit(rng)) : Eigen::Vector3d::Zero().eval();
  };

  engine::World world;
  engine::UavInitialState init;
  init.p_W = {0.0, 0.0, o.start_altitude};
  world.AddUav(model, init);
  const int n = model->RotorCount();
  const double dt = world.config().dt;
  const long long steps = std::llround(o.duration / dt);

  std::optional<engine::FlightLogWriter> csv;
  if (!o.csv_path.empty())
    csv.emplace(o.csv_path, n, o.specific_force ? engine::SpecificForceColumns() : std::vector<std::string>{});

  logs::FlightData d;
  d.source = o.csv_path.empty() ? "excitation flight" : o.csv_path;
  d.rotors = n;
  d.command_kind = logs::CommandKind::kRpm;
  auto log = [&](double t, engine::UavSnapshot s) {
    s.p_W += noise3(o.noise_position);
    s.v_W += noise3(o.noise_velocity);
    s.w_B += noise3(o.noise_gyro);
    s.acc_B += noise3(o.noise_acc);
    if (o.noise_rpm > 0)
      for (int i = 0; i < n; ++i) s.rpm[i] += o.noise_rpm * unit(rng);
    d.t.push_back(t);
    d.p_W.push_back(s.p_W);
    d.v_W.push_back(s.v_W);
    d.q_WB.push_back(s.q_WB);
    d.w_B.push_back(s.w_B);
    if (o.specific_force) d.acc_B.push_back(s.acc_B);
    d.rpm.push_back(s.rpm);
    d.command.push_back(s.rpm_cmd);
    if (csv)
      csv->Append(
          t, s, o.specific_force ? std::vector<double>{s.acc_B.x(), s.acc_B.y(), s.acc_B.z()} : std::vector<double>{});
  };
  log(0.0, world.Uav(0));
  for (long long k = 0; k < steps; ++k) {
    const double t = double(k) * dt;
    // Ramp the excitation in over the first second so that the start is hover.
    const double ramp = std::min(1.0, t);
    vehicles::AttitudeCommand a;
    a.roll = ramp * roll(t);
    a.pitch = ramp * pitch(t);
    if (o.cruise_deg > 0.0) {  // the swings start at zero: sin(0)
      a.pitch += o.cruise_deg * deg * std::sin(2.0 * kPi * o.cruise_hz * t);
      a.roll += o.cruise_deg * deg * std::sin(2.0 * kPi * 0.7 * o.cruise_hz * t);
    }
    a.yaw = ramp * yaw(t);
    a.climb_rate = ramp * climb(t);
    world.SetCommand(0, engine::UavCommand::Attitude(a));
    if (!world.Step()) throw std::runtime_error("excitation flight ended: " + world.status().reason);
    log(world.time(), world.Uav(0));
  }
  if (csv) csv->Commit();
  // The rpm_cmd of row k drove the step that ended at t_k: move it to t_(k-1), when it was issued.
  for (size_t k = 0; k + 1 < d.command.size(); ++k) d.command[k] = d.command[k + 1];
  d.command.back().setConstant(std::nan(""));
  return d;
}

}  // namespace alight::calibration
