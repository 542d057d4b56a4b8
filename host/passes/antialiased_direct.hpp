// Antialiasing of the direct-lighting pass (--aa N): the G-buffer is rasterised N times,
// each time at another sub-pixel position drawn through the pixel filter, each shaded by the
// plain pass (direct_lighting.hpp), and the N images averaged. By filter importance sampling
// (stochastic/pixel_filter.hpp) every sample weighs the same, so the pixel is the plain mean.
// Its reference is reference_direct_antialiased().
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "bvh/bvh.hpp"
#include "cl/compute_context.hpp"
#include "image/image.hpp"
#include "passes/lighting_settings.hpp"
#include "scene/scene.hpp"
#include "stochastic/pixel_filter.hpp"

namespace clshade {

// More samples buy nothing an 8-bit output can show: with 256 a box-filtered edge already
// steps by 1/256 of the pixel, the PNG quantum. 1024 leaves room for HDR output.
constexpr uint32_t max_antialiasing_samples = 1024;

// Throws InputError unless 1 <= samples <= max_antialiasing_samples and the filter is valid.
void validate_antialiasing(uint32_t samples, const PixelFilter& filter);

// The sub-pixel offsets (RasterOptions::subpixel_offset) of the N samples: sample k is the
// k-th point of one Owen-scrambled Sobol' (0,2)-sequence with a fixed seed, mapped through
// the filter's inverse CDF. Every pixel uses the same N positions, as a rasteriser's
// multi-sample pattern does (a per-pixel pattern would need a rasterisation per position per
// pixel); for N a power of two they form a (0,m,2)-net, stratified in every elementary
// interval. samples == 1 is the pixel centre, offset (0, 0), whatever the filter: --aa 1 is
// the plain pass.
std::vector<glm::vec2> antialiasing_offsets(uint32_t samples, const PixelFilter& filter);

// The mean of the plain pass's images at the N offsets. Each sample contributes what the
// plain pass puts in its pixel: the shaded colour with alpha 1 where covered, and
// settings.background where not. With the default background (0, 0, 0, 0) the colour is
// therefore premultiplied and alpha is the fraction of samples that covered the pixel.
// `occluders` is needed for settings.shadows. The scene is uploaded and the program built
// once; each sample rasterises (on raster_threads threads, 0: all cores), uploads and shades.
// samples == 1 gives bit for bit render_direct_lighting() on rasterize()'s G-buffer.
Image render_direct_antialiased(ComputeContext& compute, const Scene& scene, const Camera& camera,
                                uint32_t width, uint32_t height, const LightingSettings& settings,
                                const Bvh* occluders, uint32_t samples, const PixelFilter& filter,
                                unsigned raster_threads = 0);

}  // namespace clshade
