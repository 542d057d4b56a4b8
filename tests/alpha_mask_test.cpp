// alphaMode MASK in traced rays: the double-precision reference's rays pass the points texture
// alpha or vertex alpha cuts out (by hand, on a quad with one transparent quarter or half);
// shadow rays on every device let light through that part and nowhere else of the occluder (by
// hand); and the direct pass with shadows against the reference on the textured lighting scene
// with random alpha masks and vertex alpha, in both shadings. The path tracer's rays are checked sample for
// sample in path_trace_test.cpp (Texturing::AlphaMasked) and its two schedules against each other in
// path_wavefront_test.cpp.
#include "scene/alpha_mask.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bvh/bvh.hpp"
#include "passes/direct_lighting.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "reference/ray_reference.hpp"
#include "scene/procedural.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

// Where the occluder's alpha comes from: a texture, or its vertex colours (COLOR_0's alpha).
enum class AlphaSource { Texture, VertexColour };
const char* to_string(AlphaSource a) {
    return a == AlphaSource::Texture ? "texture alpha" : "vertex alpha";
}

// A floor (material 0, z = 0, x and y in [-3, 3]) under an occluder (material 1, the unit
// square x, y in [0, 1] at z = 1, both facing +z), cut at alpha 0.5. With texture alpha, the
// occluder's 2 x 2 nearest texture maps u = x, v = y; its quarter u, v < 0.5 has alpha 0, the
// rest alpha 1. With vertex alpha, each vertex's alpha is its x, which both triangles
// interpolate to x exactly: the half x < 0.5 is cut out.
Scene floor_and_occluder(AlphaSource source = AlphaSource::Texture) {
    Scene s;
    s.materials = {phong_material({0.8f, 0.8f, 0.8f}, {0.0f, 0.0f, 0.0f}, 1.0f),
                   phong_material({0.5f, 0.4f, 0.3f}, {0.0f, 0.0f, 0.0f}, 1.0f)};
    append_grid(s, {-3, -3, 0}, {6, 0, 0}, {0, 6, 0}, 2, 0);
    append_grid(s, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, 1, 1);
    for (const glm::vec3& p : s.positions)
        s.texcoords.push_back(p.z > 0.5f ? glm::vec2(p.x, p.y) : glm::vec2(0.0f));
    Texture t;
    t.width = t.height = 2;
    t.texels = {glm::vec4(1, 1, 1, 0), glm::vec4(1, 1, 1, 1), glm::vec4(1, 1, 1, 1), glm::vec4(1, 1, 1, 1)};
    t.wrap_s = t.wrap_t = TextureWrap::ClampToEdge;
    t.filter = t.min_filter = TextureFilter::Nearest;
    t.mip_filter = MipFilter::None;
    s.textures = {t};
    s.materials[1].base_color_texture.index = 0;
    s.materials[1].alpha_cutoff = 0.5f;
    if (source == AlphaSource::VertexColour) {
        s.materials[1].base_color_texture.index = -1;
        s.materials[1].vertex_coloured = true;
        for (const glm::vec3& p : s.positions)  // (the floor's are not used: it is not vertex_coloured)
            s.vertex_colours.push_back(glm::vec4(1.0f, 1.0f, 1.0f, p.z > 0.5f ? p.x : 1.0f));
    }
    finish_scene(s, {-0.5f, -1.5f, 7.0f}, {-0.5f, 0.5f, 0.0f});
    return s;
}

// Whether the ray straight down at (x, y) over the occluder passes it.
bool cut_out_at(AlphaSource source, glm::vec2 xy) {
    return xy.x < 0.5f && (source == AlphaSource::VertexColour || xy.y < 0.5f);
}

TEST(AlphaMaskRays, TheReferencePassesCutOutPointsAndMeetsKeptOnes) {
    for (AlphaSource source : {AlphaSource::Texture, AlphaSource::VertexColour}) {
        SCOPED_TRACE(to_string(source));
        const Scene s = floor_and_occluder(source);
        const Bvh bvh = build_bvh(s);
        // Straight down through the occluder's four quarters: a transparent one lets the ray
        // reach the floor (t 2 from z = 2), the others stop it at the occluder (t 1).
        struct Case {
            glm::vec2 xy;
            bool cut_out;
        };
        // (Off the quads' diagonals, so that one triangle of each is met.)
        for (const glm::vec2 xy :
             {glm::vec2(0.2f, 0.3f), glm::vec2(0.8f, 0.3f), glm::vec2(0.2f, 0.7f), glm::vec2(0.7f, 0.8f)}) {
            const Case c{xy, cut_out_at(source, xy)};
            Ray down;
            down.origin = {c.xy.x, c.xy.y, 2.0f};
            down.direction = {0, 0, -1};
            const ReferenceHit hit = reference_closest_hit(s, bvh, down);
            ASSERT_TRUE(hit.hit);
            EXPECT_EQ(s.triangle_material[hit.triangle], c.cut_out ? 0u : 1u) << c.xy.x << ", " << c.xy.y;
            EXPECT_DOUBLE_EQ(hit.t, c.cut_out ? 2.0 : 1.0);
            // Any hit up to just above the floor: only a kept occluder point.
            down.tmax = 1.5f;
            EXPECT_EQ(reference_any_hit(s, bvh, down), !c.cut_out) << c.xy.x << ", " << c.xy.y;
            // The occluder's triangle under the ray (met whatever its alpha): alpha_keeps, the test
            // the rasteriser applies too, says the same there.
            size_t met = 0;
            for (uint32_t t = 0; t < s.triangles.size(); ++t) {
                if (s.triangle_material[t] != 1) continue;
                const ReferenceHit h = reference_intersect_triangle(s, t, down, INFINITY);
                if (!h.hit) continue;
                ++met;
                EXPECT_EQ(alpha_keeps(s, t, h.b1, h.b2), !c.cut_out) << c.xy.x << ", " << c.xy.y;
            }
            EXPECT_EQ(met, 1u);
        }
    }
}

// Shading the same pixel by the scalar kernel (shadows) and the 8-lane one (none) rounds the
// same formulas in another order: a few float ulps.
constexpr float kKernelPairTolerance = 1e-5f;
// Floor points whose shadow ray meets the occluder's plane this close to a texel or quad edge
// are not judged: there float and double may take either side (the reference test bounds them).
constexpr float kEdgeMargin = 0.02f;

// Pixels each case of the shadow test (through the hole, in shadow) must be seen in: enough that
// a hole or shadow of the wrong shape or place could not pass unseen.
constexpr size_t kSeenPixels = 40;

class AlphaMaskShadows : public test::OnEachDevice {};

TEST_P(AlphaMaskShadows, LightPassesTheTransparentPartOnly) {
    for (AlphaSource source : {AlphaSource::Texture, AlphaSource::VertexColour}) {
        SCOPED_TRACE(to_string(source));
        Scene s = floor_and_occluder(source);
        Light sun;
        sun.type = LightType::Directional;
        sun.direction = glm::normalize(glm::vec3(-1, 0, -1));  // from +x, +z: the shadow falls 1 to -x
        sun.intensity = 2.0f;
        s.lights = {sun};
        const GBuffer g = rasterize(s, s.camera, 96, 96);
        const Bvh bvh = build_bvh(s);
        const DeviceScene ds = upload_scene(compute(), s, s.camera, &bvh);
        const DeviceGBuffer dg = upload_gbuffer(compute(), g);
        LightingSettings settings;
        settings.model = LightingModel::Lambert;
        const Image lit = render_direct_lighting(compute(), ds, dg, settings);
        settings.shadows = true;
        const Image shadowed = render_direct_lighting(compute(), ds, dg, settings);
        size_t through_hole = 0, in_shadow = 0, open = 0;
        for (size_t i = 0; i < g.covered(); ++i) {
            if (g.material[i] != 0) continue;
            // The shadow ray from floor point p meets z = 1 at (p.x + 1, p.y).
            const float u = g.px[i] + 1.0f, v = g.py[i];
            const auto near_edge = [](float w) {
                return std::fabs(w) < kEdgeMargin || std::fabs(w - 0.5f) < kEdgeMargin ||
                       std::fabs(w - 1.0f) < kEdgeMargin;
            };
            if (near_edge(u) || near_edge(v)) continue;
            const bool over_occluder = u > 0 && u < 1 && v > 0 && v < 1;
            const bool blocked = over_occluder && !cut_out_at(source, {u, v});
            const float* k = &shadowed.rgba[size_t(g.pixel[i]) * 4];
            const float* l = &lit.rgba[size_t(g.pixel[i]) * 4];
            ASSERT_GT(l[0], 0.1f);
            for (int c = 0; c < 3; ++c) {
                if (blocked)
                    EXPECT_EQ(k[c], 0.0f) << "pixel " << g.pixel[i] << " at " << g.px[i] << ", " << g.py[i];
                else
                    EXPECT_NEAR(k[c], l[c], kKernelPairTolerance * l[c]) << "pixel " << g.pixel[i];
            }
            in_shadow += blocked;
            through_hole += over_occluder && !blocked;
            open += !over_occluder;
        }
        // Every case was seen, over many pixels (at 96 x 96 the smallest, the light through the
        // texture's quarter hole, covers 55 judged pixels; the vertex-alpha half's shadow 104).
        std::printf("    %s: %zu pixels lit through the hole, %zu in shadow, %zu open\n", to_string(source),
                    through_hole, in_shadow, open);
        EXPECT_GT(through_hole, kSeenPixels);
        EXPECT_GT(in_shadow, kSeenPixels);
        EXPECT_GT(open, 1000u);
    }
}

// As DirectLighting.WithShadowsMatchesReference (direct_lighting_test.cpp): the float shadow
// ray and the double one may disagree where they graze a silhouette, and now also where they
// meet a texture alpha within rounding of the cutoff; each such value is off by a whole light.
constexpr double kShadowEdgeFraction = 0.005;

TEST_P(AlphaMaskShadows, MatchTheReferenceOnRandomMasks) {
    Scene s = test::lighting_test_scene();
    test::add_random_textures(s, 17, 0.1f);
    test::add_random_alpha_masks(s, 29);
    // Vertex alpha too: alone on material 1, times the texture's on the ground (5).
    test::add_random_vertex_colours(s, 53);
    s.materials[1].alpha_cutoff = 0.4f;
    std::mt19937 rng(808);
    s.lights = test::random_lights(rng, 6, test::AllKinds);
    const GBuffer g = rasterize(s, s.camera, 160, 90);
    const Bvh bvh = build_bvh(s);
    const DeviceScene ds = upload_scene(compute(), s, s.camera, &bvh);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    // The same scene with every occluder whole, for showing the masks mattered to the shadows.
    Scene opaque = s;
    for (Material& m : opaque.materials) m.alpha_cutoff = -1.0f;
    for (Shading shading : {Shading::Fragment, Shading::Vertex}) {
        LightingSettings settings;
        settings.normalization = Normalization::Physical;
        settings.shading = shading;
        settings.shadows = true;
        const Image kernel = render_direct_lighting(compute(), ds, dg, settings);
        const ReferenceFrame reference = reference_direct_lighting(s, s.camera, g, settings, 0, &bvh);
        const ReferenceFrame whole = reference_direct_lighting(opaque, opaque.camera, g, settings, 0, &bvh);
        const test::LightingComparison c = test::compare_lighting(kernel, reference);
        size_t brighter = 0;
        for (size_t i = 0; i < reference.image.rgba.size(); ++i)
            brighter += reference.image.rgba[i] > whole.image.rgba[i];
        std::printf("    %s: %s; %zu values lit through cut-out points\n", to_string(shading).c_str(),
                    c.describe().c_str(), brighter);
        EXPECT_EQ(c.non_finite, 0u);
        EXPECT_LE(double(c.over_tolerance), kShadowEdgeFraction * double(c.values)) << c.describe();
        EXPECT_GT(brighter, c.values / 100) << "light should pass the masks' holes";
    }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, AlphaMaskShadows, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
