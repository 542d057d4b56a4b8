// Double-precision reference for the antialiased direct pass (passes/antialiased_direct):
// the same sub-pixel positions, worked out here on their own, the same rasterised G-buffers,
// each shaded by reference_direct_lighting() and the frames averaged in double.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "bvh/bvh.hpp"
#include "passes/lighting_settings.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "scene/scene.hpp"
#include "stochastic/pixel_filter.hpp"

namespace clshade {

// The N sub-pixel offsets, from stochastic/sampler.hpp's sample4() (the camera block of pixel
// 0, bounce 0, under the pass's fixed seed) through the filter's inverse CDF, interpolated
// in double; (0, 0) for samples == 1. Must equal antialiasing_offsets() bit for bit
// (tests/antialiased_direct_test.cpp checks it).
std::vector<glm::vec2> reference_antialiasing_offsets(uint32_t samples, const PixelFilter& filter);

// The mean of reference_direct_lighting()'s frames over the G-buffers rasterised at those
// offsets (rasterize() on `threads` threads too). Uncovered samples contribute
// settings.background, as in the pass. error_scale is the mean of the frames' error scales:
// the mean of per-sample errors bounds the error of the mean.
ReferenceFrame reference_direct_antialiased(const Scene& scene, const Camera& camera, uint32_t width,
                                            uint32_t height, const LightingSettings& settings,
                                            const Bvh* occluders, uint32_t samples, const PixelFilter& filter,
                                            unsigned threads = 0);

}  // namespace clshade
