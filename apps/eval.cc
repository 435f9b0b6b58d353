// alight eval: pilots flown on the same held-out episodes of scenario files; report JSON and Markdown
// (docs/eval.md), trajectory plots on request.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli.h"
#include "apps/commands.h"
#include "apps/eval_workers.h"
#include "apps/pilots.h"
#include "apps/revision.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "learning/evaluator.h"
#include "learning/plots.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"
#ifdef ALIGHT_HAVE_MPI
#include "distributed/mpi_eval.h"
#include "distributed/mpi_world.h"
#endif

namespace alight::apps {

namespace {

// The command line of alight eval.
struct EvalArgs {
  std::string pilot;
  std::vector<std::string> scenario_paths, more_pilots;
  std::string report, plots_dir;
  int episodes = 200, trajectories = 20;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::optional<std::uint64_t> seed;
  std::uint64_t first_episode = 0;
  bool baselines = false, quiet = false;
  std::string camera = "oracle";
  double processing = 0.01;
  bool processing_given = false;  ///< --processing-latency was on the command line
};

/// Parses argv into *a and checks it. Returns -1 to go on, or the exit code to return now (0 after --help).
int ParseEvalArgs(int argc, char** argv, EvalArgs* a) {
  CLI::App app(
      "Flies pilots on the same held-out episodes of scenario files and reports success, touchdown "
      "error, relative speeds, time to land and target loss with 95 % intervals (docs/eval.md).",
      "eval");
  app.add_option("pilot", a->pilot, std::string("the pilot to evaluate: a policy file, or ") + kPilotHelp)->required();
  app.add_option("scenarios", a->scenario_paths, "scenario files")->required();
  app.add_option("--pilot", a->more_pilots, "another pilot to fly on the same episodes (repeatable)");
  app.add_flag("--baselines", a->baselines, "also fly the pid and cheater baselines");
  app.add_option("--episodes", a->episodes, "episodes per scenario")->capture_default_str();
  app.add_option("--seed", a->seed, "scenario seed (default: each file's own; training never draws from it)");
  app.add_option("--first-episode", a->first_episode, "first episode index")->capture_default_str();
  app.add_option("--threads", a->threads,
                 "threads; with --camera rendered, worker processes (the results do not depend on it)")
      ->capture_default_str();
  app.add_option("--report", a->report, "report to write (JSON; a Markdown table beside it, .md)")->required();
  app.add_option("--plots", a->plots_dir, "folder for trajectory plots (PNG, gnuplot), top and side views");
  app.add_option("--trajectories", a->trajectories, "episodes per scenario and pilot drawn in the plots")
      ->capture_default_str();
  app.add_option("--camera", a->camera,
                 "oracle (the camera model: fast) or rendered (EGL renderer + tracker for every UAV; about 2.5 "
                 "CPU-seconds per simulated 10 s on llvmpipe)")
      ->capture_default_str()
      ->check(CLI::IsMember({"oracle", "rendered"}));
  CLI::Option* processing =
      app.add_option("--processing-latency", a->processing,
                     "[s] render+track time added to the camera latency (fixed, so that runs are reproducible); "
                     "rendered: 0.01 unless given; oracle: 0 unless given (give the same to compare the two at "
                     "one total delay)")
          ->capture_default_str()
          ->check(CLI::Range(0.0, 2.0));
  app.add_flag("--quiet", a->quiet, "print only errors and the table");
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
  a->processing_given = processing->count() > 0;
  if (a->episodes < 1 || a->episodes > 1000000)
    throw common::InputError("--episodes (" + std::to_string(a->episodes) + ") must be in [1, 1000000]");
  if (a->threads < 1 || a->threads > 256)
    throw common::InputError("--threads (" + std::to_string(a->threads) + ") must be in [1, 256]");
  return -1;
}

/// The pilots to fly, in report order: the one evaluated, the --pilot ones, then the baselines if asked.
std::vector<std::string> EvalPilots(const EvalArgs& a) {
  std::vector<std::string> pilots = {a.pilot};
  for (const auto& p : a.more_pilots) pilots.push_back(p);
  if (a.baselines) {
    pilots.push_back("pid");
    pilots.push_back("cheater");
  }
  return pilots;
}

learning::EvalOptions MakeEvalOptions(const EvalArgs& a) {
  learning::EvalOptions options;
  options.episodes = a.episodes;
  options.seed = a.seed;
  options.first_episode = a.first_episode;
  options.threads = a.threads;
  options.trajectories = a.plots_dir.empty() ? 0 : a.trajectories;
  // The oracle takes a processing time only when asked: it stands in for the rendered loop's then.
  if (a.camera == "oracle" && a.processing_given) options.added_latency = a.processing;
  return options;
}

/// The trajectory plot of one pilot on one scenario, in plots_dir; prints the plotter's note.
void PlotPilot(const EvalArgs& a, const std::string& scenario_name, const std::string& name,
               const std::vector<learning::TrialResult>& trials) {
  std::filesystem::create_directories(a.plots_dir);
  std::string file = scenario_name + "_" + name;
  for (char& c : file)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  const std::string png = (std::filesystem::path(a.plots_dir) / (file + ".png")).string();
  const std::string note = learning::PlotTrajectories(trials, scenario_name + ", " + name, png);
  if (!a.quiet) std::printf("  %s\n", note.c_str());
}

/// Whether this process writes the report and prints: the only one, or MPI rank 0.
bool Reporting() {
#ifdef ALIGHT_HAVE_MPI
  return distributed::MpiWorld::rank() == 0;
#else
  return true;
#endif
}

/// One pilot's trials on one scenario; under mpirun, dealt over the ranks and gathered on rank 0
/// (the other ranks get none).
std::vector<learning::TrialResult> FlyTrials(const EvalArgs& a, const std::string& path, const std::string& pilot,
                                             const learning::PilotFactory& factory,
                                             const learning::EvalOptions& options) {
  // Rendered: worker processes (apps/eval_workers.h).
  auto fly = [&](const learning::EvalOptions& o) {
    return a.camera == "rendered" ? EvaluateRendered(path, pilot, o, a.processing)
                                  : learning::Evaluate(path, factory, o);
  };
#ifdef ALIGHT_HAVE_MPI
  if (distributed::MpiWorld::active()) return distributed::EvaluateAcrossRanks(options, fly);
#endif
  return fly(options);
}

/// Every pilot on one scenario's episodes: a line each (unless quiet) and the plots if asked.
learning::ScenarioEval EvalScenario(const EvalArgs& a, const std::string& path, const std::vector<std::string>& pilots,
                                    const std::vector<learning::PilotFactory>& factories,
                                    const learning::EvalOptions& options) {
  const scenarios::ScenarioSpec spec = scenarios::LoadScenarioSpec(path);
  learning::ScenarioEval se;
  se.scenario_path = path;
  se.scenario_name = std::filesystem::path(path).stem().string();
  se.seed = a.seed.value_or(spec.seed);
  for (size_t i = 0; i < pilots.size(); ++i) {
    const auto trials = FlyTrials(a, path, pilots[i], factories[i], options);
    if (!Reporting()) continue;
    const learning::EvalSummary s = learning::Summarise(trials);
    const std::string name = PilotDisplayName(pilots[i]);
    if (!a.quiet)
      std::printf("%-26s %-22s success %5.1f %% [%5.1f, %5.1f]  error %.2f m (p95 %.2f)  lost %4.1f %%\n",
                  se.scenario_name.c_str(), name.c_str(), 100 * s.success_rate.value, 100 * s.success_rate.lo,
                  100 * s.success_rate.hi, s.touchdown_error.value, s.touchdown_error_p95,
                  100 * s.target_lost_share.value);
    if (!a.plots_dir.empty()) PlotPilot(a, se.scenario_name, name, trials);
    se.pilots.emplace_back(name, s);
  }
  return se;
}

/// The JSON report and the Markdown table beside it; prints the table.
void WriteReports(const EvalArgs& a, const std::vector<learning::ScenarioEval>& results) {
  common::WriteFileAtomic(a.report, learning::EvalReportJson(results, a.episodes, SourceRevision()));
  const std::string md = (std::filesystem::path(a.report).replace_extension(".md")).string();
  common::WriteFileAtomic(md, learning::EvalReportMarkdown(results, a.episodes));
  std::printf("\n%s\nreport %s, table %s\n", learning::EvalReportMarkdown(results, a.episodes).c_str(),
              a.report.c_str(), md.c_str());
}

}  // namespace

int RunEval(int argc, char** argv) {
  EvalArgs a;
  if (int rc = ParseEvalArgs(argc, argv, &a); rc >= 0) return rc;
  const std::vector<std::string> pilots = EvalPilots(a);
  std::vector<learning::PilotFactory> factories;
  for (const auto& p : pilots) factories.push_back(MakePilotFactory(p));
  // Validate every scenario before flying anything.
  for (const auto& path : a.scenario_paths)
    scenarios::ParseScenario(scenarios::Sample(scenarios::LoadScenarioSpec(path), 0, 0));

  const learning::EvalOptions options = MakeEvalOptions(a);
  std::vector<learning::ScenarioEval> results;
  for (const auto& path : a.scenario_paths) results.push_back(EvalScenario(a, path, pilots, factories, options));
  if (Reporting()) WriteReports(a, results);
  return kExitOk;
}

}  // namespace alight::apps
