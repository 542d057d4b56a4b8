// Perspective-correct interpolation by homogeneous rasterization (Olano and Greer 1997):
// with p_i = (x_i, y_i, w_i) the clip-space vertices of a triangle and (u, v) a point in
// NDC, the barycentrics of the surface point seen there are b = W * M^-1 (u, v, 1), where
// M = [p_0 p_1 p_2] and W = 1 / sum(M^-1 (u, v, 1)) is its clip w (its view depth).
// Each component of M^-1 (u, v, 1) is linear in screen space, it needs no clipping (it
// holds for vertices behind the eye too), and the barycentrics always refer to the
// original triangle's vertices.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

namespace clshade::raster {

struct TrianglePlanes {
    // det(M) > 0: the triangle is front-facing (counter-clockwise in NDC, which is how a
    // glTF front face looks from the eye); < 0: back-facing; 0: seen edge-on.
    double det = 0;
    // e[i](x, y) = e[i][0] * x + e[i][1] * y + e[i][2] at the centre of pixel (x, y), with
    // y = 0 the top row; b_i = e_i / (e_0 + e_1 + e_2), view depth = 1 / (e_0 + e_1 + e_2).
    double e[3][3] = {};
};

// Planes of the triangle with clip-space vertices c0, c1, c2 (only x, y, w are used) on a
// width x height target. Returns det 0 (and zero planes) for a triangle seen edge-on.
TrianglePlanes triangle_planes(const glm::dvec4& c0, const glm::dvec4& c1, const glm::dvec4& c2,
                               uint32_t width, uint32_t height);

}  // namespace clshade::raster
