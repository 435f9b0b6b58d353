// The fit: builds the Ceres problem from the samples, solves it, and judges what came out.
#include "calibration/fit.h"

#include <chrono>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>
#include <Eigen/Eigenvalues>

#include "calibration/cost_functors.h"
#include "calibration/fit_samples.h"
#include "common/input_error.h"

namespace alight::calibration {
namespace {

using Clock = std::chrono::steady_clock;

enum class Kind { kSpecificForce, kAngular, kMotor, kCommand };

// Residual families of the report: the kinds, with a command window's residuals split into its
// specific-force and angular-acceleration parts (6 a span: 3 and 3).
constexpr int kFamilies = 5;
int Family(Kind kind, size_t residual) {
  if (kind != Kind::kCommand) return int(kind);
  return residual % 6 < 3 ? 3 : 4;
}

struct Block {
  Kind kind;
  int sample;  // log index (one-step) or window start
  int slot;    // index into the FitSamples vectors (one-step), -1 for windows
  ceres::CostFunction* cost;  // owned by the problem
  std::vector<double*> params;
};

// Starting values: the config's `initial`, else the vehicle's.
std::array<double, kParameterCount> InitialValues(const vehicles::MulticopterParams& v, const CalibrationConfig& c) {
  std::array<double, kParameterCount> p{};
  p[kKThrust] = v.k_thrust;
  p[kKMoment] = v.k_moment;
  p[kMass] = v.mass;
  for (int a = 0; a < 3; ++a) p[kInertiaX + a] = v.inertia[a];
  for (int a = 0; a < 3; ++a) p[kDragX + a] = v.drag_linear[a];
  p[kMotorGain] = v.motor_gain;
  p[kMotorGainDown] = v.motor_gain;
  p[kDelay] = 0.0;
  for (int a = 0; a < 3; ++a) p[kCommandA0 + a] = c.log.command.coefficients[a];
  for (int id = 0; id < kParameterCount; ++id)
    if (c.parameters[id].initial) p[id] = *c.parameters[id].initial;
  return p;
}

// The unit each block is measured in: its starting magnitude, or a natural size where that is 0.
std::array<double, kParameterCount> Scales(const std::array<double, kParameterCount>& p, const vehicles::MulticopterParams& v) {
  std::array<double, kParameterCount> s{};
  for (int id = 0; id < kParameterCount; ++id) s[id] = std::abs(p[id]);
  auto fallback = [&](int id, double value) {
    if (!(s[id] > 0.0)) s[id] = value;
  };
  for (int a = 0; a < 3; ++a) fallback(kDragX + a, 0.05 * p[kMass]);  // a 20 s velocity time constant
  fallback(kDelay, 0.01);
  fallback(kCommandA0, 0.1 * v.rpm_max);
  fallback(kCommandA1, v.rpm_max);
  fallback(kCommandA2, 0.1 * v.rpm_max);
  fallback(kKMoment, 0.02 * p[kKThrust]);
  for (int id = 0; id < kParameterCount; ++id) fallback(id, 1.0);
  return s;
}

std::unique_ptr<ceres::LossFunction> MakeLoss(const RobustLoss& l) {
  switch (l.kind) {
    case RobustLoss::Kind::kHuber: return std::make_unique<ceres::HuberLoss>(l.scale);
    case RobustLoss::Kind::kCauchy: return std::make_unique<ceres::CauchyLoss>(l.scale);
    case RobustLoss::Kind::kNone: break;
  }
  return nullptr;
}

std::vector<double> Residuals(const Block& b) {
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
    if (std::abs(v[i]) > 0.3) names += std::string(names.empty() ? "" : ", ") + ParameterNames()[ids[i]];
  return names;
}

}  // namespace

vehicles::MulticopterParams ApplyParameters(const vehicles::MulticopterParams& vehicle,
                                            const std::array<double, kParameterCount>& p) {
  vehicles::MulticopterParams v = vehicle;
  v.k_thrust = p[kKThrust];
  v.k_moment = p[kKMoment];
  v.mass = p[kMass];
  for (int a = 0; a < 3; ++a) v.inertia[a] = p[kInertiaX + a];
  for (int a = 0; a < 3; ++a) v.drag_linear[a] = p[kDragX + a];
  v.motor_gain = p[kMotorGain];
  return v;
}

FitResult Fit(const logs::FlightData& data, const vehicles::MulticopterParams& vehicle, const CalibrationConfig& config) {
  const auto t_start = Clock::now();
  if (auto e = Validate(config)) throw common::InputError("calibration config: " + e->Message());
  data.CheckConsistent();
  const vehicles::MulticopterModel model = vehicles::Compile(vehicle);
  const auto& specs = config.parameters;
  const bool tied = !specs[kMotorGainDown].fit;

  FitResult res;
  std::array<double, kParameterCount> initial = InitialValues(vehicle, config);
  if (tied) initial[kMotorGainDown] = initial[kMotorGain];
  const std::array<double, kParameterCount> scale = Scales(initial, vehicle);
  std::array<double, kParameterCount> x{};
  for (int id = 0; id < kParameterCount; ++id) x[id] = initial[id] / scale[id];

  const FitSamples s = PrepareSamples(data, model, config, initial);
  res.samples = s.stats;

  const int n = model.RotorCount();

  // The problem. One loss object shared by all blocks (not owned by the problem).
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(config.loss);
  // A command window holds 2 (3-residual) groups a span where a one-step block holds one: its loss
  // acts on the whole block's norm, so its scale grows by sqrt(groups) to leave clean windows alone.
  RobustLoss window_loss_spec = config.loss;
  window_loss_spec.scale *= std::sqrt(2.0 * std::max(1, s.command_window_spans));
  const std::unique_ptr<ceres::LossFunction> window_loss = MakeLoss(window_loss_spec);
  std::vector<Block> blocks;
  blocks.reserve(2 * s.index.size() + s.window_start.size());
  auto add = [&](Kind kind, int sample, int slot, ceres::CostFunction* cost, std::vector<double*> params) {
    problem.AddResidualBlock(cost, kind == Kind::kCommand ? window_loss.get() : loss.get(), params);
    blocks.push_back({kind, sample, slot, cost, std::move(params)});
  };
  for (size_t j = 0; j < (s.commands_only ? 0 : s.index.size()); ++j) {
    const int k = s.index[j];
    add(Kind::kSpecificForce, k, static_cast<int>(j),
        SpecificForceResidual::Create(s.sum_rpm2[j], s.v_B[j], s.f_meas[j], config.sigma_specific_force,
                                      {scale[kKThrust], scale[kMass], scale[kDragX], scale[kDragY], scale[kDragZ]}),
        {&x[kKThrust], &x[kMass], &x[kDragX], &x[kDragY], &x[kDragZ]});
    add(Kind::kAngular, k, static_cast<int>(j),
        AngularAccelerationResidual::Create(s.m_F[j], s.m_M[j], s.products[j], s.w_dot_meas[j],
                                            config.sigma_angular_acceleration, {scale[kKThrust], scale[kKMoment], scale[kInertiaX], scale[kInertiaY], scale[kInertiaZ]}),
        {&x[kKThrust], &x[kKMoment], &x[kInertiaX], &x[kInertiaY], &x[kInertiaZ]});
  }
  if (s.commands_only) {
    // Each rotor's moment per unit k_F and per unit k_M per rpm^2, through the vehicle's equations.
    vehicles::RigidBodyModel<double> unit_f = vehicles::RigidBodyModel<double>::FromModel(model), unit_m = unit_f;
    unit_f.k_thrust = unit_m.k_moment = 1.0;
    unit_f.k_moment = unit_m.k_thrust = 0.0;
    Eigen::Matrix<double, 3, Eigen::Dynamic> a_F(3, n), a_M(3, n);
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, i);
      a_F.col(i) = vehicles::RotorWrench<double>(unit_f, e).moment_B;
      a_M.col(i) = vehicles::RotorWrench<double>(unit_m, e).moment_B;
    }
    const int spans = s.command_window_spans, before = s.window_lead + s.command_warmup;
    for (size_t w = 0; w < s.command_window_start.size(); ++w) {
      const int start = s.command_window_start[w], first = s.command_window_first[w];
      std::vector<Eigen::VectorXd> u(data.command.begin() + (start - before),
                                     data.command.begin() + (start + 2 * s.half_span * spans));
      std::vector<CommandSpan> sp;
      for (int q = first; q < first + spans; ++q) sp.push_back({s.f_meas[q], s.w_dot_meas[q], s.v_B[q], s.products[q]});
      std::vector<double*> params;
      for (int id = 0; id < kParameterCount; ++id)
        if (!(tied && id == kMotorGainDown)) params.push_back(&x[id]);
      if (tied)
        add(Kind::kCommand, start, first,
            TiedCommandWindowResidual::Create(std::move(u), std::move(sp), a_F, a_M, s.window_lead, s.command_warmup, s.half_span,
                                              res.samples.dt, config.sigma_specific_force, config.sigma_angular_acceleration, scale),
            std::move(params));
      else
        add(Kind::kCommand, start, first,
            CommandWindowResidual::Create(std::move(u), std::move(sp), a_F, a_M, s.window_lead, s.command_warmup, s.half_span,
                                          res.samples.dt, config.sigma_specific_force, config.sigma_angular_acceleration, scale),
            std::move(params));
    }
    res.residual_families = {"command_windows"};
  } else {
    res.residual_families = {"specific_force", "angular_acceleration"};
    if (!s.window_start.empty()) res.residual_families.push_back("rpm");
  }
  const std::array<double, 6> motor_scales = {scale[kMotorGain], scale[kMotorGainDown], scale[kDelay],
                                              scale[kCommandA0], scale[kCommandA1], scale[kCommandA2]};
  for (int start : s.window_start) {
    std::vector<Eigen::VectorXd> u(data.command.begin() + (start - s.window_lead),
                                   data.command.begin() + (start + s.window_steps + 1));
    std::vector<Eigen::VectorXd> w(data.rpm.begin() + start, data.rpm.begin() + (start + s.window_steps + 1));
    if (tied)
      add(Kind::kMotor, start, -1,
          TiedMotorWindowResidual::Create(std::move(u), std::move(w), s.window_lead, res.samples.dt, config.sigma_rpm, motor_scales),
          {&x[kMotorGain], &x[kDelay], &x[kCommandA0], &x[kCommandA1], &x[kCommandA2]});
    else
      add(Kind::kMotor, start, -1,
          MotorWindowResidual::Create(std::move(u), std::move(w), s.window_lead, res.samples.dt, config.sigma_rpm, motor_scales),
          {&x[kMotorGain], &x[kMotorGainDown], &x[kDelay], &x[kCommandA0], &x[kCommandA1], &x[kCommandA2]});
  }
  res.residual_blocks = static_cast<long long>(blocks.size());

  // Free, held and bounded blocks.
  std::vector<double*> free_blocks;
  for (int id = 0; id < kParameterCount; ++id) {
    res.parameters[id].initial = initial[id];
    if (!problem.HasParameterBlock(&x[id])) {
      if (specs[id].fit)
        res.warnings.push_back(std::string(ParameterNames()[id]) + " is held: no residual of this log depends on it (" +
                               (data.command.empty() ? "the log has no motor commands" : "no usable motor window") + ")");
      continue;
    }
    if (!specs[id].fit) {
      problem.SetParameterBlockConstant(&x[id]);
      continue;
    }
    if (specs[id].lower) problem.SetParameterLowerBound(&x[id], 0, *specs[id].lower / scale[id]);
    if (specs[id].upper) problem.SetParameterUpperBound(&x[id], 0, *specs[id].upper / scale[id]);
    res.free.push_back(id);
    free_blocks.push_back(&x[id]);
    res.parameters[id].fitted = true;
  }
  if (res.free.empty()) throw common::InputError("calibration config: parameters (none fitted) must fit at least one");

  // Residuals before.
  const double sigma[kFamilies] = {config.sigma_specific_force, config.sigma_angular_acceleration, config.sigma_rpm,
                                   config.sigma_specific_force, config.sigma_angular_acceleration};
  auto accumulate = [&](Accumulator* acc, const Block& b, const std::vector<double>& r) {
    for (size_t i = 0; i < r.size(); ++i) {
      const int fam = Family(b.kind, i);
      acc[fam].Add({r[i]}, sigma[fam]);
    }
  };
  Accumulator before[kFamilies];
  std::vector<std::vector<double>> r_before(blocks.size());
  for (size_t b = 0; b < blocks.size(); ++b) {
    r_before[b] = Residuals(blocks[b]);
    accumulate(before, blocks[b], r_before[b]);
  }

  // Solve.
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = config.max_iterations;
  so.num_threads = config.threads;
  so.function_tolerance = 1e-10;
  so.parameter_tolerance = 1e-10;
  so.gradient_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  std::string why;
  if (!so.IsValid(&why)) throw std::logic_error("ceres options: " + why);
  ceres::Solver::Summary summary;
  const auto t_solve = Clock::now();
  ceres::Solve(so, &problem, &summary);
  res.solve_seconds = std::chrono::duration<double>(Clock::now() - t_solve).count();
  res.iterations = static_cast<int>(summary.iterations.size()) - 1;
  res.residual_evaluations = summary.num_residual_evaluations;
  res.jacobian_evaluations = summary.num_jacobian_evaluations;
  res.termination = summary.BriefReport();

  std::array<double, kParameterCount> value{};
  for (int id = 0; id < kParameterCount; ++id) value[id] = x[id] * scale[id];
  if (tied) value[kMotorGainDown] = value[kMotorGain];
  for (int id = 0; id < kParameterCount; ++id) res.parameters[id].value = value[id];

  // Residuals after, and the traces of the plots (the first 5 s of used samples, decimated).
  Accumulator after[kFamilies];
  const double t_trace0 = data.t[s.index.front()];
  const double t_trace1 = t_trace0 + 5.0;
  auto trace = [](const char* name, const char* unit) {
    FitTrace t;
    t.name = name;
    t.unit = unit;
    return t;
  };
  FitTrace tr_fz = trace("specific_force_z", "m/s^2"), tr_wx = trace("angular_acceleration_x", "rad/s^2"),
           tr_wy = trace("angular_acceleration_y", "rad/s^2"), tr_wz = trace("angular_acceleration_z", "rad/s^2"),
           tr_rpm = trace("rpm_1", "rpm");
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Block& bl = blocks[b];
    const std::vector<double> r = Residuals(bl);
    const int kind = int(bl.kind);
    accumulate(after, bl, r);
    const double t = data.t[bl.sample];
    if (t > t_trace1) continue;
    if (bl.kind == Kind::kCommand) {
      for (int q = 0; q < s.command_window_spans; ++q) {
        const int slot = bl.slot + q;
        const double ts = data.t[s.index[slot]];
        auto push = [&](FitTrace& tr, double logged, int i) {
          tr.t.push_back(ts);
          tr.logged.push_back(logged);
          tr.before.push_back(logged - r_before[b][6 * q + i] * sigma[Family(bl.kind, i)]);
          tr.after.push_back(logged - r[6 * q + i] * sigma[Family(bl.kind, i)]);
        };
        push(tr_fz, s.f_meas[slot][2], 2);
        push(tr_wx, s.w_dot_meas[slot][0], 3);
        push(tr_wy, s.w_dot_meas[slot][1], 4);
        push(tr_wz, s.w_dot_meas[slot][2], 5);
      }
      continue;
    }
    if (bl.kind == Kind::kMotor) {
      for (int j = 0; j < s.window_steps; ++j) {
        const int k = bl.sample + j + 1;
        const double logged = data.rpm[k][0];
        tr_rpm.t.push_back(data.t[k]);
        tr_rpm.logged.push_back(logged);
        tr_rpm.before.push_back(logged + r_before[b][j * n] * config.sigma_rpm);
        tr_rpm.after.push_back(logged + r[j * n] * config.sigma_rpm);
      }
      continue;
    }
      auto push = [&](FitTrace& tr, double logged, double rb, double ra, double sg) {
      tr.t.push_back(t);
      tr.logged.push_back(logged);
      tr.before.push_back(logged - rb * sg);
      tr.after.push_back(logged - ra * sg);
    };
    const double sg = sigma[kind];
    if (bl.kind == Kind::kSpecificForce) {
      push(tr_fz, s.f_meas[bl.slot][2], r_before[b][2], r[2], sg);
    } else {
      push(tr_wx, s.w_dot_meas[bl.slot][0], r_before[b][0], r[0], sg);
      push(tr_wy, s.w_dot_meas[bl.slot][1], r_before[b][1], r[1], sg);
      push(tr_wz, s.w_dot_meas[bl.slot][2], r_before[b][2], r[2], sg);
    }
  }
  res.traces = {tr_fz, tr_wx, tr_wy, tr_wz, tr_rpm};
  const char* names[kFamilies] = {"specific_force", "angular_acceleration", "rpm", "command_specific_force",
                                  "command_angular_acceleration"};
  const char* units[kFamilies] = {"m/s^2", "rad/s^2", "rpm", "m/s^2", "rad/s^2"};
  for (int k = 0; k < kFamilies; ++k)
    if (before[k].n > 0) res.residuals.push_back({names[k], units[k], before[k].n, before[k].Rms(), after[k].Rms()});

  res.vehicle = ApplyParameters(vehicle, value);
  res.thrust_to_weight = double(n) * value[kKThrust] * vehicle.rpm_max * vehicle.rpm_max / (value[kMass] * vehicles::kGravity);
  auto finish = [&]() {
    res.total_seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
    return res;
  };
  if (!summary.IsSolutionUsable()) {
    res.why = "the solve is not usable: " + summary.message;
    return finish();
  }

  // Without measured speeds thrust is k_F c(u)^2: scaling every non-zero coefficient of the command
  // map by s and k_F (and k_M) by 1/s^2 changes nothing, so fitting all of them with k_thrust is
  // rank-deficient by construction. Say so before the covariance finds it numerically.
  if (s.commands_only) {
    bool any_map = false, whole_map = true;
    for (int id = kCommandA0; id <= kCommandA2; ++id) {
      any_map = any_map || specs[id].fit;
      if (initial[id] != 0.0 && !specs[id].fit) whole_map = false;
    }
    if (specs[kKThrust].fit && any_map && whole_map) {
      res.why = "k_thrust and the command map are confounded without measured rotor speeds (thrust is k_F (a0 + a1 u + "
                "a2 u^2)^2: scaling the map by s and k_thrust, k_moment by 1/s^2 changes nothing the log shows): hold "
                "one of them (parameters.k_thrust.fit: false, or parameters.command_a*.fit: false)";
      return finish();
    }
  }

  // Covariance of the free parameters, scaled by the reduced chi-square of the residuals.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = 1e-12;
  co.num_threads = config.threads;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (size_t a = 0; a < free_blocks.size(); ++a)
    for (size_t b = a; b < free_blocks.size(); ++b) pairs.emplace_back(free_blocks[a], free_blocks[b]);
  if (!covariance.Compute(pairs, &problem)) {
    res.why = "the log does not excite " + WeakDirection(problem, free_blocks, res.free) +
              " (rank-deficient Jacobian): fly manoeuvres that move them, or hold them (parameters.NAME.fit: false)";
    return finish();
  }
  const long long m = summary.num_residuals;
  const long long p = static_cast<long long>(free_blocks.size());
  const double chi2 = m > p ? 2.0 * summary.final_cost / double(m - p) : 1.0;
  const int f = static_cast<int>(p);
  Eigen::MatrixXd cov(f, f);
  for (int a = 0; a < f; ++a)
    for (int b = a; b < f; ++b) {
      double c = 0.0;
      covariance.GetCovarianceBlock(free_blocks[a], free_blocks[b], &c);
      cov(a, b) = cov(b, a) = c * chi2 * scale[res.free[a]] * scale[res.free[b]];
    }
  res.correlation = cov;
  std::string not_excited;
  for (int a = 0; a < f; ++a) {
    const int id = res.free[a];
    ParameterResult& pr = res.parameters[id];
    pr.std = std::sqrt(std::max(0.0, cov(a, a)));
    for (int b = 0; b < f; ++b) res.correlation(a, b) = cov(a, b) / std::sqrt(cov(a, a) * cov(b, b));
    const double size = std::max(std::abs(pr.value), 0.1 * scale[id]);
    pr.excited = pr.std <= config.max_relative_std * size;
    if (!pr.excited) {
      not_excited += std::string(not_excited.empty() ? "" : ", ") + ParameterNames()[id] + " (std " +
                     common::FormatValue(100.0 * pr.std / size) + " % of its value)";
    }
    const ParameterSpec& sp = specs[id];
    if ((sp.lower && std::abs(pr.value - *sp.lower) <= 1e-9 * scale[id]) ||
        (sp.upper && std::abs(pr.value - *sp.upper) <= 1e-9 * scale[id]))
      res.warnings.push_back(std::string(ParameterNames()[id]) + " ended on a bound (" + common::FormatValue(pr.value) +
                             "): the model or the bound may be wrong");
  }
  for (int a = 0; a < f; ++a)
    for (int b = a + 1; b < f; ++b)
      if (std::abs(res.correlation(a, b)) > 0.95)
        res.warnings.push_back(std::string(ParameterNames()[res.free[a]]) + " and " + ParameterNames()[res.free[b]] +
                               " are strongly correlated (" + common::FormatValue(res.correlation(a, b)) +
                               "): the log barely tells them apart");
  if (s.commands_only) {
    std::string map = common::FormatValue(value[kCommandA0]) + ", " + common::FormatValue(value[kCommandA1]) + ", " +
                      common::FormatValue(value[kCommandA2]);
    res.warnings.push_back(
        "no measured rotor speeds: the speeds are predicted from the commands through the motor model and the command "
        "map [" + map + "] rpm, so k_thrust and k_moment are only as right as the map's scale (a map off by a factor s "
        "gives them off by 1/s^2)" +
        std::string(specs[kKThrust].fit ? "" : "; k_thrust is held, so the map's scale comes from it"));
  }
  if (!specs[kMass].fit)
    res.warnings.push_back("mass is held at " + common::FormatValue(value[kMass]) +
                           " kg: specific force alone fixes only k_thrust / mass, so k_thrust and inertia scale with it");
  if (!not_excited.empty()) {
    res.why = "the log does not excite " + not_excited + " (limit " + common::FormatValue(100.0 * config.max_relative_std) +
              " %): fly manoeuvres that move them, or hold them (parameters.NAME.fit: false)";
    return finish();
  }
  // A flat body sits on the triangle inequality Izz = Ixx + Iyy: a fit that crosses it by less than
  // its uncertainty is put back on it rather than rejected.
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d& I = res.vehicle.inertia;
    const double others = I.sum() - I[a];
    const double excess = I[a] - others;
    const double std_a = res.parameters[kInertiaX + a].std;
    if (excess > 0.0 && excess <= 3.0 * std_a) {
      res.warnings.push_back(std::string(ParameterNames()[kInertiaX + a]) + " (" + common::FormatValue(I[a]) +
                             ") exceeded the sum of the other two by " + common::FormatValue(excess) +
                             ", within 3 std: set to the flat-body limit " + common::FormatValue(others));
      I[a] = others;
      res.parameters[kInertiaX + a].value = others;
    }
  }
  if (auto e = vehicles::Validate(res.vehicle)) {
    res.why = "the fitted vehicle is not valid: " + e->Message();
    return finish();
  }
  res.usable = true;
  return finish();
}

}  // namespace alight::calibration
