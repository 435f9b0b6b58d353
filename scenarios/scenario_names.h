// The scenario file's names for the choices it offers (docs/scenario-format.md), one table each, used
// to read the file and to list the names in its messages. The task's observation names are engine's
// (engine::kTaskObservationNames); the ground and the marker dictionaries are strings (engine/scenario.h).
#pragma once

#include <array>

#include "common/enum_names.h"
#include "engine/wind.h"
#include "vehicles/carrier_motion.h"

namespace alight::scenarios {

/// carrier.type: a pad and a moving pad are both engine::CarrierSpec::Kind::kPad (the moving one has a
/// velocity); the file tells them apart to say which keys each takes.
enum class CarrierType { kPad, kMovingPad, kTruck, kBoat };
inline constexpr auto kCarrierTypeNames =
    std::to_array<common::EnumName<CarrierType>>({{CarrierType::kPad, "pad"},
                                                  {CarrierType::kMovingPad, "moving_pad"},
                                                  {CarrierType::kTruck, "truck"},
                                                  {CarrierType::kBoat, "boat"}});

/// carrier.truck.path.type
inline constexpr auto kPathKindNames =
    std::to_array<common::EnumName<vehicles::PathParams::Kind>>({{vehicles::PathParams::Kind::kStraight, "straight"},
                                                                 {vehicles::PathParams::Kind::kArc, "arc"},
                                                                 {vehicles::PathParams::Kind::kPolyline, "polyline"}});

/// carrier.truck.speed.profile
inline constexpr auto kSpeedProfileNames = std::to_array<common::EnumName<vehicles::SpeedProfileParams::Kind>>(
    {{vehicles::SpeedProfileParams::Kind::kConstant, "constant"},
     {vehicles::SpeedProfileParams::Kind::kAccelerate, "accelerate"},
     {vehicles::SpeedProfileParams::Kind::kBrake, "brake"},
     {vehicles::SpeedProfileParams::Kind::kStopAndGo, "stop_and_go"}});

/// wind.mean.profile
inline constexpr auto kWindProfileNames = std::to_array<common::EnumName<engine::MeanWindParams::Profile>>(
    {{engine::MeanWindParams::Profile::kUniform, "uniform"},
     {engine::MeanWindParams::Profile::kPowerLaw, "power_law"},
     {engine::MeanWindParams::Profile::kLogarithmic, "log"}});

/// wind.turbulence.severity
inline constexpr auto kTurbulenceSeverityNames =
    std::to_array<common::EnumName<engine::TurbulenceSeverity>>({{engine::TurbulenceSeverity::kNone, "none"},
                                                                 {engine::TurbulenceSeverity::kLight, "light"},
                                                                 {engine::TurbulenceSeverity::kModerate, "moderate"},
                                                                 {engine::TurbulenceSeverity::kSevere, "severe"},
                                                                 {engine::TurbulenceSeverity::kCustom, "custom"}});

}  // namespace alight::scenarios
