// Materials' textures (base colour, metallic-roughness, emissive, occlusion, normal): each image
// decoded (PNG or JPEG), its colours converted (sRGB to linear for colour, none for
// metallic-roughness, occlusion and normal, which glTF stores linear), the sampler read, one
// Scene::textures entry per glTF texture and colour encoding used. What cannot be used (an
// image that is missing, in another format or broken; a texture coordinate set other than 0
// and 1, or one no primitive has) gives a warning naming it and the material goes without that
// texture, so the scene still renders.
#include <cmath>
#include <map>
#include <utility>

#include "scene/gltf_internal.hpp"
#include "scene/jpeg_decode.hpp"
#include "scene/png_decode.hpp"

namespace clshade::gltf {

namespace {

// The most texels one texture may have (16 bytes each once decoded: 256 MiB).
constexpr std::uint64_t kMaxTexturePixels = 1ull << 24;

TextureWrap wrap_mode(int gl) {
    if (gl == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return TextureWrap::ClampToEdge;
    if (gl == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return TextureWrap::MirroredRepeat;
    return TextureWrap::Repeat;  // 10497, and glTF's default when the sampler says nothing
}

// glTF's minFilter (OpenGL's codes) as the filter within a level and between levels; an
// absent one (-1) or an unknown code keeps Texture's default, LINEAR_MIPMAP_LINEAR.
void set_minification(int gl, Texture& t) {
    switch (gl) {
        case TINYGLTF_TEXTURE_FILTER_NEAREST:
            t.min_filter = TextureFilter::Nearest, t.mip_filter = MipFilter::None;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR:
            t.min_filter = TextureFilter::Linear, t.mip_filter = MipFilter::None;
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
            t.min_filter = TextureFilter::Nearest, t.mip_filter = MipFilter::Nearest;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
            t.min_filter = TextureFilter::Linear, t.mip_filter = MipFilter::Nearest;
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
            t.min_filter = TextureFilter::Nearest, t.mip_filter = MipFilter::Linear;
            break;
        default:  // TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR, or absent
            t.min_filter = TextureFilter::Linear, t.mip_filter = MipFilter::Linear;
    }
}

// How an image's 8-bit codes become linear values: glTF stores colour textures (base colour,
// emissive, specular-glossiness's rgb) in sRGB and data textures (metallic-roughness,
// occlusion, normal) linearly; alpha is linear in every one.
enum class Encoding { Srgb, Linear };

// The code-to-value table: the sRGB transfer function's inverse (IEC 61966-2-1), in double,
// or code / 255.
std::vector<float> decode_table(Encoding encoding) {
    std::vector<float> t(256);
    for (int i = 0; i < 256; ++i) {
        const double c = i / 255.0;
        t[size_t(i)] = encoding == Encoding::Linear
                           ? float(c)
                           : float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return t;
}

// A material's texture slot, as the warnings name it.
struct Slot {
    const char* name;  // glTF's property
    Encoding encoding;
    const char* fallback;  // what the material does without it
};

constexpr Slot kBaseColor{"baseColorTexture", Encoding::Srgb, "its base colour factor alone"};
constexpr Slot kEmissive{"emissiveTexture", Encoding::Srgb, "its emissive factor alone"};
constexpr Slot kOcclusion{"occlusionTexture", Encoding::Linear, "no ambient occlusion"};
constexpr Slot kNormal{"normalTexture", Encoding::Linear, "its interpolated vertex normals"};
constexpr Slot kMetallicRoughness{"metallicRoughnessTexture", Encoding::Linear,
                                  "its metallic and roughness factors alone"};
// Its rgb is a colour (sRGB), its alpha the glossiness (linear, as every alpha is read).
// KHR_materials_specular's: the strength in alpha (linear), the colour in rgb (sRGB).
constexpr Slot kSpecular{"specularTexture", Encoding::Linear, "its specular factor alone"};
constexpr Slot kSpecularColour{"specularColorTexture", Encoding::Srgb, "its specular colour factor alone"};
constexpr Slot kSpecularGlossiness{"specularGlossinessTexture", Encoding::Srgb,
                                   "its specular and glossiness factors alone"};

// Scene::textures index for glTF texture `index` decoded with an encoding, decoded on first
// use; -1 with a warning when it cannot be used.
class TextureCache {
public:
    TextureCache(const tinygltf::Model& model, Scene& scene) : model_(model), scene_(scene) {}

    int get(int index, const Slot& slot, const std::string& user) {
        const auto key = std::make_pair(index, slot.encoding);
        const auto found = done_.find(key);
        if (found != done_.end()) return found->second;
        const int made = decode(index, slot, user);
        done_[key] = made;
        return made;
    }

private:
    int decode(int index, const Slot& slot, const std::string& user) {
        const tinygltf::Texture& tex = model_.textures[size_t(index)];
        const std::string what = "texture " + std::to_string(index) + " (" + user + "'s " + slot.name + ")";
        const std::string fallback = "; its materials use " + std::string(slot.fallback);
        if (tex.source < 0)
            return refuse(what + " has no PNG or JPEG source (an extension's image format)" + fallback);
        const tinygltf::Image& image = model_.images[size_t(tex.source)];
        const std::string image_what =
            "image " + std::to_string(tex.source) +
            (image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? "" : " '" + image.uri + "'");
        if (image.image.empty()) return refuse(what + ": " + image_what + " could not be read" + fallback);
        Rgba8Image rgba;
        std::string error;
        if (is_png(image.image)) {
            if (!decode_png(image.image, kMaxTexturePixels, rgba, error))
                return refuse(what + ": " + image_what + " is not a readable PNG: " + error + fallback);
        } else if (is_jpeg(image.image)) {
            if (!decode_jpeg(image.image, kMaxTexturePixels, rgba, error))
                return refuse(what + ": " + image_what + " is not a readable JPEG: " + error + fallback);
        } else {
            return refuse(what + ": " + image_what + " is neither a PNG nor a JPEG" + fallback);
        }
        Texture t;
        t.width = rgba.width;
        t.height = rgba.height;
        const std::vector<float> value = decode_table(slot.encoding);
        t.texels.resize(size_t(t.width) * t.height);
        for (size_t i = 0; i < t.texels.size(); ++i) {
            const uint8_t* p = &rgba.rgba[4 * i];
            t.texels[i] = {value[p[0]], value[p[1]], value[p[2]], float(p[3]) / 255.0f};
        }
        if (tex.sampler >= 0) {
            const tinygltf::Sampler& s = model_.samplers[size_t(tex.sampler)];
            t.wrap_s = wrap_mode(s.wrapS);
            t.wrap_t = wrap_mode(s.wrapT);
            if (s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) t.filter = TextureFilter::Nearest;
            set_minification(s.minFilter, t);
        }
        if (t.mip_filter != MipFilter::None) build_mip_levels(t);
        scene_.textures.push_back(std::move(t));
        return int(scene_.textures.size() - 1);
    }

    int refuse(const std::string& why) {
        scene_.warnings.push_back(why);
        return -1;
    }

    const tinygltf::Model& model_;
    Scene& scene_;
    std::map<std::pair<int, Encoding>, int> done_;
};

// Turns the material's glTF texture `ref` (index -1: none) for `slot` into a Scene::textures
// index, or -1 with a warning when it cannot be used.
void resolve(TextureCache& cache, Scene& scene, const Material& m, TextureRef& ref, const Slot& slot) {
    if (ref.index < 0) return;
    if (ref.texcoord > 1) {
        scene.warnings.push_back("material '" + m.name + "' samples its " + slot.name + " with TEXCOORD_" +
                                 std::to_string(ref.texcoord) +
                                 ", which is not read (only TEXCOORD_0 and _1); it uses " + slot.fallback);
        ref.index = -1;
        return;
    }
    if (scene.texcoord_set(ref.texcoord).empty()) {
        scene.warnings.push_back("material '" + m.name + "' samples its " + slot.name + " with TEXCOORD_" +
                                 std::to_string(ref.texcoord) + ", which no primitive has; it uses " +
                                 slot.fallback);
        ref.index = -1;
        return;
    }
    ref.index = cache.get(ref.index, slot, "material '" + m.name + "'");
}

}  // namespace

void load_material_textures(const tinygltf::Model& model, Scene& scene) {
    TextureCache cache(model, scene);
    for (size_t i = 0; i < scene.materials.size() && i < model.materials.size(); ++i) {
        Material& m = scene.materials[i];
        resolve(cache, scene, m, m.base_color_texture, kBaseColor);
        resolve(cache, scene, m, m.emissive_texture, kEmissive);
        resolve(cache, scene, m, m.occlusion_texture, kOcclusion);
        resolve(cache, scene, m, m.metallic_roughness_texture, kMetallicRoughness);
        resolve(cache, scene, m, m.specular_glossiness_texture, kSpecularGlossiness);
        resolve(cache, scene, m, m.specular_texture, kSpecular);
        resolve(cache, scene, m, m.specular_colour_texture, kSpecularColour);
        resolve(cache, scene, m, m.normal_texture, kNormal);
    }
}

}  // namespace clshade::gltf
