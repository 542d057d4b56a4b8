// Internal types shared by the rasterizer's passes (setup, binning, tile rasterization,
// resolve). Not part of the public interface; see gbuffer.hpp for that.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

namespace clshade::raster {

// Screen coordinates are snapped to 1/256 pixel. Edge functions on them are exact in int64
// as long as every coordinate stays inside the guard band below.
constexpr int kSubpixelBits = 8;
constexpr int64_t kSubpixelOne = int64_t(1) << kSubpixelBits;
constexpr int64_t kSubpixelHalf = kSubpixelOne / 2;

// Half-width of the guard band around the screen centre, in pixels. After clipping against
// it, |fixed-point coordinate| < (2^19 + 2^15) * 2^8 < 2^28, so coordinate differences stay
// below 2^29, products of two of them below 2^58 and an edge function (sum of two
// products) below 2^59: no int64 overflow for any triangle, however large.
constexpr double kGuardBandPixels = 524288.0;  // 2^19

constexpr uint32_t kTileSize = 64;
constexpr uint32_t kNoTriangle = 0xffffffffu;

// What every pass needs to know about the render target.
struct Frame {
    uint32_t width = 0, height = 0;
    double guard_x = 0, guard_y = 0;  // guard band half-extent in NDC units
    bool has_far = false;             // clip against the far plane (zfar > 0)
    // An orthographic camera's clip w is 1 everywhere, so its depth key (SetupTriangle) is
    // 2 zfar - view depth, linear in screen space under that projection, instead of 1 / w.
    bool orthographic = false;
    double znear = 0, zfar = 0;
};

struct Fixed2 {
    int32_t x = 0, y = 0;
};

// One screen-space triangle ready for rasterization: a whole triangle, or one triangle of
// the fan a clipped triangle became. Vertices wind so that the edge functions are positive
// inside (whatever the original facing).
struct SetupTriangle {
    Fixed2 v[3];
    int32_t min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // pixels whose centres may be inside
    uint32_t triangle = 0;                               // index into Scene::triangles
    bool back = false;  // seen from behind (only double-sided triangles get this far)
    // The depth key at the centre of pixel (x, y) is s = s0 + sx * x + sy * y, larger for
    // nearer points: 1 / view depth (perspective) or 2 zfar - view depth (orthographic), each
    // linear in screen space under its projection. It belongs to the original triangle, so
    // clipping leaves it unchanged.
    double s0 = 0, sx = 0, sy = 0;
    // Likewise e_1 and e_2 of TrianglePlanes: b_i = e_i / s (perspective-correct
    // barycentrics of the original triangle's vertices 1 and 2; e_i itself, orthographic).
    double e1[3] = {0, 0, 0}, e2[3] = {0, 0, 0};
};

}  // namespace clshade::raster
