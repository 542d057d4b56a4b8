// The loader's material textures (host/scene/material_textures.cpp): PNGs and JPEGs from data:
// URIs, bufferViews and files, colour textures decoded from sRGB to linear and occlusion
// linearly, samplers read, and every texture that cannot be used a warning with the material
// left on its factor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "scene/scene.hpp"
#include "support/encoded_files.hpp"
#include "support/temp_dir.hpp"

namespace clshade {
namespace {

using nlohmann::json;
using test::base64;
using test::jpeg_bytes;
using test::JpegColours;
using test::png_bytes;

// The 2 x 1 test image: sRGB codes (0, 128, 255, alpha 200) and (255, 64, 1, alpha 255).
const std::vector<uint8_t> kCodes = {0, 128, 255, 200, 255, 64, 1, 255};

double srgb_decoded(int code) {  // IEC 61966-2-1, by hand
    const double c = code / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// One triangle with TEXCOORD_0 (and TEXCOORD_1, the same coordinates mirrored, if
// `second_set`) and material 0 = `material`; `image` is the images[0] entry (its bytes in a
// data: URI, a bufferView or a file), `sampler` samplers[0] if not null. Binary data goes into
// the buffer; `image_bytes` for a bufferView image are appended to it.
std::string textured_scene(json material, json image, json sampler = nullptr,
                           const std::string& image_bytes = "", bool second_set = false,
                           const std::vector<float>& tangents = {}) {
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
    json attributes = {{"POSITION", 0}, {"TEXCOORD_0", 1}};
    json accessors =
        json::array({{{"bufferView", 0},
                      {"componentType", 5126},
                      {"count", 3},
                      {"type", "VEC3"},
                      {"min", {0, 0, 0}},
                      {"max", {1, 1, 0}}},
                     {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}}});
    if (second_set) {
        const float mirrored[] = {1, 1, 0, 1, 1, 0};
        views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", sizeof mirrored}});
        bin.append(reinterpret_cast<const char*>(mirrored), sizeof mirrored);
        accessors.push_back(
            {{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}});
        attributes["TEXCOORD_1"] = accessors.size() - 1;
    }
    if (!tangents.empty()) {  // 4 floats per vertex, or another count to make a wrong type
        views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", tangents.size() * 4}});
        bin.append(reinterpret_cast<const char*>(tangents.data()), tangents.size() * 4);
        accessors.push_back({{"bufferView", views.size() - 1},
                             {"componentType", 5126},
                             {"count", 3},
                             {"type", tangents.size() == 12 ? "VEC4" : "VEC3"}});
        attributes["TANGENT"] = accessors.size() - 1;
    }
    json doc = {
        {"asset", {{"version", "2.0"}}},
        {"buffers",
         {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}}},
        {"bufferViews", views},
        {"accessors", accessors},
        {"meshes", {{{"primitives", {{{"attributes", attributes}, {"material", 0}}}}}}},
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

// A baseline JPEG claiming to be width x height in its SOF0 segment.
std::string with_claimed_size(std::string jpeg, uint16_t width, uint16_t height) {
    const size_t sof = jpeg.find("\xff\xc0");
    jpeg[sof + 5] = char(height >> 8), jpeg[sof + 6] = char(height);
    jpeg[sof + 7] = char(width >> 8), jpeg[sof + 8] = char(width);
    return jpeg;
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

// White texels everywhere give material m the coefficients the loader made from its factors.
void expect_white_texels_keep_the_factors(const Scene& s, const Material& m) {
    const Material white = textured_material(s, m, {});
    for (int c = 0; c < 3; ++c) {
        EXPECT_FLOAT_EQ(white.kd[c], m.kd[c]);
        EXPECT_FLOAT_EQ(white.ks[c], m.ks[c]);
    }
    EXPECT_FLOAT_EQ(white.ns, m.ns);
}

// extras "ns" on `material` (over the test image): the texture that would make the exponent
// (`kind`) is dropped, the exponent is the given one, and the base colour texture stays.
void expect_given_exponent_drops(const test::TempDir& dir, json material, TextureRef Material::*kind) {
    material["extras"] = {{"ns", 40}};
    const Scene given =
        load_scene(dir.write("n.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_EQ((given.materials[0].*kind).index, -1);
    EXPECT_EQ(given.materials[0].ns, 40.0f);
    EXPECT_GE(given.materials[0].base_color_texture.index, 0);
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
    EXPECT_EQ(s.materials[0].base_color_texture.index, 0);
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
    // No minFilter: trilinear, as the Khronos sample viewer does, with levels 2 x 1 and 1 x 1.
    EXPECT_EQ(s.textures[0].min_filter, TextureFilter::Linear);
    EXPECT_EQ(s.textures[0].mip_filter, MipFilter::Linear);
    ASSERT_EQ(s.textures[0].levels(), 2u);
    EXPECT_EQ(s.textures[0].level(1).width, 1u);
}

// Each glTF minFilter as the filter within a level and between levels; mip levels built only
// where a rule between levels uses them.
TEST(TextureLoading, MinificationFiltersFromTheSampler) {
    struct Case {
        int gl;
        TextureFilter within;
        MipFilter between;
    };
    const Case cases[] = {
        {9728, TextureFilter::Nearest, MipFilter::None},    {9729, TextureFilter::Linear, MipFilter::None},
        {9984, TextureFilter::Nearest, MipFilter::Nearest}, {9985, TextureFilter::Linear, MipFilter::Nearest},
        {9986, TextureFilter::Nearest, MipFilter::Linear},  {9987, TextureFilter::Linear, MipFilter::Linear}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.gl);
        test::TempDir dir;
        const json sampler = {{"minFilter", c.gl}};
        const Scene s = load_scene(dir.write(
            "t.gltf", textured_scene(textured_material(), data_uri_image(png_bytes(2, 1, kCodes)), sampler)));
        ASSERT_EQ(s.textures.size(), 1u);
        EXPECT_EQ(s.textures[0].filter, TextureFilter::Linear);  // magnification unchanged
        EXPECT_EQ(s.textures[0].min_filter, c.within);
        EXPECT_EQ(s.textures[0].mip_filter, c.between);
        EXPECT_EQ(s.textures[0].levels(), c.between == MipFilter::None ? 1u : 2u);
    }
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
    EXPECT_EQ(m.base_color_texture.index, 0);
}

TEST(TextureLoading, UnusableTexturesWarnAndLeaveTheFactor) {
    struct Case {
        const char* what;
        json material;
        json image;
        const char* warning;
    };
    const std::string jpeg("\xff\xd8\xff\xe0\x00\x10JFIF\x00", 11);  // its header cut short
    const std::string gif("GIF89a\x01\x00\x01\x00\x00\x00\x00;", 14);
    std::string cut = png_bytes(2, 1, kCodes);
    cut.resize(cut.size() / 2);
    const Case cases[] = {
        {"missing file", textured_material(), {{"uri", "absent.png"}}, "could not be read"},
        {"truncated JPEG", textured_material(), data_uri_image(jpeg, "image/jpeg"), "is not a readable JPEG"},
        {"CMYK JPEG", textured_material(),
         data_uri_image(jpeg_bytes(8, 8, JpegColours::Cmyk, std::vector<uint8_t>(8 * 8 * 4, 100)),
                        "image/jpeg"),
         "is not a readable JPEG: Unsupported color conversion"},
        {"GIF", textured_material(), data_uri_image(gif, "image/gif"), "is neither a PNG nor a JPEG"},
        {"huge JPEG", textured_material(),
         data_uri_image(with_claimed_size(jpeg_bytes(8, 8, JpegColours::Grey, std::vector<uint8_t>(64, 7)),
                                          65000, 65000),
                        "image/jpeg"),
         "65000 x 65000 pixels is more than 16777216"},
        {"truncated PNG", textured_material(), data_uri_image(cut), "is not a readable PNG"},
        {"second texcoord set",
         {{"name", "painted"},
          {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}}}},
         data_uri_image(png_bytes(2, 1, kCodes)),
         "TEXCOORD_1, which no primitive has"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        test::TempDir dir;
        const Scene s = load_scene(dir.write("t.gltf", textured_scene(c.material, c.image)));
        EXPECT_TRUE(s.textures.empty());
        EXPECT_EQ(s.materials[0].base_color_texture.index, -1);
        EXPECT_FALSE(features_of(s).textures);
        EXPECT_TRUE(warned(s, c.warning)) << ::testing::PrintToString(s.warnings);
        EXPECT_TRUE(warned(s, "base colour factor alone")) << ::testing::PrintToString(s.warnings);
    }
}

// A JPEG's colours arrive as an RGB image's do: sRGB codes to linear, top row first (four
// flat quadrants tell the corners apart), greyscale to equal channels, alpha 1.
TEST(TextureLoading, JpegDecodedFromSrgb) {
    // Quality 100 quantises each DCT coefficient by 1 and a flat 8 x 8 block has only its DC
    // term, so what is left is libjpeg's integer RGB -> YCbCr -> RGB conversion and its
    // fixed-point DCT, each rounding by about half a code.
    constexpr int kJpegCodeTolerance = 2;
    const uint8_t quadrant[4][3] = {{200, 100, 50}, {10, 240, 128}, {255, 255, 255}, {0, 30, 90}};
    std::vector<uint8_t> rgb;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x)
            for (int c = 0; c < 3; ++c) rgb.push_back(quadrant[(y / 8) * 2 + x / 8][c]);
    auto expect_code = [&](float value, int code) {
        EXPECT_GE(value, srgb_decoded(std::max(code - kJpegCodeTolerance, 0)) - kDecodeTolerance) << code;
        EXPECT_LE(value, srgb_decoded(std::min(code + kJpegCodeTolerance, 255)) + kDecodeTolerance) << code;
    };
    test::TempDir dir;
    const Scene s = load_scene(dir.write(
        "t.gltf", textured_scene(textured_material(),
                                 data_uri_image(jpeg_bytes(16, 16, JpegColours::Rgb, rgb), "image/jpeg"))));
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    ASSERT_EQ(s.textures.size(), 1u);
    const Texture& t = s.textures[0];
    ASSERT_EQ(t.width, 16u);
    ASSERT_EQ(t.height, 16u);
    for (uint32_t y = 0; y < 16; ++y)
        for (uint32_t x = 0; x < 16; ++x) {
            const glm::vec4 texel = t.texel(x, y);
            for (int c = 0; c < 3; ++c) expect_code(texel[c], quadrant[(y / 8) * 2 + x / 8][c]);
            EXPECT_EQ(texel.a, 1.0f);
        }
    const Scene grey = load_scene(dir.write(
        "g.gltf", textured_scene(textured_material(), data_uri_image(jpeg_bytes(8, 8, JpegColours::Grey,
                                                                                std::vector<uint8_t>(64, 90)),
                                                                     "image/jpeg"))));
    ASSERT_EQ(grey.textures.size(), 1u);
    const glm::vec4 g = grey.textures[0].texel(3, 5);
    expect_code(g.r, 90);
    EXPECT_EQ(g.r, g.g);
    EXPECT_EQ(g.r, g.b);
}

// Emissive textures are colour (sRGB); occlusion is data, decoded linearly (its red channel
// used), and the same image used both ways gives two textures. An emissive texture on a
// material that does not emit (emissiveFactor's default 0) is not decoded at all.
TEST(TextureLoading, EmissiveAndOcclusionTextures) {
    test::TempDir dir;
    json material = textured_material();
    material["emissiveTexture"] = {{"index", 0}};
    material["emissiveFactor"] = {1.0, 0.5, 2.0};
    material["occlusionTexture"] = {{"index", 0}, {"strength", 0.25}};
    const Scene s =
        load_scene(dir.write("t.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    ASSERT_EQ(s.textures.size(), 2u);
    const Material& m = s.materials[0];
    ASSERT_GE(m.emissive_texture.index, 0);
    ASSERT_GE(m.occlusion_texture.index, 0);
    EXPECT_EQ(m.emissive_texture.index, m.base_color_texture.index);  // both sRGB: one texture
    EXPECT_NE(m.occlusion_texture.index, m.base_color_texture.index);
    EXPECT_EQ(m.occlusion_strength, 0.25f);
    expect_test_image(s.textures[size_t(m.emissive_texture.index)]);
    const Texture& occlusion = s.textures[size_t(m.occlusion_texture.index)];
    for (int k = 0; k < 2; ++k)
        for (int c = 0; c < 4; ++c)
            EXPECT_NEAR(occlusion.texels[size_t(k)][c], kCodes[size_t(4 * k + c)] / 255.0, kDecodeTolerance);

    json dark = material;
    dark.erase("emissiveFactor");
    dark["occlusionTexture"]["strength"] = 3.0;  // beyond glTF's [0, 1]: clamped
    const Scene d =
        load_scene(dir.write("d.gltf", textured_scene(dark, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_EQ(d.materials[0].emissive_texture.index, -1);
    EXPECT_EQ(d.materials[0].occlusion_strength, 1.0f);

    // An unusable emissive texture: a warning, and the emission is the factor's.
    json second_set = material;
    second_set["pbrMetallicRoughness"] = json::object();
    second_set["emissiveTexture"]["texCoord"] = 1;
    second_set.erase("occlusionTexture");
    const Scene w =
        load_scene(dir.write("w.gltf", textured_scene(second_set, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_EQ(w.materials[0].emissive_texture.index, -1);
    EXPECT_TRUE(warned(w, "emissiveTexture with TEXCOORD_1")) << ::testing::PrintToString(w.warnings);
    EXPECT_TRUE(warned(w, "its emissive factor alone")) << ::testing::PrintToString(w.warnings);
    EXPECT_FALSE(features_of(w).textures);
}

// A metallicRoughnessTexture is data (linear). The factors it scales are kept, and a texel of
// 1 remakes exactly the coefficients the loader made from the factors (the two rules agree).
// extras "ns" drops it, the exponent being given.
TEST(TextureLoading, MetallicRoughnessTexture) {
    test::TempDir dir;
    json material = textured_material({{"baseColorFactor", {0.5, 0.25, 1.0, 1.0}},
                                       {"metallicFactor", 0.3},
                                       {"roughnessFactor", 0.6},
                                       {"metallicRoughnessTexture", {{"index", 0}}}});
    const Scene s =
        load_scene(dir.write("t.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    const Material& m = s.materials[0];
    ASSERT_GE(m.metallic_roughness_texture.index, 0);
    EXPECT_NE(m.metallic_roughness_texture.index, m.base_color_texture.index);  // linear, not sRGB
    const Texture& mr = s.textures[size_t(m.metallic_roughness_texture.index)];
    EXPECT_NEAR(mr.texels[0].g, 128 / 255.0, kDecodeTolerance);
    EXPECT_EQ(m.base_color, glm::vec3(0.5f, 0.25f, 1.0f));
    EXPECT_EQ(m.metallic, 0.3f);
    EXPECT_EQ(m.roughness, 0.6f);
    for (int c = 0; c < 3; ++c)
        EXPECT_FLOAT_EQ(m.f0_dielectric[c], 0.04f);  // ((1.5 - 1) / (1.5 + 1))^2 in float
    expect_white_texels_keep_the_factors(s, m);

    expect_given_exponent_drops(dir, material, &Material::metallic_roughness_texture);
}

// KHR_materials_pbrSpecularGlossiness's textures: the diffuse texture as the base colour's,
// the specular-glossiness texture's rgb decoded from sRGB and its alpha linearly (the same
// decoding, so one texture serves both here); a white texel gives the factors' coefficients,
// and another remakes the lobes from the product (by hand); extras "ns" drops the texture.
TEST(TextureLoading, SpecularGlossinessTextures) {
    test::TempDir dir;
    json material = {{"name", "old"},
                     {"extensions",
                      {{"KHR_materials_pbrSpecularGlossiness",
                        {{"diffuseFactor", {0.5, 0.25, 1.0, 1.0}},
                         {"specularFactor", {0.8, 0.4, 0.2}},
                         {"glossinessFactor", 0.7},
                         {"diffuseTexture", {{"index", 0}}},
                         {"specularGlossinessTexture", {{"index", 0}}}}}}}};
    const Scene s =
        load_scene(dir.write("t.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    const Material& m = s.materials[0];
    ASSERT_GE(m.specular_glossiness_texture.index, 0);
    EXPECT_EQ(m.specular_glossiness_texture.index, m.base_color_texture.index);
    expect_test_image(s.textures[size_t(m.specular_glossiness_texture.index)]);
    EXPECT_EQ(m.metallic_roughness_texture.index, -1);
    ASSERT_TRUE(m.textured());
    expect_white_texels_keep_the_factors(s, m);
    MaterialTexels texel;
    texel.base = {0.5, 1.0, 0.25};
    texel.specular = {0.25, 0.5, 1.0};
    texel.glossiness = 0.5;
    const Material half = textured_material(s, m, texel);
    // specular (0.8, 0.4, 0.2) (0.25, 0.5, 1) = (0.2, 0.2, 0.2); kd = diffuse t (1 - 0.2);
    // glossiness 0.7 * 0.5, so roughness 0.65 and ns = 2 / 0.65^4 - 2.
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(half.ks[c], 0.2f) << c;
    EXPECT_FLOAT_EQ(half.kd.r, 0.5f * 0.5f * 0.8f);
    EXPECT_FLOAT_EQ(half.kd.g, 0.25f * 1.0f * 0.8f);
    EXPECT_FLOAT_EQ(half.kd.b, 1.0f * 0.25f * 0.8f);
    EXPECT_EQ(half.ka, half.kd);
    EXPECT_FLOAT_EQ(half.ns, float(2.0 / std::pow(0.65, 4) - 2.0));

    expect_given_exponent_drops(dir, material, &Material::specular_glossiness_texture);
}

// KHR_materials_specular's textures: the strength's alpha read linearly, the colour's rgb from
// sRGB (two decodings of one image); white texels give the factors' coefficients, and others
// make the point's F0 = min(F0_ior colour factor texel, 1) factor strength (by hand, past the
// clamp); extras coefficients drop them.
TEST(TextureLoading, SpecularTextures) {
    test::TempDir dir;
    json material = {
        {"name", "coated"},
        {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.4, 0.2, 1.0}}, {"metallicFactor", 0.25}}},
        {"extensions",
         {{"KHR_materials_ior", {{"ior", 0}}},  // F0_ior = 1
          {"KHR_materials_specular",
           {{"specularFactor", 0.5},
            {"specularColorFactor", {2.0, 0.5, 1.0}},
            {"specularTexture", {{"index", 0}}},
            {"specularColorTexture", {{"index", 0}}}}}}}};
    const Scene s =
        load_scene(dir.write("t.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    const Material& m = s.materials[0];
    ASSERT_GE(m.specular_texture.index, 0);
    ASSERT_GE(m.specular_colour_texture.index, 0);
    EXPECT_NE(m.specular_texture.index, m.specular_colour_texture.index);  // linear and sRGB
    expect_test_image(s.textures[size_t(m.specular_colour_texture.index)]);
    EXPECT_NEAR(s.textures[size_t(m.specular_texture.index)].texels[0].g, 128 / 255.0, kDecodeTolerance);
    EXPECT_EQ(m.f0_colour, glm::vec3(2.0f, 0.5f, 1.0f));
    EXPECT_EQ(m.specular_factor, 0.5f);
    EXPECT_EQ(m.f0_dielectric, glm::vec3(0.5f, 0.25f, 0.5f));  // red clamped to 1 first
    expect_white_texels_keep_the_factors(s, m);
    MaterialTexels texel;
    texel.specular_strength = 0.5;
    texel.specular_colour = {0.25, 1.0, 0.5};
    const Material point = textured_material(s, m, texel);
    // F0 = min((0.5, 0.5, 0.5), 1) 0.5 0.5 = 0.125; ks = F0 0.75 + base 0.25; kd as before.
    EXPECT_FLOAT_EQ(point.ks.r, 0.125f * 0.75f + 0.8f * 0.25f);
    EXPECT_FLOAT_EQ(point.ks.g, 0.125f * 0.75f + 0.4f * 0.25f);
    EXPECT_FLOAT_EQ(point.ks.b, 0.125f * 0.75f + 0.2f * 0.25f);
    EXPECT_EQ(point.kd, m.kd);

    material["extras"] = {{"ks", 0.3}};
    const Scene given =
        load_scene(dir.write("k.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_EQ(given.materials[0].specular_texture.index, -1);
    EXPECT_EQ(given.materials[0].specular_colour_texture.index, -1);
    EXPECT_FALSE(given.materials[0].textured());
}

// KHR_materials_unlit, required by the file: the material emits its base colour factor (not its
// emissive factor or strength) and reflects nothing; of its textures only the base colour's
// stays, its texel (and a vertex colour) multiplying the emission by hand; alpha and
// double-sidedness stay. Extras coefficients are not applied (a warning); an extension that is
// not an object is an error.
TEST(TextureLoading, UnlitMaterials) {
    test::TempDir dir;
    json material = textured_material({{"baseColorFactor", {0.5, 0.25, 1.0, 0.9}},
                                       {"metallicFactor", 1.0},
                                       {"roughnessFactor", 0.2},
                                       {"metallicRoughnessTexture", {{"index", 0}}}});
    material["emissiveTexture"] = {{"index", 0}};
    material["emissiveFactor"] = {1.0, 1.0, 1.0};
    material["occlusionTexture"] = {{"index", 0}};
    material["normalTexture"] = {{"index", 0}};
    material["doubleSided"] = true;
    material["alphaMode"] = "MASK";
    material["alphaCutoff"] = 0.3;
    material["extensions"] = {{"KHR_materials_unlit", json::object()},
                              {"KHR_materials_emissive_strength", {{"emissiveStrength", 5.0}}}};
    auto scene_with = [&](const json& m, const char* name) {
        json doc = json::parse(textured_scene(m, data_uri_image(png_bytes(2, 1, kCodes))));
        doc["extensionsUsed"] = {"KHR_materials_unlit", "KHR_materials_emissive_strength"};
        doc["extensionsRequired"] = {"KHR_materials_unlit"};
        return dir.write(name, doc.dump());
    };
    const Scene s = load_scene(scene_with(material, "u.gltf"));
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    const Material& m = s.materials[0];
    EXPECT_TRUE(m.unlit);
    EXPECT_EQ(m.emission, glm::vec3(0.5f, 0.25f, 1.0f));
    EXPECT_EQ(m.kd, glm::vec3(0.0f));
    EXPECT_EQ(m.ka, glm::vec3(0.0f));
    EXPECT_EQ(m.ks, glm::vec3(0.0f));
    EXPECT_EQ(m.ks_base, glm::vec3(0.0f));
    ASSERT_GE(m.base_color_texture.index, 0);
    expect_test_image(s.textures[size_t(m.base_color_texture.index)]);
    for (const TextureRef* t :
         {&m.emissive_texture, &m.occlusion_texture, &m.metallic_roughness_texture, &m.normal_texture})
        EXPECT_EQ(t->index, -1);
    EXPECT_TRUE(m.double_sided);
    EXPECT_TRUE(m.alpha_tested());
    EXPECT_EQ(m.alpha_cutoff, 0.3f);
    EXPECT_EQ(m.base_alpha, 0.9f);
    const FeatureSet f = features_of(s);
    EXPECT_TRUE(f.emission);
    EXPECT_FALSE(f.specular);
    EXPECT_TRUE(f.textures);
    // At a point: the factor times the texel times the vertex colour; still no reflection.
    MaterialTexels texel;
    texel.base = {0.5, 1.0, 0.25};
    texel.vertex_colour = {1.0, 0.5, 2.0};
    Material coloured = m;
    coloured.vertex_coloured = true;
    const Material point = textured_material(s, coloured, texel);
    EXPECT_EQ(point.emission, glm::vec3(0.25f, 0.125f, 0.5f));
    EXPECT_EQ(point.kd, glm::vec3(0.0f));
    EXPECT_EQ(point.ks, glm::vec3(0.0f));
    EXPECT_EQ(point.ka, glm::vec3(0.0f));

    json given = material;
    given["extras"] = {{"kd", 0.3}};
    const Scene g = load_scene(scene_with(given, "g.gltf"));
    EXPECT_TRUE(g.materials[0].unlit);
    EXPECT_EQ(g.materials[0].kd, glm::vec3(0.0f));
    EXPECT_TRUE(warned(g, "is KHR_materials_unlit: its extras kd, ka, ks and ns are not applied"))
        << ::testing::PrintToString(g.warnings);

    json broken = material;
    broken["extensions"]["KHR_materials_unlit"] = true;
    EXPECT_THROW(
        {
            try {
                load_scene(scene_with(broken, "b.gltf"));
            } catch (const InputError& e) {
                EXPECT_NE(std::string(e.what()).find(
                              "materials[0].extensions.KHR_materials_unlit is not a JSON object"),
                          std::string::npos)
                    << e.what();
                throw;
            }
        },
        InputError);
}

// TEXCOORD_1 is read, and a texture may sample through it; KHR_texture_transform's offset,
// rotation and scale are kept, and its texCoord replaces the textureInfo's. A set no
// primitive has, or one past TEXCOORD_1, is a warning; a malformed transform an error.
TEST(TextureLoading, SecondCoordinateSetAndTextureTransform) {
    test::TempDir dir;
    json material = textured_material();
    material["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
        {"KHR_texture_transform",
         {{"offset", {0.5, -1}}, {"rotation", 0.25}, {"scale", {2, 3}}, {"texCoord", 1}}}};
    material["occlusionTexture"] = {{"index", 0}, {"texCoord", 1}};
    const json image = data_uri_image(png_bytes(2, 1, kCodes));
    json doc = json::parse(textured_scene(material, image, nullptr, "", true));
    doc["extensionsUsed"] = {"KHR_texture_transform"};
    const Scene s = load_scene(dir.write("t.gltf", doc.dump()));
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    ASSERT_EQ(s.texcoords1.size(), 3u);
    EXPECT_EQ(s.texcoords1[0], glm::vec2(1, 1));
    const Material& m = s.materials[0];
    ASSERT_GE(m.base_color_texture.index, 0);
    EXPECT_EQ(m.base_color_texture.texcoord, 1u);  // the transform's texCoord
    EXPECT_EQ(m.base_color_texture.transform.offset, glm::vec2(0.5f, -1.0f));
    EXPECT_EQ(m.base_color_texture.transform.rotation, 0.25f);
    EXPECT_EQ(m.base_color_texture.transform.scale, glm::vec2(2.0f, 3.0f));
    ASSERT_GE(m.occlusion_texture.index, 0);
    EXPECT_EQ(m.occlusion_texture.texcoord, 1u);
    EXPECT_TRUE(m.occlusion_texture.transform.identity());

    const Scene one_set = load_scene(dir.write("o.gltf", textured_scene(material, image)));
    EXPECT_EQ(one_set.materials[0].base_color_texture.index, -1);
    EXPECT_EQ(one_set.materials[0].occlusion_texture.index, -1);
    EXPECT_TRUE(warned(one_set, "baseColorTexture with TEXCOORD_1, which no primitive has"))
        << ::testing::PrintToString(one_set.warnings);

    json third = textured_material();
    third["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 2;
    const Scene t = load_scene(dir.write("3.gltf", textured_scene(third, image, nullptr, "", true)));
    EXPECT_EQ(t.materials[0].base_color_texture.index, -1);
    EXPECT_TRUE(warned(t, "TEXCOORD_2, which is not read")) << ::testing::PrintToString(t.warnings);

    json broken = material;
    broken["pbrMetallicRoughness"]["baseColorTexture"]["extensions"]["KHR_texture_transform"]["offset"] = {1};
    EXPECT_THROW(
        {
            try {
                load_scene(dir.write("b.gltf", textured_scene(broken, image, nullptr, "", true)));
            } catch (const InputError& e) {
                EXPECT_NE(std::string(e.what()).find("offset must be an array of 2 numbers"),
                          std::string::npos)
                    << e.what();
                throw;
            }
        },
        InputError);
}

// A normal texture is decoded linearly (glTF stores normals so) with its scale; without a
// TANGENT attribute the tangents are generated: for the triangle (0,0,0), (1,0,0), (0,1,0)
// with coordinates (0,0), (1,0), (0,1), dP/du = +x, and v runs along +y, so the bitangent
// w cross(+z, +x) = w (+y) must point along -v: w = -1.
TEST(TextureLoading, NormalTextureDecodedLinearlyWithGeneratedTangents) {
    test::TempDir dir;
    json material = textured_material();
    material["normalTexture"] = {{"index", 0}, {"scale", 0.5}};
    const Scene s =
        load_scene(dir.write("t.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    const Material& m = s.materials[0];
    ASSERT_GE(m.normal_texture.index, 0);
    EXPECT_EQ(m.normal_scale, 0.5f);
    ASSERT_EQ(s.textures.size(), 2u);  // the same image as sRGB colour and as linear normals
    const Texture& normals = s.textures[size_t(m.normal_texture.index)];
    EXPECT_NEAR(normals.texels[0].y, 128.0 / 255.0, kDecodeTolerance);
    EXPECT_NEAR(normals.texels[1].z, 1.0 / 255.0, kDecodeTolerance);
    ASSERT_EQ(s.tangents.size(), 3u);
    for (const glm::vec4& t : s.tangents) EXPECT_EQ(t, glm::vec4(1, 0, 0, -1));
}

// A TANGENT attribute is kept: its direction through the node's linear part, w reversed by a
// mirroring node (the bitangent w cross(N, T) stays the mirror image of the file's).
TEST(TextureLoading, TangentAttributeTransformedByTheNode) {
    test::TempDir dir;
    json material = textured_material();
    material["normalTexture"] = {{"index", 0}};
    const std::vector<float> tangents = {0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1};
    json doc = json::parse(
        textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)), nullptr, "", false, tangents));
    doc["nodes"][0]["rotation"] = {0, 0, std::sqrt(0.5), std::sqrt(0.5)};  // 90 degrees about +z
    const Scene turned = load_scene(dir.write("turned.gltf", doc.dump()));
    ASSERT_EQ(turned.tangents.size(), 3u);
    for (const glm::vec4& t : turned.tangents) {
        EXPECT_NEAR(t.x, -1.0f, 1e-6f);  // +y turned to -x (a float rotation's rounding)
        EXPECT_NEAR(t.y, 0.0f, 1e-6f);
        EXPECT_EQ(t.w, 1.0f);
    }
    doc["nodes"][0].erase("rotation");
    doc["nodes"][0]["scale"] = {-2, 1, 1};
    const Scene mirrored = load_scene(dir.write("mirrored.gltf", doc.dump()));
    for (const glm::vec4& t : mirrored.tangents) EXPECT_EQ(t, glm::vec4(0, 1, 0, -1));
}

TEST(TextureLoading, TangentOfTheWrongTypeIsAnError) {
    test::TempDir dir;
    json material = textured_material();
    material["normalTexture"] = {{"index", 0}};
    const std::vector<float> vec3_tangents = {1, 0, 0, 1, 0, 0, 1, 0, 0};
    const auto path = dir.write("t.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)),
                                                         nullptr, "", false, vec3_tangents));
    try {
        load_scene(path);
        FAIL() << "a VEC3 TANGENT was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("TANGENT must be float VEC4"), std::string::npos) << e.what();
    }
}

// alphaMode MASK with a base colour texture keeps its cutoff and factor alpha for the
// rasteriser's per-fragment test (no warning now that texture alpha is sampled); OPAQUE has
// no test; BLEND is MASK at 0.5, with its warning.
TEST(TextureLoading, MaskWithATextureTestsTheTexturesAlpha) {
    test::TempDir dir;
    auto load = [&](json extra) {
        json material = textured_material({{"baseColorFactor", {1.0, 1.0, 1.0, 0.9}}});
        material.update(extra);
        return load_scene(
            dir.write("t.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)))));
    };
    const Scene mask = load({{"alphaMode", "MASK"}, {"alphaCutoff", 0.3}});
    EXPECT_TRUE(mask.warnings.empty()) << ::testing::PrintToString(mask.warnings);
    EXPECT_TRUE(mask.materials[0].alpha_tested());
    EXPECT_FLOAT_EQ(mask.materials[0].alpha_cutoff, 0.3f);
    EXPECT_FLOAT_EQ(mask.materials[0].base_alpha, 0.9f);
    EXPECT_FALSE(mask.materials[0].cut_out);
    EXPECT_NEAR(mask.textures[0].texels[0].w, 200.0 / 255.0, kDecodeTolerance);  // alpha decoded linearly
    EXPECT_FALSE(load({{"alphaMode", "OPAQUE"}}).materials[0].alpha_tested());
    const Scene blend = load({{"alphaMode", "BLEND"}});
    EXPECT_FLOAT_EQ(blend.materials[0].alpha_cutoff, 0.5f);
    EXPECT_TRUE(warned(blend, "rendered as MASK with cutoff 0.5"));
}

// extras kd/ka/ks replace the base colour, texture and all (the metallic-roughness one too).
TEST(TextureLoading, ExtrasCoefficientsReplaceTheTexture) {
    test::TempDir dir;
    json material = textured_material({{"metallicRoughnessTexture", {{"index", 0}}}});
    material["extras"] = {{"kd", {0.5, 0.5, 0.5}}};
    const Scene s =
        load_scene(dir.write("t.gltf", textured_scene(material, data_uri_image(png_bytes(2, 1, kCodes)))));
    EXPECT_EQ(s.materials[0].base_color_texture.index, -1);
    EXPECT_EQ(s.materials[0].metallic_roughness_texture.index, -1);
    EXPECT_EQ(s.materials[0].ks_base, glm::vec3(0.0f));
    EXPECT_TRUE(s.textures.empty());
}

// The shipped demo (scripts/make_textured_scene.py): its three base colour textures, one per
// sampler setting, and the sphere's metallic-roughness texture, all decoded, nothing to warn
// about.
TEST(TextureLoading, ShippedTexturedSceneLoadsEveryTexture) {
    const Scene s = load_scene(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/textured.gltf");
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    ASSERT_EQ(s.textures.size(), 4u);
    EXPECT_EQ(s.textures[0].filter, TextureFilter::Nearest);       // the checkerboard
    EXPECT_EQ(s.textures[1].wrap_s, TextureWrap::ClampToEdge);     // the gradient
    EXPECT_EQ(s.textures[2].wrap_s, TextureWrap::MirroredRepeat);  // the stripes
    EXPECT_EQ(s.textures[3].filter, TextureFilter::Nearest);       // the stripes' finishes
    for (const Material& m : s.materials) EXPECT_GE(m.base_color_texture.index, 0) << m.name;
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_EQ(s.materials[2].metallic_roughness_texture.index, 3);
}

}  // namespace
}  // namespace clshade
