// alight log info FILE: what a flight log (PX4 ULog or alight CSV) holds and what calibration can use.
#include <cstdio>
#include <string>

#include "apps/cli.h"
#include "apps/commands.h"
#include "logs/log_info.h"

namespace alight::apps {

int RunLog(int argc, char** argv) {
  CLI::App app(
      "Flight logs (docs/log-info.md): `info` prints a PX4 ULog's topics, rates, parameters, dropouts "
      "and messages, or a CSV flight log's columns and rate, and which calibration channels are present.",
      "log");
  std::string action, path;
  app.add_option("action", action, "info")->required()->check(CLI::IsMember({"info"}));
  app.add_option("file", path, "flight log: .ulg (PX4 ULog) or .csv (docs/flight-log.md)")->required();
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
  const logs::LogSummary summary = logs::SummariseLog(path);
  std::fputs(logs::FormatLogSummary(summary).c_str(), stdout);
  return kExitOk;
}

}  // namespace alight::apps
