// The alight subcommands, one file each; main.cc dispatches to them.
#pragma once

#include <string>
#include <vector>

namespace alight::apps {

int RunSimulate(int argc, char** argv);
int RunBench(int argc, char** argv);
int RunScenario(int argc, char** argv);
int RunRender(int argc, char** argv);
/// `simulate SCENARIO.yaml ...`: one scenario episode (simulate_scenario.cc).
int RunSimulateScenario(int argc, char** argv);
/// `log info FILE`: what a flight log holds and what calibration can use (log.cc).
int RunLog(int argc, char** argv);
int RunTrain(int argc, char** argv);
int RunEval(int argc, char** argv);
int RunExport(int argc, char** argv);
int RunPlot(int argc, char** argv);
int RunCalibrate(int argc, char** argv);
int RunReplay(int argc, char** argv);
int RunTracker(int argc, char** argv);
/// `sweep FILE`: a grid of train or eval runs (sweep.cc; docs/scaling.md).
int RunSweep(int argc, char** argv);
/// `bench calibrate`: fit timing and ULog parse speed (bench_calibrate.cc); data_dir holds the .ulg files.
int RunCalibrateBench(bool json, const std::string& data_dir);
/// `bench train` (bench_train.cc).
int RunTrainBenchCommand(bool json, const std::string& task, const std::string& out_dir, int eval_episodes);

/// `bench vision` (bench_vision.cc): each pilot through the oracle and the rendered camera.
struct VisionBenchArgs {
  std::vector<std::string> scenarios;  ///< default: the demo's truck_gusts
  std::vector<std::string> pilots;     ///< default: policies/ppo_residual.yaml (the demo's) and pid
  int episodes = 200, threads = 2;
  double processing = 0.01;  ///< [s] the rendered run's fixed processing latency
  std::string report;        ///< JSON rewritten after every row (atomically), if set
  /// Oracle runs under this many other draws of the tracker model's error, each paired with the
  /// oracle's: the gap that the flights' sensitivity to a fraction of a pixel makes without any vision.
  int null_draws = 8;
  bool json = false;
};
int RunVisionBench(const VisionBenchArgs& args);

/// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;  ///< bad arguments or input files: one line on stderr
inline constexpr int kExitRunEnded = 3;  ///< the run stopped early (non-finite or runaway state)

}  // namespace alight::apps
