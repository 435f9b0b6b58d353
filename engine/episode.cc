// Episode: builds the world of a concrete scenario and steps it with carrier, wind, camera and ends.
#include "engine/episode.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "engine/camera.h"
#include "engine/seeds.h"
#include "engine/wind.h"
#include "vehicles/carrier_motion.h"

namespace alight::engine {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
const double kNaN = std::nan("");
constexpr long long kWindEvery = 5;  // physics steps per wind sample

std::unique_ptr<vehicles::CarrierMotion> MakeCarrier(const Scenario& s) {
  const std::uint64_t seed = StreamSeed(s.seed, s.episode, Stream::kCarrier);
  switch (s.carrier.kind) {
    case CarrierSpec::Kind::kTruck: return vehicles::MakeTruckMotion(s.carrier.truck, seed);
    case CarrierSpec::Kind::kBoat: return vehicles::MakeBoatMotion(s.carrier.boat, seed);
    case CarrierSpec::Kind::kPad: break;
  }
  return vehicles::MakePadMotion(s.carrier.pad_motion);
}

}  // namespace

std::string EndReasonName(EndReason r) {
  switch (r) {
    case EndReason::kRunning: return "running";
    case EndReason::kTouchdown: return "touchdown";
    case EndReason::kTargetLost: return "target_lost";
    case EndReason::kGroundContact: return "ground_contact";
    case EndReason::kTimeLimit: return "time_limit";
    case EndReason::kNonFinite: return "non_finite";
  }
  return "?";
}

double PaperReward(const Eigen::Vector2d& d) {
  const double x = d.x() / 0.6667, y = d.y() / 0.5;
  return 1.0 - (x * x + y * y);
}

struct Episode::Impl {
  struct Uav {
    WindModel wind;
    OracleCamera camera;
    std::mt19937_64 sensor_rng;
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
  HoldPilot waiting_pilot;
  long long steps = 0;
  long long pilot_every = 1;

  explicit Impl(const Scenario& s) : waiting_pilot(s.episode_spec.max_tilt_deg, /*follow_carrier=*/true) {}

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
  void PlaceDeck(const vehicles::CarrierPose& pose, double thickness) {
    world.SetKinematicPose(deck, pose.p_W - pose.q_WC * Eigen::Vector3d(0, 0, thickness / 2), pose.q_WC);
  }
};

Episode::Episode(const Scenario& s) : scenario_(s), outcomes_(s.uavs.size()), impl_(std::make_unique<Impl>(s)) {
  Impl& m = *impl_;
  const double dt = m.world.config().dt;
  m.pilot_every = std::max(1LL, std::llround(1.0 / (s.episode_spec.pilot_rate * dt)));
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
    m.uavs.push_back(Impl::Uav{WindModel(s.wind, StreamSeed(s.seed, s.episode, Stream::kWind, i), s.episode_spec.time_limit),
                               OracleCamera(s.camera, StreamSeed(s.seed, s.episode, Stream::kCamera, i)),
                               std::mt19937_64(StreamSeed(s.seed, s.episode, Stream::kSensors, i)), init.p_W,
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
  const EpisodeSpec& e = scenario_.episode_spec;
  const SensorSpec& sensors = scenario_.sensors;
  const UavSnapshot s = m.world.Uav(i);
  Observation o;
  o.t = time();
  const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
  const Eigen::Vector3d v_B = R.transpose() * s.v_W;
  std::normal_distribution<double> noise(0.0, 1.0);
  o.uv_B = v_B.head<2>() + sensors.velocity_noise * Eigen::Vector2d(noise(u.sensor_rng), noise(u.sensor_rng));
  o.pq_B = s.w_B.head<2>() + sensors.rate_noise * Eigen::Vector2d(noise(u.sensor_rng), noise(u.sensor_rng));
  o.euler = s.euler;
  if (m.deck_awake) {
    o.h = m.world.Range(i, sensors.rangefinder, &u.sensor_rng).range;
  } else {
    // The sleeping deck is still "whatever is below": put it in place for the ray.
    m.PlaceDeck(m.DeckAt(o.t), scenario_.carrier.deck_thickness);
    m.world.SetKinematicAwake(m.deck, true);
    o.h = m.world.Range(i, sensors.rangefinder, &u.sensor_rng).range;
    m.world.SetKinematicAwake(m.deck, false);
  }
  const PadMeasurement& pm = u.camera.Latest();
  o.target_seen = pm.seen;
  o.frame_age = o.t - pm.t_frame;
  if (pm.seen) {
    o.d_px = u.camera.model().Deviation(pm.px);
    o.d_norm = u.camera.model().Normalised(o.d_px);
  } else {
    o.d_px = Eigen::Vector2d(kNaN, kNaN);
    o.d_norm = Eigen::Vector2d::Zero();
  }
  auto clip = [](double v) { return std::clamp(v, -1.0, 1.0); };
  const double h = std::isnan(o.h) ? e.norm_height : o.h;
  o.paper << clip(2.0 * h / e.norm_height - 1.0), clip(o.d_norm.x()), clip(o.d_norm.y()), clip(o.uv_B.x() / e.norm_velocity),
      clip(o.uv_B.y() / e.norm_velocity), clip(o.pq_B.x() / e.norm_rate), clip(o.pq_B.y() / e.norm_rate),
      clip(o.euler[0] / (e.norm_angle_deg * kDegToRad)), clip(o.euler[1] / (e.norm_angle_deg * kDegToRad));
  if (pm.seen && pm.t_frame != u.seen_t) {
    u.seen_t_before = u.seen_t;
    u.seen_d_before = u.seen_d;
    u.seen_t = pm.t_frame;
    u.seen_d = o.d_norm;
  }
  Eigen::Vector2d d_rate = Eigen::Vector2d::Zero();
  if (u.seen_t_before >= 0.0 && u.seen_t > u.seen_t_before)
    d_rate = (u.seen_d - u.seen_d_before) / (u.seen_t - u.seen_t_before);
  o.extended.head<9>() = o.paper;
  o.extended.segment<2>(9) = d_rate.cwiseMax(-1.0).cwiseMin(1.0);
  o.extended[11] = std::isnan(u.act_roll) ? 0.0 : u.act_roll;
  o.extended[12] = std::isnan(u.act_pitch) ? 0.0 : u.act_pitch;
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
  Impl& m = *impl_;
  const EpisodeSpec& e = scenario_.episode_spec;
  const double dt = m.world.config().dt;
  if (Done()) return;
  // UAVs that wait for their start hold position.
  for (int i = 0; i < UavCount(); ++i) {
    Impl::Uav& u = m.uavs[i];
    if (!u.started && outcomes_[i].reason == EndReason::kRunning) {
      if (time() + 1e-9 >= scenario_.uavs[i].start_time) {
        u.started = true;
      } else if (m.steps % m.pilot_every == 0) {
        const Observation o = Observe(i);
        SetAction(i, m.waiting_pilot.Act(o), o);
      }
    }
  }
  const double t_next = double(m.steps + 1) * dt;
  // The deck moves in Bullet only while a UAV is within kWakeHeight of it; otherwise it sleeps and its
  // pose is computed only when the camera, the pilot or a log needs it.
  constexpr double kWakeHeight = 5.0;  // [m] above the deck (boat heave stays well inside)
  bool near = false;
  const double deck_z = m.deck_cache_t >= 0 ? m.deck_cache.p_W.z() : m.DeckAt(time()).p_W.z();
  for (int i = 0; i < UavCount(); ++i) {
    if (outcomes_[i].reason != EndReason::kRunning) continue;
    const World::Motion s = m.world.UavMotion(i);
    m.uavs[i].v_before_W = s.v_W;
    near = near || s.p_W.z() - deck_z < kWakeHeight;
    // The wind is sampled at 200 Hz and held: the turbulence filters are discretised exactly for any
    // step, and nothing a multicopter feels lies above that Nyquist frequency (docs/wind.md).
    if (m.steps % kWindEvery == 0) {
      m.uavs[i].wind_W = m.uavs[i].wind.Step(time(), kWindEvery * dt, s.p_W, s.v_W);
      m.world.SetAirVelocity(i, m.uavs[i].wind_W);
    }
  }
  const double th = scenario_.carrier.deck_thickness;
  if (near) {
    if (!m.deck_awake) {
      m.PlaceDeck(m.DeckAt(time()), th);
      m.world.SetKinematicAwake(m.deck, true);
      m.deck_awake = true;
    }
    m.PlaceDeck(m.DeckAt(t_next), th);
  } else if (m.deck_awake) {
    m.world.SetKinematicAwake(m.deck, false);
    m.deck_awake = false;
  }
  const bool ok = m.world.Step();
  ++m.steps;
  const double t = time();
  if (!ok) {
    for (auto& o : outcomes_)
      if (o.reason == EndReason::kRunning) {
        o.reason = EndReason::kNonFinite;
        o.t_end = t;
        o.detail = m.world.status().reason;
      }
    return;
  }
  for (int i = 0; i < UavCount(); ++i) {
    Impl::Uav& u = m.uavs[i];
    UavOutcome& o = outcomes_[i];
    if (o.reason != EndReason::kRunning) continue;
    const World::Motion s = m.world.UavMotion(i);
    const Eigen::Matrix3d& R = s.R_WB;
    if (u.camera.FrameDue(t)) {
      const double yaw = std::atan2(-R(0, 1), R(1, 1));  // Z-X-Y heading (vehicles::EulerZXYFromRotation)
      const Eigen::Vector3d cam = s.p_W + R * scenario_.camera.offset_B;
      const Eigen::Vector3d pad = m.PadAt(m.DeckAt(t), scenario_);
      if (u.frames == nullptr) {
        u.camera.TakeFrame(t, pad, cam, yaw);
      } else {
        FrameRequest req;
        req.t = t;
        req.uav = i;
        req.camera_W = cam;
        req.yaw = yaw;
        req.deck = m.DeckAt(t);
        req.v_B = R.transpose() * s.v_W;
        const FrameResult r = u.frames->Process(req);
        u.camera.TakeProcessedFrame(t, pad, cam, yaw, r.found, r.px, r.processing_time);
      }
    }
    u.camera.Deliver(t);
    auto end = [&](EndReason r) {
      o.reason = r;
      o.t_end = t;
      m.world.Park(i);  // out of the world: recovered by the crew, or out of the episode
    };
    if (m.deck_awake && m.world.InContact(i, m.deck)) {
      // Touchdown: where and how fast, relative to the deck.
      const vehicles::CarrierPose& deck_next = m.DeckAt(t);
      const Eigen::Vector3d pad = m.PadAt(deck_next, scenario_);
      Touchdown& td = o.touchdown;
      const Eigen::Matrix3d R_WC = deck_next.q_WC.toRotationMatrix();
      const Eigen::Vector3d rel = R_WC.transpose() * (s.p_W - pad);
      const Eigen::Vector3d v_deck = deck_next.v_W + deck_next.w_W.cross(s.p_W - deck_next.p_W);
      // Speeds as the UAV arrived, before the contact step took them away.
      const Eigen::Vector3d v_rel = R_WC.transpose() * (u.v_before_W - v_deck);
      td.t = t;
      td.offset = rel.head<2>();
      td.distance = td.offset.norm();
      td.vertical_speed = -v_rel.z();
      td.horizontal_speed = v_rel.head<2>().norm();
      td.tilt_deg = std::acos(std::clamp(R.col(2).dot(R_WC.col(2)), -1.0, 1.0)) / kDegToRad;
      td.success = td.distance <= e.success_radius && std::abs(td.vertical_speed) <= e.max_vertical_speed &&
                   td.horizontal_speed <= e.max_horizontal_speed && td.tilt_deg <= e.max_tilt_at_touchdown_deg &&
                   !o.target_ever_lost;
      o.touched_down = true;
      end(EndReason::kTouchdown);
      continue;
    }
    if (m.world.TouchesGround(i)) {
      end(EndReason::kGroundContact);
      continue;
    }
    if (u.started && u.camera.HasFrame() && !u.camera.InViewAtLastFrame() &&
        s.p_W.z() - m.PadAt(m.DeckAt(t), scenario_).z() > e.blind_height) {
      o.target_ever_lost = true;
      if (e.end_on_target_lost) {
        end(EndReason::kTargetLost);
        continue;
      }
    }
    if (t + 1e-9 >= e.time_limit) end(EndReason::kTimeLimit);
  }
}

void Episode::SetFrameSource(int uav, FrameSource* source) { impl_->uavs.at(uav).frames = source; }

Eigen::Vector2d Episode::TruePadPixel(int uav) const {
  const Impl::Uav& u = impl_->uavs.at(uav);
  if (!u.camera.HasFrame()) return {kNaN, kNaN};
  return u.camera.model().Deviation(u.camera.TruePixelAtLastFrame());
}

std::vector<std::string> Episode::ExtraColumns() {
  return {"wind_x", "wind_y", "wind_z", "carrier_x", "carrier_y", "carrier_z", "h_range", "dx_px",
          "dy_px",  "act_roll", "act_pitch", "reward", "uav"};
}

std::vector<double> Episode::ExtraValues(int i) const {
  const Impl::Uav& u = impl_->uavs.at(i);
  const vehicles::CarrierPose& deck = impl_->DeckAt(time());
  return {u.wind_W.x(), u.wind_W.y(), u.wind_W.z(), deck.p_W.x(), deck.p_W.y(), deck.p_W.z(), u.h, u.d_px.x(),
          u.d_px.y(),   u.act_roll,   u.act_pitch,  u.reward,     double(i)};
}

void RunEpisode(Episode* ep, const std::vector<Pilot*>& pilots, FlightLogWriter* log, int log_every,
                const PilotStepObserver& observer) {
  if (static_cast<int>(pilots.size()) != ep->UavCount())
    throw std::invalid_argument("RunEpisode: one pilot per UAV is needed");
  const double dt = 0.001;
  const long long pilot_every = std::max(1LL, std::llround(1.0 / (ep->scenario().episode_spec.pilot_rate * dt)));
  auto write = [&] {
    if (log)
      for (int i = 0; i < ep->UavCount(); ++i) log->Append(ep->time(), ep->Snapshot(i), ep->ExtraValues(i));
  };
  for (long long k = 0; !ep->Done(); ++k) {
    if (k % pilot_every == 0)
      for (int i = 0; i < ep->UavCount(); ++i)
        if (ep->Active(i)) {
          const Observation o = ep->Observe(i);
          const PilotAction a = pilots[i]->Act(o);
          ep->SetAction(i, a, o);
          if (observer) observer(i, o, a);
        }
    if (k % log_every == 0) write();
    ep->StepPhysics();
  }
  write();
}

}  // namespace alight::engine
