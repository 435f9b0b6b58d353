// Episode: builds the world of a concrete scenario and steps it with carrier, wind, camera and ends.
#include "engine/episode.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "common/seeds.h"
#include "engine/camera.h"
#include "engine/wind.h"
#include "vehicles/carrier_motion.h"

namespace alight::engine {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
const double kNaN = std::nan("");
constexpr long long kWindEvery = 5;  // physics steps per wind sample

std::unique_ptr<vehicles::CarrierMotion> MakeCarrier(const Scenario& s) {
  const std::uint64_t seed = common::StreamSeed(s.seed, s.episode, common::Stream::kCarrier);
  switch (s.carrier.kind) {
    case CarrierSpec::Kind::kTruck: return vehicles::MakeTruckMotion(s.carrier.truck, seed);
    case CarrierSpec::Kind::kBoat: return vehicles::MakeBoatMotion(s.carrier.boat, seed);
    case CarrierSpec::Kind::kPad: break;
  }
  return vehicles::MakePadMotion(s.carrier.pad_motion);
}

// Where and how fast the UAV met the deck, relative to it, and whether that is within the task's
// limits (the target-lost rule is the caller's). v_before_W: the UAV's velocity before the contact step.
Touchdown JudgeTouchdown(const World::Motion& s, const Eigen::Vector3d& v_before_W, const vehicles::CarrierPose& deck,
                         const Eigen::Vector3d& pad_W, double t, const EpisodeSpec& e) {
  Touchdown td;
  const Eigen::Matrix3d R_WC = deck.q_WC.toRotationMatrix();
  const Eigen::Vector3d rel = R_WC.transpose() * (s.p_W - pad_W);
  const Eigen::Vector3d v_deck = deck.v_W + deck.w_W.cross(s.p_W - deck.p_W);
  const Eigen::Vector3d v_rel = R_WC.transpose() * (v_before_W - v_deck);
  td.t = t;
  td.offset = rel.head<2>();
  td.distance = td.offset.norm();
  td.vertical_speed = -v_rel.z();
  td.horizontal_speed = v_rel.head<2>().norm();
  td.tilt_deg = std::acos(std::clamp(s.R_WB.col(2).dot(R_WC.col(2)), -1.0, 1.0)) / kDegToRad;
  td.success = td.distance <= e.success_radius && std::abs(td.vertical_speed) <= e.max_vertical_speed &&
               td.horizontal_speed <= e.max_horizontal_speed && td.tilt_deg <= e.max_tilt_at_touchdown_deg;
  return td;
}

}  // namespace

std::string EndReasonName(EndReason r) { return std::string(common::NameOf(kEndReasonNames, r)); }

double PaperReward(const Eigen::Vector2d& d) {
  const double x = d.x() / 0.6667, y = d.y() / 0.5;
  return 1.0 - (x * x + y * y);
}

struct Episode::Impl {
  explicit Impl(const WorldConfig& config) : world(config) {}
  struct Uav {
    WindModel wind;
    OracleCamera camera;
    common::Random sensor_rng;
    common::Random climb_rng;
    Eigen::Vector3d hold_W;
    double start_yaw = 0.0;
    bool started = false;
    Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();
    Eigen::Vector3d v_before_W = Eigen::Vector3d::Zero();  // velocity before the last step (touchdown speed)
    double h = kNaN;
    Eigen::Vector2d d_px{kNaN, kNaN};
    double act_roll = kNaN, act_pitch = kNaN, reward = kNaN;
    // The last two frames that saw the pad, for the extended observation's image-plane rate.
    FrameSource* frames = nullptr;  // nullptr: the oracle
    double seen_t = -1.0, seen_t_before = -1.0;
    Eigen::Vector2d seen_d = Eigen::Vector2d::Zero(), seen_d_before = Eigen::Vector2d::Zero();
  };
  World world;
  std::unique_ptr<vehicles::CarrierMotion> carrier;
  int deck = -1;
  bool deck_awake = true;
  // The last carrier pose computed, and when for (poses are pure functions of time).
  mutable vehicles::CarrierPose deck_cache;
  mutable double deck_cache_t = -1.0;
  std::vector<Uav> uavs;
  long long steps = 0;
  long long pilot_every = 1;
  bool near_deck = true;  // a running UAV is within kWakeHeight of the deck (this step)

  // A pad lies on the ground: its deck's top is its thickness above the pad position.
  double deck_lift = 0.0;
  const vehicles::CarrierPose& DeckAt(double t) const {
    if (t != deck_cache_t) {
      deck_cache = carrier->At(t);
      deck_cache.p_W.z() += deck_lift;
      deck_cache_t = t;
    }
    return deck_cache;
  }
  Eigen::Vector3d PadAt(const vehicles::CarrierPose& deck_pose, const Scenario& s) const {
    return deck_pose.p_W + deck_pose.q_WC * Eigen::Vector3d(s.carrier.pad.offset.x(), s.carrier.pad.offset.y(), 0.0);
  }
  // [m] the sea's height under p_W at t; -inf on land.
  double SeaUnder(const Eigen::Vector3d& p_W, double t) const {
    const vehicles::SeaSurface* sea = carrier->sea();
    return sea ? sea->Height(p_W.head<2>(), t) : -std::numeric_limits<double>::infinity();
  }
  void PlaceDeck(const vehicles::CarrierPose& pose, double thickness) {
    world.SetKinematicPose(deck, pose.p_W - pose.q_WC * Eigen::Vector3d(0, 0, thickness / 2), pose.q_WC);
  }
};

Episode::Episode(const Scenario& s) : scenario_(s), outcomes_(s.uavs.size()) {
  if (auto e = Validate(s)) throw std::invalid_argument(e->Message());
  // Land carriers stand on the ground plane z = 0; a boat's world has none: the sea is the carrier's
  // wave field (Impl::SeaUnder), met by the rangefinder's ray and ending a flight that touches it.
  WorldConfig config;
  config.ground_plane = s.carrier.kind != CarrierSpec::Kind::kBoat;
  impl_ = std::make_unique<Impl>(config);
  Impl& m = *impl_;
  m.pilot_every = std::max(1LL, std::llround(1.0 / (s.episode_spec.pilot_rate * m.world.config().dt)));
  m.carrier = MakeCarrier(s);
  if (s.carrier.kind == CarrierSpec::Kind::kPad) m.deck_lift = s.carrier.deck_thickness;
  const vehicles::CarrierPose deck0 = m.DeckAt(0.0);
  const double th = s.carrier.deck_thickness;
  m.deck = m.world.AddKinematicBox(Eigen::Vector3d(s.carrier.deck_size.x() / 2, s.carrier.deck_size.y() / 2, th / 2),
                                   deck0.p_W - deck0.q_WC * Eigen::Vector3d(0, 0, th / 2), deck0.q_WC);
  const Eigen::Vector3d pad0 = m.PadAt(deck0, s);
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    const UavSpec& u = s.uavs[i];
    UavInitialState init;
    init.p_W = pad0 + u.position;
    init.v_W = deck0.v_W + u.velocity;
    init.euler = Eigen::Vector3d(0, 0, u.yaw_deg * kDegToRad);
    m.world.AddUav(u.model, init);
    m.world.SetExternalForce(static_cast<int>(i), u.external_force);
    m.uavs.push_back(Impl::Uav{
        WindModel(s.wind, common::StreamSeed(s.seed, s.episode, common::Stream::kWind, i), s.episode_spec.time_limit),
        OracleCamera(s.camera, s.carrier.pad, common::StreamSeed(s.seed, s.episode, common::Stream::kCamera, i),
                     s.appearance),
        common::Random(common::StreamSeed(s.seed, s.episode, common::Stream::kSensors, i)),
        common::Random(common::StreamSeed(s.seed, s.episode, common::Stream::kClimbSensor, i)), init.p_W,
        init.euler[2]});
    m.uavs.back().started = u.start_time <= 0.0;
  }
}

Episode::~Episode() = default;

int Episode::UavCount() const { return static_cast<int>(impl_->uavs.size()); }
double Episode::time() const { return impl_->world.time(); }
bool Episode::Done() const {
  for (const auto& o : outcomes_)
    if (o.reason == EndReason::kRunning) return false;
  return true;
}
bool Episode::Active(int uav) const {
  return impl_->uavs.at(uav).started && outcomes_.at(uav).reason == EndReason::kRunning;
}
int Episode::MaxRotors() const {
  int n = 0;
  for (const auto& u : scenario_.uavs) n = std::max(n, u.model->RotorCount());
  return n;
}
vehicles::CarrierPose Episode::CarrierNow() const { return impl_->DeckAt(time()); }
UavSnapshot Episode::Snapshot(int uav) const { return impl_->world.Uav(uav); }

Observation Episode::Observe(int i) {
  Impl& m = *impl_;
  Impl::Uav& u = m.uavs.at(i);
  const SensorSpec& sensors = scenario_.sensors;
  const UavSnapshot s = m.world.Uav(i);
  Observation o;
  o.t = time();
  const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
  const Eigen::Vector3d v_B = R.transpose() * s.v_W;
  common::Random& noise = u.sensor_rng;
  const double n_u = noise.Normal(), n_v = noise.Normal(), n_p = noise.Normal(), n_q = noise.Normal();
  o.uv_B = v_B.head<2>() + sensors.velocity_noise * Eigen::Vector2d(n_u, n_v);
  o.pq_B = s.w_B.head<2>() + sensors.rate_noise * Eigen::Vector2d(n_p, n_q);
  o.climb = s.v_W.z() + sensors.velocity_noise * u.climb_rng.Normal();
  o.euler = s.euler;
  if (m.deck_awake) {
    o.h = m.world.Range(i, sensors.rangefinder, &u.sensor_rng, m.SeaUnder(s.p_W, o.t)).range;
  } else {
    // The sleeping deck is still "whatever is below": put it in place for the ray.
    m.PlaceDeck(m.DeckAt(o.t), scenario_.carrier.deck_thickness);
    m.world.SetKinematicAwake(m.deck, true);
    o.h = m.world.Range(i, sensors.rangefinder, &u.sensor_rng, m.SeaUnder(s.p_W, o.t)).range;
    m.world.SetKinematicAwake(m.deck, false);
  }
  const PadMeasurement& pm = u.camera.Latest();
  o.target_seen = pm.seen();
  o.frame_age = o.t - pm.t_frame;
  if (pm.seen()) {
    o.fix = pm.fix.kind;
    o.px_sigma = pm.fix.px_sigma;
    o.has_pose = pm.fix.has_pose;
    o.pad_I = pm.fix.pad_I;
    o.pad_cov_I = pm.fix.cov_I;
    o.d_px = u.camera.model().Deviation(pm.fix.px);
    o.d_norm = u.camera.model().Normalised(o.d_px);
  } else {
    o.d_px = Eigen::Vector2d(kNaN, kNaN);
    o.d_norm = Eigen::Vector2d::Zero();
  }
  if (pm.seen() && pm.t_frame != u.seen_t) {
    u.seen_t_before = u.seen_t;
    u.seen_d_before = u.seen_d;
    u.seen_t = pm.t_frame;
    u.seen_d = o.d_norm;
  }
  if (u.seen_t_before >= 0.0 && u.seen_t > u.seen_t_before)
    o.d_rate = (u.seen_d - u.seen_d_before) / (u.seen_t - u.seen_t_before);
  o.last_action =
      Eigen::Vector2d(std::isnan(u.act_roll) ? 0.0 : u.act_roll, std::isnan(u.act_pitch) ? 0.0 : u.act_pitch);
  o.p_W = s.p_W;
  o.v_W = s.v_W;
  const vehicles::CarrierPose& deck = m.DeckAt(o.t);
  o.pad_W = m.PadAt(deck, scenario_);
  o.pad_v_W = deck.v_W + deck.w_W.cross(o.pad_W - deck.p_W);
  o.hold_W = u.hold_W;
  o.start_offset = scenario_.uavs.at(i).position;
  u.h = o.h;
  u.d_px = o.d_px;
  return o;
}

void Episode::SetAction(int i, const PilotAction& a, const Observation& answered) {
  Impl::Uav& u = impl_->uavs.at(i);
  const EpisodeSpec& e = scenario_.episode_spec;
  if (outcomes_.at(i).reason != EndReason::kRunning) return;
  vehicles::AttitudeCommand c;
  const double roll = std::clamp(a.roll, -1.0, 1.0), pitch = std::clamp(a.pitch, -1.0, 1.0);
  c.roll = roll * e.max_tilt_deg * kDegToRad;
  c.pitch = pitch * e.max_tilt_deg * kDegToRad;
  c.yaw = a.yaw.value_or(u.start_yaw);
  c.climb_rate = a.climb_rate.value_or(-e.descent_rate);
  impl_->world.SetCommand(i, UavCommand::Attitude(c));
  u.act_roll = roll;
  u.act_pitch = pitch;
  if (!u.started) return;  // waiting UAVs hold position; no reward
  UavOutcome& o = outcomes_[i];
  ++o.pilot_steps;
  u.reward = answered.target_seen ? PaperReward(answered.d_norm) : kNaN;
  if (answered.target_seen) o.total_reward += u.reward;
}

void Episode::StepPhysics() {
  if (Done()) return;
  StartWaitingUavs();
  RecordArrivalVelocities();
  SampleWind();
  MoveDeck();
  if (!StepWorld()) return;
  const double t = time();
  for (int i = 0; i < UavCount(); ++i) {
    if (outcomes_[i].reason != EndReason::kRunning) continue;
    if (impl_->uavs[i].started) TakeCameraFrame(i, t);  // a waiting UAV's camera is off (StartWaitingUavs)
    JudgeEnd(i, t);
  }
}

long long Episode::pilot_every() const { return impl_->pilot_every; }

void Episode::AdvancePilotPeriod(int watch, const StepHooks& hooks) {
  for (long long k = 0; k < impl_->pilot_every && !Done() && (watch < 0 || Active(watch)); ++k) {
    if (hooks.before_step) hooks.before_step();
    StepPhysics();
    if (hooks.after_step) hooks.after_step();
  }
}

// UAVs that wait for their start hold position over the deck, asked at the pilot rate. The hold flies
// on the carrier's broadcast position (the truth), so a waiting UAV's camera is off: its first frame is
// the first one due at or after its start (nothing is rendered for it before).
void Episode::StartWaitingUavs() {
  Impl& m = *impl_;
  for (int i = 0; i < UavCount(); ++i) {
    Impl::Uav& u = m.uavs[i];
    if (u.started || outcomes_[i].reason != EndReason::kRunning) continue;
    if (time() + 1e-9 >= scenario_.uavs[i].start_time) {
      u.started = true;
      u.camera.StartAt(time());
    } else if (m.steps % m.pilot_every == 0) {
      const Observation o = Observe(i);
      SetAction(
          i, HoldAction(o, scenario_.episode_spec.max_tilt_deg * std::numbers::pi / 180.0, /*follow_carrier=*/true), o);
    }
  }
}

// The velocity before the step: touchdown speeds are taken from it (after the contact step, the
// contact has already removed most of the closing speed).
void Episode::RecordArrivalVelocities() {
  for (int i = 0; i < UavCount(); ++i)
    if (outcomes_[i].reason == EndReason::kRunning) impl_->uavs[i].v_before_W = impl_->world.UavMotion(i).v_W;
}

// The wind is sampled at 200 Hz and held: the turbulence filters are discretised exactly for any
// step, and nothing a multicopter feels lies above that Nyquist frequency (docs/wind.md).
void Episode::SampleWind() {
  Impl& m = *impl_;
  if (m.steps % kWindEvery != 0) return;
  const double dt = m.world.config().dt;
  for (int i = 0; i < UavCount(); ++i) {
    if (outcomes_[i].reason != EndReason::kRunning) continue;
    const World::Motion s = m.world.UavMotion(i);
    m.uavs[i].wind_W = m.uavs[i].wind.Step(time(), kWindEvery * dt, s.p_W, s.v_W);
    m.world.SetAirVelocity(i, m.uavs[i].wind_W);
  }
}

// The deck moves in Bullet only while a UAV is within kWakeHeight of it; otherwise it sleeps and its
// pose is computed only when the camera, the pilot or a log needs it.
void Episode::MoveDeck() {
  Impl& m = *impl_;
  constexpr double kWakeHeight = 5.0;  // [m] above the deck (boat heave stays well inside)
  const double deck_z = m.deck_cache_t >= 0 ? m.deck_cache.p_W.z() : m.DeckAt(time()).p_W.z();
  bool near = false;
  for (int i = 0; i < UavCount(); ++i)
    if (outcomes_[i].reason == EndReason::kRunning) near = near || m.world.UavMotion(i).p_W.z() - deck_z < kWakeHeight;
  const double th = scenario_.carrier.deck_thickness;
  if (near) {
    if (!m.deck_awake) {
      m.PlaceDeck(m.DeckAt(time()), th);
      m.world.SetKinematicAwake(m.deck, true);
      m.deck_awake = true;
    }
    m.PlaceDeck(m.DeckAt(double(m.steps + 1) * m.world.config().dt), th);
  } else if (m.deck_awake) {
    m.world.SetKinematicAwake(m.deck, false);
    m.deck_awake = false;
  }
}

// One Bullet step; a non-finite state ends every running UAV with the world's reason.
bool Episode::StepWorld() {
  Impl& m = *impl_;
  const bool ok = m.world.Step();
  ++m.steps;
  if (ok) return true;
  for (auto& o : outcomes_)
    if (o.reason == EndReason::kRunning) {
      o.reason = EndReason::kNonFinite;
      o.t_end = time();
      o.detail = m.world.status().reason;
    }
  return false;
}

FrameRequest Episode::CameraRequest(int i, double t) const {
  const World::Motion s = impl_->world.UavMotion(i);
  const Eigen::Matrix3d& R = s.R_WB;
  FrameRequest req;
  req.t = t;
  req.uav = i;
  req.camera_W = s.p_W + R * scenario_.camera.offset_B;
  req.yaw = std::atan2(-R(0, 1), R(1, 1));  // Z-X-Y heading (vehicles::EulerZXYFromRotation)
  req.deck = impl_->DeckAt(t);
  req.v_B = R.transpose() * s.v_W;
  return req;
}

// A camera frame when one is due (the oracle's projection, or the frame source's result), and the
// delivery of results whose latency has passed.
void Episode::TakeCameraFrame(int i, double t) {
  Impl& m = *impl_;
  Impl::Uav& u = m.uavs[i];
  if (u.camera.FrameDue(t)) {
    const FrameRequest req = CameraRequest(i, t);
    const Eigen::Vector3d pad = m.PadAt(req.deck, scenario_);
    if (u.frames == nullptr) {
      u.camera.TakeFrame(t, pad, req.deck.q_WC.toRotationMatrix(), req.camera_W, req.yaw);
    } else {
      const FrameResult r = u.frames->Process(req);
      u.camera.TakeProcessedFrame(t, pad, req.camera_W, req.yaw, r.fix, r.processing_time);
    }
  }
  u.camera.Deliver(t);
}

// Touchdown on the deck, ground or sea contact, the pad lost from view above the blind height, the time limit.
void Episode::JudgeEnd(int i, double t) {
  Impl& m = *impl_;
  Impl::Uav& u = m.uavs[i];
  UavOutcome& o = outcomes_[i];
  const EpisodeSpec& e = scenario_.episode_spec;
  const World::Motion s = m.world.UavMotion(i);
  auto end = [&](EndReason r) {
    o.reason = r;
    o.t_end = t;
    m.world.Park(i);  // out of the world: recovered by the crew, or out of the episode
  };
  if (m.deck_awake && m.world.InContact(i, m.deck)) {
    o.touchdown = JudgeTouchdown(s, u.v_before_W, m.DeckAt(t), m.PadAt(m.DeckAt(t), scenario_), t, e);
    o.touchdown.success = o.touchdown.success && !o.target_ever_lost;
    o.touched_down = true;
    end(EndReason::kTouchdown);
    return;
  }
  if (m.world.TouchesGround(i)) {
    end(EndReason::kGroundContact);
    return;
  }
  if (const vehicles::SeaSurface* sea = m.carrier->sea()) {
    const double lowest = m.world.LowestPoint(i);
    if (lowest <= sea->MaxHeight() && lowest <= sea->Height(s.p_W.head<2>(), t)) {
      end(EndReason::kSeaContact);
      return;
    }
  }
  if (u.started && u.camera.HasFrame() && !u.camera.InViewAtLastFrame() &&
      s.p_W.z() - m.PadAt(m.DeckAt(t), scenario_).z() > e.blind_height) {
    o.target_ever_lost = true;
    if (e.end_on_target_lost) {
      end(EndReason::kTargetLost);
      return;
    }
  }
  if (t + 1e-9 >= e.time_limit) end(EndReason::kTimeLimit);
}

void Episode::SetFrameSource(int uav, FrameSource* source) { impl_->uavs.at(uav).frames = source; }

Eigen::Vector2d Episode::TruePadPixel(int uav) const {
  const Impl::Uav& u = impl_->uavs.at(uav);
  if (!u.camera.HasFrame()) return {kNaN, kNaN};
  return u.camera.model().Deviation(u.camera.TruePixelAtLastFrame());
}

std::vector<std::string> Episode::ExtraColumns() {
  return {"wind_x", "wind_y", "wind_z",   "carrier_x", "carrier_y", "carrier_z", "h_range",
          "dx_px",  "dy_px",  "act_roll", "act_pitch", "reward",    "uav"};
}

std::vector<double> Episode::ExtraValues(int i) const {
  const Impl::Uav& u = impl_->uavs.at(i);
  const vehicles::CarrierPose& deck = impl_->DeckAt(time());
  return {u.wind_W.x(), u.wind_W.y(), u.wind_W.z(), deck.p_W.x(), deck.p_W.y(), deck.p_W.z(), u.h,
          u.d_px.x(),   u.d_px.y(),   u.act_roll,   u.act_pitch,  u.reward,     double(i)};
}

}  // namespace alight::engine
