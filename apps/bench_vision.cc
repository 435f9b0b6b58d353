// alight bench vision: every camera pilot on the same episodes through the oracle camera (the
// baseline) and through the renderer and tracker, trial by trial; the success gap and the rendered
// run's cost against the oracle's, measured in the same run (docs/benchmarks.md, docs/eval.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "apps/commands.h"
#include "apps/eval_workers.h"
#include "apps/pilots.h"
#include "apps/revision.h"
#include "common/atomic_file.h"
#include "learning/evaluator.h"
#include "render/egl_context.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"

namespace alight::apps {
namespace {

constexpr double kTargetGapPoints = 3.0;       // [percentage points] rendered within this of the oracle
constexpr double kTargetMinutesPer200 = 10.0;  // [min] 200 rendered episodes, per scenario and pilot
constexpr int kTargetEpisodes = 200;

// A trial that one camera landed and the other did not: how each ended (for `alight render --episode`).
struct Differ {
  std::uint64_t episode = 0;
  int uav = 0;
  std::string oracle, rendered;
};

struct Row {
  std::string scenario, pilot;
  int episodes = 0;
  learning::PairedSuccess paired;
  double oracle_s = 0.0, rendered_s = 0.0;  // [s] wall time of each run
  std::vector<Differ> differ;
  std::vector<learning::PairedSuccess> nulls;  // the oracle against itself under other tracker-error draws
};

// What the null draws say of a row (learning::SummariseNulls).
learning::NullSummary Summarise(const Row& r) { return learning::SummariseNulls(r.paired.difference.value, r.nulls); }

// "success", the end reason, or for a touchdown outside the task's limits the limits it broke.
std::string Outcome(const learning::TrialResult& t) {
  if (t.success) return "success";
  if (!t.touched_down) return t.end;
  std::string s = t.end + ":";
  for (size_t k = 0; k < t.missed.size(); ++k)
    if (t.missed[k]) s += std::string(s.back() == ':' ? "" : "+") + learning::kTouchdownLimitNames[k];
  if (s.back() == ':') s += t.target_lost ? "target_lost" : "?";
  return s;
}

// The trials whose success differs between the runs, paired by (episode, uav) as CompareSuccess pairs them.
std::vector<Differ> Differing(const std::vector<learning::TrialResult>& oracle,
                              const std::vector<learning::TrialResult>& rendered) {
  std::map<std::pair<std::uint64_t, int>, const learning::TrialResult*> by_key;
  for (const auto& t : rendered) by_key[{t.episode, t.uav}] = &t;
  std::vector<Differ> out;
  for (const auto& t : oracle) {
    const auto it = by_key.find({t.episode, t.uav});
    if (it == by_key.end() || it->second->success == t.success) continue;
    out.push_back({t.episode, t.uav, Outcome(t), Outcome(*it->second)});
  }
  std::sort(out.begin(), out.end(),
            [](const Differ& a, const Differ& b) { return std::tie(a.episode, a.uav) < std::tie(b.episode, b.uav); });
  return out;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string GlRenderer(const std::string& info) {
  const std::string key = "GL_RENDERER: ";
  const size_t at = info.find(key);
  if (at == std::string::npos) return "?";
  const size_t end = info.find('\n', at);
  return info.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
}

bool GapMet(const Row& r) { return std::abs(100.0 * r.paired.difference.value) <= kTargetGapPoints; }

double MinutesPer200(const Row& r) { return r.rendered_s / r.episodes * kTargetEpisodes / 60.0; }

void PrintRow(const Row& r) {
  const auto& p = r.paired;
  std::printf("%-26s %-22s %6.1f %% %6.1f %% %+6.1f [%+5.1f, %+5.1f]  %4d / %-4d %8.3f %9.3f %7.1fx %7.1f min  %s\n",
              r.scenario.c_str(), r.pilot.c_str(), 100 * p.first.value, 100 * p.second.value, 100 * p.difference.value,
              100 * p.difference.lo, 100 * p.difference.hi, p.first_only, p.second_only, r.oracle_s / r.episodes,
              r.rendered_s / r.episodes, r.rendered_s / std::max(1e-9, r.oracle_s), MinutesPer200(r),
              GapMet(r) ? "met" : "NOT met");
  if (!r.nulls.empty()) {
    const learning::NullSummary n = Summarise(r);
    std::printf(
        "%-26s   the oracle against itself, %zu other draws of its tracker error: gap %+.1f to %+.1f pp (mean |gap| "
        "%.1f), %.1f trials differ; %d of %zu as far from 0 as the rendered gap; their mean success %.1f %%, "
        "rendered %+.1f from it\n",
        "", r.nulls.size(), n.lo, n.hi, n.mean_abs, n.differ, n.as_far, r.nulls.size(), 100.0 * n.mean_success,
        100.0 * (r.paired.second.value - n.mean_success));
  }
  std::fflush(stdout);
}

std::string Json(const std::vector<Row>& rows, const std::string& platform, int threads) {
  std::string out = "{\n  \"benchmark\": \"vision\",\n  \"revision\": \"" + SourceRevision() +
                    "\",\n  \"platform\": \"" + platform + "\",\n  \"threads\": " + std::to_string(threads) +
                    ",\n  \"rows\": [\n";
  char buf[640];
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const auto& p = r.paired;
    out += "    {\"scenario\": \"" + r.scenario + "\", \"pilot\": \"" + r.pilot + "\", ";
    std::snprintf(buf, sizeof buf,
                  "\"trials\": %d, \"oracle_success\": %.4f, \"rendered_success\": %.4f, \"gap\": %.4f, "
                  "\"gap_lo\": %.4f, \"gap_hi\": %.4f, \"oracle_only\": %d, \"rendered_only\": %d, "
                  "\"oracle_s\": %.3f, \"rendered_s\": %.3f, \"gap_met\": %s, ",
                  p.pairs, p.first.value, p.second.value, p.difference.value, p.difference.lo, p.difference.hi,
                  p.first_only, p.second_only, r.oracle_s, r.rendered_s, GapMet(r) ? "true" : "false");
    out += buf;
    // The null draws: each one's gap and its trials landed by the oracle only and by the redrawn oracle only.
    out += "\"null\": [";
    for (size_t k = 0; k < r.nulls.size(); ++k) {
      const auto& n = r.nulls[k];
      std::snprintf(buf, sizeof buf, "%s{\"gap\": %.4f, \"oracle_only\": %d, \"redrawn_only\": %d}", k ? ", " : "",
                    n.difference.value, n.first_only, n.second_only);
      out += buf;
    }
    if (r.nulls.empty()) {
      out += "], \"null_mean_success\": null, \"differ\": [";
    } else {
      std::snprintf(buf, sizeof buf, "], \"null_mean_success\": %.4f, \"differ\": [", Summarise(r).mean_success);
      out += buf;
    }
    for (size_t k = 0; k < r.differ.size(); ++k) {
      const Differ& d = r.differ[k];
      std::snprintf(buf, sizeof buf, "%s{\"episode\": %llu, \"uav\": %d, \"oracle\": \"%s\", \"rendered\": \"%s\"}",
                    k ? ", " : "", static_cast<unsigned long long>(d.episode), d.uav, d.oracle.c_str(),
                    d.rendered.c_str());
      out += buf;
    }
    out += std::string("]}") + (i + 1 < rows.size() ? "," : "") + "\n";
  }
  return out + "  ]\n}\n";
}

}  // namespace

int RunVisionBench(const VisionBenchArgs& a) {
  const std::string source = ALIGHT_SOURCE_DIR;
  std::vector<std::string> scenarios = a.scenarios, pilots = a.pilots;
  if (scenarios.empty()) scenarios = {source + "/scenarios/library/truck_gusts.yaml"};
  if (pilots.empty()) pilots = {source + "/policies/ppo_residual.yaml", "pid"};
  std::vector<learning::PilotFactory> factories;
  for (const auto& p : pilots) factories.push_back(MakePilotFactory(p));
  for (const auto& path : scenarios)  // every file checked before anything flies
    scenarios::ParseScenario(scenarios::Sample(scenarios::LoadScenarioSpec(path), 0, 0));

  std::string platform;
  {
    render::EglContext probe;
    platform = probe.platform() + ", " + GlRenderer(probe.Info());
  }
  learning::EvalOptions oracle;
  oracle.episodes = a.episodes;
  oracle.threads = a.threads;
  // The oracle flies with the rendered loop's render+track time added to its latency: the two cameras
  // are paired at the same total delay, so the gap is the vision's alone.
  learning::EvalOptions oracle_delayed = oracle;
  oracle_delayed.added_latency = a.processing;

  if (!a.json) {
    std::printf(
        "vision parity on EGL %s: %d episodes per scenario, %d threads, processing latency %.3f s; baseline: the "
        "oracle camera on the same episodes, the processing latency added to its own\n",
        platform.c_str(), a.episodes, a.threads, a.processing);
    std::printf("%-26s %-22s %8s %8s %-23s %-11s %8s %9s %8s %11s  target\n", "scenario", "pilot", "oracle", "rendered",
                "gap [pp] (95 % CI)", "o-only/r-only", "oracle", "rendered", "x oracle", "200 rendered");
    std::printf("%-26s %-22s %8s %8s %-23s %-11s %8s %9s %8s %11s  within %.0f pp\n", "", "", "", "", "", "", "[s/ep]",
                "[s/ep]", "", "", kTargetGapPoints);
  }
  std::vector<Row> rows;
  for (const auto& path : scenarios) {
    for (size_t i = 0; i < pilots.size(); ++i) {
      Row r;
      r.scenario = std::filesystem::path(path).stem().string();
      r.pilot = PilotDisplayName(pilots[i]);
      r.episodes = a.episodes;
      auto start = std::chrono::steady_clock::now();
      const auto by_oracle = learning::Evaluate(path, factories[i], oracle_delayed);
      r.oracle_s = Seconds(start);
      start = std::chrono::steady_clock::now();
      const auto by_render = EvaluateRendered(path, pilots[i], oracle, a.processing);
      r.rendered_s = Seconds(start);
      r.paired = learning::CompareSuccess(by_oracle, by_render);
      r.differ = Differing(by_oracle, by_render);
      for (int k = 1; k <= a.null_draws; ++k) {
        learning::EvalOptions redrawn = oracle_delayed;
        redrawn.tracker_error_stream = k;
        r.nulls.push_back(learning::CompareSuccess(by_oracle, learning::Evaluate(path, factories[i], redrawn)));
      }
      if (!a.json) PrintRow(r);
      rows.push_back(r);
      if (!a.report.empty()) common::WriteFileAtomic(a.report, Json(rows, platform, a.threads));
    }
  }
  if (a.json) {
    std::printf("%s", Json(rows, platform, a.threads).c_str());
    return kExitOk;
  }
  int gap_met = 0, oracle_only = 0, rendered_only = 0, trials = 0;
  double worst_minutes = 0.0, null_first = 0.0, null_second = 0.0;
  for (const Row& r : rows) {
    gap_met += GapMet(r);
    worst_minutes = std::max(worst_minutes, MinutesPer200(r));
    oracle_only += r.paired.first_only;
    rendered_only += r.paired.second_only;
    trials += r.paired.pairs;
    const learning::NullSummary n = Summarise(r);
    null_first += n.first_only;
    null_second += n.second_only;
  }
  std::printf(
      "trials that differ, all rows: %d landed by the oracle only, %d rendered only, of %d (sign test p = %.2f)",
      oracle_only, rendered_only, trials, learning::SignTestP(rendered_only, oracle_only + rendered_only));
  if (a.null_draws > 0) std::printf("; the oracle against itself: %.1f / %.1f a draw", null_first, null_second);
  std::printf("\n");
  std::printf("target: rendered success within %.0f points of the oracle's: %d of %zu rows (%s)\n", kTargetGapPoints,
              gap_met, rows.size(), gap_met == static_cast<int>(rows.size()) ? "met" : "NOT met");
  if (a.null_draws > 0) {
    int met = 0;
    for (const Row& r : rows)
      met += std::abs(100.0 * (r.paired.second.value - Summarise(r).mean_success)) <= kTargetGapPoints;
    std::printf("against the redrawn oracles' mean success: rendered within %.0f points in %d of %zu rows\n",
                kTargetGapPoints, met, rows.size());
  }
  for (const Row& r : rows)
    if (!GapMet(r) && !r.nulls.empty())
      std::printf("  %s, %s: %+.1f pp; the oracle against itself as far from 0 in %d of %zu draws\n",
                  r.scenario.c_str(), r.pilot.c_str(), 100.0 * r.paired.difference.value, Summarise(r).as_far,
                  r.nulls.size());
  std::printf(
      "target: %d rendered episodes in under %.0f min per scenario and pilot on %d threads: at most %.1f min "
      "(%s)\n",
      kTargetEpisodes, kTargetMinutesPer200, a.threads, worst_minutes,
      worst_minutes < kTargetMinutesPer200 ? "met" : "NOT met");
  return kExitOk;
}

}  // namespace alight::apps
