// The pad tracker (tracker.h, docs/tracker.md): the pad's ArUco marker with edge-fitted sub-pixel
// corners, an orange-ring colour fallback, and a search region around the previous detection.
#include "render/tracker.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/camera.h"
#include "render/aruco_dictionary.h"
#include "render/rectifier.h"

namespace alight::render {
namespace {

// Marker search.
constexpr double kMinMarkerSidePx = 12.0;  // [px] smallest marker side searched for
// Corner refinement: a line fitted to each outer edge of the marker.
constexpr double kEdgeSpanStart = 0.15;   // edge samples from 15 % to 85 % of each side (not the corners)
constexpr double kEdgeSearchCells = 0.6;  // [cells] searched across the edge, each way
constexpr double kEdgeSearchMinPx = 1.5;  // [px] its bounds
constexpr double kEdgeSearchMaxPx = 16.0;
constexpr double kEdgeStepPx = 0.25;              // [px] sampling step across the edge
constexpr double kEdgeMinContrast = 12.0;         // [grey levels per px] weaker edge samples are dropped
constexpr double kEdgeCentroidFloor = 0.1;        // the step's centroid: the differences above this x their peak
constexpr double kEdgeCentroidMinMarginPx = 2.5;  // [px] the thinnest white margin for a centroid (else a parabola)
constexpr int kEdgeMinSamples = 5;                // per side, else cv::cornerSubPix ...
constexpr double kCornerWindowCells = 0.25;       // ... with a half-window of this many cells (2-5 px)

// Continuity: the search region around the previous box.
constexpr double kRoiScale = 2.5;             // region side over the previous box side
constexpr int kRoiMinMarginPx = 24;           // [px] at least this much around the previous box
constexpr double kRoiMinSideFraction = 0.25;  // markers smaller than this x the previous box are not sought
constexpr int kRoiHalfResolutionBoxPx = 96;   // [px] previous box at least this big: search at half resolution
// [px] pixels read around the search region: the edge fit's reach beyond a marker's edge
// (kEdgeSearchMaxPx and the bilinear sample's pixel); cv::cornerSubPix is confined to them (readable).
constexpr int kRoiReadMarginPx = 32;

// Colour fallback: the orange ring (OpenCV HSV: hue 0-180, saturation and value 0-255).
constexpr int kHueMin = 5, kHueMax = 25;    // orange: BGR (0, 128, 255) is 15, the renderer's (0, 110, 255) 13
constexpr int kSatMin = 90;                 // haze and glare lower it; grass, asphalt, water are below
constexpr int kValMin = 40;                 // dusk (0.3x light) keeps the ring at V ~75
constexpr double kMinColourAreaPx = 80.0;   // [px^2] hull area of the smallest pad accepted
constexpr double kMaxRingFill = 0.9;        // ring pixels over hull area: a solid orange blob is no ring
constexpr double kMaxAspect = 3.0;          // minAreaRect's long side over short side (pad in full view)
constexpr double kMaxAspectAtBorder = 8.0;  // ... and cut by the image border
constexpr double kMinSolidity = 0.8;        // outer contour area over hull area (pad in full view)
constexpr double kWhiteOverRing = 1.08;     // the white square is this much brighter (grey) than the ring
constexpr double kMinWhiteShare = 0.05;     // ... in at least this share of the hull's non-orange pixels
constexpr int kBorderTouchPx = 2;           // [px] hull this close to the image border: partly outside

// Confidence: a marker detection is in [0.7, 1], a colour detection in (0, 0.5].
constexpr double kMarkerConfidenceMin = 0.7;
constexpr double kMarkerFullConfidenceSidePx = 48.0;  // [px] size term saturates here
constexpr double kColourConfidenceMax = 0.5;
constexpr double kColourFullConfidenceSidePx = 40.0;  // [px] sqrt(hull area) where the size term saturates

// Pose: corners are this good at best (the edge fit's accuracy on clean images, docs/tracker.md).
constexpr double kMinCornerSigmaPx = 0.1;  // [px]
// [px] RMS reprojection residual above which a pose is not trusted: with several markers the largest is
// then tried alone, and a single marker's corners that far from any square's image are refused (a
// corner pulled by blur or a neighbour; measured residuals of good poses are 0.02-0.5 px).
constexpr double kMaxReprojectionPx = 1.0;
constexpr double kColourSigmaPx = 1.0;  // [px] the ring's centre (quadrilateral fit), far range

cv::Ptr<cv::aruco::Dictionary> LookUpDictionary(const std::string& name) {
  if (cv::Ptr<cv::aruco::Dictionary> d = FindArucoDictionary(name)) return d;
  throw std::invalid_argument("PadTracker: unknown ArUco dictionary \"" + name +
                              "\" (known: " + ArucoDictionaryNames() + ")");
}

double Distance(const cv::Point2f& a, const cv::Point2f& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The intersection of the quadrilateral's diagonals (p0-p2, p1-p3): the projection of the square's
// centre under any perspective. Falls back to the mean for a degenerate quadrilateral.
cv::Point2d DiagonalIntersection(const std::array<cv::Point2f, 4>& p) {
  const cv::Point2d a = p[0], b = p[2], c = p[1], d = p[3];
  const cv::Point2d r = b - a, s = d - c;
  const double denom = r.x * s.y - r.y * s.x;
  const cv::Point2d mean = (a + b + c + d) * 0.25;
  if (std::abs(denom) < 1e-9) return mean;
  const double t = ((c - a).x * s.y - (c - a).y * s.x) / denom;
  if (t < 0.0 || t > 1.0) return mean;  // not convex: no proper diagonal intersection
  return a + r * t;
}

// Bilinear grey level at (x, y), clamped to the image.
double SampleGrey(const cv::Mat& g, double x, double y) {
  x = std::clamp(x, 0.0, g.cols - 1.0);
  y = std::clamp(y, 0.0, g.rows - 1.0);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, g.cols - 1), y1 = std::min(y0 + 1, g.rows - 1);
  const double fx = x - x0, fy = y - y0;
  const uchar* r0 = g.ptr<uchar>(y0);
  const uchar* r1 = g.ptr<uchar>(y1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x1]);
}

// The black-to-white step across an edge near base along the outward normal n, searched steps x
// kEdgeStepPx each way: its offset along n [px]. With reach_px > 0, the centroid of the rising grey
// differences above kEdgeCentroidFloor x their peak, contiguous with it and within reach_px of it,
// less that floor; else (a margin too thin for a centroid) the vertex of a parabola through the peak.
// None when the largest difference is at the search's end or below kEdgeMinContrast. diff: scratch of
// at least 2 steps + 1.
std::optional<double> EdgeStep(const cv::Mat& grey, const cv::Point2d& base, const cv::Point2d& n, int steps,
                               double reach_px, std::vector<double>* diff_out) {
  std::vector<double>& diff = *diff_out;
  int best = -1;
  for (int j = -steps; j <= steps; ++j) {
    const cv::Point2d q = base + n * (j * kEdgeStepPx);
    diff[j + steps] =
        SampleGrey(grey, q.x + 0.5 * n.x, q.y + 0.5 * n.y) - SampleGrey(grey, q.x - 0.5 * n.x, q.y - 0.5 * n.y);
    if (best < 0 || diff[j + steps] > diff[best]) best = j + steps;
  }
  if (best <= 0 || best >= 2 * steps || diff[best] < kEdgeMinContrast) return std::nullopt;
  const int reach = static_cast<int>(reach_px / kEdgeStepPx);
  if (reach < 1) {
    const double dm = diff[best - 1], d0 = diff[best], dp = diff[best + 1];
    const double curvature = dm - 2 * d0 + dp;
    return (best - steps + (curvature < 0 ? 0.5 * (dm - dp) / curvature : 0.0)) * kEdgeStepPx;
  }
  const double floor = kEdgeCentroidFloor * diff[best];
  int lo = best, hi = best;
  while (lo > std::max(0, best - reach) && diff[lo - 1] > floor) --lo;
  while (hi < std::min(2 * steps, best + reach) && diff[hi + 1] > floor) ++hi;
  double weight = 0.0, moment = 0.0;
  for (int j = lo; j <= hi; ++j) {
    weight += diff[j] - floor;
    moment += (diff[j] - floor) * j;
  }
  return (moment / weight - steps) * kEdgeStepPx;
}

// Sub-pixel corners of a marker: along each side (away from the corners) the black-to-white step of
// the marker's outer edge is found across the side (the centroid of the rising grey differences around
// their peak), a line is fitted to those points, and the corners are the intersections of adjacent lines.
// The centroid, not a parabola through the peak: the differences of a bilinear profile are piecewise
// linear between pixel centres, and a parabola's vertex on them locks toward the pixel grid (up to
// 0.35 px off on an edge along a pixel row or column, where every sample of a side errs alike; a side
// across the grid averages it out). The centroid of an area-sampled step is its position.
// An edge is straight over its whole length, so this uses many pixels and none of the marker's inner
// cells or of the pad's ring beyond the thin white margin (which pull a corner detector's window).
// Returns false (corners unchanged) where a side has too few clear edge samples.
bool RefineCornersByEdges(const cv::Mat& grey, double cell, double margin_px, std::array<cv::Point2f, 4>* corners) {
  const std::array<cv::Point2f, 4>& c = *corners;
  const cv::Point2d centre = cv::Point2d(c[0] + c[1] + c[2] + c[3]) * 0.25;
  const double range = std::clamp(kEdgeSearchCells * cell, kEdgeSearchMinPx, kEdgeSearchMaxPx);
  const int steps = static_cast<int>(std::ceil(range / kEdgeStepPx));
  // Half the white margin: the centroid's window stops short of the margin's far edge (white to the
  // ring or to another marker's cells), whose falling step would pull it inward.
  const double reach = margin_px >= kEdgeCentroidMinMarginPx ? 0.5 * margin_px : 0.0;
  // The second, centred search needs only the window and a pixel more.
  const int recentred_steps = std::min(steps, static_cast<int>(std::ceil((reach + 1.0) / kEdgeStepPx)));
  std::array<cv::Point2d, 4> line_point, line_dir;
  std::vector<cv::Point2f> edge;
  std::vector<double> diff(2 * steps + 1);
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a = c[k], b = c[(k + 1) % 4];
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    if (length < 1.0) return false;
    const cv::Point2d u = (b - a) / length;
    cv::Point2d n(-u.y, u.x);
    if (n.dot(0.5 * (a + b) - centre) < 0) n = -n;  // outward: black inside, white outside
    const int samples = std::clamp(static_cast<int>(length / 1.5), 8, 48);
    edge.clear();
    for (int i = 0; i < samples; ++i) {
      const double t = kEdgeSpanStart + (1.0 - 2.0 * kEdgeSpanStart) * i / (samples - 1);
      const cv::Point2d base = a + (b - a) * t;
      const std::optional<double> first = EdgeStep(grey, base, n, steps, reach, &diff);
      if (!first) continue;  // no clear step inside
      // The centroid twice: the second search centred on the first, so that it holds the whole step (a
      // step cut by the search's end pulls its centroid toward the search's centre).
      // It stays inside the pixels read around the search region (kRoiReadMarginPx).
      const int room = static_cast<int>((kRoiReadMarginPx - 1.5 - std::abs(*first)) / kEdgeStepPx);
      const int second_steps = std::min(recentred_steps, room);
      const std::optional<double> second = reach > 0.0 && second_steps >= 2
                                               ? EdgeStep(grey, base + n * *first, n, second_steps, reach, &diff)
                                               : std::nullopt;
      const cv::Point2d q = base + n * (*first + second.value_or(0.0));
      edge.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
    }
    if (static_cast<int>(edge.size()) < kEdgeMinSamples) return false;
    cv::Vec4f line;
    cv::fitLine(edge, line, cv::DIST_HUBER, 0, 0.01, 0.01);
    line_dir[k] = {line[0], line[1]};
    line_point[k] = {line[2], line[3]};
  }
  std::array<cv::Point2f, 4> refined;
  for (int k = 0; k < 4; ++k) {
    // Corner k joins side k - 1 (corner k-1 to k) and side k (corner k to k+1).
    const int m = (k + 3) % 4;
    const cv::Point2d d1 = line_dir[m], d2 = line_dir[k], w = line_point[k] - line_point[m];
    const double denom = d1.x * d2.y - d1.y * d2.x;
    if (std::abs(denom) < 1e-6) return false;
    const double t = (w.x * d2.y - w.y * d2.x) / denom;
    const cv::Point2d q = line_point[m] + d1 * t;
    if (std::hypot(q.x - c[k].x, q.y - c[k].y) > 0.5 * cell + 1.0) return false;  // wandered off
    refined[k] = cv::Point2f(static_cast<float>(q.x), static_cast<float>(q.y));
  }
  *corners = refined;
  return true;
}

// The search region: the previous box scaled about its centre, with a minimum margin, clamped.
cv::Rect SearchRegion(const cv::Rect& box, const cv::Rect& image) {
  const double cx = box.x + 0.5 * box.width, cy = box.y + 0.5 * box.height;
  const double hw = std::max(0.5 * kRoiScale * box.width, 0.5 * box.width + kRoiMinMarginPx);
  const double hh = std::max(0.5 * kRoiScale * box.height, 0.5 * box.height + kRoiMinMarginPx);
  const cv::Rect roi(cv::Point(static_cast<int>(std::floor(cx - hw)), static_cast<int>(std::floor(cy - hh))),
                     cv::Point(static_cast<int>(std::ceil(cx + hw)), static_cast<int>(std::ceil(cy + hh))));
  return roi & image;
}

// A contour of the ring mask as FindColour tests it: its bounding box, convex hull and the hull's moments
// (m00: the hull's area), and whether it touches the image border (the pad partly outside).
struct RingCandidate {
  cv::Rect bound;
  std::vector<cv::Point> hull;
  cv::Moments moments;
  bool at_border = false;
};

bool TouchesBorder(const cv::Rect& bound, const cv::Rect& image) {
  return bound.x <= kBorderTouchPx || bound.y <= kBorderTouchPx ||
         bound.x + bound.width >= image.width - kBorderTouchPx ||
         bound.y + bound.height >= image.height - kBorderTouchPx;
}

// Whether any of the points (other markers' centres) lies inside or on the hull.
bool ContainsAny(const std::vector<cv::Point>& hull, const std::vector<cv::Point2f>& points) {
  bool inside = false;
  for (const auto& f : points) inside = inside || cv::pointPolygonTest(hull, f, false) >= 0;
  return inside;
}

// The ring's centre: the hull's centroid, or in full view the diagonal intersection of its quadrilateral.
cv::Point2d RingCentre(const RingCandidate& ring) {
  const cv::Moments& mo = ring.moments;
  cv::Point2d centre(mo.m10 / mo.m00, mo.m01 / mo.m00);
  if (!ring.at_border) {
    // The pad's outline is a quadrilateral (a perspective square): its diagonals meet at the centre.
    std::vector<cv::Point> quad;
    const double perimeter = cv::arcLength(ring.hull, true);
    for (double eps : {0.02, 0.04, 0.08}) {
      cv::approxPolyDP(ring.hull, quad, eps * perimeter, true);
      if (quad.size() <= 4) break;
    }
    if (quad.size() == 4) {
      std::array<cv::Point2f, 4> q;
      for (int k = 0; k < 4; ++k) q[k] = quad[k];
      centre = DiagonalIntersection(q);
    }
  }
  return centre;
}

Detection ColourDetection(const RingCandidate& ring, const cv::Point2d& centre) {
  Detection d;
  d.found = true;
  d.method = Detection::Method::kColour;
  d.center_px = {centre.x, centre.y};
  d.box = cv::boundingRect(ring.hull);
  const double size_term = std::clamp(std::sqrt(ring.moments.m00) / kColourFullConfidenceSidePx, 0.2, 1.0);
  d.confidence = kColourConfidenceMax * size_term;
  d.px_sigma = kColourSigmaPx;
  return d;
}

}  // namespace

// One marker of the pad's layout: its id, side [m] and corners in pad axes (ArUco's order).
struct LayoutMarker {
  int id = 0;
  double size = 1.0;
  double margin = 0.0;  // [m] the white around it: one cell, or less where the pad's field ends sooner
  std::array<cv::Point3d, 4> corners;
};

// [m] the white around marker i as BuildPadTexture paints it: a cell, cut by the field inside the ring
// (the side nearest the field's edge, for all four).
double WhiteMargin(const engine::PadSpec& pad, int i, int cells) {
  const engine::MarkerSpec& k = pad.markers[i];
  const double field = pad.size / 2 - pad.RingWidth();
  return std::min(k.size / cells, field - std::max(std::abs(k.offset.x()), std::abs(k.offset.y())) - k.size / 2);
}

// A marker of the layout read in the image: its sub-pixel corners and side [px].
struct MarkerHit {
  int index = 0;  // into the layout
  std::array<cv::Point2f, 4> p;
  double side = 0.0;
  bool edge_refined = false;  // false: cv::cornerSubPix's fallback (no metric pose from it)
};

struct PadTracker::Impl {
  cv::Ptr<cv::aruco::Dictionary> dictionary;
  cv::Ptr<cv::aruco::DetectorParameters> params;
  std::vector<LayoutMarker> layout;
  double smallest = 1.0;   // [m] the smallest marker's side
  double pad_size = 1.25;  // [m]
  bool has_camera = false;
  cv::Matx33d K;
  std::vector<double> distortion;
  // A distorted camera's: every search runs in its rectified view (pixels, boxes and the previous
  // detection are its; Track reports in the image's). The image's border and the fold's circle are
  // then a border inside it, as the rectified image's own edge is.
  std::optional<Rectifier> rectifier;
  int marker_cells = 6;               // marker bits per side plus the black border, one cell each side
  std::optional<Detection> previous;  // the previous frame's detection, when it found the pad
  double previous_px_per_m = 0.0;     // its scale: pixels per metre on the pad
  // Scratch images, kept between frames to avoid reallocating.
  cv::Mat gray, half, smooth, hsv, mask, hull_mask, ring_in_hull, bright, rectified, source_gray;
  cv::Rect readable;  // the grey pixels this search may read (the region and its margin, or all)

  void Configure(const cv::Ptr<cv::aruco::Dictionary>& dict);
  std::vector<MarkerHit> FindMarkers(const cv::Rect& roi, double min_side_px, bool half_resolution,
                                     std::vector<cv::Point2f>* foreign);
  std::optional<MarkerHit> RefineHit(int index, const std::vector<std::vector<cv::Point2f>>& corners,
                                     std::vector<std::pair<double, int>> candidates) const;
  Detection MarkerDetection(const std::vector<MarkerHit>& hits) const;
  bool SolvePose(const std::vector<MarkerHit>& hits, Detection* d) const;
  std::optional<Detection> FindColour(const cv::Mat& bgr, const std::vector<cv::Point2f>& foreign);
  // FindColour's steps.
  std::vector<std::vector<cv::Point>> RingContours(const cv::Mat& bgr);
  bool IsRingShaped(const std::vector<cv::Point>& contour, const cv::Rect& image, RingCandidate* ring) const;
  // Whether rectified pixel q lies within margin_px of what the camera images (its image's border, the
  // fold's circle), or beyond it; false without a rectified view (the search's image is the camera's).
  bool NearUnimaged(const cv::Point2f& q, double margin_px) const {
    return rectifier && !rectifier->Inside(q, margin_px);
  }
  // The detection in the camera's image: its centre, box and pixel sigma taken out of the rectified view.
  Detection InImage(Detection d) const;
  bool HasWhiteInside(const RingCandidate& ring);
  double ColourScore(const cv::Point2d& centre, double hull_area) const;
};

// ArUco detection in gray(roi) (at half resolution if asked: a big marker is found as well there, in a
// quarter of the time), markers of at least min_side_px; the layout's markers are refined to sub-pixel
// corners in the full-resolution image. Centres of other markers found go to *foreign (full-image pixels).
std::vector<MarkerHit> PadTracker::Impl::FindMarkers(const cv::Rect& roi, double min_side_px, bool half_resolution,
                                                     std::vector<cv::Point2f>* foreign) {
  cv::Mat view = gray(roi);
  float scale = 1.0f;
  if (half_resolution) {
    cv::resize(view, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    view = half;
    scale = 2.0f;
  }
  // The smallest marker in absolute pixels, whatever the region's size.
  params->minMarkerPerimeterRate = 4.0 * min_side_px / scale / std::max(view.cols, view.rows);
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(view, dictionary, corners, ids, params);

  // Back to full-image pixels (half-resolution pixel x averages full-resolution pixels 2x and 2x + 1).
  // Each marker's detections are sorted smallest first: the white square around a marker (inside the
  // darker ring) can decode as the marker too (its grid, 10 % larger, still samples the right cells),
  // concentric with it; the marker's own black border is the innermost. Several thresholds also find
  // the same border.
  const cv::Point2f offset(static_cast<float>(roi.x) + 0.5f * (scale - 1.0f),
                           static_cast<float>(roi.y) + 0.5f * (scale - 1.0f));
  std::vector<std::vector<std::pair<double, int>>> ours(layout.size());  // per layout marker: (perimeter, index)
  for (size_t i = 0; i < ids.size(); ++i) {
    auto& c = corners[i];
    for (auto& q : c) q = q * scale + offset;
    const double perimeter = Distance(c[0], c[1]) + Distance(c[1], c[2]) + Distance(c[2], c[3]) + Distance(c[3], c[0]);
    const auto it = std::find_if(layout.begin(), layout.end(), [&](const LayoutMarker& m) { return m.id == ids[i]; });
    if (it != layout.end()) {
      ours[it - layout.begin()].emplace_back(perimeter, static_cast<int>(i));
    } else {
      foreign->push_back((c[0] + c[1] + c[2] + c[3]) * 0.25f);
    }
  }
  std::vector<MarkerHit> hits;
  const cv::Rect image(0, 0, gray.cols, gray.rows);
  for (size_t k = 0; k < layout.size(); ++k) {
    if (ours[k].empty()) continue;
    std::optional<MarkerHit> hit = RefineHit(static_cast<int>(k), corners, std::move(ours[k]));
    if (!hit) continue;
    // Whole in the image: a marker whose corners touch the border is not trusted (it is cut).
    bool inside = true;
    for (const cv::Point2f& q : hit->p)
      inside = inside && q.x >= kBorderTouchPx && q.y >= kBorderTouchPx && q.x <= image.width - 1 - kBorderTouchPx &&
               q.y <= image.height - 1 - kBorderTouchPx && !NearUnimaged(q, kBorderTouchPx);
    if (inside) hits.push_back(*hit);
  }
  return hits;
}

// Sub-pixel corners from the four edges (the detector's own are pixel contour points), from the first
// detection whose edges refine (the edge search reaches the marker's edge from any of them).
std::optional<MarkerHit> PadTracker::Impl::RefineHit(int index, const std::vector<std::vector<cv::Point2f>>& corners,
                                                     std::vector<std::pair<double, int>> ours) const {
  std::sort(ours.begin(), ours.end());
  MarkerHit hit;
  hit.index = index;
  std::array<cv::Point2f, 4>& p = hit.p;
  bool refined = false;
  for (const auto& [perimeter, i] : ours) {
    for (int k = 0; k < 4; ++k) p[k] = corners[i][k];
    hit.side = perimeter / 4.0;
    refined =
        RefineCornersByEdges(gray, hit.side / marker_cells, hit.side / layout[index].size * layout[index].margin, &p);
    if (refined) break;
  }
  hit.edge_refined = refined;
  if (!refined) {
    // Edges too soft (a strong blur): cv::cornerSubPix, its window well under the 0.3 cell between the
    // marker's corner and the ring's. On the median detection: besides the marker's border, the
    // detector finds a square a few pixels inside it (a small threshold window marks only a band
    // along the black border) and the white square outside it, and all three decode.
    const int j = ours[ours.size() / 2].second;
    hit.side = ours[ours.size() / 2].first / 4.0;
    const double cell = hit.side / marker_cells;
    std::vector<cv::Point2f> q = corners[j];
    const int half = std::clamp(static_cast<int>(std::lround(kCornerWindowCells * cell)), 2, 5);
    // Its steps may wander beyond the window: they read only the search's own pixels (the image's
    // border rule at the edge of `readable`), whether the frame was drawn whole or in part.
    for (auto& c : q) c -= cv::Point2f(readable.tl());
    cv::cornerSubPix(gray(readable), q, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 0.01));
    for (auto& c : q) c += cv::Point2f(readable.tl());
    for (int k = 0; k < 4; ++k) p[k] = Distance(q[k], corners[j][k]) <= 0.5 * cell + 1.0 ? q[k] : corners[j][k];
  }
  return hit;
}

// The detection from the markers read: the pose from all of them (with a camera model), else the
// centred marker's diagonal intersection. Confidence from the largest marker's size and shape.
Detection PadTracker::Impl::MarkerDetection(const std::vector<MarkerHit>& hits) const {
  Detection d;
  d.found = true;
  d.method = Detection::Method::kMarker;
  d.markers = static_cast<int>(hits.size());
  std::vector<cv::Point2f> all;
  const MarkerHit* largest = &hits[0];
  for (const MarkerHit& h : hits) {
    all.insert(all.end(), h.p.begin(), h.p.end());
    if (h.side > largest->side) largest = &h;
  }
  d.box = cv::boundingRect(all);
  const std::array<cv::Point2f, 4>& p = largest->p;
  double min_side = 1e30, max_side = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double s = Distance(p[k], p[(k + 1) % 4]);
    min_side = std::min(min_side, s);
    max_side = std::max(max_side, s);
  }
  const double size_term =
      std::clamp((largest->side - kMinMarkerSidePx) / (kMarkerFullConfidenceSidePx - kMinMarkerSidePx), 0.0, 1.0);
  const double shape_term = max_side > 0.0 ? min_side / max_side : 0.0;
  d.confidence = kMarkerConfidenceMin + (1.0 - kMarkerConfidenceMin) * size_term * shape_term;
  if (has_camera) {
    // The pose from the markers whose edges refined (cv::cornerSubPix's corners can sit on a square a
    // few pixels inside the marker: their centre is right, their size is not); failing all of them
    // together, each alone, largest first.
    std::vector<MarkerHit> refined;
    for (const MarkerHit& h : hits)
      if (h.edge_refined) refined.push_back(h);
    std::sort(refined.begin(), refined.end(), [](const MarkerHit& a, const MarkerHit& b) { return a.side > b.side; });
    if (!refined.empty() && SolvePose(refined, &d)) return d;
    for (size_t i = 0; refined.size() > 1 && i < refined.size(); ++i)
      if (SolvePose({refined[i]}, &d)) return d;
    // No metric pose: the pixel centre of a marker at the pad centre still holds (by symmetry).
    const LayoutMarker& lm = layout[largest->index];
    const cv::Point3d mid = (lm.corners[0] + lm.corners[2]) * 0.5;
    if (std::hypot(mid.x, mid.y) > 1e-9) return Detection{};  // an off-centre marker needs the pose: refused
    d.box = cv::boundingRect(std::vector<cv::Point2f>(largest->p.begin(), largest->p.end()));
  }
  // No camera model: the single centred marker's centre, the corners' noise alone.
  const cv::Point2d c = DiagonalIntersection(largest->p);
  d.center_px = {c.x, c.y};
  d.px_sigma = kMinCornerSigmaPx / 2;  // the diagonals' intersection averages four corners
  return d;
}

// The pad's pose from the markers' corners (IPPE: the planar solutions, the one whose pad faces the
// camera, as the gimbal and a near-level deck make it), its covariance from the reprojection Jacobian
// scaled by the residual, and the pad centre projected into the image. False (d unchanged) when the
// solve fails or its residual is implausible for several markers.
bool PadTracker::Impl::SolvePose(const std::vector<MarkerHit>& hits, Detection* d) const {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const MarkerHit& h : hits)
    for (int k = 0; k < 4; ++k) {
      object.push_back(layout[h.index].corners[k]);
      image.emplace_back(h.p[k].x, h.p[k].y);
    }
  std::vector<cv::Mat> rvecs, tvecs;
  std::vector<double> errors;
  int n = 0;
  try {
    n = cv::solvePnPGeneric(object, image, K, distortion, rvecs, tvecs, false, cv::SOLVEPNP_IPPE, cv::noArray(),
                            cv::noArray(), errors);
  } catch (const cv::Exception&) {
    return false;
  }
  if (n == 0) return false;
  // The pad's normal (+z of pad axes) points up, toward the camera, whose z looks down: R(2, 2) near -1.
  int best = -1;
  double best_score = 0.0;
  for (int i = 0; i < n; ++i) {
    cv::Matx33d R;
    cv::Rodrigues(rvecs[i], R);
    const double score = R(2, 2) + (errors[i] > 2.0 * errors[0] + 0.5 ? 10.0 : 0.0);
    if (best < 0 || score < best_score) best = i, best_score = score;
  }
  const double rms = errors[best];
  if (!std::isfinite(rms) || rms > kMaxReprojectionPx) return false;
  cv::Mat projected, jacobian;
  cv::projectPoints(object, rvecs[best], tvecs[best], K, distortion, projected, jacobian);
  const int m = static_cast<int>(object.size());
  // Corner noise: the residual with the 6 pose parameters' degrees of freedom taken out, floored.
  const double sigma2 =
      std::max(kMinCornerSigmaPx * kMinCornerSigmaPx, rms * rms * 2.0 * m / std::max(1.0, 2.0 * m - 6.0));
  Eigen::MatrixXd J(2 * m, 6);
  for (int r = 0; r < 2 * m; ++r)
    for (int c = 0; c < 6; ++c) J(r, c) = jacobian.at<double>(r, c);
  const Eigen::Matrix<double, 6, 6> info = J.transpose() * J;
  const Eigen::Matrix<double, 6, 6> cov = sigma2 * info.inverse();
  if (!cov.allFinite()) return false;
  // The pad centre (the origin of pad axes) in the image, and its pixel covariance.
  const std::vector<cv::Point3d> origin{cv::Point3d(0, 0, 0)};
  cv::Mat centre, jc;
  cv::projectPoints(origin, rvecs[best], tvecs[best], K, distortion, centre, jc);
  Eigen::Matrix<double, 2, 6> Jc;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 6; ++c) Jc(r, c) = jc.at<double>(r, c);
  const Eigen::Matrix2d cov_px = Jc * cov * Jc.transpose();
  const cv::Point2d c = centre.at<cv::Point2d>(0);
  cv::Matx33d R;
  cv::Rodrigues(rvecs[best], R);
  d->center_px = {c.x, c.y};
  d->px_sigma = std::sqrt(std::max(0.0, 0.5 * cov_px.trace()));
  d->has_pose = true;
  d->pad_I = {tvecs[best].at<double>(0), tvecs[best].at<double>(1), tvecs[best].at<double>(2)};
  d->cov_I = cov.block<3, 3>(3, 3);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) d->R_IP(r, k) = R(r, k);
  d->reprojection_px = rms;
  return true;
}

// The orange ring: a 3x3 box filter (against pixel noise), a hue/saturation threshold, a closing, then
// the convex hulls of the outer contours; the pad is the plausible hull nearest the previous detection
// (or the largest). Its centre: the diagonal intersection of the hull's quadrilateral in full view, the
// hull's centroid when cut by the image border (the visible part's centre).
std::optional<Detection> PadTracker::Impl::FindColour(const cv::Mat& bgr, const std::vector<cv::Point2f>& foreign) {
  const std::vector<std::vector<cv::Point>> contours = RingContours(bgr);
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  std::optional<Detection> best;
  double best_score = 0.0;
  RingCandidate ring;
  for (const auto& contour : contours) {
    if (!IsRingShaped(contour, image, &ring) || !HasWhiteInside(ring)) continue;
    // Cut by the image border, its centre would be the visible part's, not the pad's: refused.
    if (ring.at_border) continue;
    // A readable marker of another id inside: another pad, not ours.
    if (ContainsAny(ring.hull, foreign)) continue;
    const cv::Point2d centre = RingCentre(ring);
    const double score = ColourScore(centre, ring.moments.m00);
    if (best && score <= best_score) continue;
    best_score = score;
    best = ColourDetection(ring, centre);
  }
  return best;
}

// The ring mask (in `mask`) and its outer contours.
std::vector<std::vector<cv::Point>> PadTracker::Impl::RingContours(const cv::Mat& bgr) {
  cv::blur(bgr, smooth, cv::Size(3, 3));
  cv::cvtColor(smooth, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(kHueMin, kSatMin, kValMin), cv::Scalar(kHueMax, 255, 255), mask);
  // Closing only: an opening would erase a ring 1-2 px wide (a small pad); specks fail the area test.
  static const cv::Mat kKernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kKernel);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  return contours;
}

// The shape tests of a contour: area, ring fill, aspect and (in full view) solidity. Fills *ring.
bool PadTracker::Impl::IsRingShaped(const std::vector<cv::Point>& contour, const cv::Rect& image,
                                    RingCandidate* ring) const {
  ring->bound = cv::boundingRect(contour);
  const cv::Rect& bound = ring->bound;
  if (bound.area() < kMinColourAreaPx) return false;
  cv::convexHull(contour, ring->hull);
  ring->moments = cv::moments(ring->hull);
  const double hull_area = ring->moments.m00;
  if (hull_area < kMinColourAreaPx) return false;
  // A ring: its pixels are a part of its hull (the white square and marker inside are not orange).
  const double fill = cv::countNonZero(mask(bound)) / hull_area;
  if (fill > kMaxRingFill) return false;
  // In the rectified view, what the camera does not image borders it too (the image's edge, the fold's
  // circle): a ring cut by it shows only its visible part.
  ring->at_border = TouchesBorder(bound, image) ||
                    std::any_of(ring->hull.begin(), ring->hull.end(),
                                [&](const cv::Point& q) { return NearUnimaged(cv::Point2f(q), kBorderTouchPx); });
  const cv::RotatedRect rr = cv::minAreaRect(ring->hull);
  const double aspect =
      std::max(rr.size.width, rr.size.height) / std::max(1.0f, std::min(rr.size.width, rr.size.height));
  if (aspect > (ring->at_border ? kMaxAspectAtBorder : kMaxAspect)) return false;
  // In full view the ring is closed: its outer contour encloses nearly all of its hull. Cut by the
  // border it is a U, open on the border side.
  return ring->at_border || cv::contourArea(contour) >= kMinSolidity * hull_area;
}

// Inside the ring: the white square, brighter than the ring.
bool PadTracker::Impl::HasWhiteInside(const RingCandidate& ring) {
  const cv::Rect& bound = ring.bound;
  hull_mask.create(bound.size(), CV_8UC1);
  hull_mask.setTo(0);
  std::vector<cv::Point> hull_local = ring.hull;
  for (auto& q : hull_local) q -= bound.tl();
  cv::fillConvexPoly(hull_mask, hull_local, cv::Scalar(255));
  const cv::Mat ring_pixels = mask(bound), grey = gray(bound);
  cv::bitwise_and(ring_pixels, hull_mask, ring_in_hull);
  const double ring_grey = cv::mean(grey, ring_in_hull)[0];
  cv::subtract(hull_mask, ring_pixels, hull_mask);  // the non-orange inside
  const int inside = cv::countNonZero(hull_mask);
  cv::compare(grey, kWhiteOverRing * ring_grey, bright, cv::CMP_GT);
  cv::bitwise_and(bright, hull_mask, bright);
  return inside > 0 && cv::countNonZero(bright) >= kMinWhiteShare * inside;
}

// Score: nearest to the previous detection, else the largest.
double PadTracker::Impl::ColourScore(const cv::Point2d& centre, double hull_area) const {
  if (!previous) return hull_area;
  const double dist = std::hypot(centre.x - previous->center_px.x(), centre.y - previous->center_px.y());
  return 1.0 / (1.0 + dist);
}

void PadTracker::Impl::Configure(const cv::Ptr<cv::aruco::Dictionary>& dict) {
  dictionary = dict;
  auto p = cv::aruco::DetectorParameters::create();
  p->markerBorderBits = 1;
  marker_cells = dictionary->markerSize + 2 * p->markerBorderBits;
  // Adaptive threshold windows 7, 17, 27 px: from the small markers' 5 px cells to the large markers'
  // edges at 640x480 (the default 3 px window mostly finds noise).
  p->adaptiveThreshWinSizeMin = 7;
  p->adaptiveThreshWinSizeMax = 27;
  p->adaptiveThreshWinSizeStep = 10;
  // The white square around the marker (darker orange outside it) is a square candidate too, its corners
  // only 0.07 marker sides from the marker's (the renderer's white margin is 0.05 of the marker side):
  // the default 0.05 (x the contour's ~4 sides) groups the two and keeps only the bigger, the white
  // square, so the marker itself is never read. 0.01 keeps them apart (FindMarkers takes the innermost).
  p->minMarkerDistanceRate = 0.01;
  // Read each cell from its central 2x2 of 4x4 samples (the default 0.13 margin rounds to none): a
  // blurred marker whose candidate corners sit a pixel inside is still read (a 32 px marker up to a blur
  // sigma of ~2 px instead of ~1.5). It also keeps a nested marker on an outer marker's central cells
  // (a tenth of its side) out of the samples that read those cells.
  p->perspectiveRemovePixelPerCell = 4;
  p->perspectiveRemoveIgnoredMarginPerCell = 0.25;
  // Corners are refined here, with a window sized to the marker (RefineHit), not by detectMarkers.
  p->cornerRefinementMethod = cv::aruco::CORNER_REFINE_NONE;
  params = p;
}

PadTracker::PadTracker(const engine::PadSpec& pad, const engine::CameraSpec& camera) : impl_(std::make_unique<Impl>()) {
  if (auto e = engine::Validate(pad))
    throw std::invalid_argument("PadTracker: pad." + e->field + " (" + e->value + ") " + e->rule);
  Impl& m = *impl_;
  m.Configure(LookUpDictionary(pad.dictionary));
  for (int i = 0; i < static_cast<int>(pad.markers.size()); ++i) {
    LayoutMarker lm;
    lm.id = pad.markers[i].id;
    lm.size = pad.markers[i].size;
    const auto corners = pad.MarkerCorners(i);
    for (int k = 0; k < 4; ++k) lm.corners[k] = cv::Point3d(corners[k].x(), corners[k].y(), 0.0);
    lm.margin = WhiteMargin(pad, i, m.marker_cells);
    m.layout.push_back(lm);
  }
  m.smallest = pad.SmallestMarker();
  m.pad_size = pad.size;
  const engine::CameraModel model(camera);
  const engine::CameraSpec& c = model.spec();
  m.has_camera = true;
  if (model.distorted()) {
    // Read in the rectified view: there the pose needs no distortion.
    m.rectifier.emplace(model);
    m.K = m.rectifier->K();
    m.distortion.assign(c.distortion.size(), 0.0);
  } else {
    m.K = cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    m.distortion.assign(c.distortion.begin(), c.distortion.end());
  }
}

Detection PadTracker::Impl::InImage(Detection d) const {
  if (!rectifier || !d.found) return d;
  cv::Point2d s;
  const cv::Point2d q(d.center_px.x(), d.center_px.y());
  if (!rectifier->ToSource(q, &s)) return Detection{};  // a pose's centre past the fold: not reported
  d.px_sigma *= rectifier->Scale(q);
  d.center_px = {s.x, s.y};
  // The box: around its border's source pixels.
  std::vector<cv::Point2f> border;
  const cv::Rect& b = d.box;
  for (int k = 0; k <= 8; ++k) {
    const double t = k / 8.0;
    for (const cv::Point2d& p : {cv::Point2d(b.x + t * b.width, b.y), cv::Point2d(b.x + t * b.width, b.y + b.height),
                                 cv::Point2d(b.x, b.y + t * b.height), cv::Point2d(b.x + b.width, b.y + t * b.height)})
      if (rectifier->ToSource(p, &s)) border.emplace_back(static_cast<float>(s.x), static_cast<float>(s.y));
  }
  if (!border.empty()) d.box = cv::boundingRect(border);
  return d;
}

PadTracker::PadTracker(const std::string& dictionary, int marker_id) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.Configure(LookUpDictionary(dictionary));
  const int count = m.dictionary->bytesList.rows;
  if (marker_id < 0 || marker_id >= count)
    throw std::invalid_argument("PadTracker: marker id (" + std::to_string(marker_id) + ") must be in [0, " +
                                std::to_string(count) + ") for " + dictionary);
  LayoutMarker lm;
  lm.id = marker_id;
  lm.size = 1.0;
  lm.corners = {cv::Point3d(-0.5, 0.5, 0), cv::Point3d(0.5, 0.5, 0), cv::Point3d(0.5, -0.5, 0),
                cv::Point3d(-0.5, -0.5, 0)};
  m.pad_size = 1.25;
  engine::PadSpec pad;  // the pad this marker is drawn on: for its white margin
  pad.size = m.pad_size;
  pad.markers = {engine::MarkerSpec{marker_id, lm.size, Eigen::Vector2d::Zero()}};
  lm.margin = WhiteMargin(pad, 0, m.marker_cells);
  m.layout.push_back(lm);
  m.smallest = 1.0;
}

PadTracker::~PadTracker() = default;

Detection PadTracker::Track(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw std::invalid_argument("PadTracker::Track: the image must be a non-empty 8-bit BGR image (CV_8UC3)");
  // The whole frame is here: all of it grey at once (what a part's search reads is then the same).
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  return Track([&bgr](const cv::Rect&) -> const cv::Mat& { return bgr; }, bgr.size(), image);
}

Detection PadTracker::Track(const FrameParts& frame, cv::Size size) { return Track(frame, size, cv::Rect()); }

Detection PadTracker::Track(const FrameParts& frame, cv::Size size, const cv::Rect& grey_first) {
  if (size.width <= 0 || size.height <= 0)
    throw std::invalid_argument("PadTracker::Track: the image must be a non-empty 8-bit BGR image (CV_8UC3)");
  Impl& m = *impl_;
  // The search's image: the rectified view of a distorted camera's, else the camera's own.
  const cv::Size search = m.rectifier ? m.rectifier->size() : size;
  const cv::Rect image(0, 0, search.width, search.height);
  const cv::Rect first = m.rectifier && !grey_first.empty() ? image : grey_first;
  m.gray.create(search, CV_8UC1);
  if (m.rectifier) m.rectified.create(search, CV_8UC3);
  // The frame's pixels in r (of the search's image), and their grey levels (converted per pixel, and
  // remapped per pixel from the source pixels they read: a part's are the whole's).
  cv::Rect grey_ready;
  auto need = [&](const cv::Rect& r) -> const cv::Mat& {
    const cv::Rect convert = (r | first) & image;
    cv::Rect source = m.rectifier ? m.rectifier->SourceOf(convert) : r;
    if (source.empty()) source = cv::Rect(0, 0, 1, 1);  // nothing imaged there: a pixel, for the checks
    const cv::Mat& bgr = frame(source);
    if (bgr.size() != size || bgr.type() != CV_8UC3)
      throw std::invalid_argument("PadTracker::Track: the frame must be an 8-bit BGR image (CV_8UC3) of " +
                                  std::to_string(size.width) + "x" + std::to_string(size.height) + " px");
    if ((r & grey_ready) != r) {
      if (m.rectifier) {
        // Grey first, then remapped (a third of the pixels to interpolate).
        m.source_gray.create(size, CV_8UC1);
        cv::cvtColor(bgr(source), m.source_gray(source), cv::COLOR_BGR2GRAY);
        m.rectifier->Remap(m.source_gray, convert, &m.gray);
      } else {
        cv::cvtColor(bgr(convert), m.gray(convert), cv::COLOR_BGR2GRAY);
      }
      grey_ready = convert;
    }
    m.readable = r;
    return bgr;
  };
  // The colour image the ring is sought in: the whole frame (rectified, for a distorted camera).
  auto colour = [&]() -> const cv::Mat& {
    const cv::Mat& bgr = need(image);
    if (!m.rectifier) return bgr;
    m.rectifier->Remap(bgr, image, &m.rectified);
    return m.rectified;
  };
  std::vector<cv::Point2f> foreign;

  // The markers near the previous detection, then anywhere, then the ring.
  std::vector<MarkerHit> hits;
  bool searched_whole = false;
  if (m.previous) {
    const cv::Rect roi = SearchRegion(m.previous->box, image);
    // The smallest marker's expected side: the region is searched for it (at half resolution when big).
    const double smallest_px = m.previous_px_per_m * m.smallest;
    const bool half_resolution = smallest_px >= kRoiHalfResolutionBoxPx;
    const double min_side = std::max(kMinMarkerSidePx, kRoiMinSideFraction * smallest_px);
    if (roi.area() > 0) {
      const cv::Point margin(kRoiReadMarginPx, kRoiReadMarginPx);
      need(cv::Rect(roi.tl() - margin, roi.br() + margin) & image);
      hits = m.FindMarkers(roi, min_side, half_resolution, &foreign);
    }
    searched_whole = roi == image && !half_resolution && min_side <= kMinMarkerSidePx;
  }
  if (hits.empty() && !searched_whole) {
    foreign.clear();
    need(image);
    hits = m.FindMarkers(image, kMinMarkerSidePx, false, &foreign);
  }
  std::optional<Detection> d;
  if (!hits.empty()) {
    d = m.MarkerDetection(hits);
    double px_per_m = 0.0;
    for (const MarkerHit& h : hits) px_per_m = std::max(px_per_m, h.side / m.layout[h.index].size);
    m.previous_px_per_m = px_per_m;
  } else {
    d = m.FindColour(colour(), foreign);
    if (d) m.previous_px_per_m = std::sqrt(static_cast<double>(d->box.area())) / m.pad_size;
  }
  const Detection reported = m.InImage(d.value_or(Detection{}));
  m.previous = reported.found ? d : std::nullopt;
  return reported;
}

void PadTracker::Reset() { impl_->previous.reset(); }

}  // namespace alight::render
