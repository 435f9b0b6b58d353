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
#include "engine/command_script.h"
#include "engine/episode.h"
#include "guidance/pilot_loop.h"
#include "common/input_error.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"

namespace alight::apps {
namespace {

// "OUT.csv" -> "OUT.scenario.yaml"
std::string ScenarioPathFor(const std::string& log) {
  std::filesystem::path p(log);
  return (p.parent_path() / (p.stem().string() + ".scenario.yaml")).string();
}

}  // namespace

int RunSimulateScenario(int argc, char** argv) {
  CLI::App app("One scenario episode with a simple pilot (docs/simulate.md): the log, and the concrete "
               "scenario beside it (OUT.scenario.yaml) so the episode can be re-run alone.",
               "simulate");
  std::string scenario_path, pilot = "hold", log_path;
  std::optional<std::uint64_t> seed, episode;
  std::optional<double> duration;
  double log_rate = 1000.0;
  bool quiet = false;
  app.add_option("scenario", scenario_path, "scenario file (YAML)")->required();
  app.add_option("--seed", seed, "seed (default: the scenario's)");
  app.add_option("--episode", episode, "episode index (default: the file's, else 0)");
  app.add_option("--pilot", pilot, kPilotHelp)
      ->capture_default_str();
  app.add_option("--log", log_path, "flight log to write (CSV, atomically)")->required();
  app.add_option("--log-rate", log_rate, "[Hz] rows per second per UAV (at most 1000)")->capture_default_str();
  app.add_option("--duration", duration, "[s] time limit (default: the scenario's task.time_limit)");
  app.add_flag("--quiet", quiet, "print only errors");
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;

  const scenarios::ScenarioSpec spec = scenarios::LoadScenarioSpec(scenario_path);
  const scenarios::ConcreteScenario concrete =
      scenarios::Sample(spec, seed.value_or(spec.seed), episode.value_or(scenarios::SpecEpisode(spec)));
  engine::Scenario scenario = scenarios::ParseScenario(concrete);
  if (duration) {
    if (!(*duration > 0) || *duration > 86400)
      throw common::InputError("--duration (" + common::FormatValue(*duration) + ") must be in (0, 86400] s");
    scenario.episode_spec.time_limit = *duration;
  }
  if (!(log_rate > 0.0) || log_rate > 1000.0)
    throw common::InputError("--log-rate (" + common::FormatValue(log_rate) + ") must be in (0, 1000] Hz");
  const int log_every = std::max(1, static_cast<int>(std::lround(1000.0 / log_rate)));

  const EpisodePilots pilots = MakeEpisodePilots(pilot, scenario);
  const std::vector<guidance::Pilot*>& raw = pilots.pilots;

  engine::Episode ep(scenario);
  engine::FlightLogWriter log(log_path, ep.MaxRotors(), engine::Episode::ExtraColumns());
  const auto wall0 = std::chrono::steady_clock::now();
  guidance::RunEpisode(&ep, raw, &log, log_every);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  // The concrete scenario first, then the log: a log is never without the scenario that made it.
  const std::string scenario_out = ScenarioPathFor(log_path);
  common::WriteFileAtomic(scenario_out, scenarios::EmitConcrete(concrete));
  log.Commit();

  bool non_finite = false;
  if (!quiet) {
    std::printf("scenario     %s (%s, seed %llu, episode %llu, %zu UAV%s, pilot %s)\n", scenario.name.c_str(),
                scenario_path.c_str(), (unsigned long long)scenario.seed, (unsigned long long)scenario.episode,
                scenario.uavs.size(), scenario.uavs.size() == 1 ? "" : "s", raw[0]->Name().c_str());
    std::printf("episode      %.3f s simulated in %.3f s wall (%.0fx real time)\n", ep.time(), wall,
                wall > 0 ? ep.time() / wall : 0.0);
  }
  for (int i = 0; i < ep.UavCount(); ++i) {
    const engine::UavOutcome& o = ep.outcome(i);
    non_finite = non_finite || o.reason == engine::EndReason::kNonFinite;
    if (quiet) continue;
    std::printf("uav %d        %s at t = %.3f s%s%s\n", i, engine::EndReasonName(o.reason).c_str(), o.t_end,
                o.detail.empty() ? "" : ": ", o.detail.c_str());
    if (o.touched_down) {
      const auto& td = o.touchdown;
      std::printf("  touchdown  offset (%.3f, %.3f) m = %.3f m from the pad centre, vertical %.2f m/s, "
                  "horizontal %.2f m/s, tilt %.1f deg: %s\n",
                  td.offset.x(), td.offset.y(), td.distance, td.vertical_speed, td.horizontal_speed, td.tilt_deg,
                  td.success ? "success" : "not a success");
    }
    std::printf("  pilot      %d steps, return %.2f%s\n", o.pilot_steps, o.total_reward,
                o.target_ever_lost ? ", target lost from view" : "");
  }
  if (!quiet) std::printf("log          %s (%lld rows), scenario %s\n", log_path.c_str(), log.rows(), scenario_out.c_str());
  if (non_finite) {
    std::fprintf(stderr, "alight simulate: the episode ended on a non-finite state (see above; log written)\n");
    return kExitRunEnded;
  }
  return kExitOk;
}

}  // namespace alight::apps
