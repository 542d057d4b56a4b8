#include "raster/triangle_planes.hpp"

#include <cmath>

namespace clshade::raster {

TrianglePlanes triangle_planes(const glm::dvec4& c0, const glm::dvec4& c1, const glm::dvec4& c2,
                               uint32_t width, uint32_t height) {
    glm::dvec3 p0(c0.x, c0.y, c0.w), p1(c1.x, c1.y, c1.w), p2(c2.x, c2.y, c2.w);
    // Rows of M^-1 are the adjugate rows over det: r_i . p_j = delta_ij.
    glm::dvec3 r[3] = {glm::cross(p1, p2), glm::cross(p2, p0), glm::cross(p0, p1)};
    TrianglePlanes planes;
    double det = glm::dot(p0, r[0]);
    if (!(det != 0.0) || !std::isfinite(det)) return planes;
    planes.det = det;
    // NDC of the centre of pixel (x, y): u = (2x + 1) / W - 1, v = 1 - (2y + 1) / H.
    // Folding 1/det into the pixel scale factors costs one division per triangle.
    double inv_det = 1.0 / det;
    double su = 2.0 / double(width) * inv_det, sv = -2.0 / double(height) * inv_det;
    double ou = (1.0 / double(width) - 1.0) * inv_det, ov = (1.0 - 1.0 / double(height)) * inv_det;
    for (int i = 0; i < 3; ++i) {
        planes.e[i][0] = r[i].x * su;
        planes.e[i][1] = r[i].y * sv;
        planes.e[i][2] = r[i].x * ou + r[i].y * ov + r[i].z * inv_det;
    }
    return planes;
}

}  // namespace clshade::raster
