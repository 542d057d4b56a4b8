#include "raster/setup.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "raster/clip.hpp"
#include "raster/triangle_planes.hpp"

namespace clshade::raster {
namespace {

// Twice the signed area in fixed point (exact): negative for a triangle that is
// counter-clockwise in NDC, because screen y points down.
int64_t doubled_area(const Fixed2& a, const Fixed2& b, const Fixed2& c) {
    return (int64_t(b.x) - a.x) * (int64_t(c.y) - a.y) -
           (int64_t(b.y) - a.y) * (int64_t(c.x) - a.x);
}

// Pixels whose centre (x + 1/2) * 256 lies in [lo, hi]: ceil((lo - 128) / 256) to
// floor((hi - 128) / 256) (arithmetic shifts round toward -infinity).
int64_t first_centre(int64_t lo) {
    return (lo - kSubpixelHalf + kSubpixelOne - 1) >> kSubpixelBits;
}
int64_t last_centre(int64_t hi) {
    return (hi - kSubpixelHalf) >> kSubpixelBits;
}

// One screen triangle of the (possibly clipped) triangle; `front` is the facing of the
// original triangle, which every piece of it shares.
void emit(Fixed2 a, Fixed2 b, Fixed2 c, bool front, const ClipTriangle& triangle,
          const TrianglePlanes& planes, const Frame& frame, std::vector<SetupTriangle>& out) {
    int64_t area = doubled_area(a, b, c);
    if (area == 0) return;
    // Snapping can fold a sliver over; its sign then disagrees with the true facing and it
    // covers nothing its neighbours should not, so it is dropped as GPUs do.
    if (front != (area < 0)) return;
    if (area < 0) std::swap(b, c);  // wind so that the edge functions are positive inside

    int64_t min_x = std::min({a.x, b.x, c.x}), max_x = std::max({a.x, b.x, c.x});
    int64_t min_y = std::min({a.y, b.y, c.y}), max_y = std::max({a.y, b.y, c.y});
    int64_t x0 = std::max<int64_t>(first_centre(min_x), 0);
    int64_t x1 = std::min<int64_t>(last_centre(max_x), int64_t(frame.width) - 1);
    int64_t y0 = std::max<int64_t>(first_centre(min_y), 0);
    int64_t y1 = std::min<int64_t>(last_centre(max_y), int64_t(frame.height) - 1);
    if (x0 > x1 || y0 > y1) return;

    SetupTriangle& s = out.emplace_back();
    s.v[0] = a;
    s.v[1] = b;
    s.v[2] = c;
    s.min_x = int32_t(x0);
    s.max_x = int32_t(x1);
    s.min_y = int32_t(y0);
    s.max_y = int32_t(y1);
    s.triangle = triangle.id;
    // The key's value at each vertex, weighted by the vertex's plane: 1 (perspective: the sum
    // of the planes is 1 / w), or 2 zfar - its view depth (orthographic, w = 1: the planes are
    // the affine barycentrics), the depth read back from clip z = (2 d - (f + n)) / (f - n).
    double key[3] = {1, 1, 1};
    if (frame.orthographic)
        for (int i = 0; i < 3; ++i)
            key[i] = 2 * frame.zfar -
                     0.5 * (triangle.clip[i].z * (frame.zfar - frame.znear) + frame.zfar + frame.znear);
    s.sx = key[0] * planes.e[0][0] + key[1] * planes.e[1][0] + key[2] * planes.e[2][0];
    s.sy = key[0] * planes.e[0][1] + key[1] * planes.e[1][1] + key[2] * planes.e[2][1];
    s.s0 = key[0] * planes.e[0][2] + key[1] * planes.e[1][2] + key[2] * planes.e[2][2];
    s.back = !front;
    for (int k = 0; k < 3; ++k) {
        s.e1[k] = planes.e[1][k];
        s.e2[k] = planes.e[2][k];
    }
}

}  // namespace

Fixed2 snap(const glm::dvec4& clip, const Frame& frame) {
    double sx = (clip.x / clip.w * 0.5 + 0.5) * double(frame.width);
    double sy = (0.5 - clip.y / clip.w * 0.5) * double(frame.height);
    // Round half away from zero by truncation (inline, unlike std::lround); the guard band
    // keeps the values far inside the int32 range.
    auto round = [](double v) { return v >= 0.0 ? int32_t(v + 0.5) : -int32_t(-v + 0.5); };
    return {round(sx * double(kSubpixelOne)), round(sy * double(kSubpixelOne))};
}

void setup_triangle(const ClipTriangle& triangle, const Frame& frame,
                    std::vector<SetupTriangle>& out) {
    const uint8_t* oc = triangle.outcode;
    if (oc[0] & oc[1] & oc[2]) return;  // all outside one plane: nothing can be visible

    TrianglePlanes planes = triangle_planes(triangle.clip[0], triangle.clip[1], triangle.clip[2],
                                            frame.width, frame.height);
    if (planes.det == 0.0) return;  // seen edge-on
    bool front = planes.det > 0.0;
    if (!front && !triangle.double_sided) return;

    uint8_t crossed = oc[0] | oc[1] | oc[2];
    if (crossed == 0) {
        emit(triangle.screen[0], triangle.screen[1], triangle.screen[2], front, triangle, planes,
             frame, out);
        return;
    }
    glm::dvec4 polygon[kMaxClipVertices];
    int count = clip_triangle(triangle.clip[0], triangle.clip[1], triangle.clip[2], crossed, frame,
                              polygon);
    Fixed2 snapped[kMaxClipVertices];
    for (int i = 0; i < count; ++i) {
        // Clipping at the near plane leaves w >= znear; anything else is rounding gone wrong
        // and would divide by (nearly) zero.
        if (!(polygon[i].w > 0.0) || !std::isfinite(polygon[i].x) || !std::isfinite(polygon[i].y))
            return;
        snapped[i] = snap(polygon[i], frame);
    }
    for (int i = 1; i + 1 < count; ++i)
        emit(snapped[0], snapped[i], snapped[i + 1], front, triangle, planes, frame, out);
}

}  // namespace clshade::raster
