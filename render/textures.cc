// The renderer's textures, built on the CPU (OpenCV images, no GL): value noise, the ground tiles
// and the pad with its markers.
#include "render/textures.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "common/random.h"
#include "render/aruco_dictionary.h"

namespace alight::render {
namespace {

cv::Ptr<cv::aruco::Dictionary> Dictionary(const std::string& name) {
  if (cv::Ptr<cv::aruco::Dictionary> d = FindArucoDictionary(name)) return d;
  throw std::invalid_argument("Renderer: pad.dictionary (" + name + ") is not an OpenCV ArUco dictionary");
}

// Periodic value noise in [0, 1]: octaves of g x g lattices of uniform values (g = base, 2 base, ...
// <= max_grid), Catmull-Rom interpolated (separably, wrapping around), amplitude halving per octave;
// tiles over n px (n a multiple of every g).
cv::Mat1f PeriodicNoise(int n, int base, int max_grid, common::Random& rng) {
  cv::Mat1f out(n, n, 0.0f);
  double amplitude = 1.0, total = 0.0;
  std::vector<int> index(size_t(n) * 4);
  std::vector<float> weight(size_t(n) * 4);
  for (int g = base; g <= max_grid; g *= 2, amplitude *= 0.5) {
    cv::Mat1f lattice(g, g);
    for (float& v : lattice) v = float(rng.Uniform());
    // Taps and weights per output coordinate (the same along x and y).
    for (int x = 0; x < n; ++x) {
      const double f = (x + 0.5) * g / n - 0.5;
      const int i0 = int(std::floor(f));
      const double t = f - i0;
      const double w[4] = {((-t + 2) * t - 1) * t / 2, ((3 * t - 5) * t * t + 2) / 2, ((-3 * t + 4) * t + 1) * t / 2,
                           (t - 1) * t * t / 2};
      for (int k = 0; k < 4; ++k) {
        index[size_t(x) * 4 + k] = ((i0 - 1 + k) % g + g) % g;
        weight[size_t(x) * 4 + k] = float(w[k]);
      }
    }
    cv::Mat1f rows(g, n);  // lattice rows upsampled along x
    for (int j = 0; j < g; ++j)
      for (int x = 0; x < n; ++x) {
        float v = 0;
        for (int k = 0; k < 4; ++k) v += weight[size_t(x) * 4 + k] * lattice(j, index[size_t(x) * 4 + k]);
        rows(j, x) = v;
      }
    for (int y = 0; y < n; ++y) {
      float* o = out.ptr<float>(y);
      const float* r[4];
      float wy[4];
      for (int k = 0; k < 4; ++k) {
        r[k] = rows.ptr<float>(index[size_t(y) * 4 + k]);
        wy[k] = float(amplitude) * weight[size_t(y) * 4 + k];
      }
      for (int x = 0; x < n; ++x) o[x] += wy[0] * r[0][x] + wy[1] * r[1][x] + wy[2] * r[2][x] + wy[3] * r[3][x];
    }
    total += amplitude;
  }
  out /= total;
  return out;
}

}  // namespace

cv::Mat BuildGroundTexture(Appearance::Ground ground, std::uint64_t seed) {
  common::Random rng(seed ^ 0x9E3779B97F4A7C15ull);
  const int n = kGroundTexSize;
  const cv::Mat1f large = PeriodicNoise(n, 2, 8, rng);      // metres across
  const cv::Mat1f coarse = PeriodicNoise(n, 16, 128, rng);  // decimetres
  const cv::Mat1f fine = PeriodicNoise(n, 256, 512, rng);   // centimetres
  cv::Mat rgba(n, n, CV_8UC4);
  auto to8 = [](double v) { return cv::saturate_cast<uchar>(255.0 * v); };
  const double kTwoPi = 2.0 * M_PI;
  const double px_per_m = n / kGroundTile;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double l = large(y, x), c = coarse(y, x), f = fine(y, x);
      const double k = 0.8 + 0.4 * l;  // slow brightness variation
      double r, g, b;
      switch (ground) {
        case Appearance::Ground::kGrass: {
          const double blades = 0.85 + 0.3 * f;
          r = (0.13 + 0.20 * c) * blades * k;
          g = (0.27 + 0.23 * c) * blades * k;
          b = (0.07 + 0.08 * c) * blades * k;
          break;
        }
        case Appearance::Ground::kAsphalt: {
          double grey = (0.22 + 0.12 * c + 0.10 * (f - 0.5)) * (0.9 + 0.2 * l);
          // A dashed lane stripe along x through the tile's middle: 15 cm wide, 3 m dashes every 8 m.
          if (std::abs(y + 0.5 - n / 2.0) < 0.075 * px_per_m && std::fmod(x / px_per_m, 8.0) < 3.0)
            grey = 0.80 + 0.1 * f;
          r = grey;
          g = grey;
          b = grey * 1.03;
          break;
        }
        case Appearance::Ground::kWater:
        default: {
          // Two wave trains with whole wave numbers over the tile (so it repeats), phase-warped.
          const double w1 = std::sin(kTwoPi * (5.0 * x + 3.0 * y) / n + 6.0 * l + 3.0 * c);
          const double w2 = std::sin(kTwoPi * (-3.0 * x + 8.0 * y) / n + 5.0 * c);
          const double swell = 0.6 * w1 + 0.4 * w2;
          const double crest = std::pow(std::max(0.0, swell), 3.0);
          r = (0.04 + 0.05 * c + 0.02 * swell) * k + 0.12 * crest;
          g = (0.16 + 0.10 * c + 0.03 * swell) * k + 0.14 * crest;
          b = (0.28 + 0.12 * c + 0.04 * swell) * k + 0.14 * crest;
          break;
        }
      }
      rgba.at<cv::Vec4b>(y, x) = cv::Vec4b(to8(r), to8(g), to8(b), 255);
    }
  }
  return rgba;
}

cv::Mat BuildPadTexture(const engine::PadSpec& pad) {
  if (auto e = engine::Validate(pad))
    throw std::invalid_argument("Renderer: pad." + e->field + " (" + e->value + ") " + e->rule);
  const cv::Ptr<cv::aruco::Dictionary> dict = Dictionary(pad.dictionary);
  const int cells = dict->markerSize + 2;  // with the one-cell black border
  const double texel_wanted = std::min(pad.LargestMarker() / cells / 43.0, pad.SmallestMarker() / cells / 16.0);
  // A power of two: the mipmap levels of an odd-sized texture drop a texel row when they halve, which
  // shrinks the pad by about a texel of that level (1.3 % at level 5, a 12 m view: the marker's depth
  // read 1.5 % long).
  int n = 16;
  while (n < 4096 && n < pad.size / texel_wanted) n *= 2;
  const double texel = pad.size / n;
  // Texel (col, row) of pad point (x, y), and the pad point of a texel's centre.
  auto col_of = [&](double x) { return std::clamp(static_cast<int>(std::lround((x + pad.size / 2) / texel)), 0, n); };
  auto row_of = [&](double y) { return std::clamp(static_cast<int>(std::lround((pad.size / 2 - y) / texel)), 0, n); };
  auto square = [&](const Eigen::Vector2d& c, double side) {
    return cv::Rect(cv::Point(col_of(c.x() - side / 2), row_of(c.y() + side / 2)),
                    cv::Point(col_of(c.x() + side / 2), row_of(c.y() - side / 2)));
  };

  cv::Mat rgb(n, n, CV_8UC3, cv::Scalar(255, 110, 0));  // orange (RGB)
  const cv::Rect field = square(Eigen::Vector2d::Zero(), pad.size - 2 * pad.RingWidth());
  rgb(field).setTo(cv::Scalar(255, 255, 255));
  std::vector<int> order(pad.markers.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return pad.markers[a].size > pad.markers[b].size; });
  for (int i : order) {
    const engine::MarkerSpec& m = pad.markers[i];
    const double cell = m.size / cells;
    rgb(square(m.offset, m.size + 2 * cell) & field).setTo(cv::Scalar(255, 255, 255));
    cv::Mat bits;  // one pixel per cell, 0 black, 255 white
    cv::aruco::drawMarker(dict, m.id, cells, bits, 1);
    const cv::Rect r = square(m.offset, m.size);
    const double left = m.offset.x() - m.size / 2, top = m.offset.y() + m.size / 2;
    for (int row = r.y; row < r.y + r.height; ++row)
      for (int col = r.x; col < r.x + r.width; ++col) {
        const double x = (col + 0.5) * texel - pad.size / 2, y = pad.size / 2 - (row + 0.5) * texel;
        const int cx = std::clamp(static_cast<int>(std::floor((x - left) / cell)), 0, cells - 1);
        const int cy = std::clamp(static_cast<int>(std::floor((top - y) / cell)), 0, cells - 1);
        const uchar v = bits.at<uchar>(cy, cx);
        rgb.at<cv::Vec3b>(row, col) = cv::Vec3b(v, v, v);
      }
  }
  cv::Mat rgba;
  cv::cvtColor(rgb, rgba, cv::COLOR_RGB2RGBA);
  return rgba;
}

std::string PadKey(const engine::PadSpec& pad) {
  // Every double in full (17 significant digits): two pads that differ anywhere get different keys.
  std::ostringstream key;
  key.precision(17);
  key << pad.dictionary << '/' << pad.size;
  for (const engine::MarkerSpec& m : pad.markers)
    key << '/' << m.id << ':' << m.size << '@' << m.offset.x() << ',' << m.offset.y();
  return key.str();
}

}  // namespace alight::render
