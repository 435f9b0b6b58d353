// Episodes: touchdown on fixed and moving decks, the ends of an episode, logs, determinism.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "common/seeds.h"
#include "engine/episode.h"
#include "engine/frame_source.h"
#include "guidance/pilot_loop.h"
#include "vehicles/carrier_motion.h"

using namespace alight;
using engine::EndReason;

namespace {

std::shared_ptr<const vehicles::MulticopterModel> Quad() {
  vehicles::MulticopterParams p;
  p.drag_linear = {0.1, 0.1, 0.15};
  return std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(p));
}

engine::Scenario Base() {
  engine::Scenario s;
  s.name = "test";
  s.seed = 3;
  engine::UavSpec u;
  u.vehicle = "paper-quad";
  u.model = Quad();
  u.position = {0.5, -0.3, 6.0};
  s.uavs.push_back(u);
  s.camera.fx = s.camera.fy = 395.0;
  s.camera.cx = 319.5;
  s.camera.cy = 239.5;
  s.carrier.deck_thickness = 0.02;  // a pad mat on the ground, as scenario files default it
  // The shipped nested layout: a marker stays whole in the image down to touchdown.
  s.carrier.pad.markers = {engine::MarkerSpec{10, 0.8}, engine::MarkerSpec{20, 0.08}};
  s.episode_spec.descent_rate = 1.0;
  s.episode_spec.time_limit = 30.0;
  return s;
}

// Flies to the pad from the truth with carrier feed-forward and descends: a stand-in for a good pilot.
class TrackPilot : public guidance::Pilot {
 public:
  engine::PilotAction Act(const engine::Observation& o) override {
    const Eigen::Vector2d a = 1.5 * (o.pad_W - o.p_W).head<2>() + 2.0 * (o.pad_v_W - o.v_W).head<2>();
    const double c = std::cos(o.euler[2]), s = std::sin(o.euler[2]);
    const double tilt = 20.0 * M_PI / 180.0;
    engine::PilotAction act;
    act.pitch = std::clamp(std::atan((c * a.x() + s * a.y()) / 9.81) / tilt, -1.0, 1.0);
    act.roll = std::clamp(-std::atan((-s * a.x() + c * a.y()) / 9.81) / tilt, -1.0, 1.0);
    return act;
  }
  std::string Name() const override { return "track"; }
};

}  // namespace

TEST_CASE("a tracking pilot touches down on a fixed pad - touchdown is recorded", "[engine][episode]") {
  engine::Scenario s = Base();
  engine::Episode ep(s);
  TrackPilot pilot;
  guidance::RunEpisode(&ep, {&pilot}, nullptr);
  const auto& o = ep.outcome(0);
  INFO("ended " << engine::EndReasonName(o.reason) << " at " << o.t_end);
  REQUIRE(o.reason == EndReason::kTouchdown);
  CHECK(o.touched_down);
  CHECK(o.touchdown.distance < 0.2);
  CHECK(o.touchdown.vertical_speed == Approx(1.0).margin(0.1));  // the constant descent rate
  CHECK(o.touchdown.horizontal_speed < 0.3);
  CHECK(o.touchdown.tilt_deg < 5.0);
  CHECK(o.touchdown.success);
  CHECK(o.t_end == Approx(6.3).margin(0.4));  // 5.97 m at the 0.95 m/s the climb loop holds against drag
  CHECK(o.pilot_steps > 100);
  CHECK(o.total_reward > 0.9 * o.pilot_steps);  // the pad stays near the image centre
}

TEST_CASE("touchdown on a moving truck is measured relative to its deck", "[engine][episode]") {
  engine::Scenario s = Base();
  s.carrier.kind = engine::CarrierSpec::Kind::kTruck;
  s.carrier.deck_size = {6.0, 2.4};
  s.carrier.pad.size = 1.5;
  s.carrier.truck.speed.speed = 5.0;
  s.carrier.truck.path.heading_deg = 30.0;
  engine::Episode ep(s);
  TrackPilot pilot;
  guidance::RunEpisode(&ep, {&pilot}, nullptr);
  const auto& o = ep.outcome(0);
  REQUIRE(o.reason == EndReason::kTouchdown);
  // Ground speed 5 m/s, but relative to the deck the UAV comes down slowly and near the pad. The
  // pilot has no integral term: drag at 5 m/s airspeed (0.5 N on 0.5 kg) over its kp of 1.5 leaves
  // it 0.67 m behind the pad along the deck's forward axis, and not sideways.
  CHECK(o.touchdown.horizontal_speed < 0.5);
  CHECK(o.touchdown.offset.x() == Approx(-1.0 / 1.5).margin(0.1));
  CHECK(std::abs(o.touchdown.offset.y()) < 0.1);
  CHECK(ep.CarrierNow().p_W.head<2>().norm() == Approx(5.0 * o.t_end).margin(0.05));
}

TEST_CASE("an episode ends when the pad leaves the field of view", "[engine][episode]") {
  engine::Scenario s = Base();
  s.carrier.kind = engine::CarrierSpec::Kind::kPad;
  s.carrier.pad_motion.velocity = {3.0, 0.0};  // the paper's moving target, run away from
  engine::Episode ep(s);
  guidance::HoldPilot hold(s.episode_spec.max_tilt_deg);  // holds its point: the pad leaves the view
  guidance::RunEpisode(&ep, {&hold}, nullptr);
  const auto& o = ep.outcome(0);
  CHECK(o.reason == EndReason::kTargetLost);
  CHECK(o.target_ever_lost);
  // At 6 m with a 78 deg lens the half-width on the ground is 6 tan 39 deg = 4.9 m (rows: 3.6 m).
  CHECK(o.t_end > 1.0);
  CHECK(o.t_end < 2.5);
}

TEST_CASE("time limit and ground contact end episodes", "[engine][episode]") {
  engine::Scenario s = Base();
  s.episode_spec.time_limit = 2.0;
  {
    engine::Episode ep(s);
    guidance::HoldPilot hold(20.0);
    guidance::RunEpisode(&ep, {&hold}, nullptr);
    CHECK(ep.outcome(0).reason == EndReason::kTimeLimit);
    CHECK(ep.outcome(0).t_end == Approx(2.0));
  }
  s.uavs[0].position = {4.0, 0.0, 3.0};  // beside the 2 m deck: descending straight down misses it
  s.episode_spec.time_limit = 30.0;
  s.episode_spec.end_on_target_lost = false;
  engine::Episode ep(s);
  struct Down : guidance::Pilot {
    engine::PilotAction Act(const engine::Observation&) override { return {}; }
    std::string Name() const override { return "down"; }
  } down;
  guidance::RunEpisode(&ep, {&down}, nullptr);
  CHECK(ep.outcome(0).reason == EndReason::kGroundContact);
  CHECK_FALSE(ep.outcome(0).touched_down);
}

TEST_CASE("beside a boat the rangefinder reads the waves and a descent ends in the sea, not at z = 0",
          "[engine][episode]") {
  engine::Scenario s = Base();
  s.carrier.kind = engine::CarrierSpec::Kind::kBoat;
  s.carrier.deck_size = {8.0, 6.0};
  s.carrier.deck_thickness = 0.2;
  s.carrier.boat.speed = 0.0;
  s.carrier.boat.sea.significant_wave_height = 4.0;
  s.carrier.boat.sea.peak_period = 10.0;
  s.uavs[0].position = {12.0, 0.0, 1.5};  // 8 m off the deck's edge, 1.5 m above the deck top
  s.sensors.rangefinder.noise_std = 0.0;
  s.episode_spec.end_on_target_lost = false;
  s.episode_spec.descent_rate = 1.0;
  // The same sea the episode draws (the carrier's seed stream).
  const auto boat =
      vehicles::MakeBoatMotion(s.carrier.boat, common::StreamSeed(s.seed, s.episode, common::Stream::kCarrier));
  const vehicles::SeaSurface& sea = *boat->sea();

  engine::Episode ep(s);
  const engine::UavSnapshot start = ep.Snapshot(0);
  const double eta0 = sea.Height(start.p_W.head<2>(), 0.0);
  INFO("sea at the start " << eta0 << " m, UAV at " << start.p_W.z() << " m");
  REQUIRE(std::abs(eta0) > 0.2);  // far enough from z = 0 to tell the sea from a flat plane
  CHECK(ep.Observe(0).h == Approx(start.p_W.z() - eta0).margin(1e-9));

  struct Down : guidance::Pilot {
    engine::PilotAction Act(const engine::Observation&) override { return {}; }
    std::string Name() const override { return "down"; }
  } down;
  guidance::RunEpisode(&ep, {&down}, nullptr);
  const engine::UavOutcome& o = ep.outcome(0);
  REQUIRE(o.reason == EndReason::kSeaContact);
  CHECK(engine::EndReasonName(o.reason) == "sea_contact");
  CHECK_FALSE(o.touched_down);
  // It ended where its box's lowest corner met the surface: the centre 0.3 arm lengths above it (level
  // flight), plus what the last 1 ms step and a small tilt add.
  const engine::UavSnapshot end = ep.Snapshot(0);
  const double eta = sea.Height(end.p_W.head<2>(), o.t_end), half = 0.3 * Quad()->params.arm_length;
  INFO("ended at t " << o.t_end << " s, centre " << end.p_W.z() << " m, sea " << eta << " m");
  CHECK(std::abs(eta) > 0.2);
  CHECK(end.p_W.z() - eta > half - 0.01);
  CHECK(end.p_W.z() - eta < half + 0.03);
}

TEST_CASE("observations follow equation (9) and the reward equation (11)", "[engine][episode]") {
  CHECK(engine::PaperReward({0, 0}) == 1.0);
  CHECK(engine::PaperReward({1, 1}) == Approx(-5.25).margin(1e-3));
  CHECK(engine::PaperReward({-1, 1}) == Approx(-5.25).margin(1e-3));
  CHECK(engine::PaperReward({0.6667, 0}) == Approx(0.0).margin(1e-9));
  engine::Scenario s = Base();
  s.uavs[0].position = {0.0, 2.0, 8.0};  // heading east, the pad 2 m to the UAV's right: right of the image centre
  s.sensors.rangefinder.noise_std = 0.0;
  s.camera.latency = 0.0;
  engine::Episode ep(s);
  for (int k = 0; k < 40; ++k) ep.StepPhysics();  // one frame taken and delivered
  const engine::Observation o = ep.Observe(0);
  REQUIRE(o.target_seen);
  CHECK(o.d_px.x() == Approx(395.0 * 2.0 / 8.0).margin(2.0));  // fx * 2 m / 8 m, less noise
  CHECK(std::abs(o.d_px.y()) < 2.0);
  CHECK(o.h == Approx(8.02).margin(0.01));  // beside the 2 m pad: the ray meets the ground, 2 cm below its top
  CHECK(o.d_norm.x() == Approx(o.d_px.x() / 320.0));  // over half the image width
  CHECK(o.d_norm.y() == Approx(o.d_px.y() / 240.0));
}

TEST_CASE("the observation carries the pad's image-plane rate and the last action", "[engine][episode]") {
  engine::Scenario s = Base();
  s.carrier.pad_motion.velocity = {1.0, 0.0};  // heading east: the pad moves toward the image top
  s.camera.latency = 0.0;
  s.camera.pixel_noise = 0.0;
  s.uavs[0].position = {0.0, 0.0, 8.0};
  s.uavs[0].velocity = {-1.0, 0.0, 0.0};  // start at rest in W (start velocities are relative to the deck)
  engine::Episode ep(s);
  engine::PilotAction act;
  act.roll = 0.25;
  act.climb_rate = 0.0;
  for (int k = 0; k < 400; ++k) {
    if (k % 50 == 0) {
      const auto o = ep.Observe(0);
      ep.SetAction(0, act, o);
    }
    ep.StepPhysics();
  }
  const auto o = ep.Observe(0);
  // dY_I moves up the image at about -(fy / 8 m) * 1 m/s / 240 px = -0.21 per second (the UAV drifts
  // a little under its roll command, so loosely).
  CHECK(o.d_rate.y() == Approx(-395.0 / 8.0 / 240.0).margin(0.08));
  CHECK(o.last_action == Eigen::Vector2d(0.25, 0.0));
}

TEST_CASE("the same scenario and seed give bit-identical episodes - another seed does not", "[engine][episode]") {
  auto run = [](std::uint64_t seed) {
    engine::Scenario s = Base();
    s.seed = seed;
    s.carrier.kind = engine::CarrierSpec::Kind::kBoat;
    s.carrier.deck_size = {8.0, 6.0};
    s.wind.mean.speed = 4.0;
    s.wind.turbulence.severity = engine::TurbulenceSeverity::kModerate;
    s.wind.random_gusts.rate = 0.3;
    s.camera.pixel_noise = 1.0;
    s.camera.dropout = 0.1;
    s.sensors.rangefinder.noise_std = 0.05;
    engine::Episode ep(s);
    TrackPilot pilot;
    std::vector<double> trace;
    for (int k = 0; k < 8000 && !ep.Done(); ++k) {
      if (k % 50 == 0) {
        const auto o = ep.Observe(0);
        ep.SetAction(0, pilot.Act(o), o);
        trace.push_back(o.d_px.x());
        trace.push_back(o.h);
      }
      ep.StepPhysics();
      const auto snap = ep.Snapshot(0);
      trace.insert(trace.end(), snap.p_W.data(), snap.p_W.data() + 3);
      const auto extra = ep.ExtraValues(0);
      trace.insert(trace.end(), extra.begin(), extra.end());
    }
    return trace;
  };
  const auto a = run(5), b = run(5), c = run(6);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  CHECK((a.size() != c.size() || std::memcmp(a.data(), c.data(), a.size() * sizeof(double)) != 0));
}

TEST_CASE("the scenario's light reaches the oracle: a clipping white reads the marker pose long", "[engine][episode]") {
  // The shipped tracker model's depth bias grows with the share of the pad's white above the clip
  // (engine/appearance.h): under the default sun the white is 0.96 x the light, so light 0.7 and 0.8
  // clip nothing and fly the same draws to the bit, and light 1.4 reads every marker pose longer.
  auto depths = [](double light) {
    engine::Scenario s = Base();
    s.appearance.light = light;
    s.camera.latency = 0.0;
    s.uavs[0].position = {0.0, 0.0, 6.0};
    engine::Episode ep(s);
    std::vector<double> z;
    for (int k = 0; k < 2000 && !ep.Done(); ++k) {
      if (k % 50 == 0) {
        const auto o = ep.Observe(0);
        if (o.has_pose) z.push_back(o.pad_I.z());
        ep.SetAction(0, engine::PilotAction{}, o);
      }
      ep.StepPhysics();
    }
    return z;
  };
  const auto dim = depths(0.7), grey = depths(0.8), bright = depths(1.4);
  REQUIRE(dim.size() > 20);
  REQUIRE(dim.size() == grey.size());
  CHECK(std::memcmp(dim.data(), grey.data(), dim.size() * sizeof(double)) == 0);
  REQUIRE(bright.size() == dim.size());
  int longer = 0;
  for (size_t i = 0; i < dim.size(); ++i) longer += bright[i] > dim[i];
  CHECK(longer == static_cast<int>(dim.size()));
}

TEST_CASE("two UAVs land one after the other - the waiting one follows the deck", "[engine][episode]") {
  engine::Scenario s = Base();
  s.carrier.kind = engine::CarrierSpec::Kind::kBoat;
  s.carrier.deck_size = {8.0, 6.0};
  s.carrier.boat.speed = 2.0;
  s.carrier.boat.sea.significant_wave_height = 0.5;
  engine::UavSpec second = s.uavs[0];
  second.position = {-2.0, 2.0, 8.0};
  second.start_time = 10.0;
  s.uavs.push_back(second);
  s.episode_spec.time_limit = 40.0;
  engine::Episode ep(s);
  TrackPilot a, b;
  guidance::RunEpisode(&ep, {&a, &b}, nullptr);
  REQUIRE(ep.outcome(0).reason == EndReason::kTouchdown);
  REQUIRE(ep.outcome(1).reason == EndReason::kTouchdown);
  CHECK(ep.outcome(0).t_end < 10.0);
  CHECK(ep.outcome(1).t_end > 10.0);
  CHECK(ep.outcome(1).touchdown.distance < 0.5);
}

TEST_CASE("a waiting UAV's camera is off until its start, then takes frames at the camera rate", "[engine][episode]") {
  // The hold flies on the carrier's broadcast position, so nothing is rendered for a waiting UAV.
  class Counting : public engine::FrameSource {
   public:
    engine::FrameResult Process(const engine::FrameRequest& r) override {
      times.push_back(r.t);
      return {};
    }
    std::vector<double> times;
  };
  engine::Scenario s = Base();
  engine::UavSpec second = s.uavs[0];
  second.position = {-2.0, 2.0, 8.0};
  second.start_time = 2.0;
  s.uavs.push_back(second);
  engine::Episode ep(s);
  Counting first_camera, second_camera;
  ep.SetFrameSource(0, &first_camera);
  ep.SetFrameSource(1, &second_camera);
  while (ep.time() < 3.0 && !ep.Done()) ep.StepPhysics();
  REQUIRE(ep.outcome(1).reason == EndReason::kRunning);
  const double rate = s.camera.rate;
  CHECK(first_camera.times.size() ==
        static_cast<size_t>(std::floor(ep.time() * rate + 1e-9)) + 1);  // k / rate, k = 0..
  REQUIRE(!second_camera.times.empty());
  CHECK(second_camera.times.front() >= 2.0);
  CHECK(second_camera.times.front() < 2.0 + 1.0 / rate);
  CHECK(second_camera.times.size() == static_cast<size_t>(std::floor((ep.time() - 2.0) * rate + 1e-9)) + 1);
  // Nothing judged on the waiting camera: the UAV is not lost for having no frame.
  CHECK(!ep.outcome(1).target_ever_lost);
}

TEST_CASE("a non-finite state ends the episode with its reason", "[engine][episode]") {
  engine::Scenario s = Base();
  // A scenario holding a NaN is refused; a pilot's NaN command can still make the state non-finite.
  s.uavs[0].external_force = {std::nan(""), 0, 0};
  CHECK_THROWS_WITH(engine::Episode(s), Catch::Contains("uavs[0].external_force[0] (nan)"));
  class NanYaw : public guidance::Pilot {
   public:
    engine::PilotAction Act(const engine::Observation&) override {
      engine::PilotAction a;
      a.yaw = std::nan("");
      return a;
    }
    std::string Name() const override { return "nan-yaw"; }
  } nan_yaw;
  engine::Episode ep(Base());
  guidance::RunEpisode(&ep, {&nan_yaw}, nullptr);
  CHECK(ep.outcome(0).reason == EndReason::kNonFinite);
  CHECK_THAT(ep.outcome(0).detail, Catch::Contains("non-finite"));
}

TEST_CASE("an episode refuses a scenario that breaks a rule, naming the field", "[engine][episode]") {
  engine::Scenario s = Base();
  REQUIRE_FALSE(engine::Validate(s).has_value());
  s.camera.dropout = 1.5;
  REQUIRE(engine::Validate(s).has_value());
  CHECK(engine::Validate(s)->field == "camera.dropout");
  CHECK_THROWS_AS(engine::Episode(s), std::invalid_argument);
  CHECK_THROWS_WITH(engine::Episode(s), "camera.dropout (1.5) must be in [0, 1]");
  s = Base();
  s.episode_spec.observation = static_cast<engine::TaskObservation>(9);
  CHECK(engine::Validate(s)->Message() == "task.observation (9) must be paper, extended or estimated");
  s = Base();
  s.uavs.clear();
  CHECK(engine::Validate(s)->field == "uavs");
}
