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
#include "common/atomic_file.h"
#include "common/csv.h"
#include "common/input_error.h"
#include "engine/appearance.h"
#include "engine/camera.h"
#include "engine/episode.h"
#include "guidance/pilot_loop.h"
#include "render/rendered_source.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"

namespace alight::apps {
namespace fs = std::filesystem;
namespace {

// The camera's frames of UAV 0 as they come: the video with the overlay, every Nth frame as PNG, and
// the tracked pixel against the oracle's for the log and the summary.
class FrameRecorder {
 public:
  /// The per-frame columns after the pixels (FrameColumns): what the tracker fixed and what the oracle's
  /// visibility rule says of the same frame, the view angle, the pad centre in I, true and tracked, and
  /// the grey level of the pad's white as rendered (engine::WhiteLevel; 1: 255 before the clip).
  static std::vector<std::string> FrameColumns() {
    return {"track_fix", "track_markers", "oracle_fix", "marker_side_px", "view_angle_deg", "true_x_m",
            "true_y_m",  "true_z_m",      "track_x_m",  "track_y_m",      "track_z_m",      "pad_white"};
  }

  FrameRecorder(const std::string& out_dir, const engine::CameraSpec& camera, const engine::PadSpec& pad,
                const engine::AppearanceSpec& appearance, int png_every)
      : out_dir_(out_dir),
        camera_(camera),
        model_(camera),
        pad_(pad),
        appearance_(appearance),
        png_every_(png_every),
        video_path_((fs::path(out_dir) / "camera.avi").string()),
        video_tmp_(video_path_ + ".tmp.avi"),
        video_(video_tmp_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), camera.rate,
               cv::Size(camera.width, camera.height)) {
    if (!video_.isOpened()) throw std::runtime_error(video_path_ + ": cannot open the video for writing");
  }

  /// After a physics step: records the frame the source rendered in it, if any.
  void OnStep(const render::RenderedSource& source, const Eigen::Vector2d& oracle) {
    if (source.frames() == last_frame_) return;
    last_frame_ = source.frames();
    const auto& d = source.last_detection();
    track_d_ = d.found ? Eigen::Vector2d(d.center_px.x() - camera_.cx, d.center_px.y() - camera_.cy)
                       : Eigen::Vector2d(NAN, NAN);
    track_conf_ = d.found ? d.confidence : 0.0;
    RecordFrameColumns(source.last_request(), d);
    ++frames_seen_;
    time_sum_ += source.last_processing_time();
    if (!std::isnan(oracle.x())) {
      ++frames_in_view_;
      if (d.found) {
        ++frames_found_;
        err2_ += (track_d_ - oracle).squaredNorm();
      }
    }
    video_.write(render::DrawOverlay(source.last_image(), d, camera_, source.last_request().v_B));
    if (png_every_ > 0 && (frames_seen_ - 1) % png_every_ == 0) {
      char name[64];
      std::snprintf(name, sizeof(name), "frame_%05lld.png", frames_seen_ - 1);
      cv::imwrite((fs::path(out_dir_) / name).string(), source.last_image());
    }
  }
  /// The newest frame's FrameColumns values.
  const std::vector<double>& frame_values() const { return frame_values_; }
  /// [px] the newest tracked deviation (NaN: not found) and its confidence.
  const Eigen::Vector2d& track_d() const { return track_d_; }
  double track_confidence() const { return track_conf_; }

  void Finish() { video_.release(); }
  /// Moves the finished video into place (after the log: the video is the last file written).
  void CommitVideo() { fs::rename(video_tmp_, video_path_); }
  const std::string& video_path() const { return video_path_; }

  void PrintSummary() const {
    std::printf(
        "frames       %lld rendered (%.2f ms each, render + track), pad in view in %lld, tracked in %lld (%.1f %%)\n",
        frames_seen_, frames_seen_ ? 1e3 * time_sum_ / frames_seen_ : 0.0, frames_in_view_, frames_found_,
        frames_in_view_ ? 100.0 * frames_found_ / frames_in_view_ : 0.0);
    if (frames_found_)
      std::printf("tracker      %.2f px RMS from the oracle projection\n", std::sqrt(err2_ / frames_found_));
  }

 private:
  void RecordFrameColumns(const engine::FrameRequest& r, const render::Detection& d) {
    const Eigen::Matrix3d R_WP = r.deck.q_WC.toRotationMatrix();
    const Eigen::Vector3d pad_W = r.deck.p_W + R_WP * Eigen::Vector3d(pad_.offset.x(), pad_.offset.y(), 0.0);
    const engine::PadVisibility v = engine::VisiblePad(model_, pad_, pad_W, R_WP, r.camera_W, r.yaw);
    const Eigen::Vector3d p_I = engine::CameraModel::CameraToWorld(r.yaw).transpose() * (pad_W - r.camera_W);
    const double angle = std::atan2(p_I.head<2>().norm(), p_I.z()) * 180.0 / M_PI;
    const double fix = !d.found ? 0.0 : d.method == render::Detection::Method::kMarker ? 1.0 : 2.0;
    const Eigen::Vector3d t = d.has_pose ? d.pad_I : Eigen::Vector3d::Constant(NAN);
    frame_values_ = {fix,
                     double(d.markers),
                     double(static_cast<int>(v.kind)),
                     v.marker_side_px,
                     angle,
                     p_I.x(),
                     p_I.y(),
                     p_I.z(),
                     t.x(),
                     t.y(),
                     t.z(),
                     engine::WhiteLevel(camera_, appearance_, R_WP.col(2), pad_W, r.camera_W, r.yaw)};
  }

  std::string out_dir_;
  engine::CameraSpec camera_;
  engine::CameraModel model_;
  engine::PadSpec pad_;
  engine::AppearanceSpec appearance_;
  std::vector<double> frame_values_ = std::vector<double>(FrameColumns().size(), NAN);
  int png_every_;
  std::string video_path_, video_tmp_;
  cv::VideoWriter video_;
  long long frames_seen_ = 0, frames_in_view_ = 0, frames_found_ = 0, last_frame_ = 0;
  double err2_ = 0.0, time_sum_ = 0.0;
  Eigen::Vector2d track_d_{NAN, NAN};
  double track_conf_ = 0.0;
};

// The command line of alight render.
struct RenderArgs {
  std::string scenario_path, out_dir, pilot = "hold", latency = "measured";
  std::optional<std::uint64_t> seed, episode;
  std::optional<double> duration;
  int png_every = 30;
  bool info = false;
};

/// Parses argv into *a. Returns -1 to go on, or the exit code to return now (0 after --help).
int ParseRenderArgs(int argc, char** argv, RenderArgs* a) {
  CLI::App app(
      "One scenario episode through the rendered pipeline (docs/render.md): DIR/camera.avi with "
      "the paper's overlay, DIR/frame_*.png, DIR/log.csv (oracle and tracked pixels) and "
      "DIR/log.scenario.yaml.",
      "render");
  app.add_option("scenario", a->scenario_path, "scenario file (YAML)");
  app.add_option("--seed", a->seed, "seed (default: the scenario's)");
  app.add_option("--episode", a->episode, "episode index (default: the file's, else 0)");
  app.add_option("--out", a->out_dir, "folder for the video, frames and log");
  app.add_option("--pilot", a->pilot, kPilotHelp)->capture_default_str();
  app.add_option("--duration", a->duration, "[s] time limit (default: the scenario's)");
  app.add_option("--png-every", a->png_every, "write every Nth frame as PNG (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--processing-latency", a->latency,
                 "measured (the wall time of rendering and tracking each frame) or a fixed time in seconds "
                 "(bit-reproducible)")
      ->capture_default_str();
  app.add_flag("--info", a->info, "print the EGL platform and GL driver, then exit");
  return ParseArgs(app, argc, argv);
}

/// --processing-latency: none for "measured", else the fixed time [s] in [0, 2].
std::optional<double> FixedLatency(const std::string& latency) {
  if (latency == "measured") return std::nullopt;
  double v = -1;
  if (!common::ParseDouble(latency, &v) || !(v >= 0) || v > 2)
    throw common::InputError("--processing-latency (" + latency + ") must be measured or seconds in [0, 2]");
  return v;
}

/// Flies the episode to its end with UAV 0 seeing through `source`; returns the wall time [s].
double RunRenderedEpisode(engine::Episode* ep, const EpisodePilots& pilots, const render::RenderedSource& source,
                          FrameRecorder* frames, engine::FlightLogWriter* log) {
  // Every physics step: the log rows before it, the newest frame (if one was rendered) after it.
  engine::Episode::StepHooks hooks;
  hooks.before_step = [&] {
    for (int i = 0; i < ep->UavCount(); ++i) {
      auto extra = ep->ExtraValues(i);
      const Eigen::Vector2d oracle = ep->TruePadPixel(i);
      const Eigen::Vector2d track = i == 0 ? frames->track_d() : Eigen::Vector2d(NAN, NAN);
      extra.insert(extra.end(),
                   {oracle.x(), oracle.y(), track.x(), track.y(), i == 0 ? frames->track_confidence() : NAN});
      const std::vector<double> none(FrameRecorder::FrameColumns().size(), NAN);
      const std::vector<double>& frame = i == 0 ? frames->frame_values() : none;
      extra.insert(extra.end(), frame.begin(), frame.end());
      log->Append(ep->time(), ep->Snapshot(i), extra);
    }
  };
  hooks.after_step = [&] { frames->OnStep(source, ep->TruePadPixel(0)); };
  const auto wall0 = std::chrono::steady_clock::now();
  while (!ep->Done()) {
    guidance::AskPilots(ep, pilots.pilots);
    ep->AdvancePilotPeriod(-1, hooks);
  }
  hooks.before_step();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
}

void PrintRenderSummary(const engine::Scenario& scenario, const render::EglContext& context, const engine::Episode& ep,
                        double wall, const FrameRecorder& frames, const std::string& log_path,
                        const std::string& out_dir) {
  const auto& o = ep.outcome(0);
  std::printf("scenario     %s (seed %llu, episode %llu), rendered on %s\n", scenario.name.c_str(),
              (unsigned long long)scenario.seed, (unsigned long long)scenario.episode, context.platform().c_str());
  std::printf("episode      %.3f s simulated in %.2f s wall; uav 0: %s at t = %.3f s\n", ep.time(), wall,
              engine::EndReasonName(o.reason).c_str(), o.t_end);
  frames.PrintSummary();
  std::printf("wrote        %s, %s, %s\n", frames.video_path().c_str(), log_path.c_str(),
              (fs::path(out_dir) / "frame_*.png").string().c_str());
}

}  // namespace

int RunRender(int argc, char** argv) {
  RenderArgs a;
  if (int rc = ParseRenderArgs(argc, argv, &a); rc >= 0) return rc;

  cv::setNumThreads(1);  // OpenCV's own threads are slower for these small images
  render::EglContext context;
  if (a.info) {
    std::printf("platform     %s\n%s", context.platform().c_str(), context.Info().c_str());
    return kExitOk;
  }
  if (a.scenario_path.empty() || a.out_dir.empty())
    throw common::InputError("a scenario file and --out DIR are required (or --info)");
  const std::optional<double> fixed_latency = FixedLatency(a.latency);
  const scenarios::ScenarioSpec spec = scenarios::LoadScenarioSpec(a.scenario_path);
  const scenarios::ConcreteScenario concrete =
      scenarios::Sample(spec, a.seed.value_or(spec.seed), a.episode.value_or(scenarios::SpecEpisode(spec)));
  engine::Scenario scenario = scenarios::ParseScenario(concrete);
  if (a.duration) scenario.episode_spec.time_limit = *a.duration;
  fs::create_directories(a.out_dir);

  const EpisodePilots pilots = MakeEpisodePilots(a.pilot, scenario, /*others_follow=*/true);
  engine::Episode ep(scenario);
  render::RenderedSource source(&context, scenario, render::AppearanceFor(scenario), fixed_latency);
  ep.SetFrameSource(0, &source);  // UAV 0 sees through the renderer; any others keep the oracle

  auto columns = engine::Episode::ExtraColumns();
  for (const char* c : {"oracle_dx_px", "oracle_dy_px", "track_dx_px", "track_dy_px", "track_confidence"})
    columns.push_back(c);
  for (const std::string& c : FrameRecorder::FrameColumns()) columns.push_back(c);
  const std::string log_path = (fs::path(a.out_dir) / "log.csv").string();
  engine::FlightLogWriter log(log_path, ep.MaxRotors(), columns);
  FrameRecorder frames(a.out_dir, scenario.camera, scenario.carrier.pad, scenario.appearance, a.png_every);
  const double wall = RunRenderedEpisode(&ep, pilots, source, &frames, &log);
  frames.Finish();
  common::WriteFileAtomic((fs::path(a.out_dir) / "log.scenario.yaml").string(), scenarios::EmitConcrete(concrete));
  log.Commit();
  frames.CommitVideo();

  PrintRenderSummary(scenario, context, ep, wall, frames, log_path, a.out_dir);
  return kExitOk;
}

}  // namespace alight::apps
