// The tracker's error by depth or marker size from rendered flights (`alight tracker error`, docs/tracker.md): what
// the tracker fixed against what the oracle's visibility rule counted readable, its pixel error
// against the true projection and its pose's error against the true pad centre, per band.
#pragma once

#include <string>
#include <vector>

#include "render/tracker_model.h"

namespace alight::render {

/// What the bands divide: the pad's depth along the camera's optical axis [m] (about the height over a
/// level pad under a level camera), or the largest whole marker's side by the visibility rule [px]
/// (frames where the rule sees no whole marker are left out).
enum class BandBy { kDepth, kSide };

/// One band [from, to) of depth [m] or side [px], or the whole log (from 0 to infinity).
struct TrackerErrorBand {
  double from = 0.0, to = 0.0;
  int frames = 0;                           ///< frames with the pad in front of the camera
  int rule_marker = 0, rule_colour = 0;     ///< the oracle's rule: a readable marker, the outline only
  int marker = 0, colour = 0, refused = 0;  ///< the tracker: a marker read, a colour fix, no fix
  int agree = 0;                            ///< frames whose tracker fix is of the rule's kind
  int px_frames = 0;                        ///< marker fixes with the truth in the image
  /// [px] the size of the 2-D error |tracked - true| of those (not per axis: an error of sigma per
  /// axis has an RMS size of sqrt(2) sigma); median and p90 by nearest rank
  double px_rms = 0.0, px_median = 0.0, px_p90 = 0.0, px_max = 0.0;
  int pose_frames = 0;                   ///< marker fixes with a pose
  double xy_rms_m = 0.0, z_rms_m = 0.0;  ///< [m] the pose's lateral (x, y) and depth error, RMS
};

/// Bands of `width` (m or px) from 0 up to the last frame's band (empty bands are left out), then the
/// whole log as the last row (`to` infinite). width > 0.
std::vector<TrackerErrorBand> TrackerErrorBands(const std::vector<TrackerSample>& samples, BandBy by, double width);

/// The table, one band a line, with a header; or (json) an array of objects.
std::string TrackerErrorTable(const std::vector<TrackerErrorBand>& bands, BandBy by, bool json);

}  // namespace alight::render
