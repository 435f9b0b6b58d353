// alight replay: the simulation driven by a log's commands from its state, error against the log by horizon.
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "apps/commands.h"
#include "calibration/config_file.h"
#include "calibration/replay.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/yaml_reader.h"
#include "logs/load_log.h"
#include "scenarios/vehicle_file.h"

namespace alight::apps {

int RunReplay(int argc, char** argv) {
  CLI::App app(
      "Replay a flight log through the Bullet simulation (docs/replay.md): every --stride seconds the "
      "vehicle is put in the logged state and flown by the logged motor commands; the report gives the "
      "position, velocity and attitude error against the log at each horizon. Run it with the vehicle "
      "before and after `alight calibrate` to see the sim-to-real gap closed.",
      "replay");
  std::string log_path, vehicle_path, report_path, config_path;
  calibration::ReplayOptions options;
  bool quiet = false;
  app.add_option("--log", log_path, "flight log: .ulg or CSV (alight's, or any layout via --config)")->required();
  app.add_option("--vehicle", vehicle_path, "vehicle file or shipped name")->required();
  app.add_option("--report", report_path, "report to write (JSON, atomically)")->required();
  app.add_option("--config", config_path, "calibration config: its log section (column map, command map) is used");
  std::string fit_report;
  app.add_option("--fit-report", fit_report,
                 "a fit's FITTED.report.json: its fitted delay and command map replace --delay "
                 "and the config's map");
  app.add_option("--horizons", options.horizons, "[s] horizons")->capture_default_str()->delimiter(',');
  app.add_option("--stride", options.stride, "[s] between window starts")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--delay", options.delay, "[s] command delay (the fit's `delay`)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet", quiet, "print only errors");
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
  for (double h : options.horizons)
    if (!(h > 0.0)) throw common::InputError("--horizons (" + common::FormatValue(h) + ") must all be > 0 s");

  const auto model = scenarios::LoadVehicleModel(vehicle_path);
  const calibration::CalibrationConfig config =
      config_path.empty() ? calibration::DefaultCalibrationConfig() : calibration::LoadCalibrationConfig(config_path);
  options.command_map = config.log.command.coefficients;
  if (!fit_report.empty()) {
    if (app.count("--delay") > 0)
      throw common::InputError("--delay and --fit-report (" + fit_report + ") both give the delay: give one");
    std::string text, why;
    if (!common::ReadYamlFile(fit_report, &text, &why))  // any bounded text file: JSON is a subset of YAML
      throw common::InputError(fit_report + ": cannot read the fit's report (it " + why + ")");
    calibration::ApplyFitReport(text, fit_report, &options);
  }
  const logs::FlightData log = logs::LoadFlightLog(log_path, config.log);
  const calibration::ReplayResult r = calibration::Replay(log, model, options);
  common::WriteFileAtomic(report_path, calibration::ReplayJson(r));
  if (!quiet) {
    std::printf("replay of %s with %s: %d windows of %.2f s every %.2f s (%d skipped)\n", log_path.c_str(),
                r.vehicle.c_str(), r.windows, r.horizons.empty() ? 0.0 : r.horizons.back().horizon, options.stride,
                r.skipped);
    std::printf("position: %s\n", r.position_source.c_str());
    std::printf("%9s %14s %14s %14s %14s %14s %14s\n", "horizon", "pos rms [m]", "pos max [m]", "vel rms [m/s]",
                "vel max [m/s]", "att rms [deg]", "att max [deg]");
    for (const auto& e : r.horizons)
      std::printf("%8.2fs %14.4g %14.4g %14.4g %14.4g %14.4g %14.4g\n", e.horizon, e.position_rms, e.position_max,
                  e.velocity_rms, e.velocity_max, e.attitude_rms_deg, e.attitude_max_deg);
    std::printf("report %s\n", report_path.c_str());
  }
  return kExitOk;
}

}  // namespace alight::apps
