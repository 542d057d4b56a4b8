// Tests of the glTF loader (host/scene): transforms, primitive assembly, materials, lights,
// cameras, the default scene, and one test per kind of malformed file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "scene/scene.hpp"
#include "support/encoded_files.hpp"
#include "support/temp_dir.hpp"

namespace clshade {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::base64;
using test::TempDir;

constexpr int kUByte = 5121, kUShort = 5123, kUInt = 5125, kFloat = 5126;
constexpr int kByte = 5120, kShort = 5122;

// Builds small glTF documents: binary data goes into one buffer, written as a data: URI
// (gltf()), as a side file, or as the BIN chunk of a .glb (glb()).
class Gltf {
public:
    json doc;
    std::string bin;

    Gltf() {
        doc["asset"] = {{"version", "2.0"}};
        doc["accessors"] = json::array();
        doc["bufferViews"] = json::array();
        doc["meshes"] = json::array();
        doc["nodes"] = json::array();
    }

    template <typename T>
    int view(const std::vector<T>& data, int stride = 0) {
        while (bin.size() % 4) bin.push_back('\0');
        json v = {
            {"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", data.size() * sizeof(T)}};
        if (stride) v["byteStride"] = stride;
        bin.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
        doc["bufferViews"].push_back(v);
        return static_cast<int>(doc["bufferViews"].size()) - 1;
    }

    int accessor(json a) {
        doc["accessors"].push_back(std::move(a));
        return static_cast<int>(doc["accessors"].size()) - 1;
    }

    int vec3(const std::vector<glm::vec3>& v) {
        std::vector<float> flat;
        for (const auto& p : v) flat.insert(flat.end(), {p.x, p.y, p.z});
        return accessor({{"bufferView", view(flat)},
                         {"componentType", kFloat},
                         {"count", v.size()},
                         {"type", "VEC3"}});
    }

    int indices(const std::vector<std::uint32_t>& idx, int component_type = kUInt) {
        int bv = -1;
        if (component_type == kUByte) {
            bv = view(std::vector<std::uint8_t>(idx.begin(), idx.end()));
        } else if (component_type == kUShort) {
            bv = view(std::vector<std::uint16_t>(idx.begin(), idx.end()));
        } else {
            bv = view(idx);
        }
        return accessor({{"bufferView", bv},
                         {"componentType", component_type},
                         {"count", idx.size()},
                         {"type", "SCALAR"}});
    }

    int mesh(json primitive, const std::string& name = "") {
        json m = {{"primitives", json::array({std::move(primitive)})}};
        if (!name.empty()) m["name"] = name;
        doc["meshes"].push_back(std::move(m));
        return static_cast<int>(doc["meshes"].size()) - 1;
    }

    int node(json n) {
        doc["nodes"].push_back(std::move(n));
        return static_cast<int>(doc["nodes"].size()) - 1;
    }

    // A mesh with one triangle-list primitive over `positions` (+ optional indices).
    int triangle_mesh(const std::vector<glm::vec3>& positions,
                      const std::vector<std::uint32_t>& idx = {}, int material = -1,
                      const std::string& name = "") {
        json prim = {{"attributes", {{"POSITION", vec3(positions)}}}};
        if (!idx.empty()) prim["indices"] = indices(idx);
        if (material >= 0) prim["material"] = material;
        return mesh(prim, name);
    }

    void scene(const std::vector<int>& roots, json extras = nullptr) {
        json s = {{"nodes", roots}};
        if (!extras.is_null()) s["extras"] = extras;
        doc["scenes"] = json::array({s});
        doc["scene"] = 0;
    }

    int light(json l) {
        doc["extensions"]["KHR_lights_punctual"]["lights"].push_back(std::move(l));
        return static_cast<int>(doc["extensions"]["KHR_lights_punctual"]["lights"].size()) - 1;
    }

    std::string gltf() const {
        json d = doc;
        if (bin.empty()) return d.dump();  // glTF forbids empty buffers
        d["buffers"] =
            json::array({{{"byteLength", bin.size()},
                          {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
        return d.dump();
    }

    std::string glb() const {
        json d = doc;
        d["buffers"] = json::array({{{"byteLength", bin.size()}}});
        std::string text = d.dump();
        while (text.size() % 4) text.push_back(' ');
        std::string data = bin;
        while (data.size() % 4) data.push_back('\0');
        std::string out;
        auto u32 = [&out](std::uint32_t v) {
            for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
        };
        out += "glTF";
        u32(2);
        u32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + data.size()));
        u32(static_cast<std::uint32_t>(text.size()));
        u32(0x4E4F534Au);
        out += text;
        u32(static_cast<std::uint32_t>(data.size()));
        u32(0x004E4942u);
        out += data;
        return out;
    }
};

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// A single-triangle scene under one node carrying `node_extra` properties.
Gltf one_triangle(json node_extra = json::object()) {
    Gltf g;
    json n = {{"mesh", g.triangle_mesh(kTriangle, {}, -1, "tri")}};
    n.update(node_extra);
    g.scene({g.node(n)});
    return g;
}

Scene load_text(const TempDir& dir, const std::string& text, const std::string& name = "s.gltf") {
    return load_scene(dir.write(name, text));
}

// Expects load_scene(file) to throw InputError "<file>: ...<needle>...".
void expect_error(const fs::path& file, const std::string& needle) {
    try {
        load_scene(file);
        ADD_FAILURE() << "no error loading " << file << " (expected '" << needle << "')";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(file.string() + ": ", 0), 0u) << msg;
        EXPECT_NE(msg.find(needle), std::string::npos) << "'" << needle << "' not in: " << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << "message spans lines: " << msg;
    }
}

void expect_error_text(const std::string& text, const std::string& needle) {
    TempDir dir;
    expect_error(dir.write("bad.gltf", text), needle);
}

void expect_near(glm::vec3 a, glm::vec3 b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol) << "x";
    EXPECT_NEAR(a.y, b.y, tol) << "y";
    EXPECT_NEAR(a.z, b.z, tol) << "z";
}

// The scene's warnings are exactly `text`.
void expect_only_warning(const Scene& s, const std::string& text) {
    ASSERT_EQ(s.warnings.size(), 1u) << ::testing::PrintToString(s.warnings);
    EXPECT_EQ(s.warnings[0], text);
}

glm::vec3 geometric_normal(const Scene& s, std::size_t t) {
    const glm::uvec3 tri = s.triangles[t];
    return glm::normalize(glm::cross(s.positions[tri.y] - s.positions[tri.x],
                                     s.positions[tri.z] - s.positions[tri.x]));
}

// ---- Geometry and transforms -------------------------------------------------------

TEST(SceneLoader, LoadsOneTriangleWithDefaults) {
    TempDir dir;
    const Scene s = load_text(dir, one_triangle().gltf());
    ASSERT_EQ(s.positions.size(), 3u);
    ASSERT_EQ(s.triangles.size(), 1u);
    EXPECT_EQ(s.triangles[0], glm::uvec3(0, 1, 2));
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].name, "tri[0]");
    EXPECT_EQ(s.meshes[0].first_triangle, 0u);
    EXPECT_EQ(s.meshes[0].triangle_count, 1u);
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].name, "default");
    expect_near(s.materials[0].kd, glm::vec3(0.8f));
    expect_near(s.materials[0].ka, glm::vec3(0.8f));
    expect_near(s.materials[0].ks, glm::vec3(0.0f));
    EXPECT_EQ(s.materials[0].ns, 1.0f);
    EXPECT_EQ(s.triangle_material, std::vector<uint32_t>{0});
    EXPECT_TRUE(s.texcoords.empty());
    EXPECT_TRUE(s.lights.empty());
    EXPECT_FALSE(s.has_camera);
    expect_near(s.bounds_min, glm::vec3(0, 0, 0));
    expect_near(s.bounds_max, glm::vec3(1, 1, 0));
    expect_near(s.ambient, glm::vec3(0.0f));
    for (const auto& n : s.normals) expect_near(n, glm::vec3(0, 0, 1));
}

TEST(SceneLoader, TrsComposesTranslateRotateScale) {
    // T * R * S: scale x by 2, rotate 90° about z (x -> y), then translate.
    const double h = std::sqrt(0.5);
    TempDir dir;
    const Scene s = load_text(
        dir, one_triangle(
                 {{"translation", {10, 20, 30}}, {"rotation", {0, 0, h, h}}, {"scale", {2, 1, 1}}})
                 .gltf());
    expect_near(s.positions[0], glm::vec3(10, 20, 30));
    expect_near(s.positions[1], glm::vec3(10, 22, 30));  // (1,0,0) -> (2,0,0) -> (0,2,0)
    expect_near(s.positions[2], glm::vec3(9, 20, 30));   // (0,1,0) -> (-1,0,0)
}

TEST(SceneLoader, MatrixIsColumnMajor) {
    // Translation (5, 6, 7) lives in elements 12..14 of a column-major matrix.
    TempDir dir;
    const Scene s = load_text(
        dir, one_triangle({{"matrix", {2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0, 5, 6, 7, 1}}}).gltf());
    expect_near(s.positions[0], glm::vec3(5, 6, 7));
    expect_near(s.positions[1], glm::vec3(7, 6, 7));
    expect_near(s.positions[2], glm::vec3(5, 9, 7));
}

TEST(SceneLoader, HierarchyComposesParentTimesChild) {
    Gltf g;
    const int mesh = g.triangle_mesh(kTriangle);
    const int child = g.node({{"mesh", mesh}, {"translation", {1, 0, 0}}});
    const int parent =
        g.node({{"children", {child}}, {"translation", {10, 0, 0}}, {"scale", {2, 2, 2}}});
    g.scene({parent});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    // parent * child: the child's translation is scaled by the parent.
    expect_near(s.positions[0], glm::vec3(12, 0, 0));
    expect_near(s.positions[1], glm::vec3(14, 0, 0));
    expect_near(s.positions[2], glm::vec3(12, 2, 0));
}

TEST(SceneLoader, SceneWithoutScenesUsesAllRootNodes) {
    Gltf g;
    const int mesh = g.triangle_mesh(kTriangle);
    const int child = g.node({{"mesh", mesh}, {"translation", {0, 0, 1}}});
    g.node({{"children", {child}}});
    g.node({{"mesh", mesh}, {"translation", {0, 0, 5}}});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.triangles.size(), 2u);  // the child once, the second root once
    EXPECT_FLOAT_EQ(s.positions[0].z, 1.0f);
    EXPECT_FLOAT_EQ(s.positions[3].z, 5.0f);
}

TEST(SceneLoader, NormalsUseInverseTranspose) {
    Gltf g;
    const float r = std::sqrt(0.5f);
    const int pos = g.vec3(kTriangle);
    const int nrm = g.vec3({{r, r, 0}, {r, r, 0}, {r, r, 0}});
    const int mesh = g.mesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}});
    g.scene({g.node({{"mesh", mesh}, {"scale", {2, 1, 1}}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    // M^-T = diag(1/2, 1, 1): (1,1,0) -> (0.5,1,0), renormalised. Transforming the normal
    // by M itself would give (2,1,0) instead.
    for (const auto& n : s.normals) {
        expect_near(n, glm::normalize(glm::vec3(0.5f, 1, 0)));
        EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
    }
}

TEST(SceneLoader, NegativeDeterminantFlipsWinding) {
    Gltf g;
    const int pos = g.vec3(kTriangle);
    const int nrm = g.vec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
    const int mesh = g.mesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}});
    g.scene({g.node({{"mesh", mesh}, {"scale", {-1, 1, 1}}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    EXPECT_EQ(s.triangles[0], glm::uvec3(0, 2, 1));
    // Front faces stay front: the winding's normal agrees with the shading normal.
    expect_near(geometric_normal(s, 0), glm::vec3(0, 0, 1));
    expect_near(s.normals[0], glm::vec3(0, 0, 1));
    expect_near(s.positions[1], glm::vec3(-1, 0, 0));
}

TEST(SceneLoader, GeneratesAreaWeightedUnitNormals) {
    // Vertex 0 is shared by a large triangle facing +z (area 8) and a small one facing
    // +x (area 0.5): its normal is the area-weighted sum.
    Gltf g;
    const int mesh = g.triangle_mesh({{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 1, 0}, {0, 0, 1}},
                                     {0, 1, 2, 0, 3, 4});
    g.scene({g.node({{"mesh", mesh}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.normals.size(), 5u);
    expect_near(s.normals[0], glm::normalize(glm::vec3(1, 0, 16)));
    expect_near(s.normals[1], glm::vec3(0, 0, 1));
    expect_near(s.normals[4], glm::vec3(1, 0, 0));
    for (const auto& n : s.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
}

TEST(SceneLoader, GeneratedNormalsFollowMirroredWinding) {
    TempDir dir;
    const Scene s = load_text(dir, one_triangle({{"scale", {1, 1, -1}}}).gltf());
    // No NORMAL: normals come from the (flipped) world-space winding.
    expect_near(geometric_normal(s, 0), s.normals[0]);
}

TEST(SceneLoader, ConvertsStripsWithAlternatingWinding) {
    Gltf g;
    // A zig-zag strip in the xy plane: every triangle must face +z.
    const std::vector<glm::vec3> p = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {2, 0, 0}};
    const int mesh = g.mesh({{"attributes", {{"POSITION", g.vec3(p)}}}, {"mode", 5}});
    g.scene({g.node({{"mesh", mesh}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.triangles.size(), 3u);
    EXPECT_EQ(s.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(s.triangles[1], glm::uvec3(1, 3, 2));
    EXPECT_EQ(s.triangles[2], glm::uvec3(2, 3, 4));
    for (std::size_t t = 0; t < 3; ++t) {
        expect_near(geometric_normal(s, t), glm::vec3(0, 0, -1));  // clockwise from +z
    }
}

TEST(SceneLoader, ConvertsFans) {
    Gltf g;
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 1, 0}};
    const int mesh = g.mesh({{"attributes", {{"POSITION", g.vec3(p)}}},
                             {"mode", 6},
                             {"indices", g.indices({0, 1, 2, 3, 4}, kUShort)}});
    g.scene({g.node({{"mesh", mesh}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.triangles.size(), 3u);
    EXPECT_EQ(s.triangles[0], glm::uvec3(1, 2, 0));
    EXPECT_EQ(s.triangles[1], glm::uvec3(2, 3, 0));
    EXPECT_EQ(s.triangles[2], glm::uvec3(3, 4, 0));
    for (std::size_t t = 0; t < 3; ++t) expect_near(geometric_normal(s, t), glm::vec3(0, 0, 1));
}

TEST(SceneLoader, NonIndexedTriangleList) {
    Gltf g;
    const int mesh =
        g.triangle_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}});
    g.scene({g.node({{"mesh", mesh}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.triangles.size(), 2u);
    EXPECT_EQ(s.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(s.triangles[1], glm::uvec3(3, 4, 5));
}

TEST(SceneLoader, KeepsDegenerateTriangles) {
    Gltf g;
    const int mesh = g.triangle_mesh(kTriangle, {0, 1, 2, 1, 1, 2});
    g.scene({g.node({{"mesh", mesh}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.triangles.size(), 2u);
    EXPECT_EQ(s.triangles[1], glm::uvec3(1, 1, 2));
    for (const auto& n : s.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
}

TEST(SceneLoader, ReadsEveryIndexComponentType) {
    for (int type : {kUByte, kUShort, kUInt}) {
        Gltf g;
        const int pos = g.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
        const int mesh = g.mesh({{"attributes", {{"POSITION", pos}}},
                                 {"indices", g.indices({0, 1, 2, 2, 1, 3}, type)}});
        g.scene({g.node({{"mesh", mesh}})});
        TempDir dir;
        const Scene s = load_text(dir, g.gltf());
        ASSERT_EQ(s.triangles.size(), 2u) << type;
        EXPECT_EQ(s.triangles[0], glm::uvec3(0, 1, 2)) << type;
        EXPECT_EQ(s.triangles[1], glm::uvec3(2, 1, 3)) << type;
    }
}

TEST(SceneLoader, SharedArraysAndRangesAcrossPrimitives) {
    Gltf g;
    const int m0 = g.triangle_mesh(kTriangle, {}, -1, "a");
    const int m1 =
        g.triangle_mesh({{0, 0, 2}, {1, 0, 2}, {0, 1, 2}, {1, 1, 2}}, {0, 1, 2, 2, 1, 3}, -1, "b");
    g.scene({g.node({{"mesh", m0}}), g.node({{"mesh", m1}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.meshes.size(), 2u);
    EXPECT_EQ(s.meshes[1].name, "b[0]");
    EXPECT_EQ(s.meshes[1].first_triangle, 1u);
    EXPECT_EQ(s.meshes[1].triangle_count, 2u);
    EXPECT_EQ(s.triangles[1], glm::uvec3(3, 4, 5));  // offset by the first mesh's vertices
    EXPECT_EQ(s.positions.size(), s.normals.size());
    EXPECT_EQ(s.triangle_material.size(), s.triangles.size());
    expect_near(s.bounds_max, glm::vec3(1, 1, 2));
}

TEST(SceneLoader, StrideOffsetSparseAndZeroAccessors) {
    Gltf g;
    // Interleaved: position (3 floats) + 1 float padding, stride 16, starting at element 1.
    const std::vector<float> data = {9, 9, 9, 9, 0, 0, 0, 7, 2, 0, 0, 7, 0, 2, 0, 7};
    const int bv = g.view(data, 16);
    const int pos = g.accessor({{"bufferView", bv},
                                {"byteOffset", 16},
                                {"componentType", kFloat},
                                {"count", 3},
                                {"type", "VEC3"}});
    // NORMAL: no bufferView (zeros), with sparse values replacing all three.
    const int sparse_idx = g.view(std::vector<std::uint8_t>{0, 1, 2, 0});
    const int sparse_val = g.view(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1});
    const int nrm =
        g.accessor({{"componentType", kFloat},
                    {"count", 3},
                    {"type", "VEC3"},
                    {"sparse",
                     {{"count", 3},
                      {"indices", {{"bufferView", sparse_idx}, {"componentType", kUByte}}},
                      {"values", {{"bufferView", sparse_val}}}}}});
    const int mesh = g.mesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}});
    g.scene({g.node({{"mesh", mesh}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    expect_near(s.positions[0], glm::vec3(0, 0, 0));
    expect_near(s.positions[1], glm::vec3(2, 0, 0));
    expect_near(s.positions[2], glm::vec3(0, 2, 0));
    for (const auto& n : s.normals) expect_near(n, glm::vec3(0, 0, 1));
}

// Morph targets at the default weights, as a viewer shows an unanimated file: POSITION and
// NORMAL displaced by the weighted sum of the targets, the mesh's weights unless the node has
// its own, a sparse target moving only the vertices it lists.
TEST(SceneLoader, MorphTargetsAtTheDefaultWeights) {
    Gltf g;
    const int pos = g.vec3(kTriangle);
    const int nrm = g.vec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
    const int lift = g.vec3({{0, 0, 0}, {0, 0, 0}, {0, 0, 1}});              // vertex 2 up by 1
    const int push = g.vec3({{0.25f, 0, 0}, {0.25f, 0, 0}, {0.25f, 0, 0}});  // all along x
    const int tilt = g.vec3({{1, 0, -1}, {1, 0, -1}, {1, 0, -1}});           // (0,0,1) -> (1,0,0)
    // Vertex 1 alone, by sparse substitution over zeros (how exporters often store targets).
    const int sparse_idx = g.view(std::vector<std::uint8_t>{1, 0, 0, 0});
    const int sparse_val = g.view(std::vector<float>{0, 3, 0});
    const int bump = g.accessor({{"componentType", kFloat},
                                 {"count", 3},
                                 {"type", "VEC3"},
                                 {"sparse",
                                  {{"count", 1},
                                   {"indices", {{"bufferView", sparse_idx}, {"componentType", kUByte}}},
                                   {"values", {{"bufferView", sparse_val}}}}}});
    json prim = {
        {"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}},
        {"targets",
         json::array({{{"POSITION", lift}}, {{"POSITION", push}, {"NORMAL", tilt}}, {{"POSITION", bump}}})}};
    const int mesh = g.mesh(prim);
    g.doc["meshes"][mesh]["weights"] = {0.5, 0.0, 1.0};
    const int by_mesh = g.node({{"mesh", mesh}});
    const int by_node = g.node({{"mesh", mesh}, {"weights", {0.0, 1.0, 0.0}}, {"translation", {10, 0, 0}}});
    g.scene({by_mesh, by_node});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.positions.size(), 6u);
    // The mesh's weights: half of the lift, all of the bump, none of the push or tilt.
    expect_near(s.positions[0], {0, 0, 0});
    expect_near(s.positions[1], {1, 3, 0});
    expect_near(s.positions[2], {0, 1, 0.5f});
    for (int v = 0; v < 3; ++v) expect_near(s.normals[v], {0, 0, 1});
    // The node's: the push and the tilt alone (the tilted normal (1,0,0), renormalised).
    expect_near(s.positions[3], {10.25f, 0, 0});
    expect_near(s.positions[4], {11.25f, 0, 0});
    expect_near(s.positions[5], {10.25f, 1, 0});
    for (int v = 3; v < 6; ++v) expect_near(s.normals[v], {1, 0, 0});
    EXPECT_TRUE(s.warnings.empty());
}

// Targets clshade does not apply are named where their weight is not 0, once for a mesh drawn
// twice; a weight of 0 needs no warning.
TEST(SceneLoader, MorphTargetsOfOtherAttributesAreWarnedOnce) {
    for (const double weight : {0.0, 0.5}) {
        Gltf g;
        const int pos = g.vec3(kTriangle);
        const std::vector<float> uv = {0, 0, 1, 0, 0, 1};
        const int uv0 = g.accessor(
            {{"bufferView", g.view(uv)}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC2"}});
        const int duv = g.accessor(
            {{"bufferView", g.view(uv)}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC2"}});
        const int mesh = g.mesh({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv0}}},
                                 {"targets", json::array({{{"TEXCOORD_0", duv}}})}});
        g.doc["meshes"][mesh]["weights"] = {weight};
        g.scene({g.node({{"mesh", mesh}}), g.node({{"mesh", mesh}})});
        TempDir dir;
        const Scene s = load_text(dir, g.gltf());
        if (weight == 0.0) {
            EXPECT_TRUE(s.warnings.empty());
        } else {
            ASSERT_EQ(s.warnings.size(), 1u);
            EXPECT_NE(s.warnings[0].find("morph targets of TEXCOORD_0 are not applied"), std::string::npos)
                << s.warnings[0];
        }
    }
}

TEST(SceneLoaderErrors, BadMorphTargets) {
    struct Case {
        const char* name;
        std::function<void(Gltf&, json& prim, int pos)> edit;
        const char* message;
    };
    const Case cases[] = {
        {"mesh weights of the wrong count",
         [](Gltf& g, json&, int) {
             g.doc["meshes"][0]["weights"] = {1.0, 2.0};
         },
         "weights has 2 entries but the mesh has 1 morph targets"},
        {"node weights of the wrong count",
         [](Gltf& g, json&, int) {
             g.doc["nodes"][0]["weights"] = {1.0, 1.0, 1.0};
         },
         "node 0: weights has 3 entries"},
        {"a target of a missing attribute",
         [](Gltf& g, json& prim, int) { prim["targets"][0]["NORMAL"] = g.vec3(kTriangle); },
         "morph target 0 NORMAL: the primitive has no NORMAL"},
        {"a target of too few elements",
         [](Gltf& g, json& prim, int) {
             prim["targets"][0]["POSITION"] = g.vec3({{0, 0, 0}, {0, 0, 0}});
         },
         "morph target 0 POSITION has 2 elements but POSITION has 3"},
        {"a target of the wrong type",
         [](Gltf& g, json& prim, int) {
             prim["targets"][0]["POSITION"] = g.accessor({{"bufferView", g.view(std::vector<float>(12))},
                                                          {"componentType", kFloat},
                                                          {"count", 3},
                                                          {"type", "VEC4"}});
         },
         "morph target 0 POSITION must be float VEC3"},
        {"primitives with different target counts",
         [](Gltf& g, json&, int pos) {
             g.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", pos}}}});
         },
         "primitive 1 has 0 morph targets but primitive 0 has 1"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        Gltf g;
        const int pos = g.vec3(kTriangle);
        json prim = {{"attributes", {{"POSITION", pos}}},
                     {"targets", json::array({{{"POSITION", g.vec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}})}}})}};
        g.mesh(prim);
        g.scene({g.node({{"mesh", 0}})});
        c.edit(g, prim, pos);
        g.doc["meshes"][0]["primitives"][0] = prim;
        expect_error_text(g.gltf(), c.message);
    }
}

// A skinned triangle for the skin tests: vertex 0 on joint 0, vertex 1 on joint 1, vertex 2
// half on each (JOINTS_0 unsigned bytes, WEIGHTS_0 `weights` as given); joint 0 a node moved
// to z = 5, joint 1 a node at (1, 0, 0) turned 90 degrees about z, bound there (its inverse
// bind matrix moves it back to the origin). The mesh's node is moved by 100 along x, which a
// skinned mesh does not apply.
struct SkinnedTriangle {
    Gltf g;
    json prim, skin;
    int joint0 = -1, joint1 = -1, mesh_node = -1;
};

SkinnedTriangle skinned_triangle(int weight_type = kFloat) {
    SkinnedTriangle t;
    Gltf& g = t.g;
    const int pos = g.vec3({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}});
    const int nrm = g.vec3({{0, 0, 1}, {1, 0, 0}, {0, 0, 1}});
    const int joints =
        g.accessor({{"bufferView", g.view(std::vector<std::uint8_t>{0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0})},
                    {"componentType", kUByte},
                    {"count", 3},
                    {"type", "VEC4"}});
    int weights = -1;
    if (weight_type == kFloat) {
        weights =
            g.accessor({{"bufferView", g.view(std::vector<float>{1, 0, 0, 0, 1, 0, 0, 0, 0.5f, 0.5f, 0, 0})},
                        {"componentType", kFloat},
                        {"count", 3},
                        {"type", "VEC4"}});
    } else {  // quantised: 127/255 twice sums to 254/255, not 1
        weights = g.accessor(
            {{"bufferView", g.view(std::vector<std::uint8_t>{255, 0, 0, 0, 255, 0, 0, 0, 127, 127, 0, 0})},
             {"componentType", kUByte},
             {"normalized", true},
             {"count", 3},
             {"type", "VEC4"}});
    }
    t.prim = {
        {"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}}};
    g.mesh(t.prim);
    const float r = std::sqrt(0.5f);
    t.joint0 = g.node({{"translation", {0, 0, 5}}});
    t.joint1 = g.node({{"translation", {1, 0, 0}}, {"rotation", {0, 0, r, r}}});
    // Column-major: translation (-1, 0, 0), joint 0's identity.
    const std::vector<float> inverse_bind = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0,  0, 0, 1,
                                             1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1};
    t.skin = {{"joints", {t.joint0, t.joint1}},
              {"inverseBindMatrices", g.accessor({{"bufferView", g.view(inverse_bind)},
                                                  {"componentType", kFloat},
                                                  {"count", 2},
                                                  {"type", "MAT4"}})}};
    g.doc["skins"] = json::array({t.skin});
    t.mesh_node = g.node({{"mesh", 0}, {"skin", 0}, {"translation", {100, 0, 0}}});
    return t;
}

// A node carrying EXT_mesh_gpu_instancing: `mesh` with the given instance attributes (an
// attribute's accessor index, or -1 to leave it out), translated by (0, 0, 100) itself.
Gltf instanced(Gltf g, int mesh, int translation, int rotation, int scale) {
    json attributes = json::object();
    if (translation >= 0) attributes["TRANSLATION"] = translation;
    if (rotation >= 0) attributes["ROTATION"] = rotation;
    if (scale >= 0) attributes["SCALE"] = scale;
    g.scene({g.node({{"mesh", mesh},
                     {"translation", {0, 0, 100}},
                     {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", attributes}}}}}})});
    g.doc["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
    g.doc["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
    return g;
}

// Instance quaternions (x, y, z, w): none, 90 degrees about z, none; as float or normalized shorts.
int instance_rotations(Gltf& g, int component_type) {
    const double h = std::sqrt(0.5);
    if (component_type == kFloat)
        return g.accessor(
            {{"bufferView", g.view(std::vector<float>{0, 0, 0, 1, 0, 0, float(h), float(h), 0, 0, 0, 1})},
             {"componentType", kFloat},
             {"count", 3},
             {"type", "VEC4"}});
    const auto q = std::int16_t(std::lround(h * 32767));
    return g.accessor(
        {{"bufferView", g.view(std::vector<std::int16_t>{0, 0, 0, 32767, 0, 0, q, q, 0, 0, 0, 32767})},
         {"componentType", kShort},
         {"normalized", true},
         {"count", 3},
         {"type", "VEC4"}});
}

// EXT_mesh_gpu_instancing, required by the file: the node's mesh is drawn once per instance,
// each placed by the node's world matrix times the instance's T x R x S (by hand), and not at
// the node itself; rotations as floats or as normalized shorts (normalised, as node rotations are).
TEST(SceneLoader, GpuInstancesArePlacedAfterTheNodeTransform) {
    for (const int rotation_type : {kFloat, kShort}) {
        SCOPED_TRACE(rotation_type == kFloat ? "float rotations" : "normalized short rotations");
        Gltf g;
        const int mesh = g.triangle_mesh(kTriangle, {}, -1, "tri");
        const int t = g.vec3({{0, 0, 0}, {10, 0, 0}, {0, 5, 0}});
        const int r = instance_rotations(g, rotation_type);
        const int s = g.vec3({{1, 1, 1}, {2, 1, 1}, {1, 1, 3}});
        TempDir dir;
        const Scene scene = load_text(dir, instanced(g, mesh, t, r, s).gltf());
        EXPECT_TRUE(scene.warnings.empty()) << ::testing::PrintToString(scene.warnings);
        ASSERT_EQ(scene.triangles.size(), 3u);
        ASSERT_EQ(scene.positions.size(), 9u);
        // Instance 0, the identity: the triangle where the node puts it.
        expect_near(scene.positions[0], {0, 0, 100});
        expect_near(scene.positions[1], {1, 0, 100});
        expect_near(scene.positions[2], {0, 1, 100});
        // Instance 1: x scaled by 2, turned 90 degrees about z, moved by (10, 0, 0).
        expect_near(scene.positions[3], {10, 0, 100});
        expect_near(scene.positions[4], {10, 2, 100});  // (1,0,0) -> (2,0,0) -> (0,2,0)
        expect_near(scene.positions[5], {9, 0, 100});   // (0,1,0) -> (-1,0,0)
        // Instance 2: z scaled (the triangle lies in z = 0), moved by (0, 5, 0).
        expect_near(scene.positions[6], {0, 5, 100});
        expect_near(scene.positions[7], {1, 5, 100});
        expect_near(scene.positions[8], {0, 6, 100});
    }
    // One attribute alone: the others are the identity.
    Gltf g;
    const int mesh = g.triangle_mesh(kTriangle, {}, -1, "tri");
    const int s = g.vec3({{2, 2, 2}, {3, 3, 3}});
    TempDir dir;
    const Scene scene = load_text(dir, instanced(g, mesh, -1, -1, s).gltf());
    ASSERT_EQ(scene.positions.size(), 6u);
    expect_near(scene.positions[1], {2, 0, 100});
    expect_near(scene.positions[5], {0, 3, 100});
}

TEST(SceneLoaderErrors, BadGpuInstances) {
    auto with = [](int translation_count, const char* translation_type, bool bad_index, int rotation_type) {
        Gltf g;
        const int mesh = g.triangle_mesh(kTriangle, {}, -1, "tri");
        const int components = std::string(translation_type) == "VEC4" ? 4 : 3;
        const int t = g.accessor(
            {{"bufferView", g.view(std::vector<float>(std::size_t(translation_count * components), 1.0f))},
             {"componentType", kFloat},
             {"count", translation_count},
             {"type", translation_type}});
        int r = -1;
        if (rotation_type == kUByte)  // not a rotation type
            r = g.accessor({{"bufferView", g.view(std::vector<std::uint8_t>(12, 255))},
                            {"componentType", kUByte},
                            {"normalized", true},
                            {"count", 3},
                            {"type", "VEC4"}});
        if (rotation_type == 0)  // a quaternion of length 0
            r = g.accessor({{"bufferView", g.view(std::vector<float>(12, 0.0f))},
                            {"componentType", kFloat},
                            {"count", 3},
                            {"type", "VEC4"}});
        const int s = g.vec3({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}});
        return instanced(g, mesh, bad_index ? 99 : t, r, s).gltf();
    };
    expect_error_text(with(2, "VEC3", false, -1),
                      "node 0 EXT_mesh_gpu_instancing SCALE has 3 elements, another attribute 2");
    expect_error_text(with(3, "VEC4", false, -1), "EXT_mesh_gpu_instancing TRANSLATION must be float VEC3");
    expect_error_text(with(3, "VEC3", true, -1),
                      "EXT_mesh_gpu_instancing TRANSLATION: accessor index out of range");
    expect_error_text(with(3, "VEC3", false, kUByte),
                      "EXT_mesh_gpu_instancing ROTATION must be VEC4 of float or normalized byte/short");
    expect_error_text(with(3, "VEC3", false, 0), "ROTATION element 0 is a quaternion of length 0");
    Gltf empty =
        one_triangle({{"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", json::object()}}}}}});
    expect_error_text(empty.gltf(), "has none of TRANSLATION, ROTATION and SCALE");
    Gltf none = one_triangle({{"extensions", {{"EXT_mesh_gpu_instancing", json::object()}}}});
    expect_error_text(none.gltf(), "EXT_mesh_gpu_instancing has none of TRANSLATION, ROTATION and SCALE");
    Gltf not_object = one_triangle({{"extensions", {{"EXT_mesh_gpu_instancing", true}}}});
    expect_error_text(not_object.gltf(), "nodes[0].extensions.EXT_mesh_gpu_instancing is not a JSON object");
}

// Instances are drawn as copies: a small file whose instances would copy more vertices than
// kMaxInstancedVertices is refused before any is copied (zero accessors: no bytes behind them).
TEST(SceneLoaderErrors, GpuInstancesPastTheCopyLimitAreRefused) {
    Gltf g;
    const int positions = g.accessor({{"componentType", kFloat}, {"count", 3 << 18}, {"type", "VEC3"}});
    const int mesh = g.mesh({{"attributes", {{"POSITION", positions}}}});
    const int translations = g.accessor({{"componentType", kFloat}, {"count", 32}, {"type", "VEC3"}});
    expect_error_text(instanced(g, mesh, translations, -1, -1).gltf(),
                      "node 0: 32 EXT_mesh_gpu_instancing instances of 786432 vertices each take the scene's "
                      "instance copies past 16777216 vertices");
}

// A skinned node's joints pose its mesh: instances on it are left out with a warning, the mesh
// drawn once.
TEST(SceneLoader, GpuInstancesOnASkinnedNodeAreLeftOutWithAWarning) {
    SkinnedTriangle t = skinned_triangle();
    const int translations = t.g.vec3({{0, 0, 0}, {10, 0, 0}});
    t.g.doc["nodes"][std::size_t(t.mesh_node)]["extensions"] = {
        {"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", translations}}}}}};
    t.g.scene({t.joint0, t.joint1, t.mesh_node});
    TempDir dir;
    const Scene s = load_text(dir, t.g.gltf());
    EXPECT_EQ(s.positions.size(), 3u);
    expect_only_warning(s,
                        "node " + std::to_string(t.mesh_node) +
                            " has a skin and EXT_mesh_gpu_instancing: its joints pose the mesh, drawn once; "
                            "the instances are left out");
}

// Three materials, the variants "day" and "night", and one mesh of two triangles: the first
// (default material 0) takes material 1 by day and 2 by night, the second (default 2) takes 0 by
// night; `mappings` replaces the first primitive's mappings where given.
Gltf variant_scene(json mappings = nullptr) {
    Gltf g;
    g.doc["materials"] = json::array({{{"name", "red"}}, {{"name", "green"}}, {{"name", "blue"}}});
    g.doc["extensionsUsed"] = {"KHR_materials_variants"};
    g.doc["extensions"]["KHR_materials_variants"]["variants"] = {{{"name", "day"}}, {{"name", "night"}}};
    if (mappings.is_null())
        mappings = json::parse(R"([{"material": 1, "variants": [0]}, {"material": 2, "variants": [1]}])");
    auto primitive = [&](int material, json maps) {
        return json{{"attributes", {{"POSITION", g.vec3(kTriangle)}}},
                    {"material", material},
                    {"extensions", {{"KHR_materials_variants", {{"mappings", maps}}}}}};
    };
    g.doc["meshes"].push_back(
        {{"primitives",
          {primitive(0, mappings), primitive(2, json::parse(R"([{"material": 0, "variants": [1]}])"))}}});
    g.scene({g.node({{"mesh", 0}})});
    return g;
}

// KHR_materials_variants: the file's variants are listed; each primitive draws its default
// material unless a variant is named, then its mapping's material for that variant, or its
// default where no mapping names the variant.
TEST(SceneLoader, MaterialVariantsPickEachPrimitivesMaterial) {
    TempDir dir;
    const fs::path file = dir.write("v.gltf", variant_scene().gltf());
    auto materials = [&](const std::string& variant) {
        const Scene s = load_scene(file, LoadOptions{variant});
        EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
        EXPECT_EQ(s.variants, (std::vector<std::string>{"day", "night"}));
        EXPECT_EQ(s.variant, variant);
        return std::vector<std::uint32_t>(s.triangle_material.begin(), s.triangle_material.end());
    };
    EXPECT_EQ(materials(""), (std::vector<std::uint32_t>{0, 2}));
    EXPECT_EQ(materials("day"), (std::vector<std::uint32_t>{1, 2}));
    EXPECT_EQ(materials("night"), (std::vector<std::uint32_t>{2, 0}));
}

TEST(SceneLoaderErrors, BadMaterialVariants) {
    TempDir dir;
    auto expect_variant_error = [&](const Gltf& g, const std::string& variant, const std::string& needle) {
        try {
            load_scene(dir.write("v.gltf", g.gltf()), LoadOptions{variant});
            ADD_FAILURE() << "no error (expected '" << needle << "')";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    expect_variant_error(variant_scene(), "dusk",
                         "no material variant 'dusk' (KHR_materials_variants): the file has 'day', 'night'");
    expect_variant_error(one_triangle(), "day",
                         "no material variant 'day' (KHR_materials_variants): the file has none");
    expect_variant_error(variant_scene(json::parse(R"([{"material": 5, "variants": [0]}])")), "",
                         "primitive 0 KHR_materials_variants mapping 0 material out of range");
    expect_variant_error(variant_scene(json::parse(R"([{"material": 1, "variants": [7]}])")), "",
                         "KHR_materials_variants mapping 0 variant out of range");
    expect_variant_error(
        variant_scene(json::parse(R"([{"material": 1, "variants": [0]}, {"material": 2, "variants": [0]}])")),
        "day", "KHR_materials_variants maps variant 0 twice");
    Gltf unnamed = variant_scene();
    unnamed.doc["extensions"]["KHR_materials_variants"]["variants"][1] = {{"name", 5}};
    expect_variant_error(unnamed, "", "KHR_materials_variants variant 1 has no name");
    expect_variant_error(variant_scene(json::parse("[3]")), "",
                         "KHR_materials_variants mapping 0 is not an object");
    // A variant index past 2^31 (tinygltf would wrap 2^32 to variant 0).
    expect_variant_error(variant_scene(json::parse(R"([{"material": 1, "variants": [4294967296]}])")), "",
                         "variants[0]: 4294967296 is not a whole number in 0 .. 2147483647");
}

// Each vertex by its joints' world matrices times their inverse bind matrices, blended by its
// weights (quantised ones over their sum), normals by the blend's inverse transpose; the mesh
// node's own transform is not applied.
TEST(SceneLoader, SkinnedMeshesArePosedByTheirJoints) {
    for (const int weight_type : {kFloat, kUByte}) {
        SCOPED_TRACE(weight_type == kFloat ? "float weights" : "normalized unsigned byte weights");
        SkinnedTriangle t = skinned_triangle(weight_type);
        t.g.scene({t.joint0, t.joint1, t.mesh_node});
        TempDir dir;
        const Scene s = load_text(dir, t.g.gltf());
        ASSERT_EQ(s.positions.size(), 3u);
        expect_near(s.positions[0], {0, 0, 5});  // joint 0 moves it up
        // (2,0,0) -> bind space (1,0,0) -> turned (0,1,0) -> at the joint (1,1,0)
        expect_near(s.positions[1], {1, 1, 0});
        // halfway between joint 0's (0,1,5) and joint 1's (0,-1,0)
        expect_near(s.positions[2], {0, 0, 2.5f});
        expect_near(s.normals[0], {0, 0, 1});
        expect_near(s.normals[1], {0, 1, 0});  // (1,0,0) turned
        expect_near(s.normals[2], {0, 0, 1});
    }
}

// A joint that mirrors (scale -1) flips the winding of the triangles it carries, as a mirroring
// node does, so front faces stay front.
TEST(SceneLoader, AMirroringJointKeepsFrontFacesFront) {
    SkinnedTriangle t = skinned_triangle();
    t.g.doc["nodes"][t.joint0] = {{"scale", {-1, 1, 1}}};  // both joints alike: every vertex mirrored in x
    t.g.doc["nodes"][t.joint1] = {{"scale", {-1, 1, 1}}};
    t.g.doc["skins"][0].erase("inverseBindMatrices");  // identity
    t.g.scene({t.joint0, t.joint1, t.mesh_node});
    TempDir dir;
    const Scene s = load_text(dir, t.g.gltf());
    // The triangle's face normal agrees with its vertices' shading normal, (0,0,1) at vertex 0.
    EXPECT_GT(glm::dot(geometric_normal(s, 0), s.normals[0]), 0.99f);
}

TEST(SceneLoaderErrors, BadSkins) {
    struct Case {
        const char* name;
        std::function<void(SkinnedTriangle&)> edit;
        const char* message;
    };
    const Case cases[] = {
        {"no joints", [](SkinnedTriangle& t) { t.g.doc["skins"][0]["joints"] = json::array(); },
         "skin 0 has no joints"},
        {"a joint that is no node", [](SkinnedTriangle& t) { t.g.doc["skins"][0]["joints"][1] = 99; },
         "joint node 99 out of range"},
        {"a joint outside the scene drawn",
         [](SkinnedTriangle& t) {
             t.g.doc["scenes"][0]["nodes"] = {t.joint0, t.mesh_node};
         },
         "is not in the scene drawn"},
        {"inverse bind matrices of the wrong type",
         [](SkinnedTriangle& t) {
             t.g.doc["accessors"][t.g.doc["skins"][0]["inverseBindMatrices"].get<int>()]["type"] = "MAT3";
         },
         "inverseBindMatrices must be float MAT4"},
        {"too few inverse bind matrices",
         [](SkinnedTriangle& t) {
             t.g.doc["accessors"][t.g.doc["skins"][0]["inverseBindMatrices"].get<int>()]["count"] = 1;
         },
         "inverseBindMatrices has 1 matrices for 2 joints"},
        {"a skin on a mesh without joints",
         [](SkinnedTriangle& t) {
             auto& attributes = t.g.doc["meshes"][0]["primitives"][0]["attributes"];
             attributes.erase("JOINTS_0");
             attributes.erase("WEIGHTS_0");
         },
         "has a skin but its mesh 0 has a primitive without JOINTS_0 and WEIGHTS_0"},
        {"float joints",
         [](SkinnedTriangle& t) {
             t.g.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] =
                 t.g.accessor({{"bufferView", t.g.view(std::vector<float>(12))},
                               {"componentType", kFloat},
                               {"count", 3},
                               {"type", "VEC4"}});
         },
         "JOINTS_0 must be VEC4 of unsigned byte or short"},
        {"unnormalized byte weights",
         [](SkinnedTriangle& t) {
             t.g.doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] =
                 t.g.accessor({{"bufferView", t.g.view(std::vector<std::uint8_t>(12, 1))},
                               {"componentType", kUByte},
                               {"count", 3},
                               {"type", "VEC4"}});
         },
         "WEIGHTS_0 must be VEC4 of float or normalized"},
        {"a joint index past the skin's joints",
         [](SkinnedTriangle& t) {
             t.g.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = t.g.accessor(
                 {{"bufferView", t.g.view(std::vector<std::uint8_t>{0, 0, 0, 0, 5, 0, 0, 0, 0, 1, 0, 0})},
                  {"componentType", kUByte},
                  {"count", 3},
                  {"type", "VEC4"}});
         },
         "JOINTS_0 element 1: joint 5 out of range (the skin has 2)"},
        {"joints without weights",
         [](SkinnedTriangle& t) {
             auto& attributes = t.g.doc["meshes"][0]["primitives"][0]["attributes"];
             attributes["JOINTS_1"] = attributes["JOINTS_0"];
         },
         "attribute JOINTS_1 has no WEIGHTS_1 beside it"},
        {"a vertex of no weight",
         [](SkinnedTriangle& t) {
             t.g.doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = t.g.accessor(
                 {{"bufferView", t.g.view(std::vector<float>{1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0})},
                  {"componentType", kFloat},
                  {"count", 3},
                  {"type", "VEC4"}});
         },
         "WEIGHTS_0 element 1: every weight is 0"},
        {"a projective inverse bind matrix",
         [](SkinnedTriangle& t) {
             t.g.doc["skins"][0]["inverseBindMatrices"] =
                 t.g.accessor({{"bufferView",
                                t.g.view(std::vector<float>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1,
                                                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1})},
                               {"componentType", kFloat},
                               {"count", 2},
                               {"type", "MAT4"}});
         },
         "inverse bind matrix 0 is not affine"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        SkinnedTriangle t = skinned_triangle();
        t.g.scene({t.joint0, t.joint1, t.mesh_node});
        c.edit(t);
        expect_error_text(t.g.gltf(), c.message);
    }
}

// KHR_mesh_quantization (what gltfpack writes): integer positions, normalized byte normals,
// unsigned byte texture coordinates and a normalized short morph target read as the numbers
// they stand for; without the extension declared, the same file is refused and told why.
TEST(SceneLoader, QuantisedAttributesWithKhrMeshQuantization) {
    auto quantised = [](bool declared) {
        Gltf g;
        const int pos =
            g.accessor({{"bufferView", g.view(std::vector<std::uint16_t>{0, 0, 0, 2, 0, 0, 0, 2, 0})},
                        {"componentType", kUShort},
                        {"count", 3},
                        {"type", "VEC3"}});
        const int nrm = g.accessor(
            {{"bufferView", g.view(std::vector<std::int8_t>{0, 0, 127, 0, 0, 127, 0, 0, 127, 0, 0, 0})},
             {"componentType", kByte},
             {"normalized", true},
             {"count", 3},
             {"type", "VEC3"}});
        const int uv = g.accessor({{"bufferView", g.view(std::vector<std::uint8_t>{0, 0, 4, 0, 0, 4, 0, 0})},
                                   {"componentType", kUByte},
                                   {"count", 3},
                                   {"type", "VEC2"}});
        // Vertex 2 up by 0.5: 16384 / 32767 of the unit, as a normalized short.
        const int lift =
            g.accessor({{"bufferView", g.view(std::vector<std::int16_t>{0, 0, 0, 0, 0, 0, 0, 0, 16384, 0})},
                        {"componentType", kShort},
                        {"normalized", true},
                        {"count", 3},
                        {"type", "VEC3"}});
        const int mesh = g.mesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}},
                                 {"targets", json::array({{{"POSITION", lift}}})}});
        g.doc["meshes"][mesh]["weights"] = {1.0};
        g.scene({g.node({{"mesh", mesh}})});
        if (declared) g.doc["extensionsUsed"] = g.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
        return g;
    };
    TempDir dir;
    const Scene s = load_text(dir, quantised(true).gltf());
    expect_near(s.positions[0], {0, 0, 0});
    expect_near(s.positions[1], {2, 0, 0});
    expect_near(s.positions[2], {0, 2, 16384.0f / 32767.0f});
    for (const glm::vec3& n : s.normals) expect_near(n, {0, 0, 1});
    ASSERT_EQ(s.texcoords.size(), 3u);
    EXPECT_EQ(s.texcoords[1], glm::vec2(4, 0));
    EXPECT_EQ(s.texcoords[2], glm::vec2(0, 4));
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    expect_error_text(quantised(false).gltf(),
                      "quantised attributes need KHR_mesh_quantization in extensionsUsed");
    // A float attribute of the wrong type is not sent to the extension, which would not help.
    Gltf wrong = one_triangle();
    wrong.doc["accessors"][0]["type"] = "VEC2";
    try {
        load_text(dir, wrong.gltf(), "wrong.gltf");
        ADD_FAILURE() << "a VEC2 POSITION loaded";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("must be float VEC3"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find("KHR_mesh_quantization"), std::string::npos) << e.what();
    }
}

// Vertex colours (COLOR_0) are read as linear multipliers of the material's base colour: float
// VEC3 (alpha 1) and normalized unsigned byte VEC4; a primitive of the same material without them
// gets white; the scene has no colours when no material uses them.
TEST(SceneLoader, VertexColoursAreReadForTheirMaterial) {
    Gltf g;
    g.doc["materials"] = json::array({{{"name", "painted"}}, {{"name", "plain"}}});
    const int pos = g.vec3(kTriangle);
    const int rgb = g.vec3({{1, 0, 0}, {0, 0.5f, 0}, {0.25f, 0, 4}});  // no upper bound in glTF
    const int rgba = g.accessor(
        {{"bufferView", g.view(std::vector<std::uint8_t>{255, 0, 0, 255, 0, 128, 0, 51, 0, 0, 255, 0})},
         {"componentType", kUByte},
         {"normalized", true},
         {"count", 3},
         {"type", "VEC4"}});
    json mesh = {
        {"primitives", json::array({{{"attributes", {{"POSITION", pos}, {"COLOR_0", rgb}}}, {"material", 0}},
                                    {{"attributes", {{"POSITION", pos}}}, {"material", 0}},
                                    {{"attributes", {{"POSITION", pos}, {"COLOR_0", rgba}}}, {"material", 0}},
                                    {{"attributes", {{"POSITION", pos}}}, {"material", 1}}})}};
    g.doc["meshes"].push_back(mesh);
    g.scene({g.node({{"mesh", 0}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    EXPECT_TRUE(s.warnings.empty()) << ::testing::PrintToString(s.warnings);
    ASSERT_EQ(s.positions.size(), 12u);
    ASSERT_EQ(s.vertex_colours.size(), 12u);
    EXPECT_TRUE(s.materials[0].vertex_coloured);
    EXPECT_FALSE(s.materials[1].vertex_coloured);
    EXPECT_EQ(s.vertex_colours[0], glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(s.vertex_colours[1], glm::vec4(0, 0.5f, 0, 1));
    EXPECT_EQ(s.vertex_colours[2], glm::vec4(0.25f, 0, 4, 1));
    for (size_t v = 3; v < 6; ++v) EXPECT_EQ(s.vertex_colours[v], glm::vec4(1.0f)) << v;
    EXPECT_EQ(s.vertex_colours[6], glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(s.vertex_colours[7], glm::vec4(0, 128 / 255.0f, 0, 51 / 255.0f));
    EXPECT_EQ(s.vertex_colours[8], glm::vec4(0, 0, 1, 0));
    for (size_t v = 9; v < 12; ++v) EXPECT_EQ(s.vertex_colours[v], glm::vec4(1.0f)) << v;

    // No COLOR_0 anywhere: no colours kept.
    const Scene plain = load_text(dir, one_triangle().gltf(), "plain.gltf");
    EXPECT_TRUE(plain.vertex_colours.empty());
    EXPECT_FALSE(plain.materials[0].vertex_coloured);
}

// A colour accessor of the wrong type, or a negative component (a negative reflectance), is an
// error that names it; a material whose extras give its coefficients keeps them, and one warning
// says its primitives' colours are not applied.
TEST(SceneLoader, VertexColoursOfTheWrongKindAreRefusedOrWarnedOf) {
    auto coloured = [](std::function<int(Gltf&)> colours, json material = json::object()) {
        Gltf g;
        g.doc["materials"] = json::array({material});
        const int pos = g.vec3(kTriangle);
        const int mesh =
            g.mesh({{"attributes", {{"POSITION", pos}, {"COLOR_0", colours(g)}}}, {"material", 0}});
        g.scene({g.node({{"mesh", mesh}}), g.node({{"mesh", mesh}, {"translation", {2, 0, 0}}})});
        return g;
    };
    const auto negative = [](Gltf& g) { return g.vec3({{1, 0, 0}, {0, -0.5f, 0}, {0, 0, 1}}); };
    expect_error_text(coloured(negative).gltf(), "COLOR_0 element 1 has a negative component");
    const auto two_channels = [](Gltf& g) {
        return g.accessor({{"bufferView", g.view(std::vector<float>{1, 0, 0, 1, 1, 1})},
                           {"componentType", kFloat},
                           {"count", 3},
                           {"type", "VEC2"}});
    };
    expect_error_text(coloured(two_channels).gltf(), "COLOR_0 must be VEC3 or VEC4 of float or normalized");
    const auto raw_bytes = [](Gltf& g) {
        return g.accessor(
            {{"bufferView", g.view(std::vector<std::uint8_t>{255, 0, 0, 0, 255, 0, 0, 0, 255, 0, 0, 0})},
             {"componentType", kUByte},
             {"count", 3},
             {"type", "VEC3"}});
    };
    expect_error_text(coloured(raw_bytes).gltf(), "COLOR_0 must be VEC3 or VEC4 of float or normalized");

    const auto red = [](Gltf& g) { return g.vec3({{1, 0, 0}, {1, 0, 0}, {1, 0, 0}}); };
    TempDir dir;
    const Scene s = load_text(dir, coloured(red, {{"name", "lab"}, {"extras", {{"kd", 0.6}}}}).gltf());
    EXPECT_EQ(s.triangles.size(), 2u);
    EXPECT_FALSE(s.materials[0].vertex_coloured);
    EXPECT_TRUE(s.vertex_colours.empty());
    expect_near(s.materials[0].kd, glm::vec3(0.6f));
    expect_only_warning(
        s,
        "material 'lab' takes its coefficients from extras: the vertex colours (COLOR_0) of its primitives "
        "are not applied");
}

// Points and lines beside triangles (a CAD file's edge lines) are left out with one warning
// that counts them; the triangles are drawn.
TEST(SceneLoader, PointsAndLinesBesideTrianglesAreLeftOutWithAWarning) {
    Gltf g;
    const int pos = g.vec3(kTriangle);
    json mesh = {{"primitives", json::array({{{"attributes", {{"POSITION", pos}}}},
                                             {{"attributes", {{"POSITION", pos}}}, {"mode", 1}},
                                             {{"attributes", {{"POSITION", pos}}}, {"mode", 3}},
                                             {{"attributes", {{"POSITION", pos}}}, {"mode", 1}}})}};
    g.doc["meshes"].push_back(mesh);
    g.scene({g.node({{"mesh", 0}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    EXPECT_EQ(s.triangles.size(), 1u);
    EXPECT_EQ(s.positions.size(), 3u);
    expect_only_warning(
        s, "1 primitive of line strips, 2 of lines left out: clshade draws triangles, strips and fans only");
}

TEST(SceneLoader, TexcoordsForAllVerticesWhenAnyPrimitiveHasThem) {
    Gltf g;
    const int m0 = g.triangle_mesh(kTriangle);
    const int uv =
        g.accessor({{"bufferView", g.view(std::vector<std::uint8_t>{0, 0, 255, 0, 0, 255})},
                    {"componentType", kUByte},
                    {"normalized", true},
                    {"count", 3},
                    {"type", "VEC2"}});
    const int m1 = g.mesh({{"attributes", {{"POSITION", g.vec3(kTriangle)}, {"TEXCOORD_0", uv}}}});
    g.scene({g.node({{"mesh", m0}}), g.node({{"mesh", m1}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.texcoords.size(), 6u);
    EXPECT_EQ(s.texcoords[0], glm::vec2(0, 0));  // first mesh has none: zeros
    EXPECT_EQ(s.texcoords[4], glm::vec2(1, 0));
    EXPECT_EQ(s.texcoords[5], glm::vec2(0, 1));
}

TEST(SceneLoader, EmptyPrimitiveIsAllowedBesideRealOnes) {
    Gltf g;
    const int empty = g.accessor({{"componentType", kFloat}, {"count", 0}, {"type", "VEC3"}});
    const int m0 = g.mesh({{"attributes", {{"POSITION", empty}}}}, "empty");
    g.scene({g.node({{"mesh", m0}}), g.node({{"mesh", g.triangle_mesh(kTriangle)}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    EXPECT_EQ(s.triangles.size(), 1u);
    ASSERT_EQ(s.meshes.size(), 2u);
    EXPECT_EQ(s.meshes[0].triangle_count, 0u);
}

TEST(SceneLoader, LoadsGlb) {
    Gltf g = one_triangle({{"translation", {0, 0, 3}}});
    TempDir dir;
    const Scene s = load_text(dir, g.glb(), "s.glb");
    ASSERT_EQ(s.triangles.size(), 1u);
    expect_near(s.positions[1], glm::vec3(1, 0, 3));
}

TEST(SceneLoader, LoadsBufferFromSideFile) {
    Gltf g = one_triangle();
    json d = g.doc;
    d["buffers"] = json::array({{{"byteLength", g.bin.size()}, {"uri", "data/tri%20angle.bin"}}});
    TempDir dir;
    dir.write("data/tri angle.bin", g.bin);
    const Scene s = load_text(dir, d.dump());
    EXPECT_EQ(s.triangles.size(), 1u);
}

// ---- Materials ------------------------------------------------------------------------

Scene load_with_material(const TempDir& dir, json material) {
    Gltf g;
    g.doc["materials"] = json::array({std::move(material)});
    g.scene({g.node({{"mesh", g.triangle_mesh(kTriangle, {}, 0)}})});
    return load_text(dir, g.gltf());
}

TEST(SceneLoader, MapsDielectricPbrToPhong) {
    TempDir dir;
    const Scene s = load_with_material(dir, {{"name", "paint"},
                                             {"pbrMetallicRoughness",
                                              {{"baseColorFactor", {0.5, 0.25, 0.125, 1.0}},
                                               {"metallicFactor", 0.0},
                                               {"roughnessFactor", 0.5}}},
                                             {"emissiveFactor", {0.1, 0.2, 0.3}},
                                             {"doubleSided", true}});
    ASSERT_EQ(s.materials.size(), 1u);  // no default appended: the primitive has one
    const Material& m = s.materials[0];
    EXPECT_EQ(m.name, "paint");
    expect_near(m.kd, glm::vec3(0.5f, 0.25f, 0.125f));
    expect_near(m.ka, m.kd);
    expect_near(m.ks, glm::vec3(0.04f));
    EXPECT_NEAR(m.ns, 30.0f, 1e-3f);  // alpha = 0.25, 2/alpha^2 - 2
    expect_near(m.emission, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_TRUE(m.double_sided);
    EXPECT_EQ(m.base_color_texture.index, -1);
}

TEST(SceneLoader, MapsMetalAndExtensions) {
    TempDir dir;
    Gltf g;
    g.doc["images"] = json::array({{{"uri", "missing.png"}}});  // unreadable: the factor alone
    g.doc["textures"] = json::array({{{"source", 0}}});
    g.doc["materials"] = json::array(
        {{{"pbrMetallicRoughness",
           {{"baseColorFactor", {0.9, 0.6, 0.3, 1.0}}, {"baseColorTexture", {{"index", 0}}}}}},  // metallic 1
         {{"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.0}}},
          {"emissiveFactor", {1.0, 0.5, 0.0}},
          {"extensions",
           {{"KHR_materials_specular",
             {{"specularFactor", 0.5},
              {"specularColorFactor", {1.0, 0.5, 0.25}},
              {"specularColorTexture", {{"index", 0}}}}},
            {"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}}}}}});
    const int m0 = g.triangle_mesh(kTriangle, {}, 0);
    const int m1 = g.triangle_mesh(kTriangle, {}, 1);
    g.scene({g.node({{"mesh", m0}}), g.node({{"mesh", m1}})});
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.materials.size(), 2u);
    const Material& metal = s.materials[0];
    expect_near(metal.ks, glm::vec3(0.9f, 0.6f, 0.3f));  // metal F0 = base colour
    expect_near(metal.kd, glm::vec3(0.0f));              // a metal has no diffuse lobe
    EXPECT_EQ(metal.ns, 1.0f);                           // roughness 1 (default): the broadest lobe, not 0
    EXPECT_EQ(metal.base_color_texture.index, -1);  // missing.png (tests/texture_loading_test.cpp)
    const Material& coated = s.materials[1];
    expect_near(coated.ks, glm::vec3(0.02f, 0.01f, 0.005f));  // 0.04 * colour * factor
    EXPECT_EQ(coated.ns, 1e6f);                               // roughness 0: clamped
    expect_near(coated.emission, glm::vec3(4.0f, 2.0f, 0.0f));
    const FeatureSet f = features_of(s);
    EXPECT_FALSE(f.textures);
    EXPECT_TRUE(f.emission);
    EXPECT_TRUE(f.specular);
    EXPECT_FALSE(f.double_sided);
    // KHR_materials_specular's colour texture is read; one it cannot sample is named, the factor
    // standing for it (its texels: TextureLoading.SpecularTextures).
    EXPECT_EQ(coated.specular_colour_texture.index, -1);
    bool named = false;
    for (const std::string& w : s.warnings)
        named =
            named || w.find(
                         "samples its specularColorTexture with TEXCOORD_0, which no primitive has; it uses "
                         "its specular colour factor alone") != std::string::npos;
    EXPECT_TRUE(named) << ::testing::PrintToString(s.warnings);
}

// KHR_materials_pbrSpecularGlossiness in place of metallic-roughness, as its specification
// splits the lobes: kd = diffuse (1 - max(specular)), ks = specular, roughness = 1 - glossiness;
// the diffuse factor's alpha is the material's; a specular-glossiness texture that cannot be
// read is named, the factors standing for it. (Its diffuse texture: KhronosSamples, the
// specular-glossiness box; its textures applied: TextureLoading.SpecularGlossinessTextures.)
TEST(SceneLoader, MapsSpecularGlossiness) {
    TempDir dir;
    Gltf g;
    g.doc["textures"] = json::array({{{"source", 0}}});
    g.doc["images"] = json::array({{{"uri", "missing.png"}}});
    g.doc["materials"] = json::array(
        {{{"name", "old"},
          {"pbrMetallicRoughness", {{"baseColorFactor", {0.1, 0.1, 0.1, 1.0}}, {"metallicFactor", 1.0}}},
          {"alphaMode", "MASK"},
          {"extensions",
           {{"KHR_materials_pbrSpecularGlossiness",
             {{"diffuseFactor", {0.5, 0.4, 0.3, 0.25}},
              {"specularFactor", {0.2, 0.1, 0.05}},
              {"glossinessFactor", 0.6},
              {"specularGlossinessTexture", {{"index", 0}}}}}}}}});
    g.scene({g.node({{"mesh", g.triangle_mesh(kTriangle, {}, 0)}}),
             g.node({{"mesh", g.triangle_mesh(kTriangle)}})});
    const Scene s = load_text(dir, g.gltf());
    const Material& m = s.materials[0];
    expect_near(m.kd, glm::vec3(0.5f, 0.4f, 0.3f) * 0.8f);  // 1 - max(0.2, 0.1, 0.05)
    expect_near(m.ka, m.kd);
    expect_near(m.ks, glm::vec3(0.2f, 0.1f, 0.05f));
    expect_near(m.ks_base, glm::vec3(0.0f));
    EXPECT_EQ(m.metallic, 0.0f);
    // roughness is 1 - 0.6 in float, 0.4 within 1e-7, which moves ns = 2 / r^4 - 2 = 76.1 by
    // under 1e-4 (r^4 moves by 4 times r's relative error).
    constexpr float kRoughnessRounding = 1e-7f, kExponentRounding = 1e-4f;
    EXPECT_NEAR(m.roughness, 0.4f, kRoughnessRounding);
    EXPECT_NEAR(m.ns, 2.0f / (0.4f * 0.4f * 0.4f * 0.4f) - 2.0f, kExponentRounding);  // roughness 0.4's lobe
    EXPECT_TRUE(m.cut_out);  // alpha 0.25 below MASK's 0.5
    EXPECT_EQ(m.specular_glossiness_texture.index, -1);
    bool named = false;
    for (const std::string& w : s.warnings)
        named = named || w.find(
                             "specularGlossinessTexture with TEXCOORD_0, which no primitive has; it uses its "
                             "specular and glossiness factors alone") != std::string::npos;
    EXPECT_TRUE(named) << ::testing::PrintToString(s.warnings);
}

// glTF's metallic-roughness as the textbook's coefficients: kd = base (1 - m),
// ks = mix(0.04, base, m) (so kd + ks never exceeds base + 0.04), and the exponent from
// roughness, never below 1.
TEST(SceneLoader, MetallicMixesDiffuseIntoSpecularAndRoughnessKeepsALobe) {
    TempDir dir;
    for (const double metallic : {0.0, 0.25, 0.5, 1.0}) {
        const Scene s = load_with_material(
            dir, {{"pbrMetallicRoughness",
                   {{"baseColorFactor", {0.8, 0.6, 0.4, 1.0}}, {"metallicFactor", metallic}, {"roughnessFactor", 0.5}}}});
        const Material& m = s.materials[0];
        const glm::vec3 base(0.8f, 0.6f, 0.4f);
        const float k = float(metallic);
        expect_near(m.kd, base * (1.0f - k));
        expect_near(m.ks, glm::mix(glm::vec3(0.04f), base, k));
        // At most the base colour plus the dielectric F0 (a metal reflected 2x its base colour).
        for (int c = 0; c < 3; ++c) EXPECT_LE(m.kd[c] + m.ks[c], base[c] + 0.04f + 1e-6f) << metallic;
    }
    for (const double roughness : {0.91, 0.95, 1.0}) {  // from (2/3)^(1/4) = 0.9036 on
        const Scene s = load_with_material(dir, {{"pbrMetallicRoughness", {{"roughnessFactor", roughness}}}});
        EXPECT_EQ(s.materials[0].ns, 1.0f) << roughness;
    }
    const Scene smooth = load_with_material(dir, {{"pbrMetallicRoughness", {{"roughnessFactor", 0.8}}}});
    EXPECT_NEAR(smooth.materials[0].ns, 2.0 / std::pow(0.8, 4) - 2.0, 1e-3);  // 2.88: above the floor
}

// An optional extension clshade does not implement is accepted with one warning each (a
// required one is refused: UnimplementedRequiredExtensionsAreRefused).
TEST(SceneLoader, UnsupportedOptionalExtensionsAreWarnedOnce) {
    TempDir dir;
    Gltf g;
    g.scene({g.node({{"mesh", g.triangle_mesh(kTriangle, {}, -1)}})});
    g.doc["extensionsUsed"] = {"KHR_materials_sheen", "KHR_lights_punctual", "KHR_materials_clearcoat",
                               "KHR_materials_sheen", "KHR_texture_transform"};
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.warnings.size(), 2u);
    EXPECT_NE(s.warnings[0].find("KHR_materials_sheen is not supported"), std::string::npos) << s.warnings[0];
    EXPECT_NE(s.warnings[1].find("KHR_materials_clearcoat"), std::string::npos) << s.warnings[1];
}

// A Draco primitive whose extension is only "used" (not required) and that has no
// uncompressed fallback is named, not rendered as an empty mesh of zeros.
TEST(SceneLoader, DracoPrimitiveWithoutFallbackIsNamed) {
    TempDir dir;
    json doc = {{"asset", {{"version", "2.0"}}},
                {"extensionsUsed", {"KHR_draco_mesh_compression"}},
                {"accessors", {{{"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}}}},
                {"meshes",
                 {{{"primitives",
                    {{{"attributes", {{"POSITION", 0}}},
                      {"extensions", {{"KHR_draco_mesh_compression", {{"bufferView", 0}, {"attributes", {{"POSITION", 0}}}}}}}}}}}}},
                {"buffers", {{{"byteLength", 4}, {"uri", "data:application/octet-stream;base64,AAAAAA=="}}}},
                {"bufferViews", {{{"buffer", 0}, {"byteLength", 4}}}},
                {"nodes", {{{"mesh", 0}}}},
                {"scenes", {{{"nodes", {0}}}}}};
    expect_error_text(doc.dump(), "compressed with KHR_draco_mesh_compression, which clshade does not decode");
}

TEST(SceneLoader, ExtrasOverrideMaterial) {
    TempDir dir;
    const Scene s = load_with_material(
        dir, {{"pbrMetallicRoughness", {{"baseColorFactor", {0.1, 0.1, 0.1, 1.0}}}},
              {"extras", {{"kd", 0.7}, {"ks", {0.2, 0.3, 0.4}}, {"ns", 64}}}});
    const Material& m = s.materials[0];
    expect_near(m.kd, glm::vec3(0.7f));
    expect_near(m.ka, glm::vec3(0.7f));  // follows kd
    expect_near(m.ks, glm::vec3(0.2f, 0.3f, 0.4f));
    EXPECT_EQ(m.ns, 64.0f);

    TempDir dir2;
    const Scene s2 = load_with_material(dir2, {{"extras", {{"ka", {0.0, 0.5, 1.0}}}}});
    expect_near(s2.materials[0].ka, glm::vec3(0.0f, 0.5f, 1.0f));
    expect_near(s2.materials[0].kd, glm::vec3(0.0f));  // glTF's defaults: base 1, metallic 1, a metal
    expect_near(s2.materials[0].ks, glm::vec3(1.0f));
}

// alphaMode with only baseColorFactor's alpha (no texture): a MASK (or BLEND,
// taken as MASK at 0.5) material below its cutoff is cut out wholly, so its triangles are left
// out of the scene (raster, shadow and path rays alike), with a warning; OPAQUE ignores alpha.
TEST(SceneLoader, AlphaMaskCutsOutMaterialsBelowTheirCutoff) {
    struct Case {
        const char* name;
        json material;
        bool kept;
        const char* warning;  // expected in Scene::warnings ("" for none about alpha)
    };
    auto with_alpha = [](double alpha, json extra) {
        json m = {{"name", "m"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1.0, 1.0, 1.0, alpha}}}}};
        m.update(extra);
        return m;
    };
    const Case cases[] = {
        {"opaque ignores alpha", with_alpha(0.0, {{"alphaMode", "OPAQUE"}}), true, ""},
        {"mask below the default cutoff", with_alpha(0.3, {{"alphaMode", "MASK"}}), false, "cut out"},
        {"mask at the default cutoff", with_alpha(0.5, {{"alphaMode", "MASK"}}), true, ""},
        {"mask below its own cutoff", with_alpha(0.6, {{"alphaMode", "MASK"}, {"alphaCutoff", 0.7}}), false, "cut out"},
        {"mask above its own cutoff", with_alpha(0.6, {{"alphaMode", "MASK"}, {"alphaCutoff", 0.1}}), true, ""},
        {"blend below 0.5", with_alpha(0.4, {{"alphaMode", "BLEND"}}), false, "rendered as MASK with cutoff 0.5"},
        {"blend at 0.5", with_alpha(0.5, {{"alphaMode", "BLEND"}}), true, "rendered as MASK with cutoff 0.5"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        Gltf g;
        g.doc["materials"] = json::array({c.material});
        // One primitive with the material, one without (the default material, always kept).
        g.scene({g.node({{"mesh", g.triangle_mesh(kTriangle, {}, 0)}}), g.node({{"mesh", g.triangle_mesh(kTriangle)}})});
        TempDir dir;
        const Scene s = load_text(dir, g.gltf());
        EXPECT_EQ(s.triangles.size(), c.kept ? 2u : 1u);
        EXPECT_EQ(s.materials[0].cut_out, !c.kept);
        bool warned = false;
        for (const std::string& w : s.warnings) warned = warned || (*c.warning && w.find(c.warning) != std::string::npos);
        EXPECT_EQ(warned, *c.warning != 0) << ::testing::PrintToString(s.warnings);
    }
}

TEST(SceneLoader, AlphaModeErrorsAndATexturedMaskAreReported) {
    auto mask = [](json extra) {
        json m = {{"name", "m"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1.0, 1.0, 1.0, 0.2}}}}};
        m.update(extra);
        return m;
    };
    {
        // Every triangle cut out: nothing to render, and the message says why.
        Gltf g;
        g.doc["materials"] = json::array({mask({{"alphaMode", "MASK"}})});
        g.scene({g.node({{"mesh", g.triangle_mesh(kTriangle, {}, 0)}})});
        expect_error_text(g.gltf(), "all 1 are cut out by their materials' alphaMode");
    }
    {
        // A MASK texture that cannot be used (the triangle has no TEXCOORD_0, and its image is
        // missing): the warning names it, the factor's alpha (0.8) keeps the material, and no
        // fragment is alpha-tested.
        Gltf g;
        json m = mask({{"alphaMode", "MASK"}});
        m["pbrMetallicRoughness"] = {{"baseColorFactor", {1.0, 1.0, 1.0, 0.8}}, {"baseColorTexture", {{"index", 0}}}};
        g.doc["materials"] = json::array({m});
        g.doc["images"] = json::array({{{"uri", "absent.png"}}});
        g.doc["textures"] = json::array({{{"source", 0}}});
        g.scene({g.node({{"mesh", g.triangle_mesh(kTriangle, {}, 0)}})});
        TempDir dir;
        const Scene s = load_text(dir, g.gltf());
        EXPECT_EQ(s.triangles.size(), 1u);
        EXPECT_FALSE(s.materials[0].alpha_tested());
        bool warned = false;
        for (const std::string& w : s.warnings)
            warned = warned ||
                     w.find("baseColorTexture with TEXCOORD_0, which no primitive has") != std::string::npos;
        EXPECT_TRUE(warned) << ::testing::PrintToString(s.warnings);
    }
    for (const auto& [extra, needle] : {std::pair{json{{"alphaMode", "GLASS"}}, "alphaMode 'GLASS' is none of"},
                                        std::pair{json{{"alphaMode", "MASK"}, {"alphaCutoff", -0.5}}, "alphaCutoff"}}) {
        Gltf g;
        g.doc["materials"] = json::array({mask(extra)});
        g.scene({g.node({{"mesh", g.triangle_mesh(kTriangle, {}, 0)}})});
        expect_error_text(g.gltf(), needle);
    }
}

TEST(SceneLoader, DefaultMaterialAppendedOnceAfterGltfMaterials) {
    Gltf g;
    g.doc["materials"] = json::array({{{"name", "m"}}});
    const int with = g.triangle_mesh(kTriangle, {}, 0);
    const int without1 = g.triangle_mesh(kTriangle);
    const int without2 = g.triangle_mesh(kTriangle);
    g.scene({g.node({{"mesh", without1}}), g.node({{"mesh", with}}), g.node({{"mesh", without2}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].name, "m");
    EXPECT_EQ(s.materials[1].name, "default");
    EXPECT_EQ(s.triangle_material, (std::vector<uint32_t>{1, 0, 1}));
}

// ---- Lights, cameras, ambient -----------------------------------------------------------

TEST(SceneLoader, LightsOfEveryKindInWorldSpace) {
    Gltf g = one_triangle();
    const int sun =
        g.light({{"type", "directional"}, {"color", {1.0, 0.5, 0.25}}, {"intensity", 3.0}});
    const int bulb = g.light({{"type", "point"}, {"intensity", 40.0}, {"range", 12.0}});
    const int spot =
        g.light({{"type", "spot"}, {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.6}}}});
    const int spot_default = g.light({{"type", "spot"}, {"spot", json::object()}});
    const double h = std::sqrt(0.5);
    // Rotating -90° about x turns -z into -y: the sun shines straight down.
    const int n_sun = g.node(
        {{"rotation", {-h, 0, 0, h}}, {"extensions", {{"KHR_lights_punctual", {{"light", sun}}}}}});
    const int n_bulb = g.node(
        {{"translation", {1, 2, 3}}, {"extensions", {{"KHR_lights_punctual", {{"light", bulb}}}}}});
    // The spot sits under a translated parent and is turned 90° about y (-z -> -x).
    const int n_spot = g.node({{"translation", {0, 1, 0}},
                               {"rotation", {0, h, 0, h}},
                               {"extensions", {{"KHR_lights_punctual", {{"light", spot}}}}}});
    const int n_parent = g.node({{"translation", {5, 0, 0}}, {"children", {n_spot}}});
    const int n_sd = g.node({{"extensions", {{"KHR_lights_punctual", {{"light", spot_default}}}}}});
    g.doc["scenes"][0]["nodes"] = {0, n_sun, n_bulb, n_parent, n_sd};
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_EQ(s.lights.size(), 4u);
    EXPECT_EQ(s.lights[0].type, LightType::Directional);
    expect_near(s.lights[0].direction, glm::vec3(0, -1, 0));
    expect_near(s.lights[0].color, glm::vec3(1.0f, 0.5f, 0.25f));
    EXPECT_EQ(s.lights[0].intensity, 3.0f);
    EXPECT_EQ(s.lights[0].range, 0.0f);
    EXPECT_EQ(s.lights[1].type, LightType::Point);
    expect_near(s.lights[1].position, glm::vec3(1, 2, 3));
    EXPECT_EQ(s.lights[1].intensity, 40.0f);
    EXPECT_EQ(s.lights[1].range, 12.0f);
    EXPECT_EQ(s.lights[2].type, LightType::Spot);
    expect_near(s.lights[2].position, glm::vec3(5, 1, 0));
    expect_near(s.lights[2].direction, glm::vec3(-1, 0, 0));
    EXPECT_FLOAT_EQ(s.lights[2].inner_cone_angle, 0.2f);
    EXPECT_FLOAT_EQ(s.lights[2].outer_cone_angle, 0.6f);
    EXPECT_FLOAT_EQ(s.lights[3].inner_cone_angle, 0.0f);
    EXPECT_NEAR(s.lights[3].outer_cone_angle, std::numbers::pi_v<float> / 4, 1e-6f);
    const FeatureSet f = features_of(s);
    EXPECT_EQ(f.directional_lights, 1u);
    EXPECT_EQ(f.point_lights, 1u);
    EXPECT_EQ(f.spot_lights, 2u);
    EXPECT_EQ(f.light_count(), 4u);
    EXPECT_FALSE(f.ambient);
    EXPECT_FALSE(f.specular);  // only the default material (ks 0) is used
}

TEST(SceneLoader, AmbientFromSceneExtras) {
    Gltf g = one_triangle();
    g.doc["scenes"][0]["extras"] = {{"ambient", {0.1, 0.2, 0.3}}};
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    expect_near(s.ambient, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_TRUE(features_of(s).ambient);

    g.doc["scenes"][0]["extras"] = {{"ambient", 0.05}};
    const Scene s2 = load_text(dir, g.gltf(), "s2.gltf");
    expect_near(s2.ambient, glm::vec3(0.05f));
}

TEST(SceneLoader, CameraFromNodeIgnoresScale) {
    Gltf g = one_triangle();
    g.doc["cameras"] = json::array(
        {{{"type", "orthographic"},
          {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}},
         {{"type", "perspective"},
          {"perspective", {{"yfov", 0.6}, {"aspectRatio", 1.5}, {"znear", 0.2}, {"zfar", 50}}}},
         {{"type", "perspective"}, {"perspective", {{"yfov", 0.9}, {"znear", 0.3}}}}});
    const int ortho = g.node({{"camera", 0}});
    const int cam = g.node({{"camera", 1}, {"translation", {0, 0, 5}}, {"scale", {3, 3, 3}}});
    const int later = g.node({{"camera", 2}});
    g.doc["scenes"][0]["nodes"] = {0, cam, ortho, later};
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_TRUE(s.has_camera);
    EXPECT_FLOAT_EQ(s.camera.yfov, 0.6f);
    EXPECT_FLOAT_EQ(s.camera.aspect, 1.5f);
    EXPECT_FLOAT_EQ(s.camera.znear, 0.2f);
    EXPECT_FLOAT_EQ(s.camera.zfar, 50.0f);
    expect_near(s.camera.position, glm::vec3(0, 0, 5));
    const glm::mat4 expected = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -5));
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(s.camera.view[c][r], expected[c][r], 1e-5f);
    }
    // Every camera, perspective and orthographic, in depth-first order, for --camera N.
    ASSERT_EQ(s.cameras.size(), 3u);
    EXPECT_FALSE(s.camera.orthographic);
    EXPECT_FLOAT_EQ(s.cameras[0].camera.yfov, 0.6f);
    const Camera& o = s.cameras[1].camera;
    EXPECT_TRUE(o.orthographic);
    EXPECT_EQ(o.xmag, 1.0f);
    EXPECT_EQ(o.ymag, 1.0f);
    EXPECT_FLOAT_EQ(o.znear, 0.1f);
    EXPECT_FLOAT_EQ(o.zfar, 10.0f);
    EXPECT_NE(s.cameras[1].name.find("camera 0"), std::string::npos) << s.cameras[1].name;
    EXPECT_FLOAT_EQ(s.cameras[2].camera.yfov, 0.9f);
    EXPECT_NE(s.cameras[2].name.find("camera 2"), std::string::npos) << s.cameras[2].name;
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];

    // Absent aspectRatio and zfar read as 0.
    g.doc["scenes"][0]["nodes"] = {0, later};
    const Scene s2 = load_text(dir, g.gltf(), "s2.gltf");
    ASSERT_TRUE(s2.has_camera);
    EXPECT_EQ(s2.camera.aspect, 0.0f);
    EXPECT_EQ(s2.camera.zfar, 0.0f);
    EXPECT_FLOAT_EQ(s2.camera.yfov, 0.9f);
}

TEST(SceneLoader, OrthographicCameraIsReadAndItsBadValuesAreErrors) {
    Gltf g = one_triangle();
    g.doc["cameras"] = json::array(
        {{{"type", "orthographic"}, {"orthographic", {{"xmag", 3}, {"ymag", 2}, {"znear", 0}, {"zfar", 100}}}}});
    g.doc["scenes"][0]["nodes"] = {0, g.node({{"camera", 0}, {"translation", {0, 0, 5}}})};
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_TRUE(s.has_camera);
    EXPECT_TRUE(s.camera.orthographic);
    EXPECT_EQ(s.camera.xmag, 3.0f);
    EXPECT_EQ(s.camera.ymag, 2.0f);
    EXPECT_EQ(s.camera.znear, 0.0f);  // allowed for orthographic cameras, unlike perspective ones
    EXPECT_EQ(s.camera.zfar, 100.0f);
    expect_near(to_viewer(s.camera), glm::vec3(0, 0, 1));
    // Each bad value is an error naming it.
    const std::pair<json, std::string> bad[] = {
        {{{"xmag", 3}, {"ymag", 0}, {"znear", 0}, {"zfar", 100}}, "xmag and ymag must be greater than 0"},
        {{{"xmag", -1}, {"ymag", 2}, {"znear", 0}, {"zfar", 100}}, "xmag and ymag must be greater than 0"},
        {{{"xmag", 3}, {"ymag", 2}, {"znear", -1}, {"zfar", 100}}, "znear must not be negative"},
        {{{"xmag", 3}, {"ymag", 2}, {"znear", 5}, {"zfar", 5}}, "zfar must be greater than znear"}};
    for (const auto& [values, message] : bad) {
        g.doc["cameras"][0]["orthographic"] = values;
        expect_error_text(g.gltf(), message);
    }
}

// True when every corner of the box projects inside the camera's view at `aspect`.
void expect_frames(const Camera& cam, glm::vec3 lo, glm::vec3 hi, float aspect) {
    const glm::mat4 proj = glm::perspective(cam.yfov, aspect, cam.znear, 1e6f);
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
        const glm::vec4 eye = cam.view * glm::vec4(corner, 1.0f);
        EXPECT_LT(eye.z, -cam.znear) << "corner " << i << " in front of the near plane";
        const glm::vec4 clip = proj * eye;
        EXPECT_LE(std::fabs(clip.x / clip.w), 1.0f) << "corner " << i;
        EXPECT_LE(std::fabs(clip.y / clip.w), 1.0f) << "corner " << i;
    }
}

TEST(SceneLoader, DefaultCameraFramesTheBounds) {
    Gltf g;
    const int mesh = g.triangle_mesh({{-3, 0, -1}, {4, 0, -1}, {0, 2, 5}});
    g.scene({g.node({{"mesh", mesh}})});
    TempDir dir;
    const Scene s = load_text(dir, g.gltf());
    ASSERT_FALSE(s.has_camera);
    EXPECT_EQ(s.camera.aspect, 0.0f);
    EXPECT_GT(s.camera.znear, 0.0f);
    EXPECT_EQ(s.camera.zfar, 0.0f);
    expect_frames(s.camera, s.bounds_min, s.bounds_max, 1.0f);
    expect_frames(s.camera, s.bounds_min, s.bounds_max, 16.0f / 9.0f);
    // The eye is in front (+z) and above the centre.
    const glm::vec3 centre = 0.5f * (s.bounds_min + s.bounds_max);
    EXPECT_GT(s.camera.position.z, centre.z);
    EXPECT_GT(s.camera.position.y, centre.y);
}

TEST(FrameBounds, FitsTallAndWideImagesAndDegenerateBoxes) {
    const glm::vec3 lo(-10, -1, -1), hi(10, 1, 1);
    for (float aspect : {0.25f, 1.0f, 3.0f}) {
        const Camera cam = frame_bounds(lo, hi, aspect);
        EXPECT_EQ(cam.aspect, aspect);
        expect_frames(cam, lo, hi, aspect);
    }
    const Camera point = frame_bounds(glm::vec3(2, 3, 4), glm::vec3(2, 3, 4), 0.0f);
    EXPECT_GT(point.znear, 0.0f);
    EXPECT_GT(glm::length(point.position - glm::vec3(2, 3, 4)), 0.0f);
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) EXPECT_TRUE(std::isfinite(point.view[c][r]));
    }
    const glm::vec4 centre = point.view * glm::vec4(2, 3, 4, 1);
    EXPECT_NEAR(centre.x, 0.0f, 1e-5f);
    EXPECT_NEAR(centre.y, 0.0f, 1e-5f);
    EXPECT_LT(centre.z, 0.0f);
}

TEST(SceneLoader, DefaultSceneLoads) {
    const Scene s = load_scene(fs::path(CLSHADE_SOURCE_DIR) / "scenes" / "default.gltf");
    EXPECT_GE(s.materials.size(), 5u);
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_TRUE(s.has_camera);
    EXPECT_NEAR(s.camera.aspect, 16.0f / 9.0f, 1e-4f);
    expect_near(s.ambient, glm::vec3(0.05f));
    EXPECT_GE(s.meshes.size(), 6u);
    EXPECT_GT(s.triangles.size(), 5u * 2000u);
    const FeatureSet f = features_of(s);
    EXPECT_EQ(f.directional_lights, 1u);
    EXPECT_EQ(f.point_lights, 1u);
    EXPECT_TRUE(f.specular);
    EXPECT_TRUE(f.ambient);
    // The shininess increases from sphere to sphere.
    float previous = 0.0f;
    for (std::size_t i = 1; i < s.materials.size(); ++i) {
        EXPECT_GT(s.materials[i].ns, previous) << s.materials[i].name;
        previous = s.materials[i].ns;
    }
    EXPECT_GE(previous, 500.0f);
    // The sun shines down; the camera sees the spheres' centre in front of it.
    EXPECT_LT(s.lights[0].direction.y, -0.5f);
    const glm::mat4 proj = glm::perspective(s.camera.yfov, s.camera.aspect, s.camera.znear,
                                            s.camera.zfar);
    for (float x : {-2.9f, 2.9f}) {  // the outer spheres' outer edges
        const glm::vec4 c = proj * s.camera.view * glm::vec4(x, 0.5f, 0, 1);
        EXPECT_GT(c.w, 1.0f);
        EXPECT_LT(std::fabs(c.x / c.w), 0.95f) << x;
        EXPECT_LT(std::fabs(c.y / c.w), 0.95f) << x;
    }
    for (const auto& n : s.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-4f);
}

// ---- Malformed input: each gives an InputError naming the file and the problem ---------

TEST(SceneLoaderErrors, MissingFile) {
    TempDir dir;
    expect_error(dir / "nope.gltf", "file not found");
}

TEST(SceneLoaderErrors, UnsupportedExtension) {
    TempDir dir;
    expect_error(dir.write("s.obj", "v 0 0 0"), "unsupported file type");
}

TEST(SceneLoaderErrors, EmptyFile) {
    TempDir dir;
    expect_error(dir.write("s.gltf", ""), "empty");
}

TEST(SceneLoaderErrors, NotJson) {
    expect_error_text("this is not json at all", "not valid JSON");
    expect_error_text("[1, 2, 3]", "not an object");
}

TEST(SceneLoaderErrors, MissingAsset) {
    expect_error_text(R"({"nodes": []})", "asset");
}

TEST(SceneLoaderErrors, DeepNesting) {
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    expect_error_text(R"({"asset": {"version": "2.0"}, "extras": )" + deep + "}", "nested");
}

TEST(SceneLoaderErrors, JsonNumberOverflow) {
    Gltf g = one_triangle();
    std::string text = g.gltf();
    const std::string from = R"("mesh":0)";
    text.replace(text.find(from), from.size(), R"("mesh":0,"translation":[1e999,0,0])");
    expect_error_text(text, "not valid JSON");
}

TEST(SceneLoaderErrors, NoTriangles) {
    Gltf g;
    g.scene({g.node({{"name", "empty"}})});
    expect_error_text(g.gltf(), "no triangles to render");
    // A mesh that is only defined, never placed by a node, draws nothing either.
    Gltf g2;
    g2.triangle_mesh(kTriangle);
    g2.scene({});
    expect_error_text(g2.gltf(), "no triangles to render");
}

TEST(SceneLoaderErrors, AccessorPastBufferEnd) {
    Gltf g = one_triangle();
    g.doc["accessors"][0]["count"] = 4;
    g.doc["meshes"][0]["primitives"][0]["indices"] = g.indices({0, 1, 2});
    expect_error_text(g.gltf(), "runs past the end of bufferView");
    Gltf g2 = one_triangle();
    g2.doc["accessors"][0]["byteOffset"] = 4;
    expect_error_text(g2.gltf(), "accessor 0");
}

TEST(SceneLoaderErrors, BufferViewPastBufferEnd) {
    Gltf g = one_triangle();
    g.doc["bufferViews"][0]["byteLength"] = 400;
    expect_error_text(g.gltf(), "runs past the end of buffer 0");
}

TEST(SceneLoaderErrors, HugeCountsOverflow64Bit) {
    // Beyond what tinygltf's int holds: refused on the raw JSON, before its copy wraps.
    constexpr const char* too_large = "is not a whole number in 0 .. 2147483647";
    Gltf g = one_triangle();
    g.doc["accessors"][0]["count"] = std::numeric_limits<std::uint64_t>::max();
    expect_error_text(g.gltf(), too_large);
    Gltf g2 = one_triangle();
    g2.doc["accessors"][0]["byteOffset"] = std::numeric_limits<std::uint64_t>::max() - 4;
    expect_error_text(g2.gltf(), too_large);
    Gltf g3 = one_triangle();
    g3.doc["bufferViews"][0]["byteOffset"] = std::numeric_limits<std::uint64_t>::max() - 4;
    expect_error_text(g3.gltf(), too_large);
    // The largest values tinygltf holds still overflow the buffers: the range checks see them.
    constexpr std::uint64_t largest = 2147483647;
    Gltf g4 = one_triangle();
    g4.doc["accessors"][0]["count"] = largest;
    expect_error_text(g4.gltf(), "runs past the end");
    Gltf g5 = one_triangle();
    g5.doc["accessors"][0]["byteOffset"] = largest - 4;
    expect_error_text(g5.gltf(), "runs past the end");
    Gltf g6 = one_triangle();
    g6.doc["bufferViews"][0]["byteOffset"] = largest - 4;
    expect_error_text(g6.gltf(), "runs past the end of buffer");
    Gltf g7 = one_triangle();
    g7.doc["accessors"][0].erase("bufferView");
    g7.doc["accessors"][0]["count"] = largest;
    expect_error_text(g7.gltf(), "exceeds the limit");
}

// Fields tinygltf would have read wrongly, each refused with the field's path in the file.
TEST(SceneLoaderErrors, IntegersThatTinygltfWouldMisreadAreRefused) {
    struct Case {
        const char* name;
        void (*edit)(nlohmann::json&);
        const char* message;
    };
    const Case cases[] = {
        {"2^32 as an index", [](nlohmann::json& d) { d["nodes"][0]["mesh"] = 4294967296ull; }, "nodes[0].mesh: 4294967296"},
        {"2^31 as an index", [](nlohmann::json& d) { d["nodes"][0]["mesh"] = 2147483648ull; }, "nodes[0].mesh: 2147483648"},
        {"negative index", [](nlohmann::json& d) { d["nodes"][0]["mesh"] = -1; }, "nodes[0].mesh: -1"},
        {"fractional index", [](nlohmann::json& d) { d["nodes"][0]["mesh"] = 0.5; }, "nodes[0].mesh: 0.5"},
        {"fractional count", [](nlohmann::json& d) { d["accessors"][0]["count"] = 2.5; }, "accessors[0].count: 2.5"},
        {"2^64 byte offset", [](nlohmann::json& d) { d["bufferViews"][0]["byteOffset"] = 1.8446744073709552e19; },
         "bufferViews[0].byteOffset"},
        {"negative child", [](nlohmann::json& d) { d["nodes"][0]["children"] = {-1}; }, "nodes[0].children[0]: -1"},
        {"fractional attribute", [](nlohmann::json& d) { d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 0.25; },
         "attributes.POSITION: 0.25"},
        {"negative scene", [](nlohmann::json& d) { d["scene"] = -3; }, "scene: -3"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        Gltf g = one_triangle();
        c.edit(g.doc);
        expect_error_text(g.gltf(), c.message);
        expect_error_text(g.gltf(), "is not a whole number in 0 .. 2147483647");
    }
    // Application data may hold anything.
    Gltf ok = one_triangle();
    ok.doc["nodes"][0]["extras"] = {{"mesh", -1}, {"count", 0.5}};
    {
        TempDir dir;
        EXPECT_NO_THROW(load_text(dir, ok.gltf()));
    }
}

// A camera placed where its view matrix overflows float: the message names the camera, its
// node and the cause (it was "camera view matrix is not finite", from the rasteriser).
TEST(SceneLoaderErrors, CameraBeyondSinglePrecisionIsNamed) {
    Gltf g = one_triangle();
    g.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}}});
    g.doc["nodes"].push_back({{"name", "far away"}, {"camera", 0},
                              {"translation", {3.0e38, 3.0e38, 3.0e38}},
                              {"rotation", {0.3826834, 0.0, 0.0, 0.9238795}}});
    g.doc["scenes"][0]["nodes"].push_back(int(g.doc["nodes"].size()) - 1);
    expect_error_text(g.gltf(), "camera 0 (on node 1 'far away'): its view matrix overflows single precision");
}

TEST(SceneLoaderErrors, VersionsOtherThan2AreRefused) {
    for (const char* version : {"3.0", "1.0", "2", "two", "2.x", "20.0"}) {
        SCOPED_TRACE(version);
        Gltf g = one_triangle();
        g.doc["asset"]["version"] = version;
        expect_error_text(g.gltf(), "asset.version");
    }
    Gltf minimum = one_triangle();
    minimum.doc["asset"]["minVersion"] = "2.1";
    expect_error_text(minimum.gltf(), "asset.minVersion '2.1'");
    Gltf missing = one_triangle();
    missing.doc.erase("asset");
    expect_error_text(missing.gltf(), "asset is missing");
    Gltf newer_minor = one_triangle();  // 2.x files are readable by 2.0 loaders (glTF spec 3.1)
    newer_minor.doc["asset"]["version"] = "2.1";
    {
        TempDir dir;
        EXPECT_NO_THROW(load_text(dir, newer_minor.gltf()));
    }
}

TEST(SceneLoaderErrors, UnimplementedRequiredExtensionsAreRefused) {
    Gltf g = one_triangle();
    g.doc["extensionsUsed"] = {"EXT_made_up"};
    g.doc["extensionsRequired"] = {"EXT_made_up"};
    expect_error_text(g.gltf(), "requires extension EXT_made_up");
    Gltf draco = one_triangle();
    draco.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    draco.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    expect_error_text(draco.gltf(), "KHR_draco_mesh_compression (compressed meshes) is not supported");
    Gltf lights = one_triangle();  // one it implements
    lights.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    lights.doc["extensionsRequired"] = {"KHR_lights_punctual"};
    {
        TempDir dir;
        EXPECT_NO_THROW(load_text(dir, lights.gltf()));
    }
    Gltf used_only = one_triangle();  // used but not required: ignored, as the spec allows
    used_only.doc["extensionsUsed"] = {"EXT_made_up"};
    {
        TempDir dir;
        EXPECT_NO_THROW(load_text(dir, used_only.gltf()));
    }
}

TEST(SceneLoaderErrors, StrideSmallerThanElement) {
    Gltf g = one_triangle();
    g.doc["bufferViews"][0]["byteStride"] = 8;
    expect_error_text(g.gltf(), "byteStride 8 is smaller than the element size 12");
}

TEST(SceneLoaderErrors, IndexOutOfRange) {
    Gltf g;
    const int mesh = g.triangle_mesh(kTriangle, {0, 1, 7}, -1, "bad");
    g.scene({g.node({{"mesh", mesh}})});
    expect_error_text(g.gltf(), "index 7 out of range (3 vertices)");
}

TEST(SceneLoaderErrors, TriangleListNotMultipleOfThree) {
    Gltf g;
    const int mesh = g.triangle_mesh(kTriangle, {0, 1, 2, 0});
    g.scene({g.node({{"mesh", mesh}})});
    expect_error_text(g.gltf(), "not a multiple of 3");
}

TEST(SceneLoaderErrors, BadIndices) {
    {
        Gltf g = one_triangle();
        g.doc["scenes"][0]["nodes"] = {5};
        expect_error_text(g.gltf(), "scene 0: node index 5 out of range");
    }
    {
        Gltf g = one_triangle();
        g.doc["nodes"][0]["mesh"] = 3;
        expect_error_text(g.gltf(), "node 0: mesh index 3 out of range");
    }
    {
        Gltf g = one_triangle();
        g.doc["meshes"][0]["primitives"][0]["material"] = 2;
        expect_error_text(g.gltf(), "material index 2 out of range");
    }
    {
        Gltf g = one_triangle();
        g.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9;
        expect_error_text(g.gltf(), "accessor index 9 out of range");
    }
    {
        Gltf g = one_triangle();
        g.doc["nodes"][0]["children"] = {4};
        expect_error_text(g.gltf(), "child index 4 out of range");
    }
    {
        Gltf g = one_triangle();
        g.doc["nodes"][0]["camera"] = 0;
        expect_error_text(g.gltf(), "camera index 0 out of range");
    }
    {
        Gltf g = one_triangle({{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
        expect_error_text(g.gltf(), "light index out of range");
    }
    {
        Gltf g = one_triangle();
        g.doc["accessors"][0]["bufferView"] = 6;
        expect_error_text(g.gltf(), "accessor 0: bufferView index 6 out of range");
    }
    {
        Gltf g = one_triangle();
        g.doc["bufferViews"][0]["buffer"] = 1;
        expect_error_text(g.gltf(), "buffer index 1 out of range");
    }
    {
        Gltf g = one_triangle();
        g.doc["scene"] = 2;
        expect_error_text(g.gltf(), "default scene index 2 out of range");
    }
    {
        Gltf g = one_triangle();
        g.doc["materials"] =
            json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 3}}}}}}});
        expect_error_text(g.gltf(), "texture index 3 out of range");
    }
}

TEST(SceneLoaderErrors, NodeCycle) {
    Gltf g = one_triangle();
    g.node({{"children", {2}}});
    g.node({{"children", {1}}});
    expect_error_text(g.gltf(), "node cycle");
    Gltf g2 = one_triangle();
    g2.doc["nodes"][0]["children"] = {0};
    expect_error_text(g2.gltf(), "node cycle");
}

TEST(SceneLoaderErrors, NodeWithTwoParents) {
    Gltf g = one_triangle();
    g.node({{"children", {0}}});
    g.node({{"children", {0}}});
    expect_error_text(g.gltf(), "node 0 has two parents");
}

TEST(SceneLoaderErrors, SceneListsChildNode) {
    Gltf g = one_triangle();
    const int parent = g.node({{"children", {0}}});
    g.doc["scenes"][0]["nodes"] = {parent, 0};
    expect_error_text(g.gltf(), "which is a child of node");
}

// A one-triangle scene whose position bytes hold `value` in vertex 1.
std::string triangle_with_position(float value) {
    Gltf g = one_triangle();
    std::memcpy(g.bin.data() + 12, &value, sizeof value);
    return g.gltf();
}

TEST(SceneLoaderErrors, NonFinitePositions) {
    expect_error_text(triangle_with_position(std::numeric_limits<float>::quiet_NaN()),
                      "POSITION element 1 is not finite");
    expect_error_text(triangle_with_position(std::numeric_limits<float>::infinity()),
                      "POSITION element 1 is not finite");
    // Finite in the file, but not after the transform (overflows float).
    Gltf g = one_triangle({{"scale", {1e30, 1e30, 1e30}}});
    g.node({{"children", {0}}, {"scale", {1e30, 1e30, 1e30}}});
    g.doc["scenes"][0]["nodes"] = {1};
    expect_error_text(g.gltf(), "not finite");
}

TEST(SceneLoaderErrors, NonFiniteNormals) {
    Gltf g;
    const int pos = g.vec3(kTriangle);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const int nrm = g.vec3({{0, 0, 1}, {0, nan, 1}, {0, 0, 1}});
    g.scene({g.node({{"mesh", g.mesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}})}})});
    expect_error_text(g.gltf(), "NORMAL element 1 is not finite");
}

TEST(SceneLoaderErrors, NonFiniteTransforms) {
    // JSON cannot spell NaN; a double beyond float range is how non-finite values arrive.
    expect_error_text(
        one_triangle({{"matrix", {1e300, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}}).gltf(),
        "node 0 matrix is not finite");
    expect_error_text(one_triangle({{"translation", {0, -1e39, 0}}}).gltf(),
                      "node 0 translation is not finite");
    expect_error_text(one_triangle({{"rotation", {0, 0, 0, 0}}}).gltf(), "zero quaternion");
    expect_error_text(one_triangle({{"scale", {1, 1}}}).gltf(), "scale must have 3 numbers");
    expect_error_text(
        one_triangle({{"matrix", {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}}).gltf(),
        "not affine");
}

TEST(SceneLoaderErrors, BadLights) {
    auto with_light = [](json light) {
        Gltf g = one_triangle({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
        g.light(std::move(light));
        return g.gltf();
    };
    expect_error_text(with_light({{"type", "point"}, {"intensity", 1e300}}),
                      "light 0 intensity is not finite");
    expect_error_text(with_light({{"type", "point"}, {"intensity", -1}}),
                      "intensity must not be negative");
    expect_error_text(with_light({{"type", "point"}, {"color", {1, 1e300, 1}}}),
                      "color is not finite");
    expect_error_text(with_light({{"type", "point"}, {"range", 0}}),
                      "range must be greater than 0");
    expect_error_text(with_light({{"type", "area"}}), "unknown type 'area'");
    expect_error_text(with_light({{"type", "spot"},
                                  {"spot", {{"innerConeAngle", 0.5}, {"outerConeAngle", 0.5}}}}),
                      "cone angles");
    expect_error_text(with_light({{"type", "spot"}, {"spot", {{"outerConeAngle", 2.0}}}}),
                      "cone angles");
}

TEST(SceneLoaderErrors, BadCamera) {
    Gltf g = one_triangle({{"camera", 0}});
    g.doc["cameras"] =
        json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 4.0}, {"znear", 0.1}}}}});
    expect_error_text(g.gltf(), "yfov must be in (0, pi)");
    g.doc["cameras"][0]["perspective"] = {{"yfov", 0.5}, {"znear", 1.0}, {"zfar", 0.5}};
    expect_error_text(g.gltf(), "zfar must be greater than znear");
}

TEST(SceneLoaderErrors, BadMaterialValues) {
    auto with_material = [](json material) {
        Gltf g;
        g.doc["materials"] = json::array({std::move(material)});
        g.scene({g.node({{"mesh", g.triangle_mesh(kTriangle, {}, 0)}})});
        return g.gltf();
    };
    expect_error_text(with_material({{"extras", {{"ks", -0.5}}}}),
                      "extras.ks must not be negative");
    expect_error_text(with_material({{"extras", {{"kd", {1, 2}}}}}),
                      "extras.kd must be a number or");
    expect_error_text(with_material({{"extras", {{"ns", 1e300}}}}), "extras.ns is not finite");
    expect_error_text(with_material({{"emissiveFactor", {1, -1, 0}}}),
                      "emissiveFactor must not be negative");
    expect_error_text(
        with_material({{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1e300, 1}}}}}),
        "baseColorFactor is not finite");
}

TEST(SceneLoaderErrors, WrongComponentTypes) {
    {
        Gltf g;
        const int pos = g.accessor({{"bufferView", g.view(std::vector<std::uint16_t>(9, 0))},
                                    {"componentType", kUShort},
                                    {"count", 3},
                                    {"type", "VEC3"}});
        g.scene({g.node({{"mesh", g.mesh({{"attributes", {{"POSITION", pos}}}})}})});
        expect_error_text(g.gltf(), "attribute POSITION must be float VEC3");
    }
    {
        Gltf g = one_triangle();
        g.doc["accessors"][0]["type"] = "VEC2";
        expect_error_text(g.gltf(), "attribute POSITION must be float VEC3");
    }
    {
        Gltf g = one_triangle();
        const int idx = g.accessor({{"bufferView", g.view(std::vector<float>{0, 1, 2})},
                                    {"componentType", kFloat},
                                    {"count", 3},
                                    {"type", "SCALAR"}});
        g.doc["meshes"][0]["primitives"][0]["indices"] = idx;
        expect_error_text(g.gltf(), "indices must be SCALAR unsigned");
    }
    {
        Gltf g = one_triangle();
        const int uv = g.accessor({{"bufferView", g.view(std::vector<std::uint8_t>(8, 0))},
                                   {"componentType", kUByte},
                                   {"count", 3},
                                   {"type", "VEC2"}});
        g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = uv;
        expect_error_text(g.gltf(), "TEXCOORD_0 must be VEC2");  // not normalized
    }
    {
        Gltf g = one_triangle();
        g.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = g.vec3({{0, 0, 1}});
        expect_error_text(g.gltf(), "attribute NORMAL has 1 elements but POSITION has 3");
    }
    {
        Gltf g = one_triangle();
        g.doc["meshes"][0]["primitives"][0]["attributes"].erase("POSITION");
        g.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 0;
        expect_error_text(g.gltf(), "no POSITION attribute");
    }
}

// A file of points or lines alone has nothing to draw: the error says what it has.
TEST(SceneLoaderErrors, PointsAndLinesAloneAreNoTriangles) {
    const std::pair<int, const char*> modes[] = {
        {0, "points"}, {1, "lines"}, {2, "line loops"}, {3, "line strips"}};
    for (const auto& [mode, name] : modes) {
        Gltf g;
        const int mesh =
            g.mesh({{"attributes", {{"POSITION", g.vec3(kTriangle)}}}, {"mode", mode}}, "wire");
        g.scene({g.node({{"mesh", mesh}})});
        expect_error_text(g.gltf(), std::string("no triangles to render: the file has 1 primitive of ") +
                                        name + ", which clshade does not draw");
    }
    Gltf g = one_triangle();
    g.doc["meshes"][0]["primitives"][0]["mode"] = 9;
    expect_error_text(g.gltf(), "invalid primitive mode 9");
}

TEST(SceneLoaderErrors, UrisMustStayInsideTheFolder) {
    TempDir dir;
    Gltf g = one_triangle();
    dir.write("secret.bin", g.bin);
    auto scene_with_uri = [&](const std::string& uri) {
        json d = g.doc;
        d["buffers"] = json::array({{{"byteLength", g.bin.size()}, {"uri", uri}}});
        return dir.write("sub/s.gltf", d.dump());
    };
    expect_error(scene_with_uri("../secret.bin"), "contains '..'");
    expect_error(scene_with_uri("%2E%2E/secret.bin"), "contains '..'");
    expect_error(scene_with_uri("a/../../secret.bin"), "contains '..'");
    expect_error(scene_with_uri((dir / "secret.bin").string()), "absolute path");
    expect_error(scene_with_uri("file:///etc/hostname"), "only data: URIs and relative paths");
    // A symbolic link inside the folder that points outside is refused too.
    fs::create_symlink(dir / "secret.bin", dir / "sub" / "link.bin");
    expect_error(scene_with_uri("link.bin"), "'link.bin' is outside the scene's folder");
    // Images are checked the same way, though never decoded.
    json d = g.doc;
    d["buffers"] =
        json::array({{{"byteLength", g.bin.size()},
                      {"uri", "data:application/octet-stream;base64," + base64(g.bin)}}});
    d["images"] = json::array({{{"uri", "../secret.png"}}});
    expect_error(dir.write("sub/img.gltf", d.dump()), "image 0 URI '../secret.png' contains '..'");
}

TEST(SceneLoaderErrors, MissingExternalBuffer) {
    Gltf g = one_triangle();
    json d = g.doc;
    d["buffers"] = json::array({{{"byteLength", g.bin.size()}, {"uri", "absent.bin"}}});
    expect_error_text(d.dump(), "absent.bin");
}

TEST(SceneLoaderErrors, BufferLengthMismatch) {
    Gltf g = one_triangle();
    std::string text = g.gltf();
    json d = json::parse(text);
    d["buffers"][0]["byteLength"] = g.bin.size() + 100;
    expect_error_text(d.dump(), "Failed to decode 'uri'");
    // The message quotes the data: URI only in part.
    Gltf big = one_triangle();
    big.bin.append(30000, '\0');
    json d2 = json::parse(big.gltf());
    d2["buffers"][0]["byteLength"] = big.bin.size() + 1;
    TempDir dir;
    const fs::path file = dir.write("big.gltf", d2.dump());
    try {
        load_scene(file);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_LT(std::string(e.what()).size(), 400u) << e.what();
    }
}

// Random byte corruption of valid files: every outcome is a Scene or an InputError (run
// under AddressSanitizer to catch out-of-bounds reads that happen not to crash).
TEST(SceneLoaderErrors, CorruptedFilesNeverCrash) {
    Gltf g;
    const int pos = g.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
    const int nrm = g.vec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
    const int mesh = g.mesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}},
                             {"indices", g.indices({0, 1, 2, 2, 1, 3}, kUShort)}});
    g.scene({g.node({{"mesh", mesh}, {"translation", {0, 0, 1}}})});
    const std::string originals[] = {g.glb(), g.gltf()};
    const char* names[] = {"c.glb", "c.gltf"};
    std::uint32_t state = 12345;
    auto next = [&state] {
        state = state * 1664525u + 1013904223u;
        return state >> 8;
    };
    TempDir dir;
    int loaded = 0, rejected = 0;
    for (int k = 0; k < 2; ++k) {
        for (int trial = 0; trial < 200; ++trial) {
            std::string bytes = originals[k];
            const int flips = 1 + static_cast<int>(next() % 4);
            for (int f = 0; f < flips; ++f) {
                bytes[next() % bytes.size()] = static_cast<char>(next() & 0xff);
            }
            if (next() % 8 == 0) bytes.resize(next() % bytes.size());
            const fs::path file = dir.write(names[k], bytes);
            try {
                const Scene s = load_scene(file);
                ++loaded;
                EXPECT_FALSE(s.triangles.empty());
                for (const glm::uvec3& t : s.triangles) {
                    ASSERT_LT(std::max({t.x, t.y, t.z}), s.positions.size());
                }
            } catch (const InputError& e) {
                ++rejected;
                EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": ", 0), 0u) << e.what();
            }
        }
    }
    EXPECT_GT(rejected, 0);
    EXPECT_EQ(loaded + rejected, 400);
}

TEST(SceneLoaderErrors, TruncatedGlb) {
    const std::string glb = one_triangle().glb();
    TempDir dir;
    expect_error(dir.write("cut.glb", glb.substr(0, glb.size() - 10)), "truncated .glb");
    expect_error(dir.write("tiny.glb", glb.substr(0, 7)), "truncated .glb");
    expect_error(dir.write("header.glb", glb.substr(0, 24)), "truncated .glb");
    std::string bad_magic = glb;
    bad_magic[0] = 'x';
    expect_error(dir.write("magic.glb", bad_magic), "bad magic");
    expect_error(dir.write("glb-as.gltf", glb), "binary glTF");
    // The JSON chunk claims more bytes than the container holds.
    std::string long_json = glb;
    long_json[12] = '\xff';
    long_json[13] = '\xff';
    expect_error(dir.write("json.glb", long_json), "truncated .glb: JSON chunk");
    // The BIN chunk claims 4 bytes more than the container holds: tinygltf alone checks its
    // length without the chunk's 8-byte header and reads a buffer that long past the end of
    // the file (the fuzzer found it).
    const auto put_u32 = [](std::string& s, std::size_t at, std::uint32_t v) {
        for (int i = 0; i < 4; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
    };
    const auto get_u32 = [](const std::string& s, std::size_t at) {
        std::uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v |= std::uint32_t(static_cast<unsigned char>(s[at + i])) << (8 * i);
        return v;
    };
    const std::size_t bin_start = 20 + get_u32(glb, 12);
    std::string long_bin = glb;
    put_u32(long_bin, bin_start, get_u32(glb, bin_start) + 4);
    expect_error(dir.write("bin.glb", long_bin), "truncated .glb: BIN chunk of");
    // A container that ends 4 bytes into the BIN chunk's header.
    std::string cut_header = glb.substr(0, bin_start + 4);
    put_u32(cut_header, 8, static_cast<std::uint32_t>(cut_header.size()));
    expect_error(dir.write("bin-header.glb", cut_header), "no room for the BIN chunk's header");
}

TEST(SceneLoaderErrors, SparseIndexOutOfRange) {
    Gltf g = one_triangle();
    const int idx = g.view(std::vector<std::uint8_t>{5, 0, 0, 0});
    const int val = g.view(std::vector<float>{0, 0, 0});
    g.doc["accessors"][0]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", idx}, {"componentType", kUByte}}},
        {"values", {{"bufferView", val}}}};
    expect_error_text(g.gltf(), "sparse index 5 out of range");
    g.doc["accessors"][0]["sparse"]["count"] = 4;
    expect_error_text(g.gltf(), "sparse count 4 must be in 1..3");
}

}  // namespace
}  // namespace clshade
