// alight render: one scenario episode through the rendered pipeline (renderer + tracker), written as
// the camera's video with the paper's overlay, a few PNG frames, and the log with oracle and tracked
// pixels. `alight render --info` reports the EGL platform and the GL driver.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "apps/cli.h"
#include "apps/commands.h"
#include "apps/pilots.h"
#include "engine/atomic_file.h"
#include "engine/command_script.h"
#include "engine/csv.h"
#include "engine/episode.h"
#include "engine/input_error.h"
#include "engine/render/rendered_source.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"

namespace alight::apps {
namespace fs = std::filesystem;

int RunRender(int argc, char** argv) {
  CLI::App app("One scenario episode through the rendered pipeline (docs/render.md): DIR/camera.avi with "
               "the paper's overlay, DIR/frame_*.png, DIR/log.csv (oracle and tracked pixels) and "
               "DIR/log.scenario.yaml.",
               "render");
  std::string scenario_path, out_dir, pilot = "hold", latency = "measured";
  std::optional<std::uint64_t> seed, episode;
  std::optional<double> duration;
  int png_every = 30;
  bool info = false;
  app.add_option("scenario", scenario_path, "scenario file (YAML)");
  app.add_option("--seed", seed, "seed (default: the scenario's)");
  app.add_option("--episode", episode, "episode index (default: the file's, else 0)");
  app.add_option("--out", out_dir, "folder for the video, frames and log");
  app.add_option("--pilot", pilot, kPilotHelp)->capture_default_str();
  app.add_option("--duration", duration, "[s] time limit (default: the scenario's)");
  app.add_option("--png-every", png_every, "write every Nth frame as PNG (0: none)")->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--processing-latency", latency,
                 "measured (the wall time of rendering and tracking each frame) or a fixed time in seconds "
                 "(bit-reproducible)")->capture_default_str();
  app.add_flag("--info", info, "print the EGL platform and GL driver, then exit");
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;

  cv::setNumThreads(1);  // OpenCV's own threads are slower for these small images
  render::EglContext context;
  if (info) {
    std::printf("platform     %s\n%s", context.platform().c_str(), context.Info().c_str());
    return kExitOk;
  }
  if (scenario_path.empty() || out_dir.empty())
    throw engine::InputError("a scenario file and --out DIR are required (or --info)");
  std::optional<double> fixed_latency;
  if (latency != "measured") {
    double v = -1;
    if (!engine::ParseDouble(latency, &v) || !(v >= 0) || v > 2)
      throw engine::InputError("--processing-latency (" + latency + ") must be measured or seconds in [0, 2]");
    fixed_latency = v;
  }
  const scenarios::ScenarioSpec spec = scenarios::LoadScenarioSpec(scenario_path);
  const scenarios::ConcreteScenario concrete =
      scenarios::Sample(spec, seed.value_or(spec.seed), episode.value_or(scenarios::SpecEpisode(spec)));
  engine::Scenario scenario = scenarios::ParseScenario(concrete);
  if (duration) scenario.episode_spec.time_limit = *duration;
  fs::create_directories(out_dir);

  std::unique_ptr<engine::Pilot> pilot_impl = MakePilotFactory(pilot)(scenario, 0);
  std::vector<std::unique_ptr<engine::HoldPilot>> others;
  std::vector<engine::Pilot*> pilots = {pilot_impl.get()};
  for (size_t i = 1; i < scenario.uavs.size(); ++i) {
    others.push_back(std::make_unique<engine::HoldPilot>(scenario.episode_spec.max_tilt_deg, true));
    pilots.push_back(others.back().get());
  }

  engine::Episode ep(scenario);
  render::RenderedSource source(&context, scenario, render::AppearanceFor(scenario), fixed_latency);
  ep.SetFrameSource(0, &source);  // UAV 0 sees through the renderer; any others keep the oracle

  auto columns = engine::Episode::ExtraColumns();
  for (const char* c : {"oracle_dx_px", "oracle_dy_px", "track_dx_px", "track_dy_px", "track_confidence"}) columns.push_back(c);
  const std::string log_path = (fs::path(out_dir) / "log.csv").string();
  engine::FlightLogWriter log(log_path, ep.MaxRotors(), columns);
  const std::string video_path = (fs::path(out_dir) / "camera.avi").string();
  const std::string video_tmp = video_path + ".tmp.avi";
  cv::VideoWriter video(video_tmp, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), scenario.camera.rate,
                        cv::Size(scenario.camera.width, scenario.camera.height));
  if (!video.isOpened()) throw std::runtime_error(video_path + ": cannot open the video for writing");

  // Per frame: tracked against oracle, for the summary.
  long long frames_seen = 0, frames_in_view = 0, frames_found = 0;
  double err2 = 0.0, time_sum = 0.0;
  long long last_frame = 0;
  const long long pilot_every = std::max(1LL, std::llround(1000.0 / scenario.episode_spec.pilot_rate));
  Eigen::Vector2d track_d(NAN, NAN);
  double track_conf = 0.0;
  auto write_rows = [&] {
    for (int i = 0; i < ep.UavCount(); ++i) {
      auto extra = ep.ExtraValues(i);
      const Eigen::Vector2d oracle = ep.TruePadPixel(i);
      extra.insert(extra.end(), {oracle.x(), oracle.y(), i == 0 ? track_d.x() : NAN, i == 0 ? track_d.y() : NAN,
                                 i == 0 ? track_conf : NAN});
      log.Append(ep.time(), ep.Snapshot(i), extra);
    }
  };
  const auto wall0 = std::chrono::steady_clock::now();
  for (long long k = 0; !ep.Done(); ++k) {
    if (k % pilot_every == 0)
      for (int i = 0; i < ep.UavCount(); ++i)
        if (ep.Active(i)) {
          const auto o = ep.Observe(i);
          ep.SetAction(i, pilots[i]->Act(o), o);
        }
    write_rows();
    ep.StepPhysics();
    if (source.frames() != last_frame) {
      last_frame = source.frames();
      const auto& d = source.last_detection();
      const Eigen::Vector2d oracle = ep.TruePadPixel(0);
      track_d = d.found ? Eigen::Vector2d(d.center_px.x() - scenario.camera.cx, d.center_px.y() - scenario.camera.cy)
                        : Eigen::Vector2d(NAN, NAN);
      track_conf = d.found ? d.confidence : 0.0;
      ++frames_seen;
      time_sum += source.last_processing_time();
      if (!std::isnan(oracle.x())) {
        ++frames_in_view;
        if (d.found) {
          ++frames_found;
          err2 += (track_d - oracle).squaredNorm();
        }
      }
      video.write(render::DrawOverlay(source.last_image(), d, scenario.camera, source.last_request().v_B));
      if (png_every > 0 && (frames_seen - 1) % png_every == 0) {
        char name[64];
        std::snprintf(name, sizeof(name), "frame_%05lld.png", frames_seen - 1);
        cv::imwrite((fs::path(out_dir) / name).string(), source.last_image());
      }
    }
  }
  write_rows();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  video.release();
  {
    engine::AtomicFile f((fs::path(out_dir) / "log.scenario.yaml").string());
    f.stream() << scenarios::EmitConcrete(concrete);
    f.Commit();
  }
  log.Commit();
  fs::rename(video_tmp, video_path);

  const auto& o = ep.outcome(0);
  std::printf("scenario     %s (seed %llu, episode %llu), rendered on %s\n", scenario.name.c_str(),
              (unsigned long long)scenario.seed, (unsigned long long)scenario.episode, context.platform().c_str());
  std::printf("episode      %.3f s simulated in %.2f s wall; uav 0: %s at t = %.3f s\n", ep.time(), wall,
              engine::EndReasonName(o.reason).c_str(), o.t_end);
  std::printf("frames       %lld rendered (%.2f ms each, render + track), pad in view in %lld, tracked in %lld (%.1f %%)\n",
              frames_seen, frames_seen ? 1e3 * time_sum / frames_seen : 0.0, frames_in_view, frames_found,
              frames_in_view ? 100.0 * frames_found / frames_in_view : 0.0);
  if (frames_found) std::printf("tracker      %.2f px RMS from the oracle projection\n", std::sqrt(err2 / frames_found));
  std::printf("wrote        %s, %s, %s\n", video_path.c_str(), log_path.c_str(),
              (fs::path(out_dir) / "frame_*.png").string().c_str());
  return kExitOk;
}

}  // namespace alight::apps
