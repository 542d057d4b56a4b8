#include "reference/ray_reference.hpp"

#include <array>
#include <cmath>

#include "common/error.hpp"
#include "scene/alpha_mask.hpp"

namespace clshade {

namespace {

// Relative error allowed for in the slab distances: (plane - origin) is exact for float
// inputs within 2^29 of each other, and the division adds half an ulp; four ulps of double
// keep the box test conservative with room to spare.
constexpr double kSlabSlack = 4.0 * 0x1p-53;

struct DRay {
    glm::dvec3 o, d;
};

bool usable(const Ray& r) {
    const auto finite = [](glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    return finite(r.origin) && finite(r.direction) && r.direction != glm::vec3(0.0f) && r.tmax > 0.0f;
}

// Whether the ray meets node n's box somewhere in [0, t_max]. A zero direction component
// is handled by position (inside the slab or not), so no 0 x inf arises.
bool meets_box(const DRay& r, const ClsBvhNode& n, double t_max) {
    const double lo[3] = {n.min_x, n.min_y, n.min_z}, hi[3] = {n.max_x, n.max_y, n.max_z};
    double t0 = 0.0, t1 = t_max;
    for (int k = 0; k < 3; ++k) {
        if (r.d[k] == 0.0) {
            if (r.o[k] < lo[k] || r.o[k] > hi[k]) return false;
            continue;
        }
        double a = (lo[k] - r.o[k]) / r.d[k], b = (hi[k] - r.o[k]) / r.d[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a - std::fabs(a) * kSlabSlack);
        t1 = std::min(t1, b + std::fabs(b) * kSlabSlack);
    }
    return t0 <= t1;
}

glm::dvec3 vertex(const Scene& s, uint32_t triangle, int k) {
    return glm::dvec3(s.positions[s.triangles[triangle][k]]);
}

double triple(glm::dvec3 d, glm::dvec3 a, glm::dvec3 b) {
    return glm::dot(d, glm::cross(a, b));
}

}  // namespace

ReferenceHit reference_intersect_triangle(const Scene& scene, uint32_t triangle, const Ray& ray, double tmax) {
    ReferenceHit h;
    if (!usable(ray)) return h;
    const glm::dvec3 o(ray.origin), d(ray.direction);
    const glm::dvec3 a = vertex(scene, triangle, 0) - o, b = vertex(scene, triangle, 1) - o,
                     c = vertex(scene, triangle, 2) - o;
    // Signed volumes of the ray with each edge: the same edge seen from the neighbouring
    // triangle gives exactly the negated value (cross(c, b) = -cross(b, c) in IEEE
    // arithmetic), so a ray through a shared edge is inside at least one of the two.
    const double u = triple(d, b, c), v = triple(d, c, a), w = triple(d, a, b);
    const bool inside = (u >= 0 && v >= 0 && w >= 0) || (u <= 0 && v <= 0 && w <= 0);
    const double det = u + v + w;
    if (!inside || det == 0.0) return h;
    // t from the plane through the short edge vectors, more accurate than from u, v, w.
    const glm::dvec3 normal = glm::cross(b - a, c - a);
    const double t = glm::dot(a, normal) / glm::dot(d, normal);
    if (!(t > 0.0) || !(t < tmax)) return h;
    h.hit = true;
    h.t = t;
    h.triangle = triangle;
    h.b1 = v / det;
    h.b2 = w / det;
    return h;
}

namespace {

template <bool Any>
ReferenceHit trace(const Scene& scene, const Bvh& bvh, const Ray& ray) {
    ReferenceHit best;
    if (!usable(ray) || is_empty(bvh)) return best;
    const DRay r{glm::dvec3(ray.origin), glm::dvec3(ray.direction)};
    double t_best = ray.tmax;
    // Both children are pushed, so at most one entry per level plus the one being expanded.
    std::array<uint32_t, 2 * kBvhMaxDepth + 2> stack;
    size_t sp = 0;
    stack[sp++] = 0;
    while (sp > 0) {
        const ClsBvhNode& n = bvh.nodes[stack[--sp]];
        if (!meets_box(r, n, t_best)) continue;
        if (n.count > 0) {
            for (uint32_t i = n.first; i < n.first + n.count; ++i) {
                const ReferenceHit h = reference_intersect_triangle(scene, bvh.triangles[i].id, ray, t_best);
                if (!h.hit || !alpha_keeps(scene, h.triangle, h.b1, h.b2)) continue;  // cut out: passed
                best = h;
                t_best = h.t;
                if (Any) return best;
            }
            continue;
        }
        if (sp + 2 > stack.size()) throw RuntimeError("reference traversal: BVH deeper than kBvhMaxDepth");
        stack[sp++] = n.first;
        stack[sp++] = static_cast<uint32_t>(&n - bvh.nodes.data()) + 1;
    }
    return best;
}

}  // namespace

ReferenceHit reference_closest_hit(const Scene& scene, const Bvh& bvh, const Ray& ray) {
    return trace<false>(scene, bvh, ray);
}

bool reference_any_hit(const Scene& scene, const Bvh& bvh, const Ray& ray) {
    return trace<true>(scene, bvh, ray).hit;
}

}  // namespace clshade
