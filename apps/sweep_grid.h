// The sweep file of `alight sweep` (docs/scaling.md): one alight command, its fixed arguments, and a
// grid of options whose every combination is one point of the sweep.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace alight::apps {

struct SweepGrid {
  std::string source;             ///< the file
  std::string command;            ///< train or eval
  std::vector<std::string> args;  ///< the arguments every point shares
  /// The grid, in file order: option (e.g. "--seed", or "--set lr_actor" for --set lr_actor=VALUE) and
  /// its values.
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  std::string out;  ///< the sweep's folder (relative paths: to the current directory)
};

/// One point: its values (one per axis, in axis order) and its full argument list.
struct SweepPoint {
  int index = 0;
  std::vector<std::string> values;
  std::vector<std::string> args;  ///< command, then the arguments, then the point's own output option
  std::string dir;                ///< out/point_NNN
};

/// Reads a sweep file; throws common::InputError "FILE:LINE: key (value) rule".
SweepGrid LoadSweepGrid(const std::string& path);
/// Every point of the grid, the last axis varying fastest.
std::vector<SweepPoint> SweepPoints(const SweepGrid& grid);

}  // namespace alight::apps
