// Excitation flights for calibration tests and the benchmark: alight's own Bullet simulation flying
// multisine attitude, yaw and climb commands, logged with Gaussian sensor noise from a seeded generator.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "logs/flight_data.h"
#include "vehicles/multicopter.h"

namespace alight::calibration {

/// What to fly and how noisy the sensors are (standard deviations; 0 = exact).
struct ExcitationOptions {
  double duration = 20.0;        ///< [s]
  std::uint64_t seed = 1;        ///< multisine phases and noise
  double tilt_deg = 15.0;        ///< [deg] peak roll and pitch command (sum of the multisine's amplitudes)
  double yaw_deg = 120.0;        ///< [deg] peak yaw command
  double climb_rate = 1.0;       ///< [m/s] peak climb-rate command
  double start_altitude = 50.0;  ///< [m]
  /// [deg] peak of slow pitch and roll swings added to the multisine (at cruise_hz and 0.7 cruise_hz), so
  /// that the flight reaches a few m/s of air speed (rotor drag grows with it); 0: none
  double cruise_deg = 0.0;
  double cruise_hz = 0.05;      ///< [Hz] of the pitch swing
  double noise_gyro = 0.0;      ///< [rad/s]
  double noise_acc = 0.0;       ///< [m/s^2] on the specific force
  double noise_rpm = 0.0;       ///< [rpm] on the measured rotor speeds
  double noise_position = 0.0;  ///< [m]
  double noise_velocity = 0.0;  ///< [m/s]
  bool specific_force = true;   ///< log acc_B (else leave it for the fit to derive from velocity)
  /// When set, the same samples are also written there as an alight flight log (CSV with acc columns).
  std::string csv_path;
};

/// The known-answer flights' and the benchmark's sensor noise (docs/calibration.md): gyro 0.003 rad/s,
/// accelerometer 0.03 m/s^2, rotor speed 5 rpm, position 0.01 m, velocity 0.02 m/s.
inline ExcitationOptions NoisyExcitation(double duration) {
  ExcitationOptions o;
  o.duration = duration;
  o.noise_gyro = 0.003;
  o.noise_acc = 0.03;
  o.noise_rpm = 5.0;
  o.noise_position = 0.01;
  o.noise_velocity = 0.02;
  return o;
}

/// Flies `model` under its attitude loop from hover and logs every 1 ms step. Commands in the result
/// are at the time they were issued (as logs::ReadCsvLog returns an alight log). Throws std::runtime_error
/// when the flight ends early (a runaway state).
logs::FlightData SimulateExcitationFlight(std::shared_ptr<const vehicles::MulticopterModel> model,
                                          const ExcitationOptions& options);

}  // namespace alight::calibration
