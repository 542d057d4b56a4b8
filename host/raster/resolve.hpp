// Resolve: from the z-buffer's winning triangle per pixel to the G-buffer's attributes.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "common/default_init_allocator.hpp"
#include "raster/gbuffer.hpp"
#include "raster/raster_types.hpp"

namespace clshade::raster {

// What the tile pass leaves behind: which screen triangle won each pixel. Resolve works out the
// rest (depth and barycentrics) from the winner's planes, with the same arithmetic the depth test
// and the alpha test used, so one 4-byte word a pixel is all that passes between them (3.7 MB at
// 1280x720, where the depth, barycentrics and facing per pixel were 23 MB of fresh pages).
struct VisibilityBuffer {
    // Row-major, top row first: an index into `triangles`, kNoTriangle where nothing covers the
    // pixel. Sized without being written; the tile pass writes every pixel.
    UninitialisedVector<uint32_t> winner;
    std::vector<const SetupTriangle*> triangles;  // every screen triangle of the frame
};

// The depth key of screen triangle s at the centre of pixel (x, y) (SetupTriangle::s0).
inline double depth_key(const SetupTriangle& s, int32_t x, int32_t y) {
    return s.s0 + s.sx * double(x) + s.sy * double(y);
}

// The barycentric weight whose plane is e (SetupTriangle::e1 or e2) at the centre of pixel
// (x, y) of depth key `key`: e / key in perspective, e itself orthographic (w = 1).
inline double barycentric(const double (&e)[3], int32_t x, int32_t y, double key, const Frame& frame) {
    const double w = frame.orthographic ? 1.0 : key;
    return (e[0] * double(x) + e[1] * double(y) + e[2]) / w;
}

// Fills `out` with the covered pixels in ascending pixel order, interpolating the
// triangles' vertex attributes with the barycentrics the tile pass found.
void resolve(const Scene& scene, const glm::mat4& view, const Frame& frame,
             const VisibilityBuffer& visible, unsigned threads, GBuffer& out);

}  // namespace clshade::raster
