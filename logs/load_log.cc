// Log format dispatch.
#include "logs/load_log.h"

#include "logs/csv_log.h"
#include "logs/ulog.h"
#include "logs/ulog_flight_data.h"

namespace alight::logs {

FlightData LoadFlightLog(const std::string& path, const LogConfig& config, std::vector<std::string>* notes) {
  const bool ulog = path.size() >= 4 && path.compare(path.size() - 4, 4, ".ulg") == 0;
  if (!ulog) return ReadCsvLog(path, config);
  FlightData d = FlightDataFromUlog(ReadUlogFile(path), {}, notes);
  // PX4's motor numbering to the vehicle's, as the config says.
  if (!config.rotor_order.empty() && static_cast<int>(config.rotor_order.size()) == d.rotors) {
    auto reorder = [&](std::vector<Eigen::VectorXd>* channel) {
      for (auto& v : *channel) {
        Eigen::VectorXd out(v.size());
        for (int i = 0; i < d.rotors; ++i) out[config.rotor_order[i] - 1] = v[i];
        v = out;
      }
    };
    reorder(&d.rpm);
    reorder(&d.command);
  }
  return d;
}

}  // namespace alight::logs
