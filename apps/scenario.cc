// alight scenario check|sample: validate a scenario spec, or print one concrete episode of it.
#include <cstdio>
#include <optional>
#include <string>

#include "apps/cli.h"
#include "apps/commands.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"

namespace alight::apps {

int RunScenario(int argc, char** argv) {
  CLI::App app(
      "Scenario files (docs/scenario-format.md): `check` validates every corner of a spec's "
      "distributions; `sample` prints the concrete scenario of one episode as YAML, loadable again.",
      "scenario");
  std::string action, path;
  std::optional<std::uint64_t> seed, episode;
  int draws = 16;
  app.add_option("action", action, "check or sample")->required()->check(CLI::IsMember({"check", "sample"}));
  app.add_option("file", path, "scenario file (YAML)")->required();
  app.add_option("--seed", seed, "seed (default: the file's)");
  app.add_option("--episode", episode, "episode index (default: the file's, else 0)");
  app.add_option("--draws", draws, "check: random episodes to validate besides the corners")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;

  const scenarios::ScenarioSpec spec = scenarios::LoadScenarioSpec(path);
  if (action == "check") {
    const auto r = scenarios::CheckScenario(spec, draws);
    const auto s = scenarios::ParseScenario(scenarios::Sample(spec, spec.seed, 0));
    std::printf("%s: ok (scenario '%s', %zu UAVs, %d distributions; %d corner and %d random episodes valid)\n",
                path.c_str(), s.name.c_str(), s.uavs.size(), r.distributions, r.corners, r.random);
    return kExitOk;
  }
  const auto concrete =
      scenarios::Sample(spec, seed.value_or(spec.seed), episode.value_or(scenarios::SpecEpisode(spec)));
  scenarios::ParseScenario(concrete);  // validate before printing
  std::fputs(scenarios::EmitConcrete(concrete).c_str(), stdout);
  return kExitOk;
}

}  // namespace alight::apps
