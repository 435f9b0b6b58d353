// How the carriers a UAV lands on move: fixed pads, the paper's moving target, trucks on roads and
// boats in waves. Pure kinematics (Eigen only): a carrier's pose is a function of time alone, so the
// engine can drive a kinematic Bullet body with it and any episode can be replayed exactly.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/field_error.h"

namespace alight::vehicles {

/// The deck frame C: origin at the centre of the deck's top surface, X forward, Y left, Z up.
struct CarrierPose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< [m] deck centre, top surface
  Eigen::Quaterniond q_WC = Eigen::Quaterniond::Identity();  ///< rotates C into W
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< [m/s] velocity of the deck centre
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();             ///< [rad/s] angular velocity, in W
};

/// A road: a straight line, a circular arc, or a polyline through waypoints (optionally smoothed into
/// a centripetal Catmull-Rom spline). Positions in the ground plane of W [m].
struct PathParams {
  enum class Kind { kStraight, kArc, kPolyline };
  Kind kind = Kind::kStraight;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  ///< [m] kStraight, kArc
  double heading_deg = 0.0;                         ///< [deg] initial direction of travel, from +X_W toward +Y_W
  double radius = 50.0;                             ///< [m] kArc: > 0 turns left (counter-clockwise), < 0 right
  std::vector<Eigen::Vector2d> waypoints;           ///< kPolyline: at least 2 [m]
  bool spline = true;  ///< kPolyline: smooth through the waypoints; false: straight segments
};

/// Speed along the path over time. The speed never goes below 0; past the end of a polyline the
/// truck stops there.
struct SpeedProfileParams {
  enum class Kind { kConstant, kAccelerate, kBrake, kStopAndGo };
  Kind kind = Kind::kConstant;
  double speed = 5.0;          ///< [m/s] the (initial, for kAccelerate and kBrake) cruise speed
  double target_speed = 10.0;  ///< [m/s] kAccelerate: to this; kBrake: down to this (often 0)
  double accel = 1.0;          ///< [m/s^2] > 0: rate of change for kAccelerate, kBrake, kStopAndGo
  double start_time = 2.0;     ///< [s] kAccelerate, kBrake: when the change begins
  double drive_time = 6.0;     ///< [s] kStopAndGo: time at cruise speed in each cycle
  double stop_time = 3.0;      ///< [s] kStopAndGo: time standing in each cycle (ramps at `accel` between)
};

/// Road-induced deck vibration: a sum of `components` sinusoids per axis, frequencies spread over
/// [frequency_min, frequency_max], phases from the seed; amplitudes scale with speed / reference_speed
/// (no vibration when standing).
struct VibrationParams {
  double heave_amplitude = 0.01;     ///< [m] RMS-ish amplitude at reference_speed
  double roll_amplitude_deg = 0.3;   ///< [deg]
  double pitch_amplitude_deg = 0.3;  ///< [deg]
  double frequency_min = 1.5;        ///< [Hz]
  double frequency_max = 8.0;        ///< [Hz]
  int components = 6;
  double reference_speed = 10.0;  ///< [m/s]
};

struct TruckParams {
  PathParams path;
  SpeedProfileParams speed;
  VibrationParams vibration;
  double deck_height = 1.4;  ///< [m] deck top above the road
};

/// Sea state: a (Pierson-Moskowitz / JONSWAP) spectrum of significant height Hs and peak period Tp,
/// realised as `components` sinusoids with random phases. Waves travel toward `direction_deg` in W.
struct SeaStateParams {
  double significant_wave_height = 1.25;  ///< [m] Hs (sea state 3: 0.5-1.25, 5: 2.5-4)
  double peak_period = 7.5;               ///< [s] Tp
  double gamma = 3.3;                     ///< [-] JONSWAP peak enhancement; 1 = Pierson-Moskowitz
  double direction_deg = 0.0;             ///< [deg] direction the waves travel toward
  int components = 24;
};

/// A boat: constant speed and heading, with heave, roll and pitch driven by the waves at the encounter
/// frequency (deck motion of a hull of the given length and beam; see carrier_motion.cc).
struct BoatParams {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  ///< [m]
  double heading_deg = 0.0;                         ///< [deg]
  double speed = 3.0;                               ///< [m/s] forward, >= 0
  SeaStateParams sea;
  double deck_height = 2.0;  ///< [m] deck top above the mean sea level
  double length = 20.0;      ///< [m] hull length (filters short waves out of pitch and heave)
  double beam = 6.0;         ///< [m] hull beam (filters short waves out of roll)
  double roll_gain = 1.0;    ///< [-] roll angle per wave slope angle (1: the deck follows the slope)
  double pitch_gain = 1.0;   ///< [-]
};

/// A pad that stands still, or the paper's moving target (Fig. 14): a pad on the ground moving at a
/// constant velocity.
struct PadMotionParams {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] pad top centre at t = 0
  double yaw_deg = 0.0;                                ///< [deg]
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< [m/s] ground velocity (zero: fixed)
};

/// The sea a boat rides on: the long-crested waves whose hull-filtered sum moves the deck, as a
/// height field. eta(x, t) = sum a_i cos(w_i t - k_i d.x + eps_i) about the mean level z = 0.
class SeaSurface {
 public:
  struct Wave {
    double omega = 0.0;      ///< [rad/s] w_i
    double k = 0.0;          ///< [rad/m] wave number, w_i^2 / g (deep water)
    double amplitude = 0.0;  ///< [m] a_i
    double phase = 0.0;      ///< [rad] eps_i
  };
  SeaSurface() = default;
  /// `direction_deg`: where the waves travel toward in W.
  SeaSurface(double direction_deg, std::vector<Wave> waves);
  /// [m] the surface's height at xy_W at time t (t < 0 as t = 0, like the deck).
  double Height(const Eigen::Vector2d& xy_W, double t) const;
  /// [m] no crest is higher than this (the sum of the amplitudes): a cheap test before Height().
  double MaxHeight() const { return max_height_; }

 private:
  Eigen::Vector2d direction_ = Eigen::Vector2d::UnitX();
  std::vector<Wave> waves_;
  double max_height_ = 0.0;
};

/// A carrier's motion, compiled once (spline tables, drawn phases) and then read-only: At(t) is a pure
/// function of t, safe to call from many threads.
class CarrierMotion {
 public:
  virtual ~CarrierMotion() = default;
  /// The deck pose and its velocities at time t >= 0 [s].
  virtual CarrierPose At(double t) const = 0;
  /// The sea under a floating carrier (the waves that move it); nullptr on land, where the ground is
  /// the plane z = 0.
  virtual const SeaSurface* sea() const { return nullptr; }
};

/// The first rule the parameters break ("field (value) rule"), or nullopt. The Make* functions
/// below throw std::invalid_argument with the same common::FieldError::Message().
std::optional<common::FieldError> Validate(const PadMotionParams& params);
/// As above, for a truck (path, speed profile, vibration, deck height).
std::optional<common::FieldError> Validate(const TruckParams& params);
/// As above, for a boat and its sea state.
std::optional<common::FieldError> Validate(const BoatParams& params);

/// A fixed or constant-velocity pad; throws std::invalid_argument for non-finite values.
/// All carriers hold their t = 0 pose for t < 0.
std::unique_ptr<CarrierMotion> MakePadMotion(const PadMotionParams& params);
/// Throws std::invalid_argument naming the field for bad parameters (e.g. a polyline of one point).
std::unique_ptr<CarrierMotion> MakeTruckMotion(const TruckParams& params, std::uint64_t seed);
/// Throws std::invalid_argument naming the field for bad parameters; `seed` draws the wave phases.
std::unique_ptr<CarrierMotion> MakeBoatMotion(const BoatParams& params, std::uint64_t seed);

/// Distance along the path [m] after t [s] of the speed profile (the integral of the speed).
double PathDistance(const SpeedProfileParams& profile, double t);
/// Speed [m/s] of the profile at t [s].
double PathSpeed(const SpeedProfileParams& profile, double t);

/// The spectrum [m^2 s/rad] of the sea state at omega [rad/s] (its integral is Hs^2 / 16).
double WaveSpectrum(const SeaStateParams& sea, double omega);

}  // namespace alight::vehicles
