// The fit's Ceres problem and what its steps share (fit.cc builds and solves it, fit_uncertainty.cc
// asks it how sure the fit is). Internal to calibration/.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Core>

#include "calibration/calibration_config.h"
#include "calibration/fit_samples.h"
#include "logs/flight_data.h"
#include "vehicles/multicopter.h"

namespace alight::calibration {

enum class Kind { kSpecificForce, kAngular, kMotor, kCommand };

// Residual families of the report: the kinds, with a command window's residuals split into its
// specific-force and angular-acceleration parts (6 a span: 3 and 3).
constexpr int kFamilies = 5;
inline int Family(Kind kind, size_t residual) {
  if (kind != Kind::kCommand) return int(kind);
  return residual % 6 < 3 ? 3 : 4;
}

inline constexpr const char* kFamilyNames[kFamilies] = {"specific_force", "angular_acceleration", "rpm",
                                                        "command_specific_force", "command_angular_acceleration"};
inline constexpr const char* kFamilyUnits[kFamilies] = {"m/s^2", "rad/s^2", "rpm", "m/s^2", "rad/s^2"};

/// [unit of the family] the stated standard deviation of each family's residuals.
using FamilySigmas = std::array<double, kFamilies>;

inline FamilySigmas Sigmas(const CalibrationConfig& c) {
  return {c.sigma_specific_force, c.sigma_angular_acceleration, c.sigma_rpm, c.sigma_specific_force,
          c.sigma_angular_acceleration};
}

struct Block {
  Kind kind;
  int sample;                 // log index (one-step) or window start
  int slot;                   // index into the FitSamples vectors (one-step), -1 for windows
  ceres::CostFunction* cost;  // owned by the problem
  std::vector<double*> params;
};

// What the steps of Fit share: the inputs, the starting values and scales, the samples, and the Ceres
// problem over the scaled values `x` (which it points into, so a FitProblem stays where it is built).
struct FitProblem {
  /// Starting values, scales and samples (PrepareSamples); no residual blocks yet.
  FitProblem(const logs::FlightData& d, const vehicles::MulticopterParams& v, const CalibrationConfig& c);
  FitProblem(const FitProblem&) = delete;
  FitProblem& operator=(const FitProblem&) = delete;

  void Add(Kind kind, int sample, int slot, ceres::CostFunction* cost, std::vector<double*> params) {
    problem.AddResidualBlock(cost, kind == Kind::kCommand ? window_loss.get() : loss.get(), params);
    blocks.push_back({kind, sample, slot, cost, std::move(params)});
  }

  const logs::FlightData& data;
  const vehicles::MulticopterParams& vehicle;
  const CalibrationConfig& config;
  const std::array<ParameterSpec, kParameterCount>& specs;
  const bool tied;  ///< motor_gain_down held: one motor gain for both directions
  const vehicles::MulticopterModel model;
  const int n;                                        ///< rotors
  const std::array<double, kParameterCount> initial;  ///< SI units
  const std::array<double, kParameterCount> scale;    ///< SI units
  std::array<double, kParameterCount> x;              ///< initial / scale, then what the solver made of it
  const FitSamples s;
  ceres::Problem problem;
  const std::unique_ptr<ceres::LossFunction> loss;
  const std::unique_ptr<ceres::LossFunction> window_loss;
  std::vector<Block> blocks;
  std::vector<double*> free_blocks;  ///< &x[id] of the fitted parameters, in FitResult::free order
};

/// Levenberg-Marquardt, dense normal Cholesky, the config's iterations and threads, silent.
ceres::Solver::Options SolverOptions(const CalibrationConfig& config);

/// Ceres' covariance (dense SVD) of the scalar `blocks` (ParameterIds `ids`), in SI units (times
/// scale[id]), scaled by the reduced chi-square of `summary`'s solve; false where J^T J is rank-deficient.
bool ScaledCovariance(ceres::Problem* problem, const std::vector<double*>& blocks, const std::vector<int>& ids,
                      const std::array<double, kParameterCount>& scale, const ceres::Solver::Summary& summary,
                      int threads, Eigen::MatrixXd* cov);

/// A block's residuals (in units of sigma) at the current values.
inline std::vector<double> Residuals(const Block& b) {
  std::vector<double> r(b.cost->num_residuals());
  b.cost->Evaluate(b.params.data(), r.data(), nullptr);
  return r;
}

struct Accumulator {
  double sum2 = 0.0;
  long long n = 0;
  void Add(const std::vector<double>& r, double sigma) {
    for (double x : r) sum2 += (x * sigma) * (x * sigma);
    n += static_cast<long long>(r.size());
  }
  double Rms() const { return n > 0 ? std::sqrt(sum2 / double(n)) : 0.0; }
};

/// The residuals' RMS per family, in its physical unit.
using FamilyRms = std::array<Accumulator, kFamilies>;

// Adds a block's residuals (in units of sigma) to the RMS of their families.
inline void Accumulate(const Block& b, const std::vector<double>& r, const FamilySigmas& sigma, FamilyRms* acc) {
  for (size_t i = 0; i < r.size(); ++i) {
    const int fam = Family(b.kind, i);
    (*acc)[fam].Add({r[i]}, sigma[fam]);
  }
}

}  // namespace alight::calibration
