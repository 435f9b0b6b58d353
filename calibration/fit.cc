// The fit: builds the Ceres problem from the samples, solves it, and judges what came out.
#include "calibration/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>
#include <Eigen/Eigenvalues>

#include "calibration/ceres_log.h"
#include "calibration/cost_functors.h"
#include "calibration/fit_problem.h"
#include "calibration/fit_samples.h"
#include "calibration/fit_uncertainty.h"
#include "common/input_error.h"

namespace alight::calibration {
namespace {

using Clock = std::chrono::steady_clock;

// The solver's stopping rules (ceres::Solver::Options).
/// [1] stop when an iteration lowers the cost by less than this fraction of it
constexpr double kFunctionTolerance = 1e-10;
/// [1] stop when a step moves the scaled parameters by less than this fraction of their norm
constexpr double kParameterTolerance = 1e-10;
/// [1] stop when the largest component of the (projected) gradient falls below this, relative to its start
constexpr double kGradientTolerance = 1e-12;

// The judgement of the solution.
/// [1] the covariance takes J^T J as rank-deficient where its reciprocal condition number is below this
constexpr double kMinReciprocalConditionNumber = 1e-12;
/// [1] a free parameter is named as part of the weakest direction where |its component| of the (unit)
/// eigenvector exceeds this
constexpr double kWeakDirectionComponent = 0.3;
/// [1] the size a parameter's std is compared with is at least this fraction of its scale (for values near 0)
constexpr double kMinSizeOfScale = 0.1;
/// [1] a fitted value within this fraction of its scale of a bound has ended on it
constexpr double kOnBoundOfScale = 1e-9;
/// [1] |correlation| above which two free parameters are reported as strongly correlated
constexpr double kStrongCorrelation = 0.95;
/// [std] a fitted inertia that exceeds the sum of the other two by at most this many of its stds is put
/// back on the flat-body limit rather than rejected
constexpr double kFlatBodyTolerance = 3.0;
/// [1] mass and inertia are divisors of the residuals: bounded below by this fraction of their starting value
/// (whatever the config's lower bound), so that no functor divides by 0
constexpr double kMinDivisorOfInitial = 1e-3;
/// [m/s] RMS in-plane air speed below which a fitted rotor drag is warned about (it looks like body drag)
constexpr double kMinAirSpeedForRotorDrag = 2.0;
/// [1] |correlation| of rotor_drag with another free parameter above which, at low air speed, they are confounded
constexpr double kRotorDragConfound = 0.9;
/// [m/s] in-plane air speed above which a fit without rotor drag is warned about
constexpr double kFastWithoutRotorDrag = 3.0;

// Starting values: the config's `initial`, else the vehicle's.
std::array<double, kParameterCount> InitialValues(const vehicles::MulticopterParams& v, const CalibrationConfig& c) {
  std::array<double, kParameterCount> p{};
  p[kKThrust] = v.k_thrust;
  p[kKMoment] = v.k_moment;
  p[kMass] = v.mass;
  for (int a = 0; a < 3; ++a) p[kInertiaX + a] = v.inertia[a];
  for (int a = 0; a < 3; ++a) p[kDragX + a] = v.drag_linear[a];
  p[kRotorDrag] = v.rotor_drag;
  p[kHubHeight] = v.hub_height;
  p[kMotorGain] = v.motor_gain;
  p[kMotorGainDown] = v.motor_gain;
  p[kDelay] = 0.0;
  for (int a = 0; a < 3; ++a) p[kCommandA0 + a] = c.log.command.coefficients[a];
  for (int id = 0; id < kParameterCount; ++id)
    if (c.parameters[id].initial) p[id] = *c.parameters[id].initial;
  return p;
}

// The starting values, with a held motor_gain_down tied to motor_gain.
std::array<double, kParameterCount> TiedInitialValues(const vehicles::MulticopterParams& v, const CalibrationConfig& c,
                                                      bool tied) {
  std::array<double, kParameterCount> p = InitialValues(v, c);
  if (tied) p[kMotorGainDown] = p[kMotorGain];
  return p;
}

// The unit each block is measured in: its starting magnitude, or a natural size where that is 0.
std::array<double, kParameterCount> Scales(const std::array<double, kParameterCount>& p,
                                           const vehicles::MulticopterParams& v) {
  std::array<double, kParameterCount> s{};
  for (int id = 0; id < kParameterCount; ++id) s[id] = std::abs(p[id]);
  auto fallback = [&](int id, double value) {
    if (!(s[id] > 0.0)) s[id] = value;
  };
  for (int a = 0; a < 3; ++a) fallback(kDragX + a, 0.05 * p[kMass]);  // a 20 s velocity time constant
  // Rotor drag as much as that body drag at the hover speed; hubs a tenth of the arm above the centre.
  const double rotors = double(vehicles::RotorLayout(v).size());
  const double hover = std::sqrt(p[kMass] * vehicles::kGravity / (rotors * std::abs(p[kKThrust])));
  if (std::isfinite(hover) && hover > 0.0) fallback(kRotorDrag, 0.05 * p[kMass] / (rotors * hover));
  fallback(kHubHeight, 0.1 * v.arm_length);
  fallback(kDelay, 0.01);
  fallback(kCommandA0, 0.1 * v.rpm_max);
  fallback(kCommandA1, v.rpm_max);
  fallback(kCommandA2, 0.1 * v.rpm_max);
  fallback(kKMoment, 0.02 * p[kKThrust]);
  for (int id = 0; id < kParameterCount; ++id) fallback(id, 1.0);
  return s;
}

// The values in units of their scales: what the solver moves.
std::array<double, kParameterCount> Scaled(const std::array<double, kParameterCount>& p,
                                           const std::array<double, kParameterCount>& scale) {
  std::array<double, kParameterCount> x{};
  for (int id = 0; id < kParameterCount; ++id) x[id] = p[id] / scale[id];
  return x;
}

std::unique_ptr<ceres::LossFunction> MakeLoss(const RobustLoss& l) {
  switch (l.kind) {
    case RobustLoss::Kind::kHuber: return std::make_unique<ceres::HuberLoss>(l.scale);
    case RobustLoss::Kind::kCauchy: return std::make_unique<ceres::CauchyLoss>(l.scale);
    case RobustLoss::Kind::kNone: break;
  }
  return nullptr;
}

// A command window holds 2 (3-residual) groups a span where a one-step block holds one: its loss
// acts on the whole block's norm, so its scale grows by sqrt(groups) to leave clean windows alone.
RobustLoss WindowLoss(const RobustLoss& loss, const FitSamples& s) {
  RobustLoss window_loss_spec = loss;
  window_loss_spec.scale *= std::sqrt(2.0 * std::max(1, s.command_window_spans));
  return window_loss_spec;
}

// One loss object shared by all blocks (not owned by the problem).
ceres::Problem::Options ProblemOptions() {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return po;
}

}  // namespace

FitProblem::FitProblem(const logs::FlightData& d, const vehicles::MulticopterParams& v, const CalibrationConfig& c)
    : data(d),
      vehicle(v),
      config(c),
      specs(c.parameters),
      tied(!c.parameters[kMotorGainDown].fit),
      model(vehicles::Compile(v)),
      n(model.RotorCount()),
      initial(TiedInitialValues(v, c, tied)),
      scale(Scales(initial, v)),
      x(Scaled(initial, scale)),
      s(PrepareSamples(d, model, c, initial)),
      problem(ProblemOptions()),
      loss(MakeLoss(c.loss)),
      window_loss(MakeLoss(WindowLoss(c.loss, s))) {
  blocks.reserve(2 * s.index.size() + s.window_start.size());
}

ceres::Solver::Options SolverOptions(const CalibrationConfig& c) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = c.max_iterations;
  so.num_threads = c.threads;
  so.function_tolerance = kFunctionTolerance;
  so.parameter_tolerance = kParameterTolerance;
  so.gradient_tolerance = kGradientTolerance;
  so.logging_type = ceres::SILENT;
  std::string why;
  if (!so.IsValid(&why)) throw std::logic_error("ceres options: " + why);
  return so;
}

bool ScaledCovariance(ceres::Problem* problem, const std::vector<double*>& blocks, const std::vector<int>& ids,
                      const std::array<double, kParameterCount>& scale, const ceres::Solver::Summary& summary,
                      int threads, Eigen::MatrixXd* cov) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = kMinReciprocalConditionNumber;
  co.num_threads = threads;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (size_t a = 0; a < blocks.size(); ++a)
    for (size_t b = a; b < blocks.size(); ++b) pairs.emplace_back(blocks[a], blocks[b]);
  if (!covariance.Compute(pairs, problem)) return false;
  // Ceres's cost is half the sum of squares.
  const long long m = summary.num_residuals;
  const long long n_free = static_cast<long long>(blocks.size());
  const double chi2 = m > n_free ? 2.0 * summary.final_cost / double(m - n_free) : 1.0;
  const int f = static_cast<int>(n_free);
  cov->resize(f, f);
  for (int a = 0; a < f; ++a)
    for (int b = a; b < f; ++b) {
      double c = 0.0;
      covariance.GetCovarianceBlock(blocks[a], blocks[b], &c);
      (*cov)(a, b) = (*cov)(b, a) = c * chi2 * scale[ids[a]] * scale[ids[b]];
    }
  return true;
}

namespace {

// One specific-force and one angular-acceleration block per used sample (with measured rotor speeds).
void AddOneStepBlocks(FitProblem* p) {
  const FitSamples& s = p->s;
  const CalibrationConfig& c = p->config;
  const auto& scale = p->scale;
  auto& x = p->x;
  // Without rotor drag in the model its terms are zero (and k_D held at 0 multiplies them).
  const RotorDragTerms none;
  auto drag = [&](size_t j) -> const RotorDragTerms& { return s.rotor_drag.empty() ? none : s.rotor_drag[j]; };
  for (size_t j = 0; j < s.index.size(); ++j) {
    const int k = s.index[j];
    p->Add(Kind::kSpecificForce, k, static_cast<int>(j),
           SpecificForceResidual::Create(s.sum_rpm2[j], s.v_B[j], drag(j), s.f_meas[j], c.sigma_specific_force,
                                         {scale[kKThrust], scale[kMass], scale[kDragX], scale[kDragY], scale[kDragZ],
                                          scale[kRotorDrag], scale[kHubHeight]}),
           {&x[kKThrust], &x[kMass], &x[kDragX], &x[kDragY], &x[kDragZ], &x[kRotorDrag], &x[kHubHeight]});
    p->Add(Kind::kAngular, k, static_cast<int>(j),
           AngularAccelerationResidual::Create(s.m_F[j], s.m_M[j], drag(j), s.products[j], s.w_dot_meas[j],
                                               c.sigma_angular_acceleration,
                                               {scale[kKThrust], scale[kKMoment], scale[kInertiaX], scale[kInertiaY],
                                                scale[kInertiaZ], scale[kRotorDrag], scale[kHubHeight]}),
           {&x[kKThrust], &x[kKMoment], &x[kInertiaX], &x[kInertiaY], &x[kInertiaZ], &x[kRotorDrag], &x[kHubHeight]});
  }
}

// Each rotor's moment per unit k_F and per unit k_M per rpm^2, through the vehicle's equations.
void UnitRotorMoments(const vehicles::MulticopterModel& model, Eigen::Matrix<double, 3, Eigen::Dynamic>* a_F,
                      Eigen::Matrix<double, 3, Eigen::Dynamic>* a_M) {
  const int n = model.RotorCount();
  vehicles::RigidBodyModel<double> unit_f = vehicles::RigidBodyModel<double>::FromModel(model), unit_m = unit_f;
  unit_f.k_thrust = unit_m.k_moment = 1.0;
  unit_f.k_moment = unit_m.k_thrust = 0.0;
  a_F->resize(3, n);
  a_M->resize(3, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, i);
    a_F->col(i) = vehicles::RotorWrench<double>(unit_f, e).moment_B;
    a_M->col(i) = vehicles::RotorWrench<double>(unit_m, e).moment_B;
  }
}

// One block per command window (without measured rotor speeds): the rotor speeds predicted from the
// commands through the motor model drive the specific force and angular acceleration of its spans.
void AddCommandWindowBlocks(FitProblem* p) {
  const FitSamples& s = p->s;
  const CalibrationConfig& c = p->config;
  Eigen::Matrix<double, 3, Eigen::Dynamic> a_F, a_M;
  UnitRotorMoments(p->model, &a_F, &a_M);
  const int spans = s.command_window_spans, before = s.window_lead + s.command_warmup;
  for (size_t w = 0; w < s.command_window_start.size(); ++w) {
    const int start = s.command_window_start[w], first = s.command_window_first[w];
    std::vector<Eigen::VectorXd> u(p->data.command.begin() + (start - before),
                                   p->data.command.begin() + (start + 2 * s.half_span * spans));
    std::vector<CommandSpan> sp;
    for (int q = first; q < first + spans; ++q)
      sp.push_back({s.f_meas[q], s.w_dot_meas[q], s.v_B[q], s.products[q],
                    s.rotor_drag_per_sample.empty() ? std::vector<RotorDragTerms>{} : s.rotor_drag_per_sample[q]});
    std::vector<double*> params;
    for (int id = 0; id < kParameterCount; ++id)
      if (!(p->tied && id == kMotorGainDown)) params.push_back(&p->x[id]);
    if (p->tied)
      p->Add(Kind::kCommand, start, first,
             TiedCommandWindowResidual::Create(std::move(u), std::move(sp), a_F, a_M, s.window_lead, s.command_warmup,
                                               s.half_span, s.stats.dt, c.sigma_specific_force,
                                               c.sigma_angular_acceleration, p->scale),
             std::move(params));
    else
      p->Add(Kind::kCommand, start, first,
             CommandWindowResidual::Create(std::move(u), std::move(sp), a_F, a_M, s.window_lead, s.command_warmup,
                                           s.half_span, s.stats.dt, c.sigma_specific_force,
                                           c.sigma_angular_acceleration, p->scale),
             std::move(params));
  }
}

// One block per motor window: the motor model run on the logged commands against the measured speeds.
void AddMotorWindowBlocks(FitProblem* p) {
  const FitSamples& s = p->s;
  const auto& scale = p->scale;
  auto& x = p->x;
  const double dt = s.stats.dt, sigma = p->config.sigma_rpm;
  const std::array<double, 6> motor_scales = {scale[kMotorGain], scale[kMotorGainDown], scale[kDelay],
                                              scale[kCommandA0], scale[kCommandA1],     scale[kCommandA2]};
  for (int start : s.window_start) {
    std::vector<Eigen::VectorXd> u(p->data.command.begin() + (start - s.window_lead),
                                   p->data.command.begin() + (start + s.window_steps + 1));
    std::vector<Eigen::VectorXd> w(p->data.rpm.begin() + start, p->data.rpm.begin() + (start + s.window_steps + 1));
    if (p->tied)
      p->Add(Kind::kMotor, start, -1,
             TiedMotorWindowResidual::Create(std::move(u), std::move(w), s.window_lead, dt, sigma, motor_scales),
             {&x[kMotorGain], &x[kDelay], &x[kCommandA0], &x[kCommandA1], &x[kCommandA2]});
    else
      p->Add(Kind::kMotor, start, -1,
             MotorWindowResidual::Create(std::move(u), std::move(w), s.window_lead, dt, sigma, motor_scales),
             {&x[kMotorGain], &x[kMotorGainDown], &x[kDelay], &x[kCommandA0], &x[kCommandA1], &x[kCommandA2]});
  }
}

// The problem: the residual blocks of the log, and which families they make.
void AddResidualBlocks(FitProblem* p, FitResult* res) {
  if (p->s.commands_only) {
    AddCommandWindowBlocks(p);
    res->residual_families = {"command_windows"};
  } else {
    AddOneStepBlocks(p);
    res->residual_families = {"specific_force", "angular_acceleration"};
    if (!p->s.window_start.empty()) res->residual_families.push_back("rpm");
  }
  AddMotorWindowBlocks(p);
  res->residual_blocks = static_cast<long long>(p->blocks.size());
}

// Free, held and bounded blocks.
void ConfigureParameters(FitProblem* p, FitResult* res) {
  const auto& specs = p->specs;
  for (int id = 0; id < kParameterCount; ++id) {
    double* x = &p->x[id];
    res->parameters[id].initial = p->initial[id];
    if (!p->problem.HasParameterBlock(x)) {
      if (specs[id].fit)
        res->warnings.push_back(
            std::string(ParameterNames()[id]) + " is held: no residual of this log depends on it (" +
            (p->data.command.empty() ? "the log has no motor commands" : "no usable motor window") + ")");
      continue;
    }
    if (!specs[id].fit) {
      p->problem.SetParameterBlockConstant(x);
      continue;
    }
    std::optional<double> lower = specs[id].lower;
    if (id == kMass || (id >= kInertiaX && id <= kInertiaZ))  // divisors: never 0, so every functor stays finite
      lower = std::max(lower.value_or(0.0), kMinDivisorOfInitial * std::abs(p->initial[id]));
    if (lower) p->problem.SetParameterLowerBound(x, 0, *lower / p->scale[id]);
    if (specs[id].upper) p->problem.SetParameterUpperBound(x, 0, *specs[id].upper / p->scale[id]);
    res->free.push_back(id);
    p->free_blocks.push_back(x);
    res->parameters[id].fitted = true;
  }
  if (res->free.empty()) throw common::InputError("calibration config: parameters (none fitted) must fit at least one");
}

// Residuals before: each block's at the starting values, and their RMS.
std::vector<std::vector<double>> ResidualsBefore(const FitProblem& p, const FamilySigmas& sigma, FamilyRms* before) {
  std::vector<std::vector<double>> r_before(p.blocks.size());
  for (size_t b = 0; b < p.blocks.size(); ++b) {
    r_before[b] = Residuals(p.blocks[b]);
    Accumulate(p.blocks[b], r_before[b], sigma, before);
  }
  return r_before;
}

// Solve: Levenberg-Marquardt, dense normal Cholesky; the solver's counts and times into res.
ceres::Solver::Summary Solve(FitProblem* p, FitResult* res) {
  const ceres::Solver::Options so = SolverOptions(p->config);
  ceres::Solver::Summary summary;
  const auto t_solve = Clock::now();
  ceres::Solve(so, &p->problem, &summary);
  res->solve_seconds = std::chrono::duration<double>(Clock::now() - t_solve).count();
  res->iterations = static_cast<int>(summary.iterations.size()) - 1;
  res->residual_evaluations = summary.num_residual_evaluations;
  res->jacobian_evaluations = summary.num_jacobian_evaluations;
  res->termination = summary.BriefReport();
  return summary;
}

// The values the solve ended at, in SI units (a tied motor_gain_down follows motor_gain), into res.
std::array<double, kParameterCount> FittedValues(const FitProblem& p, FitResult* res) {
  std::array<double, kParameterCount> value{};
  for (int id = 0; id < kParameterCount; ++id) value[id] = p.x[id] * p.scale[id];
  if (p.tied) value[kMotorGainDown] = value[kMotorGain];
  for (int id = 0; id < kParameterCount; ++id) res->parameters[id].value = value[id];
  return value;
}

FitTrace Trace(const char* name, const char* unit) {
  FitTrace t;
  t.name = name;
  t.unit = unit;
  return t;
}

void Push(FitTrace* tr, double t, double logged, double predicted_before, double predicted_after) {
  tr->t.push_back(t);
  tr->logged.push_back(logged);
  tr->before.push_back(predicted_before);
  tr->after.push_back(predicted_after);
}

// The plots' signals: logged, and predicted with the starting (before) and the fitted (after) values, which
// are the logged value less the residual in its unit (plus for the motor windows, whose residual is
// predicted - measured).
struct Traces {
  FitTrace fz = Trace("specific_force_z", "m/s^2"), wx = Trace("angular_acceleration_x", "rad/s^2"),
           wy = Trace("angular_acceleration_y", "rad/s^2"), wz = Trace("angular_acceleration_z", "rad/s^2"),
           rpm = Trace("rpm_1", "rpm");

  void AddCommandWindow(const FitProblem& p, const Block& bl, const std::vector<double>& r_before,
                        const std::vector<double>& r, const FamilySigmas& sigma) {
    const FitSamples& s = p.s;
    for (int q = 0; q < s.command_window_spans; ++q) {
      const int slot = bl.slot + q;
      const double ts = p.data.t[s.index[slot]];
      auto push = [&](FitTrace& tr, double logged, int i) {
        Push(&tr, ts, logged, logged - r_before[6 * q + i] * sigma[Family(bl.kind, i)],
             logged - r[6 * q + i] * sigma[Family(bl.kind, i)]);
      };
      push(fz, s.f_meas[slot][2], 2);
      push(wx, s.w_dot_meas[slot][0], 3);
      push(wy, s.w_dot_meas[slot][1], 4);
      push(wz, s.w_dot_meas[slot][2], 5);
    }
  }
  void AddMotorWindow(const FitProblem& p, const Block& bl, const std::vector<double>& r_before,
                      const std::vector<double>& r) {
    const double sigma = p.config.sigma_rpm;
    for (int j = 0; j < p.s.window_steps; ++j) {
      const int k = bl.sample + j + 1;
      const double logged = p.data.rpm[k][0];
      Push(&rpm, p.data.t[k], logged, logged + r_before[j * p.n] * sigma, logged + r[j * p.n] * sigma);
    }
  }
  void AddOneStep(const FitProblem& p, const Block& bl, const std::vector<double>& r_before,
                  const std::vector<double>& r, const FamilySigmas& sigma) {
    const double t = p.data.t[bl.sample];
    const double sg = sigma[int(bl.kind)];
    auto push = [&](FitTrace& tr, double logged, double rb, double ra) {
      Push(&tr, t, logged, logged - rb * sg, logged - ra * sg);
    };
    if (bl.kind == Kind::kSpecificForce) {
      push(fz, p.s.f_meas[bl.slot][2], r_before[2], r[2]);
    } else {
      push(wx, p.s.w_dot_meas[bl.slot][0], r_before[0], r[0]);
      push(wy, p.s.w_dot_meas[bl.slot][1], r_before[1], r[1]);
      push(wz, p.s.w_dot_meas[bl.slot][2], r_before[2], r[2]);
    }
  }
};

// Residuals after, and the traces of the plots (the whole log).
void ReportResiduals(const FitProblem& p, const FamilySigmas& sigma, const std::vector<std::vector<double>>& r_before,
                     const FamilyRms& before, FitResult* res) {
  FamilyRms after;
  Traces traces;
  for (size_t b = 0; b < p.blocks.size(); ++b) {
    const Block& bl = p.blocks[b];
    const std::vector<double> r = Residuals(bl);
    Accumulate(bl, r, sigma, &after);
    if (bl.kind == Kind::kCommand)
      traces.AddCommandWindow(p, bl, r_before[b], r, sigma);
    else if (bl.kind == Kind::kMotor)
      traces.AddMotorWindow(p, bl, r_before[b], r);
    else
      traces.AddOneStep(p, bl, r_before[b], r, sigma);
  }
  res->traces = {traces.fz, traces.wx, traces.wy, traces.wz, traces.rpm};
  for (int k = 0; k < kFamilies; ++k)
    if (before[k].n > 0)
      res->residuals.push_back({kFamilyNames[k], kFamilyUnits[k], before[k].n, before[k].Rms(), after[k].Rms()});
}

// Names of the free parameters that the weakest direction of the normalised information matrix
// J^T J is made of: what the log cannot tell apart (or does not see at all).
std::string WeakDirection(ceres::Problem& problem, const std::vector<double*>& blocks, const std::vector<int>& ids) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  ceres::CRSMatrix J;
  problem.Evaluate(eo, nullptr, nullptr, nullptr, &J);
  const int p = J.num_cols;
  Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(p, p);
  for (int row = 0; row < J.num_rows; ++row)
    for (int a = J.rows[row]; a < J.rows[row + 1]; ++a)
      for (int b = J.rows[row]; b < J.rows[row + 1]; ++b) JtJ(J.cols[a], J.cols[b]) += J.values[a] * J.values[b];
  std::string names;
  for (int i = 0; i < p; ++i)
    if (!(JtJ(i, i) > 0.0)) names += std::string(names.empty() ? "" : ", ") + ParameterNames()[ids[i]];
  if (!names.empty()) return names + " (no residual depends on them)";
  const Eigen::VectorXd d = JtJ.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd C = d.asDiagonal() * JtJ * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
  const Eigen::VectorXd v = eig.eigenvectors().col(0);
  for (int i = 0; i < p; ++i)
    if (std::abs(v[i]) > kWeakDirectionComponent)
      names += std::string(names.empty() ? "" : ", ") + ParameterNames()[ids[i]];
  return names;
}

// Without measured speeds thrust is k_F c(u)^2: scaling every non-zero coefficient of the command
// map by s and k_F (and k_M) by 1/s^2 changes nothing, so fitting all of them with k_thrust is
// rank-deficient by construction. Say so before the covariance finds it numerically (the reason, or "").
std::string CommandMapConfounded(const FitProblem& p) {
  if (!p.s.commands_only) return "";
  bool any_map = false, whole_map = true;
  for (int id = kCommandA0; id <= kCommandA2; ++id) {
    any_map = any_map || p.specs[id].fit;
    if (p.initial[id] != 0.0 && !p.specs[id].fit) whole_map = false;
  }
  if (!(p.specs[kKThrust].fit && any_map && whole_map)) return "";
  return "k_thrust and the command map are confounded without measured rotor speeds (thrust is k_F (a0 + a1 u + "
         "a2 u^2)^2: scaling the map by s and k_thrust, k_moment by 1/s^2 changes nothing the log shows): hold "
         "one of them (parameters.k_thrust.fit: false, or parameters.command_a*.fit: false)";
}

// Covariance of the free parameters (in SI units, FitResult::free order), scaled by the reduced
// chi-square of the residuals; false where the Jacobian is rank-deficient.
bool ParameterCovariance(FitProblem* p, const ceres::Solver::Summary& summary, const std::vector<int>& free,
                         Eigen::MatrixXd* cov) {
  return ScaledCovariance(&p->problem, p->free_blocks, free, p->scale, summary, p->config.threads, cov);
}

// Each free parameter's std and correlations, whether the log excites it (std within max_relative_std
// of its size), and a warning where it ended on a bound; returns those not excited, for the message.
std::string JudgeParameters(const FitProblem& p, const Eigen::MatrixXd& cov, FitResult* res) {
  const int f = static_cast<int>(cov.rows());
  res->correlation = cov;
  std::string not_excited;
  for (int a = 0; a < f; ++a) {
    const int id = res->free[a];
    const double scale = p.scale[id];
    ParameterResult& pr = res->parameters[id];
    pr.std = std::sqrt(std::max(0.0, cov(a, a)));
    for (int b = 0; b < f; ++b) res->correlation(a, b) = cov(a, b) / std::sqrt(cov(a, a) * cov(b, b));
    const double size = std::max(std::abs(pr.value), kMinSizeOfScale * scale);
    pr.excited = pr.std <= p.config.max_relative_std * size;
    if (!pr.excited) {
      not_excited += std::string(not_excited.empty() ? "" : ", ") + ParameterNames()[id] + " (std " +
                     common::FormatValue(100.0 * pr.std / size) + " % of its value)";
    }
    const ParameterSpec& sp = p.specs[id];
    if ((sp.lower && std::abs(pr.value - *sp.lower) <= kOnBoundOfScale * scale) ||
        (sp.upper && std::abs(pr.value - *sp.upper) <= kOnBoundOfScale * scale))
      res->warnings.push_back(std::string(ParameterNames()[id]) + " ended on a bound (" +
                              common::FormatValue(pr.value) + "): the model or the bound may be wrong");
  }
  return not_excited;
}

void WarnCorrelations(FitResult* res) {
  const int f = static_cast<int>(res->free.size());
  for (int a = 0; a < f; ++a)
    for (int b = a + 1; b < f; ++b)
      if (std::abs(res->correlation(a, b)) > kStrongCorrelation)
        res->warnings.push_back(std::string(ParameterNames()[res->free[a]]) + " and " + ParameterNames()[res->free[b]] +
                                " are strongly correlated (" + common::FormatValue(res->correlation(a, b)) +
                                "): the log barely tells them apart");
}

// What the values rest on: the command map (without measured speeds) and a held mass.
void WarnAssumptions(const FitProblem& p, const std::array<double, kParameterCount>& value, FitResult* res) {
  if (p.s.commands_only) {
    std::string map = common::FormatValue(value[kCommandA0]) + ", " + common::FormatValue(value[kCommandA1]) + ", " +
                      common::FormatValue(value[kCommandA2]);
    res->warnings.push_back(
        "no measured rotor speeds: the speeds are predicted from the commands through the motor model and the command "
        "map [" +
        map +
        "] rpm, so k_thrust and k_moment are only as right as the map's scale (a map off by a factor s "
        "gives them off by 1/s^2)" +
        std::string(p.specs[kKThrust].fit ? "" : "; k_thrust is held, so the map's scale comes from it"));
  }
  if (!p.data.battery_v.empty())
    res->warnings.push_back(
        "battery voltage is logged but not modelled: thrust sag with voltage goes into k_thrust (a mean over the log) "
        "and the motor model; fit a stretch of steady voltage for the nominal value");
  if (!p.specs[kMass].fit)
    res->warnings.push_back("mass is held at " + common::FormatValue(value[kMass]) +
                            " kg: specific force alone fixes only k_thrust / mass, so k_thrust and inertia scale "
                            "with it");
}

// Whether the log flies fast enough to tell rotor drag from body drag, and whether a fast log is fitted
// without it (the H-force's moment then goes into the inertia).
void WarnRotorDrag(const FitProblem& p, FitResult* res) {
  const std::vector<double>& v = p.s.air_speed;
  if (v.empty() || p.data.v_W.empty()) return;
  double sum2 = 0.0, top = 0.0;
  for (double x : v) {
    sum2 += x * x;
    top = std::max(top, x);
  }
  const double rms = std::sqrt(sum2 / double(v.size()));
  const std::string speeds = "RMS " + common::FormatValue(std::round(100.0 * rms) / 100.0) + " m/s, at most " +
                             common::FormatValue(std::round(100.0 * top) / 100.0) + " m/s";
  const bool body_drag = p.specs[kDragX].fit || p.specs[kDragY].fit;
  // How far the log tells the rotor drag apart from what looks like it at low speed (the body drag,
  // and through the yaw damping of the hubs' w x r the yaw moment): the strongest correlation, k_D's std.
  double confound = 0.0;
  int with = -1;
  const int f = static_cast<int>(res->free.size());
  const int k = int(std::find(res->free.begin(), res->free.end(), kRotorDrag) - res->free.begin());
  if (k < f && res->correlation.rows() == f)
    for (int b = 0; b < f; ++b)
      if (b != k && res->free[b] != kHubHeight && std::abs(res->correlation(k, b)) > confound) {
        confound = std::abs(res->correlation(k, b));
        with = res->free[b];
      }
  const ParameterResult& rd = res->parameters[kRotorDrag];
  const bool weak = confound > kRotorDragConfound || rd.std > 0.5 * p.config.max_relative_std * std::abs(rd.value);
  if (p.specs[kRotorDrag].fit && rms < kMinAirSpeedForRotorDrag && weak)
    res->warnings.push_back(
        "rotor_drag: the log's in-plane air speed (" + speeds + ") is too low to separate the rotor drag" +
        std::string(body_drag ? " from the body drag (drag_x, drag_y)" : "") + " (below " +
        common::FormatValue(kMinAirSpeedForRotorDrag) + " m/s RMS; std " +
        common::FormatValue(std::round(1000.0 * rd.std / std::abs(rd.value)) / 10.0) + " %" +
        (with >= 0 ? std::string(", correlated ") + common::FormatValue(std::round(100.0 * confound) / 100.0) +
                         " with " + ParameterNames()[with]
                   : std::string()) +
        "): fly faster, or hold rotor_drag");
  if (!RotorDragInModel(p.config, p.initial) && top > kFastWithoutRotorDrag)
    res->warnings.push_back("the log flies at in-plane air speeds up to " +
                            common::FormatValue(std::round(10.0 * top) / 10.0) +
                            " m/s without rotor drag in the model: the H-force's moment at hubs above the centre of "
                            "mass would go into the inertia (fit rotor_drag and hub_height)");
}

// Beside Ceres' covariance: the robust one, and the halves of the log fitted apart.
void HonestUncertainty(FitProblem* p, FitResult* res) {
  res->robust_window = p->config.uncertainty_window;
  Eigen::MatrixXd robust;
  if (SandwichCovariance(*p, p->blocks, p->free_blocks, res->free, p->config.uncertainty_window, &robust))
    for (size_t a = 0; a < res->free.size(); ++a)
      res->parameters[res->free[a]].robust_std = std::sqrt(std::max(0.0, robust(a, a)));
  else
    res->warnings.push_back("the robust covariance could not be computed (singular information matrix)");
  if (p->config.compare_halves)
    CompareHalves(p, res);
  else
    res->halves = "not compared (uncertainty.compare_halves: false)";
}

// A flat body sits on the triangle inequality Izz = Ixx + Iyy: a fit that crosses it by less than
// its uncertainty is put back on it rather than rejected.
void KeepFlatBodyLimit(FitResult* res) {
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d& I = res->vehicle.inertia;
    const double others = I.sum() - I[a];
    const double excess = I[a] - others;
    const double std_a = res->parameters[kInertiaX + a].std;
    if (excess > 0.0 && excess <= kFlatBodyTolerance * std_a) {
      res->warnings.push_back(std::string(ParameterNames()[kInertiaX + a]) + " (" + common::FormatValue(I[a]) +
                              ") exceeded the sum of the other two by " + common::FormatValue(excess) + ", within " +
                              common::FormatValue(kFlatBodyTolerance) + " std: set to the flat-body limit " +
                              common::FormatValue(others));
      I[a] = others;
      res->parameters[kInertiaX + a].value = others;
    }
  }
}

// Judges the solution: usable when the solve is, the free parameters are told apart and excited, and
// the fitted vehicle is valid; else res->why says what is not.
void Judge(FitProblem* p, const ceres::Solver::Summary& summary, const std::array<double, kParameterCount>& value,
           FitResult* res) {
  if (!summary.IsSolutionUsable()) {
    res->why = "the solve is not usable: " + summary.message;
    return;
  }
  if (std::string why = CommandMapConfounded(*p); !why.empty()) {
    res->why = why;
    return;
  }
  Eigen::MatrixXd cov;
  if (!ParameterCovariance(p, summary, res->free, &cov)) {
    res->why = "the log does not excite " + WeakDirection(p->problem, p->free_blocks, res->free) +
               " (rank-deficient Jacobian): fly manoeuvres that move them, or hold them (parameters.NAME.fit: false)";
    return;
  }
  const std::string not_excited = JudgeParameters(*p, cov, res);
  WarnCorrelations(res);
  WarnAssumptions(*p, value, res);
  WarnRotorDrag(*p, res);
  HonestUncertainty(p, res);
  if (!not_excited.empty()) {
    res->why = "the log does not excite " + not_excited + " (limit " +
               common::FormatValue(100.0 * p->config.max_relative_std) +
               " %): fly manoeuvres that move them, or hold them (parameters.NAME.fit: false)";
    return;
  }
  KeepFlatBodyLimit(res);
  if (auto e = vehicles::Validate(res->vehicle)) {
    res->why = "the fitted vehicle is not valid: " + e->Message();
    return;
  }
  res->usable = true;
}

}  // namespace

double ParameterResult::StatedStd() const {
  double s = std::max(std, robust_std);
  if (halves_compared) s = std::max(s, 0.5 * std::abs(slow - fast));
  return s;
}

vehicles::MulticopterParams ApplyParameters(const vehicles::MulticopterParams& vehicle,
                                            const std::array<double, kParameterCount>& p) {
  vehicles::MulticopterParams v = vehicle;
  v.k_thrust = p[kKThrust];
  v.k_moment = p[kKMoment];
  v.mass = p[kMass];
  for (int a = 0; a < 3; ++a) v.inertia[a] = p[kInertiaX + a];
  for (int a = 0; a < 3; ++a) v.drag_linear[a] = p[kDragX + a];
  v.rotor_drag = p[kRotorDrag];
  v.hub_height = p[kHubHeight];
  v.motor_gain = p[kMotorGain];
  return v;
}

FitResult Fit(const logs::FlightData& data, const vehicles::MulticopterParams& vehicle,
              const CalibrationConfig& config) {
  const auto t_start = Clock::now();
  const CeresLogCapture ceres_log;  // what Ceres logs becomes one warning, not pages on stderr
  if (auto e = Validate(config)) throw common::InputError("calibration config: " + e->Message());
  data.CheckConsistent();
  FitProblem p(data, vehicle, config);
  FitResult res;
  res.samples = p.s.stats;
  AddResidualBlocks(&p, &res);
  ConfigureParameters(&p, &res);

  const FamilySigmas sigma = Sigmas(config);
  FamilyRms before;
  const std::vector<std::vector<double>> r_before = ResidualsBefore(p, sigma, &before);
  const ceres::Solver::Summary summary = Solve(&p, &res);
  const std::array<double, kParameterCount> value = FittedValues(p, &res);
  ReportResiduals(p, sigma, r_before, before, &res);

  res.vehicle = ApplyParameters(vehicle, value);
  res.thrust_to_weight =
      double(p.n) * value[kKThrust] * vehicle.rpm_max * vehicle.rpm_max / (value[kMass] * vehicles::kGravity);
  Judge(&p, summary, value, &res);
  if (std::string said = ceres_log.Summary(); !said.empty()) res.warnings.push_back(said);
  res.total_seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  return res;
}

}  // namespace alight::calibration
