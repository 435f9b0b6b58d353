// alight bench: benchmarks that print their figures beside a baseline measured in the same run.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "apps/commands.h"
#include "common/input_error.h"
#include "engine/physics_bench.h"
#include "render/render_bench.h"
#include "render/tracker_bench.h"
#include "scenarios/vehicle_file.h"

namespace alight::apps {
namespace {

constexpr double kTargetCostRatio = 1.7;      // one UAV against the bare Bullet step
constexpr double kTargetThreadGain = 1.8;     // 64 UAVs, 2 threads against 1
constexpr double kTargetScenarioRatio = 1.3;  // full scenario against the bare UAV step

void PrintJson(const engine::PhysicsBenchResult& r, const std::string& vehicle) {
  std::printf("{\n  \"benchmark\": \"physics\",\n  \"vehicle\": \"%s\",\n  \"bullet_precision\": \"%s\",\n",
              vehicle.c_str(), r.precision.c_str());
  std::printf("  \"bare_bullet\": {\"us_per_step\": %.4f, \"steps_per_s\": %.0f},\n  \"cases\": [\n",
              r.bare_us_per_step, r.bare_steps_per_s);
  for (size_t i = 0; i < r.cases.size(); ++i) {
    const auto& c = r.cases[i];
    std::printf(
        "    {\"uavs\": %d, \"worlds\": %d, \"threads\": %d, \"uav_steps_per_s\": %.0f, "
        "\"us_per_uav_step\": %.4f, \"cost_ratio_to_bare\": %.3f, \"thread_speedup\": %.3f}%s\n",
        c.uavs, c.worlds, c.threads, c.uav_steps_per_s, c.us_per_uav_step, c.cost_ratio, c.thread_speedup,
        i + 1 < r.cases.size() ? "," : "");
  }
  std::printf(
      "  ],\n  \"scenario\": {\"name\": \"truck 5 m/s, moderate Dryden, gusts, oracle camera 30 Hz, pilot 20 Hz\", "
      "\"us_per_uav_step\": %.4f, \"ratio_to_uav_step\": %.3f}\n}\n",
      r.scenario_us_per_uav_step, r.scenario_ratio_to_uav);
}

void PrintTable(const engine::PhysicsBenchResult& r, const std::string& vehicle) {
  std::printf("physics benchmark: %s hovering under its attitude loop, 1 kHz, Bullet %s build\n", vehicle.c_str(),
              r.precision.c_str());
  std::printf("baseline: bare Bullet step of one rigid body with one force: %.3f us (%.0f steps/s)\n\n",
              r.bare_us_per_step, r.bare_steps_per_s);
  std::printf("%5s %7s %8s %16s %12s %10s %9s\n", "uavs", "worlds", "threads", "UAV-steps/s", "us/UAV-step", "x bare",
              "speedup");
  for (const auto& c : r.cases) {
    char speed[32] = "-";
    if (c.threads > 1) std::snprintf(speed, sizeof(speed), "%.2fx", c.thread_speedup);
    std::printf("%5d %7d %8d %16.0f %12.3f %10.2f %9s\n", c.uavs, c.worlds, c.threads, c.uav_steps_per_s,
                c.us_per_uav_step, c.cost_ratio, speed);
  }
  const auto& one = r.cases.front();
  double gain = 0.0;
  for (const auto& c : r.cases)
    if (c.uavs == 64 && c.threads == 2 && c.worlds == 64) gain = c.thread_speedup;
  std::printf("\ntarget: 1 UAV costs <= %.1fx the bare step: %.2fx (%s)\n", kTargetCostRatio, one.cost_ratio,
              one.cost_ratio <= kTargetCostRatio ? "met" : "NOT met");
  std::printf("target: 64 UAVs on 2 threads >= %.1fx 1 thread: %.2fx (%s)\n", kTargetThreadGain, gain,
              gain >= kTargetThreadGain ? "met" : "NOT met");
  std::printf("1 UAV: %.0fx real time at 1 kHz\n", one.uav_steps_per_s / 1000.0);
  std::printf(
      "\nfull scenario (truck 5 m/s, moderate Dryden turbulence and gusts, oracle camera 30 Hz, rangefinder,\n"
      "pilot 20 Hz): %.3f us per UAV-step, %.2fx the bare UAV step above\n",
      r.scenario_us_per_uav_step, r.scenario_ratio_to_uav);
  std::printf("target: full scenario <= %.1fx the bare UAV step: %.2fx (%s)\n", kTargetScenarioRatio,
              r.scenario_ratio_to_uav, r.scenario_ratio_to_uav <= kTargetScenarioRatio ? "met" : "NOT met");
}

// Render+track targets (issue 4): frames/s on 2 CPU cores.
constexpr double kTargetTrack640 = 200.0, kTargetTrack320 = 800.0;

void PrintRender(const render::RenderBenchResult& r, bool json) {
  if (json) {
    std::printf("{\n  \"benchmark\": \"render\",\n  \"platform\": \"%s\",\n  \"rows\": [\n", r.platform.c_str());
    for (size_t i = 0; i < r.rows.size(); ++i) {
      const auto& x = r.rows[i];
      std::printf(
          "    {\"width\": %d, \"height\": %d, \"clear_read_fps\": %.1f, \"render_fps\": %.1f, "
          "\"render_track_fps\": %.1f, \"partial_fps\": %.1f, \"track_found\": %.3f}%s\n",
          x.width, x.height, x.clear_read_fps, x.render_fps, x.render_track_fps, x.partial_fps, x.track_found,
          i + 1 < r.rows.size() ? "," : "");
    }
    std::printf("  ]\n}\n");
    return;
  }
  std::printf("render benchmark on EGL %s:\n%s\n", r.platform.c_str(), r.info.c_str());
  std::printf("%10s %16s %14s %20s %12s %12s %14s %12s\n", "size", "clear+read fps", "render fps", "render+track fps",
              "x baseline", "pad found", "partial fps", "x whole");
  for (const auto& x : r.rows) {
    char size[32];
    std::snprintf(size, sizeof(size), "%dx%d", x.width, x.height);
    std::printf("%10s %16.0f %14.0f %20.0f %12.2f %11.0f%% %14.0f %12.2f\n", size, x.clear_read_fps, x.render_fps,
                x.render_track_fps, x.render_track_fps / x.clear_read_fps, 100.0 * x.track_found, x.partial_fps,
                x.partial_fps / x.render_track_fps);
  }
  std::printf("(partial fps: render+track drawing only the pixels the tracker reads, as evaluation does)\n");
  for (const auto& x : r.rows) {
    const double target = x.width >= 640 ? kTargetTrack640 : kTargetTrack320;
    std::printf("target: render+track at %dx%d >= %.0f frames/s: %.0f (%s)\n", x.width, x.height, target,
                x.render_track_fps, x.render_track_fps >= target ? "met" : "NOT met");
  }
}

}  // namespace

// Where the tracker stops reading a marker, by dictionary and margin, against the share of frames the
// oracle reads there (the shipped tracker model: its rule's 12 px floor less the fitted misses).
void PrintReadLimit(const std::vector<render::ReadLimitRow>& rows, bool json) {
  const engine::TrackerErrorModel model = engine::ShippedTrackerError();
  using Row = render::ReadLimitRow;
  auto modelled = [&](size_t b) { return 1.0 - model.MissRate(0.5 * (Row::kEdges[b] + Row::kEdges[b + 1])); };
  if (json) {
    std::printf(",\n  \"read_limit\": {\n    \"side_edges_px\": [");
    for (size_t b = 0; b < Row::kEdges.size(); ++b) std::printf("%s%g", b ? ", " : "", Row::kEdges[b]);
    std::printf("],\n    \"oracle_read_share\": [");
    for (size_t b = 0; b + 1 < Row::kEdges.size(); ++b) std::printf("%s%.4f", b ? ", " : "", modelled(b));
    std::printf("],\n    \"rows\": [\n");
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      std::printf("      {\"dictionary\": \"%s\", \"marker_m\": %g, \"margin_cells\": %.2f, \"views\": [",
                  r.dictionary.c_str(), r.marker_m, r.margin_cells);
      for (size_t b = 0; b < r.views.size(); ++b) std::printf("%s%d", b ? ", " : "", r.views[b]);
      std::printf("], \"read\": [");
      for (size_t b = 0; b < r.read.size(); ++b) std::printf("%s%d", b ? ", " : "", r.read[b]);
      std::printf("]}%s\n", i + 1 < rows.size() ? "," : "");
    }
    std::printf("    ]\n  }");
    return;
  }
  std::printf(
      "\nread limit: one marker on a 1 m pad, a fresh tracker, the share of views read by the marker's side "
      "[px]; baseline: the oracle's (the shipped tracker model's) share in the same bins\n");
  std::printf("%-14s %8s %8s", "dictionary", "marker", "margin");
  for (size_t b = 0; b + 1 < Row::kEdges.size(); ++b)
    std::printf("   %2.0f-%2.0f px", Row::kEdges[b], Row::kEdges[b + 1]);
  std::printf("\n");
  for (const Row& r : rows) {
    std::printf("%-14s %7.2fm %6.2f c", r.dictionary.c_str(), r.marker_m, r.margin_cells);
    for (size_t b = 0; b < r.views.size(); ++b)
      std::printf("  %4.0f %% /%2d", r.views[b] ? 100.0 * r.read[b] / r.views[b] : NAN, r.views[b]);
    std::printf("\n");
  }
  std::printf("%-14s %8s %8s", "oracle (model)", "", "");
  for (size_t b = 0; b + 1 < Row::kEdges.size(); ++b) std::printf("  %4.0f %%    ", 100.0 * modelled(b));
  std::printf("\n");
}

// The tracker's accuracy by height against the 2 cm target, beside the single-marker baseline.
void PrintTracker(const render::TrackerBenchResult& r, const std::vector<render::ReadLimitRow>& limits, bool json) {
  constexpr double kTargetM = 0.02;
  if (json) {
    std::printf("{\n  \"benchmark\": \"tracker\",\n  \"platform\": \"%s\",\n  \"rows\": [\n", r.platform.c_str());
    for (size_t i = 0; i < r.rows.size(); ++i) {
      const auto& x = r.rows[i];
      // A height with no fix has no error: null (JSON has no NaN).
      auto num = [](double v, const char* format) {
        char b[32];
        std::snprintf(b, sizeof b, format, v);
        return std::isfinite(v) ? std::string(b) : std::string("null");
      };
      std::printf(
          "    {\"height_m\": %g, \"views\": %d, \"fixes\": %d, \"poses\": %d, \"rms_m\": %s, \"p95_m\": %s, "
          "\"rms_px\": %s, \"rms_depth_m\": %s, \"baseline_fixes\": %d, \"baseline_rms_px\": %s}%s\n",
          x.height, x.views, x.fixes, x.poses, num(x.rms_m, "%.4f").c_str(), num(x.p95_m, "%.4f").c_str(),
          num(x.rms_px, "%.3f").c_str(), num(x.rms_depth, "%.4f").c_str(), x.baseline_fixes,
          num(x.baseline_rms_px, "%.3f").c_str(), i + 1 < r.rows.size() ? "," : "");
    }
    std::printf("  ]");
    if (!limits.empty()) PrintReadLimit(limits, true);
    std::printf("\n}\n");
    return;
  }
  std::printf(
      "tracker accuracy on EGL %s: the nested pad (base.yaml) against the truth; baseline: the single 0.8 m "
      "marker on the same views\n",
      r.platform.c_str());
  std::printf("%8s %6s %6s %6s %10s %10s %9s %10s %10s %12s  %s\n", "height", "views", "fixes", "poses", "rms [m]",
              "p95 [m]", "rms [px]", "depth [m]", "base fix", "base [px]", "target 2 cm RMS");
  for (const auto& x : r.rows)
    std::printf("%7.1fm %6d %6d %6d %10.4f %10.4f %9.3f %10.4f %10d %12.3f  %s\n", x.height, x.views, x.fixes, x.poses,
                x.rms_m, x.p95_m, x.rms_px, x.rms_depth, x.baseline_fixes, x.baseline_rms_px,
                x.poses > 0 && x.rms_m <= kTargetM ? "met" : "NOT met");
  if (!limits.empty()) PrintReadLimit(limits, false);
}

/// `bench python`: python/benchmarks/bench_vector.py against the module of this build (docs/python.md).
int RunPythonBench(bool json) {
#ifdef ALIGHT_PYTHON_DIR
  const std::string command = "PYTHONPATH='" + std::string(ALIGHT_PYTHON_DIR) + "' /usr/bin/python3 '" +
                              std::string(ALIGHT_SOURCE_DIR) + "/python/benchmarks/bench_vector.py'" +
                              (json ? " --json" : "");
  const int rc = std::system(command.c_str());
  return rc == 0 ? kExitOk : kExitRunEnded;
#else
  (void)json;
  throw common::InputError("bench python: this build has no Python module (pybind11-dev, python3-dev; docs/python.md)");
#endif
}

int RunBench(int argc, char** argv) {
  CLI::App app("Benchmarks (docs/benchmarks.md). Each prints its baseline, measured in the same run.", "bench");
  std::string which, vehicle = "paper-quad";
  bool json = false;
  double seconds = 0.4;
  int repeats = 3;
  app.add_option("benchmark", which, "physics, render, tracker, train, calibrate, vision or python")
      ->required()
      ->check(CLI::IsMember({"physics", "render", "tracker", "train", "calibrate", "vision", "python"}));
  VisionBenchArgs vision;
  app.add_option("scenarios", vision.scenarios, "vision: scenario files (default: scenarios/library/truck_gusts.yaml)");
  app.add_option("--pilot", vision.pilots,
                 "vision: a camera pilot (repeatable; default: policies/ppo_residual.yaml, the demo's, and pid)");
  app.add_option("--episodes", vision.episodes, "vision: episodes per scenario and pilot")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--threads", vision.threads, "vision: threads")->capture_default_str()->check(CLI::Range(1, 256));
  app.add_option("--processing-latency", vision.processing,
                 "vision: [s] render+track time added to the rendered camera's latency (as alight eval)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 2.0));
  app.add_option("--report", vision.report, "vision: JSON report, rewritten after every row");
  app.add_option("--null-draws", vision.null_draws,
                 "vision: oracle runs under this many other draws of the tracker model's error, each paired with "
                 "the oracle's (the gap without vision; 0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  int views = 40;
  app.add_option("--views", views, "tracker: random views per height")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  int read_limit = 0;
  app.add_option("--read-limit", read_limit,
                 "tracker: also measure where markers stop reading (this many views per dictionary and margin)")
      ->check(CLI::Range(0, 100000));
  app.add_flag("--json", json, "print JSON instead of a table");
  app.add_option("--vehicle", vehicle, "vehicle file or shipped name")->capture_default_str();
  app.add_option("--seconds", seconds, "[s] stepping per measurement")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--repeats", repeats, "best of this many measurements")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  std::string data_dir;
  app.add_option("--data", data_dir,
                 "calibrate: folder of .ulg files (default: ../shared/data/px4-ulog beside the source)");
  std::string task = "all", train_out = "out/bench-train";
  int eval_episodes = 200;
  app.add_option("--task", task, "train: paper (10 min budget), paper_20s (training stopped after 20 s), truck or all")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "paper_20s", "truck", "all"}));
  app.add_option("--out", train_out, "train: folder for the runs (policies, metrics)")->capture_default_str();
  app.add_option("--eval-episodes", eval_episodes, "train: held-out episodes per task")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
  if (which != "vision" && !vision.scenarios.empty())
    throw common::InputError("bench " + which + ": takes no scenario files (only bench vision does)");
  if (which == "vision") {
    vision.json = json;
    return RunVisionBench(vision);
  }
  if (which == "calibrate") return RunCalibrateBench(json, data_dir);
  if (which == "python") return RunPythonBench(json);
  if (which == "train") return RunTrainBenchCommand(json, task, train_out, eval_episodes);

  if (which == "tracker") {
    const auto accuracy = render::RunTrackerBench(views);
    PrintTracker(accuracy, read_limit > 0 ? render::RunReadLimitBench(read_limit) : std::vector<render::ReadLimitRow>{},
                 json);
    return kExitOk;
  }
  if (which == "render") {
    if (!json) std::fprintf(stderr, "measuring (about %.0f s)...\n", 6.0 * seconds * repeats + 1.0);
    PrintRender(render::RunRenderBench(seconds, repeats), json);
    return kExitOk;
  }
  const auto model = scenarios::LoadVehicleModel(vehicle);
  if (!json) std::fprintf(stderr, "measuring (about %.0f s)...\n", 22.0 * seconds * repeats);
  const auto result = engine::RunPhysicsBench(model, {seconds, repeats});
  if (json)
    PrintJson(result, model->params.name);
  else
    PrintTable(result, model->params.name);
  return kExitOk;
}

}  // namespace alight::apps
