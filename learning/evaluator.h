// Evaluation (`alight eval`): pilots flown on the same held-out episodes of scenario files, with
// success, touchdown error, relative speeds, time to land and target-loss shares, and 95 % confidence
// intervals (docs/eval.md).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "engine/episode.h"
#include "engine/scenario.h"
#include "guidance/pilot.h"

namespace alight::learning {

/// Makes the pilot of one UAV for one episode (called on the evaluating thread).
using PilotFactory = std::function<std::unique_ptr<guidance::Pilot>(const engine::Scenario&, int uav)>;

struct TrialResult;

struct EvalOptions {
  int episodes = 200;
  std::optional<std::uint64_t> seed;  ///< default: the scenario file's seed (training never uses it)
  std::uint64_t first_episode = 0;
  int threads = 2;       ///< the results do not depend on it
  int trajectories = 0;  ///< keep the trajectories of the first this many episodes
  /// Called on the evaluating thread after each episode is built, before it runs (e.g. to switch its
  /// cameras to the rendered pipeline); what it returns is kept alive until the episode is done.
  std::function<std::shared_ptr<void>(engine::Episode&, const engine::Scenario&)> attach;
  /// [s] processing delay the attached sources add to the camera latency (reported with each trial's delay).
  double processing_delay = 0.0;
  /// [s] added to each episode's camera latency before the episode is built: the oracle camera taking
  /// the time a frame source's processing would (so that the two cameras fly at the same total delay).
  double added_latency = 0.0;
  /// The oracle's tracker-error stream (engine::TrackerErrorModel::stream) for every episode: 0 the
  /// oracle's own draws; k >= 1 the tracker model's error from its own stream k, the camera's noise
  /// unchanged (`bench vision`'s oracle against itself).
  int tracker_error_stream = 0;
  /// When not empty, these episode indices are flown instead of first_episode + [0, episodes)
  /// (trajectories are still kept for indices below first_episode + trajectories).
  std::vector<std::uint64_t> episode_list;
  /// Called with each episode's trials as soon as it is done, on the thread that flew it (so, with
  /// threads > 1, from several threads at once).
  std::function<void(const std::vector<TrialResult>&)> on_episode;
};

/// The task's touchdown limits, in TrialResult::missed's order, as the reports name them.
inline constexpr std::array<const char*, 4> kTouchdownLimitNames = {"radius", "vertical_speed", "horizontal_speed",
                                                                    "tilt"};

/// One UAV's landing attempt.
struct TrialResult {
  std::uint64_t episode = 0;
  int uav = 0;
  std::string end;       ///< engine::EndReasonName
  bool success = false;  ///< touchdown within the task's radius, speed and tilt limits, target never lost
  bool touched_down = false;
  double distance = 0.0;          ///< [m] touchdown offset from the pad centre
  double vertical_speed = 0.0;    ///< [m/s] relative to the deck
  double horizontal_speed = 0.0;  ///< [m/s] relative to the deck
  double tilt_deg = 0.0;
  double time = 0.0;         ///< [s] at the end
  bool target_lost = false;  ///< the pad left the view at some point (above the blind height)
  /// Which of the task's touchdown limits this touchdown broke (all false without a touchdown):
  /// radius, vertical speed, horizontal speed, tilt.
  std::array<bool, 4> missed = {false, false, false, false};
  static_assert(kTouchdownLimitNames.size() == std::tuple_size_v<decltype(TrialResult::missed)>);
  double episode_return = 0.0;  ///< sum of eq. (11)
  double delay = 0.0;           ///< [s] camera-to-pilot delay: the latency drawn plus the processing delay
  std::string appearance;       ///< "GROUND/LIGHT" (AppearanceBin): what the rendered camera saw
  /// Pilot steps: t [s], then the UAV minus the pad centre [m] in W (x, y, z).
  std::vector<Eigen::Vector4d> trajectory;
};

/// Flies `episodes` episodes of the scenario file with the factory's pilots (every UAV flown by one).
std::vector<TrialResult> Evaluate(const std::string& scenario_path, const PilotFactory& factory,
                                  const EvalOptions& options);

struct Interval {
  double value = 0.0, lo = 0.0, hi = 0.0;
};

struct EvalSummary {
  int trials = 0, successes = 0, touchdowns = 0;
  Interval success_rate;       ///< Wilson score interval
  Interval target_lost_share;  ///< Wilson
  Interval touchdown_error;    ///< [m] mean with a normal-approximation interval (touchdowns only)
  double touchdown_error_std = 0.0, touchdown_error_p95 = 0.0, touchdown_error_median = 0.0;
  double vertical_speed_mean = 0.0, horizontal_speed_mean = 0.0;  ///< [m/s] touchdowns only
  double vertical_speed_median = 0.0;                             ///< [m/s] of |v_z|, touchdowns only
  double time_to_land_mean = 0.0;                                 ///< [s] successes only
  double return_mean = 0.0;
  std::vector<std::pair<std::string, int>> ends;  ///< end reason -> count
  /// Touchdowns that broke each limit (one may break several): radius, vertical speed,
  /// horizontal speed, tilt.
  std::array<int, 4> missed = {0, 0, 0, 0};
  /// Successes and trials by bin: of the camera delay (DelayBin) and of the appearance (AppearanceBin).
  std::vector<std::pair<std::string, std::pair<int, int>>> by_delay, by_appearance;
  /// The trials that did not succeed, in episode order (replay one with `alight simulate --episode`).
  std::vector<TrialResult> failures;
};

/// The bins of the breakdowns: delay [s] in 50 ms bins ("0-50 ms" ... "200+ ms"); appearance as
/// ground and light ("water/dusk": light < 0.6, "day": to 1.1, "noon": above).
std::string DelayBin(double delay);
std::string AppearanceBin(const engine::AppearanceSpec& appearance);

EvalSummary Summarise(const std::vector<TrialResult>& trials);
/// Wilson score interval for k successes in n trials at 95 %.
Interval Wilson(int k, int n);
/// The q-quantile of v (linear interpolation between order statistics); 0 for an empty v.
double Quantile(std::vector<double> v, double q);

/// Two runs of one pilot on the same episodes (e.g. the oracle camera against the rendered one),
/// trial by trial: how often each succeeded where the other did not, and the success difference.
struct PairedSuccess {
  int pairs = 0, both = 0, first_only = 0, second_only = 0;
  Interval first, second;  ///< each run's success rate (Wilson)
  /// second minus first success rate, with a 95 % normal-approximation interval of the mean of the
  /// per-trial differences (in {-1, 0, 1}: the pairing removes the episodes' own spread).
  Interval difference;
};

/// Pairs the trials by (episode, uav). Throws std::invalid_argument when the runs' trials differ.
PairedSuccess CompareSuccess(const std::vector<TrialResult>& first, const std::vector<TrialResult>& second);

/// Two-sided sign test: the chance, with even odds, of a split at least as uneven as k against n - k
/// (1 for n = 0; at most 1).
double SignTestP(int k, int n);

/// What repeated pairings of a run against itself under other random draws (the "null": e.g. the
/// oracle camera with its tracker error redrawn) say of one observed gap: the range of their gaps
/// [pp], the mean |gap| and the mean trials each way, how many are at least as far from zero as the
/// observed gap, and the redrawn runs' mean success rate.
struct NullSummary {
  double lo = 0.0, hi = 0.0, mean_abs = 0.0, differ = 0.0, first_only = 0.0, second_only = 0.0;
  double mean_success = 0.0;  ///< [-] the mean of the nulls' second success rate
  int as_far = 0;
};
/// observed_gap: a success difference [-] (PairedSuccess::difference.value); all zero for no nulls.
NullSummary SummariseNulls(double observed_gap, const std::vector<PairedSuccess>& nulls);

/// One scenario's results for several pilots, for the report.
struct ScenarioEval {
  std::string scenario_path, scenario_name;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, EvalSummary>> pilots;  ///< pilot name -> summary
};

/// The report as JSON.
std::string EvalReportJson(const std::vector<ScenarioEval>& scenarios, int episodes, const std::string& revision);
/// The report as a Markdown table (one row per scenario and pilot), then success by delay and by
/// appearance where the episodes span more than one bin.
std::string EvalReportMarkdown(const std::vector<ScenarioEval>& scenarios, int episodes);

}  // namespace alight::learning
