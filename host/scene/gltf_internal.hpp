// Internal interface between the files of the glTF loader (host/scene/*.cpp). Nothing
// outside host/scene includes this: the rest of clshade sees only scene.hpp.
#pragma once

#include <tiny_gltf.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace clshade::gltf {

// Limits that keep a hostile file from making us allocate without bound. Real scenes are
// far below them; the file itself is bounded by what tinygltf can address (32-bit sizes).
inline constexpr std::uint64_t kMaxFileBytes = 0x7fffffffull;       // 2 GiB - 1
inline constexpr std::uint64_t kMaxVertices = 1ull << 27;           // 134 M, whole scene
inline constexpr std::uint64_t kMaxTriangles = 1ull << 27;          // 134 M, whole scene
inline constexpr std::uint64_t kMaxZeroAccessorCount = 1ull << 20;  // accessor w/o bufferView
// Vertices EXT_mesh_gpu_instancing's instances may copy, over the whole scene. The loader draws
// each instance as a copy of its mesh, so a file of a few kilobytes could otherwise ask for
// kMaxVertices (about 10 GB of vertex arrays); 16 M copied vertices are about 1.2 GB.
inline constexpr std::uint64_t kMaxInstancedVertices = 1ull << 24;
inline constexpr std::size_t kMaxJsonDepth = 128;                   // nesting of [ and {

// Names the file in every message: "<file>: <problem>".
struct Context {
    std::string file;
    [[noreturn]] void fail(const std::string& problem) const;
};

// The parsed file: tinygltf's model plus the raw JSON, which keeps things tinygltf drops
// (whether an optional property was present at all, e.g. a light's `range`).
struct LoadedFile {
    tinygltf::Model model;
    nlohmann::json json;
};

// gltf_read.cpp: reads .gltf/.glb with external files confined to the scene's folder.
LoadedFile read_gltf(const std::filesystem::path& path, const Context& ctx);
// The same for a file's bytes; external files are looked up in `folder` (absolute).
LoadedFile read_gltf_bytes(const std::vector<unsigned char>& bytes, bool binary, const std::filesystem::path& folder,
                           const Context& ctx);

// gltf_json_checks.cpp: on the raw JSON, before tinygltf copies it: asset.version 2.x,
// every extensionsRequired entry implemented, integer properties whole and in 0 .. 2^31 - 1.
void check_raw_json(const nlohmann::json& root, const Context& ctx);
// extensionsUsed entries clshade does not implement (optional ones: a required one was refused).
std::vector<std::string> unsupported_optional_extensions(const nlohmann::json& root);

// gltf_validate.cpp: every structural check tinygltf does not do (indices in range,
// buffers big enough, node graph a forest, finite numbers, known primitive modes, skins).
void validate_model(const LoadedFile& file, const Context& ctx);

// "points", "lines", "line loops" or "line strips" for a primitive mode clshade does not draw
// (the loader leaves such primitives out with a warning); nullptr for the triangle modes.
const char* mode_name(int mode);

// Bytes per element of an accessor, including the column padding glTF requires for
// small-component matrices; 0 for an unknown component type or type.
std::uint64_t accessor_element_size(int component_type, int type);

// gltf_accessors.cpp: typed reads of validated accessors (byteStride, byteOffset, sparse
// substitution and bufferView-less accessors handled). `what` names the data in messages.
std::vector<glm::dvec3> read_float_vec3(const tinygltf::Model& model, int accessor,
                                        const Context& ctx, const std::string& what);
// A MAT4 accessor's matrices, 16 column-major numbers each, every one finite.
std::vector<double> read_float_matrices(const tinygltf::Model& model, int accessor, const Context& ctx,
                                        const std::string& what);
std::vector<glm::dvec4> read_float_vec4(const tinygltf::Model& model, int accessor, const Context& ctx,
                                        const std::string& what);
// COLOR_n (float or normalized unsigned byte/short, VEC3 or VEC4): linear RGBA, alpha 1 for
// VEC3; a negative component is an error (it would make a negative reflectance).
std::vector<glm::vec4> read_colours(const tinygltf::Model& model, int accessor, const Context& ctx,
                                    const std::string& what);
std::vector<glm::vec2> read_texcoords(const tinygltf::Model& model, int accessor,
                                      const Context& ctx, const std::string& what);
std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int accessor,
                                        const Context& ctx, const std::string& what);

// primitives.cpp: index lists of any triangle mode to triangle lists, and normals.
std::vector<glm::uvec3> triangulate(int mode, const std::vector<std::uint32_t>& indices,
                                    const Context& ctx, const std::string& what);
// Area-weighted smooth normals of `triangles` (indices into `positions`), unit length.
std::vector<glm::vec3> generate_normals(const std::vector<glm::vec3>& positions,
                                        const std::vector<glm::uvec3>& triangles);

// materials.cpp: PBR metallic-roughness to Phong coefficients (mapping documented there).
// What the material's alphaMode leaves unsaid goes to `warnings` (BLEND taken as MASK at
// 0.5; a texture's alpha not sampled).
Material convert_material(const tinygltf::Model& model, int index, const Context& ctx,
                          std::vector<std::string>& warnings);

// material_textures.cpp: decodes the images of the materials' base colour,
// metallic-roughness, emissive and occlusion textures into scene.textures and turns each Material texture
// index into an index there (-1, with a warning in scene.warnings, where the texture cannot be used).
void load_material_textures(const tinygltf::Model& model, Scene& scene);
Material default_material();

// lights.cpp: KHR_lights_punctual light `index` placed by the node's world matrix.
Light convert_light(const LoadedFile& file, int index, const glm::dmat4& world,
                    const std::string& node_name, const Context& ctx);
// Index of the light a node carries, or -1.
int node_light_index(const tinygltf::Node& node);

// Whether the file lists extension `name` in extensionsUsed.
inline bool extension_used(const tinygltf::Model& model, const std::string& name) {
    return std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), name) !=
           model.extensionsUsed.end();
}

// instancing.cpp: the node's EXT_mesh_gpu_instancing instances as matrices (translation x
// rotation x scale, each to follow the node's world matrix); empty without the extension.
// `quantized`: KHR_mesh_quantization is used (it widens the translation and scale types).
std::vector<glm::dmat4> instance_matrices(const tinygltf::Model& model, const tinygltf::Node& node,
                                          bool quantized, const Context& ctx, const std::string& what);

// variants.cpp: KHR_materials_variants' variant names, in the file's order (none without the
// extension); and the glTF material primitive `prim` draws in variant `variant` (its mapping's,
// else its default `material`; -1 for the default materials), of `variant_count` in the file.
std::vector<std::string> material_variants(const tinygltf::Model& model, const Context& ctx);
int variant_material(const tinygltf::Model& model, const tinygltf::Primitive& prim, int variant,
                     std::size_t variant_count, const Context& ctx, const std::string& what);

// camera.cpp: a glTF perspective camera placed by the node's world matrix.
Camera convert_camera(const tinygltf::Camera& camera, const glm::dmat4& world, const Context& ctx,
                      const std::string& what);

// Reads a number or a 3-array from an extras-style value; false when absent. Throws (via
// ctx) when present but malformed, non-finite or negative.
bool read_extras_vec3(const tinygltf::Value& extras, const std::string& key, glm::vec3& out,
                      const Context& ctx, const std::string& what);
bool read_extras_number(const tinygltf::Value& extras, const std::string& key, float& out,
                        const Context& ctx, const std::string& what);

// Converts a double to float, failing when the result is not finite (NaN, inf, or a value
// that overflows float).
float to_finite_float(double v, const Context& ctx, const std::string& what);

}  // namespace clshade::gltf
