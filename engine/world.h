// The Bullet world: UAVs from vehicles/ stepped at a fixed 1 ms with rotor forces, the attitude
// loop, gyroscopic terms and ground contact. Bullet stays behind this interface.
#pragma once

#include <limits>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/random.h"
#include "vehicles/flight_controller.h"
#include "vehicles/multicopter.h"

namespace alight::engine {

/// Read-only settings of a world.
struct WorldConfig {
  double dt = 0.001;             ///< [s] physics, motor and attitude-loop step (the paper's 1 ms)
  bool ground_plane = true;      ///< static plane z = 0
  double ground_friction = 0.8;  ///< [-] Coulomb coefficient of the ground and of static boxes
};

/// Where a UAV starts.
struct UavInitialState {
  Eigen::Vector3d p_W{0.0, 0.0, 10.0};              ///< [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();    ///< [m/s]
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();  ///< [rad] (phi, theta, psi)
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();    ///< [rad/s]
  Eigen::VectorXd rpm;                              ///< [rpm] actual motor speeds; empty: hover
};

/// What a UAV is told to do for the next steps: motor speeds directly, or the inner loop's inputs.
struct UavCommand {
  enum class Mode { kMotorSpeeds, kAttitude };
  Mode mode = Mode::kAttitude;
  Eigen::VectorXd rpm_des;             ///< [rpm] kMotorSpeeds, clipped to [0, rpm_max]
  vehicles::AttitudeCommand attitude;  ///< kAttitude

  static UavCommand MotorSpeeds(Eigen::VectorXd rpm) { return {Mode::kMotorSpeeds, std::move(rpm), {}}; }
  static UavCommand Attitude(const vehicles::AttitudeCommand& a) { return {Mode::kAttitude, {}, a}; }
};

/// A UAV's state as read off the world (derived, never stored).
struct UavSnapshot {
  Eigen::Vector3d p_W;      ///< [m] centre of mass
  Eigen::Vector3d v_W;      ///< [m/s]
  Eigen::Quaterniond q_WB;  ///< rotates B into W
  Eigen::Vector3d euler;    ///< [rad] (phi, theta, psi), Z-X-Y order
  Eigen::Vector3d w_B;      ///< [rad/s] (p, q, r)
  Eigen::VectorXd rpm;      ///< [rpm] actual motor speeds
  Eigen::VectorXd rpm_cmd;  ///< [rpm] desired motor speeds of the last step
  /// [m/s^2] specific force in B, what an ideal accelerometer at the centre of mass reads: the rotor
  /// force at the current speeds, drag and the external force, over the mass (contacts left out).
  /// It is the force the next step applies, so (v_W(t + dt) - v_W(t)) / dt = R_WB acc_B + g_W in flight.
  Eigen::Vector3d acc_B = Eigen::Vector3d::Zero();
};

/// Whether the world still steps, and why it stopped.
struct RunStatus {
  bool running = true;
  double t_end = 0.0;  ///< [s] time of the step that ended the run
  std::string reason;  ///< e.g. "uav 0: non-finite position"
};

/// A downward laser rangefinder: a vertical ray (the paper's gimbaled sensor) from the UAV's centre.
struct RangefinderParams {
  double min_range = 0.05;  ///< [m] returns closer than this read as no return
  double max_range = 40.0;  ///< [m]
  double noise_std = 0.0;   ///< [m] Gaussian noise on the range
};

/// A rangefinder reading; `range` is NaN without a return.
struct RangeReading {
  bool valid = false;
  double range = 0.0;  ///< [m] distance to whatever is below
};

class World {
 public:
  explicit World(const WorldConfig& config = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Adds a UAV and returns its index. The model is shared, read-only, by all that use it.
  int AddUav(std::shared_ptr<const vehicles::MulticopterModel> model, const UavInitialState& initial);
  /// A static box [m] (e.g. a building or a deck) with its centre in W, rotated by yaw [rad] about Z_W.
  void AddStaticBox(const Eigen::Vector3d& center_W, const Eigen::Vector3d& half_extents, double yaw = 0.0);

  /// A kinematic box (a carrier's deck) that moves only as SetKinematicPose says; returns its id.
  int AddKinematicBox(const Eigen::Vector3d& half_extents, const Eigen::Vector3d& center_W,
                      const Eigen::Quaterniond& q_W);
  /// Moves a kinematic box to where it is at the end of the next step; Bullet derives the velocities
  /// that contacts see from the change since the last pose (call once every step).
  void SetKinematicPose(int body, const Eigen::Vector3d& center_W, const Eigen::Quaterniond& q_W);
  /// Puts a kinematic box to sleep (out of the Bullet world: nothing touches it, it costs nothing) or
  /// wakes it. Wake it before anything may touch it; SetKinematicPose twice on waking, so that its
  /// velocity is right.
  void SetKinematicAwake(int body, bool awake);
  /// After a step: whether the UAV touches that kinematic box, or the ground plane.
  bool InContact(int uav, int body) const;
  bool TouchesGround(int uav) const;

  /// Takes a UAV out of the simulation (e.g. recovered by the deck crew after landing): it no longer
  /// moves or collides; Uav() keeps returning its last state.
  void Park(int uav);

  void SetCommand(int uav, const UavCommand& command);
  /// A constant external force [N] in W on the UAV's centre of mass (zero by default).
  void SetExternalForce(int uav, const Eigen::Vector3d& force_W);
  /// Air velocity [m/s] in W at the UAV; acts through the linear drag and the rotor drag. Zero by default.
  void SetAirVelocity(int uav, const Eigen::Vector3d& wind_W);

  /// One fixed step of dt. Returns false (and steps nothing) once the run has ended.
  bool Step();

  UavSnapshot Uav(int uav) const;
  /// The UAV's pose and velocity alone, without allocating (for per-step use).
  struct Motion {
    Eigen::Vector3d p_W;  ///< [m]
    Eigen::Vector3d v_W;  ///< [m/s]
    Eigen::Matrix3d R_WB;
  };
  Motion UavMotion(int uav) const;
  /// The rangefinder's reading. surface_z [m]: the height under the UAV of a surface that is not a body of
  /// the world (the sea around a boat), which the ray meets unless a body is nearer; -inf: none.
  RangeReading Range(int uav, const RangefinderParams& params, common::Random* rng,
                     double surface_z = -std::numeric_limits<double>::infinity()) const;
  /// [m] the height of the UAV's lowest point: the lowest corner of its collision box.
  double LowestPoint(int uav) const;
  int UavCount() const;
  double time() const;  ///< [s]
  const RunStatus& status() const;
  const WorldConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace alight::engine
