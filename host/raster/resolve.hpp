// Resolve: from the z-buffer's winning triangle per pixel to the G-buffer's attributes.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "common/default_init_allocator.hpp"
#include "raster/gbuffer.hpp"
#include "raster/raster_types.hpp"

namespace clshade::raster {

// What the tile pass leaves behind, one entry per pixel (row-major, top row first). Sized
// without being written (23 MB at 1280x720, once a single-threaded zero fill of 10-12 ms): the
// tile pass writes every pixel's `triangle`, and the other four where it is covered, which is
// all that resolve reads.
struct VisibilityBuffer {
    UninitialisedVector<uint32_t> triangle;  // kNoTriangle where nothing covers the pixel
    UninitialisedVector<float> depth;        // view depth of that triangle at the pixel centre
    // Perspective-correct barycentrics of the original triangle's vertices 1 and 2, in
    // double so that positions on huge triangles stay accurate.
    UninitialisedVector<double> b1, b2;
    UninitialisedVector<uint8_t> back;  // 1: a double-sided triangle seen from behind
};

// Fills `out` with the covered pixels in ascending pixel order, interpolating the
// triangles' vertex attributes with the barycentrics the tile pass found.
void resolve(const Scene& scene, const glm::mat4& view, const Frame& frame,
             const VisibilityBuffer& visible, unsigned threads, GBuffer& out);

}  // namespace clshade::raster
