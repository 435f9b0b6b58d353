// Physics benchmark: cases stepped on their own threads, each thread building its own worlds.
#include "engine/physics_bench.h"

#include <algorithm>
#include <barrier>
#include <chrono>
#include <memory>
#include <numbers>
#include <thread>

#include "engine/bullet_util.h"
#include "engine/episode.h"
#include "engine/observation.h"
#include "engine/world.h"

namespace alight::engine {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kChunk = 200;  // steps between clock reads

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// The baseline: one dynamic box, one central force, one fixed 1 ms step. [us per step]
double BareBulletStep(double seconds) {
  internal::BulletWorld bw(9.81);
  btBoxShape shape(btVector3(0.1, 0.1, 0.03));
  btRigidBody::btRigidBodyConstructionInfo info(0.5, nullptr, &shape, btVector3(3e-4, 3e-4, 6e-4));
  info.m_startWorldTransform.setIdentity();
  info.m_startWorldTransform.setOrigin(btVector3(0, 0, 10));
  btRigidBody body(info);
  body.setActivationState(DISABLE_DEACTIVATION);
  bw.world->addRigidBody(&body);
  long long steps = 0;
  const auto start = Clock::now();
  double elapsed = 0.0;
  do {
    for (int i = 0; i < kChunk; ++i) {
      body.applyCentralForce(btVector3(0, 0, btScalar(0.5 * 9.81)));
      bw.world->stepSimulation(btScalar(0.001), 0, btScalar(0.001));
    }
    steps += kChunk;
    elapsed = Seconds(Clock::now() - start);
  } while (elapsed < seconds);
  bw.world->removeRigidBody(&body);
  return elapsed / double(steps) * 1e6;
}

// Worlds of one thread: `uavs` UAVs over `worlds` worlds, on a grid 5 m apart, hovering.
std::vector<std::unique_ptr<World>> BuildWorlds(const std::shared_ptr<const vehicles::MulticopterModel>& model,
                                                int uavs, int worlds, int first_uav) {
  std::vector<std::unique_ptr<World>> out;
  for (int w = 0; w < worlds; ++w) out.push_back(std::make_unique<World>());
  for (int u = 0; u < uavs; ++u) {
    UavInitialState init;
    const int g = first_uav + u;
    init.p_W = Eigen::Vector3d(5.0 * (g % 8), 5.0 * (g / 8), 10.0);
    out[static_cast<size_t>(u) * worlds / uavs]->AddUav(model, init);
  }
  return out;
}

// Steps a case and returns its wall time per step of all its worlds [s]; threads build their own.
double TimeCase(const std::shared_ptr<const vehicles::MulticopterModel>& model, int uavs, int worlds, int threads,
                double seconds) {
  std::barrier sync(threads);
  std::vector<double> per_step(threads, 0.0);
  auto work = [&](int k) {
    const int u0 = uavs * k / threads, u1 = uavs * (k + 1) / threads;
    const int w0 = worlds * k / threads, w1 = worlds * (k + 1) / threads;
    auto mine = BuildWorlds(model, u1 - u0, w1 - w0, u0);
    for (int i = 0; i < 50; ++i)
      for (auto& w : mine) w->Step();
    sync.arrive_and_wait();
    long long steps = 0;
    const auto start = Clock::now();
    double elapsed = 0.0;
    do {
      for (int i = 0; i < kChunk; ++i)
        for (auto& w : mine) w->Step();
      steps += kChunk;
      elapsed = Seconds(Clock::now() - start);
    } while (elapsed < seconds);
    per_step[k] = elapsed / double(steps);
    sync.arrive_and_wait();
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work, k);
  work(0);
  for (auto& t : pool) t.join();
  // The slowest thread sets the pace of the whole case.
  return *std::max_element(per_step.begin(), per_step.end());
}

// The scenario case: [us] per UAV-step of a full episode, pilot calls included.
double ScenarioStep(const std::shared_ptr<const vehicles::MulticopterModel>& model, double seconds) {
  Scenario s;
  s.name = "bench_truck_turbulence";
  s.seed = 7;
  UavSpec u;
  u.vehicle = model->params.name;
  vehicles::MulticopterParams p = model->params;
  p.drag_linear = {0.1, 0.1, 0.15};
  u.model = std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(p));
  s.uavs.push_back(u);
  s.carrier.kind = CarrierSpec::Kind::kTruck;
  s.carrier.deck_size = {6.0, 2.4};
  s.carrier.truck.speed.speed = 5.0;
  s.wind.mean.speed = 5.0;
  s.wind.mean.direction_deg = 90.0;
  s.wind.turbulence.severity = TurbulenceSeverity::kModerate;
  s.wind.random_gusts.rate = 0.1;
  s.camera.fx = s.camera.fy = 395.0;
  s.camera.cx = 319.5;
  s.camera.cy = 239.5;
  s.camera.pixel_noise = 0.5;
  s.episode_spec.time_limit = 3600.0;  // the longest a task may run; a longer measurement starts again
  s.episode_spec.end_on_target_lost = false;
  auto ep = std::make_unique<Episode>(s);
  const double max_tilt = s.episode_spec.max_tilt_deg * std::numbers::pi / 180.0;
  const long long pilot_every = ep->pilot_every();  // 20 Hz
  long long steps = 0;
  auto step = [&] {
    if (ep->Done()) ep = std::make_unique<Episode>(s);  // past the hour: a new episode, never idle steps
    if (steps % pilot_every == 0) {
      const Observation o = ep->Observe(0);
      ep->SetAction(0, HoldAction(o, max_tilt, /*follow_carrier=*/true), o);
    }
    ep->StepPhysics();
    ++steps;
  };
  for (int i = 0; i < 500; ++i) step();
  const long long warm = steps;
  const auto start = Clock::now();
  double elapsed = 0.0;
  do {
    for (int i = 0; i < kChunk * 5; ++i) step();
    elapsed = Seconds(Clock::now() - start);
  } while (elapsed < seconds);
  return elapsed / double(steps - warm) * 1e6;
}

}  // namespace

std::string BulletPrecision() { return sizeof(btScalar) == sizeof(double) ? "double" : "float"; }

PhysicsBenchResult RunPhysicsBench(std::shared_ptr<const vehicles::MulticopterModel> model,
                                   const PhysicsBenchOptions& options) {
  PhysicsBenchResult r;
  r.precision = BulletPrecision();
  struct Shape {
    int uavs, worlds, threads;
  };
  std::vector<Shape> shapes;
  shapes.push_back({1, 1, 1});
  for (int n : {8, 64}) {
    shapes.push_back({n, 1, 1});
    shapes.push_back({n, n, 1});
    shapes.push_back({n, n, 2});
    shapes.push_back({n, 2, 2});
  }
  double bare = 1e30, scenario = 1e30;
  std::vector<double> best(shapes.size(), 1e30);
  // Interleave the baseline with the cases so that both see the same machine state.
  for (int rep = 0; rep < std::max(1, options.repeats); ++rep) {
    bare = std::min(bare, BareBulletStep(options.seconds_per_case));
    for (size_t i = 0; i < shapes.size(); ++i)
      best[i] = std::min(
          best[i], TimeCase(model, shapes[i].uavs, shapes[i].worlds, shapes[i].threads, options.seconds_per_case));
    scenario = std::min(scenario, ScenarioStep(model, options.seconds_per_case));
  }
  r.bare_us_per_step = bare;
  r.bare_steps_per_s = 1e6 / bare;
  for (size_t i = 0; i < shapes.size(); ++i) {
    PhysicsBenchCase c;
    c.uavs = shapes[i].uavs;
    c.worlds = shapes[i].worlds;
    c.threads = shapes[i].threads;
    c.uav_steps_per_s = double(c.uavs) / best[i];
    c.us_per_uav_step = best[i] / double(c.uavs) * 1e6;
    c.cost_ratio = c.us_per_uav_step / bare;
    r.cases.push_back(c);
  }
  r.scenario_us_per_uav_step = scenario;
  r.scenario_ratio_to_uav = scenario / r.cases.front().us_per_uav_step;
  for (auto& c : r.cases) {
    if (c.threads == 1) continue;
    for (const auto& one : r.cases)
      if (one.threads == 1 && one.uavs == c.uavs && one.worlds == c.worlds)
        c.thread_speedup = c.uav_steps_per_s / one.uav_steps_per_s;
    // One world per thread has no 1-thread twin: compare with all UAVs in one world on 1 thread.
    if (c.thread_speedup == 0.0)
      for (const auto& one : r.cases)
        if (one.threads == 1 && one.uavs == c.uavs && one.worlds == 1)
          c.thread_speedup = c.uav_steps_per_s / one.uav_steps_per_s;
  }
  return r;
}

}  // namespace alight::engine
