// Multicopter parameters (the vehicle file), their validation, and the compiled read-only model.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/enum_names.h"
#include "common/field_error.h"

namespace alight::vehicles {

inline constexpr double kGravity = 9.81;  ///< [m/s^2]

/// Rotor layouts. The named frames are shorthands for `kCustom` rotor lists (see RotorLayout()).
enum class FrameType { kPlus, kX, kHexaX, kCustom };
inline constexpr auto kFrameTypeNames = std::to_array<common::EnumName<FrameType>>(
    {{FrameType::kPlus, "plus"}, {FrameType::kX, "x"}, {FrameType::kHexaX, "hexa_x"}, {FrameType::kCustom, "custom"}});

/// By kFrameTypeNames; nullopt for anything else.
std::optional<FrameType> ParseFrameType(const std::string& name);
std::string FrameTypeName(FrameType frame);

/// One rotor. `spin` is +1 where the rotor's reaction moment on the body is along +Z_B.
struct Rotor {
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  ///< [m] rotor hub in B, from the centre of mass
  int spin = 1;                                   ///< +1 or -1
};

/// One PID channel of the attitude loop, acting on an angle error [rad] and giving [rpm].
struct PidGains {
  double kp = 0.0;         ///< [rpm/rad]
  double ki = 0.0;         ///< [rpm/(rad s)]
  double kd = 0.0;         ///< [rpm/(rad/s)], on the measured body rate
  double i_limit = 0.0;    ///< [rpm] bound on |ki * integral|
  double out_limit = 0.0;  ///< [rpm] bound on the channel's output; 0: none
};

/// Inner loop (paper Fig. 2) and the outer altitude/heading loop the paper keeps. The defaults are
/// the paper-quad's tuning (docs/vehicles.md); other airframes need their own.
struct ControllerParams {
  PidGains roll{160.0, 10.0, 36.0, 40.0, 0.0};
  PidGains pitch{160.0, 10.0, 36.0, 40.0, 0.0};
  PidGains yaw{1000.0, 20.0, 200.0, 200.0, 800.0};
  double climb_kp = 800.0;       ///< [rpm/(m/s)] climb-rate error to delta omega_F
  double climb_ki = 40.0;        ///< [rpm/m] integral of climb-rate error
  double climb_i_limit = 300.0;  ///< [rpm]
  double altitude_kp = 1.0;      ///< [1/s] altitude error to climb-rate correction
  double max_tilt_deg = 30.0;    ///< [deg] commanded roll and pitch are clipped to this
};

/// The vehicle file, in SI units (rotor speeds in rpm, as the paper's constants want).
struct MulticopterParams {
  std::string name = "unnamed";
  FrameType frame = FrameType::kPlus;
  double mass = 0.5;                                      ///< [kg]
  double arm_length = 0.1;                                ///< [m] l, centre of mass to hub
  Eigen::Vector3d inertia{3.0e-4, 3.0e-4, 6.0e-4};        ///< [kg m^2] Ixx, Iyy, Izz
  double k_thrust = 6.11e-8;                              ///< [N/rpm^2] k_F
  double k_moment = 1.5e-9;                               ///< [N m/rpm^2] k_M
  double motor_gain = 20.0;                               ///< [1/s] k_m
  double rpm_min = 1200.0;                                ///< [rpm] lowest speed in flight
  double rpm_max = 7800.0;                                ///< [rpm]
  Eigen::Vector3d drag_linear = Eigen::Vector3d::Zero();  ///< [N/(m/s)] per body axis, air-relative
  /// [N/(rpm m/s)] k_D of the rotor drag (H-force): each rotor's in-plane force -k_D w_i v_perp at its hub
  /// (RotorDragWrench in rigid_body.h); 0: none
  double rotor_drag = 0.0;
  double hub_height = 0.0;    ///< [m] rotor hubs above the centre of mass along Z_B (added to each rotor's z)
  std::vector<Rotor> rotors;  ///< only for FrameType::kCustom
  ControllerParams controller;
};

/// The rotors of a named frame (arm_length from the centre, numbered counter-clockwise seen from
/// above, odd rotors spin +1), or `params.rotors` for a custom frame.
///  plus:   1 on +X_B, 2 on +Y_B, 3 on -X_B, 4 on -Y_B (paper equations 3 and 8).
///  x:      1 at +45 deg (front left), then 135, 225, 315 deg.
///  hexa_x: 1 at +30 deg (front left), then every 60 deg.
std::vector<Rotor> RotorLayout(const MulticopterParams& params);

/// The first rule the parameters break, or nullopt.
std::optional<common::FieldError> Validate(const MulticopterParams& params);

/// The compiled, read-only vehicle: parameters plus what is derived from them once.
/// Shared by any number of worlds and threads.
struct MulticopterModel {
  MulticopterParams params;
  std::vector<Rotor> rotors;
  /// Mixer (generalised equation 8): desired omega_i = omega_h + dF + roll_i*dPhi + pitch_i*dTheta
  /// + spin_i*dPsi. roll_i = y_i/l and pitch_i = -x_i/l, so the plus frame gets equation (8).
  Eigen::MatrixX4d mixer;  ///< rows: rotors; columns: dF, dPhi, dTheta, dPsi
  double hover_rpm = 0.0;  ///< [rpm] omega_h = sqrt(m g / (n k_F))

  int RotorCount() const { return static_cast<int>(rotors.size()); }
};

/// Validates and compiles; throws std::invalid_argument with common::FieldError::Message() on bad input.
MulticopterModel Compile(const MulticopterParams& params);

}  // namespace alight::vehicles
