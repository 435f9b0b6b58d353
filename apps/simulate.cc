// alight simulate: a scripted flight of one vehicle, logged to CSV.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "apps/cli.h"
#include "apps/commands.h"
#include "common/csv.h"
#include "common/input_error.h"
#include "engine/command_script.h"
#include "engine/flight_log.h"
#include "engine/world.h"
#include "scenarios/vehicle_file.h"

namespace alight::apps {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

Eigen::Vector3d ParseStart(const std::string& text) {
  const auto fields = common::SplitCsvLine(text);
  Eigen::Vector3d p;
  if (fields.size() != 3) throw common::InputError("--start (" + text + ") must be x,y,z in metres");
  for (int i = 0; i < 3; ++i)
    if (!common::ParseDouble(fields[i], &p[i]) || !std::isfinite(p[i]))
      throw common::InputError("--start (" + text + ") must be x,y,z in metres");
  return p;
}

// The command line of alight simulate (the scripted flight).
struct SimulateArgs {
  std::string vehicle_path, commands_path, log_path, start = "0,0,10";
  double duration = -1.0, log_rate = 1000.0;
  bool quiet = false;
};

/// Parses argv into *a. Returns -1 to go on, or the exit code to return now (0 after --help).
int ParseSimulateArgs(int argc, char** argv, SimulateArgs* a) {
  CLI::App app(
      "Scripted flight: a vehicle flies a motor-speed or attitude-level command script "
      "(docs/simulate.md). For a scenario episode: alight simulate SCENARIO.yaml --help.",
      "simulate");
  app.add_option("--vehicle", a->vehicle_path, "vehicle file, or a shipped vehicle's name (paper-quad, t810-hexa)")
      ->required();
  app.add_option("--commands", a->commands_path,
                 "command script (CSV): t with rpm_1..rpm_N, or t, roll_deg, "
                 "pitch_deg, yaw_deg, climb_rate")
      ->required();
  app.add_option("--log", a->log_path, "flight log to write (CSV, written atomically)")->required();
  app.add_option("--duration", a->duration, "[s] flight time (default: the script's last row time)");
  app.add_option("--start", a->start, "[m] start position x,y,z in W")->capture_default_str();
  app.add_option("--log-rate", a->log_rate, "[Hz] rows per second of flight (at most 1000, the physics rate)")
      ->capture_default_str();
  app.add_flag("--quiet", a->quiet, "print only errors");
  return ParseArgs(app, argc, argv);
}

/// The start: at --start, with the motors at the first row's speeds or heading the first row's yaw.
engine::UavInitialState InitialState(const std::string& start, const engine::CommandScript& script) {
  engine::UavInitialState init;
  init.p_W = ParseStart(start);
  const engine::UavCommand& first = script.commands.front();
  if (first.mode == engine::UavCommand::Mode::kMotorSpeeds) {
    init.rpm = first.rpm_des;
  } else {
    init.euler[2] = first.attitude.yaw;
  }
  return init;
}

// What the summary reports of a flight besides the final state.
struct FlightStats {
  long long steps = 0;    ///< physics steps asked for
  double max_tilt = 0.0;  ///< [rad] largest tilt of the body z axis from the vertical
  double min_z = 0.0;     ///< [m] lowest altitude
  double wall = 0.0;      ///< [s] wall time of the flight
};

/// Flies UAV 0 of `world` through the script for `duration` [s] (or until the run ends), a log row every
/// log_every steps (and the last), then commits the log. start_z: [m] the start altitude.
FlightStats Fly(engine::World* world, const engine::CommandScript& script, double duration, long long log_every,
                double start_z, engine::FlightLogWriter* log) {
  const double dt = world->config().dt;
  FlightStats stats;
  log->Append(0.0, world->Uav(0));
  stats.steps = std::llround(duration / dt);
  stats.min_z = start_z;
  const auto wall_start = std::chrono::steady_clock::now();
  for (long long k = 0; k < stats.steps; ++k) {
    world->SetCommand(0, script.At(double(k) * dt));
    const bool ok = world->Step();
    const engine::UavSnapshot s = world->Uav(0);
    stats.max_tilt = std::max(stats.max_tilt, std::acos(std::clamp(s.q_WB.toRotationMatrix()(2, 2), -1.0, 1.0)));
    stats.min_z = std::min(stats.min_z, s.p_W.z());
    if (!ok || (k + 1) % log_every == 0) log->Append(world->time(), s);
    if (!ok) break;
  }
  log->Commit();
  stats.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return stats;
}

void PrintSummary(const SimulateArgs& a, const vehicles::MulticopterModel& model, const engine::CommandScript& script,
                  const engine::World& world, const FlightStats& stats, long long log_rows) {
  const engine::UavSnapshot s = world.Uav(0);
  const double dt = world.config().dt;
  std::printf("vehicle      %s (%s, %d rotors, hover %.0f rpm)\n", model.params.name.c_str(),
              vehicles::FrameTypeName(model.params.frame).c_str(), model.RotorCount(), model.hover_rpm);
  std::printf("script       %s (%s, %zu rows)\n", a.commands_path.c_str(),
              script.kind == engine::CommandScript::Kind::kMotorSpeeds ? "motor speeds" : "attitude", script.t.size());
  std::printf("flight       %.3f s in %lld steps of %.0f ms, %.4f s wall (%.0fx real time)\n", world.time(),
              stats.steps, dt * 1e3, stats.wall, stats.wall > 0 ? world.time() / stats.wall : 0.0);
  std::printf("final        position (%.3f, %.3f, %.3f) m, velocity (%.3f, %.3f, %.3f) m/s\n", s.p_W.x(), s.p_W.y(),
              s.p_W.z(), s.v_W.x(), s.v_W.y(), s.v_W.z());
  std::printf("             roll %.2f deg, pitch %.2f deg, yaw %.2f deg\n", s.euler[0] * kRadToDeg,
              s.euler[1] * kRadToDeg, s.euler[2] * kRadToDeg);
  std::printf("extremes     max tilt %.2f deg, min altitude %.3f m\n", stats.max_tilt * kRadToDeg, stats.min_z);
  std::printf("log          %s (%lld rows)\n", a.log_path.c_str(), log_rows);
}

}  // namespace

int RunSimulate(int argc, char** argv) {
  if (argc > 1 && argv[1][0] != '-') return RunSimulateScenario(argc, argv);
  SimulateArgs a;
  if (int rc = ParseSimulateArgs(argc, argv, &a); rc >= 0) return rc;

  const auto model = scenarios::LoadVehicleModel(a.vehicle_path);
  const engine::CommandScript script = engine::LoadCommandScript(a.commands_path, *model);
  const double duration = a.duration < 0.0 ? script.EndTime() : a.duration;
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw common::InputError("--duration (" + common::FormatValue(duration) +
                             ") must be > 0 (the script ends at t = 0; give --duration)");
  engine::World world;
  const double dt = world.config().dt;
  if (!(a.log_rate > 0.0) || a.log_rate > 1.0 / dt)
    throw common::InputError("--log-rate (" + common::FormatValue(a.log_rate) + ") must be in (0, 1000] Hz");
  const long long log_every = std::max(1LL, std::llround(1.0 / (dt * a.log_rate)));

  const engine::UavInitialState init = InitialState(a.start, script);
  world.AddUav(model, init);
  engine::FlightLogWriter log(a.log_path, model->RotorCount());
  const FlightStats stats = Fly(&world, script, duration, log_every, init.p_W.z(), &log);

  if (!world.status().running) {
    std::fprintf(stderr, "alight simulate: run ended at t = %.3f s: %s (log written up to there: %s)\n",
                 world.status().t_end, world.status().reason.c_str(), a.log_path.c_str());
    return kExitRunEnded;
  }
  if (!a.quiet) PrintSummary(a, *model, script, world, stats, log.rows());
  return kExitOk;
}

}  // namespace alight::apps
