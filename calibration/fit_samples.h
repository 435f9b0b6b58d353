// What the fit's residuals are made from: the samples of a log that are usable (in flight, not
// saturated, finite), with the measured specific force and angular acceleration, and the motor windows.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "calibration/calibration_config.h"
#include "calibration/fit.h"
#include "calibration/rotor_drag_terms.h"
#include "logs/flight_data.h"
#include "vehicles/multicopter.h"

namespace alight::calibration {

/// One-step residual inputs per span (samples k-h .. k+h, spans side by side), and motor windows.
struct FitSamples {
  int half_span = 1;                        ///< [samples] h
  std::vector<int> index;                   ///< span centres k, indices into the log
  std::vector<Eigen::Vector3d> f_meas;      ///< [m/s^2] specific force in B, span mean
  std::vector<Eigen::Vector3d> w_dot_meas;  ///< [rad/s^2] angular acceleration in B, span mean
  std::vector<Eigen::Vector3d> v_B;         ///< [m/s] velocity in B, span mean (zero when the log has none)
  std::vector<double> sum_rpm2;             ///< [rpm^2] span mean of sum_i w_i^2
  std::vector<Eigen::Vector3d> m_F;         ///< [N m per N/rpm^2] span mean rotor moment per unit k_F
  std::vector<Eigen::Vector3d> m_M;         ///< [N m per N m/rpm^2] span mean rotor moment per unit k_M
  std::vector<Eigen::Vector3d> products;    ///< [rad^2/s^2] span means of q r, p r, p q
  /// Rotor drag (only when it is in the model, RotorDragInModel): with measured speeds the span means
  /// of the terms at the measured speeds (one a span); commands only, per span the terms per unit
  /// speed of each sample and rotor (CommandSpan::rotor_drag). Empty otherwise.
  std::vector<RotorDragTerms> rotor_drag;
  std::vector<std::vector<RotorDragTerms>> rotor_drag_per_sample;
  std::vector<double> air_speed;  ///< [m/s] span mean of |v_B| in the rotor plane (0 without velocity)
  int window_steps = 0;           ///< [samples] per motor window
  int window_lead = 0;            ///< [samples] of command history before a window
  std::vector<int> window_start;  ///< sample index where each motor window starts
  // Logs without measured rotor speeds (commands only): the one-step vectors above hold the spans of
  // the command windows (sum_rpm2, m_F, m_M stay empty), and each window is one residual block.
  bool commands_only = false;
  int command_window_spans = 0;           ///< spans per command window
  int command_warmup = 0;                 ///< [samples] motor-model run-in before each command window
  std::vector<int> command_window_start;  ///< sample index of each command window's first span start
  std::vector<int> command_window_first;  ///< index into `index` of each window's first span
  SampleStats stats;
};

/// Selects and derives the samples; `initial` are the starting parameter values (for the landed test
/// and the command map). Throws common::InputError naming data.source when the log lacks what the
/// fit needs or is too short.
FitSamples PrepareSamples(const logs::FlightData& data, const vehicles::MulticopterModel& model,
                          const CalibrationConfig& config, const std::array<double, kParameterCount>& initial);

/// Whether the fit's model has rotor drag: fitted, or held at a non-zero value.
inline bool RotorDragInModel(const CalibrationConfig& c, const std::array<double, kParameterCount>& initial) {
  return c.parameters[kRotorDrag].fit || initial[kRotorDrag] != 0.0;
}

/// The commanded rotor speed [rpm] of a raw command u through the map a0 + a1 u + a2 u^2.
inline double MapCommand(const std::array<double, kParameterCount>& p, double u) {
  return p[kCommandA0] + p[kCommandA1] * u + p[kCommandA2] * u * u;
}

}  // namespace alight::calibration
