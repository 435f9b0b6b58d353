// alight tracker fit LOG.csv... --out FILE: the oracle's tracker error model from rendered flights;
// alight tracker error LOG.csv... [--by depth|side] [--band W] [--json]: the tracker's error in those flights.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/field_error.h"
#include "common/input_error.h"
#include "render/tracker_model.h"
#include "render/tracker_report.h"

namespace alight::apps {

int RunTracker(int argc, char** argv) {
  CLI::App app(
      "The tracker's error model (docs/tracker.md): `fit` reads the log.csv files of `alight render` (the tracked "
      "fix beside the truth and the oracle's visibility rule, frame by frame) and writes the pixel error law "
      "and the miss rates that the oracle camera uses (camera.tracker_error; the shipped fit is "
      "models/tracker_error.yaml). `error` reports, by band of the pad's depth or of the marker's side, what the "
      "tracker fixed against what the "
      "oracle's rule counted readable, its pixel error against the true projection and its pose's error "
      "against the true pad centre.",
      "tracker");
  std::string action, out;
  std::vector<std::string> logs;
  app.add_option("action", action, "fit or error")->required()->check(CLI::IsMember({"fit", "error"}));
  app.add_option("logs", logs, "log.csv files written by alight render")->required();
  std::vector<std::string> miss_only;
  app.add_option("--miss-only", miss_only,
                 "log.csv files whose frames count toward the miss rates only, not the error law (repeatable)");
  app.add_option("--out", out, "fit: the model file to write (YAML, atomically)");
  std::string made_by;
  app.add_option("--made-by", made_by, "fit: what made the logs, recorded in the file (default: this command line)");
  std::string by = "depth";
  app.add_option("--by", by, "error: band by the pad's depth [m] or by the largest whole marker's side [px]")
      ->capture_default_str()
      ->check(CLI::IsMember({"depth", "side"}));
  double band = 0.0;
  app.add_option("--band", band, "error: the bands' width (default: 1 m by depth, 1 px by side)");
  bool json = false;
  app.add_flag("--json", json, "error: print the bands as JSON");
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
  const render::BandBy band_by = by == "side" ? render::BandBy::kSide : render::BandBy::kDepth;
  if (app.count("--band") == 0) band = 1.0;
  if (action == "error" && (!(band > 0.0) || !std::isfinite(band)))
    throw common::InputError("--band (" + common::FormatValue(band) + ") must be a positive width");
  if (action == "fit" && out.empty()) throw common::InputError("--out FILE is required for fit");
  for (const char* option : {"--miss-only", "--out", "--made-by"})
    if (action == "error" && app.count(option) > 0)
      throw common::InputError(std::string(option) + " is for tracker fit, not tracker error");
  for (const char* option : {"--by", "--band", "--json"})
    if (action == "fit" && app.count(option) > 0)
      throw common::InputError(std::string(option) + " is for tracker error, not tracker fit");
  std::vector<render::TrackerSample> samples;
  for (const auto& path : logs) {
    const auto s = render::ReadTrackerSamples(path);
    samples.insert(samples.end(), s.begin(), s.end());
  }
  if (action == "error") {
    std::fputs(render::TrackerErrorTable(render::TrackerErrorBands(samples, band_by, band), band_by, json).c_str(),
               stdout);
    return kExitOk;
  }
  for (const auto& path : miss_only)
    for (render::TrackerSample s : render::ReadTrackerSamples(path)) {
      s.in_law = false;
      samples.push_back(s);
    }
  const render::TrackerFit fit = render::FitTrackerError(samples);
  if (fit.error_frames < 10)
    throw common::InputError(
        "the logs hold " + std::to_string(fit.error_frames) +
        " frames with a readable and a read marker outside --miss-only: at least 10 are needed to fit");
  if (made_by.empty()) {
    made_by = "alight tracker fit";
    for (const auto& path : logs) made_by += " " + path;
    for (const auto& path : miss_only) made_by += " --miss-only " + path;
  }
  common::WriteFileAtomic(out, render::TrackerErrorYaml(fit, made_by));
  const engine::TrackerErrorModel& m = fit.model;
  std::printf(
      "frames       %d (%d in the error law: a readable and a read marker, not --miss-only), RMS %.3f px per axis\n",
      fit.frames, fit.error_frames, fit.rms_px);
  std::printf("error law    sigma^2 = %.4f^2 + (%.4f x 12/side)^2 + (%.4f x tan view)^2 [px]\n", m.base_px, m.size_px,
              m.angle_px);
  if (fit.depth_frames > 0)
    std::printf(
        "depth law    z error = z x (%.4f + %.4f x clip share of the white) / side, sigma z x %.4f / side [m] (%d "
        "frames with a pose)\n",
        m.depth_bias_px, m.depth_clip_px, m.depth_px, fit.depth_frames);
  else
    std::printf("depth law    none fitted (no frame with a pose): depth_px 0, the oracle keeps the older law\n");
  std::printf("miss rate    %.4f %.4f %.4f %.4f for sides from %g, %g, %g, %g px (%d, %d, %d, %d frames)\n",
              m.miss_rate[0], m.miss_rate[1], m.miss_rate[2], m.miss_rate[3], m.miss_side_px[0], m.miss_side_px[1],
              m.miss_side_px[2], m.miss_side_px[3], fit.bin_frames[0], fit.bin_frames[1], fit.bin_frames[2],
              fit.bin_frames[3]);
  std::printf("wrote        %s\n", out.c_str());
  return kExitOk;
}

}  // namespace alight::apps
