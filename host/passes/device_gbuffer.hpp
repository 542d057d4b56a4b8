// The G-buffer's channels as device buffers, uploaded once and shared by every pass.
#pragma once

#include "cl/compute_context.hpp"
#include "raster/gbuffer.hpp"

namespace clshade {

struct DeviceGBuffer {
    uint32_t width = 0, height = 0;
    uint32_t count = 0;  // covered pixels
    PixelRays rays;      // GBuffer::rays, for texture footprints
    // Each holds `count` samples and then copies of the last up to a multiple of
    // CLS_GBUFFER_PADDING (clshade_shared.h), which the fragment lanes' last groups read. (A copy
    // with a smaller `count` over the same channels, as a warm-up makes, keeps it such a multiple
    // or the whole: else the last groups would shade the samples after it.)
    cl::Buffer pixel, px, py, pz, nx, ny, nz, gx, gy, gz, material, triangle, b1, b2, depth;
};

// The G-buffer's channels, each padded as DeviceGBuffer says, copied by up to `threads` host
// threads (0: one per hardware thread; ComputeContext::upload_padded_all).
DeviceGBuffer upload_gbuffer(ComputeContext& compute, const GBuffer& gbuffer, unsigned threads = 0);

// A width x height float4 image buffer filled with `background` (so that pixels no pass
// writes have a known, non-zero value).
cl::Buffer allocate_image(ComputeContext& compute, uint32_t width, uint32_t height,
                          const float background[4], bool every_pixel_covered = false);

// The image a pass over the covered pixels of `g` writes: allocate_image's, not filled where
// every pixel is covered (the pass writes them all). The direct pass and the benchmark's copy
// baseline (host/bench/lighting_bench.cpp) both draw theirs here, so the floor does what the
// pass does.
cl::Buffer allocate_pass_image(ComputeContext& compute, const DeviceGBuffer& g, const float background[4]);

// Makes `image`, a buffer of at least g.width x g.height float4s that an earlier pass may have
// written, ready for a pass over `g` as allocate_pass_image's is: filled with `background`
// unless every pixel is covered. Passes repeated over one frame's size write into a kept image
// this way rather than a new one, whose pages the system would map and zero again (about 8,000
// page faults for a 1080p frame, docs/PERFORMANCE.md, "Kept images"). Throws RuntimeError
// where the buffer is too small.
void reuse_pass_image(ComputeContext& compute, const cl::Buffer& image, const DeviceGBuffer& g,
                      const float background[4]);

// Reads a float4 image buffer back into an Image (blocking).
struct Image;
Image read_back_image(ComputeContext& compute, const cl::Buffer& buffer, uint32_t width,
                      uint32_t height);

}  // namespace clshade
