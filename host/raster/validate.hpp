// Input checks of the rasterizer: everything it is given must be usable, or it throws
// InputError saying what is wrong (it never reads out of bounds on a malformed scene).
#pragma once

#include <cstdint>

#include "common/image_limits.hpp"
#include "scene/scene.hpp"

namespace clshade::raster {

// Largest accepted image: 65536 pixels on a side and kMaxImagePixels in all.
constexpr uint32_t kMaxImageSide = 65536;
// Largest |RasterOptions::subpixel_offset| component, in pixels: half the widest pixel
// filter (16 px, host/stochastic/pixel_filter.cpp). Anything further is a different view,
// not a sample of this pixel. (The guard band would allow far more.)
constexpr float kMaxSubpixelOffset = 8.0f;

void validate_target(uint32_t width, uint32_t height);
void validate_camera(const Camera& camera);
void validate_subpixel_offset(glm::vec2 offset);
// RasterOptions::footprint_scale: in [0, 1] (0: no footprints).
void validate_footprint_scale(float scale);
// Index ranges: vertex indices, one material per triangle, material indices.
void validate_scene(const Scene& scene);

}  // namespace clshade::raster
