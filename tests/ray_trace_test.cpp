// The ray-tracing kernels against the double-precision reference (host/reference/
// ray_reference.cpp) on thousands of rays in lighting-like scenes: the same hit or miss
// (apart from a counted, bounded number of rays that graze an edge), the same triangle
// (apart from exact ties on shared edges), t and barycentrics within named tolerances, and
// any-hit in agreement with closest-hit.
#include <bit>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "bvh/bvh.hpp"
#include "bvh/ray_offset.hpp"
#include "bvh/ray_tracer.hpp"
#include "reference/ray_reference.hpp"
#include "support/devices.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

// A disagreement about hit or miss is allowed only for a ray the reference sees pass within
// this barycentric distance of the hit triangle's boundary (float rounding of the sheared
// vertex coordinates moves edges by ~1e-7 of the coordinates' size, ~1e-5 of a triangle of
// these scenes; ten times that covers it), or at a grazing angle (below).
constexpr double kNearEdgeBarycentric = 1e-4;
// |cos| between ray and triangle normal below which the float test may decide either way.
constexpr double kGrazingCos = 1e-3;
// At most this fraction of the rays may be near-edge disagreements; in practice far fewer.
constexpr double kMaxDisagreementFraction = 2e-3;
// t error of the float kernel: the vertex coordinates relative to the origin are rounded to
// float (2^-24 of the largest of |origin|, |vertices|), the shear and edge functions add a
// few more roundings; 64 ulps of that scale, over |cos| for the stretching at grazing
// incidence, bounds it with room to spare.
constexpr double kTUlps = 64.0;
// Barycentric error: the same rounding, relative to the triangle's size rather than to t.
constexpr double kBarycentricTolerance = 1e-3;

double max_abs(glm::dvec3 v) {
    return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
}

struct Triangle {
    glm::dvec3 a, b, c;
};

Triangle triangle_of(const Scene& s, uint32_t t) {
    const glm::uvec3 v = s.triangles[t];
    return {glm::dvec3(s.positions[v.x]), glm::dvec3(s.positions[v.y]), glm::dvec3(s.positions[v.z])};
}

// Barycentric distance to the boundary (negative outside) and |cos| of the ray's plane
// crossing with triangle t, in double.
void grazing_measures(const Scene& s, uint32_t t, const Ray& ray, double& edge, double& cosine) {
    const Triangle tri = triangle_of(s, t);
    const glm::dvec3 o(ray.origin), d(ray.direction);
    const glm::dvec3 n = glm::cross(tri.b - tri.a, tri.c - tri.a);
    const double dn = glm::dot(d, n);
    cosine = std::fabs(dn) / (glm::length(d) * glm::length(n));
    if (dn == 0.0) {
        edge = 0.0;
        return;
    }
    const double t_plane = glm::dot(tri.a - o, n) / dn;
    const glm::dvec3 p = o + t_plane * d;
    const double area = glm::dot(n, n);
    const double l1 = glm::dot(glm::cross(tri.c - tri.a, p - tri.a), n) / -area;
    const double l2 = glm::dot(glm::cross(tri.b - tri.a, p - tri.a), n) / area;
    edge = std::min({1.0 - l1 - l2, l1, l2});
}

bool near_grazing(const Scene& s, uint32_t t, const Ray& ray) {
    double edge = 0, cosine = 0;
    grazing_measures(s, t, ray, edge, cosine);
    return std::fabs(edge) < kNearEdgeBarycentric || cosine < kGrazingCos;
}

glm::vec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    for (;;) {
        const glm::vec3 v(g(rng), g(rng), g(rng));
        const float l = glm::length(v);
        if (l > 1e-3f) return v / l;
    }
}

// Rays of four kinds: camera rays, rays between random points in and around the scene,
// the same with finite tmax, and diffuse bounces off the reference's camera hits.
std::vector<Ray> lighting_rays(const Scene& s, const Bvh& bvh, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Ray> rays;
    const glm::mat4 to_world = glm::inverse(s.camera.view);
    const uint32_t side = 48;
    for (uint32_t y = 0; y < side; ++y)
        for (uint32_t x = 0; x < side; ++x) {
            const float fx = (2.0f * (float(x) + unit(rng)) / float(side) - 1.0f) * std::tan(0.5f * s.camera.yfov);
            const float fy = (2.0f * (float(y) + unit(rng)) / float(side) - 1.0f) * std::tan(0.5f * s.camera.yfov);
            rays.push_back({s.camera.position, glm::vec3(to_world * glm::vec4(fx, fy, -1.0f, 0.0f))});
        }
    const glm::vec3 lo = s.bounds_min - 1.0f, hi = s.bounds_max + 1.0f;
    auto point = [&] { return lo + (hi - lo) * glm::vec3(unit(rng), unit(rng), unit(rng)); };
    for (int i = 0; i < 3000; ++i) rays.push_back({point(), random_unit(rng)});
    for (int i = 0; i < 2000; ++i) {
        const glm::vec3 a = point(), b = point();
        rays.push_back({a, b - a, 1.0f});  // a segment: tmax 1 in units of b - a
    }
    const size_t camera_rays = side * side;
    for (size_t i = 0; i < camera_rays; ++i) {
        const ReferenceHit h = reference_closest_hit(s, bvh, rays[i]);
        if (!h.hit) continue;
        const Triangle tri = triangle_of(s, h.triangle);
        const glm::vec3 p(tri.a * (1.0 - h.b1 - h.b2) + tri.b * h.b1 + tri.c * h.b2);
        glm::vec3 n = glm::normalize(glm::vec3(glm::cross(tri.b - tri.a, tri.c - tri.a)));
        if (glm::dot(n, rays[i].direction) > 0) n = -n;
        glm::vec3 d = random_unit(rng);
        if (glm::dot(d, n) < 0) d = -d;
        rays.push_back({offset_ray_origin(p, n), d});
    }
    return rays;
}

struct Agreement {
    size_t rays = 0, hits = 0, near_edge = 0, ties = 0;
    double worst_t_ulps = 0, worst_barycentric = 0;
};

Agreement compare(const Scene& s, const Bvh& bvh, const std::vector<Ray>& rays, const std::vector<RayHit>& kernel) {
    Agreement a;
    a.rays = rays.size();
    for (size_t i = 0; i < rays.size(); ++i) {
        const Ray& ray = rays[i];
        const ReferenceHit ref = reference_closest_hit(s, bvh, ray);
        const RayHit& k = kernel[i];
        if (ref.hit != k.hit()) {
            const uint32_t t = ref.hit ? ref.triangle : k.triangle;
            if (near_grazing(s, t, ray)) {
                ++a.near_edge;
                continue;
            }
            ADD_FAILURE() << "ray " << i << ": reference " << (ref.hit ? "hits" : "misses") << ", kernel "
                          << (k.hit() ? "hits" : "misses") << " triangle " << t;
            continue;
        }
        if (!ref.hit) continue;
        ++a.hits;
        ReferenceHit same = ref;
        if (k.triangle != ref.triangle) {
            // Allowed when the kernel's triangle is hit at the same distance (a shared edge or
            // vertex, or coplanar overlap) or the choice is made at an edge or grazing angle.
            same = reference_intersect_triangle(s, k.triangle, ray, std::numeric_limits<double>::infinity());
            const bool tie = same.hit && std::fabs(same.t - ref.t) <= 1e-6 * ref.t;
            if (!tie && !near_grazing(s, k.triangle, ray) && !near_grazing(s, ref.triangle, ray)) {
                ADD_FAILURE() << "ray " << i << ": reference triangle " << ref.triangle << " at t " << ref.t
                              << ", kernel triangle " << k.triangle << " at t " << k.t;
                continue;
            }
            ++a.ties;
            if (!same.hit) continue;
        }
        double edge = 0, cosine = 0;
        grazing_measures(s, same.triangle, ray, edge, cosine);
        const Triangle tri = triangle_of(s, same.triangle);
        const glm::dvec3 o(ray.origin);
        const double scale = std::max({max_abs(o), max_abs(tri.a), max_abs(tri.b), max_abs(tri.c)}) /
                             glm::length(glm::dvec3(ray.direction));
        const double ulp = 0x1p-24 * scale / std::max(cosine, kGrazingCos);
        const double t_ulps = std::fabs(double(k.t) - same.t) / ulp;
        a.worst_t_ulps = std::max(a.worst_t_ulps, t_ulps);
        EXPECT_LE(t_ulps, kTUlps) << "ray " << i << ": kernel t " << k.t << ", reference " << same.t;
        const double db = std::max(std::fabs(k.b1 - same.b1), std::fabs(k.b2 - same.b2));
        a.worst_barycentric = std::max(a.worst_barycentric, db);
        EXPECT_LE(db, kBarycentricTolerance) << "ray " << i;
    }
    return a;
}

class RayTrace : public test::OnEachDeviceAndLayout {};

TEST_P(RayTrace, ClosestHitMatchesReferenceOnLightingScene) {
    const Scene s = test::lighting_test_scene();
    const Bvh bvh = build_bvh(s);
    const std::vector<Ray> rays = lighting_rays(s, bvh, 1);
    RayTracer tracer(compute(), bvh, {}, layout());
    const Agreement a = compare(s, bvh, rays, tracer.closest(rays));
    EXPECT_LE(double(a.near_edge), kMaxDisagreementFraction * double(a.rays));
    EXPECT_GT(a.hits, a.rays / 3);  // the rays do test hits, not only misses
    std::cout << a.rays << " rays, " << a.hits << " hits, " << a.near_edge << " near-edge disagreements, " << a.ties
              << " ties, worst t error " << a.worst_t_ulps << " scaled ulps, worst barycentric error "
              << a.worst_barycentric << '\n';
}

TEST_P(RayTrace, ClosestHitMatchesReferenceOnDenseSpheres) {
    // Many small triangles (about 1e-2 of the scene): deeper trees, more shared edges.
    Scene s;
    for (int i = 0; i < 9; ++i)
        test::append_uv_sphere(s, glm::vec3(float(i % 3) * 2.2f, float(i / 3) * 2.2f, 0.0f), 1.0f, 96, 48, 0);
    test::append_grid(s, {-2, -2, -1.2f}, {8, 0, 0}, {0, 8, 0}, 16, 0);
    test::finish_scene(s, {2.2f, 2.2f, 9.0f}, {2.2f, 2.2f, 0.0f});
    const Bvh bvh = build_bvh(s);
    const std::vector<Ray> rays = lighting_rays(s, bvh, 2);
    RayTracer tracer(compute(), bvh, {}, layout());
    const Agreement a = compare(s, bvh, rays, tracer.closest(rays));
    EXPECT_LE(double(a.near_edge), kMaxDisagreementFraction * double(a.rays));
    std::cout << a.rays << " rays, " << a.hits << " hits, " << a.near_edge << " near-edge disagreements, " << a.ties
              << " ties, worst t error " << a.worst_t_ulps << " scaled ulps\n";
}

TEST_P(RayTrace, AnyHitAgreesWithClosestHit) {
    const Scene s = test::lighting_test_scene();
    const Bvh bvh = build_bvh(s);
    std::vector<Ray> rays = lighting_rays(s, bvh, 3);
    RayTracer tracer(compute(), bvh, {}, layout());
    const std::vector<RayHit> closest = tracer.closest(rays);
    // Each ray three times: as given, cut at half its closest hit (nothing nearer, so
    // unoccluded), and cut just beyond it (occluded).
    std::vector<Ray> shadow;
    std::vector<uint8_t> expected;
    for (size_t i = 0; i < rays.size(); ++i) {
        shadow.push_back(rays[i]);
        expected.push_back(closest[i].hit());
        if (!closest[i].hit()) continue;
        Ray r = rays[i];
        r.tmax = 0.5f * closest[i].t;
        shadow.push_back(r);
        expected.push_back(0);
        r.tmax = 1.01f * closest[i].t;
        shadow.push_back(r);
        expected.push_back(1);
    }
    const std::vector<uint8_t> any = tracer.any(shadow);
    size_t reference_disagreements = 0;
    for (size_t i = 0; i < shadow.size(); ++i) {
        EXPECT_EQ(any[i], expected[i]) << "ray " << i;
        if (bool(any[i]) != reference_any_hit(s, bvh, shadow[i])) ++reference_disagreements;
    }
    // The reference may differ only where closest-hit did (near-edge rays).
    EXPECT_LE(double(reference_disagreements), kMaxDisagreementFraction * double(shadow.size()));
}

TEST_P(RayTrace, EmptyBvhAndOneTriangle) {
    const Scene empty;
    RayTracer none(compute(), build_bvh(empty), {}, layout());
    const std::vector<Ray> rays = {{{0, 0, 1}, {0, 0, -1}}, {{0.2f, 0.2f, 1}, {0, 0, -1}}, {{0, 0, 0}, {0, 0, 0.0f}}};
    for (const RayHit& h : none.closest(rays)) EXPECT_FALSE(h.hit());
    for (uint8_t o : none.any(rays)) EXPECT_EQ(o, 0);

    Scene one;
    one.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    one.triangles = {{0, 1, 2}};
    RayTracer tracer(compute(), build_bvh(one), {}, layout());
    const std::vector<RayHit> h = tracer.closest(rays);
    ASSERT_TRUE(h[1].hit());
    EXPECT_EQ(h[1].triangle, 0u);
    EXPECT_FLOAT_EQ(h[1].t, 1.0f);
    EXPECT_FLOAT_EQ(h[1].b1, 0.2f);
    EXPECT_FLOAT_EQ(h[1].b2, 0.2f);
    EXPECT_FALSE(h[2].hit());  // zero direction
}

INSTANTIATE_TEST_SUITE_P(AllDevices, RayTrace, test::devices_and_layouts(), test::device_layout_test_name);

// The wide traversal tests a leaf's triangles in blocks of CLS_LEAF_LANES lanes; the binary
// one tests them one at a time. The lanes compute exactly what the scalar test computes and
// are taken in the same order, so both must report the same hits to the bit: t and
// barycentrics of the same triangle (apart from true ties, which the traversals' different
// leaf orders may break either way), and the same any-hit answers. Awkward cases included: rays aimed exactly at
// vertices (the exact-sign fallback), stacks of coincident triangles (ties, which the lower
// index wins) filling leaves of up to 16 triangles (several blocks), and sheared segments.
class RayLayouts : public test::OnEachDevice {};

// Two triangles meeting a ray at a shared vertex give t values that differ by the rounding of
// their own tests (a few operations on coordinates of the size of t): 16 ulps bounds it.
constexpr double kTieTUlps = 16.0;

TEST_P(RayLayouts, WideLeafBlocksGiveTheBinaryTraversalsHitsToTheBit) {
    Scene s;
    for (int i = 0; i < 4; ++i)
        test::append_uv_sphere(s, glm::vec3(float(i % 2) * 2.2f, float(i / 2) * 2.2f, 0.0f), 1.0f, 40, 20, 0);
    // 13 coincident copies of one triangle and 6 of another: identical centroids, so the
    // builder keeps each stack in one leaf (up to 16 triangles).
    for (int copy = 0; copy < 13; ++copy) test::add_triangle(s, {-3, -3, 2}, {-1, -3, 2}, {-3, -1, 2});
    for (int copy = 0; copy < 6; ++copy) test::add_triangle(s, {4, 4, -2}, {6, 4, -2}, {4, 6, -2});
    test::finish_scene(s, {1.1f, 1.1f, 8.0f}, {1.1f, 1.1f, 0.0f});
    const Bvh bvh = build_bvh(s);
    std::vector<Ray> rays = lighting_rays(s, bvh, 7);
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> unit(-4.0f, 6.0f);
    for (size_t v = 0; v < s.positions.size(); v += 3) {
        const glm::vec3 from(unit(rng), unit(rng), 5.0f);
        rays.push_back({from, s.positions[v] - from});       // through a vertex, unbounded
        rays.push_back({from, s.positions[v] - from, 1.0f}); // ending on it
    }
    for (int i = 0; i < 200; ++i) {
        const glm::vec3 from(unit(rng), unit(rng), 6.0f);
        rays.push_back({from, glm::vec3(-2.4f, -2.4f, 2.0f) - from});  // into the stack of 13
        rays.push_back({from, glm::vec3(4.6f, 4.6f, -2.0f) - from});   // into the stack of 6
    }
    RayTracer wide(compute(), bvh, {}, BvhLayout::Wide), binary(compute(), bvh, {}, BvhLayout::Binary);
    const std::vector<RayHit> w = wide.closest(rays), b = binary.closest(rays);
    ASSERT_EQ(w.size(), b.size());
    size_t hits = 0, stack_hits = 0, ties = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        ASSERT_EQ(w[i].hit(), b[i].hit()) << "ray " << i;
        if (!b[i].hit()) continue;
        ++hits;
        if (w[i].triangle != b[i].triangle) {
            // Two triangles the ray meets at (nearly) the same point, on a shared edge or
            // vertex: the traversals visit leaves in different orders, so either may come
            // first. It must be a true tie: the ray passes at an edge of both, and the two
            // t agree to the rounding of one triangle test (each triangle rounds its own).
            ++ties;
            EXPECT_TRUE(near_grazing(s, w[i].triangle, rays[i]) && near_grazing(s, b[i].triangle, rays[i]))
                << "ray " << i << ": triangles " << w[i].triangle << " and " << b[i].triangle;
            EXPECT_NEAR(w[i].t, b[i].t, kTieTUlps * std::numeric_limits<float>::epsilon() * b[i].t) << "ray " << i;
            continue;
        }
        stack_hits += b[i].triangle >= s.triangles.size() - 19;
        EXPECT_EQ(std::bit_cast<uint32_t>(w[i].t), std::bit_cast<uint32_t>(b[i].t)) << "ray " << i;
        EXPECT_EQ(std::bit_cast<uint32_t>(w[i].b1), std::bit_cast<uint32_t>(b[i].b1)) << "ray " << i;
        EXPECT_EQ(std::bit_cast<uint32_t>(w[i].b2), std::bit_cast<uint32_t>(b[i].b2)) << "ray " << i;
    }
    EXPECT_GT(hits, rays.size() / 3);  // the comparison is about hits, not misses
    EXPECT_LE(ties, hits / 20);        // rays through vertices make most of them
    EXPECT_GE(stack_hits, 300u);       // and the multi-block leaves are among them
    // The first of a stack of coincident triangles wins the tie in both.
    EXPECT_EQ(wide.any(rays), binary.any(rays));
}

// Ray packets (RayGrouping::Packets, kernels/bvh_traverse_packet.h) against the same wide BVH
// traced one ray a work-item: every ray tests the triangles its own traversal reaches with the
// same arithmetic, so the same hits to the bit (apart from ties between triangles that share a
// vertex or edge, which the packet's visiting order may break the other way) and the same
// any-hit answers.
constexpr size_t kPacketRays = CLS_PACKET_RAYS;

// What cls_packet_coherent decides for rays [first, first + 8): at least two valid rays with one
// origin, one sign per axis and no zero direction component.
bool coherent_packet(const std::vector<Ray>& rays, size_t first) {
    std::vector<const Ray*> valid;
    for (size_t i = first; i < std::min(rays.size(), first + kPacketRays); ++i) {
        const Ray& r = rays[i];
        bool finite = true;
        for (int a = 0; a < 3; ++a)
            finite = finite && std::isfinite(r.origin[a]) && std::isfinite(r.direction[a]);
        if (finite && r.tmax > 0.0f && r.direction != glm::vec3(0.0f)) valid.push_back(&r);
    }
    if (valid.size() < 2) return false;
    for (const Ray* r : valid)
        for (int a = 0; a < 3; ++a)
            if (r->origin[a] != valid[0]->origin[a] ||
                std::signbit(r->direction[a]) != std::signbit(valid[0]->direction[a]) ||
                r->direction[a] == 0.0f || !std::isfinite(1.0f / r->direction[a]))
                return false;
    return true;
}

bool share_a_vertex(const Scene& s, uint32_t t1, uint32_t t2) {
    const Triangle a = triangle_of(s, t1), b = triangle_of(s, t2);
    for (const glm::dvec3& p : {a.a, a.b, a.c})
        if (p == b.a || p == b.b || p == b.c) return true;
    return false;
}

TEST_P(RayLayouts, PacketsGiveTheSingleRayTraversalsHitsToTheBit) {
    Scene s;
    for (int i = 0; i < 9; ++i)
        test::append_uv_sphere(s, glm::vec3(float(i % 3) * 2.2f, float(i / 3) * 2.2f, 0.0f), 1.0f, 96, 48, 0);
    test::append_grid(s, {-2, -2, -1.2f}, {8, 0, 0}, {0, 8, 0}, 16, 0);
    for (int copy = 0; copy < 13; ++copy)
        test::add_triangle(s, {-1.5f, 5, 1.5f}, {-0.5f, 5, 1.5f}, {-1.5f, 6, 1.5f});
    test::finish_scene(s, {2.2f, 2.2f, 9.0f}, {2.2f, 2.2f, 0.0f});
    const Bvh bvh = build_bvh(s);
    const glm::vec3 eye = s.camera.position;
    const glm::mat4 to_world = glm::inverse(s.camera.view);
    std::vector<Ray> rays;
    // Camera rays through pixel centres in row order: eight neighbours a packet.
    const uint32_t width = 96, height = 64;
    const float h = std::tan(0.5f * s.camera.yfov);
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            const float fx = (2.0f * (float(x) + 0.5f) / float(width) - 1.0f) * h * 1.5f;
            const float fy = (1.0f - 2.0f * (float(y) + 0.5f) / float(height)) * h;
            rays.push_back({eye, glm::vec3(to_world * glm::vec4(fx, fy, -1.0f, 0.0f))});
        }
    // From the eye exactly at vertices, eight at a time (the exact-sign fallback in packets),
    // and at the stack of 13 coincident triangles (ties the lowest index wins).
    for (size_t v = 0; v < s.positions.size(); v += 37) rays.push_back({eye, s.positions[v] - eye});
    for (int i = 0; i < 64; ++i)
        rays.push_back({eye, glm::vec3(-1.2f + 0.01f * float(i % 8), 5.3f, 1.5f) - eye});
    // Awkward members of shared-origin groups: no direction, NaN, tmax 0 and negative, segments
    // ending before the surface, then a zero direction component (the group is traced one by one).
    const glm::vec3 d = rays[width * height / 2].direction;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<Ray> awkward = {{eye, d},
                                      {eye, glm::vec3(0.0f)},
                                      {eye, glm::vec3(nan, d.y, d.z)},
                                      {eye, d, 0.0f},
                                      {eye, d, -1.0f},
                                      {eye, d, 0.1f},
                                      {eye, d * 1.001f},
                                      {eye, d * 0.999f, 1e30f},
                                      {eye, d},
                                      {eye, {d.x, 0.0f, d.z}},
                                      {eye, d * 2.0f},
                                      {eye, d * 0.5f, 2.0f}};
    rays.insert(rays.end(), awkward.begin(), awkward.end());
    // Incoherent rays (traced one by one) and a last, short group.
    const std::vector<Ray> mixed = lighting_rays(s, bvh, 9);
    rays.insert(rays.end(), mixed.begin(), mixed.end());
    while (rays.size() % kPacketRays != 5) rays.pop_back();

    size_t coherent = 0;
    for (size_t first = 0; first < rays.size(); first += kPacketRays)
        coherent += coherent_packet(rays, first);
    ASSERT_GE(coherent, size_t(width * height / kPacketRays));  // most groups do go through the packet path
    ASSERT_LT(coherent, rays.size() / kPacketRays);             // and some do not

    RayTracer single(compute(), bvh, {}, BvhLayout::Wide);
    RayTracer packets(compute(), bvh, {}, BvhLayout::Wide, RayGrouping::Packets);
    const std::vector<RayHit> a = single.closest(rays), p = packets.closest(rays);
    ASSERT_EQ(a.size(), p.size());
    size_t hits = 0, ties = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        ASSERT_EQ(p[i].hit(), a[i].hit()) << "ray " << i;
        if (!a[i].hit()) continue;
        ++hits;
        if (p[i].triangle != a[i].triangle) {
            // A tie: two triangles around a vertex or along an edge the ray meets (rays aimed at
            // a vertex reach it at t = 1 in each triangle around it, give or take an ulp). Which
            // is kept depends on the order they are tested in, since each test's check against
            // the bound and its rounded division decide within an ulp; the two orders differ.
            ++ties;
            EXPECT_TRUE(share_a_vertex(s, p[i].triangle, a[i].triangle))
                << "ray " << i << ": triangles " << p[i].triangle << " and " << a[i].triangle;
            EXPECT_NEAR(p[i].t, a[i].t, kTieTUlps * std::numeric_limits<float>::epsilon() * a[i].t)
                << "ray " << i;
            continue;
        }
        EXPECT_EQ(std::bit_cast<uint32_t>(p[i].t), std::bit_cast<uint32_t>(a[i].t)) << "ray " << i;
        EXPECT_EQ(std::bit_cast<uint32_t>(p[i].b1), std::bit_cast<uint32_t>(a[i].b1)) << "ray " << i;
        EXPECT_EQ(std::bit_cast<uint32_t>(p[i].b2), std::bit_cast<uint32_t>(a[i].b2)) << "ray " << i;
    }
    EXPECT_GT(hits, rays.size() / 3);
    EXPECT_LE(ties, hits / 20);
    std::cout << rays.size() << " rays, " << coherent << " coherent packets, " << hits << " hits, " << ties
              << " ties\n";
    EXPECT_EQ(packets.any(rays), single.any(rays));

    // Any hit with bounds that differ within a packet: each camera ray cut before its closest
    // hit (unoccluded) or just beyond it (occluded), alternately, so packets end ray by ray.
    std::vector<Ray> shadow(rays.begin(), rays.begin() + width * height);
    std::vector<uint8_t> expected(shadow.size());
    for (size_t i = 0; i < shadow.size(); ++i) {
        if (!a[i].hit()) continue;
        shadow[i].tmax = (i % 3 == 0 ? 0.5f : 1.01f) * a[i].t;
        expected[i] = i % 3 != 0;
    }
    EXPECT_EQ(packets.any(shadow), expected);
}

TEST_P(RayLayouts, PacketsOnAnEmptyBvhAndOneTriangle) {
    // The first two share an origin and signs (a packet); the third has no direction.
    const std::vector<Ray> rays = {{{0.2f, 0.2f, 1}, {0.05f, 0.05f, -1}},
                                   {{0.2f, 0.2f, 1}, {0.1f, 0.1f, -1}},
                                   {{0, 0, 0}, {0, 0, 0.0f}}};
    RayTracer none(compute(), build_bvh(Scene{}), {}, BvhLayout::Wide, RayGrouping::Packets);
    for (const RayHit& h : none.closest(rays)) EXPECT_FALSE(h.hit());
    for (uint8_t o : none.any(rays)) EXPECT_EQ(o, 0);
    Scene one;
    one.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    one.triangles = {{0, 1, 2}};
    RayTracer tracer(compute(), build_bvh(one), {}, BvhLayout::Wide, RayGrouping::Packets);
    const std::vector<RayHit> h = tracer.closest(rays);
    ASSERT_TRUE(h[0].hit() && h[1].hit());
    EXPECT_FLOAT_EQ(h[0].t, 1.0f);
    EXPECT_FLOAT_EQ(h[0].b1, 0.25f);
    EXPECT_FLOAT_EQ(h[1].b1, 0.3f);
    EXPECT_FLOAT_EQ(h[1].b2, 0.3f);
    EXPECT_FALSE(h[2].hit());
    EXPECT_EQ(tracer.any(rays), (std::vector<uint8_t>{1, 1, 0}));
    EXPECT_THROW(RayTracer(compute(), build_bvh(one), {}, BvhLayout::Binary, RayGrouping::Packets),
                 InputError);
}

INSTANTIATE_TEST_SUITE_P(AllDevices, RayLayouts, testing::ValuesIn(test::test_devices()), test::device_test_name);

}  // namespace
}  // namespace clshade
