// How sure the fit may be, beyond Ceres' covariance (which assumes the model is right and the
// residuals independent with the stated weights): a robust (sandwich) covariance over time windows, and
// the two halves of the log (slow against fast flight) fitted apart and compared.
#pragma once

#include <Eigen/Core>

#include "calibration/fit.h"
#include "calibration/fit_problem.h"

namespace alight::calibration {

/// The cluster-robust (sandwich) covariance of the free parameters at the current values, in SI units
/// (FitResult::free order):
///   cov = H^-1 B H^-1,  H = sum_b rho'_b J_b^T J_b,  B = sum_w g_w g_w^T,  g_w = sum_(b in w) rho'_b J_b^T r_b
/// over the residual blocks b (residuals r_b and Jacobian J_b in units of sigma, rho' the robust loss's
/// weight) and the time windows w of `window` seconds that they start in. Residuals correlated within
/// a window (model error that lasts) or of another size than stated widen it; for independent residuals
/// of the stated weights it is Ceres' covariance. `blocks` are the problem's (their params may point
/// anywhere: `column` maps each free block's address to its column). False where H is singular.
bool SandwichCovariance(const FitProblem& p, const std::vector<Block>& blocks, const std::vector<double*>& columns,
                        const std::vector<int>& ids, double window, Eigen::MatrixXd* cov);

/// Fits the slower and the faster half of the log's residual blocks apart (split at the median in-plane
/// air speed of the log, or at the middle of the log without velocity), starting from the full fit,
/// and compares each free parameter: halves further apart than config.model_error_sigmas of their
/// combined std (the larger of Ceres' and the sandwich's in each half) and than 2 % of the value are
/// flagged "model error suspected", with the residual family that shows it: the one whose RMS over
/// the fast half grows most at the slow half's values. Fills ParameterResult::slow.. and FitResult::halves,
/// model_error, model_error_family.
void CompareHalves(FitProblem* p, FitResult* res);

}  // namespace alight::calibration
