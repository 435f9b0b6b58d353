// The robust covariance and the halves' comparison.
#include "calibration/fit_uncertainty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <Eigen/Eigenvalues>

#include "common/field_error.h"

namespace alight::calibration {
namespace {

/// [1] H is taken as singular where its smallest eigenvalue is below this fraction of its largest
constexpr double kMinEigenvalueRatio = 1e-14;
/// [1] halves closer than this fraction of a parameter's size are not flagged, however small their stds
constexpr double kMinModelErrorFraction = 0.02;
/// [1] the size a difference is compared with is at least this fraction of the parameter's scale
constexpr double kMinSizeOfScale = 0.1;

// A value to 4 significant digits, for the message.
std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// The robust loss's weight rho'(|r|^2) of a block (1 without a loss).
double LossWeight(const FitProblem& p, const Block& b, const std::vector<double>& r) {
  const ceres::LossFunction* loss = b.kind == Kind::kCommand ? p.window_loss.get() : p.loss.get();
  if (loss == nullptr) return 1.0;
  double s = 0.0;
  for (double x : r) s += x * x;
  double rho[3];
  loss->Evaluate(s, rho);
  return rho[1];
}

// The in-plane air speed [m/s] at a block (still air), or its time without velocity: what splits the log.
double SplitKey(const FitProblem& p, const Block& b, bool by_speed) {
  if (!by_speed) return p.data.t[b.sample];
  if (b.kind == Kind::kCommand) {
    double sum = 0.0;
    for (int q = 0; q < p.s.command_window_spans; ++q) sum += p.s.air_speed[b.slot + q];
    return sum / double(p.s.command_window_spans);
  }
  if (b.slot >= 0) return p.s.air_speed[b.slot];
  const Eigen::Vector3d v_B = p.data.q_WB[b.sample].toRotationMatrix().transpose() * p.data.v_W[b.sample];
  return v_B.head<2>().norm();
}

// One half: its own copy of the values, the blocks that point into it, its solve and uncertainty.
struct Half {
  std::array<double, kParameterCount> x{};
  std::vector<Block> blocks;
  bool ok = false;
  std::string why;
  Eigen::VectorXd value, std;  // SI, FitResult::free order
};

// Each family's RMS over `h`'s blocks at the values `x` (the half's own, or the other half's).
FamilyRms RmsAt(const Half& h, std::array<double, kParameterCount>& x, const FamilySigmas& sigma) {
  FamilyRms rms;
  for (const Block& b : h.blocks) {
    Block at = b;
    for (double*& ptr : at.params) ptr = &x[ptr - h.x.data()];
    Accumulate(at, Residuals(at), sigma, &rms);
  }
  return rms;
}

void FitHalf(FitProblem* p, const FitResult& res, Half* h) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  h->x = p->x;
  for (Block& b : h->blocks) {
    for (double*& ptr : b.params) ptr = &h->x[ptr - p->x.data()];
    problem.AddResidualBlock(b.cost, b.kind == Kind::kCommand ? p->window_loss.get() : p->loss.get(), b.params);
  }
  std::vector<double*> free_blocks;
  for (int id = 0; id < kParameterCount; ++id) {
    double* x = &h->x[id];
    if (!problem.HasParameterBlock(x)) continue;
    const bool is_free = std::find(res.free.begin(), res.free.end(), id) != res.free.end();
    if (!is_free) {
      problem.SetParameterBlockConstant(x);
      continue;
    }
    problem.SetParameterLowerBound(x, 0, p->problem.GetParameterLowerBound(&p->x[id], 0));
    problem.SetParameterUpperBound(x, 0, p->problem.GetParameterUpperBound(&p->x[id], 0));
  }
  for (int id : res.free) {
    if (!problem.HasParameterBlock(&h->x[id])) {
      h->why = std::string("no residual of the half depends on ") + ParameterNames()[id];
      return;
    }
    free_blocks.push_back(&h->x[id]);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(p->config), &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    h->why = "its solve is not usable: " + summary.message;
    return;
  }
  Eigen::MatrixXd cov, robust;
  if (!ScaledCovariance(&problem, free_blocks, res.free, p->scale, summary, p->config.threads, &cov) ||
      !SandwichCovariance(*p, h->blocks, free_blocks, res.free, p->config.uncertainty_window, &robust)) {
    h->why = "it does not excite every free parameter (rank-deficient Jacobian)";
    return;
  }
  const int f = static_cast<int>(res.free.size());
  h->value.resize(f);
  h->std.resize(f);
  for (int a = 0; a < f; ++a) {
    h->value[a] = h->x[res.free[a]] * p->scale[res.free[a]];
    h->std[a] = std::sqrt(std::max({0.0, cov(a, a), robust(a, a)}));
  }
  h->ok = true;
}

}  // namespace

bool SandwichCovariance(const FitProblem& p, const std::vector<Block>& blocks, const std::vector<double*>& columns,
                        const std::vector<int>& ids, double window, Eigen::MatrixXd* cov) {
  const int f = static_cast<int>(columns.size());
  std::map<const double*, int> column;
  for (int a = 0; a < f; ++a) column[columns[a]] = a;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(f, f);
  std::map<long long, Eigen::VectorXd> score;  // per time window
  const double t0 = p.data.t.front();
  std::vector<double> r, jac;
  for (const Block& b : blocks) {
    const int m = b.cost->num_residuals();
    const int nb = static_cast<int>(b.params.size());
    r.assign(m, 0.0);
    jac.assign(static_cast<size_t>(m) * nb, 0.0);
    std::vector<double*> jp(nb);
    for (int k = 0; k < nb; ++k) jp[k] = jac.data() + static_cast<size_t>(k) * m;  // scalar blocks: m x 1 each
    if (!b.cost->Evaluate(b.params.data(), r.data(), jp.data())) return false;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, f);
    for (int k = 0; k < nb; ++k) {
      const auto it = column.find(b.params[k]);
      if (it == column.end()) continue;
      for (int i = 0; i < m; ++i) J(i, it->second) += jp[k][i];
    }
    const double w = LossWeight(p, b, r);
    const Eigen::Map<const Eigen::VectorXd> rv(r.data(), m);
    H.noalias() += w * J.transpose() * J;
    const long long cluster = static_cast<long long>(std::floor((p.data.t[b.sample] - t0) / window));
    auto [it, fresh] = score.try_emplace(cluster, Eigen::VectorXd::Zero(f));
    it->second.noalias() += w * J.transpose() * rv;
  }
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(f, f);
  for (const auto& [cluster, g] : score) B.noalias() += g * g.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  const Eigen::VectorXd lambda = eig.eigenvalues();
  if (!(lambda.minCoeff() > kMinEigenvalueRatio * lambda.maxCoeff())) return false;
  const Eigen::MatrixXd H_inv =
      eig.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  const Eigen::MatrixXd c = H_inv * B * H_inv;
  cov->resize(f, f);
  for (int a = 0; a < f; ++a)
    for (int b = 0; b < f; ++b) (*cov)(a, b) = c(a, b) * p.scale[ids[a]] * p.scale[ids[b]];
  return true;
}

void CompareHalves(FitProblem* p, FitResult* res) {
  const bool by_speed = !p->data.v_W.empty();
  std::vector<double> keys;
  keys.reserve(p->blocks.size());
  for (const Block& b : p->blocks) keys.push_back(SplitKey(*p, b, by_speed));
  std::vector<double> sorted = keys;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  Half slow, fast;
  const FamilySigmas sigma = Sigmas(p->config);
  for (size_t b = 0; b < p->blocks.size(); ++b) (keys[b] < median ? slow : fast).blocks.push_back(p->blocks[b]);
  const std::string at = common::FormatValue(std::round(100.0 * median) / 100.0);
  res->halves = by_speed ? "in-plane air speed below " + at + " m/s (slow half) against above (fast half)"
                         : "before t = " + at + " s (first half) against after (second half), the log has no velocity";
  FitHalf(p, *res, &slow);
  FitHalf(p, *res, &fast);
  if (!slow.ok || !fast.ok) {
    res->halves += ": not compared, the " + std::string(slow.ok ? "fast" : "slow") +
                   " half alone could not be fitted (" + (slow.ok ? fast.why : slow.why) + ")";
    return;
  }
  for (size_t a = 0; a < res->free.size(); ++a) {
    const int id = res->free[a];
    ParameterResult& pr = res->parameters[id];
    pr.halves_compared = true;
    pr.slow = slow.value[a];
    pr.slow_std = slow.std[a];
    pr.fast = fast.value[a];
    pr.fast_std = fast.std[a];
    const double diff = std::abs(pr.slow - pr.fast);
    const double combined = std::hypot(pr.slow_std, pr.fast_std);
    const double size = std::max(std::abs(pr.value), kMinSizeOfScale * p->scale[id]);
    pr.model_error = diff > p->config.model_error_sigmas * combined && diff > kMinModelErrorFraction * size;
    if (pr.model_error) res->model_error.push_back(ParameterNames()[id]);
  }
  if (res->model_error.empty()) return;
  // The family that shows it: the one whose RMS over the fast half grows most at the slow half's values.
  const FamilyRms own = RmsAt(fast, fast.x, sigma), cross = RmsAt(fast, slow.x, sigma);
  double worst = 0.0;
  for (int k = 0; k < kFamilies; ++k) {
    if (own[k].n == 0 || !(own[k].Rms() > 0.0)) continue;
    const double ratio = cross[k].Rms() / own[k].Rms();
    if (ratio > worst) {
      worst = ratio;
      res->model_error_family = kFamilyNames[k];
    }
  }
  std::string list;
  for (size_t a = 0; a < res->free.size(); ++a) {
    const int id = res->free[a];
    const ParameterResult& pr = res->parameters[id];
    if (!pr.model_error) continue;
    const double size = std::max(std::abs(pr.value), kMinSizeOfScale * p->scale[id]);
    list += std::string(list.empty() ? "" : "; ") + ParameterNames()[id] + " " + Short(pr.slow) + " against " +
            Short(pr.fast) + " " + ParameterUnits()[id] + " (" +
            common::FormatValue(std::round(1000.0 * std::abs(pr.slow - pr.fast) / size) / 10.0) + " % apart, " +
            common::FormatValue(std::round(10.0 * std::abs(pr.slow - pr.fast) / std::hypot(pr.slow_std, pr.fast_std)) /
                                10.0) +
            " std)";
  }
  std::string family;
  if (!res->model_error_family.empty())
    family = "; the " + res->model_error_family + " residuals show it: their RMS over the " +
             (by_speed ? "fast" : "second") + " half grows " + common::FormatValue(std::round(100.0 * worst) / 100.0) +
             "x at the " + (by_speed ? "slow" : "first") + " half's values";
  res->warnings.push_back("model error suspected: the halves of the log (" + res->halves + ") disagree beyond their " +
                          "uncertainty: " + list + family +
                          (by_speed ? " (a speed-dependent effect the model lacks, e.g. rotor drag at the hubs: fit "
                                      "rotor_drag and hub_height)"
                                    : " (the vehicle or the model changes over the log)"));
}

}  // namespace alight::calibration
