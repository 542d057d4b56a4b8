// Materials' baseColorTexture: the image decoded (PNG; sRGB to linear), the sampler read, one
// Scene::textures entry per glTF texture used. What cannot be used (an image that is missing,
// not a PNG or broken, a second texture coordinate set) gives a warning naming it and the
// material keeps its base colour factor alone, so the scene still renders.
#include <cmath>
#include <map>

#include "scene/gltf_internal.hpp"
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

// The sRGB transfer function's inverse for each 8-bit code (IEC 61966-2-1), in double.
const std::vector<float>& srgb_to_linear_table() {
    static const std::vector<float> table = [] {
        std::vector<float> t(256);
        for (int i = 0; i < 256; ++i) {
            const double c = i / 255.0;
            t[size_t(i)] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
        }
        return t;
    }();
    return table;
}

// Scene::textures index for glTF texture `index`, decoded on first use; -1 with a warning
// when it cannot be used.
class TextureCache {
public:
    TextureCache(const tinygltf::Model& model, Scene& scene) : model_(model), scene_(scene) {}

    int base_color(int index, const std::string& user) {
        const auto found = done_.find(index);
        if (found != done_.end()) return found->second;
        const int made = decode(index, user);
        done_[index] = made;
        return made;
    }

private:
    int decode(int index, const std::string& user) {
        const tinygltf::Texture& tex = model_.textures[size_t(index)];
        const std::string what = "texture " + std::to_string(index) + " (" + user + "'s baseColorTexture)";
        if (tex.source < 0) return refuse(what + " has no PNG or JPEG source (an extension's image format)");
        const tinygltf::Image& image = model_.images[size_t(tex.source)];
        const std::string image_what =
            "image " + std::to_string(tex.source) +
            (image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? "" : " '" + image.uri + "'");
        if (image.image.empty()) return refuse(what + ": " + image_what + " could not be read");
        if (!is_png(image.image))
            return refuse(what + ": " + image_what +
                          " is not a PNG (JPEG and other formats are not decoded yet)");
        Rgba8Image rgba;
        std::string error;
        if (!decode_png(image.image, kMaxTexturePixels, rgba, error))
            return refuse(what + ": " + image_what + " is not a readable PNG: " + error);
        Texture t;
        t.width = rgba.width;
        t.height = rgba.height;
        const std::vector<float>& linear = srgb_to_linear_table();
        t.texels.resize(size_t(t.width) * t.height);
        for (size_t i = 0; i < t.texels.size(); ++i) {
            const uint8_t* p = &rgba.rgba[4 * i];
            t.texels[i] = {linear[p[0]], linear[p[1]], linear[p[2]], float(p[3]) / 255.0f};
        }
        if (tex.sampler >= 0) {
            const tinygltf::Sampler& s = model_.samplers[size_t(tex.sampler)];
            t.wrap_s = wrap_mode(s.wrapS);
            t.wrap_t = wrap_mode(s.wrapT);
            // Magnification decides; minification has no mip levels to use yet, so it blends
            // the nearest four texels too (docs/ARCHITECTURE.md, "Textures").
            if (s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) t.filter = TextureFilter::Nearest;
        }
        scene_.textures.push_back(std::move(t));
        return int(scene_.textures.size() - 1);
    }

    int refuse(const std::string& why) {
        scene_.warnings.push_back(why + "; its materials use their base colour factor alone");
        return -1;
    }

    const tinygltf::Model& model_;
    Scene& scene_;
    std::map<int, int> done_;
};

}  // namespace

void load_base_color_textures(const tinygltf::Model& model, Scene& scene) {
    TextureCache cache(model, scene);
    for (size_t i = 0; i < scene.materials.size() && i < model.materials.size(); ++i) {
        Material& m = scene.materials[i];
        if (m.base_color_texture < 0) continue;
        const tinygltf::TextureInfo& info = model.materials[i].pbrMetallicRoughness.baseColorTexture;
        if (info.texCoord != 0) {
            scene.warnings.push_back("material '" + m.name + "' samples its baseColorTexture with TEXCOORD_" +
                                     std::to_string(info.texCoord) +
                                     ", which is not read yet; it uses its base colour factor alone");
            m.base_color_texture = -1;
            continue;
        }
        m.base_color_texture = cache.base_color(m.base_color_texture, "material '" + m.name + "'");
    }
}

}  // namespace clshade::gltf
