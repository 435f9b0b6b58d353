// alight simulate SCENARIO.yaml: one episode of a scenario with a simple pilot, logged beside the
// concrete scenario it ran.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "apps/cli.h"
#include "apps/commands.h"
#include "apps/pilots.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "engine/command_script.h"
#include "engine/episode.h"
#include "guidance/pilot_loop.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"

namespace alight::apps {
namespace {

// "OUT.csv" -> "OUT.scenario.yaml"
std::string ScenarioPathFor(const std::string& log) {
  std::filesystem::path p(log);
  return (p.parent_path() / (p.stem().string() + ".scenario.yaml")).string();
}

// The command line of alight simulate SCENARIO.yaml.
struct SimulateScenarioArgs {
  std::string scenario_path, pilot = "hold", log_path;
  std::optional<std::uint64_t> seed, episode;
  std::optional<double> duration;
  double log_rate = 1000.0;
  bool quiet = false;
};

/// Parses argv into *a. Returns -1 to go on, or the exit code to return now (0 after --help).
int ParseSimulateScenarioArgs(int argc, char** argv, SimulateScenarioArgs* a) {
  CLI::App app(
      "One scenario episode with a simple pilot (docs/simulate.md): the log, and the concrete "
      "scenario beside it (OUT.scenario.yaml) so the episode can be re-run alone.",
      "simulate");
  app.add_option("scenario", a->scenario_path, "scenario file (YAML)")->required();
  app.add_option("--seed", a->seed, "seed (default: the scenario's)");
  app.add_option("--episode", a->episode, "episode index (default: the file's, else 0)");
  app.add_option("--pilot", a->pilot, kPilotHelp)->capture_default_str();
  app.add_option("--log", a->log_path, "flight log to write (CSV, atomically)")->required();
  app.add_option("--log-rate", a->log_rate, "[Hz] rows per second per UAV (at most 1000)")->capture_default_str();
  app.add_option("--duration", a->duration, "[s] time limit (default: the scenario's task.time_limit)");
  app.add_flag("--quiet", a->quiet, "print only errors");
  return ParseArgs(app, argc, argv);
}

/// The first summary lines: the scenario and pilot, and the episode's simulated and wall time.
void PrintEpisode(const SimulateScenarioArgs& a, const engine::Scenario& scenario, const engine::Episode& ep,
                  const std::string& pilot_name, double wall) {
  std::printf("scenario     %s (%s, seed %llu, episode %llu, %zu UAV%s, pilot %s)\n", scenario.name.c_str(),
              a.scenario_path.c_str(), (unsigned long long)scenario.seed, (unsigned long long)scenario.episode,
              scenario.uavs.size(), scenario.uavs.size() == 1 ? "" : "s", pilot_name.c_str());
  std::printf("episode      %.3f s simulated in %.3f s wall (%.0fx real time)\n", ep.time(), wall,
              wall > 0 ? ep.time() / wall : 0.0);
}

/// How UAV i's episode ended: the end reason, the touchdown if any, the pilot's steps and return.
void PrintOutcome(int i, const engine::UavOutcome& o) {
  std::printf("uav %d        %s at t = %.3f s%s%s\n", i, engine::EndReasonName(o.reason).c_str(), o.t_end,
              o.detail.empty() ? "" : ": ", o.detail.c_str());
  if (o.touched_down) {
    const auto& td = o.touchdown;
    std::printf(
        "  touchdown  offset (%.3f, %.3f) m = %.3f m from the pad centre, vertical %.2f m/s, "
        "horizontal %.2f m/s, tilt %.1f deg: %s\n",
        td.offset.x(), td.offset.y(), td.distance, td.vertical_speed, td.horizontal_speed, td.tilt_deg,
        td.success ? "success" : "not a success");
  }
  std::printf("  pilot      %d steps, return %.2f%s\n", o.pilot_steps, o.total_reward,
              o.target_ever_lost ? ", target lost from view" : "");
}

}  // namespace

int RunSimulateScenario(int argc, char** argv) {
  SimulateScenarioArgs a;
  if (int rc = ParseSimulateScenarioArgs(argc, argv, &a); rc >= 0) return rc;

  const scenarios::ScenarioSpec spec = scenarios::LoadScenarioSpec(a.scenario_path);
  const scenarios::ConcreteScenario concrete =
      scenarios::Sample(spec, a.seed.value_or(spec.seed), a.episode.value_or(scenarios::SpecEpisode(spec)));
  engine::Scenario scenario = scenarios::ParseScenario(concrete);
  if (a.duration) {
    if (!(*a.duration > 0) || *a.duration > 86400)
      throw common::InputError("--duration (" + common::FormatValue(*a.duration) + ") must be in (0, 86400] s");
    scenario.episode_spec.time_limit = *a.duration;
  }
  if (!(a.log_rate > 0.0) || a.log_rate > 1000.0)
    throw common::InputError("--log-rate (" + common::FormatValue(a.log_rate) + ") must be in (0, 1000] Hz");
  const int log_every = std::max(1, static_cast<int>(std::lround(1000.0 / a.log_rate)));

  const EpisodePilots pilots = MakeEpisodePilots(a.pilot, scenario);
  const std::vector<guidance::Pilot*>& raw = pilots.pilots;

  engine::Episode ep(scenario);
  engine::FlightLogWriter log(a.log_path, ep.MaxRotors(), engine::Episode::ExtraColumns());
  const auto wall0 = std::chrono::steady_clock::now();
  guidance::RunEpisode(&ep, raw, &log, log_every);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  // The concrete scenario first, then the log: a log is never without the scenario that made it.
  const std::string scenario_out = ScenarioPathFor(a.log_path);
  common::WriteFileAtomic(scenario_out, scenarios::EmitConcrete(concrete));
  log.Commit();

  if (!a.quiet) PrintEpisode(a, scenario, ep, raw[0]->Name(), wall);
  bool non_finite = false;
  for (int i = 0; i < ep.UavCount(); ++i) {
    const engine::UavOutcome& o = ep.outcome(i);
    non_finite = non_finite || o.reason == engine::EndReason::kNonFinite;
    if (!a.quiet) PrintOutcome(i, o);
  }
  if (!a.quiet)
    std::printf("log          %s (%lld rows), scenario %s\n", a.log_path.c_str(), log.rows(), scenario_out.c_str());
  if (non_finite) {
    std::fprintf(stderr, "alight simulate: the episode ended on a non-finite state (see above; log written)\n");
    return kExitRunEnded;
  }
  return kExitOk;
}

}  // namespace alight::apps
