// The tracker error model's fit: the render logs' frames, a non-negative least-squares law, miss rates.
#include "render/tracker_model.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>

#include <Eigen/Dense>

#include "common/csv.h"
#include "common/input_error.h"
#include "engine/appearance.h"
#include "engine/pad_fix.h"

namespace alight::render {
namespace {

constexpr double kModelSidePx = 12.0;   // the size term is given at a 12 px marker (TrackerErrorModel)
constexpr double kMaxErrorPx = 10.0;    // larger errors are mismatches, not noise: left out of the law
constexpr int kMinClippedFrames = 100;  // the depth law's clip term from this many frames with a clipped white
const char* const kColumns[] = {"oracle_dx_px", "oracle_dy_px",   "track_dx_px",    "track_dy_px", "track_fix",
                                "oracle_fix",   "marker_side_px", "view_angle_deg", "true_x_m",    "true_y_m",
                                "true_z_m",     "track_x_m",      "track_y_m",      "track_z_m"};

// The depth law: the side's error against (1, clip share) by least squares, the clip's coefficient
// kept non-negative (else the mean alone), and the RMS of the residual as depth_px.
void FitDepthLaw(const std::vector<Eigen::Vector2d>& rows, engine::TrackerErrorModel* m) {
  if (rows.empty()) return;
  const double n = static_cast<double>(rows.size());
  double sc = 0, se = 0, scc = 0, sce = 0;
  for (const Eigen::Vector2d& r : rows) sc += r[0], se += r[1], scc += r[0] * r[0], sce += r[0] * r[1];
  // The clip's term needs frames that clip, and enough of them to spread: else the mean alone (a
  // handful of clipped frames could make any slope, and one beyond the loader's range).
  int clipped = 0;
  for (const Eigen::Vector2d& r : rows) clipped += r[0] > 0;
  const double var_c = scc - sc * sc / n;
  double slope = clipped >= kMinClippedFrames && var_c > 1e-6 * n ? (sce - sc * se / n) / var_c : 0.0;
  if (slope < 0 || slope > 100) slope = 0;
  const double bias = (se - slope * sc) / n;
  double res2 = 0;
  for (const Eigen::Vector2d& r : rows) res2 += std::pow(r[1] - bias - slope * r[0], 2);
  m->depth_bias_px = bias;
  m->depth_clip_px = slope;
  m->depth_px = std::sqrt(res2 / n);
}

}  // namespace

std::vector<TrackerSample> ReadTrackerSamples(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw common::InputError(path + ": cannot be opened");
  std::string line;
  if (!std::getline(in, line)) throw common::InputError(path + ": empty (no header)");
  const std::vector<std::string> header = common::SplitCsvLine(line);
  std::map<std::string, size_t> column;
  for (size_t i = 0; i < header.size(); ++i) column[common::Trim(header[i])] = i;
  std::vector<size_t> at;
  for (const char* c : kColumns) {
    if (!column.count(c))
      throw common::InputError(path + ": column " + c + " is missing (a log.csv of `alight render` is expected)");
    at.push_back(column[c]);
  }
  // The pad's white (from alight render of 2026-12 on): optional, older logs read as unclipped.
  const auto white_at = column.find("pad_white");
  std::vector<TrackerSample> samples;
  std::vector<double> v(at.size()), last;
  for (int row = 2; std::getline(in, line); ++row) {
    const std::vector<std::string> cells = common::SplitCsvLine(line);
    for (size_t k = 0; k < at.size(); ++k) {
      const std::string cell = at[k] < cells.size() ? common::Trim(cells[at[k]]) : "";
      if (cell.empty() || cell == "nan") {
        v[k] = std::numeric_limits<double>::quiet_NaN();
      } else if (!common::ParseDouble(cell, &v[k])) {
        throw common::InputError(path + ":" + std::to_string(row) + ": " + kColumns[k] + " (" + cell +
                                 ") is not a number");
      }
    }
    // A frame lasts several log rows: count it once (the first row with no frame yet has NaN fixes).
    if (std::isnan(v[4]) || std::isnan(v[5])) continue;
    for (int k : {4, 5})
      if (v[k] != 0.0 && v[k] != 1.0 && v[k] != 2.0)
        throw common::InputError(path + ":" + std::to_string(row) + ": " + kColumns[k] + " (" +
                                 common::Trim(cells[at[k]]) + ") must be 0 (none), 1 (marker) or 2 (colour)");
    bool same = last.size() == v.size();
    for (size_t k = 0; same && k < v.size(); ++k) same = v[k] == last[k] || (std::isnan(v[k]) && std::isnan(last[k]));
    last = v;
    if (same) continue;
    TrackerSample s;
    s.side_px = std::isnan(v[6]) ? 0.0 : v[6];
    s.tan_view = std::isnan(v[7]) ? 0.0 : std::tan(v[7] * M_PI / 180.0);
    s.oracle_kind = static_cast<engine::FixKind>(static_cast<int>(v[5]));
    s.tracked_kind = static_cast<engine::FixKind>(static_cast<int>(v[4]));
    if (s.tracked_kind != engine::FixKind::kNone && !std::isnan(v[0]) && !std::isnan(v[2]))
      s.error_px = {v[2] - v[0], v[3] - v[1]};
    if (v[10] > 0) s.depth_m = v[10];
    s.pose_error_m = Eigen::Vector3d(v[11] - v[8], v[12] - v[9], v[13] - v[10]);  // NaN without a pose
    if (white_at != column.end() && white_at->second < cells.size()) {
      const std::string cell = common::Trim(cells[white_at->second]);
      if (!cell.empty() && cell != "nan" && !common::ParseDouble(cell, &s.white))
        throw common::InputError(path + ":" + std::to_string(row) + ": pad_white (" + cell + ") is not a number");
    }
    samples.push_back(s);
  }
  return samples;
}

TrackerFit FitTrackerError(const std::vector<TrackerSample>& samples) {
  TrackerFit fit;
  fit.frames = static_cast<int>(samples.size());
  engine::TrackerErrorModel& m = fit.model;
  m = engine::TrackerErrorModel{};
  // The law: rows (1, (12/side)^2, tan^2) against e^2, one row per axis.
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> targets;
  double sum2 = 0.0;
  std::vector<Eigen::Vector2d> depth_rows;  // (clip share, the side's error)
  std::array<int, 4> misses{};
  for (const TrackerSample& s : samples) {
    if (!s.oracle_marker()) continue;
    int bin = -1;
    for (int k = 0; k < 4; ++k)
      if (s.side_px >= m.miss_side_px[k]) bin = k;
    if (bin >= 0) {
      ++fit.bin_frames[bin];
      misses[bin] += !s.tracked_marker();
    }
    if (!s.in_law || !s.tracked_marker() || !(s.error_px.cwiseAbs().maxCoeff() <= kMaxErrorPx) || s.side_px <= 0)
      continue;
    ++fit.error_frames;
    fit.max_px = std::max(fit.max_px, s.error_px.cwiseAbs().maxCoeff());
    const Eigen::Vector3d x(1.0, std::pow(kModelSidePx / s.side_px, 2), s.tan_view * s.tan_view);
    for (int a = 0; a < 2; ++a) {
      rows.push_back(x);
      targets.push_back(s.error_px[a] * s.error_px[a]);
      sum2 += s.error_px[a] * s.error_px[a];
    }
    // The depth's error as an error of the marker's side (depth from the apparent size).
    const double side_error = s.pose_error_m.z() * s.side_px / s.depth_m;
    if (std::isfinite(side_error) && s.depth_m > 0 && std::abs(side_error) <= kMaxErrorPx)
      depth_rows.emplace_back(std::isnan(s.white) ? 0.0 : engine::ClipShare(s.white), side_error);
  }
  fit.depth_frames = static_cast<int>(depth_rows.size());
  FitDepthLaw(depth_rows, &m);
  for (int k = 0; k < 4; ++k) m.miss_rate[k] = fit.bin_frames[k] > 0 ? double(misses[k]) / fit.bin_frames[k] : 0.0;
  if (rows.empty()) return fit;
  fit.rms_px = std::sqrt(sum2 / rows.size());
  // Non-negative least squares over three coefficients: the best of the subsets whose solution is
  // non-negative (at most 8 small solves).
  Eigen::MatrixXd X(rows.size(), 3);
  Eigen::VectorXd y(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) X.row(i) = rows[i].transpose(), y[i] = targets[i];
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  double best_cost = y.squaredNorm();
  for (int mask = 1; mask < 8; ++mask) {
    std::vector<int> use;
    for (int j = 0; j < 3; ++j)
      if (mask & (1 << j)) use.push_back(j);
    Eigen::MatrixXd A(X.rows(), use.size());
    for (size_t j = 0; j < use.size(); ++j) A.col(j) = X.col(use[j]);
    const Eigen::VectorXd c = A.colPivHouseholderQr().solve(y);
    if ((c.array() < 0).any()) continue;
    const double cost = (A * c - y).squaredNorm();
    if (cost >= best_cost) continue;
    best_cost = cost;
    best.setZero();
    for (size_t j = 0; j < use.size(); ++j) best[use[j]] = c[j];
  }
  m.base_px = std::sqrt(best[0]);
  m.size_px = std::sqrt(best[1]);
  m.angle_px = std::sqrt(best[2]);
  return fit;
}

std::string TrackerErrorYaml(const TrackerFit& fit, const std::string& made_by) {
  const engine::TrackerErrorModel& m = fit.model;
  char b[1024];
  std::snprintf(
      b, sizeof(b),
      "# The oracle's model of the rendered tracker's error (docs/tracker.md): pixel sigma per axis\n"
      "# sqrt(base^2 + (size x 12 px / side)^2 + (angle x tan(view))^2), the pose's depth error\n"
      "# z (depth_bias_px + depth_clip_px x the pad white's clip share) / side with sigma z depth_px / side,\n"
      "# and the share of frames whose readable marker (side in\n"
      "# [miss_side_px[k], miss_side_px[k+1]) px) the tracker missed.\n"
      "# %d frames, %d in the error law (a readable and a read marker, not --miss-only; RMS %.3f px per "
      "axis, largest %.2f px), %d with a pose in the depth law;\n"
      "# frames per side bin: %d, %d, %d, %d.\n",
      fit.frames, fit.error_frames, fit.rms_px, fit.max_px, fit.depth_frames, fit.bin_frames[0], fit.bin_frames[1],
      fit.bin_frames[2], fit.bin_frames[3]);
  std::string out = b;
  // made_by may be long (every log's path) and hold quotes: a YAML double-quoted string of any length.
  out += "made_by: \"";
  for (const char c : made_by) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {  // control characters as YAML's \xNN
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(c));
      out += hex;
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += "\"\n";
  std::snprintf(b, sizeof(b),
                "frames: %d\n"
                "tracker_error:\n"
                "  base_px: %.4f\n"
                "  size_px: %.4f\n"
                "  angle_px: %.4f\n"
                "  depth_px: %.4f\n"
                "  depth_bias_px: %.4f\n"
                "  depth_clip_px: %.4f\n"
                "  miss_side_px: [%g, %g, %g, %g]\n"
                "  miss_rate: [%.4f, %.4f, %.4f, %.4f]\n",
                fit.frames, m.base_px, m.size_px, m.angle_px, m.depth_px, m.depth_bias_px, m.depth_clip_px,
                m.miss_side_px[0], m.miss_side_px[1], m.miss_side_px[2], m.miss_side_px[3], m.miss_rate[0],
                m.miss_rate[1], m.miss_rate[2], m.miss_rate[3]);
  return out + b;
}

}  // namespace alight::render
