// FlightData's consistency check.
#include "logs/flight_data.h"

#include <stdexcept>
#include <string>

namespace alight::logs {
namespace {

template <typename V>
void CheckLength(const FlightData& d, const V& channel, const char* name) {
  if (!channel.empty() && channel.size() != d.t.size())
    throw std::runtime_error(d.source + ": channel " + name + " has " + std::to_string(channel.size()) +
                             " samples, the time base " + std::to_string(d.t.size()));
}

void CheckRotors(const FlightData& d, const std::vector<Eigen::VectorXd>& channel, const char* name) {
  for (size_t i = 0; i < channel.size(); ++i)
    if (channel[i].size() != d.rotors)
      throw std::runtime_error(d.source + ": channel " + name + " sample " + std::to_string(i) + " has " +
                               std::to_string(channel[i].size()) + " values, rotors is " + std::to_string(d.rotors));
}

}  // namespace

void FlightData::CheckConsistent() const {
  for (size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw std::runtime_error(source + ": time must increase strictly (t[" + std::to_string(i) +
                               "] = " + std::to_string(t[i]) + ")");
  CheckLength(*this, p_W, "p_W");
  CheckLength(*this, v_W, "v_W");
  CheckLength(*this, q_WB, "q_WB");
  CheckLength(*this, w_B, "w_B");
  CheckLength(*this, acc_B, "acc_B");
  CheckLength(*this, rpm, "rpm");
  CheckLength(*this, command, "command");
  CheckLength(*this, battery_v, "battery_v");
  CheckLength(*this, armed, "armed");
  CheckRotors(*this, rpm, "rpm");
  CheckRotors(*this, command, "command");
}

}  // namespace alight::logs
