#include "raster/clip.hpp"

#include <utility>

namespace clshade::raster {
namespace {

// Signed distance-like value of a point to a plane: >= 0 inside.
double plane_value(int plane, const glm::dvec4& v, const Frame& frame) {
    switch (plane) {
        case 0:
            return v.z + v.w;  // near: z >= -w
        case 1:
            return v.w - v.z;  // far: z <= w
        case 2:
            return frame.guard_x * v.w - v.x;  // right guard band
        case 3:
            return frame.guard_x * v.w + v.x;  // left guard band
        case 4:
            return frame.guard_y * v.w - v.y;  // top guard band
        default:
            return frame.guard_y * v.w + v.y;  // bottom guard band
    }
}

bool lexicographic_less(const glm::dvec4& a, const glm::dvec4& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    if (a.z != b.z) return a.z < b.z;
    return a.w < b.w;
}

// The point where the plane crosses edge (a, b); da and db have opposite signs.
glm::dvec4 crossing(glm::dvec4 a, double da, glm::dvec4 b, double db) {
    // Always interpolate from the same endpoint: a neighbour that walks the shared edge the
    // other way must arrive at exactly the same bits.
    if (lexicographic_less(b, a)) {
        std::swap(a, b);
        std::swap(da, db);
    }
    double t = da / (da - db);
    return a + t * (b - a);
}

}  // namespace

uint8_t outcode(const glm::dvec4& clip, const Frame& frame) {
    uint8_t code = 0;
    for (int plane = 0; plane < 6; ++plane) {
        if (plane == 1 && !frame.has_far) continue;
        if (!(plane_value(plane, clip, frame) >= 0.0)) code |= uint8_t(1u << plane);
    }
    return code;
}

int clip_triangle(const glm::dvec4& a, const glm::dvec4& b, const glm::dvec4& c, uint8_t planes,
                  const Frame& frame, glm::dvec4 out[kMaxClipVertices]) {
    glm::dvec4 buffer[2][kMaxClipVertices];
    buffer[0][0] = a;
    buffer[0][1] = b;
    buffer[0][2] = c;
    int count = 3;
    int current = 0;
    // Near first: afterwards every vertex has w >= znear > 0, which the guard band planes
    // (scaled by w) rely on to mean what they say.
    for (int plane = 0; plane < 6 && count > 0; ++plane) {
        if (!(planes & (1u << plane))) continue;
        const glm::dvec4* in = buffer[current];
        glm::dvec4* result = buffer[1 - current];
        int kept = 0;
        for (int i = 0; i < count; ++i) {
            const glm::dvec4& p = in[i];
            const glm::dvec4& q = in[(i + 1) % count];
            double dp = plane_value(plane, p, frame);
            double dq = plane_value(plane, q, frame);
            bool p_in = dp >= 0.0;
            bool q_in = dq >= 0.0;
            if (kept + 2 > kMaxClipVertices) return 0;  // degenerate sliver: drop it
            if (p_in) result[kept++] = p;
            if (p_in != q_in) result[kept++] = crossing(p, dp, q, dq);
        }
        count = kept >= 3 ? kept : 0;
        current = 1 - current;
    }
    for (int i = 0; i < count; ++i) out[i] = buffer[current][i];
    return count;
}

}  // namespace clshade::raster
