// A PX4 ULog as FlightData: topics picked, resampled onto one time base, and turned from PX4's
// NED/FRD into alight's W/B (the one place where that conversion happens; see docs/ulog.md).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "logs/flight_data.h"
#include "logs/ulog.h"

namespace alight::logs {

/// How FlightDataFromUlog resamples and counts motors.
struct UlogConversionOptions {
  int rotors = 0;                   ///< motor count; 0: CA_ROTOR_COUNT, else MAV_TYPE, else the outputs that move
  double max_gap_s = 0.1;           ///< [s] attitude, rates, acceleration: interpolate across gaps up to this, else NaN
  double slow_max_gap_s = 1.0;      ///< [s] position, velocity, motor commands, rpm
  double battery_max_gap_s = 10.0;  ///< [s] battery voltage
};

/// [m] or [m/s] a NED vector (x north, y east, z down) in W (X east, Y north, Z up).
Eigen::Vector3d NedToW(const Eigen::Vector3d& v_ned);
/// A body vector in FRD (x forward, y right, z down) in B (X nose, Y left, Z up).
Eigen::Vector3d FrdToB(const Eigen::Vector3d& v_frd);
/// PX4's attitude (rotates FRD into NED; w, x, y, z as in vehicle_attitude.q) as q_WB (rotates B into W).
Eigen::Quaterniond NedFrdToWB(const Eigen::Quaterniond& q_ned_frd);

/// FlightData from a parsed ULog, on the time base of the fastest of vehicle_angular_velocity,
/// sensor_combined and vehicle_attitude (t [s] from the log's start timestamp). Channels:
/// q_WB (vehicle_attitude, slerp), w_B (vehicle_angular_velocity, else sensor_combined gyro, else
/// vehicle_attitude rates), acc_B (sensor_combined accelerometer), p_W and v_W
/// (vehicle_local_position, NaN where PX4 marks them invalid), command (actuator_motors [0, 1], else
/// actuator_outputs PWM mapped to [0, 1] with PWM_MAIN_MIN/MAX, PWM_MIN/MAX or 1000..2000 us), rpm
/// (esc_status, when non-zero), battery_v (battery_status), armed (actuator_armed, else
/// vehicle_status). Samples with no source sample near are NaN. Throws common::InputError naming the
/// file when no attitude-rate topic has two or more samples. `notes`, when given, receives one line per
/// choice made (topics used, PWM range, rotor count, what is missing).
FlightData FlightDataFromUlog(const Ulog& log, const UlogConversionOptions& options = {},
                              std::vector<std::string>* notes = nullptr);

}  // namespace alight::logs
