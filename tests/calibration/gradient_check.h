// A ceres::GradientChecker probe for the cost-functor tests. Include it before catch.hpp and
// #undef CHECK after it: glog (through Ceres) defines CHECK too.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ceres/gradient_checker.h>

namespace alight_test {

/// Probes `cost` (taken over) at `x`, one scalar block each; true when Ceres' numeric Jacobians agree
/// with the Jets to 1e-6. `initial_step`: Ridders' first relative step (Ceres' default 1 % is too
/// coarse for motor windows of a few tens of steps).
inline bool GradientCheck(ceres::CostFunction* cost, std::vector<double> x, double initial_step, std::string* why) {
  std::unique_ptr<ceres::CostFunction> owned(cost);
  const std::vector<const ceres::Manifold*>* manifolds = nullptr;
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = initial_step;
  ceres::GradientChecker checker(cost, manifolds, numeric);
  std::vector<const double*> blocks;
  for (double& v : x) blocks.push_back(&v);
  ceres::GradientChecker::ProbeResults results;
  const bool ok = checker.Probe(blocks.data(), 1e-6, &results);
  *why = results.error_log;
  return ok;
}

}  // namespace alight_test
