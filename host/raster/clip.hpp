// Homogeneous clipping of triangles in OpenGL clip space (-w <= z <= w) against the near
// plane, the far plane (finite projections only) and a guard band around the screen.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

#include "raster/raster_types.hpp"

namespace clshade::raster {

enum ClipPlaneBit : uint8_t {
    kClipNear = 1 << 0,
    kClipFar = 1 << 1,
    kClipRight = 1 << 2,
    kClipLeft = 1 << 3,
    kClipTop = 1 << 4,
    kClipBottom = 1 << 5,
};

// A triangle clipped by 6 planes has at most 3 + 6 vertices; the rest is headroom for
// rounding that makes a sliver polygon very slightly non-convex.
constexpr int kMaxClipVertices = 16;

// Bit set of the planes a clip-space point lies outside of.
uint8_t outcode(const glm::dvec4& clip, const Frame& frame);

// Sutherland-Hodgman clipping of triangle (a, b, c) against the planes in `planes`.
// Writes the resulting convex polygon (same winding) to `out` and returns its vertex count
// (0 when nothing is left). New vertices on an edge are computed from the edge's endpoints
// in a canonical order, so two triangles sharing that edge get bit-identical vertices and
// stay watertight.
int clip_triangle(const glm::dvec4& a, const glm::dvec4& b, const glm::dvec4& c, uint8_t planes,
                  const Frame& frame, glm::dvec4 out[kMaxClipVertices]);

}  // namespace clshade::raster
