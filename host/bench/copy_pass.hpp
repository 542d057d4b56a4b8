// The benchmark's bandwidth floor: kernels/copy_gbuffer.cl moves the bytes the fragment
// lighting kernel moves (44 B in, 16 B out per covered pixel) and computes nothing.
#pragma once

#include "cl/compute_context.hpp"
#include "passes/device_gbuffer.hpp"

namespace clshade {

// Enqueues the copy into `image` (a width x height float4 buffer, see allocate_image).
void enqueue_copy_gbuffer(ComputeContext& compute, const DeviceGBuffer& gbuffer, const cl::Buffer& image);

// Bytes per covered pixel the copy (and the fragment kernel) reads from and writes to the G-buffer
// and image, not counting the image's background fill.
inline constexpr size_t copy_bytes_read = 11 * 4;
inline constexpr size_t copy_bytes_written = 16;

}  // namespace clshade
