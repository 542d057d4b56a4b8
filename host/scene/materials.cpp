// glTF PBR metallic-roughness material -> clshade::Material (Phong-style coefficients);
// KHR_materials_pbrSpecularGlossiness in its place where a material has it
// (apply_specular_glossiness, below).
//
// Mapping (the factors; of the textures, baseColorTexture multiplies the base colour,
// metallicRoughnessTexture the metallic and roughness factors, emissiveTexture the emission
// and occlusionTexture the ambient term; normalTexture tilts the shading normal, scene.hpp):
//
//   kd       = baseColorFactor.rgb · (1 - metallic)      (alpha is ignored; a metal has no
//                                                         diffuse lobe: glTF's BRDF mixes the
//                                                         dielectric lobe out as metallic -> 1,
//                                                         glTF 2.0 spec, Appendix B.3)
//   ka       = kd                                        (the source text uses k_d for k_a)
//   ks       = mix(F0_dielectric, baseColorFactor.rgb, metallic)
//              F0_dielectric = min(F0_ior * specularColorFactor, 1) * specularFactor
//              F0_ior        = ((ior - 1) / (ior + 1))^2
//              specularFactor, specularColorFactor from KHR_materials_specular (defaults 1
//              and [1,1,1]); ior from KHR_materials_ior (default 1.5, so F0_ior = 0.04).
//              This is the glTF F0 (reflectance at normal incidence): without either
//              extension ks = 0.04·(1 - metallic) + baseColor·metallic. The extension's
//              specularTexture (alpha) and specularColorTexture (rgb, sRGB) multiply the two
//              factors per point (Material::specular_texture, specular_colour_texture).
//   ns       = max(2/α² - 2, 1) with α = roughness² (the Blinn-Phong exponent whose lobe
//              matches a Beckmann distribution of roughness α, Walter et al. 2007), at least 1:
//              roughness from 0.904 to 1 gives the broad cos¹ lobe rather than n = 0, which
//              added a flat ks·E to every lit pixel.
//   emission = emissiveFactor * KHR_materials_emissive_strength.emissiveStrength (default 1)
//   double_sided       = doubleSided
//   base_color_texture = pbrMetallicRoughness.baseColorTexture.index (-1: none; turned into
//                        a Scene::textures index by material_textures.cpp), whose colour t
//                        multiplies baseColor: kd·t, ka·t, and ks + ks_base·(t - 1) with
//                        ks_base = baseColorFactor.rgb · metallic (the base colour's share of ks)
//   metallic_roughness_texture = metallicRoughnessTexture.index (linear): at each point
//                        metallic·t.b and roughness·t.g give kd, ka, ks and ns by the rules
//                        above, from base_color = baseColorFactor.rgb (times the base colour
//                        texel) and f0_dielectric, which the material keeps for it
//   emissive_texture   = emissiveTexture.index when the emission is not 0: emission·t
//   occlusion_texture  = occlusionTexture.index: ka·(1 + strength·(ao - 1)), ao the texture's
//                        red channel (linear), strength = occlusionTexture.strength clamped to
//                        [0, 1] (glTF's range), as glTF applies occlusion to indirect light only
//                        (ambient here; direct lights are not occluded)
//
// Clamps and checks:
//   - metallicFactor and roughnessFactor are clamped to [0, 1] (their glTF range).
//   - ns is clamped to [1, 1e6] (extras "ns" may still ask for 0, a flat lobe, which the
//     kernels evaluate with 0^0 = 1) and roughness at or below (2 / (1e6 + 2))^(1/4) ≈ 0.0376 gives ns = 1e6
//     (a mirror-like highlight that float pow() still evaluates without overflow trouble).
//   - F0_dielectric is clamped to at most 1 per channel, as KHR_materials_specular says.
//   - ior must be 0 or >= 1 (KHR_materials_ior); every factor must be finite, and colour,
//     emissive and specular factors must not be negative; anything else is an InputError.
//
// `extras` overrides (applied last, each a number or, for colours, a 3-array, finite and
// non-negative): "kd", "ka", "ks" and "ns". ka follows an overridden kd unless "ka" is
// given too. An "ns" above 1e6 is clamped to 1e6 like a derived one. Any of kd, ka, ks given
// replaces the base colour, texture and all: the material then has no base colour texture
// and no metallic-roughness, specular-glossiness or KHR_materials_specular texture (the
// emissive and occlusion textures stay); "ns" given drops the metallic-roughness and
// specular-glossiness textures too (they make the exponent).
//
// Alpha (alphaMode, alphaCutoff; docs/ARCHITECTURE.md): OPAQUE ignores alpha; MASK cuts out
// fragments whose alpha is below alphaCutoff (default 0.5); BLEND is rendered as MASK at 0.5,
// with a warning. A material whose baseColorFactor alpha is below the cutoff is cut out wholly
// (Material::cut_out: the loader leaves its triangles out of the scene, hence out of the
// raster, shadow and path rays alike; texels are at most 1, and so is a vertex colour's alpha
// but for a float one above 1, which does not bring such a material back). With a
// baseColorTexture or vertex colours, each fragment is tested with their alpha too
// (Material::alpha_cutoff, base_alpha; the rasteriser tests, host/scene/alpha_mask.hpp).
// Another alphaMode is an InputError.
//
// KHR_materials_unlit (make_unlit, applied after the rules above but for the extras, which it
// does not read): emission = baseColorFactor.rgb (diffuseFactor's for a specular-glossiness
// material), times the base colour texel and vertex colour at each point; ka = kd = ks = 0; no
// texture but the base colour's; emissiveFactor and KHR_materials_emissive_strength unused, as
// the extension says every property but the base colour, alpha and double-sidedness is.
//
// A primitive without a material uses default_material(): kd 0.8, ka = kd, ks 0, ns 1.
#include <algorithm>
#include <cmath>
#include <string>

#include "scene/gltf_internal.hpp"

namespace clshade::gltf {
namespace {

constexpr float kMaxNs = CLS_MAX_DERIVED_NS;
constexpr double kMinDerivedNs = CLS_MIN_DERIVED_NS;  // the broadest lobe a roughness maps to (see above)

// Blinn-Phong exponent for a glTF roughness, clamped as documented above.
float roughness_to_ns(float roughness) {
    const double r = std::clamp(static_cast<double>(roughness), 0.0, 1.0);
    const double alpha2 = (r * r) * (r * r);
    if (alpha2 <= 2.0 / (static_cast<double>(kMaxNs) + 2.0)) return kMaxNs;
    return static_cast<float>(std::clamp(2.0 / alpha2 - 2.0, kMinDerivedNs, static_cast<double>(kMaxNs)));
}

float factor(double v, bool non_negative, const Context& ctx, const std::string& what) {
    const float f = to_finite_float(v, ctx, what);
    if (non_negative && f < 0.0f) ctx.fail(what + " must not be negative");
    return f;
}

glm::vec3 colour(const std::vector<double>& v, std::size_t expected, glm::vec3 fallback,
                 const Context& ctx, const std::string& what) {
    if (v.empty()) return fallback;
    if (v.size() != expected) {
        ctx.fail(what + " must have " + std::to_string(expected) + " numbers");
    }
    glm::vec3 out;
    for (int i = 0; i < 3; ++i) out[i] = factor(v[static_cast<std::size_t>(i)], true, ctx, what);
    return out;
}

// Number-valued member of an extension object, or `fallback` when absent.
float ext_number(const tinygltf::Value& ext, const char* key, float fallback, const Context& ctx,
                 const std::string& what) {
    if (!ext.IsObject() || !ext.Has(key)) return fallback;
    const tinygltf::Value& v = ext.Get(key);
    if (!v.IsNumber()) ctx.fail(what + "." + key + " must be a number");
    return factor(v.GetNumberAsDouble(), false, ctx, what + "." + key);
}

const tinygltf::Value& extension(const tinygltf::Material& m, const char* name) {
    static const tinygltf::Value none;
    auto it = m.extensions.find(name);
    return it == m.extensions.end() ? none : it->second;
}

void check_texture(int index, const tinygltf::Model& model, const Context& ctx,
                   const std::string& what) {
    if (index != -1 && (index < 0 || static_cast<std::size_t>(index) >= model.textures.size())) {
        ctx.fail(what + ": texture index " + std::to_string(index) + " out of range");
    }
}

// Two numbers of an extension object (offset, scale), or `fallback` when absent.
glm::vec2 ext_pair(const tinygltf::Value& ext, const char* key, glm::vec2 fallback, const Context& ctx,
                   const std::string& what) {
    if (!ext.Has(key)) return fallback;
    const tinygltf::Value& v = ext.Get(key);
    if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
        ctx.fail(what + "." + key + " must be an array of 2 numbers");
    return {factor(v.Get(0).GetNumberAsDouble(), false, ctx, what + "." + key),
            factor(v.Get(1).GetNumberAsDouble(), false, ctx, what + "." + key)};
}

// A textureInfo as a TextureRef: its texture (checked), its texCoord, and its
// KHR_texture_transform, whose texCoord (when given) replaces the textureInfo's.
TextureRef texture_ref(int index, int tex_coord, const tinygltf::ExtensionMap& extensions,
                       const tinygltf::Model& model, const Context& ctx, const std::string& what) {
    check_texture(index, model, ctx, what);
    TextureRef ref;
    ref.index = index;
    const auto found = extensions.find("KHR_texture_transform");
    if (found != extensions.end()) {
        const tinygltf::Value& ext = found->second;
        const std::string ext_what = what + " KHR_texture_transform";
        if (!ext.IsObject()) ctx.fail(ext_what + " must be an object");
        ref.transform.offset = ext_pair(ext, "offset", glm::vec2(0.0f), ctx, ext_what);
        ref.transform.rotation = ext_number(ext, "rotation", 0.0f, ctx, ext_what);
        ref.transform.scale = ext_pair(ext, "scale", glm::vec2(1.0f), ctx, ext_what);
        if (ext.Has("texCoord")) {
            const tinygltf::Value& t = ext.Get("texCoord");
            if (!t.IsInt()) ctx.fail(ext_what + ".texCoord must be an integer");
            tex_coord = t.GetNumberAsInt();
        }
    }
    if (tex_coord < 0) ctx.fail(what + ".texCoord must not be negative");
    ref.texcoord = static_cast<uint32_t>(tex_coord);
    return ref;
}

// A colour of an extension object: `n` numbers (3 or 4), each finite and non-negative; the
// fourth, if any, in *alpha. `fallback` where absent.
glm::vec3 ext_colour(const tinygltf::Value& ext, const char* key, int n, glm::vec3 fallback, float* alpha,
                     const Context& ctx, const std::string& what) {
    if (!ext.Has(key)) return fallback;
    const tinygltf::Value& v = ext.Get(key);
    if (!v.IsArray() || v.ArrayLen() != static_cast<std::size_t>(n))
        ctx.fail(what + "." + key + " must be an array of " + std::to_string(n) + " numbers");
    float c[4];
    for (int i = 0; i < n; ++i) {
        if (!v.Get(i).IsNumber()) ctx.fail(what + "." + key + " must be numbers");
        c[i] = factor(v.Get(i).GetNumberAsDouble(), true, ctx, what + "." + key);
    }
    if (n == 4 && alpha) *alpha = c[3];
    return {c[0], c[1], c[2]};
}

// An extension's textureInfo object `key` (index, texCoord, KHR_texture_transform), as
// texture_ref reads a core one; none where absent.
TextureRef extension_texture_ref(const tinygltf::Value& ext, const char* key, const tinygltf::Model& model,
                                 const Context& ctx, const std::string& what) {
    if (!ext.Has(key)) return TextureRef{};
    const std::string info_what = what + "." + key;
    const tinygltf::Value& info = ext.Get(key);
    if (!info.IsObject() || !info.Get("index").IsInt())
        ctx.fail(info_what + " must be an object with an integer index");
    if (info.Has("texCoord") && !info.Get("texCoord").IsInt())
        ctx.fail(info_what + ".texCoord must be an integer");
    const int tex_coord = info.Has("texCoord") ? info.Get("texCoord").GetNumberAsInt() : 0;
    tinygltf::ExtensionMap extensions;
    if (info.Has("extensions") && info.Get("extensions").Has("KHR_texture_transform"))
        extensions["KHR_texture_transform"] = info.Get("extensions").Get("KHR_texture_transform");
    return texture_ref(info.Get("index").GetNumberAsInt(), tex_coord, extensions, model, ctx, info_what);
}

// KHR_materials_pbrSpecularGlossiness (archived by Khronos, common in older files) in place of
// the metallic-roughness model, as its specification computes the lobes:
//   kd = diffuseFactor.rgb · (1 - max(specularFactor)),  ks = specularFactor,
//   roughness = 1 - glossinessFactor,
// with diffuseTexture (sRGB) as the base colour texture: it multiplies kd and ka, and ks
// keeps no base-colour share (ks_base 0), as a dielectric's; and specularGlossinessTexture
// (Material::specular_glossiness_texture) multiplying specularFactor by its rgb and
// glossinessFactor by its alpha at each point, the rules above made again from them.
void apply_specular_glossiness(const tinygltf::Value& ext, const tinygltf::Model& model, const Context& ctx,
                               const std::string& material, Material& m, float& alpha) {
    const std::string what = material + " KHR_materials_pbrSpecularGlossiness";
    alpha = 1.0f;
    const glm::vec3 diffuse = ext_colour(ext, "diffuseFactor", 4, glm::vec3(1.0f), &alpha, ctx, what);
    const glm::vec3 specular = ext_colour(ext, "specularFactor", 3, glm::vec3(1.0f), nullptr, ctx, what);
    const float glossiness = std::clamp(ext_number(ext, "glossinessFactor", 1.0f, ctx, what), 0.0f, 1.0f);
    const glm::vec3 f0 = glm::min(specular, glm::vec3(1.0f));
    m.kd = diffuse * (1.0f - std::max({f0.x, f0.y, f0.z}));
    m.ka = m.kd;
    m.ks = f0;
    m.ks_base = glm::vec3(0.0f);
    m.base_color = diffuse;
    m.metallic = 0.0f;
    m.f0_dielectric = f0;
    m.roughness = 1.0f - glossiness;
    m.ns = roughness_to_ns(m.roughness);
    m.metallic_roughness_texture = m.specular_texture = m.specular_colour_texture = TextureRef{};
    m.base_color_texture = extension_texture_ref(ext, "diffuseTexture", model, ctx, what);
    m.specular_glossiness_texture = extension_texture_ref(ext, "specularGlossinessTexture", model, ctx, what);
}

}  // namespace

Material default_material() {
    Material m;
    m.name = "default";
    m.kd = glm::vec3(0.8f);
    m.ka = m.kd;
    m.ks = glm::vec3(0.0f);
    m.ns = 1.0f;
    return m;
}

Material convert_material(const tinygltf::Model& model, int index, const Context& ctx,
                          std::vector<std::string>& warnings) {
    const tinygltf::Material& src = model.materials[static_cast<std::size_t>(index)];
    const std::string what =
        "material " + std::to_string(index) + (src.name.empty() ? "" : " '" + src.name + "'");
    const tinygltf::PbrMetallicRoughness& pbr = src.pbrMetallicRoughness;

    Material m;
    m.name = src.name.empty() ? "material" + std::to_string(index) : src.name;
    const glm::vec3 base =
        colour(pbr.baseColorFactor, 4, glm::vec3(1.0f), ctx, what + " baseColorFactor");
    if (pbr.baseColorFactor.size() == 4) {
        factor(pbr.baseColorFactor[3], true, ctx, what + " baseColorFactor");
    }
    const float metallic =
        std::clamp(factor(pbr.metallicFactor, false, ctx, what + " metallicFactor"), 0.0f, 1.0f);
    const float roughness = factor(pbr.roughnessFactor, false, ctx, what + " roughnessFactor");

    const tinygltf::Value& spec = extension(src, "KHR_materials_specular");
    const std::string spec_what = what + " KHR_materials_specular";
    const float specular = ext_number(spec, "specularFactor", 1.0f, ctx, spec_what);
    if (specular < 0.0f) ctx.fail(spec_what + ".specularFactor must not be negative");
    const glm::vec3 specular_colour =
        ext_colour(spec, "specularColorFactor", 3, glm::vec3(1.0f), nullptr, ctx, spec_what);
    if (spec.IsObject()) {  // its textures: the factors' multipliers per point
        m.specular_texture = extension_texture_ref(spec, "specularTexture", model, ctx, spec_what);
        m.specular_colour_texture =
            extension_texture_ref(spec, "specularColorTexture", model, ctx, spec_what);
    }
    const std::string ior_what = what + " KHR_materials_ior";
    const float ior = ext_number(extension(src, "KHR_materials_ior"), "ior", 1.5f, ctx, ior_what);
    if (!(ior == 0.0f || ior >= 1.0f)) ctx.fail(ior_what + ".ior must be 0 or at least 1");
    const float f0_ior = ((ior - 1.0f) / (ior + 1.0f)) * ((ior - 1.0f) / (ior + 1.0f));
    m.f0_colour = glm::vec3(f0_ior) * specular_colour;
    m.specular_factor = specular;
    const glm::vec3 f0_dielectric = glm::min(m.f0_colour, glm::vec3(1.0f)) * specular;

    m.kd = base * (1.0f - metallic);
    m.ka = m.kd;
    m.ks = glm::mix(f0_dielectric, base, metallic);
    m.ks_base = base * metallic;
    m.ns = roughness_to_ns(roughness);
    m.base_color = base;
    m.metallic = metallic;
    m.roughness = std::clamp(roughness, 0.0f, 1.0f);
    m.f0_dielectric = f0_dielectric;

    const glm::vec3 emissive =
        colour(src.emissiveFactor, 3, glm::vec3(0.0f), ctx, what + " emissiveFactor");
    const std::string es_what = what + " KHR_materials_emissive_strength";
    const float strength = ext_number(extension(src, "KHR_materials_emissive_strength"),
                                      "emissiveStrength", 1.0f, ctx, es_what);
    if (strength < 0.0f) ctx.fail(es_what + ".emissiveStrength must not be negative");
    m.emission = emissive * strength;
    if (!std::isfinite(m.emission.x) || !std::isfinite(m.emission.y) ||
        !std::isfinite(m.emission.z)) {
        ctx.fail(what + " emission is not finite");
    }
    m.double_sided = src.doubleSided;

    m.normal_texture = texture_ref(src.normalTexture.index, src.normalTexture.texCoord,
                                   src.normalTexture.extensions, model, ctx, what + " normalTexture");
    m.normal_scale = static_cast<float>(src.normalTexture.scale);
    if (!std::isfinite(m.normal_scale)) ctx.fail(what + " normalTexture.scale is not finite");
    m.base_color_texture =
        texture_ref(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                    pbr.baseColorTexture.extensions, model, ctx, what + " baseColorTexture");
    m.metallic_roughness_texture =
        texture_ref(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                    pbr.metallicRoughnessTexture.extensions, model, ctx, what + " metallicRoughnessTexture");
    m.occlusion_texture =
        texture_ref(src.occlusionTexture.index, src.occlusionTexture.texCoord,
                    src.occlusionTexture.extensions, model, ctx, what + " occlusionTexture");
    const TextureRef emissive_ref =
        texture_ref(src.emissiveTexture.index, src.emissiveTexture.texCoord, src.emissiveTexture.extensions,
                    model, ctx, what + " emissiveTexture");
    // An emissive texture multiplies emissiveFactor, whose default is 0: nothing to sample then.
    if (m.emission != glm::vec3(0.0f)) m.emissive_texture = emissive_ref;
    m.occlusion_strength = std::clamp(
        factor(src.occlusionTexture.strength, false, ctx, what + " occlusionTexture.strength"), 0.0f, 1.0f);

    float alpha = pbr.baseColorFactor.size() == 4 ? static_cast<float>(pbr.baseColorFactor[3]) : 1.0f;
    const tinygltf::Value& gloss = extension(src, "KHR_materials_pbrSpecularGlossiness");
    if (gloss.IsObject()) apply_specular_glossiness(gloss, model, ctx, what, m, alpha);

    // Alpha: the base colour's factor (its texture's too, per fragment, below).
    if (src.alphaMode == "MASK" || src.alphaMode == "BLEND") {
        float cutoff = 0.5f;
        if (src.alphaMode == "MASK") {
            cutoff = factor(src.alphaCutoff, true, ctx, what + " alphaCutoff");
        } else {
            warnings.push_back(what + " has alphaMode BLEND, rendered as MASK with cutoff 0.5 (no blending)");
        }
        m.cut_out = alpha < cutoff;
        // A texture's or vertex colours' alpha decides per fragment (Material::alpha_tested).
        m.alpha_cutoff = cutoff;
        m.base_alpha = alpha;
    } else if (src.alphaMode != "OPAQUE" && !src.alphaMode.empty()) {
        ctx.fail(what + " alphaMode '" + src.alphaMode + "' is none of OPAQUE, MASK, BLEND");
    }

    // KHR_materials_unlit: the base colour shown as it is (make_unlit). It leaves nothing for
    // extras coefficients to set, so they are not read.
    if (extension(src, "KHR_materials_unlit").IsObject()) {  // (one of another type: check_raw_json)
        if (src.extras.IsObject() &&
            (src.extras.Has("kd") || src.extras.Has("ka") || src.extras.Has("ks") || src.extras.Has("ns")))
            warnings.push_back(what +
                               " is KHR_materials_unlit: its extras kd, ka, ks and ns are not applied");
        return make_unlit(m);
    }

    // extras overrides.
    bool overridden = false;
    if (read_extras_vec3(src.extras, "kd", m.kd, ctx, what)) m.ka = m.kd, overridden = true;
    overridden = read_extras_vec3(src.extras, "ka", m.ka, ctx, what) || overridden;
    overridden = read_extras_vec3(src.extras, "ks", m.ks, ctx, what) || overridden;
    float ns = 0.0f;
    if (read_extras_number(src.extras, "ns", ns, ctx, what)) {
        m.ns = std::min(ns, kMaxNs);
        // The exponent is given: roughness (or glossiness) no longer makes it.
        m.metallic_roughness_texture.index = m.specular_glossiness_texture.index = -1;
    }
    if (overridden) {
        m.coefficients_from_extras = true;
        m.base_color_texture.index = m.metallic_roughness_texture.index =
            m.specular_glossiness_texture.index = -1;
        m.specular_texture.index = m.specular_colour_texture.index = -1;
        m.ks_base = glm::vec3(0.0f);
    }
    return m;
}

}  // namespace clshade::gltf

namespace clshade {

Material make_unlit(Material m) {
    m.unlit = true;
    m.emission = m.base_color;
    m.ka = m.kd = m.ks = m.ks_base = glm::vec3(0.0f);
    m.ns = 1.0f;
    m.metallic = 0.0f;
    m.f0_dielectric = m.f0_colour = glm::vec3(0.0f);
    for (TextureRef* t :
         {&m.emissive_texture, &m.occlusion_texture, &m.metallic_roughness_texture,
          &m.specular_glossiness_texture, &m.specular_texture, &m.specular_colour_texture, &m.normal_texture})
        *t = TextureRef{};
    return m;
}

}  // namespace clshade
