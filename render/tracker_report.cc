// The tracker's error by depth band from the frames of `alight render` logs.
#include "render/tracker_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace alight::render {
namespace {

using engine::FixKind;

// Accumulates one band's frames.
struct BandSums {
  TrackerErrorBand band;
  std::vector<double> px;
  double xy2 = 0.0, z2 = 0.0;

  void Add(const TrackerSample& s) {
    TrackerErrorBand& b = band;
    ++b.frames;
    b.rule_marker += s.oracle_kind == FixKind::kMarker;
    b.rule_colour += s.oracle_kind == FixKind::kColour;
    b.marker += s.tracked_kind == FixKind::kMarker;
    b.colour += s.tracked_kind == FixKind::kColour;
    b.refused += s.tracked_kind == FixKind::kNone;
    b.agree += s.tracked_kind == s.oracle_kind;
    if (s.tracked_kind != FixKind::kMarker) return;
    if (s.error_px.allFinite()) px.push_back(s.error_px.norm());
    if (s.pose_error_m.allFinite()) {
      ++b.pose_frames;
      xy2 += s.pose_error_m.head<2>().squaredNorm();
      z2 += s.pose_error_m.z() * s.pose_error_m.z();
    }
  }

  // The nearest-rank quantile q of the sorted errors.
  double Quantile(double q) const {
    const size_t n = px.size();
    return px[std::min(n - 1, static_cast<size_t>(std::max(0.0, std::ceil(q * n) - 1.0)))];
  }

  TrackerErrorBand Finish() {
    TrackerErrorBand b = band;
    b.px_frames = static_cast<int>(px.size());
    if (!px.empty()) {
      std::sort(px.begin(), px.end());
      double sum2 = 0.0;
      for (double e : px) sum2 += e * e;
      b.px_rms = std::sqrt(sum2 / px.size());
      b.px_median = Quantile(0.5);
      b.px_p90 = Quantile(0.9);
      b.px_max = px.back();
    }
    if (b.pose_frames > 0) {
      b.xy_rms_m = std::sqrt(xy2 / b.pose_frames);
      b.z_rms_m = std::sqrt(z2 / b.pose_frames);
    }
    return b;
  }
};

}  // namespace

std::vector<TrackerErrorBand> TrackerErrorBands(const std::vector<TrackerSample>& samples, BandBy by, double width) {
  std::map<double, BandSums> bands;  // by the band's index
  BandSums all;
  all.band.to = std::numeric_limits<double>::infinity();
  for (const TrackerSample& s : samples) {
    if (!(s.depth_m > 0.0) || !std::isfinite(s.depth_m)) continue;  // behind the camera
    const double key = by == BandBy::kDepth ? s.depth_m : s.oracle_kind == FixKind::kMarker ? s.side_px : 0.0;
    if (!(key > 0.0) || !std::isfinite(key)) continue;
    bands[std::floor(key / width)].Add(s);
    all.Add(s);
  }
  std::vector<TrackerErrorBand> out;
  for (auto& [k, sums] : bands) {
    TrackerErrorBand b = sums.Finish();
    b.from = k * width;
    b.to = (k + 1) * width;
    out.push_back(b);
  }
  out.push_back(all.Finish());
  return out;
}

std::string TrackerErrorTable(const std::vector<TrackerErrorBand>& bands, BandBy by, bool json) {
  std::string s = json ? "[\n" : "";
  if (!json)
    s += std::string(by == BandBy::kDepth ? "depth [m] " : "side [px] ") +
         "    frames  rule: marker colour  tracker: marker colour refused  agree    "
         "px error: rms median  p90    max   pose [cm]: xy rms  z rms\n";
  char b[512];
  for (size_t i = 0; i < bands.size(); ++i) {
    const TrackerErrorBand& r = bands[i];
    const bool whole = std::isinf(r.to);
    const double agree = r.frames ? 100.0 * r.agree / r.frames : 0.0;
    if (json) {
      // No NaN in JSON: a band without marker fixes has null errors.
      auto num = [](bool have, double v) {
        char t[40];
        std::snprintf(t, sizeof(t), "%.6g", v);
        return have ? std::string(t) : std::string("null");
      };
      const bool px = r.px_frames > 0, pose = r.pose_frames > 0;
      std::snprintf(b, sizeof(b),
                    "  {\"%s\": %s, \"%s\": %s, \"frames\": %d, \"rule_marker\": %d, \"rule_colour\": %d, "
                    "\"marker\": %d, \"colour\": %d, \"refused\": %d, \"agree\": %d, \"px_frames\": %d, "
                    "\"px_rms\": %s, \"px_median\": %s, \"px_p90\": %s, \"px_max\": %s, \"pose_frames\": %d, "
                    "\"xy_rms_m\": %s, \"z_rms_m\": %s}%s\n",
                    by == BandBy::kDepth ? "from_m" : "from_px", num(true, r.from).c_str(),
                    by == BandBy::kDepth ? "to_m" : "to_px", whole ? "null" : num(true, r.to).c_str(), r.frames,
                    r.rule_marker, r.rule_colour, r.marker, r.colour, r.refused, r.agree, r.px_frames,
                    num(px, r.px_rms).c_str(), num(px, r.px_median).c_str(), num(px, r.px_p90).c_str(),
                    num(px, r.px_max).c_str(), r.pose_frames, num(pose, r.xy_rms_m).c_str(),
                    num(pose, r.z_rms_m).c_str(), i + 1 < bands.size() ? "," : "");
      s += b;
      continue;
    }
    char range[64];
    const double width = r.to - r.from;
    const int decimals = whole || width >= 0.1 ? 1 : width >= 0.01 ? 2 : 3;  // labels that do not overlap
    if (whole)
      std::snprintf(range, sizeof(range), "all");
    else
      std::snprintf(range, sizeof(range), "%.*f-%.*f", decimals, r.from, decimals, r.to);
    char px[64] = "       -      -      -      -", pose[48] = "        -      -";
    if (r.px_frames > 0)
      std::snprintf(px, sizeof(px), "%7.2f %6.2f %6.2f %6.2f", r.px_rms, r.px_median, r.px_p90, r.px_max);
    if (r.pose_frames > 0) std::snprintf(pose, sizeof(pose), "%9.2f %6.2f", 100 * r.xy_rms_m, 100 * r.z_rms_m);
    std::snprintf(b, sizeof(b), "%-12s %7d  %12d %6d  %15d %6d %7d  %5.1f %%       %s         %s\n", range, r.frames,
                  r.rule_marker, r.rule_colour, r.marker, r.colour, r.refused, agree, px, pose);
    s += b;
  }
  if (json) s += "]\n";
  return s;
}

}  // namespace alight::render
