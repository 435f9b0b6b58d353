// The tracker's accuracy benchmark behind `alight bench tracker`: the pad's pose from rendered frames
// against the camera model's truth, by height from 12 m to 0.3 m, for the shipped nested pad beside
// the single-marker pad (the baseline: the first layout) on the same views.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/scenario.h"
#include "render/render_scene.h"

namespace alight::render {

/// A random view of a pad: the scene and the truth.
struct PadView {
  RenderScene scene;
  Eigen::Vector3d pad_W = Eigen::Vector3d::Zero();  ///< [m] pad centre
  Eigen::Vector3d pad_I = Eigen::Vector3d::Zero();  ///< [m] pad centre in the camera frame
  Eigen::Matrix3d R_WP = Eigen::Matrix3d::Identity();
};

/// A camera at height h [m] above a deck 1 m over the ground (tilted up to 3 deg, any heading), the
/// pad centre at up to `reach` of the half-image from the image centre (beyond 1: partly outside).
PadView RandomPadView(double h, double reach, const engine::CameraSpec& camera, const engine::PadSpec& pad,
                      std::mt19937_64& rng);

struct TrackerBenchRow {
  double height = 0.0;  ///< [m]
  int views = 0;
  // The nested pad (scenarios/library/base.yaml) and the single-marker baseline on the same views.
  int fixes = 0, poses = 0, baseline_fixes = 0;
  double rms_m = 0.0;      ///< [m] horizontal pad-centre error of the poses
  double p95_m = 0.0;      ///< [m]
  double rms_px = 0.0;     ///< [px] pad-centre pixel error of the fixes
  double rms_depth = 0.0;  ///< [m]
  double baseline_rms_px = 0.0;
};

struct TrackerBenchResult {
  std::string platform;
  std::vector<TrackerBenchRow> rows;
};

/// `views` random views per height (the pad centre within half the half-image of the centre), the
/// shipped camera (640x480, 78 deg) and appearance defaults. Sets cv::setNumThreads(1).
TrackerBenchResult RunTrackerBench(int views, std::uint64_t seed = 1);

/// Where the tracker stops reading a marker: one marker on a 1 m pad, seen from a fresh start at the
/// height that makes its side a given number of pixels, by dictionary and by the white margin around
/// it (in cells of the marker: the renderer draws one cell, clipped by the pad's ring).
struct ReadLimitRow {
  std::string dictionary;
  double marker_m = 0.0;      ///< [m] the marker's side on the 1 m pad
  double margin_cells = 0.0;  ///< the white margin between the marker and the ring, in its cells
  static constexpr std::array<double, 7> kEdges = {12, 13, 14, 15, 16, 17, 18};  ///< [px] side bins
  std::array<int, 6> views{}, read{};
};
/// `views` per row, sides uniform in [12, 18) px as the oracle's rule measures them (views it does not
/// count as readable are skipped); the shipped camera; a fresh tracker on each view.
std::vector<ReadLimitRow> RunReadLimitBench(int views, std::uint64_t seed = 2);

}  // namespace alight::render
