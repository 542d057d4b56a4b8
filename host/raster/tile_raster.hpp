// Scan conversion of one screen triangle inside one tile: exact integer edge functions on
// the 1/256-pixel grid with the top-left fill rule.
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/raster_types.hpp"

namespace clshade::raster {

// Pixel rectangle [x0, x1] x [y0, y1], inclusive.
struct PixelRect {
    int32_t x0, y0, x1, y1;
};

// Calls covered(x, y) for every pixel of `rect` whose centre the triangle covers, row by
// row, left to right. A pixel centre exactly on an edge belongs to the triangle only if the
// edge is a top or a left edge, so of two triangles sharing an edge exactly one covers it.
template <class Covered>
void scan_triangle(const SetupTriangle& tri, const PixelRect& rect, Covered&& covered) {
    int32_t x0 = std::max(tri.min_x, rect.x0), x1 = std::min(tri.max_x, rect.x1);
    int32_t y0 = std::max(tri.min_y, rect.y0), y1 = std::min(tri.max_y, rect.y1);
    if (x0 > x1 || y0 > y1) return;

    // Edge i runs from v[i] to v[i+1]. With the vertices wound so that the area is
    // positive, E(p) = (b - a) x (p - a) > 0 inside; screen y points down, so a top edge
    // runs in +x (dy == 0, dx > 0) and a left edge runs up (dy < 0).
    int64_t row[3], step_x[3], step_y[3];
    int64_t px = int64_t(x0) * kSubpixelOne + kSubpixelHalf;
    int64_t py = int64_t(y0) * kSubpixelOne + kSubpixelHalf;
    for (int i = 0; i < 3; ++i) {
        const Fixed2& a = tri.v[i];
        const Fixed2& b = tri.v[(i + 1) % 3];
        int64_t dx = int64_t(b.x) - a.x, dy = int64_t(b.y) - a.y;
        bool top_left = dy < 0 || (dy == 0 && dx > 0);
        // Integer values: "E > 0, or E == 0 on a top-left edge" is "E - bias >= 0".
        row[i] = dx * (py - a.y) - dy * (px - a.x) - (top_left ? 0 : 1);
        step_x[i] = -dy * kSubpixelOne;
        step_y[i] = dx * kSubpixelOne;
    }
    for (int32_t y = y0; y <= y1; ++y) {
        int64_t e0 = row[0], e1 = row[1], e2 = row[2];
        for (int32_t x = x0; x <= x1; ++x) {
            if ((e0 | e1 | e2) >= 0) covered(x, y);
            e0 += step_x[0];
            e1 += step_x[1];
            e2 += step_x[2];
        }
        row[0] += step_y[0];
        row[1] += step_y[1];
        row[2] += step_y[2];
    }
}

}  // namespace clshade::raster
