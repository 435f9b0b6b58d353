// alight calibrate: fit a vehicle file to a flight log; writes the fitted vehicle and a report.
#include <cstdio>
#include <filesystem>
#include <string>

#include "apps/cli.h"
#include "apps/commands.h"
#include "calibration/config_file.h"
#include "calibration/fit.h"
#include "calibration/fit_report.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "logs/load_log.h"
#include "scenarios/vehicle_file.h"

namespace alight::apps {
namespace {

// FITTED.yaml -> FITTED (the report's stem).
std::string Stem(const std::string& out) {
  for (const char* ext : {".yaml", ".yml"}) {
    const std::string e = ext;
    if (out.size() > e.size() && out.compare(out.size() - e.size(), e.size(), e) == 0)
      return out.substr(0, out.size() - e.size());
  }
  return out;
}

}  // namespace

int RunCalibrate(int argc, char** argv) {
  CLI::App app(
      "Fit a vehicle's physical parameters to a flight log (docs/calibration.md). Writes the fitted "
      "vehicle to --out and, next to it, FITTED.report.json, FITTED.report.md and FITTED.plots/*.png "
      "(FITTED is --out without .yaml). A fit that is not usable writes the report only, says why, "
      "and exits 2.",
      "calibrate");
  std::string log_path, vehicle_path, config_path, out_path;
  bool quiet = false, no_plots = false;
  app.add_option("--log", log_path, "flight log: .ulg (PX4 ULog) or CSV (alight's, or any layout via the config)")
      ->required();
  app.add_option("--vehicle", vehicle_path, "vehicle file (or shipped name) with the starting values")->required();
  app.add_option("--config", config_path, "calibration config (YAML): column map, what to fit, weights");
  app.add_option("--out", out_path, "fitted vehicle file to write (YAML, loadable by every command)")->required();
  app.add_flag("--no-plots", no_plots, "do not draw the PNG plots");
  app.add_flag("--quiet", quiet, "print only errors");
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;

  const vehicles::MulticopterParams vehicle = scenarios::LoadVehicle(vehicle_path);
  const calibration::CalibrationConfig config =
      config_path.empty() ? calibration::DefaultCalibrationConfig() : calibration::LoadCalibrationConfig(config_path);
  std::vector<std::string> notes;
  const logs::FlightData log = logs::LoadFlightLog(log_path, config.log, &notes);
  if (!quiet) std::fprintf(stderr, "fitting %zu samples (%.1f s)...\n", log.size(), log.duration());
  const calibration::FitResult fit = calibration::Fit(log, vehicle, config);

  calibration::ReportContext context{log_path, vehicle_path, config_path, fit.usable ? out_path : ""};
  const std::string stem = Stem(out_path);
  const calibration::ReportFiles files = calibration::WriteReport(fit, context, stem, config.plots && !no_plots);
  if (fit.usable) {
    vehicles::MulticopterParams fitted = fit.vehicle;
    const std::string mark = " (fitted by alight calibrate)";
    if (fitted.name.size() < mark.size() ||
        fitted.name.compare(fitted.name.size() - mark.size(), mark.size(), mark) != 0)
      fitted.name += mark;  // once, however often a fitted vehicle is fitted again
    common::WriteFileAtomic(out_path, scenarios::EmitVehicle(fitted, "Fitted by alight calibrate from " + log_path +
                                                                         " (report: " + files.markdown + ")"));
    scenarios::LoadVehicle(out_path);  // what was written loads
  }
  if (!quiet) {
    // The stated uncertainty: the largest of Ceres' std, the robust std and half the halves' difference.
    std::printf("%-16s %-11s %14s %14s %10s %10s %10s\n", "parameter", "unit", "initial", "fitted", "+-", "std",
                "robust");
    for (int id = 0; id < calibration::kParameterCount; ++id) {
      const auto& p = fit.parameters[id];
      if (!p.fitted) continue;
      std::printf("%-16s %-11s %14.6g %14.6g %10.2g %10.2g %10.2g%s%s\n", calibration::ParameterNames()[id],
                  calibration::ParameterUnits()[id], p.initial, p.value, p.StatedStd(), p.std, p.robust_std,
                  p.excited ? "" : "  (not excited)", p.model_error ? "  (model error suspected)" : "");
    }
    for (const auto& s : fit.residuals)
      std::printf("rms %-22s %10.4g -> %10.4g %s\n", s.name.c_str(), s.rms_before, s.rms_after, s.unit.c_str());
    for (const auto& w : fit.warnings) std::printf("warning: %s\n", w.c_str());
    std::printf("solve %.3f s (%d iterations), total %.3f s\n", fit.solve_seconds, fit.iterations, fit.total_seconds);
    std::printf("report %s, %s%s\n", files.json.c_str(), files.markdown.c_str(),
                files.plots.empty() ? (" (" + files.plot_note + ")").c_str() : "");
    if (fit.usable) std::printf("fitted vehicle %s\n", out_path.c_str());
  }
  if (!fit.usable) {
    std::fprintf(stderr, "alight calibrate: not usable, no vehicle written: %s (report: %s)\n", fit.why.c_str(),
                 files.markdown.c_str());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace alight::apps
