// alight: one command-line tool, one subcommand a file.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "apps/commands.h"
#include "apps/eval_workers.h"
#include "distributed/launch.h"
#ifdef ALIGHT_HAVE_MPI
#include "distributed/mpi_world.h"
#endif

namespace {

void Usage(FILE* out) {
  std::fprintf(
      out,
      "alight: a scenario engine for vision-based autonomous landing of multicopters\n"
      "\n"
      "usage: alight <command> [options]   (alight <command> --help for its options)\n"
      "\n"
      "commands:\n"
      "  simulate   a scripted flight (--vehicle, --commands) or a scenario episode (SCENARIO.yaml)\n"
      "  scenario   check or sample a scenario file\n"
      "  train      train a landing pilot (DDPG/TD3) on scenario files (mpirun: environments over ranks)\n"
      "  eval       fly pilots (policies, baselines) on held-out episodes: success, errors, 95%% intervals\n"
      "             (mpirun: episodes over ranks, the same report)\n"
      "  export     a policy's actor as ONNX\n"
      "  plot       the learning curve of a training run (metrics.csv -> PNG)\n"
      "  render     a scenario episode through the renderer and tracker: video, frames, log\n"
      "  tracker    tracker fit LOG.csv... --out FILE: the oracle's tracker error model from render logs;\n"
      "             tracker error LOG.csv... [--by depth|side]: the tracker's error in them\n"
      "  bench      benchmarks: bench physics|render|tracker|train|calibrate|vision|python [--json]\n"
      "  log        log info FILE: a flight log's topics, rates and what calibration can use\n"
      "  calibrate  fit a vehicle file to a flight log (--log, --vehicle, --out; writes a report beside it)\n"
      "  replay     a flight log's commands through the simulation: error vs horizon (--log, --vehicle, --report)\n"
      "  sweep      a grid of train or eval runs (FILE.yaml), dealt over MPI ranks under mpirun\n"
      "\n"
      "docs: docs/README.md\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    Usage(stderr);
    return alight::apps::kExitBadInput;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    Usage(stdout);
    return 0;
  }
  if (command == "--version") {
    std::printf("alight 0.1.0\n");
    return 0;
  }
  // An eval worker (apps/eval_workers.h) inherits its rank's launcher environment: it is not a rank.
  const bool worker = command == "eval-worker";
  if (const char* error = alight::distributed::MpirunWithoutMpiError(); *error && !worker) {
    std::fprintf(stderr, "alight %s: %s\n", command.c_str(), error);
    return alight::apps::kExitBadInput;
  }
#ifdef ALIGHT_HAVE_MPI
  if (!worker) alight::distributed::MpiWorld::Start(&argc, &argv);
#endif
  try {
    if (command == "simulate") return alight::apps::RunSimulate(argc - 1, argv + 1);
    if (command == "bench") return alight::apps::RunBench(argc - 1, argv + 1);
    if (command == "scenario") return alight::apps::RunScenario(argc - 1, argv + 1);
    if (command == "render") return alight::apps::RunRender(argc - 1, argv + 1);
    if (command == "plot") return alight::apps::RunPlot(argc - 1, argv + 1);
    if (command == "export") return alight::apps::RunExport(argc - 1, argv + 1);
    if (command == "eval") return alight::apps::RunEval(argc - 1, argv + 1);
    if (command == "eval-worker") return alight::apps::RunEvalWorker(argc - 1, argv + 1);
    if (command == "train") return alight::apps::RunTrain(argc - 1, argv + 1);
    if (command == "log") return alight::apps::RunLog(argc - 1, argv + 1);
    if (command == "calibrate") return alight::apps::RunCalibrate(argc - 1, argv + 1);
    if (command == "replay") return alight::apps::RunReplay(argc - 1, argv + 1);
    if (command == "tracker") return alight::apps::RunTracker(argc - 1, argv + 1);
    if (command == "sweep") return alight::apps::RunSweep(argc - 1, argv + 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "alight %s: %s\n", command.c_str(), e.what());
    return alight::apps::kExitBadInput;
  }
  std::fprintf(stderr, "alight: unknown command '%s' (see alight --help)\n", command.c_str());
  return alight::apps::kExitBadInput;
}
