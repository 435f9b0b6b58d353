// The Bullet world stepping UAVs at a fixed step.
#include "engine/world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "engine/bullet_util.h"
#include "vehicles/motor.h"
#include "vehicles/rigid_body.h"

namespace alight::engine {

using internal::ToBt;
using internal::ToEigen;
namespace v = alight::vehicles;

namespace {

// Beyond these a state is a numerical blow-up, not flight.
// Positions: a scenario may start 1.1e5 m out (carrier 1e5, UAV 1e4 from it) and a truck drive on.
constexpr double kRunawayPosition = 1e6;  // [m]
constexpr double kRunawaySpeed = 1e3;     // [m/s]
constexpr double kRunawayRate = 500.0;    // [rad/s]

struct UavSlot {
  std::shared_ptr<const v::MulticopterModel> model;
  v::RigidBodyModel<double> rigid;
  double motor_decay = 1.0;
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btRigidBody> body;
  Eigen::VectorXd rpm;
  Eigen::VectorXd rpm_cmd;
  UavCommand command;
  v::ControllerState controller;
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d external_W = Eigen::Vector3d::Zero();
  bool parked = false;
  const btCollisionObject* touching_ground = nullptr;  // set after each step
  std::vector<const btCollisionObject*> touching;      // kinematic bodies in contact after each step
};

struct StaticBody {
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btRigidBody> body;
  bool asleep = false;  // kinematic boxes only: out of the Bullet world for now
};

// The ray cast of a rangefinder ignores the UAV that carries it.
struct IgnoreSelfRay : btCollisionWorld::ClosestRayResultCallback {
  IgnoreSelfRay(const btVector3& from, const btVector3& to, const btCollisionObject* self)
      : ClosestRayResultCallback(from, to), self_(self) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    return proxy->m_clientObject != self_ && ClosestRayResultCallback::needsCollision(proxy);
  }
  const btCollisionObject* self_;
};

}  // namespace

struct World::Impl {
  WorldConfig config;
  // Declared before `bullet` so that the world, destroyed first, detaches live bodies.
  std::vector<UavSlot> uavs;
  std::vector<StaticBody> statics;  // statics[0] is the ground plane when there is one
  std::vector<StaticBody> kinematics;
  internal::BulletWorld bullet{v::kGravity};
  double t = 0.0;
  long long steps = 0;
  RunStatus status;

  void End(const std::string& reason) {
    status.running = false;
    status.t_end = t;
    status.reason = reason;
  }
  // Records, for each UAV, which bodies it touches (contact points at or within 1 mm).
  void UpdateContacts() {
    for (auto& u : uavs) {
      u.touching.clear();
      u.touching_ground = nullptr;
    }
    btDispatcher* d = bullet.world->getDispatcher();
    for (int m = 0; m < d->getNumManifolds(); ++m) {
      const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
      bool touching = false;
      for (int c = 0; c < pm->getNumContacts() && !touching; ++c)
        touching = pm->getContactPoint(c).getDistance() < btScalar(1e-3);
      if (!touching) continue;
      for (int side = 0; side < 2; ++side) {
        const btCollisionObject* a = side ? pm->getBody1() : pm->getBody0();
        const btCollisionObject* b = side ? pm->getBody0() : pm->getBody1();
        for (auto& u : uavs) {
          if (u.body.get() != a) continue;
          if (config.ground_plane && !statics.empty() && b == statics[0].body.get())
            u.touching_ground = b;
          else
            u.touching.push_back(b);
        }
      }
    }
  }
  void AddStatic(std::unique_ptr<btCollisionShape> shape, const btTransform& pose) {
    StaticBody s;
    s.shape = std::move(shape);
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, s.shape.get());
    info.m_startWorldTransform = pose;
    info.m_friction = btScalar(config.ground_friction);
    s.body = std::make_unique<btRigidBody>(info);
    bullet.world->addRigidBody(s.body.get());
    statics.push_back(std::move(s));
  }
};

World::World(const WorldConfig& config) : impl_(std::make_unique<Impl>()) {
  if (!(config.dt > 0.0) || !std::isfinite(config.dt))
    throw std::invalid_argument("WorldConfig dt (" + common::FormatValue(config.dt) + ") must be a finite value > 0");
  impl_->config = config;
  if (config.ground_plane) {
    btTransform pose;
    pose.setIdentity();
    impl_->AddStatic(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0), pose);
  }
}

World::~World() = default;

int World::AddUav(std::shared_ptr<const v::MulticopterModel> model, const UavInitialState& init) {
  UavSlot s;
  s.model = std::move(model);
  const v::MulticopterParams& p = s.model->params;
  s.rigid = v::RigidBodyModel<double>::FromModel(*s.model);
  s.motor_decay = v::MotorDecay(p.motor_gain, impl_->config.dt);
  // Collision: the box that bounds the rotor hubs, 0.6 l high (landing gear included).
  s.shape = std::make_unique<btBoxShape>(
      btVector3(btScalar(p.arm_length), btScalar(p.arm_length), btScalar(0.3 * p.arm_length)));
  btRigidBody::btRigidBodyConstructionInfo info(btScalar(p.mass), nullptr, s.shape.get(), ToBt(p.inertia));
  const Eigen::Matrix3d R = v::RotationZXY<double>(init.euler);
  info.m_startWorldTransform = btTransform(ToBt(R), ToBt(init.p_W));
  info.m_friction = btScalar(impl_->config.ground_friction);
  s.body = std::make_unique<btRigidBody>(info);
  s.body->setFlags(BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  s.body->setActivationState(DISABLE_DEACTIVATION);
  s.body->setSleepingThresholds(0, 0);
  s.body->setLinearVelocity(ToBt(init.v_W));
  s.body->setAngularVelocity(ToBt(Eigen::Vector3d(R * init.w_B)));
  const int n = s.model->RotorCount();
  s.rpm = init.rpm.size() == n ? init.rpm : Eigen::VectorXd::Constant(n, s.model->hover_rpm);
  s.rpm_cmd = s.rpm;
  s.command = UavCommand::Attitude({0.0, 0.0, init.euler[2], 0.0});
  s.controller = v::InitialControllerState(init.p_W.z());
  impl_->bullet.world->addRigidBody(s.body.get());
  impl_->uavs.push_back(std::move(s));
  return static_cast<int>(impl_->uavs.size()) - 1;
}

void World::AddStaticBox(const Eigen::Vector3d& center_W, const Eigen::Vector3d& half_extents, double yaw) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  impl_->AddStatic(std::make_unique<btBoxShape>(ToBt(half_extents)), btTransform(ToBt(R), ToBt(center_W)));
}

int World::AddKinematicBox(const Eigen::Vector3d& half_extents, const Eigen::Vector3d& center_W,
                           const Eigen::Quaterniond& q_W) {
  StaticBody k;
  k.shape = std::make_unique<btBoxShape>(ToBt(half_extents));
  btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, k.shape.get());
  info.m_startWorldTransform = btTransform(ToBt(q_W.toRotationMatrix()), ToBt(center_W));
  info.m_friction = btScalar(impl_->config.ground_friction);
  k.body = std::make_unique<btRigidBody>(info);
  k.body->setCollisionFlags(k.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  k.body->setActivationState(DISABLE_DEACTIVATION);
  // Kinematic decks meet UAVs only: no pair with the ground plane or static boxes.
  impl_->bullet.world->addRigidBody(k.body.get(), btBroadphaseProxy::KinematicFilter, btBroadphaseProxy::DefaultFilter);
  impl_->kinematics.push_back(std::move(k));
  return static_cast<int>(impl_->kinematics.size()) - 1;
}

void World::SetKinematicPose(int body, const Eigen::Vector3d& center_W, const Eigen::Quaterniond& q_W) {
  btRigidBody* b = impl_->kinematics.at(body).body.get();
  // saveKinematicState() in the step turns (interpolation -> world transform) over dt into velocities.
  b->setInterpolationWorldTransform(b->getWorldTransform());
  b->setWorldTransform(btTransform(ToBt(q_W.toRotationMatrix()), ToBt(center_W)));
}

void World::SetKinematicAwake(int body, bool awake) {
  StaticBody& k = impl_->kinematics.at(body);
  if (k.asleep == !awake) return;
  // Asleep, the box leaves the Bullet world altogether: no bounding box, pair or solver cost.
  if (awake)
    impl_->bullet.world->addRigidBody(k.body.get(), btBroadphaseProxy::KinematicFilter,
                                      btBroadphaseProxy::DefaultFilter);
  else
    impl_->bullet.world->removeRigidBody(k.body.get());
  k.asleep = !awake;
}

bool World::InContact(int uav, int body) const {
  const auto& t = impl_->uavs.at(uav).touching;
  const btCollisionObject* k = impl_->kinematics.at(body).body.get();
  return std::find(t.begin(), t.end(), k) != t.end();
}

bool World::TouchesGround(int uav) const { return impl_->uavs.at(uav).touching_ground != nullptr; }

void World::Park(int uav) {
  UavSlot& s = impl_->uavs.at(uav);
  if (s.parked) return;
  impl_->bullet.world->removeRigidBody(s.body.get());
  s.parked = true;
  s.rpm.setZero();
  s.rpm_cmd.setZero();
  s.touching.clear();
  s.touching_ground = nullptr;
}

void World::SetExternalForce(int uav, const Eigen::Vector3d& force_W) { impl_->uavs.at(uav).external_W = force_W; }

void World::SetCommand(int uav, const UavCommand& command) {
  UavSlot& s = impl_->uavs.at(uav);
  if (command.mode == UavCommand::Mode::kMotorSpeeds && command.rpm_des.size() != s.model->RotorCount())
    throw std::invalid_argument("uav " + std::to_string(uav) + ": rpm_des has " +
                                std::to_string(command.rpm_des.size()) + " entries, the vehicle has " +
                                std::to_string(s.model->RotorCount()) + " rotors");
  s.command = command;
}

void World::SetAirVelocity(int uav, const Eigen::Vector3d& wind_W) { impl_->uavs.at(uav).wind_W = wind_W; }

bool World::Step() {
  Impl& w = *impl_;
  if (!w.status.running) return false;
  const double dt = w.config.dt;

  // Forces from the current motor speeds; the attitude loop sets the speeds the motors chase.
  for (size_t i = 0; i < w.uavs.size(); ++i) {
    UavSlot& s = w.uavs[i];
    if (s.parked) continue;
    const btTransform& pose = s.body->getWorldTransform();
    const Eigen::Matrix3d R = ToEigen(pose.getBasis());
    const Eigen::Vector3d v_W = ToEigen(s.body->getLinearVelocity());
    const Eigen::Vector3d w_B = R.transpose() * ToEigen(s.body->getAngularVelocity());
    if (s.command.mode == UavCommand::Mode::kAttitude) {
      v::ControllerMeasurement m;
      m.euler = v::EulerZXYFromRotation(R);
      m.w_B = w_B;
      m.z = double(pose.getOrigin().z());
      m.vz = v_W.z();
      v::Mix(*s.model, v::ControllerStep(*s.model, s.command.attitude, m, dt, &s.controller), &s.rpm_cmd);
    } else {
      for (int k = 0; k < s.rpm_cmd.size(); ++k)
        s.rpm_cmd[k] = v::ClampMotorCommand(s.model->params, s.command.rpm_des[k]);
    }
    const v::BodyWrench<double> wrench =
        v::AirframeWrench<double>(s.rigid, s.rpm, Eigen::Vector3d(R.transpose() * (v_W - s.wind_W)), w_B);
    const Eigen::Vector3d f_W = R * wrench.force_B + s.external_W;
    const Eigen::Vector3d m_W = R * wrench.moment_B;
    if (!f_W.allFinite() || !m_W.allFinite() || !s.rpm_cmd.allFinite()) {
      w.End("uav " + std::to_string(i) + ": non-finite rotor force or motor command");
      return false;
    }
    s.body->applyCentralForce(ToBt(f_W));
    s.body->applyTorque(ToBt(m_W));  // Bullet wants the torque in W
  }

  w.bullet.world->stepSimulation(btScalar(dt), 0, btScalar(dt));
  w.t = double(++w.steps) * dt;
  w.UpdateContacts();

  // Exact first-order motor update, then the health of the new state.
  for (size_t i = 0; i < w.uavs.size(); ++i) {
    UavSlot& s = w.uavs[i];
    if (s.parked) continue;
    for (int k = 0; k < s.rpm.size(); ++k) s.rpm[k] = v::MotorStep(s.rpm[k], s.rpm_cmd[k], s.motor_decay);
    const Eigen::Vector3d p = ToEigen(s.body->getWorldTransform().getOrigin());
    const Eigen::Vector3d vel = ToEigen(s.body->getLinearVelocity());
    const Eigen::Vector3d rate = ToEigen(s.body->getAngularVelocity());
    if (!p.allFinite() || !vel.allFinite() || !rate.allFinite()) {
      w.End("uav " + std::to_string(i) + ": non-finite state");
      return false;
    }
    if (p.cwiseAbs().maxCoeff() > kRunawayPosition || vel.norm() > kRunawaySpeed || rate.norm() > kRunawayRate) {
      w.End("uav " + std::to_string(i) + ": runaway state (|p| " + common::FormatValue(p.norm()) + " m, |v| " +
            common::FormatValue(vel.norm()) + " m/s, |w| " + common::FormatValue(rate.norm()) + " rad/s)");
      return false;
    }
  }
  return true;
}

UavSnapshot World::Uav(int uav) const {
  const UavSlot& s = impl_->uavs.at(uav);
  const btTransform& pose = s.body->getWorldTransform();
  UavSnapshot snap;
  const Eigen::Matrix3d R = ToEigen(pose.getBasis());
  snap.p_W = ToEigen(pose.getOrigin());
  snap.v_W = ToEigen(s.body->getLinearVelocity());
  snap.q_WB = Eigen::Quaterniond(R).normalized();
  if (snap.q_WB.w() < 0) snap.q_WB.coeffs() = -snap.q_WB.coeffs();
  snap.euler = v::EulerZXYFromRotation(R);
  snap.w_B = R.transpose() * ToEigen(s.body->getAngularVelocity());
  snap.rpm = s.rpm;
  snap.rpm_cmd = s.rpm_cmd;
  if (!s.parked) {
    const v::BodyWrench<double> wrench =
        v::AirframeWrench<double>(s.rigid, s.rpm, Eigen::Vector3d(R.transpose() * (snap.v_W - s.wind_W)), snap.w_B);
    snap.acc_B = (wrench.force_B + R.transpose() * s.external_W) / s.model->params.mass;
  }
  return snap;
}

World::Motion World::UavMotion(int uav) const {
  const UavSlot& s = impl_->uavs.at(uav);
  const btTransform& pose = s.body->getWorldTransform();
  return {ToEigen(pose.getOrigin()), ToEigen(s.body->getLinearVelocity()), ToEigen(pose.getBasis())};
}

RangeReading World::Range(int uav, const RangefinderParams& params, common::Random* rng, double surface_z) const {
  const UavSlot& s = impl_->uavs.at(uav);
  const btVector3 from = s.body->getWorldTransform().getOrigin();
  const btVector3 to = from - btVector3(0, 0, btScalar(params.max_range));
  IgnoreSelfRay ray(from, to, s.body.get());
  impl_->bullet.world->rayTest(from, to, ray);
  RangeReading r;
  r.range = std::numeric_limits<double>::quiet_NaN();
  // The ray is vertical: the surface's height under the UAV is where it meets it.
  const double to_surface = double(from.z()) - surface_z;
  const bool surface = to_surface >= 0.0 && to_surface <= params.max_range;
  if (!ray.hasHit() && !surface) return r;
  double range = ray.hasHit() ? double(ray.m_closestHitFraction) * params.max_range : to_surface;
  if (surface) range = std::min(range, to_surface);
  if (params.noise_std > 0.0 && rng != nullptr) range += rng->Normal(0.0, params.noise_std);
  if (range < params.min_range || range > params.max_range) return r;
  r.valid = true;
  r.range = range;
  return r;
}

double World::LowestPoint(int uav) const {
  const UavSlot& s = impl_->uavs.at(uav);
  const btTransform& pose = s.body->getWorldTransform();
  const btVector3 half = static_cast<const btBoxShape*>(s.shape.get())->getHalfExtentsWithMargin();
  const btVector3 row = pose.getBasis().getRow(2);  // z of each body axis
  return double(pose.getOrigin().z()) - (std::abs(double(row.x()) * half.x()) + std::abs(double(row.y()) * half.y()) +
                                         std::abs(double(row.z()) * half.z()));
}

int World::UavCount() const { return static_cast<int>(impl_->uavs.size()); }
double World::time() const { return impl_->t; }
const RunStatus& World::status() const { return impl_->status; }
const WorldConfig& World::config() const { return impl_->config; }

}  // namespace alight::engine
