// The calibration benchmark: a 60 s, 1 kHz excitation log made in-process, fitted with 12 free
// parameters (rotor drag included) on one thread, beside Ceres evaluating a trivial functor as often as the fit did.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace alight::calibration {

struct CalibrationBenchResult {
  double log_seconds = 0.0;  ///< [s] of flight
  bool rotor_drag = false;   ///< the truth has rotor drag, and rotor_drag and hub_height are fitted
  long long samples = 0;     ///< log rows
  int free_parameters = 0;
  bool usable = false;
  std::string why;             ///< when not usable
  double fit_seconds = 0.0;    ///< [s] Fit(), all of it (samples, problem, solve, covariance)
  double solve_seconds = 0.0;  ///< [s] ceres::Solve alone
  int iterations = 0;
  long long residual_blocks = 0;
  long long residual_evaluations = 0;
  long long jacobian_evaluations = 0;
  double trivial_seconds = 0.0;                        ///< [s] the same evaluations of as many trivial residual blocks
  double ratio = 0.0;                                  ///< solve_seconds / trivial_seconds
  std::vector<std::pair<std::string, double>> errors;  ///< relative error of each free parameter
  std::vector<std::string> model_error;                ///< parameters the halves' comparison flagged
};

/// Simulates the log (paper quad with drag and a 15 ms command delay; with `rotor_drag` also rotor drag
/// at hubs 1 cm up and slow swings to 5 m/s), perturbs the start by up to 40 %, fits k_thrust, k_moment,
/// inertia (3), motor_gain, drag (3) and delay (10 parameters; 12 with rotor_drag and hub_height), then
/// times the baseline.
CalibrationBenchResult RunCalibrationBench(double log_seconds = 60.0, bool rotor_drag = true);

}  // namespace alight::calibration
