// load_scene(): glTF file -> world-space Scene. Reading and validation live in
// gltf_read.cpp and gltf_validate.cpp; this file walks the node forest of the chosen scene
// and flattens every mesh primitive into the Scene's shared arrays.
//
// Conventions:
//  - The scene drawn is `scene` (defaultScene) if given, else scenes[0], else every root
//    node (a node nobody lists as a child).
//  - Ambient light comes from that glTF scene's `extras.ambient` (a number or a 3-array);
//    absent means 0.
//  - The camera is the first camera met in a depth-first walk (roots in scene order,
//    children in order), perspective or orthographic; Scene::cameras lists them all in that
//    order (--camera N). With none, has_camera is false and the camera frames the bounds
//    (frame_bounds, aspect 0).
//  - Morph targets are applied at the default weights (the node's `weights`, else the mesh's;
//    none: 0), as a viewer shows the file unanimated: POSITION, NORMAL and TANGENT targets
//    displace their attributes; targets of other attributes are left out with a warning where
//    their weight is not 0.
//  - Vertex colours (COLOR_0) multiply the base colour of the primitive's material
//    (Material::vertex_coloured), unless the material's extras give its coefficients (a
//    warning says so); COLOR_1 and up are not read.
//  - EXT_mesh_gpu_instancing draws a node's mesh once per instance, each placed by the node's
//    world matrix times the instance's translation, rotation and scale (instancing.cpp); every
//    instance is flattened into the Scene as its own copy.
//  - KHR_materials_variants: each primitive draws its default material unless
//    LoadOptions::variant names one of the file's variants (variants.cpp).
//  - Skinned meshes are posed by their joints as the file's node transforms place them (glTF's
//    skinning: each vertex by the weighted sum of its joints' world matrix times inverse bind
//    matrix; the mesh node's own transform is not applied), after any morph targets.
#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "scene/gltf_internal.hpp"
#include "scene/tangents.hpp"

namespace clshade {
namespace {

using gltf::Context;
using gltf::LoadedFile;

glm::dmat4 local_matrix(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());  // column-major
    glm::dmat4 m(1.0);
    if (node.translation.size() == 3) {
        m = glm::translate(
            m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    }
    if (node.rotation.size() == 4) {
        // glTF stores (x, y, z, w); glm's constructor takes w first. Normalised because
        // a slightly non-unit quaternion would otherwise add scale and shear.
        const glm::dquat q = glm::normalize(
            glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
        m = m * glm::mat4_cast(q);
    }
    if (node.scale.size() == 3) {
        m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    }
    return m;
}

bool finite(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(m[c][r]) || std::fabs(m[c][r]) > 3.4e38) return false;
        }
    }
    return true;
}

// How a vertex's placement matrix moves directions: its linear part (tangents), the cofactor
// matrix times the sign of the determinant (normals: det · M^-T up to a positive factor, with
// no division, defined for a singular M), and whether it mirrors (winding, tangent sign).
struct DirectionMap {
    glm::dmat3 linear, normal;
    bool mirrors = false;
    explicit DirectionMap(const glm::dmat4& placement) : linear(placement) {
        mirrors = glm::determinant(linear) < 0.0;
        const glm::dmat3 cofactor(glm::cross(linear[1], linear[2]), glm::cross(linear[2], linear[0]),
                                  glm::cross(linear[0], linear[1]));
        normal = mirrors ? -cofactor : cofactor;
    }
};

class SceneBuilder {
public:
    SceneBuilder(const LoadedFile& file, const Context& ctx, const LoadOptions& options)
        : file_(file),
          m_(file.model),
          ctx_(ctx),
          options_(options),
          quantized_(gltf::extension_used(m_, "KHR_mesh_quantization")) {}

    Scene build(const std::filesystem::path& path);

private:
    void visit(int node, const glm::dmat4& world);
    void add_primitive(int mesh, int prim, const glm::dmat4& world, const std::vector<double>& weights,
                       const std::vector<glm::dmat4>* joints);
    std::vector<glm::dmat4> joint_matrices(int node) const;
    std::vector<glm::dmat4> skinned_vertex_matrices(const tinygltf::Primitive& prim,
                                                    const std::vector<glm::dmat4>& joints, std::size_t count,
                                                    const std::string& what) const;
    std::vector<glm::dvec3> morph_displacement(const tinygltf::Primitive& prim,
                                               const std::vector<double>& weights,
                                               const std::string& attribute, const std::string& what);
    std::uint32_t material_for(int gltf_material);
    void count_instanced_vertices(const tinygltf::Mesh& mesh, std::size_t instances, const std::string& what);
    std::vector<int> root_nodes(int& scene_index) const;

    const LoadedFile& file_;
    const tinygltf::Model& m_;
    const Context& ctx_;
    const LoadOptions& options_;
    const bool quantized_;  // KHR_mesh_quantization is used (instancing's types)
    int variant_ = -1;  // the KHR_materials_variants variant drawn (-1: the default materials)
    Scene scene_;
    int default_material_ = -1;
    bool any_texcoords_[2] = {false, false};                  // some primitive has TEXCOORD_0, TEXCOORD_1
    std::map<std::uint32_t, std::size_t> cut_out_triangles_;  // per cut-out material: triangles left out
    std::vector<glm::vec4> tangents_;  // per vertex: TANGENT in world space, or w = 0 where none is given
    std::set<std::string> warned_;     // warnings given, so an instanced mesh gives each once
    std::uint64_t instanced_vertices_ = 0;         // vertices EXT_mesh_gpu_instancing's copies add so far
    std::map<std::string, std::size_t> left_out_;  // primitives of points and lines, by mode_name
    std::vector<glm::vec4> vertex_colours_;        // per vertex: COLOR_0, or (1, 1, 1, 1) where none
    std::vector<glm::dmat4> world_;    // per node of the scene drawn: its world matrix
    std::vector<bool> placed_;         // per node: in the scene drawn (world_ is set)
};

std::vector<int> SceneBuilder::root_nodes(int& scene_index) const {
    scene_index = m_.defaultScene >= 0 ? m_.defaultScene : (m_.scenes.empty() ? -1 : 0);
    if (scene_index >= 0) return m_.scenes[static_cast<std::size_t>(scene_index)].nodes;
    std::vector<bool> is_child(m_.nodes.size(), false);
    for (const tinygltf::Node& n : m_.nodes) {
        for (int c : n.children) is_child[static_cast<std::size_t>(c)] = true;
    }
    std::vector<int> roots;
    for (std::size_t i = 0; i < m_.nodes.size(); ++i) {
        if (!is_child[i]) roots.push_back(static_cast<int>(i));
    }
    return roots;
}

std::uint32_t SceneBuilder::material_for(int gltf_material) {
    if (gltf_material >= 0) return static_cast<std::uint32_t>(gltf_material);
    if (default_material_ < 0) {
        default_material_ = static_cast<int>(scene_.materials.size());
        scene_.materials.push_back(gltf::default_material());
    }
    return static_cast<std::uint32_t>(default_material_);
}

// The sum over the primitive's morph targets of weight times the target's displacement of
// `attribute` (POSITION, NORMAL or TANGENT: float VEC3, one per vertex, gltf_validate.cpp), in
// double; empty where no target with a weight other than 0 displaces it.
std::vector<glm::dvec3> SceneBuilder::morph_displacement(const tinygltf::Primitive& prim,
                                                         const std::vector<double>& weights,
                                                         const std::string& attribute,
                                                         const std::string& what) {
    std::vector<glm::dvec3> sum;
    for (std::size_t t = 0; t < prim.targets.size() && t < weights.size(); ++t) {
        if (weights[t] == 0.0) continue;
        for (const auto& [name, accessor] : prim.targets[t]) {
            if (name == attribute) {
                const std::vector<glm::dvec3> d = gltf::read_float_vec3(
                    m_, accessor, ctx_, what + " morph target " + std::to_string(t) + " " + name);
                if (sum.empty()) sum.assign(d.size(), glm::dvec3(0.0));
                for (std::size_t i = 0; i < d.size(); ++i) sum[i] += weights[t] * d[i];
            } else if (name != "POSITION" && name != "NORMAL" && name != "TANGENT") {
                const std::string warning = what + ": morph targets of " + name + " are not applied";
                if (warned_.insert(warning).second) scene_.warnings.push_back(warning);
            }
        }
    }
    return sum;
}

// A skinned node's joint matrices: each joint's world matrix times its inverse bind matrix
// (identity where the skin gives none), in the order of skin.joints.
std::vector<glm::dmat4> SceneBuilder::joint_matrices(int node_index) const {
    const int skin_index = m_.nodes[static_cast<std::size_t>(node_index)].skin;
    const tinygltf::Skin& skin = m_.skins[static_cast<std::size_t>(skin_index)];
    const std::string what =
        "skin " + std::to_string(skin_index) + (skin.name.empty() ? "" : " '" + skin.name + "'");
    std::vector<glm::dmat4> inverse_bind(skin.joints.size(), glm::dmat4(1.0));
    if (skin.inverseBindMatrices >= 0) {
        const std::vector<double> raw =
            gltf::read_float_matrices(m_, skin.inverseBindMatrices, ctx_, what + " inverseBindMatrices");
        for (std::size_t j = 0; j < inverse_bind.size(); ++j) {
            inverse_bind[j] = glm::make_mat4(raw.data() + 16 * j);
            const glm::dvec4 bottom(inverse_bind[j][0][3], inverse_bind[j][1][3], inverse_bind[j][2][3],
                                    inverse_bind[j][3][3]);
            if (glm::any(glm::greaterThan(glm::abs(bottom - glm::dvec4(0, 0, 0, 1)), glm::dvec4(1e-6))))
                ctx_.fail(what + " inverse bind matrix " + std::to_string(j) +
                          " is not affine (bottom row must be 0 0 0 1)");
        }
    }
    std::vector<glm::dmat4> joints(skin.joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const auto joint = static_cast<std::size_t>(skin.joints[j]);
        if (!placed_[joint])
            ctx_.fail(what + " joint " + std::to_string(j) + " (node " + std::to_string(joint) +
                      ") is not in the scene drawn");
        joints[j] = world_[joint] * inverse_bind[j];
    }
    return joints;
}

// Each vertex's skinning matrix: the sum over its JOINTS_n / WEIGHTS_n pairs of weight times
// that joint's matrix, over the weights' sum (gltf_validate.cpp checked the accessors' types
// and counts).
std::vector<glm::dmat4> SceneBuilder::skinned_vertex_matrices(const tinygltf::Primitive& prim,
                                                              const std::vector<glm::dmat4>& joints,
                                                              std::size_t count,
                                                              const std::string& what) const {
    std::vector<glm::dmat4> out(count, glm::dmat4(0.0));
    std::vector<double> total(count, 0.0);  // each vertex's weights, summed
    for (int set = 0;; ++set) {
        const auto j = prim.attributes.find("JOINTS_" + std::to_string(set));
        const auto w = prim.attributes.find("WEIGHTS_" + std::to_string(set));
        if (j == prim.attributes.end() || w == prim.attributes.end()) break;
        const std::vector<glm::dvec4> index =
            gltf::read_float_vec4(m_, j->second, ctx_, what + " " + j->first);
        const std::vector<glm::dvec4> weight =
            gltf::read_float_vec4(m_, w->second, ctx_, what + " " + w->first);
        for (std::size_t v = 0; v < count; ++v)
            for (int k = 0; k < 4; ++k) {
                if (weight[v][k] == 0.0) continue;
                if (!(index[v][k] < double(joints.size())))
                    ctx_.fail(what + " " + j->first + " element " + std::to_string(v) + ": joint " +
                              std::to_string(static_cast<std::uint64_t>(index[v][k])) +
                              " out of range (the skin has " + std::to_string(joints.size()) + ")");
                out[v] += weight[v][k] * joints[static_cast<std::size_t>(index[v][k])];
                total[v] += weight[v][k];
            }
    }
    // glTF asks for weights that sum to 1; quantised ones miss it by a rounding, and viewers
    // divide by the sum, as here (exact where it is 1).
    for (std::size_t v = 0; v < count; ++v) {
        if (!(total[v] > 0.0))
            ctx_.fail(what + " WEIGHTS_0 element " + std::to_string(v) +
                      ": every weight is 0 (a skinned vertex needs one)");
        out[v] /= total[v];
    }
    return out;
}

void SceneBuilder::add_primitive(int mesh_index, int prim_index, const glm::dmat4& world,
                                 const std::vector<double>& weights, const std::vector<glm::dmat4>* joints) {
    const tinygltf::Mesh& mesh = m_.meshes[static_cast<std::size_t>(mesh_index)];
    const tinygltf::Primitive& prim = mesh.primitives[static_cast<std::size_t>(prim_index)];
    const std::string mesh_name =
        mesh.name.empty() ? "mesh" + std::to_string(mesh_index) : mesh.name;
    const std::string what = "mesh " + std::to_string(mesh_index) + " '" + mesh_name +
                             "' primitive " + std::to_string(prim_index);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (const char* name = gltf::mode_name(mode)) {
        ++left_out_[name];  // clshade draws triangles (a CAD file's edge lines beside its faces)
        return;
    }

    const int pos_accessor = prim.attributes.at("POSITION");
    const std::size_t count = m_.accessors[static_cast<std::size_t>(pos_accessor)].count;
    if (scene_.positions.size() + count > gltf::kMaxVertices) {
        ctx_.fail("scene has more than " + std::to_string(gltf::kMaxVertices) + " vertices");
    }

    // Positions, morphed, to world space.
    std::vector<glm::dvec3> local = gltf::read_float_vec3(m_, pos_accessor, ctx_, what + " POSITION");
    const std::vector<glm::dvec3> moved = morph_displacement(prim, weights, "POSITION", what);
    for (std::size_t i = 0; i < moved.size(); ++i) local[i] += moved[i];
    // Where each vertex goes: the node's world matrix, or a skinned vertex's blend of its joints.
    const std::vector<glm::dmat4> skinned =
        joints ? skinned_vertex_matrices(prim, *joints, count, what) : std::vector<glm::dmat4>{};
    auto placement = [&](std::size_t i) -> const glm::dmat4& { return skinned.empty() ? world : skinned[i]; };
    // Their direction maps: the node's one, or each skinned vertex's (computed once either way).
    const DirectionMap node_directions(world);
    std::vector<DirectionMap> vertex_directions;
    vertex_directions.reserve(skinned.size());
    for (const glm::dmat4& m : skinned) vertex_directions.emplace_back(m);
    auto directions = [&](std::size_t i) -> const DirectionMap& {
        return skinned.empty() ? node_directions : vertex_directions[i];
    };
    std::vector<glm::vec3> positions(count);
    for (std::size_t i = 0; i < count; ++i) {
        const glm::dvec3 p = glm::dvec3(placement(i) * glm::dvec4(local[i], 1.0));
        for (int c = 0; c < 3; ++c) {
            positions[i][c] = gltf::to_finite_float(p[c], ctx_, what + " world-space position");
        }
    }

    // Triangles, in primitive-local vertex numbers.
    std::vector<std::uint32_t> indices;
    if (prim.indices >= 0) {
        indices = gltf::read_indices(m_, prim.indices, ctx_, what + " indices");
        for (std::uint32_t i : indices) {
            if (i >= count) {
                ctx_.fail(what + ": index " + std::to_string(i) + " out of range (" +
                          std::to_string(count) + " vertices)");
            }
        }
    } else {
        indices.resize(count);
        std::iota(indices.begin(), indices.end(), 0u);
    }
    std::vector<glm::uvec3> triangles = gltf::triangulate(mode, indices, ctx_, what);
    if (scene_.triangles.size() + triangles.size() > gltf::kMaxTriangles) {
        ctx_.fail("scene has more than " + std::to_string(gltf::kMaxTriangles) + " triangles");
    }

    // A mirroring transform turns counter-clockwise into clockwise: swap two vertices so
    // front faces stay front (a skinned triangle goes by its first vertex's matrix).
    for (glm::uvec3& t : triangles)
        if (directions(t.x).mirrors) std::swap(t.y, t.z);

    // Normals: by the inverse transpose (DirectionMap::normal).
    std::vector<glm::vec3> normals;
    bool need_generated = true;
    auto normal_it = prim.attributes.find("NORMAL");
    if (normal_it != prim.attributes.end()) {
        std::vector<glm::dvec3> n_local =
            gltf::read_float_vec3(m_, normal_it->second, ctx_, what + " NORMAL");
        const std::vector<glm::dvec3> turned = morph_displacement(prim, weights, "NORMAL", what);
        for (std::size_t i = 0; i < turned.size(); ++i) n_local[i] += turned[i];
        normals.resize(count);
        need_generated = false;
        for (std::size_t i = 0; i < count; ++i) {
            const glm::dvec3 n = directions(i).normal * n_local[i];
            const double len = glm::length(n);
            if (len > 0.0 && std::isfinite(len)) {
                normals[i] = glm::vec3(n / len);
            } else {
                normals[i] = glm::vec3(0.0f);  // zero-length normal: replaced below
                need_generated = true;
            }
        }
    }
    if (need_generated) {
        const std::vector<glm::vec3> generated = gltf::generate_normals(positions, triangles);
        if (normals.empty()) {
            normals = generated;
        } else {
            for (std::size_t i = 0; i < count; ++i) {
                if (normals[i] == glm::vec3(0.0f)) normals[i] = generated[i];
            }
        }
    }

    // Tangents: xyz by the linear part (a tangent is a direction along the surface), w's sign
    // reversed by a mirroring transform (the bitangent w cross(N, T) must stay the image of
    // the local one). w = 0 marks a vertex whose tangent is generated (generate_tangents).
    std::vector<glm::vec4> tangents(count, glm::vec4(0.0f));
    auto tangent_it = prim.attributes.find("TANGENT");
    if (tangent_it != prim.attributes.end()) {
        std::vector<glm::dvec4> t_local =
            gltf::read_float_vec4(m_, tangent_it->second, ctx_, what + " TANGENT");
        const std::vector<glm::dvec3> turned = morph_displacement(prim, weights, "TANGENT", what);
        for (std::size_t i = 0; i < turned.size(); ++i) t_local[i] += glm::dvec4(turned[i], 0.0);
        for (std::size_t i = 0; i < count; ++i) {
            const DirectionMap& d = directions(i);
            const glm::dvec3 t = d.linear * glm::dvec3(t_local[i]);
            const double len = glm::length(t);
            if (!(len > 0.0) || !std::isfinite(len)) continue;  // left to the generator
            const float w = (t_local[i].w < 0.0) != d.mirrors ? -1.0f : 1.0f;
            tangents[i] = glm::vec4(glm::vec3(t / len), w);
        }
    }

    std::vector<glm::vec2> texcoords[2];
    for (int set = 0; set < 2; ++set) {
        const std::string name = "TEXCOORD_" + std::to_string(set);
        texcoords[set].assign(count, glm::vec2(0.0f));
        auto uv_it = prim.attributes.find(name);
        if (uv_it != prim.attributes.end()) {
            texcoords[set] = gltf::read_texcoords(m_, uv_it->second, ctx_, what + " " + name);
            any_texcoords_[set] = true;
        }
    }

    const auto base = static_cast<std::uint32_t>(scene_.positions.size());
    const std::uint32_t material =
        material_for(gltf::variant_material(m_, prim, variant_, scene_.variants.size(), ctx_, what));
    Material& mat = scene_.materials[material];
    if (mat.cut_out) {
        // Every fragment is cut out (alphaMode MASK below the cutoff): nothing to raster or hit.
        cut_out_triangles_[material] += triangles.size();
        return;
    }

    // Vertex colours: linear multipliers of the base colour (glTF 2.0, 3.7.2.1), unless the
    // material's extras replace the base colour.
    std::vector<glm::vec4> colours(count, glm::vec4(1.0f));
    auto colour_it = prim.attributes.find("COLOR_0");
    if (colour_it != prim.attributes.end()) {
        if (mat.coefficients_from_extras) {
            const std::string warning = "material '" + mat.name +
                                        "' takes its coefficients from extras: the vertex colours (COLOR_0) "
                                        "of its primitives are not applied";
            if (warned_.insert(warning).second) scene_.warnings.push_back(warning);
        } else {
            colours = gltf::read_colours(m_, colour_it->second, ctx_, what + " COLOR_0");
            mat.vertex_coloured = true;
        }
    }
    MeshRange range;
    range.name = mesh_name + "[" + std::to_string(prim_index) + "]";
    range.first_triangle = static_cast<std::uint32_t>(scene_.triangles.size());
    range.triangle_count = static_cast<std::uint32_t>(triangles.size());
    scene_.meshes.push_back(range);
    scene_.positions.insert(scene_.positions.end(), positions.begin(), positions.end());
    scene_.normals.insert(scene_.normals.end(), normals.begin(), normals.end());
    tangents_.insert(tangents_.end(), tangents.begin(), tangents.end());
    vertex_colours_.insert(vertex_colours_.end(), colours.begin(), colours.end());
    scene_.texcoords.insert(scene_.texcoords.end(), texcoords[0].begin(), texcoords[0].end());
    scene_.texcoords1.insert(scene_.texcoords1.end(), texcoords[1].begin(), texcoords[1].end());
    for (const glm::uvec3& t : triangles) scene_.triangles.push_back(t + glm::uvec3(base));
    scene_.triangle_material.insert(scene_.triangle_material.end(), triangles.size(), material);
}

// Adds what `instances` copies of `mesh` add to instanced_vertices_, failing before anything is
// copied where that passes kMaxInstancedVertices.
void SceneBuilder::count_instanced_vertices(const tinygltf::Mesh& mesh, std::size_t instances,
                                            const std::string& what) {
    std::uint64_t per_copy = 0;
    for (const tinygltf::Primitive& p : mesh.primitives) {
        auto position = p.attributes.find("POSITION");
        if (position != p.attributes.end()) per_copy += m_.accessors[std::size_t(position->second)].count;
    }
    instanced_vertices_ += per_copy * instances;  // both below 2^32: no overflow
    if (instanced_vertices_ > gltf::kMaxInstancedVertices)
        ctx_.fail(what + ": " + std::to_string(instances) + " EXT_mesh_gpu_instancing instances of " +
                  std::to_string(per_copy) + " vertices each take the scene's instance copies past " +
                  std::to_string(gltf::kMaxInstancedVertices) +
                  " vertices (each instance is drawn as a copy)");
}

void SceneBuilder::visit(int node_index, const glm::dmat4& world) {
    const tinygltf::Node& node = m_.nodes[static_cast<std::size_t>(node_index)];
    const std::string what = "node " + std::to_string(node_index);
    if (!finite(world)) ctx_.fail(what + " world transform is not finite");
    if (node.mesh >= 0) {
        const auto& mesh = m_.meshes[static_cast<std::size_t>(node.mesh)];
        const std::vector<double>& weights = node.weights.empty() ? mesh.weights : node.weights;
        // A skinned mesh is placed by its joints alone (glTF: the node's transform is not applied).
        const std::vector<glm::dmat4> joints =
            node.skin >= 0 ? joint_matrices(node_index) : std::vector<glm::dmat4>{};
        // EXT_mesh_gpu_instancing: the mesh once per instance, placed after the node's transform.
        std::vector<glm::dmat4> placements = gltf::instance_matrices(m_, node, quantized_, ctx_, what);
        if (!placements.empty() && node.skin >= 0) {
            scene_.warnings.push_back(what +
                                      " has a skin and EXT_mesh_gpu_instancing: its joints pose the mesh, "
                                      "drawn once; the instances are left out");
            placements.clear();
        }
        if (placements.empty()) placements.push_back(glm::dmat4(1.0));
        if (placements.size() > 1) count_instanced_vertices(mesh, placements.size(), what);
        for (const glm::dmat4& instance : placements) {
            const glm::dmat4 placed = world * instance;
            if (!finite(placed)) ctx_.fail(what + " world transform of an instance is not finite");
            for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
                add_primitive(node.mesh, static_cast<int>(p), placed, weights,
                              node.skin >= 0 ? &joints : nullptr);
        }
    }
    if (node.camera >= 0) {
        const tinygltf::Camera& cam = m_.cameras[static_cast<std::size_t>(node.camera)];
        const std::string name = "camera " + std::to_string(node.camera) + (cam.name.empty() ? "" : " '" + cam.name + "'") +
                                 " (on " + what + (node.name.empty() ? "" : " '" + node.name + "'") + ")";
        if (cam.type == "perspective" || cam.type == "orthographic") {
            scene_.cameras.push_back({name, gltf::convert_camera(cam, world, ctx_, name)});
            if (!scene_.has_camera) {
                scene_.camera = scene_.cameras.back().camera;
                scene_.has_camera = true;
            }
        } else {
            scene_.warnings.push_back(name + " is " + cam.type + ", which is not supported; it is left out");
        }
    }
    const int light = gltf::node_light_index(node);
    if (light >= 0)
        scene_.lights.push_back(gltf::convert_light(file_, light, world, node.name, ctx_));
}

Scene SceneBuilder::build(const std::filesystem::path& path) {
    scene_.source = path;
    for (const std::string& name : gltf::unsupported_optional_extensions(file_.json))
        scene_.warnings.push_back("extension " + name + " is not supported; what it adds is ignored");
    for (std::size_t i = 0; i < m_.materials.size(); ++i) {
        scene_.materials.push_back(gltf::convert_material(m_, static_cast<int>(i), ctx_, scene_.warnings));
    }
    scene_.variants = gltf::material_variants(m_, ctx_);
    if (!options_.variant.empty()) {
        const auto found = std::find(scene_.variants.begin(), scene_.variants.end(), options_.variant);
        if (found == scene_.variants.end()) {
            std::string names;
            for (const std::string& v : scene_.variants) names += (names.empty() ? "'" : ", '") + v + "'";
            ctx_.fail("no material variant '" + options_.variant + "' (KHR_materials_variants): " +
                      (names.empty() ? "the file has none" : "the file has " + names));
        }
        variant_ = int(found - scene_.variants.begin());
        scene_.variant = options_.variant;
    }

    int scene_index = -1;
    const std::vector<int> roots = root_nodes(scene_index);
    if (scene_index >= 0) {
        const tinygltf::Scene& s = m_.scenes[static_cast<std::size_t>(scene_index)];
        gltf::read_extras_vec3(s.extras, "ambient", scene_.ambient, ctx_,
                               "scene " + std::to_string(scene_index));
    }

    // Depth-first, iteratively: validation proved the graph is a forest, and an explicit
    // stack keeps a deep chain of nodes from overflowing the call stack.
    struct Item {
        int node;
        glm::dmat4 parent;
    };
    // Every node's world matrix first (a skin's joints may come after the mesh they pose),
    // then the nodes visited in that depth-first order.
    std::vector<Item> stack;
    std::vector<int> order;
    world_.assign(m_.nodes.size(), glm::dmat4(1.0));
    placed_.assign(m_.nodes.size(), false);
    for (auto it = roots.rbegin(); it != roots.rend(); ++it)
        stack.push_back({*it, glm::dmat4(1.0)});
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        const tinygltf::Node& node = m_.nodes[static_cast<std::size_t>(item.node)];
        const glm::dmat4 world = item.parent * local_matrix(node);
        world_[static_cast<std::size_t>(item.node)] = world;
        placed_[static_cast<std::size_t>(item.node)] = true;
        order.push_back(item.node);
        for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
            stack.push_back({*it, world});
        }
    }
    for (int node : order) visit(node, world_[static_cast<std::size_t>(node)]);

    std::size_t cut_out = 0;
    for (const auto& [material, count] : cut_out_triangles_) {
        scene_.warnings.push_back("material '" + scene_.materials[material].name + "' is cut out by its alphaMode "
                                  "(alpha below the cutoff): its " + std::to_string(count) +
                                  " triangles are left out");
        cut_out += count;
    }
    std::string not_drawn;  // "2 primitives of lines, 1 of points"
    for (const auto& [mode, count] : left_out_)
        not_drawn +=
            (not_drawn.empty() ? std::to_string(count) + (count == 1 ? " primitive of " : " primitives of ")
                               : ", " + std::to_string(count) + " of ") +
            mode;
    if (scene_.triangles.empty())
        ctx_.fail(cut_out > 0 ? "no triangles to render: all " + std::to_string(cut_out) +
                                    " are cut out by their materials' alphaMode"
                  : !not_drawn.empty() ? "no triangles to render: the file has " + not_drawn +
                                             ", which clshade does not draw (only triangles, strips and fans)"
                                       : std::string("no triangles to render"));
    if (!not_drawn.empty())
        scene_.warnings.push_back(not_drawn + " left out: clshade draws triangles, strips and fans only");
    if (std::any_of(scene_.materials.begin(), scene_.materials.end(),
                    [](const Material& m) { return m.vertex_coloured; }))
        scene_.vertex_colours = std::move(vertex_colours_);
    if (!any_texcoords_[0]) scene_.texcoords.clear();
    if (!any_texcoords_[1]) scene_.texcoords1.clear();
    gltf::load_material_textures(m_, scene_);  // a texture whose set no primitive has: a warning
    if (scene_.materials.empty()) scene_.materials.push_back(gltf::default_material());
    if (std::any_of(scene_.materials.begin(), scene_.materials.end(),
                    [](const Material& m) { return m.normal_texture.index >= 0; })) {
        scene_.tangents = std::move(tangents_);
        generate_tangents(scene_);
    }

    scene_.bounds_min = scene_.bounds_max = scene_.positions.front();
    for (const glm::vec3& p : scene_.positions) {
        scene_.bounds_min = glm::min(scene_.bounds_min, p);
        scene_.bounds_max = glm::max(scene_.bounds_max, p);
    }
    if (!scene_.has_camera) {
        scene_.camera = frame_bounds(scene_.bounds_min, scene_.bounds_max, 0.0f);
        if (frame_is_too_small(scene_.bounds_min, scene_.bounds_max))
            scene_.warnings.push_back(
                "the scene is too small for its distance from the origin to be framed closely in single precision "
                "(it will look small); move it towards the origin or give the file a camera");
    }
    return std::move(scene_);
}

}  // namespace

namespace {

// Validates and converts what read_gltf* returned; every failure becomes an InputError
// naming the file.
template <class Read>
Scene load_with(const Context& ctx, const std::filesystem::path& source, const LoadOptions& options,
                Read read) {
    try {
        const LoadedFile file = read();
        gltf::validate_model(file, ctx);
        return SceneBuilder(file, ctx, options).build(source);
    } catch (const InputError&) {
        throw;
    } catch (const std::bad_alloc&) {
        ctx.fail("out of memory while loading (scene too large)");
    } catch (const std::length_error&) {
        ctx.fail("scene too large");
    } catch (const std::exception& e) {
        // Nothing below should throw anything else; if it does, it is still bad input.
        ctx.fail(std::string("unexpected error while loading: ") + e.what());
    }
}

}  // namespace

Scene load_scene(const std::filesystem::path& path, const LoadOptions& options) {
    const Context ctx{path.string()};
    return load_with(ctx, path, options, [&] { return gltf::read_gltf(path, ctx); });
}

Scene load_scene_from_memory(const std::vector<unsigned char>& bytes, SceneEncoding encoding,
                             const std::filesystem::path& folder, const std::string& name) {
    const Context ctx{name};
    return load_with(ctx, std::filesystem::path(), LoadOptions{}, [&] {
        return gltf::read_gltf_bytes(bytes, encoding == SceneEncoding::Binary, std::filesystem::absolute(folder), ctx);
    });
}

}  // namespace clshade
