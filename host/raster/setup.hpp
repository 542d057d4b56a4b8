// Triangle setup: from clip-space vertices to snapped, culled, bounded screen triangles.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "raster/raster_types.hpp"

namespace clshade::raster {

// Screen position of a clip-space point (w > 0) in 1/256 pixel, y = 0 at the top. A pure
// function of its input, so a vertex shared by two triangles snaps identically in both.
Fixed2 snap(const glm::dvec4& clip, const Frame& frame);

// A triangle as the setup pass sees it: its clip-space vertices, their outcodes and, for
// vertices with outcode 0, their snapped screen positions (computed once per vertex).
struct ClipTriangle {
    glm::dvec4 clip[3];
    Fixed2 screen[3];
    uint8_t outcode[3] = {0, 0, 0};
    uint32_t id = 0;
    bool double_sided = false;
};

// Appends the screen triangles that `triangle` turns into (none when it is culled, entirely
// clipped away, of zero area or off screen; up to kMaxClipVertices - 2 when clipped).
void setup_triangle(const ClipTriangle& triangle, const Frame& frame,
                    std::vector<SetupTriangle>& out);

}  // namespace clshade::raster
