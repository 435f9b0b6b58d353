// alight log info FILE: what a flight log (PX4 ULog or alight CSV) holds and what calibration can use.
#include <cstdio>
#include <string>

#include "apps/cli.h"
#include "apps/commands.h"
#include "calibration/config_file.h"
#include "common/input_error.h"
#include "logs/log_info.h"

namespace alight::apps {

int RunLog(int argc, char** argv) {
  CLI::App app(
      "Flight logs (docs/log-info.md): `info` prints a PX4 ULog's topics, rates, parameters, dropouts "
      "and messages, or a CSV flight log's columns and rate, and which calibration channels are present.",
      "log");
  std::string action, path, config_path;
  app.add_option("action", action, "info")->required()->check(CLI::IsMember({"info"}));
  app.add_option("file", path, "flight log: .ulg (PX4 ULog) or .csv (docs/flight-log.md)")->required();
  app.add_option("--config", config_path,
                 "calibration config: read a CSV through its log section (column map, units, frame, command kind), "
                 "as calibrate does");
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
  const bool csv = path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0;
  if (!config_path.empty() && !csv)
    throw common::InputError("--config (" + config_path + ") applies to CSV logs only (" + path +
                             " is read as a ULog, which needs no column map)");
  const logs::LogSummary summary =
      config_path.empty()
          ? logs::SummariseLog(path)
          : logs::SummariseCsvLog(path, calibration::LoadCalibrationConfig(config_path).log, config_path);
  std::fputs(logs::FormatLogSummary(summary).c_str(), stdout);
  return kExitOk;
}

}  // namespace alight::apps
