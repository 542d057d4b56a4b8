// Real assets: the glTF 2.0 models Debian ships in assimp-testmodels (Khronos samples and
// assimp's own malformed files; scripts/setup.sh installs the package). Every file either
// loads or is refused with an InputError, never anything else; the valid ones that need
// what clshade implements load with their textures and no surprise, the broken ones are
// refused for the reason they were made for, and each one that loads renders in the direct
// pass within the double-precision reference's bound on every device.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "passes/direct_lighting.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "scene/default_light.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"

namespace clshade {
namespace {

namespace fs = std::filesystem;

const fs::path kSamples = "/usr/share/assimp/models/glTF2";

// Every .gltf and .glb under the samples folder, relative to it, sorted.
std::vector<std::string> sample_files() {
    std::vector<std::string> files;
    if (!fs::is_directory(kSamples)) return files;
    for (const auto& entry : fs::recursive_directory_iterator(kSamples)) {
        const std::string ext = entry.path().extension().string();
        if (ext == ".gltf" || ext == ".glb") files.push_back(fs::relative(entry.path(), kSamples).string());
    }
    std::sort(files.begin(), files.end());
    return files;
}

// Samples that must load, with how many textures they must decode.
const std::map<std::string, size_t> kMustLoad = {
    {"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", 0},
    {"BoxTextured-glTF/BoxTextured.gltf", 1},
    {"BoxTextured-glTF-Binary/BoxTextured.glb", 1},
    {"BoxTextured-glTF-Embedded/BoxTextured.gltf", 1},
    {"BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", 1},  // its diffuseTexture
    // One image as base colour (sRGB, TEXCOORD_0) and metallic-roughness (linear, TEXCOORD_1).
    {"BoxTexcoords-glTF/boxTexcoords.gltf", 2},
    {"cameras/Cameras.gltf", 0},
    {"textureTransform/TextureTransformTest.gltf", 5},
    // Base colour (PNG), metallic-roughness and the labels' emissive texture, and the six
    // glTF textures its normal maps use (one image a JPEG; each texture decoded once).
    {"ClearCoat-glTF/ClearCoatTest.gltf", 9},
    {"simple_skin/simple_skin.gltf", 0},                                      // a skin (two joints)
    {"glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", 0},  // morph targets, weights 0
};

// Files that must be refused, and a phrase the refusal must contain.
const std::map<std::string, std::string> kMustRefuse = {
    {"draco/2CylinderEngine.gltf", "KHR_draco_mesh_compression"},
    {"BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", "KHR_technique_webgl"},
    {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "not finite"},
    {"IndexOutOfRange/IndexOutOfRange.gltf", "out of range"},
    {"RecursiveNodes/RecursiveNodes.gltf", "node cycle"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf",
     "primitive of points, which clshade does not draw"},
    {"MissingBin/BoxTextured.gltf", "File not found"},
};

TEST(KhronosSamples, EveryFileLoadsOrIsRefusedClearly) {
    const std::vector<std::string> files = sample_files();
    ASSERT_GE(files.size(), 40u) << kSamples << " is missing or incomplete: install assimp-testmodels "
                                 << "(scripts/setup.sh does)";
    size_t loaded = 0;
    for (const std::string& file : files) {
        SCOPED_TRACE(file);
        try {
            const Scene s = load_scene(kSamples / file);
            ++loaded;
            EXPECT_FALSE(kMustRefuse.count(file)) << "loaded, but should be refused";
            const auto expected = kMustLoad.find(file);
            if (expected != kMustLoad.end()) {
                EXPECT_EQ(s.textures.size(), expected->second);
            }
        } catch (const InputError& e) {
            EXPECT_FALSE(kMustLoad.count(file)) << e.what();
            const auto expected = kMustRefuse.find(file);
            if (expected != kMustRefuse.end()) {
                EXPECT_NE(std::string(e.what()).find(expected->second), std::string::npos) << e.what();
            }
        }
    }
    EXPECT_GE(loaded, kMustLoad.size());
}

// The glTF tutorial's SimpleSkin: a strip of 1 x 2 (x in 0..1, y in 0..2) whose two joints at
// rest, each with inverse bind matrix translate(-0.5, -1, 0) under the joint at (0, 1, 0), pose
// it translated by (-0.5, 0, 0), centred on the y axis as the tutorial shows it.
TEST(KhronosSamples, SimpleSkinIsPosedByItsJoints) {
    const Scene s = load_scene(kSamples / "simple_skin/simple_skin.gltf");
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    constexpr float kTolerance = 1e-6f;  // the file's floats, moved by exact halves
    EXPECT_NEAR(s.bounds_min.x, -0.5f, kTolerance);
    EXPECT_NEAR(s.bounds_max.x, 0.5f, kTolerance);
    EXPECT_NEAR(s.bounds_min.y, 0.0f, kTolerance);
    EXPECT_NEAR(s.bounds_max.y, 2.0f, kTolerance);
}

// The specular-glossiness box: its diffuse texture is the base colour texture, its factors
// give kd = 1 - 0.2 and ks = 0.2 (glossiness 1: the sharpest lobe), and nothing is warned of.
TEST(KhronosSamples, SpecularGlossinessBoxUsesItsDiffuseTexture) {
    const Scene s = load_scene(kSamples / "BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf");
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    ASSERT_EQ(s.materials.size(), 1u);
    const Material& m = s.materials[0];
    EXPECT_EQ(m.base_color_texture.index, 0);
    constexpr float kTolerance = 1e-6f;  // the file's 0.2 as a float, and 1 - it
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(m.kd[c], 0.8f, kTolerance);
        EXPECT_NEAR(m.ks[c], 0.2f, kTolerance);
    }
    EXPECT_EQ(m.ns, CLS_MAX_DERIVED_NS);
}

// The texture transform sample needs only what it uses: no warning but the unlit one the CLI
// gives, which load_scene does not.
TEST(KhronosSamples, TextureTransformSampleLoadsWithoutWarnings) {
    const Scene s = load_scene(kSamples / "textureTransform/TextureTransformTest.gltf");
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    size_t transformed = 0;
    for (const Material& m : s.materials) transformed += !m.base_color_texture.transform.identity();
    EXPECT_EQ(transformed, 6u);  // offset U, V, UV; rotation; scale; all three
}

class KhronosSampleShading : public test::OnEachDevice {};

// Each sample that loads, lit as the CLI lights an unlit scene (a headlight), through the
// direct pass against the reference: real assets' textures, samplers and transforms, their
// normals and their cameras, within the same bound as the synthetic scenes.
TEST_P(KhronosSampleShading, LoadedSamplesMatchTheReference) {
    size_t rendered = 0;
    for (const std::string& file : sample_files()) {
        Scene s;
        try {
            s = load_scene(kSamples / file);
        } catch (const InputError&) {
            continue;  // EveryFileLoadsOrIsRefusedClearly checks the refusals
        }
        SCOPED_TRACE(file);
        if (!has_light_sources(s)) s.lights.push_back(headlight(s.camera));
        const GBuffer g = rasterize(s, s.camera, 96, 72);
        if (g.covered() == 0) continue;
        const DeviceScene ds = upload_scene(compute(), s, s.camera);
        const DeviceGBuffer dg = upload_gbuffer(compute(), g);
        LightingSettings settings;
        settings.background[0] = -7.0f;  // unwritten pixels show
        test::expect_direct_pass_matches_reference(compute(), s, ds, dg, g, settings);
        ++rendered;
    }
    std::printf("    %zu samples rendered\n", rendered);
    EXPECT_GE(rendered, kMustLoad.size());
}

INSTANTIATE_TEST_SUITE_P(AllDevices, KhronosSampleShading, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
