// Robustness of the ray kernels: watertightness on closed meshes (rays at shared vertices
// and edges never slip through; a ray from inside always hits), no self-intersection of rays
// leaving a surface through cls_offset_ray_origin at scene scales 1e-3, 1 and 1e5 while a
// nearby parallel surface is still hit, +-0 direction components and axis-aligned rays, and
// NaN / infinite rays that miss without hanging; on the wide BVH both one ray a work-item and
// ray packets.
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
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

constexpr float nan = std::numeric_limits<float>::quiet_NaN();
constexpr float inf = std::numeric_limits<float>::infinity();

// Leaving rays make at least this cosine with the surface: a UV sphere with float vertices
// is convex only to ~1e-7 (its quads fold by rounding), so a ray within that of grazing
// could legitimately touch the neighbouring triangle.
constexpr float kMinLeavingCos = 1e-2f;
// The parallel plane sits this far from the first, relative to the scene scale: well above
// the largest offset cls_offset_ray_origin makes (1/65536 absolute below |x| = 1/32, i.e.
// 1.5% of a 1e-3 scene; 256 ulps, ~3e-5 relative, elsewhere).
constexpr float kPlaneGap = 0.05f;
// How long a batch of bad rays may take on a CPU device (it takes milliseconds): the kernel
// must finish, not merely eventually.
constexpr double kMaxBadBatchSeconds = 20.0;

glm::vec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    for (;;) {
        const glm::vec3 v(g(rng), g(rng), g(rng));
        const float l = glm::length(v);
        if (l > 1e-3f) return v / l;
    }
}

// The kernels each test runs: one ray a work-item, and over the wide BVH ray packets too
// (RayGrouping::Packets, which trace 8 rays together where they share an origin and signs).
std::vector<RayGrouping> groupings(BvhLayout layout) {
    if (layout == BvhLayout::Wide) return {RayGrouping::Single, RayGrouping::Packets};
    return {RayGrouping::Single};
}

std::string grouping_name(RayGrouping g) {
    return g == RayGrouping::Packets ? "packets" : "one ray a work-item";
}

// Subdivided icosahedron with shared vertices: closed, every edge in two triangles.
Scene icosphere(glm::vec3 centre, float radius, int levels) {
    const float g = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<glm::vec3> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                                {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    for (auto& p : v) p = glm::normalize(p);
    std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            v.push_back(glm::normalize(v[a] + v[b]));
            return mid[key] = static_cast<uint32_t>(v.size() - 1);
        };
        std::vector<glm::uvec3> next;
        for (auto t : f) {
            const uint32_t a = midpoint(t.x, t.y), b = midpoint(t.y, t.z), c = midpoint(t.z, t.x);
            next.insert(next.end(), {{t.x, a, c}, {t.y, b, a}, {t.z, c, b}, {a, b, c}});
        }
        f = next;
    }
    Scene s;
    for (auto p : v) s.positions.push_back(centre + radius * p);
    s.triangles = f;
    s.triangle_material.assign(f.size(), 0);
    return s;
}

// The cube [-1, 1]^3, each face a 4 x 4 grid: the grids' edge vertices are exact binary
// fractions, so neighbouring faces share them bit for bit.
Scene cube() {
    Scene s;
    test::append_grid(s, {-1, -1, 1}, {2, 0, 0}, {0, 2, 0}, 4, 0);    // +z
    test::append_grid(s, {1, -1, -1}, {-2, 0, 0}, {0, 2, 0}, 4, 0);   // -z
    test::append_grid(s, {1, -1, 1}, {0, 0, -2}, {0, 2, 0}, 4, 0);    // +x
    test::append_grid(s, {-1, -1, -1}, {0, 0, 2}, {0, 2, 0}, 4, 0);   // -x
    test::append_grid(s, {-1, 1, 1}, {2, 0, 0}, {0, 0, -2}, 4, 0);    // +y
    test::append_grid(s, {-1, -1, -1}, {2, 0, 0}, {0, 0, 2}, 4, 0);   // -y
    test::finish_scene(s, {0, 0, 5}, {0, 0, 0});
    return s;
}

class RayRobustness : public test::OnEachDeviceAndLayout {};

// Rays from inside at every vertex and at points along every edge; from outside at every
// vertex, continuing inward; and in random directions from inside. None may miss, on the kernel or the reference.
void expect_watertight(ComputeContext& compute, BvhLayout layout, const Scene& s, glm::vec3 inside, float outside_radius) {
    const Bvh bvh = build_bvh(s);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Ray> rays;
    for (glm::vec3 v : s.positions) {
        rays.push_back({inside, v - inside});
        // From outside through v towards a point inside, so that it enters the solid at v:
        // a ray that only touched v (a tangent at a convex corner; a whole cone of directions
        // at a cube's corner) could rightly miss.
        const glm::vec3 target = inside + 0.05f * outside_radius * random_unit(rng);
        const glm::vec3 o = v + outside_radius * glm::normalize(v - target);
        rays.push_back({o, v - o});
    }
    for (const glm::uvec3 t : s.triangles)
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 a = s.positions[t[k]], b = s.positions[t[(k + 1) % 3]];
            for (float f : {0.5f, unit(rng), unit(rng)}) {
                const glm::vec3 e = a + f * (b - a);
                rays.push_back({inside, e - inside});
            }
        }
    for (int i = 0; i < 20000; ++i) rays.push_back({inside, random_unit(rng)});
    // Bundles of 8 close directions from inside, as packets take them (one origin, mostly one
    // sign per axis).
    for (int bundle = 0; bundle < 1000; ++bundle) {
        const glm::vec3 axis = random_unit(rng);
        for (int k = 0; k < 8; ++k) rays.push_back({inside, axis + 0.02f * random_unit(rng)});
    }
    size_t reference_misses = 0;
    for (const Ray& r : rays) reference_misses += !reference_closest_hit(s, bvh, r).hit;
    EXPECT_EQ(reference_misses, 0u);
    for (RayGrouping g : groupings(layout)) {
        SCOPED_TRACE(grouping_name(g));
        RayTracer tracer(compute, bvh, {}, layout, g);
        const std::vector<RayHit> hits = tracer.closest(rays);
        const std::vector<uint8_t> any = tracer.any(rays);
        size_t kernel_misses = 0, any_misses = 0;
        for (size_t i = 0; i < rays.size(); ++i) {
            kernel_misses += !hits[i].hit();
            any_misses += !any[i];
        }
        EXPECT_EQ(kernel_misses, 0u) << "of " << rays.size() << " rays";
        EXPECT_EQ(any_misses, 0u);
    }
}

TEST_P(RayRobustness, IcosphereIsWatertight) {
    for (float scale : {1.0f, 1e5f}) {
        SCOPED_TRACE(scale);
        const glm::vec3 centre = scale * glm::vec3(0.31f, -0.17f, 0.23f);
        expect_watertight(compute(), layout(), icosphere(centre, scale, 3), centre + scale * glm::vec3(0.01f, 0.02f, -0.03f),
                          3.0f * scale);
    }
}

TEST_P(RayRobustness, CubeIsWatertight) {
    expect_watertight(compute(), layout(), cube(), glm::vec3(0.0f), 4.0f);
    expect_watertight(compute(), layout(), cube(), glm::vec3(0.123f, -0.456f, 0.789f), 4.0f);
}

TEST_P(RayRobustness, AxisAlignedRaysWithSignedZeros) {
    const Scene s = cube();
    const Bvh bvh = build_bvh(s);
    std::vector<Ray> rays;
    std::vector<float> expected_t;
    // Along each axis, both ways, from 5 units out, through interior points, grid lines,
    // the cube's own edges and corners (where the ray lies in two faces' planes and on the
    // slab planes of the nodes: 0 x inf = NaN in a slab test that is not careful), with each
    // combination of +0 and -0 in the other two components.
    const float across[] = {0.3f, -0.7f, 0.5f, 0.0f, 1.0f, -1.0f};
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {1.0f, -1.0f})
            for (float u : across)
                for (float v : across)
                    for (int zeros = 0; zeros < 4; ++zeros) {
                        glm::vec3 o, d;
                        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
                        o[axis] = -5.0f * sign;
                        o[a] = u;
                        o[b] = v;
                        d[axis] = sign;
                        d[a] = (zeros & 1) ? -0.0f : 0.0f;
                        d[b] = (zeros & 2) ? -0.0f : 0.0f;
                        rays.push_back({o, d});
                        expected_t.push_back(4.0f);
                    }
    for (RayGrouping g : groupings(layout())) {
        SCOPED_TRACE(grouping_name(g));
        RayTracer tracer(compute(), bvh, {}, layout(), g);
        const std::vector<RayHit> hits = tracer.closest(rays);
        const std::vector<uint8_t> any = tracer.any(rays);
        for (size_t i = 0; i < rays.size(); ++i) {
            ASSERT_TRUE(hits[i].hit()) << "ray " << i << " from " << rays[i].origin.x << ", "
                                       << rays[i].origin.y << ", " << rays[i].origin.z;
            EXPECT_EQ(hits[i].t, expected_t[i])
                << "ray " << i;  // exact: axis-aligned, power-of-two coordinates
            EXPECT_EQ(any[i], 1) << "ray " << i;
            const ReferenceHit ref = reference_closest_hit(s, bvh, rays[i]);
            ASSERT_TRUE(ref.hit) << "ray " << i;
            EXPECT_EQ(ref.t, 4.0) << "ray " << i;
            // The sign of a zero component must not change anything.
            if (i % 4 != 0) {
                EXPECT_EQ(hits[i].triangle, hits[i - i % 4].triangle) << "ray " << i;
                EXPECT_EQ(hits[i].t, hits[i - i % 4].t) << "ray " << i;
            }
        }
    }
}

TEST_P(RayRobustness, BadRaysMissAndTheKernelFinishes) {
    const Scene s = cube();
    const Bvh bvh = build_bvh(s);
    const glm::vec3 good_o(0.2f, 0.1f, 5.0f), good_d(0.0f, 0.0f, -1.0f);
    const std::vector<glm::vec3> bad_vectors = {{nan, 0, 0}, {0, nan, 0}, {0, 0, nan}, {nan, nan, nan}, {inf, 0, 0},
                                                {0, -inf, 0}, {0, 0, inf}, {inf, -inf, nan}};
    std::vector<Ray> rays;
    std::vector<bool> should_hit;
    for (int repeat = 0; repeat < 200; ++repeat) {
        for (glm::vec3 v : bad_vectors) {
            rays.push_back({v, good_d});
            should_hit.push_back(false);
            rays.push_back({good_o, v});
            should_hit.push_back(false);
            rays.push_back({good_o + v, good_d});  // NaN or inf in one component of the origin
            should_hit.push_back(false);
        }
        rays.push_back({good_o, glm::vec3(0.0f)});  // no direction
        should_hit.push_back(false);
        rays.push_back({good_o, glm::vec3(-0.0f)});
        should_hit.push_back(false);
        for (float tmax : {nan, 0.0f, -0.0f, -1.0f, -inf}) {
            rays.push_back({good_o, good_d, tmax});
            should_hit.push_back(false);
        }
        rays.push_back({good_o, good_d, inf});  // unbounded is fine
        should_hit.push_back(true);
        rays.push_back({good_o, good_d, 3.9f});  // stops before the cube
        should_hit.push_back(false);
        rays.push_back({good_o, 1e-30f * good_d, inf});  // tiny but valid direction (t ~ 4e30)
        should_hit.push_back(true);
    }
    for (RayGrouping g : groupings(layout())) {
        SCOPED_TRACE(grouping_name(g));
        RayTracer tracer(compute(), bvh, {}, layout(), g);
        const auto start = std::chrono::steady_clock::now();
        const std::vector<RayHit> hits = tracer.closest(rays);
        const std::vector<uint8_t> any = tracer.any(rays);
        const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
        EXPECT_LT(took.count(), kMaxBadBatchSeconds);
        for (size_t i = 0; i < rays.size(); ++i) {
            EXPECT_EQ(hits[i].hit(), should_hit[i]) << "ray " << i;
            EXPECT_EQ(bool(any[i]), should_hit[i]) << "ray " << i;
            EXPECT_EQ(reference_closest_hit(s, bvh, rays[i]).hit, should_hit[i]) << "ray " << i;
        }
    }
}

// A scene at `scale`: a UV sphere and two parallel tilted planes kPlaneGap x scale apart,
// placed off the origin (coordinates of the size of the scale) or across it.
struct OffsetScene {
    Scene scene;
    uint32_t sphere_end = 0, plane_a_end = 0;  // triangles [0, sphere_end) sphere, then A, then B
    glm::vec3 centre{0.0f}, plane_normal{0.0f};
};

OffsetScene offset_scene(float scale, glm::vec3 where) {
    OffsetScene o;
    o.centre = scale * (where + glm::vec3(0.0f, 3.0f, 0.0f));
    test::append_uv_sphere(o.scene, o.centre, scale, 48, 24, 0);
    o.sphere_end = static_cast<uint32_t>(o.scene.triangles.size());
    const glm::vec3 u = scale * glm::vec3(4.0f, 0.4f, 0.0f), v = scale * glm::vec3(0.0f, 0.3f, 4.0f);
    o.plane_normal = glm::normalize(glm::cross(u, v));
    const glm::vec3 corner = scale * (where - glm::vec3(2.0f, 0.0f, 2.0f));
    test::append_grid(o.scene, corner, u, v, 8, 0);
    o.plane_a_end = static_cast<uint32_t>(o.scene.triangles.size());
    test::append_grid(o.scene, corner + kPlaneGap * scale * o.plane_normal, u, v, 8, 0);
    return o;
}

// A point of triangle t computed in float from barycentrics, as a renderer reconstructs a
// hit, with its geometric normal.
void surface_point(const Scene& s, uint32_t t, std::mt19937& rng, glm::vec3& p, glm::vec3& n) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    float b1 = unit(rng), b2 = unit(rng);
    if (b1 + b2 > 1.0f) b1 = 1.0f - b1, b2 = 1.0f - b2;
    const glm::uvec3 v = s.triangles[t];
    const glm::vec3 a = s.positions[v.x], b = s.positions[v.y], c = s.positions[v.z];
    p = (1.0f - b1 - b2) * a + b1 * b + b2 * c;
    n = glm::normalize(glm::cross(b - a, c - a));
}

glm::vec3 leaving_direction(glm::vec3 n, std::mt19937& rng) {
    for (;;) {
        const glm::vec3 d = random_unit(rng);
        const float c = glm::dot(d, n);
        if (std::fabs(c) >= kMinLeavingCos) return c > 0 ? d : -d;
    }
}

void expect_no_self_hits(ComputeContext& compute, BvhLayout layout, float scale, glm::vec3 where) {
    SCOPED_TRACE(testing::Message() << "scale " << scale << ", placed at " << where.x << ", " << where.y << ", " << where.z);
    const OffsetScene o = offset_scene(scale, where);
    const Scene& s = o.scene;
    const Bvh bvh = build_bvh(s);
    std::mt19937 rng(17);
    enum Kind { SphereOut, SphereIn, TowardB, AwayFromB, BackToA };
    std::vector<Ray> rays;
    std::vector<Kind> kinds;
    std::vector<uint32_t> source;
    for (int i = 0; i < 6000; ++i) {
        const Kind kind = Kind(i % 5);
        uint32_t t = 0;
        std::uniform_int_distribution<uint32_t> sphere(0, o.sphere_end - 1), plane_a(o.sphere_end, o.plane_a_end - 1),
            plane_b(o.plane_a_end, uint32_t(s.triangles.size()) - 1);
        t = kind <= SphereIn ? sphere(rng) : (kind == BackToA ? plane_b(rng) : plane_a(rng));
        glm::vec3 p, n;
        surface_point(s, t, rng, p, n);
        if (kind <= SphereIn) {
            if (glm::dot(n, p - o.centre) < 0) n = -n;  // outward
            if (kind == SphereIn) n = -n;
        } else {
            n = o.plane_normal;
            if (kind == AwayFromB || kind == BackToA) n = -n;
        }
        glm::vec3 d = leaving_direction(n, rng);
        // Toward the other plane, steep enough to land inside it before its border.
        if (kind == TowardB || kind == BackToA) d = glm::normalize(n + 0.3f * random_unit(rng));
        rays.push_back({offset_ray_origin(p, n), d});
        kinds.push_back(kind);
        source.push_back(t);
    }
    for (RayGrouping g : groupings(layout)) {
        SCOPED_TRACE(grouping_name(g));
        RayTracer tracer(compute, bvh, {}, layout, g);
        const std::vector<RayHit> hits = tracer.closest(rays);
        size_t self = 0, sphere_hits_from_outside = 0, missed_plane = 0, counted_plane = 0;
        for (size_t i = 0; i < rays.size(); ++i) {
            const RayHit& h = hits[i];
            if (h.hit() && h.triangle == source[i]) ++self;
            switch (kinds[i]) {
                case SphereOut:  // a convex mesh: nothing of it lies outside a face
                    sphere_hits_from_outside += h.hit() && h.triangle < o.sphere_end;
                    break;
                case SphereIn:  // must cross the sphere's far side
                    EXPECT_TRUE(h.hit() && h.triangle < o.sphere_end) << "ray " << i;
                    break;
                case TowardB:
                case BackToA: {
                    // Only rays that land well inside the other plane's grid count.
                    const glm::vec3 at =
                        rays[i].origin + (kPlaneGap * scale /
                                          glm::dot(rays[i].direction,
                                                   kinds[i] == TowardB ? o.plane_normal : -o.plane_normal)) *
                                             rays[i].direction;
                    const glm::vec3 rel = (at - scale * (where - glm::vec3(2.0f, 0.0f, 2.0f))) / scale;
                    if (rel.x < 0.1f || rel.x > 3.9f || rel.z < 0.1f || rel.z > 3.9f) break;
                    ++counted_plane;
                    const bool on_other = kinds[i] == TowardB
                                              ? h.triangle >= o.plane_a_end
                                              : (h.triangle >= o.sphere_end && h.triangle < o.plane_a_end);
                    missed_plane += !(h.hit() && on_other);
                    break;
                }
                case AwayFromB:  // must not hit its own plane
                    EXPECT_FALSE(h.hit() && h.triangle >= o.sphere_end && h.triangle < o.plane_a_end)
                        << "ray " << i;
                    break;
            }
        }
        EXPECT_EQ(self, 0u);
        EXPECT_EQ(sphere_hits_from_outside, 0u);
        EXPECT_EQ(missed_plane, 0u) << "of " << counted_plane;
        EXPECT_GT(counted_plane, 1000u);
    }
}

TEST_P(RayRobustness, OffsetRaysNeverHitTheirOwnSurface) {
    for (float scale : {1e-3f, 1.0f, 1e5f}) {
        expect_no_self_hits(compute(), layout(), scale, glm::vec3(1.3f, 0.7f, -2.1f));  // off the origin
    }
    // Across the origin: coordinates near 0 take the float-offset branch.
    for (float scale : {1e-3f, 1.0f, 1e5f}) expect_no_self_hits(compute(), layout(), scale, glm::vec3(0.0f));
}

TEST_P(RayRobustness, DeviceOffsetEqualsHostOffset) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> lg(-6.0f, 6.0f);
    std::vector<cl_float4> p, n;
    std::vector<glm::vec3> expected;
    for (int i = 0; i < 4096; ++i) {
        glm::vec3 q = random_unit(rng) * std::pow(10.0f, lg(rng));
        if (i % 7 == 0) q.x = 0.0f;
        if (i % 11 == 0) q.y = -0.0f;
        const glm::vec3 m = random_unit(rng);
        p.push_back({{q.x, q.y, q.z, 0}});
        n.push_back({{m.x, m.y, m.z, 0}});
        expected.push_back(offset_ray_origin(q, m));
    }
    ComputeContext& c = compute();
    cl::Program program = c.program("kernels/trace_rays.cl");
    cl::Kernel k(program, "offset_ray_origins");
    cl::Buffer pb = c.upload(p), nb = c.upload(n), out = c.allocate(p.size() * sizeof(cl_float4), CL_MEM_WRITE_ONLY);
    k.setArg(0, cl_uint(p.size()));
    k.setArg(1, pb);
    k.setArg(2, nb);
    k.setArg(3, out);
    c.launch_1d(k, p.size());
    std::vector<cl_float4> got(p.size());
    c.queue().enqueueReadBuffer(out, CL_TRUE, 0, got.size() * sizeof(cl_float4), got.data());
    for (size_t i = 0; i < got.size(); ++i)
        for (int a = 0; a < 3; ++a)
            ASSERT_EQ(std::bit_cast<uint32_t>(got[i].s[a]), std::bit_cast<uint32_t>(expected[i][a])) << "point " << i;
}

INSTANTIATE_TEST_SUITE_P(AllDevices, RayRobustness, test::devices_and_layouts(), test::device_layout_test_name);

}  // namespace
}  // namespace clshade
