// The vehicle file (YAML, docs/vehicles.md): read, validate with file:line messages, compile.
#pragma once

#include <memory>
#include <string>

#include "vehicles/multicopter.h"

namespace alight::scenarios {

/// Parses and validates a vehicle file's text; throws common::InputError naming `source`, the line,
/// the key, the value and the rule.
vehicles::MulticopterParams ParseVehicle(const std::string& text, const std::string& source);

/// The vehicle file's text for `params` (every key, numbers in shortest round-trip form), so that
/// ParseVehicle(EmitVehicle(p)) == p. `comment` (may be empty) goes first, each line behind "# ".
std::string EmitVehicle(const vehicles::MulticopterParams& params, const std::string& comment = "");

/// Reads PATH, or a shipped vehicle by name ("paper-quad" finds vehicles/paper-quad.yaml).
vehicles::MulticopterParams LoadVehicle(const std::string& path_or_name);

/// LoadVehicle, then Compile: the read-only model that worlds share.
std::shared_ptr<const vehicles::MulticopterModel> LoadVehicleModel(const std::string& path_or_name);

/// Where a shipped vehicle lives, or `path_or_name` itself when that is a file.
std::string ResolveVehiclePath(const std::string& path_or_name);

}  // namespace alight::scenarios
