#include "reference/normal_mapping.hpp"

#include <algorithm>
#include <cmath>

#include "reference/reference_shading.hpp"

namespace clshade {

namespace {

using glm::dvec3;

constexpr double unit_roundoff = 0x1p-24;
constexpr double anywhere = 2.0;  // the largest chord between unit vectors
// Twice the counted roundings, as the other bounds of the reference take them.
constexpr double kMargin = 2.0;
// Below this cosine between the triangle's winding and the G-buffer's geometric normal (which
// is the winding normal or its reverse), the float winding could come out on the other side:
// only near-degenerate triangles get there.
constexpr double kSideCosine = 0.5;

}  // namespace

MappedNormal reference_normal_mapped(const Scene& scene, const Material& m, uint32_t triangle, double b1,
                                     double b2, dvec3 N, dvec3 G, dvec3 texel, dvec3 texel_change) {
    MappedNormal out{N, 0.0};
    const double s = m.normal_scale, u = unit_roundoff;
    const dvec3 t((2.0 * texel.x - 1.0) * s, (2.0 * texel.y - 1.0) * s, 2.0 * texel.z - 1.0);
    const glm::uvec3 v = scene.triangles[triangle];
    const dvec3 p0(scene.positions[v.x]);
    const dvec3 winding = glm::cross(dvec3(scene.positions[v.y]) - p0, dvec3(scene.positions[v.z]) - p0);
    const double winding_dot = glm::dot(winding, G);
    const double side = winding_dot < 0.0 ? -1.0 : 1.0;
    dvec3 n, tangent;
    double length;
    if (!ref::normalize(side * N, n, length)) return out;
    const double w0 = 1.0 - b1 - b2;
    const glm::dvec4 T0(scene.tangents[v.x]), T1(scene.tangents[v.y]), T2(scene.tangents[v.z]);
    const glm::dvec4 T = w0 * T0 + b1 * T1 + b2 * T2;
    const dvec3 along = dvec3(T) - n * glm::dot(n, dvec3(T));
    const double along_length = glm::length(along);
    if (!ref::normalize(along, tangent, length)) return out;
    const dvec3 bitangent = (T.w < 0.0 ? -1.0 : 1.0) * glm::cross(n, tangent);
    const dvec3 tilted = tangent * t.x + bitangent * t.y + n * t.z;
    dvec3 unit;
    if (!ref::normalize(tilted, unit, length)) return out;
    out.normal = side * unit;

    // The float kernel's rounding, absolute errors step by step: the tangents' interpolation
    // (4 roundings of each weighted sum, relative to the sum of |weight| |T_k|, the w0 weight
    // itself two); the unit normal (a few ulps after normalising); the perpendicular part's
    // dot product, product and difference (relative to |T|); its direction error is that over
    // its length (twice, for normalising); the bitangent's cross product adds both directions'
    // errors and two roundings; the tilted vector sums three products of unit vectors with
    // t's components (each a direction error times the component, and 4 roundings of |t|_1);
    // the texel's own bilinear rounding (8 roundings of values <= 1) scaled by 2 |s|, and 2
    // more for 2 t - 1 and the scale.
    const double weights = std::fabs(w0) + std::fabs(b1) + std::fabs(b2);
    const double e_T = 6.0 * u * weights;
    const double e_n = 6.0 * u;
    const double e_along = e_T + 2.0 * e_n * weights + 4.0 * u * weights;
    const double e_tangent = 2.0 * e_along / along_length;
    const double e_bitangent = e_n + e_tangent + 2.0 * u;
    const double t1 = std::fabs(t.x) + std::fabs(t.y) + std::fabs(t.z);
    const double e_t = (8.0 * 2.0 + 4.0) * u * std::max(1.0, std::fabs(s));
    const double e_tilted = std::fabs(t.x) * e_tangent + std::fabs(t.y) * e_bitangent + std::fabs(t.z) * e_n +
                            4.0 * u * t1 + std::sqrt(3.0) * e_t;
    // The texel's change bound, through 2 t - 1 and the scale; the frame is orthonormal, so
    // the tilted vector moves by at most as much.
    const dvec3 dt(2.0 * std::fabs(s) * texel_change.x, 2.0 * std::fabs(s) * texel_change.y,
                   2.0 * texel_change.z);
    const double moved = glm::length(dt) + e_tilted;
    // Float may decide a sign or a degenerate frame differently: the side (a near-degenerate
    // triangle), the bitangent's sign (tangents of both handednesses meeting), the
    // perpendicular part (a tangent along the normal) or the tilted vector's length.
    const double e_w = 6.0 * u * weights;
    const bool undecided = std::fabs(winding_dot) < kSideCosine * glm::length(winding) * glm::length(G) ||
                           std::fabs(T.w) <= kMargin * e_w || along_length <= kMargin * e_along ||
                           length <= kMargin * moved;
    // A unit vector moves by at most twice the move of the vector over its length.
    out.error = undecided ? anywhere : std::min(anywhere, kMargin * 2.0 * moved / length);
    return out;
}

}  // namespace clshade
