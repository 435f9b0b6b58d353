// The physics benchmark behind `alight bench physics`: UAV-steps per second against the bare
// Bullet step of one rigid body with one force, measured in the same run.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vehicles/multicopter.h"

namespace alight::engine {

struct PhysicsBenchOptions {
  double seconds_per_case = 0.4;  ///< [s] of stepping per measurement
  int repeats = 3;                ///< best of this many measurements
};

struct PhysicsBenchCase {
  int uavs = 1;    ///< UAVs in all
  int worlds = 1;  ///< worlds they are spread over (contiguous blocks per thread)
  int threads = 1;
  double uav_steps_per_s = 0.0;
  double us_per_uav_step = 0.0;  ///< [us] wall time per UAV-step
  double cost_ratio = 0.0;       ///< us_per_uav_step / the bare step's
  double thread_speedup = 0.0;   ///< throughput over the same case on 1 thread (2-thread cases)
};

struct PhysicsBenchResult {
  std::string precision;          ///< "double" or "float": the Bullet build linked
  double bare_us_per_step = 0.0;  ///< [us] one body, one force, stepSimulation(1 ms, 0)
  double bare_steps_per_s = 0.0;
  std::vector<PhysicsBenchCase> cases;
  /// A full scenario episode for one UAV: truck at 5 m/s, moderate Dryden turbulence with gusts,
  /// the oracle camera at 30 Hz and the rangefinder, a carrier-following pilot at 20 Hz.
  double scenario_us_per_uav_step = 0.0;
  double scenario_ratio_to_uav = 0.0;  ///< over cases[0] (one bare UAV in its world)
};

/// Runs the cases (1, 8, 64 UAVs; one world, one world per UAV on 1 and 2 threads, one world per
/// thread) with the vehicle hovering under its attitude loop.
PhysicsBenchResult RunPhysicsBench(std::shared_ptr<const vehicles::MulticopterModel> model,
                                   const PhysicsBenchOptions& options);

/// "double" or "float".
std::string BulletPrecision();

}  // namespace alight::engine
