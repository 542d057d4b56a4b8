// The loader's base colour textures (host/scene/base_color_textures.cpp): PNGs from data: URIs,
// bufferViews and files decoded from sRGB to linear, samplers read, and every texture that
// cannot be used a warning with the material left on its factor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "support/encoded_files.hpp"
#include "support/temp_dir.hpp"

namespace clshade {
namespace {

using nlohmann::json;
using test::base64;
using test::png_bytes;

// The 2 x 1 test image: sRGB codes (0, 128, 255, alpha 200) and (255, 64, 1, alpha 255).
const std::vector<uint8_t> kCodes = {0, 128, 255, 200, 255, 64, 1, 255};

double srgb_decoded(int code) {  // IEC 61966-2-1, by hand
    const double c = code / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// One triangle with TEXCOORD_0 and material 0 = `material`; `image` is the images[0] entry
// (its bytes in a data: URI, a bufferView or a file), `sampler` samplers[0] if not null.
// Binary data goes into the buffer; `image_bytes` for a bufferView image are appended to it.
std::string textured_scene(json material, json image, json sampler = nullptr,
                           const std::string& image_bytes = "") {
    std::string bin;
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const float uvs[] = {0, 0, 1, 0, 0, 1};
    bin.append(reinterpret_cast<const char*>(positions), sizeof positions);
    bin.append(reinterpret_cast<const char*>(uvs), sizeof uvs);
    json views = json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", sizeof positions}},
                              {{"buffer", 0}, {"byteOffset", sizeof positions}, {"byteLength", sizeof uvs}}});
    if (!image_bytes.empty()) {
        views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", image_bytes.size()}});
        bin += image_bytes;
    }
    json doc = {
        {"asset", {{"version", "2.0"}}},
        {"buffers",
         {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}}},
        {"bufferViews", views},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5126},
           {"count", 3},
           {"type", "VEC3"},
           {"min", {0, 0, 0}},
           {"max", {1, 1, 0}}},
          {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}}}},
        {"meshes",
         {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"material", 0}}}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"scenes", {{{"nodes", {0}}}}},
        {"scene", 0},
        {"materials", json::array({material})},
        {"images", json::array({image})},
        {"textures",
         json::array({sampler.is_null() ? json{{"source", 0}} : json{{"source", 0}, {"sampler", 0}}})},
    };
    if (!sampler.is_null()) doc["samplers"] = json::array({sampler});
    return doc.dump();
}

json textured_material(json pbr_extra = json::object()) {
    json pbr = {{"baseColorTexture", {{"index", 0}}}};
    pbr.update(pbr_extra);
    return {{"name", "painted"}, {"pbrMetallicRoughness", pbr}};
}

json data_uri_image(const std::string& bytes, const std::string& mime = "image/png") {
    return {{"uri", "data:" + mime + ";base64," + base64(bytes)}};
}

bool warned(const Scene& s, const std::string& needle) {
    for (const std::string& w : s.warnings)
        if (w.find(needle) != std::string::npos) return true;
    return false;
}

// 8-bit codes decode to these floats; the table's one rounding to float is the only error.
constexpr double kDecodeTolerance = 6e-8;  // half an ulp of 1 (float), and below

void expect_test_image(const Texture& t) {
    ASSERT_EQ(t.width, 2u);
    ASSERT_EQ(t.height, 1u);
    for (int k = 0; k < 2; ++k) {
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(t.texels[size_t(k)][c], srgb_decoded(kCodes[size_t(4 * k + c)]), kDecodeTolerance);
        EXPECT_NEAR(t.texels[size_t(k)][3], kCodes[size_t(4 * k + 3)] / 255.0,
                    kDecodeTolerance);  // alpha is linear
    }
}

TEST(TextureLoading, DataUriPngDecodedFromSrgbWithItsSampler) {
    test::TempDir dir;
    const json sampler = {{"wrapS", 33071}, {"wrapT", 33648}, {"magFilter", 9728}};
    const Scene s = load_scene(dir.write(
        "t.gltf", textured_scene(textured_material(), data_uri_image(png_bytes(2, 1, kCodes)), sampler)));
    ASSERT_EQ(s.textures.size(), 1u);
    expect_test_image(s.textures[0]);
    EXPECT_EQ(s.textures[0].wrap_s, TextureWrap::ClampToEdge);
    EXPECT_EQ(s.textures[0].wrap_t, TextureWrap::MirroredRepeat);
    EXPECT_EQ(s.textures[0].filter, TextureFilter::Nearest);
    EXPECT_EQ(s.materials[0].base_color_texture, 0);
    EXPECT_TRUE(features_of(s).textures);
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    // The texture coordinates reach the scene as written.
    ASSERT_EQ(s.texcoords.size(), 3u);
    EXPECT_EQ(s.texcoords[1], glm::vec2(1, 0));
}

TEST(TextureLoading, DefaultSamplerRepeatsAndBlends) {
    test::TempDir dir;
    const Scene s = load_scene(
        dir.write("t.gltf", textured_scene(textured_material(), data_uri_image(png_bytes(2, 1, kCodes)))));
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].wrap_s, TextureWrap::Repeat);
    EXPECT_EQ(s.textures[0].wrap_t, TextureWrap::Repeat);
    EXPECT_EQ(s.textures[0].filter, TextureFilter::Linear);
}

TEST(TextureLoading, PngFromABufferViewAndFromAFile) {
    test::TempDir dir;
    const std::string png = png_bytes(2, 1, kCodes);
    const Scene from_view = load_scene(dir.write(
        "v.gltf",
        textured_scene(textured_material(), {{"bufferView", 2}, {"mimeType", "image/png"}}, nullptr, png)));
    ASSERT_EQ(from_view.textures.size(), 1u);
    expect_test_image(from_view.textures[0]);
    dir.write("paint.png", png);
    const Scene from_file =
        load_scene(dir.write("f.gltf", textured_scene(textured_material(), {{"uri", "paint.png"}})));
    ASSERT_EQ(from_file.textures.size(), 1u);
    expect_test_image(from_file.textures[0]);
}

// The metal's share of ks follows the texture; the dielectric F0 does not.
TEST(TextureLoading, MetallicShareOfSpecularIsKept) {
    test::TempDir dir;
    const Scene s = load_scene(
        dir.write("t.gltf", textured_scene(textured_material({{"baseColorFactor", {0.5, 0.25, 1.0, 1.0}},
                                                              {"metallicFactor", 0.5}}),
                                           data_uri_image(png_bytes(2, 1, kCodes)))));
    const Material& m = s.materials[0];
    EXPECT_EQ(m.ks_base, glm::vec3(0.25f, 0.125f, 0.5f));  // base * metallic, exact
    EXPECT_EQ(m.kd, glm::vec3(0.25f, 0.125f, 0.5f));       // base * (1 - metallic)
    EXPECT_EQ(m.base_color_texture, 0);
}

TEST(TextureLoading, UnusableTexturesWarnAndLeaveTheFactor) {
    struct Case {
        const char* what;
        json material;
        json image;
        const char* warning;
    };
    const std::string jpeg("\xff\xd8\xff\xe0\x00\x10JFIF\x00", 11);
    std::string cut = png_bytes(2, 1, kCodes);
    cut.resize(cut.size() / 2);
    const Case cases[] = {
        {"missing file", textured_material(), {{"uri", "absent.png"}}, "could not be read"},
        {"JPEG", textured_material(), data_uri_image(jpeg, "image/jpeg"), "is not a PNG"},
        {"truncated PNG", textured_material(), data_uri_image(cut), "is not a readable PNG"},
        {"second texcoord set",
         {{"name", "painted"},
          {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}}}},
         data_uri_image(png_bytes(2, 1, kCodes)),
         "TEXCOORD_1, which is not read yet"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        test::TempDir dir;
        const Scene s = load_scene(dir.write("t.gltf", textured_scene(c.material, c.image)));
        EXPECT_TRUE(s.textures.empty());
        EXPECT_EQ(s.materials[0].base_color_texture, -1);
        EXPECT_FALSE(features_of(s).textures);
        EXPECT_TRUE(warned(s, c.warning)) << ::testing::PrintToString(s.warnings);
        EXPECT_TRUE(warned(s, "base colour factor alone")) << ::testing::PrintToString(s.warnings);
    }
}

// extras kd/ka/ks replace the base colour, texture and all.
TEST(TextureLoading, ExtrasCoefficientsReplaceTheTexture) {
    test::TempDir dir;
    json material = textured_material();
    material["extras"] = {{"kd", {0.5, 0.5, 0.5}}};
    const Scene s =
        load_scene(dir.write("t.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_EQ(s.materials[0].base_color_texture, -1);
    EXPECT_EQ(s.materials[0].ks_base, glm::vec3(0.0f));
    EXPECT_TRUE(s.textures.empty());
}

// The shipped demo (scripts/make_textured_scene.py): its three textures, one per sampler
// setting, all decoded, nothing to warn about.
TEST(TextureLoading, ShippedTexturedSceneLoadsEveryTexture) {
    const Scene s = load_scene(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/textured.gltf");
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    ASSERT_EQ(s.textures.size(), 3u);
    EXPECT_EQ(s.textures[0].filter, TextureFilter::Nearest);       // the checkerboard
    EXPECT_EQ(s.textures[1].wrap_s, TextureWrap::ClampToEdge);     // the gradient
    EXPECT_EQ(s.textures[2].wrap_s, TextureWrap::MirroredRepeat);  // the stripes
    for (const Material& m : s.materials) EXPECT_GE(m.base_color_texture, 0) << m.name;
}

}  // namespace
}  // namespace clshade
