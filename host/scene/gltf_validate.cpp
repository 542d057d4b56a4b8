// Structural validation of a parsed glTF model: everything tinygltf accepts without
// checking. After validate_model() returns, every index the loader follows is in range,
// every accessor lies inside its buffer, the node graph is a forest, and the numbers the
// loader turns into floats are finite. Reads of the data itself (index values, NaN in
// vertex data) are checked where they are read (gltf_accessors.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/gltf_internal.hpp"

namespace clshade::gltf {
namespace {

using tinygltf::Model;

// 64-bit arithmetic that reports overflow instead of wrapping.
bool checked_add(std::uint64_t a, std::uint64_t b, std::uint64_t& out) {
    return !__builtin_add_overflow(a, b, &out);
}
bool checked_mul(std::uint64_t a, std::uint64_t b, std::uint64_t& out) {
    return !__builtin_mul_overflow(a, b, &out);
}

std::string accessor_name(int index) {
    return "accessor " + std::to_string(index);
}

bool in_range(int index, std::size_t size) {
    return index >= 0 && static_cast<std::size_t>(index) < size;
}

// offset + length <= limit, without overflow.
bool fits(std::uint64_t offset, std::uint64_t length, std::uint64_t limit) {
    std::uint64_t end = 0;
    return checked_add(offset, length, end) && end <= limit;
}

void validate_buffer_views(const Model& m, const Context& ctx) {
    for (std::size_t i = 0; i < m.bufferViews.size(); ++i) {
        const tinygltf::BufferView& v = m.bufferViews[i];
        const std::string what = "bufferView " + std::to_string(i);
        if (!in_range(v.buffer, m.buffers.size())) {
            ctx.fail(what + ": buffer index " + std::to_string(v.buffer) + " out of range");
        }
        const std::uint64_t size = m.buffers[static_cast<std::size_t>(v.buffer)].data.size();
        if (!fits(v.byteOffset, v.byteLength, size)) {
            ctx.fail(what + " (offset " + std::to_string(v.byteOffset) + ", length " +
                     std::to_string(v.byteLength) + ") runs past the end of buffer " +
                     std::to_string(v.buffer) + " (" + std::to_string(size) + " bytes)");
        }
    }
}

// Bytes `count` elements of `element` bytes spaced `stride` apart occupy from the first
// element's start: stride*(count-1) + element, or 0 for no elements.
bool span_bytes(std::uint64_t count, std::uint64_t stride, std::uint64_t element,
                std::uint64_t& out) {
    if (count == 0) {
        out = 0;
        return true;
    }
    std::uint64_t steps = 0;
    return checked_mul(stride, count - 1, steps) && checked_add(steps, element, out);
}

void validate_sparse(const Model& m, const tinygltf::Accessor& a, std::uint64_t element,
                     const std::string& what, const Context& ctx) {
    const auto& s = a.sparse;
    if (s.count <= 0 || static_cast<std::uint64_t>(s.count) > a.count) {
        ctx.fail(what + ": sparse count " + std::to_string(s.count) + " must be in 1.." +
                 std::to_string(a.count));
    }
    const int ic = s.indices.componentType;
    if (ic != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        ic != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ic != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        ctx.fail(what + ": sparse indices must be unsigned byte, short or int");
    }
    struct Part {
        int view;
        int offset;
        std::uint64_t element;
        const char* name;
    };
    const Part parts[] = {
        {s.indices.bufferView, s.indices.byteOffset,
         static_cast<std::uint64_t>(
             tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(ic))),
         "sparse indices"},
        {s.values.bufferView, s.values.byteOffset, element, "sparse values"},
    };
    for (const Part& p : parts) {
        if (!in_range(p.view, m.bufferViews.size())) {
            ctx.fail(what + ": " + p.name + " bufferView " + std::to_string(p.view) +
                     " out of range");
        }
        if (p.offset < 0) ctx.fail(what + ": " + p.name + " byteOffset is negative");
        std::uint64_t bytes = 0;
        const auto& view = m.bufferViews[static_cast<std::size_t>(p.view)];
        if (!checked_mul(static_cast<std::uint64_t>(s.count), p.element, bytes) ||
            !fits(static_cast<std::uint64_t>(p.offset), bytes, view.byteLength)) {
            ctx.fail(what + ": " + p.name + " run past the end of bufferView " +
                     std::to_string(p.view));
        }
    }
}

void validate_accessors(const Model& m, const Context& ctx) {
    for (std::size_t i = 0; i < m.accessors.size(); ++i) {
        const tinygltf::Accessor& a = m.accessors[i];
        const std::string what = accessor_name(static_cast<int>(i));
        const std::uint64_t element = accessor_element_size(a.componentType, a.type);
        if (element == 0) ctx.fail(what + ": unknown component type or type");
        if (a.bufferView < 0) {
            // Spec: an accessor without a bufferView reads as zeros (sparse may add values).
            if (a.count > kMaxZeroAccessorCount) {
                ctx.fail(what + ": count " + std::to_string(a.count) +
                         " without a bufferView exceeds the limit of " +
                         std::to_string(kMaxZeroAccessorCount));
            }
        } else {
            if (!in_range(a.bufferView, m.bufferViews.size())) {
                ctx.fail(what + ": bufferView index " + std::to_string(a.bufferView) +
                         " out of range");
            }
            const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
            const std::uint64_t stride = v.byteStride == 0 ? element : v.byteStride;
            if (stride < element) {
                ctx.fail(what + ": byteStride " + std::to_string(stride) +
                         " is smaller than the element size " + std::to_string(element));
            }
            std::uint64_t span = 0;
            if (!span_bytes(a.count, stride, element, span) ||
                !fits(a.byteOffset, span, v.byteLength)) {
                ctx.fail(what + " (offset " + std::to_string(a.byteOffset) + ", count " +
                         std::to_string(a.count) + ", stride " + std::to_string(stride) +
                         ") runs past the end of bufferView " + std::to_string(a.bufferView) +
                         " (" + std::to_string(v.byteLength) + " bytes)");
            }
        }
        if (a.sparse.isSparse) validate_sparse(m, a, element, what, ctx);
    }
}

void expect_accessor(const Model& m, int index, const std::string& what, const Context& ctx) {
    if (!in_range(index, m.accessors.size())) {
        ctx.fail(what + ": accessor index " + std::to_string(index) + " out of range");
    }
}

// An accessor's component type as one bit of a set: float, or an integer type, normalized or not.
enum ComponentBits : unsigned {
    kFloatBit = 1u << 0,
    kByteBit = 1u << 1,
    kByteNormBit = 1u << 2,
    kUByteBit = 1u << 3,
    kUByteNormBit = 1u << 4,
    kShortBit = 1u << 5,
    kShortNormBit = 1u << 6,
    kUShortBit = 1u << 7,
    kUShortNormBit = 1u << 8,
};

unsigned component_bit(const tinygltf::Accessor& a) {
    switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return a.normalized ? 0u : kFloatBit;
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return a.normalized ? kByteNormBit : kByteBit;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return a.normalized ? kUByteNormBit : kUByteBit;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return a.normalized ? kShortNormBit : kShortBit;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return a.normalized ? kUShortNormBit : kUShortBit;
        default:
            return 0u;
    }
}

// "" where accessor `a` may hold attribute `name` (or, with `target`, a morph target's
// displacement of it), else the rule it breaks, for the message: core glTF's types, and with
// `quantized` (KHR_mesh_quantization in extensionsUsed) the extension's integer ones, which
// the accessor reads already turn into numbers (normalized or not). Other attributes (COLOR_1 and
// up, a target's TEXCOORD_n or COLOR_n: not read) have no rule here.
std::string attribute_type_rule(const std::string& name, const tinygltf::Accessor& a, bool quantized,
                                bool target) {
    constexpr unsigned any_integer = kByteBit | kByteNormBit | kUByteBit | kUByteNormBit | kShortBit |
                                     kShortNormBit | kUShortBit | kUShortNormBit;
    constexpr unsigned signed_integer = kByteBit | kByteNormBit | kShortBit | kShortNormBit;
    constexpr unsigned signed_normalized = kByteNormBit | kShortNormBit;
    // The hint only where the accessor's type is one the extension would allow.
    const std::string need_extension =
        component_bit(a) & any_integer
            ? " (quantised attributes need KHR_mesh_quantization in extensionsUsed)"
            : "";
    int type = -1;
    unsigned allowed = 0;
    std::string rule;
    if (name == "POSITION" || name == "NORMAL" || (name == "TANGENT" && target)) {
        type = TINYGLTF_TYPE_VEC3;
        const bool position = name == "POSITION";
        allowed = kFloatBit |
                  (quantized ? (position ? (target ? signed_integer : any_integer) : signed_normalized) : 0u);
        rule = !quantized ? std::string("float VEC3 (wrong component type or type)") + need_extension
               : position
                   ? std::string("VEC3 of float, byte") + (target ? "" : ", unsigned byte") + ", short" +
                         (target ? "" : " or unsigned short") + " (normalized or not; KHR_mesh_quantization)"
                   : std::string("VEC3 of float or normalized byte/short (KHR_mesh_quantization)");
    } else if (name == "TANGENT") {
        type = TINYGLTF_TYPE_VEC4;
        allowed = kFloatBit | (quantized ? signed_normalized : 0u);
        rule = quantized ? "VEC4 of float or normalized byte/short (KHR_mesh_quantization)"
                         : std::string("float VEC4 (wrong component type or type)") + need_extension;
    } else if ((name == "TEXCOORD_0" || name == "TEXCOORD_1") && !target) {
        type = TINYGLTF_TYPE_VEC2;
        allowed = kFloatBit | kUByteNormBit | kUShortNormBit | (quantized ? any_integer : 0u);
        rule = quantized
                   ? "VEC2 of float, byte, unsigned byte, short or unsigned short (normalized or not; "
                     "KHR_mesh_quantization)"
                   : std::string("VEC2 of float or normalized unsigned byte/short (wrong component type)") +
                         need_extension;
    } else if (name == "COLOR_0" && !target) {
        // VEC3 or VEC4 (glTF 2.0 3.7.2.1); KHR_mesh_quantization adds no colour types.
        const bool shape = a.type == TINYGLTF_TYPE_VEC3 || a.type == TINYGLTF_TYPE_VEC4;
        return shape && (component_bit(a) & (kFloatBit | kUByteNormBit | kUShortNormBit))
                   ? ""
                   : "VEC3 or VEC4 of float or normalized unsigned byte/short (wrong component type or type)";
    } else if (name.rfind("JOINTS_", 0) == 0 && !target) {
        type = TINYGLTF_TYPE_VEC4;
        allowed = kUByteBit | kUShortBit;
        rule = "VEC4 of unsigned byte or short, not normalized (wrong component type or type)";
    } else if (name.rfind("WEIGHTS_", 0) == 0 && !target) {
        type = TINYGLTF_TYPE_VEC4;
        allowed = kFloatBit | kUByteNormBit | kUShortNormBit;
        rule = "VEC4 of float or normalized unsigned byte/short (wrong component type or type)";
    } else {
        return "";
    }
    return a.type == type && (component_bit(a) & allowed) ? "" : rule;
}

// The morph targets clshade applies (POSITION, NORMAL, TANGENT: VEC3 displacements of an
// attribute the primitive has, one per vertex, float or as KHR_mesh_quantization allows);
// others (TEXCOORD_n, COLOR_n) are left out with a warning by the loader where their weight is
// not 0.
void validate_morph_targets(const Model& m, const tinygltf::Primitive& p, std::size_t vertices,
                            bool quantized, const std::string& what, const Context& ctx) {
    for (std::size_t t = 0; t < p.targets.size(); ++t)
        for (const auto& [name, index] : p.targets[t]) {
            if (name != "POSITION" && name != "NORMAL" && name != "TANGENT") continue;
            const std::string target = what + " morph target " + std::to_string(t) + " " + name;
            if (!p.attributes.count(name))
                ctx.fail(target + ": the primitive has no " + name + " to displace");
            const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
            const std::string rule = attribute_type_rule(name, a, quantized, true);
            if (!rule.empty()) ctx.fail(target + " must be " + rule);
            if (a.count != vertices)
                ctx.fail(target + " has " + std::to_string(a.count) + " elements but POSITION has " +
                         std::to_string(vertices));
        }
}

void validate_meshes(const Model& m, const Context& ctx) {
    const bool quantized = extension_used(m, "KHR_mesh_quantization");
    for (std::size_t mi = 0; mi < m.meshes.size(); ++mi) {
        const tinygltf::Mesh& mesh = m.meshes[mi];
        const std::string mesh_what =
            "mesh " + std::to_string(mi) + (mesh.name.empty() ? "" : " '" + mesh.name + "'");
        const std::size_t targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
        if (!mesh.weights.empty() && mesh.weights.size() != targets)
            ctx.fail(mesh_what + ": weights has " + std::to_string(mesh.weights.size()) +
                     " entries but the mesh has " + std::to_string(targets) + " morph targets");
        for (double w : mesh.weights) to_finite_float(w, ctx, mesh_what + " weights");
        for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const tinygltf::Primitive& p = mesh.primitives[pi];
            const std::string what = mesh_what + " primitive " + std::to_string(pi);
            const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
            if (mode_name(mode)) continue;  // points and lines: never read, left out by the loader
            if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
                mode != TINYGLTF_MODE_TRIANGLE_FAN) {
                ctx.fail(what + ": invalid primitive mode " + std::to_string(mode));
            }
            if (p.material != -1 && !in_range(p.material, m.materials.size())) {
                ctx.fail(what + ": material index " + std::to_string(p.material) + " out of range");
            }
            auto pos = p.attributes.find("POSITION");
            if (pos == p.attributes.end()) ctx.fail(what + ": no POSITION attribute");
            for (const auto& [name, index] : p.attributes) {
                expect_accessor(m, index, what + " attribute " + name, ctx);
            }
            for (const auto& target : p.targets) {
                for (const auto& [name, index] : target) {
                    expect_accessor(m, index, what + " morph target " + name, ctx);
                }
            }
            if (p.targets.size() != mesh.primitives[0].targets.size())
                ctx.fail(what + " has " + std::to_string(p.targets.size()) +
                         " morph targets but primitive 0 has " +
                         std::to_string(mesh.primitives[0].targets.size()) +
                         " (every primitive of a mesh has as many)");
            const tinygltf::Accessor& pa = m.accessors[static_cast<std::size_t>(pos->second)];
            validate_morph_targets(m, p, pa.count, quantized, what, ctx);
            // Compressed geometry clshade cannot decode: without an uncompressed fallback its
            // accessors have no data (they would read as zeros, an empty mesh).
            for (const char* compression : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"})
                if (p.extensions.count(compression) && pa.bufferView < 0)
                    ctx.fail(what + " is compressed with " + compression +
                             ", which clshade does not decode; decompress the file first (e.g. gltf-transform)");
            for (const auto& [name, index] : p.attributes) {
                const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
                if (a.count != pa.count) {
                    ctx.fail(what + ": attribute " + name + " has " + std::to_string(a.count) +
                             " elements but POSITION has " + std::to_string(pa.count));
                }
                const std::string rule = attribute_type_rule(name, a, quantized, false);
                if (!rule.empty()) ctx.fail(what + ": attribute " + name + " must be " + rule);
                // Skinning reads JOINTS_n with WEIGHTS_n: one without the other would be skipped unsaid.
                for (const auto& [set, other] :
                     {std::pair{"JOINTS_", "WEIGHTS_"}, std::pair{"WEIGHTS_", "JOINTS_"}})
                    if (name.rfind(set, 0) == 0 &&
                        !p.attributes.count(other + name.substr(std::string(set).size())))
                        ctx.fail(what + ": attribute " + name + " has no " + other +
                                 name.substr(std::string(set).size()) + " beside it");
            }
            if (p.indices != -1) {
                expect_accessor(m, p.indices, what + " indices", ctx);
                const tinygltf::Accessor& ia = m.accessors[static_cast<std::size_t>(p.indices)];
                const int ct = ia.componentType;
                if (ia.type != TINYGLTF_TYPE_SCALAR ||
                    (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                     ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                     ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
                    ctx.fail(what +
                             ": indices must be SCALAR unsigned byte, short or int "
                             "(wrong component type or type)");
                }
            }
        }
    }
}

// Skins: joints that are nodes, inverse bind matrices (float MAT4, one per joint at least).
void validate_skins(const Model& m, const Context& ctx) {
    for (std::size_t si = 0; si < m.skins.size(); ++si) {
        const tinygltf::Skin& skin = m.skins[si];
        const std::string what =
            "skin " + std::to_string(si) + (skin.name.empty() ? "" : " '" + skin.name + "'");
        if (skin.joints.empty()) ctx.fail(what + " has no joints");
        for (int joint : skin.joints)
            if (!in_range(joint, m.nodes.size()))
                ctx.fail(what + ": joint node " + std::to_string(joint) + " out of range");
        if (skin.inverseBindMatrices >= 0) {
            expect_accessor(m, skin.inverseBindMatrices, what + " inverseBindMatrices", ctx);
            const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(skin.inverseBindMatrices)];
            if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.type != TINYGLTF_TYPE_MAT4)
                ctx.fail(what + " inverseBindMatrices must be float MAT4 (wrong component type or type)");
            if (a.count < skin.joints.size())
                ctx.fail(what + " inverseBindMatrices has " + std::to_string(a.count) + " matrices for " +
                         std::to_string(skin.joints.size()) + " joints");
        }
    }
}

void check_finite(const std::vector<double>& values, std::size_t expected, const std::string& what,
                  const Context& ctx) {
    if (values.empty()) return;
    if (values.size() != expected) {
        ctx.fail(what + " must have " + std::to_string(expected) + " numbers, not " +
                 std::to_string(values.size()));
    }
    for (double v : values) to_finite_float(v, ctx, what);
}

void validate_nodes(const LoadedFile& file, const Context& ctx) {
    const Model& m = file.model;
    const std::size_t n = m.nodes.size();
    std::vector<int> parent(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
        const tinygltf::Node& node = m.nodes[i];
        const std::string what = "node " + std::to_string(i);
        if (node.mesh != -1 && !in_range(node.mesh, m.meshes.size())) {
            ctx.fail(what + ": mesh index " + std::to_string(node.mesh) + " out of range");
        }
        if (node.camera != -1 && !in_range(node.camera, m.cameras.size())) {
            ctx.fail(what + ": camera index " + std::to_string(node.camera) + " out of range");
        }
        if (node.skin != -1 && !in_range(node.skin, m.skins.size())) {
            ctx.fail(what + ": skin index " + std::to_string(node.skin) + " out of range");
        }
        if (node.skin != -1 && node.mesh != -1)
            for (const tinygltf::Primitive& p : m.meshes[static_cast<std::size_t>(node.mesh)].primitives)
                if (!p.attributes.count("JOINTS_0") || !p.attributes.count("WEIGHTS_0"))
                    ctx.fail(what + " has a skin but its mesh " + std::to_string(node.mesh) +
                             " has a primitive without JOINTS_0 and WEIGHTS_0");
        if (!node.weights.empty()) {
            const tinygltf::Mesh* mesh =
                node.mesh >= 0 ? &m.meshes[static_cast<std::size_t>(node.mesh)] : nullptr;
            const std::size_t targets =
                mesh && !mesh->primitives.empty() ? mesh->primitives[0].targets.size() : 0;
            if (node.weights.size() != targets)
                ctx.fail(what + ": weights has " + std::to_string(node.weights.size()) +
                         " entries but its mesh has " + std::to_string(targets) + " morph targets");
            for (double w : node.weights) to_finite_float(w, ctx, what + " weights");
        }
        auto ext = node.extensions.find("KHR_lights_punctual");
        if (ext != node.extensions.end()) {
            const tinygltf::Value& v = ext->second;
            if (!v.IsObject() || !v.Get("light").IsInt() ||
                !in_range(v.Get("light").GetNumberAsInt(), m.lights.size())) {
                ctx.fail(what + ": KHR_lights_punctual light index out of range");
            }
        }
        check_finite(node.matrix, 16, what + " matrix", ctx);
        check_finite(node.translation, 3, what + " translation", ctx);
        check_finite(node.rotation, 4, what + " rotation", ctx);
        check_finite(node.scale, 3, what + " scale", ctx);
        if (node.matrix.size() == 16) {
            // glTF requires a TRS-decomposable matrix: its bottom row is (0, 0, 0, 1).
            const double* r = node.matrix.data();
            if (std::fabs(r[3]) > 1e-6 || std::fabs(r[7]) > 1e-6 || std::fabs(r[11]) > 1e-6 ||
                std::fabs(r[15] - 1.0) > 1e-6) {
                ctx.fail(what + " matrix is not affine (bottom row must be 0 0 0 1)");
            }
        }
        if (node.rotation.size() == 4) {
            const double len2 =
                node.rotation[0] * node.rotation[0] + node.rotation[1] * node.rotation[1] +
                node.rotation[2] * node.rotation[2] + node.rotation[3] * node.rotation[3];
            if (!(len2 > 1e-12)) ctx.fail(what + " rotation is a zero quaternion");
        }
        for (int c : node.children) {
            if (!in_range(c, n)) {
                ctx.fail(what + ": child index " + std::to_string(c) + " out of range");
            }
            const auto child = static_cast<std::size_t>(c);
            if (child == i) ctx.fail(what + " is its own child (node cycle)");
            if (parent[child] != -1) {
                ctx.fail("node " + std::to_string(c) + " has two parents (nodes " +
                         std::to_string(parent[child]) + " and " + std::to_string(i) +
                         "); glTF nodes form a tree");
            }
            parent[child] = static_cast<int>(i);
        }
    }
    // With one parent each, a cycle is a parent chain that comes back to itself. Colours:
    // 0 not seen, 1 on the chain being walked, 2 known to reach a root.
    std::vector<unsigned char> colour(n, 0);
    std::vector<std::size_t> chain;
    for (std::size_t start = 0; start < n; ++start) {
        chain.clear();
        int x = static_cast<int>(start);
        while (x != -1 && colour[static_cast<std::size_t>(x)] == 0) {
            colour[static_cast<std::size_t>(x)] = 1;
            chain.push_back(static_cast<std::size_t>(x));
            x = parent[static_cast<std::size_t>(x)];
        }
        if (x != -1 && colour[static_cast<std::size_t>(x)] == 1) {
            ctx.fail("node cycle through node " + std::to_string(x));
        }
        for (std::size_t c : chain) colour[c] = 2;
    }
    // Scenes list roots only.
    if (m.defaultScene < -1 ||
        (m.defaultScene >= 0 && !in_range(m.defaultScene, m.scenes.size()))) {
        ctx.fail("default scene index " + std::to_string(m.defaultScene) + " out of range");
    }
    for (std::size_t s = 0; s < m.scenes.size(); ++s) {
        std::vector<unsigned char> listed(n, 0);
        const std::string what = "scene " + std::to_string(s);
        for (int r : m.scenes[s].nodes) {
            if (!in_range(r, n)) {
                ctx.fail(what + ": node index " + std::to_string(r) + " out of range");
            }
            const auto root = static_cast<std::size_t>(r);
            if (parent[root] != -1) {
                ctx.fail(what + " lists node " + std::to_string(r) + ", which is a child of node " +
                         std::to_string(parent[root]));
            }
            if (listed[root]) ctx.fail(what + " lists node " + std::to_string(r) + " twice");
            listed[root] = 1;
        }
    }
}

void validate_textures(const Model& m, const Context& ctx) {
    for (std::size_t i = 0; i < m.textures.size(); ++i) {
        const tinygltf::Texture& t = m.textures[i];
        const std::string what = "texture " + std::to_string(i);
        if (t.source != -1 && !in_range(t.source, m.images.size())) {
            ctx.fail(what + ": image index " + std::to_string(t.source) + " out of range");
        }
        if (t.sampler != -1 && !in_range(t.sampler, m.samplers.size())) {
            ctx.fail(what + ": sampler index " + std::to_string(t.sampler) + " out of range");
        }
    }
}

}  // namespace

const char* mode_name(int mode) {
    switch (mode) {
        case TINYGLTF_MODE_POINTS:
            return "points";
        case TINYGLTF_MODE_LINE:
            return "lines";
        case TINYGLTF_MODE_LINE_LOOP:
            return "line loops";
        case TINYGLTF_MODE_LINE_STRIP:
            return "line strips";
        default:
            return nullptr;
    }
}

std::uint64_t accessor_element_size(int component_type, int type) {
    const int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(component_type));
    const int count = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(type));
    if (size <= 0 || count <= 0) return 0;
    const auto cs = static_cast<std::uint64_t>(size);
    // Matrix columns start on 4-byte boundaries (glTF 2.0, "Data Alignment").
    std::uint64_t rows = 0;
    if (type == TINYGLTF_TYPE_MAT2) rows = 2;
    if (type == TINYGLTF_TYPE_MAT3) rows = 3;
    if (rows != 0) return rows * ((rows * cs + 3) / 4 * 4);
    return cs * static_cast<std::uint64_t>(count);
}

void validate_model(const LoadedFile& file, const Context& ctx) {
    const Model& m = file.model;
    validate_buffer_views(m, ctx);
    validate_accessors(m, ctx);
    validate_meshes(m, ctx);
    validate_skins(m, ctx);
    validate_nodes(file, ctx);
    validate_textures(m, ctx);
    for (std::size_t i = 0; i < m.lights.size(); ++i) {
        convert_light(file, static_cast<int>(i), glm::dmat4(1.0), "", ctx);
    }
    for (std::size_t i = 0; i < m.cameras.size(); ++i) {
        if (m.cameras[i].type == "perspective") {
            convert_camera(m.cameras[i], glm::dmat4(1.0), ctx, "camera " + std::to_string(i));
        }
    }
}

}  // namespace clshade::gltf
