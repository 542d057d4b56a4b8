// Material textures in the direct pass: the kernels' float sampling (kernels/texture.h)
// against the double reference on every device, for each wrap mode and filter, on
// coordinates far outside [0, 1] and on high-contrast texels, with base colour,
// metallic-roughness, emissive and occlusion textures through both coordinate sets and
// KHR_texture_transforms, with vertex colours, specular-glossiness and specular textures; and the texels
// changing the material as Material's texture rules say, and the transform as the extension's examples say.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "passes/direct_lighting.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "scene/procedural.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

// The lighting scene, textured (test::add_random_textures), under six lights of every kind.
Scene textured_scene() {
    Scene s = test::lighting_test_scene();
    test::add_random_textures(s, 17);
    std::mt19937 light_rng(3);
    s.lights = test::random_lights(light_rng, 6, test::AllKinds);
    return s;
}

class TextureShading : public test::OnEachDevice {};

// Values a texture kind must move past the bound when it is left out (of the frame's 36864).
// The emissive sphere is a small part of the frame: leaving its texture out moves about 430
// values, the fewest of any kind here (occlusion about 13800, metallic-roughness 740 to 1330);
// a texture that did nothing would move none.
constexpr size_t kSeenTextureValues = 100;
// Values the mip levels must move past the bound (the test textures are minified 5-11x at
// 128 x 72, so nearly every textured value moves when they are left out).
constexpr size_t kSeenMipValues = 1000;

TEST_P(TextureShading, MatchesTheReferenceForEveryModel) {
    const Scene s = textured_scene();
    ASSERT_TRUE(features_of(s).textures);
    const GBuffer g = rasterize(s, s.camera, 128, 72);
    ASSERT_GT(g.covered(), 128u * 72u / 2);
    const DeviceScene ds = upload_scene(compute(), s, s.camera);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    LightingSettings base;
    base.background[0] = -7.0f;  // unwritten pixels show
    test::for_every_model_and_normalization(base, [&](LightingSettings settings) {
        const test::DirectPassCheck check =
            test::expect_direct_pass_matches_reference(compute(), s, ds, dg, g, settings);
        const ReferenceFrame& reference = check.reference;
        // The textures made a difference the check could see: the untextured frame is far
        // outside the bound almost everywhere the ground is, and each kind of texture
        // left out alone moves some values outside it too.
        Scene plain = s;
        for (Material& m : plain.materials)
            m.base_color_texture.index = m.emissive_texture.index = m.occlusion_texture.index =
                m.metallic_roughness_texture.index = -1;
        const test::LightingComparison untextured =
            test::compare_lighting(reference_direct_lighting(plain, s.camera, g, settings).image, reference);
        EXPECT_GT(untextured.over_tolerance, check.comparison.values / 8) << untextured.describe();
        // The mip levels made a difference too: the frame with every texture at its
        // finest level is outside the bound in many values.
        Scene finest = s;
        for (Texture& t : finest.textures) t.mips.clear();
        const test::LightingComparison unfiltered =
            test::compare_lighting(reference_direct_lighting(finest, s.camera, g, settings).image, reference);
        EXPECT_GT(unfiltered.over_tolerance, kSeenMipValues) << unfiltered.describe();
        for (TextureRef Material::*kind : {&Material::emissive_texture, &Material::occlusion_texture,
                                           &Material::metallic_roughness_texture}) {
            Scene without = s;
            for (Material& m : without.materials) (m.*kind).index = -1;
            const test::LightingComparison left_out = test::compare_lighting(
                reference_direct_lighting(without, s.camera, g, settings).image, reference);
            EXPECT_GT(left_out.over_tolerance, kSeenTextureValues) << left_out.describe();
        }
    });
}

// Vertex shading of the textured scene (the light per vertex, the textured material per
// pixel) against the reference, which makes the same split in double, for every model: the
// textures show, and the vertex light is shared with the untextured rule (an untextured
// material's colour is the one shade_vertices gives, to rounding, both checked against the
// reference).
TEST_P(TextureShading, VertexShadingMatchesTheReferenceForEveryModel) {
    const Scene s = textured_scene();
    const GBuffer g = rasterize(s, s.camera, 128, 72);
    const DeviceScene ds = upload_scene(compute(), s, s.camera);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    LightingSettings base;
    base.shading = Shading::Vertex;
    base.background[0] = -7.0f;  // unwritten pixels show
    test::for_every_model_and_normalization(base, [&](LightingSettings settings) {
        const test::DirectPassCheck check =
            test::expect_direct_pass_matches_reference(compute(), s, ds, dg, g, settings);
        Scene plain = s;
        for (Material& m : plain.materials)
            m.base_color_texture.index = m.emissive_texture.index = m.occlusion_texture.index =
                m.metallic_roughness_texture.index = -1;
        const test::LightingComparison untextured = test::compare_lighting(
            reference_direct_lighting(plain, s.camera, g, settings).image, check.reference);
        EXPECT_GT(untextured.over_tolerance, check.comparison.values / 8) << untextured.describe();
    });
}

// Scene s in both shadings and every model against the reference, and the part under test
// seen: the reference of `without` (s with that part left out; the same G-buffer) is outside
// the bound in more than `seen` values of every frame (but Lambert's, where the part changes
// the specular lobe alone, which Lambert does not have).
enum class Seen { EveryModel, SpecularModels };
void expect_both_shadings_match_and_see(ComputeContext& compute, const Scene& s, const Scene& without,
                                        size_t seen, Seen where = Seen::EveryModel) {
    const GBuffer g = rasterize(s, s.camera, 128, 72);
    const DeviceScene ds = upload_scene(compute, s, s.camera);
    const DeviceGBuffer dg = upload_gbuffer(compute, g);
    for (Shading shading : {Shading::Fragment, Shading::Vertex}) {
        LightingSettings base;
        base.shading = shading;
        base.background[0] = -7.0f;  // unwritten pixels show
        test::for_every_model_and_normalization(base, [&](LightingSettings settings) {
            const test::DirectPassCheck check =
                test::expect_direct_pass_matches_reference(compute, s, ds, dg, g, settings);
            if (where == Seen::SpecularModels && settings.model == LightingModel::Lambert) return;
            const test::LightingComparison left_out = test::compare_lighting(
                reference_direct_lighting(without, s.camera, g, settings).image, check.reference);
            EXPECT_GT(left_out.over_tolerance, seen) << to_string(shading) << ": " << left_out.describe();
        });
    }
}

// Values vertex colours must move past the bound when left out: an eighth of the frame's 36864.
// They colour four materials, the ground among them, so nearly every covered value moves.
constexpr size_t kSeenVertexColourValues = 36864 / 8;

// Vertex colours (COLOR_0) on the textured scene: alone on one material, times a base colour
// texture on two (one of them half metal), tinting a metal's specular colour on another; in both
// shadings and every model, against the reference, which interpolates them in double; and the
// colours made a difference the check could see.
TEST_P(TextureShading, VertexColoursMatchTheReferenceInBothShadings) {
    Scene s = textured_scene();
    test::add_random_vertex_colours(s, 19);
    Scene uncoloured = s;
    for (Material& m : uncoloured.materials) m.vertex_coloured = false;
    expect_both_shadings_match_and_see(compute(), s, uncoloured, kSeenVertexColourValues);
}

// KHR_materials_pbrSpecularGlossiness's texture on the textured scene (one material through the
// second coordinate set, one with a diffuse texture and a transform): its specular colour and
// glossiness remake the lobes per point, in both shadings and every model, against the
// reference; and the texture made a difference the check could see.
TEST_P(TextureShading, SpecularGlossinessTexturesMatchTheReferenceInBothShadings) {
    Scene s = textured_scene();
    test::add_random_specular_glossiness(s, 29);
    Scene factors_alone = s;
    for (Material& m : factors_alone.materials) m.specular_glossiness_texture.index = -1;
    expect_both_shadings_match_and_see(compute(), s, factors_alone, kSeenTextureValues);
}

// KHR_materials_specular's textures on the textured scene (strength and colour on a dielectric,
// the colour on a textured half-metal, whose metallic mix takes the point's F0), in both
// shadings and every model, against the reference; and the textures made a difference.
TEST_P(TextureShading, SpecularTexturesMatchTheReferenceInBothShadings) {
    Scene s = textured_scene();
    test::add_random_specular_textures(s, 31);
    Scene factors_alone = s;
    for (Material& m : factors_alone.materials)
        m.specular_texture.index = m.specular_colour_texture.index = -1;
    expect_both_shadings_match_and_see(compute(), s, factors_alone, kSeenTextureValues, Seen::SpecularModels);
}

// KHR_materials_unlit on the textured scene (a sphere, its base colour texture times its vertex
// colours; a metal with its vertex colours alone): each shows its base colour, textured and
// coloured, whatever the lights, in both shadings and every model, against the reference; and
// the texture and colours made a difference the check could see.
// The two unlit spheres cover about 450 of the frame's samples at 128 x 72; fewer than half of
// that would mean the check compared too little to say anything.
constexpr size_t kFewestUnlitSamples = 200;

TEST_P(TextureShading, UnlitMaterialsMatchTheReferenceInBothShadings) {
    Scene s = textured_scene();
    test::add_random_vertex_colours(s, 19);
    test::add_unlit_materials(s);
    ASSERT_TRUE(s.materials[3].unlit && s.materials[3].base_color_texture.index >= 0);
    Scene factors_alone = s;
    for (Material& m : factors_alone.materials)
        if (m.unlit) m.base_color_texture.index = -1, m.vertex_coloured = false;
    expect_both_shadings_match_and_see(compute(), s, factors_alone, kSeenTextureValues);
    // The lights do not reach an unlit point: without them, its colour is the same to the bit.
    const GBuffer g = rasterize(s, s.camera, 128, 72);
    Scene unlit_alone = s;
    unlit_alone.lights.clear();
    LightingSettings settings;
    const Image lit = reference_direct_lighting(s, s.camera, g, settings).image;
    const Image dark = reference_direct_lighting(unlit_alone, s.camera, g, settings).image;
    size_t unlit_samples = 0;
    for (size_t i = 0; i < g.pixel.size(); ++i) {
        if (!s.materials[g.material[i]].unlit) continue;
        ++unlit_samples;
        for (int c = 0; c < 3; ++c) {
            const size_t value = size_t(g.pixel[i]) * 4 + size_t(c);
            ASSERT_EQ(lit.rgba[value], dark.rgba[value]) << "sample " << i;
        }
    }
    EXPECT_GT(unlit_samples, kFewestUnlitSamples);
}

// A ground plane to the horizon, seen from just above it, under a 64 x 64 texture repeated
// many times: levels of detail from magnification up past the last level and to footprints
// whose next ray misses the plane (the rows just below the horizon), at grazing angles; with
// each minification rule, perspective and orthographic (tilted down, so the plane is grazed
// at every row).
Scene minified_ground(MipFilter mip, TextureFilter min_filter, bool orthographic) {
    Scene s;
    s.materials = {phong_material({0.8f, 0.7f, 0.6f}, {0.3f, 0.3f, 0.3f}, 40.0f, true)};
    append_grid(s, {-400, 0, 20}, {800, 0, 0}, {0, 0, -800}, 16, 0);
    for (const glm::vec3& p : s.positions)
        s.texcoords.push_back(glm::vec2(0.37f * p.x + 0.11f * p.z, 0.41f * p.z));
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    Texture t;
    t.width = t.height = 64;
    for (int k = 0; k < 64 * 64; ++k)
        t.texels.push_back(unit(rng) < 0.3f ? glm::vec4(0, 0, 0, 1)
                                            : glm::vec4(unit(rng), unit(rng), unit(rng), 1));
    t.mip_filter = mip;
    t.min_filter = min_filter;
    build_mip_levels(t);
    s.textures = {t};
    s.materials[0].base_color_texture.index = 0;
    std::mt19937 light_rng(9);
    s.lights = test::random_lights(light_rng, 3, test::AllKinds);
    s.ambient = glm::vec3(0.2f);
    finish_scene(s, {0.0f, 0.4f, 2.0f}, {0.0f, orthographic ? -2.0f : 0.3f, -20.0f});
    s.camera.orthographic = orthographic;
    s.camera.ymag = 1.5f;
    if (orthographic) s.camera.zfar = 2000.0f;  // an orthographic camera needs a far plane
    return s;
}

TEST_P(TextureShading, MipLevelsMatchTheReferenceFromMagnificationToGrazing) {
    for (bool orthographic : {false, true})
        for (auto [mip, min_filter] : {std::pair{MipFilter::Linear, TextureFilter::Linear},
                                       std::pair{MipFilter::Nearest, TextureFilter::Nearest},
                                       std::pair{MipFilter::Linear, TextureFilter::Nearest},
                                       std::pair{MipFilter::None, TextureFilter::Linear}}) {
            SCOPED_TRACE(std::string(orthographic ? "orthographic" : "perspective") + ", mip filter " +
                         std::to_string(int(mip)) + ", min filter " + std::to_string(int(min_filter)));
            const Scene s = minified_ground(mip, min_filter, orthographic);
            const GBuffer g = rasterize(s, s.camera, 160, 90);
            ASSERT_GT(g.covered(), 160u * 90u / 3);
            const DeviceScene ds = upload_scene(compute(), s, s.camera);
            const DeviceGBuffer dg = upload_gbuffer(compute(), g);
            LightingSettings settings;
            settings.background[0] = -7.0f;  // unwritten pixels show
            const test::DirectPassCheck check =
                test::expect_direct_pass_matches_reference(compute(), s, ds, dg, g, settings);
            if (mip == MipFilter::None) continue;
            Scene finest = s;
            finest.textures[0].mips.clear();
            const test::LightingComparison unfiltered = test::compare_lighting(
                reference_direct_lighting(finest, s.camera, g, settings).image, check.reference);
            EXPECT_GT(unfiltered.over_tolerance, kSeenMipValues) << unfiltered.describe();
        }
}

// With every feature compiled in (no specialisation), the same texels: the texture code is
// the same code whether or not the scene's features turned it on.
TEST_P(TextureShading, UnspecialisedProgramGivesTheSameImage) {
    const Scene s = textured_scene();
    const GBuffer g = rasterize(s, s.camera, 64, 36);
    const DeviceScene ds = upload_scene(compute(), s, s.camera);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    for (Shading shading : {Shading::Fragment, Shading::Vertex}) {
        LightingSettings specialised, everything;
        specialised.shading = everything.shading = shading;
        everything.specialize = false;
        const Image a = render_direct_lighting(compute(), ds, dg, specialised);
        const Image b = render_direct_lighting(compute(), ds, dg, everything);
        EXPECT_EQ(a.rgba, b.rgba) << to_string(shading);
    }
}

// A white texel leaves every coefficient as the factors made it; a texel t scales kd and ka
// by t and moves ks by ks_base (t - 1): the rule, by hand.
TEST(TextureMaterial, TheTexelMultipliesTheBaseColour) {
    Scene s;
    s.textures = {Texture{}};
    Material m = phong_material({0.5f, 0.25f, 1.0f}, {0.5f, 0.5f, 0.5f}, 10.0f);
    m.base_color_texture.index = 0;
    m.ks_base = {0.25f, 0.25f, 0.25f};
    const Material white = textured_material(s, m, {});
    EXPECT_EQ(white.kd, m.kd);
    EXPECT_EQ(white.ka, m.ka);
    EXPECT_EQ(white.ks, m.ks);
    const Material half = textured_material(s, m, {.base = {0.5, 0.0, 1.0}});
    EXPECT_EQ(half.kd, glm::vec3(0.25f, 0.0f, 1.0f));
    EXPECT_EQ(half.ks, glm::vec3(0.375f, 0.25f, 0.5f));  // 0.5 + 0.25 (t - 1)
    m.base_color_texture.index = -1;
    EXPECT_EQ(textured_material(s, m, {.base = glm::dvec3(0.5)}).kd, m.kd);  // untextured: unchanged
}

// An emissive texel multiplies the emission; an occlusion ao scales ka by 1 + strength (ao - 1),
// and neither touches the other coefficients.
TEST(TextureMaterial, EmissiveAndOcclusionTexels) {
    Scene s;
    s.textures = {Texture{}, Texture{}};
    Material m = phong_material({0.5f, 0.25f, 1.0f}, {0.5f, 0.5f, 0.5f}, 10.0f);
    m.emission = {2.0f, 1.0f, 0.5f};
    m.emissive_texture.index = 0;
    m.occlusion_texture.index = 1;
    m.occlusion_strength = 0.5f;
    const Material t =
        textured_material(s, m, {.base = glm::dvec3(0.25), .emissive = {0.5, 0.0, 1.0}, .occlusion = 0.5});
    EXPECT_EQ(t.emission, glm::vec3(1.0f, 0.0f, 0.5f));
    EXPECT_EQ(t.ka, m.ka * 0.75f);  // 1 + 0.5 (0.5 - 1)
    EXPECT_EQ(t.kd, m.kd);          // no base colour texture: its texel is ignored
    EXPECT_EQ(t.ks, m.ks);
    m.occlusion_strength = 0.0f;
    EXPECT_EQ(textured_material(s, m, {.occlusion = 0.0}).ka, m.ka);  // strength 0: no occlusion
    m.occlusion_strength = 1.0f;
    EXPECT_EQ(textured_material(s, m, {.occlusion = 0.0}).ka, glm::vec3(0.0f));
}

// A metallic-roughness texel scales the metallic (blue) and roughness (green) factors and the
// coefficients follow from them as the loader's rules make them, by hand: base (0.5, 0.25, 1)
// times the base texel (0.5, 1, 1), metal 0.5 x 1, roughness 0.5 x 0.5.
TEST(TextureMaterial, MetallicRoughnessTexelRemakesTheCoefficients) {
    Scene s;
    s.textures = {Texture{}, Texture{}};
    Material m = phong_material({0.1f, 0.1f, 0.1f}, {0.9f, 0.9f, 0.9f}, 3.0f);  // replaced wholly
    m.base_color_texture.index = 0;
    m.metallic_roughness_texture.index = 1;
    m.base_color = {0.5f, 0.25f, 1.0f};
    m.metallic = 0.5f, m.roughness = 0.5f;
    m.f0_dielectric = glm::vec3(0.04f);
    const Material t = textured_material(s, m, {.base = {0.5, 1.0, 1.0}, .metallic = 1.0, .roughness = 0.5});
    EXPECT_EQ(t.kd, glm::vec3(0.125f, 0.125f, 0.5f));  // base (1 - 0.5)
    EXPECT_EQ(t.ka, t.kd);
    EXPECT_FLOAT_EQ(t.ks.x, 0.145f);  // 0.04 x 0.5 + 0.25 x 0.5
    EXPECT_FLOAT_EQ(t.ks.z, 0.52f);
    EXPECT_EQ(t.ns, 510.0f);  // 2 / 0.25^4 - 2
    // Roughness 0 is the smoothest exponent, 1e6; roughness 1 the broadest, 1.
    EXPECT_EQ(textured_material(s, m, {.roughness = 0.0}).ns, 1e6f);
    m.roughness = 1.0f;
    EXPECT_EQ(textured_material(s, m, {.roughness = 1.0}).ns, 1.0f);
}

// KHR_texture_transform by the extension's own examples: offset (0, 1), rotation pi/2, scale
// 0.5 samples the image's lower left quadrant rotated clockwise (the unit triangle's corners
// land on (0, 1), (0, 0.5), (0.5, 1)); offset (0, 1) with scale (1, -1) flips v. Each through
// its texture coordinate set.
TEST(TextureTransform, TheExtensionsExamples) {
    Scene s;
    s.triangles = {{0, 1, 2}};
    s.texcoords = {{0, 0}, {1, 0}, {0, 1}};
    s.texcoords1 = {{0.2f, 0.3f}, {0.2f, 0.3f}, {0.2f, 0.3f}};
    TextureRef quadrant;
    quadrant.transform = {{0.0f, 1.0f}, float(std::numbers::pi / 2), {0.5f, 0.5f}};
    constexpr double kRotationRounding = 1e-7;  // pi/2 rounded to float: cos is 4e-8, not 0
    auto expect_at = [&](const TextureRef& ref, double b1, double b2, glm::dvec2 expected) {
        const glm::dvec2 uv = reference_texcoord(s, ref, 0, b1, b2);
        EXPECT_NEAR(uv.x, expected.x, kRotationRounding) << b1 << ", " << b2;
        EXPECT_NEAR(uv.y, expected.y, kRotationRounding) << b1 << ", " << b2;
    };
    expect_at(quadrant, 0, 0, {0.0, 1.0});
    expect_at(quadrant, 1, 0, {0.0, 0.5});
    expect_at(quadrant, 0, 1, {0.5, 1.0});
    TextureRef flipped;
    flipped.texcoord = 1;
    flipped.transform = {{0.0f, 1.0f}, 0.0f, {1.0f, -1.0f}};
    expect_at(flipped, 0.25, 0.25, {0.2, 0.7});
}

INSTANTIATE_TEST_SUITE_P(AllDevices, TextureShading, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
