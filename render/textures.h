// The renderer's textures, built on the CPU as OpenCV images (no GL here; render/renderer.cc uploads
// them): the ground's tiles and the pad with its markers.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "engine/scenario.h"
#include "render/render_scene.h"

namespace alight::render {

inline constexpr double kGroundTile = 16.0;  ///< [m] the ground texture's period
inline constexpr int kGroundTexSize = 1024;  ///< [px] its side (1.6 cm a texel)
inline constexpr int kGroundTexLevels = 11;  ///< its mip levels, 1024 px to 1 px
static_assert(1 << (kGroundTexLevels - 1) == kGroundTexSize);

/// The ground tile (RGBA8, kGroundTexSize square over kGroundTile metres, repeating): grass, asphalt
/// with a dashed lane stripe, or water; its value noise is drawn from `seed`.
cv::Mat BuildGroundTexture(Appearance::Ground ground, std::uint64_t seed);

/// The pad texture (RGBA8, row 0 toward +Y_C, columns along +X_C, spanning the pad's side exactly): a
/// bright orange ring, inside it a white field, on that the markers, largest first, each on a white quiet
/// zone one of its cells wide (clipped to the white field). Each texel takes the cell under its centre,
/// so every marker has its exact size and place (to half a texel). At least 43 texels per cell of the
/// largest marker and 16 per cell of the smallest, a power of two, at most 4096 texels across.
/// Throws std::invalid_argument naming the pad's key when the pad is invalid or its dictionary unknown.
cv::Mat BuildPadTexture(const engine::PadSpec& pad);

/// A key that differs whenever the pad texture would (dictionary, size, each marker's id, size and place).
std::string PadKey(const engine::PadSpec& pad);

}  // namespace alight::render
