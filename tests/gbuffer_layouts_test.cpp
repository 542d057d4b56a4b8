// The candidate G-buffer layouts `bench lighting` measures (host/bench/gbuffer_layouts.cpp)
// decode to what they claim, so that the errors it reports are the layouts' own: octahedral
// normals within their quantisation's angle, positions from depth within float rounding of
// the rasterizer's, byte counts matching the copy kernels.
#include "bench/gbuffer_layouts.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "bench/bench_scene.hpp"
#include "bench/copy_pass.hpp"

namespace clshade {
namespace {

// 2 x 16-bit octahedral with the precise (best of four codes) encoding: Cigolle et al. 2014
// measure a largest error of 0.003 degrees, 5.2e-5 rad; decoding in float adds ~1e-7.
constexpr double octahedral_angle_bound = 5.5e-5;

double angle_between(glm::dvec3 a, glm::dvec3 b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

TEST(GBufferLayouts, OctahedralNormalsDecodeWithinTheirQuantisation) {
    std::vector<glm::vec3> normals = {
        {0, 0, 1},           {0, 0, -1},   {1, 0, 0},   {-1, 0, 0},     {0, 1, 0},      {0, -1, 0},
        {1, 1, 1},           {-1, -1, -1}, {1, -1, -1}, {1e-7f, 0, -1}, {0, 1e-7f, -1}, {0.6f, 0.8f, -1e-6f},
        {0.6f, -0.8f, 1e-6f}};
    std::mt19937 rng(31);
    std::normal_distribution<float> g;
    for (int i = 0; i < 200000; ++i) normals.push_back({g(rng), g(rng), g(rng)});
    double worst = 0;
    for (glm::vec3 n : normals) {
        const glm::dvec3 want = glm::normalize(glm::dvec3(n));
        const glm::dvec3 got = glm::normalize(glm::dvec3(decode_octahedral(encode_octahedral(n))));
        const double angle = angle_between(want, got);
        ASSERT_LE(angle, octahedral_angle_bound) << n.x << ", " << n.y << ", " << n.z;
        worst = std::max(worst, angle);
    }
    std::printf("    largest angle after the round trip: %.3g rad\n", worst);
    // A zero or non-finite normal encodes as +z rather than garbage.
    EXPECT_EQ(decode_octahedral(encode_octahedral(glm::vec3(0))), glm::vec3(0, 0, 1));
    EXPECT_EQ(decode_octahedral(encode_octahedral(glm::vec3(NAN, 0, 0))), glm::vec3(0, 0, 1));
}

TEST(GBufferLayouts, PositionsFromDepthMatchTheRasterizersWithinFloatRounding) {
    BenchScene bench = bench_scene();
    for (bool orthographic : {false, true}) {
        SCOPED_TRACE(orthographic ? "orthographic" : "perspective");
        bench.scene.camera.orthographic = orthographic;
        bench.scene.camera.ymag = 6.0f;
        bench.scene.camera.zfar = 200.0f;
        const GBuffer exact = rasterize(bench.scene, bench.scene.camera, 192, 108);
        ASSERT_GT(exact.covered(), 0u);
        GBufferLayout layout;
        layout.position_from_depth = true;
        const GBuffer decoded = decode_gbuffer(exact, layout, bench.scene.camera);
        const glm::dvec3 eye(bench.scene.camera.position);
        double worst = 0;
        for (size_t i = 0; i < exact.pixel.size(); ++i) {
            const glm::dvec3 P(exact.px[i], exact.py[i], exact.pz[i]),
                Q(decoded.px[i], decoded.py[i], decoded.pz[i]);
            // Both are float roundings of the same point, each a few operations on numbers of the
            // size of |eye| + |P - eye|: within 16 float ulps of that size.
            const double scale = glm::length(eye) + glm::length(P - eye);
            const double error = glm::length(P - Q) / scale;
            ASSERT_LE(error, 16 * 0x1.0p-24) << "pixel " << exact.pixel[i];
            worst = std::max(worst, error);
            // Everything else is the exact G-buffer's.
            ASSERT_EQ(decoded.nx[i], exact.nx[i]);
            ASSERT_EQ(decoded.material[i], exact.material[i]);
        }
        std::printf("    largest position difference: %.3g of the distance scale\n", worst);
    }
}

TEST(GBufferLayouts, ByteCountsAreThoseTheCopiesRead) {
    EXPECT_EQ(gbuffer_layout_bytes({}), copy_bytes_read);  // the float layout: copy_gbuffer's 44 B
    EXPECT_EQ(gbuffer_layout_bytes({true, false, false}), 42u);
    EXPECT_EQ(gbuffer_layout_bytes({false, true, false}), 28u);
    EXPECT_EQ(gbuffer_layout_bytes({false, false, true}), 36u);
    EXPECT_EQ(gbuffer_layout_bytes({true, true, true}), 18u);
}

}  // namespace
}  // namespace clshade
