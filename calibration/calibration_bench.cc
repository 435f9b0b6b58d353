// Calibration fit timing against Ceres's own evaluation cost.
#include "calibration/calibration_bench.h"

#include <chrono>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "calibration/excitation.h"
#include "calibration/fit.h"

namespace alight::calibration {
namespace {

// r = x - c: the least a residual can cost.
struct TrivialResidual {
  explicit TrivialResidual(double c) : c_(c) {}
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0] - c_;
    return true;
  }
  double c_;
};

constexpr int kDelaySamples = 15;  // [ms] at 1 kHz

}  // namespace

CalibrationBenchResult RunCalibrationBench(double log_seconds, bool rotor_drag) {
  vehicles::MulticopterParams truth;
  truth.name = "bench-truth";
  truth.inertia[2] = 5.4e-4;
  truth.drag_linear = {0.05, 0.05, 0.1};
  if (rotor_drag) {  // tests/calibration/test_fit_rotor_drag.cc's: hubs 1 cm up, k_D sum(w) / m = 0.11 1/s
    truth.rotor_drag = 3.0e-6;
    truth.hub_height = 0.01;
  }
  const auto model = std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(truth));
  ExcitationOptions o = NoisyExcitation(log_seconds);
  if (rotor_drag) o.cruise_deg = 12.0;  // slow swings to 5 m/s, so that rotor drag shows
  logs::FlightData log = SimulateExcitationFlight(model, o);
  // The logged command at t_k is the one the motors see 15 ms later: a known delay to find.
  for (size_t k = 0; k < log.command.size(); ++k)
    log.command[k] = k + kDelaySamples < log.command.size() ? log.command[k + kDelaySamples]
                                                            : Eigen::VectorXd::Constant(log.rotors, std::nan(""));

  vehicles::MulticopterParams start = truth;
  start.k_thrust *= 1.3;
  start.k_moment *= 0.65;
  start.inertia = truth.inertia.cwiseProduct(Eigen::Vector3d(0.7, 1.3, 0.75));
  start.motor_gain *= 0.6;
  start.drag_linear = {0.03, 0.07, 0.06};
  start.rotor_drag = 0.65 * truth.rotor_drag;
  start.hub_height = 1.35 * truth.hub_height;
  CalibrationConfig c = DefaultCalibrationConfig();
  for (int id : {kDragX, kDragY, kDragZ, kDelay}) c.parameters[id].fit = true;
  c.parameters[kRotorDrag].fit = c.parameters[kHubHeight].fit = rotor_drag;
  c.parameters[kDelay].initial = 0.005;
  c.parameters[kDelay].upper = 0.05;
  c.threads = 1;
  c.plots = false;

  CalibrationBenchResult r;
  r.log_seconds = log_seconds;
  r.samples = static_cast<long long>(log.size());
  r.rotor_drag = rotor_drag;
  const FitResult fit = Fit(log, start, c);
  r.free_parameters = static_cast<int>(fit.free.size());
  r.model_error = fit.model_error;
  r.usable = fit.usable;
  r.why = fit.why;
  r.fit_seconds = fit.total_seconds;
  r.solve_seconds = fit.solve_seconds;
  r.iterations = fit.iterations;
  r.residual_blocks = fit.residual_blocks;
  r.residual_evaluations = fit.residual_evaluations;
  r.jacobian_evaluations = fit.jacobian_evaluations;
  std::array<double, kParameterCount> truth_values{};
  truth_values[kKThrust] = truth.k_thrust;
  truth_values[kKMoment] = truth.k_moment;
  for (int a = 0; a < 3; ++a) truth_values[kInertiaX + a] = truth.inertia[a];
  for (int a = 0; a < 3; ++a) truth_values[kDragX + a] = truth.drag_linear[a];
  truth_values[kRotorDrag] = truth.rotor_drag;
  truth_values[kHubHeight] = truth.hub_height;
  truth_values[kMotorGain] = truth.motor_gain;
  truth_values[kDelay] = kDelaySamples * 1e-3;
  for (int id : fit.free)
    r.errors.emplace_back(ParameterNames()[id],
                          std::abs(fit.parameters[id].value - truth_values[id]) / truth_values[id]);

  // Baseline: as many trivial blocks, evaluated as often.
  ceres::Problem problem;
  double x = 1.0;
  for (long long b = 0; b < r.residual_blocks; ++b)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TrivialResidual, 1, 1>(new TrivialResidual(double(b % 7))),
                             nullptr, &x);
  std::vector<double> residuals, gradient;
  ceres::CRSMatrix jacobian;
  const auto t0 = std::chrono::steady_clock::now();
  for (long long e = 0; e < r.jacobian_evaluations; ++e)
    problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, &residuals, &gradient, &jacobian);
  for (long long e = 0; e < r.residual_evaluations; ++e)
    problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, &residuals, nullptr, nullptr);
  r.trivial_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.ratio = r.trivial_seconds > 0 ? r.solve_seconds / r.trivial_seconds : 0.0;
  return r;
}

}  // namespace alight::calibration
