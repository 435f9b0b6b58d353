// alight bench calibrate: the fit's time beside Ceres on a trivial functor, and ULog parse speed
// beside reading the same bytes (and beside `cat FILE > /dev/null`), all in the same run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "calibration/calibration_bench.h"
#include "logs/ulog_bench.h"

namespace alight::apps {
namespace {

constexpr double kTargetFitSeconds = 5.0;  // 60 s at 1 kHz, 12 free parameters (rotor drag included), one core

void PrintFitJson(const calibration::CalibrationBenchResult& r, const char* key) {
  std::printf(
      "  \"%s\": {\"log_seconds\": %.1f, \"samples\": %lld, \"rotor_drag\": %s, "
      "\"free_parameters\": %d, \"usable\": %s, \"fit_seconds\": %.4f, \"solve_seconds\": %.4f, "
      "\"iterations\": %d, \"residual_blocks\": %lld, \"residual_evaluations\": %lld, "
      "\"jacobian_evaluations\": %lld, \"trivial_seconds\": %.4f, \"ratio\": %.3f, \"target_seconds\": %.1f},\n",
      key, r.log_seconds, r.samples, r.rotor_drag ? "true" : "false", r.free_parameters, r.usable ? "true" : "false",
      r.fit_seconds, r.solve_seconds, r.iterations, r.residual_blocks, r.residual_evaluations, r.jacobian_evaluations,
      r.trivial_seconds, r.ratio, kTargetFitSeconds);
}

void PrintFit(const calibration::CalibrationBenchResult& r) {
  std::printf("%s: %.0f s log at 1 kHz (%lld samples), %d free parameters, one thread\n",
              r.rotor_drag ? "with rotor drag" : "without rotor drag (the previous bench)", r.log_seconds, r.samples,
              r.free_parameters);
  std::printf(
      "  fit        %.3f s in all, %.3f s in ceres::Solve (%d iterations, %lld residual blocks, %lld + %lld "
      "evaluations)\n",
      r.fit_seconds, r.solve_seconds, r.iterations, r.residual_blocks, r.jacobian_evaluations, r.residual_evaluations);
  std::printf("  baseline   %.3f s: Ceres evaluating as many trivial blocks as often; solve / baseline = %.2fx\n",
              r.trivial_seconds, r.ratio);
  if (!r.usable) std::printf("  fit NOT usable: %s\n", r.why.c_str());
  for (const auto& [name, e] : r.errors) std::printf("    %-12s error %.3f %%\n", name.c_str(), 100.0 * e);
  for (const auto& name : r.model_error) std::printf("    model error suspected: %s\n", name.c_str());
}

std::vector<std::string> UlogFiles(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".ulg") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// [MB/s] of `cat FILE > /dev/null`, best of 3. One cat process reads the file kCopies times
// (`cat F F F ... > /dev/null`), so that the process start (10-15 ms here, more than reading these
// small logs) is spread over enough bytes to measure cat's reading rather than its start.
double CatMbPerS(const std::string& path, size_t bytes) {
  constexpr int kCopies = 200;
  std::string cmd = "cat";
  for (int i = 0; i < kCopies; ++i) cmd += " '" + path + "'";
  cmd += " > /dev/null";
  double best = 1e30;
  for (int i = 0; i < 3; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    if (std::system(cmd.c_str()) != 0) return 0.0;
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return double(bytes) * kCopies / 1e6 / best;
}

}  // namespace

int RunCalibrateBench(bool json, const std::string& data_dir) {
  if (!json) std::fprintf(stderr, "simulating two 60 s logs and fitting them (about 20 s)...\n");
  const calibration::CalibrationBenchResult r = calibration::RunCalibrationBench(60.0, true);
  const calibration::CalibrationBenchResult previous = calibration::RunCalibrationBench(60.0, false);
  const std::string ulog_dir =
      data_dir.empty() ? std::string(ALIGHT_SOURCE_DIR) + "/../shared/data/px4-ulog" : data_dir;
  const std::vector<std::string> files = UlogFiles(ulog_dir);
  logs::UlogBenchResult u;
  std::vector<double> cat;
  if (!files.empty()) {
    u = logs::RunUlogBench(files);
    for (const auto& f : u.files) cat.push_back(CatMbPerS(f.path, f.bytes));
  }
  if (json) {
    std::printf("{\n  \"benchmark\": \"calibrate\",\n");
    PrintFitJson(r, "fit");
    PrintFitJson(previous, "fit_without_rotor_drag");
    std::printf("  \"ulog\": [");
    for (size_t i = 0; i < u.files.size(); ++i)
      std::printf(
          "%s\n    {\"path\": \"%s\", \"bytes\": %zu, \"parse_mb_s\": %.1f, \"read_mb_s\": %.1f, \"cat_mb_s\": %.1f, "
          "\"ratio\": %.3f}",
          i ? "," : "", u.files[i].path.c_str(), u.files[i].bytes, u.files[i].parse_mb_s, u.files[i].read_mb_s, cat[i],
          u.files[i].ratio);
    std::printf("%s]\n}\n", u.files.empty() ? "" : "\n  ");
    return kExitOk;
  }
  std::printf("calibration benchmark, both fits in this run:\n");
  PrintFit(r);
  PrintFit(previous);
  std::printf("target: fit with rotor drag (%d parameters) < %.1f s: %.3f s (%s); without it %.3f s\n",
              r.free_parameters, kTargetFitSeconds, r.fit_seconds,
              r.fit_seconds < kTargetFitSeconds ? "met" : "NOT met", previous.fit_seconds);
  if (files.empty()) {
    std::printf("\nULog: no .ulg files in %s (skipped; give --data DIR)\n", ulog_dir.c_str());
    return kExitOk;
  }
  std::printf(
      "\nULog parse speed, same run, beside `cat FILE > /dev/null` (one cat reading the file 200 times) and\n"
      "beside copying the bytes from the page cache into memory (read; ratio = parse / read):\n"
      "%10s %12s %12s %12s %8s %10s  %s\n",
      "MB", "parse MB/s", "read MB/s", "cat MB/s", "ratio", "x cat", "file");
  for (size_t i = 0; i < u.files.size(); ++i) {
    const auto& f = u.files[i];
    std::printf("%10.2f %12.1f %12.1f %12.1f %8.2f %9.2fx  %s\n", double(f.bytes) / 1e6, f.parse_mb_s, f.read_mb_s,
                cat[i], f.ratio, cat[i] > 0 ? f.parse_mb_s / cat[i] : 0.0,
                std::filesystem::path(f.path).filename().c_str());
  }
  return kExitOk;
}

}  // namespace alight::apps
