// EXT_mesh_gpu_instancing: a mesh node drawn once per instance, each placed by its own
// translation, rotation and scale (the extension's TRANSLATION, ROTATION and SCALE attributes,
// one element per instance; an absent one is the identity) after the node's world transform:
// world x T x R x S, as the extension defines it. The node's mesh is drawn at the instances
// only, not also at the node. The loader flattens every instance into its own copy of the mesh
// (the BVH has no instance level), so each instance costs its triangles, and the copies are
// bounded on their own (kMaxInstancedVertices, checked by the loader before it copies): a small
// file could otherwise ask for gigabytes.
//
// Types (the extension's): TRANSLATION and SCALE float VEC3, or with KHR_mesh_quantization also
// byte or short, normalized or not; ROTATION a VEC4 quaternion (x, y, z, w) of float or
// normalized byte or short, normalised as node rotations are. Every attribute has the same
// count; a quaternion of length 0 is an error, as are accessors out of range, other types and
// numbers that are not finite. Other attributes (an application's "_ID" and the like) are not read.
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>

#include "scene/gltf_internal.hpp"

namespace clshade::gltf {
namespace {

bool integer_component(int type, bool normalized_only, bool normalized) {
    const bool integer = type == TINYGLTF_COMPONENT_TYPE_BYTE || type == TINYGLTF_COMPONENT_TYPE_SHORT;
    return integer && (normalized || !normalized_only);
}

// The attribute's accessor index (-1: absent), checked against the extension's types.
int instance_attribute(const tinygltf::Model& model, const tinygltf::Value& attributes, const char* name,
                       bool quantized, const Context& ctx, const std::string& what) {
    if (!attributes.Has(name)) return -1;
    const std::string here = what + " EXT_mesh_gpu_instancing " + name;
    const tinygltf::Value& v = attributes.Get(name);
    if (!v.IsInt() || v.GetNumberAsInt() < 0 || std::size_t(v.GetNumberAsInt()) >= model.accessors.size())
        ctx.fail(here + ": accessor index out of range");
    const int index = v.GetNumberAsInt();
    const tinygltf::Accessor& a = model.accessors[std::size_t(index)];
    const bool rotation = std::string(name) == "ROTATION";
    const bool shape = a.type == (rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3);
    const bool component = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                           (rotation ? integer_component(a.componentType, true, a.normalized)
                                     : quantized && integer_component(a.componentType, false, a.normalized));
    if (!shape || !component)
        ctx.fail(here + " must be " +
                 (rotation ? std::string("VEC4 of float or normalized byte/short")
                           : std::string("float VEC3") +
                                 (quantized ? " or VEC3 of byte/short (KHR_mesh_quantization)" : "")) +
                 " (wrong component type or type)");
    return index;
}

}  // namespace

std::vector<glm::dmat4> instance_matrices(const tinygltf::Model& model, const tinygltf::Node& node,
                                          bool quantized, const Context& ctx, const std::string& what) {
    auto ext = node.extensions.find("EXT_mesh_gpu_instancing");
    if (ext == node.extensions.end()) return {};
    // (tinygltf keeps an empty object as no value: absent, empty and not an object read alike.)
    static const tinygltf::Value none;
    const tinygltf::Value& attributes = ext->second.IsObject() ? ext->second.Get("attributes") : none;
    const int translation = instance_attribute(model, attributes, "TRANSLATION", quantized, ctx, what);
    const int rotation = instance_attribute(model, attributes, "ROTATION", quantized, ctx, what);
    const int scale = instance_attribute(model, attributes, "SCALE", quantized, ctx, what);
    if (translation < 0 && rotation < 0 && scale < 0)
        ctx.fail(what +
                 " EXT_mesh_gpu_instancing has none of TRANSLATION, ROTATION and SCALE in its attributes");
    std::size_t count = 0;
    bool counted = false;
    for (const auto& [index, name] : {std::pair{translation, "TRANSLATION"}, std::pair{rotation, "ROTATION"},
                                      std::pair{scale, "SCALE"}}) {
        if (index < 0) continue;
        const std::size_t n = model.accessors[std::size_t(index)].count;
        if (counted && n != count)
            ctx.fail(what + " EXT_mesh_gpu_instancing " + name + " has " + std::to_string(n) +
                     " elements, another attribute " + std::to_string(count) + " (one per instance in each)");
        count = n, counted = true;
    }
    const std::string prefix = what + " EXT_mesh_gpu_instancing ";
    const std::vector<glm::dvec3> t = translation >= 0
                                          ? read_float_vec3(model, translation, ctx, prefix + "TRANSLATION")
                                          : std::vector<glm::dvec3>(count, glm::dvec3(0.0));
    const std::vector<glm::dvec4> r = rotation >= 0
                                          ? read_float_vec4(model, rotation, ctx, prefix + "ROTATION")
                                          : std::vector<glm::dvec4>(count, glm::dvec4(0, 0, 0, 1));
    const std::vector<glm::dvec3> s = scale >= 0 ? read_float_vec3(model, scale, ctx, prefix + "SCALE")
                                                 : std::vector<glm::dvec3>(count, glm::dvec3(1.0));
    std::vector<glm::dmat4> matrices(count);
    for (std::size_t i = 0; i < count; ++i) {
        const glm::dquat q(r[i].w, r[i].x, r[i].y, r[i].z);  // glm takes w first
        if (!(glm::length(q) > 0.0))
            ctx.fail(prefix + "ROTATION element " + std::to_string(i) + " is a quaternion of length 0");
        matrices[i] =
            glm::scale(glm::translate(glm::dmat4(1.0), t[i]) * glm::mat4_cast(glm::normalize(q)), s[i]);
    }
    return matrices;
}

}  // namespace clshade::gltf
