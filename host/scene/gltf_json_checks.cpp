// Checks on the raw JSON that tinygltf's copy cannot be trusted with:
//  - asset.version (and minVersion) must name glTF 2.0: a "3.0" file would otherwise load;
//  - every extensionsRequired entry must be one clshade implements: the spec says a loader
//    that does not support a required extension must refuse the file;
//  - a material's or node's extension that clshade implements must be a JSON object;
//  - every integer-valued property (indices, offsets, counts, enums) must be a whole number
//    in 0 .. 2^31 - 1. tinygltf stores them in `int`, so 2^32 silently became 0, 2^31 wrapped
//    negative, 2^64 was dropped, and -1 or 0.5 were read as "absent".
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>

#include "scene/gltf_internal.hpp"

namespace clshade::gltf {
namespace {

// The extensions whose meaning clshade implements (host/scene/lights.cpp, materials.cpp,
// instancing.cpp, variants.cpp; KHR_mesh_quantization: gltf_validate.cpp's attribute types, read by
// gltf_accessors.cpp).
const std::set<std::string>& supported_extensions() {
    static const std::set<std::string> names{"EXT_mesh_gpu_instancing",
                                             "KHR_lights_punctual",
                                             "KHR_materials_emissive_strength",
                                             "KHR_materials_ior",
                                             "KHR_materials_pbrSpecularGlossiness",
                                             "KHR_materials_specular",
                                             "KHR_materials_unlit",
                                             "KHR_materials_variants",
                                             "KHR_mesh_quantization",
                                             "KHR_texture_transform"};
    return names;
}

// glTF 2.0 properties whose values are integers (schema type "integer"), wherever they
// appear; under "children", "nodes", "joints" and "variants" (KHR_materials_variants' mappings)
// as array elements, under "attributes" and
// "targets" as object members. Keys that hold objects in some places ("indices" of a sparse
// accessor, "nodes" at the top level) are only checked where they hold numbers.
const std::set<std::string>& integer_properties() {
    static const std::set<std::string> names{
        "buffer", "bufferView", "byteOffset", "byteLength", "byteStride", "count", "componentType",
        "indices", "material", "mode", "mesh", "camera", "skin", "scene", "source", "sampler",
        "index", "texCoord", "magFilter", "minFilter", "wrapS", "wrapT", "target", "node",
        "inverseBindMatrices", "skeleton", "input", "output", "light"};
    return names;
}
const std::set<std::string>& integer_containers() {
    static const std::set<std::string> names{"children",   "nodes",   "joints",
                                             "attributes", "targets", "variants"};
    return names;
}

constexpr double kMaxIndex = double(std::numeric_limits<int>::max());

void check_integer(const nlohmann::json& value, const std::string& where, const Context& ctx) {
    if (!value.is_number()) return;  // a wrong type is tinygltf's to report
    const double v = value.get<double>();
    const bool whole = value.is_number_integer() || (std::isfinite(v) && std::floor(v) == v);
    const bool in_range = value.is_number_unsigned() ? value.get<std::uint64_t>() <= std::uint64_t(kMaxIndex)
                                                     : (v >= 0 && v <= kMaxIndex);
    if (!whole || !in_range)
        ctx.fail(where + ": " + value.dump() + " is not a whole number in 0 .. 2147483647");
}

void check_integers(const nlohmann::json& node, const std::string& where, const Context& ctx, int depth) {
    if (depth > int(kMaxJsonDepth)) return;  // bounded before this runs; a second guard
    if (node.is_array()) {
        for (std::size_t i = 0; i < node.size(); ++i)
            check_integers(node[i], where + "[" + std::to_string(i) + "]", ctx, depth + 1);
        return;
    }
    if (!node.is_object()) return;
    for (auto it = node.begin(); it != node.end(); ++it) {
        const std::string& key = it.key();
        if (key == "extras") continue;  // application data: anything goes
        const std::string here = where.empty() ? key : where + "." + key;
        const nlohmann::json& value = it.value();
        if (integer_properties().count(key)) check_integer(value, here, ctx);
        if (integer_containers().count(key) && (value.is_array() || value.is_object())) {
            for (auto e = value.begin(); e != value.end(); ++e) {
                const std::string element =
                    value.is_array() ? here + "[" + std::to_string(e - value.begin()) + "]" : here + "." + e.key();
                if (e->is_number()) check_integer(*e, element, ctx);
            }
        }
        check_integers(value, here, ctx, depth + 1);
    }
}

void check_version(const nlohmann::json& root, const Context& ctx) {
    auto asset = root.find("asset");
    if (asset == root.end() || !asset->is_object()) ctx.fail("asset is missing (every glTF file has one)");
    auto version = asset->find("version");
    if (version == asset->end() || !version->is_string()) ctx.fail("asset.version is missing");
    auto major_of = [&](const std::string& text, const char* what) {
        const std::size_t dot = text.find('.');
        const std::string major = text.substr(0, dot);
        if (dot == std::string::npos || major.empty() || major.find_first_not_of("0123456789") != std::string::npos ||
            text.size() == dot + 1 || text.find_first_not_of("0123456789", dot + 1) != std::string::npos)
            ctx.fail(std::string(what) + " '" + text + "' is not of the form MAJOR.MINOR");
        return std::stoul(major.size() > 6 ? std::string("999999") : major);
    };
    const std::string v = version->get<std::string>();
    if (major_of(v, "asset.version") != 2) ctx.fail("asset.version '" + v + "' is not glTF 2.x; clshade reads glTF 2.0");
    auto minimum = asset->find("minVersion");
    if (minimum != asset->end() && minimum->is_string()) {
        const std::string m = minimum->get<std::string>();
        if (major_of(m, "asset.minVersion") != 2 || m != "2.0")
            ctx.fail("asset.minVersion '" + m + "' asks for a newer loader; clshade reads glTF 2.0");
    }
}

void check_required_extensions(const nlohmann::json& root, const Context& ctx) {
    auto required = root.find("extensionsRequired");
    if (required == root.end() || !required->is_array()) return;
    for (const auto& e : *required) {
        if (!e.is_string()) ctx.fail("extensionsRequired holds a non-string");
        const std::string name = e.get<std::string>();
        if (supported_extensions().count(name)) continue;
        if (name == "KHR_draco_mesh_compression" || name == "EXT_meshopt_compression")
            ctx.fail(name + " (compressed meshes) is not supported; decompress the file first (e.g. gltf-transform)");
        ctx.fail("the file requires extension " + name + ", which clshade does not implement");
    }
}

// The extension objects of materials and nodes: tinygltf drops one that is not a JSON object
// (say `true`), which would leave an unlit material lit, or an instanced mesh drawn once,
// without a word.
void check_extension_objects(const nlohmann::json& root, const char* array, const Context& ctx) {
    auto items = root.find(array);
    if (items == root.end() || !items->is_array()) return;
    for (std::size_t i = 0; i < items->size(); ++i) {
        const nlohmann::json& item = (*items)[i];
        if (!item.is_object()) continue;  // tinygltf's to report
        auto extensions = item.find("extensions");
        if (extensions == item.end() || !extensions->is_object()) continue;
        for (auto e = extensions->begin(); e != extensions->end(); ++e)
            if (supported_extensions().count(e.key()) && !e->is_object())
                ctx.fail(std::string(array) + "[" + std::to_string(i) + "].extensions." + e.key() +
                         " is not a JSON object");
    }
}

}  // namespace

std::vector<std::string> unsupported_optional_extensions(const nlohmann::json& root) {
    std::vector<std::string> names;
    auto used = root.find("extensionsUsed");
    if (used == root.end() || !used->is_array()) return names;
    for (const auto& e : *used)
        if (e.is_string() && !supported_extensions().count(e.get<std::string>()) &&
            std::find(names.begin(), names.end(), e.get<std::string>()) == names.end())
            names.push_back(e.get<std::string>());
    return names;
}

void check_raw_json(const nlohmann::json& root, const Context& ctx) {
    if (!root.is_object()) ctx.fail("the top level is not a JSON object");
    check_version(root, ctx);
    check_required_extensions(root, ctx);
    check_extension_objects(root, "materials", ctx);
    check_extension_objects(root, "nodes", ctx);
    check_integers(root, "", ctx, 0);
}

}  // namespace clshade::gltf
