// KHR_materials_variants: a file may name variants of its look (the root extension's
// `variants`, each with a name) and map each primitive to another material per variant (the
// primitive extension's `mappings`: a material and the variants it stands for). The loader draws
// the default materials (each primitive's `material`) unless LoadOptions::variant names a
// variant; then each primitive takes the material its mapping gives that variant, or its
// default where none does. A variant name the file lacks is an input error that lists the
// file's; so are malformed entries (a variant without a name, indices out of range, a variant
// mapped twice in one primitive).
#include <string>

#include "scene/gltf_internal.hpp"

namespace clshade::gltf {
namespace {

const tinygltf::Value& variants_extension(const tinygltf::ExtensionMap& extensions) {
    static const tinygltf::Value none;
    auto it = extensions.find("KHR_materials_variants");
    return it == extensions.end() ? none : it->second;
}

// An index in 0 .. size - 1, as a JSON integer; else an input error naming `what`.
std::size_t index_in(const tinygltf::Value& v, std::size_t size, const Context& ctx,
                     const std::string& what) {
    if (!v.IsInt() || v.GetNumberAsInt() < 0 || std::size_t(v.GetNumberAsInt()) >= size)
        ctx.fail(what + " out of range");
    return std::size_t(v.GetNumberAsInt());
}

}  // namespace

std::vector<std::string> material_variants(const tinygltf::Model& model, const Context& ctx) {
    const tinygltf::Value& ext = variants_extension(model.extensions);
    std::vector<std::string> names;
    if (!ext.IsObject()) return names;
    const tinygltf::Value& variants = ext.Get("variants");
    if (!variants.IsArray()) ctx.fail("KHR_materials_variants has no variants array");
    for (std::size_t i = 0; i < variants.ArrayLen(); ++i) {
        const tinygltf::Value& entry = variants.Get(int(i));
        if (!entry.IsObject() || !entry.Get("name").IsString())
            ctx.fail("KHR_materials_variants variant " + std::to_string(i) + " has no name");
        names.push_back(entry.Get("name").Get<std::string>());
    }
    return names;
}

int variant_material(const tinygltf::Model& model, const tinygltf::Primitive& prim, int variant,
                     std::size_t variant_count, const Context& ctx, const std::string& what) {
    const tinygltf::Value& ext = variants_extension(prim.extensions);
    if (!ext.IsObject()) return prim.material;
    const std::string here = what + " KHR_materials_variants";
    const tinygltf::Value& mappings = ext.Get("mappings");
    if (!mappings.IsArray()) ctx.fail(here + " has no mappings array");
    int chosen = prim.material;
    std::vector<bool> mapped(variant_count, false);
    for (std::size_t k = 0; k < mappings.ArrayLen(); ++k) {
        const tinygltf::Value& mapping = mappings.Get(int(k));
        const std::string entry = here + " mapping " + std::to_string(k);
        if (!mapping.IsObject()) ctx.fail(entry + " is not an object");
        const std::size_t material =
            index_in(mapping.Get("material"), model.materials.size(), ctx, entry + " material");
        const tinygltf::Value& variants = mapping.Get("variants");
        if (!variants.IsArray()) ctx.fail(entry + " has no variants array");
        for (std::size_t j = 0; j < variants.ArrayLen(); ++j) {
            const std::size_t v = index_in(variants.Get(int(j)), variant_count, ctx, entry + " variant");
            if (mapped[v]) ctx.fail(here + " maps variant " + std::to_string(v) + " twice");
            mapped[v] = true;
            if (int(v) == variant) chosen = int(material);
        }
    }
    return chosen;
}

}  // namespace clshade::gltf
