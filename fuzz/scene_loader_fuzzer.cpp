// libFuzzer target for the glTF loader (docs/RELIABILITY.md, "Fuzzing"): any bytes, as a
// .gltf's JSON text or a .glb container, must give a Scene that keeps the loader's
// promises or an InputError. Any other exception, a crash, a hang or a sanitizer report
// is a defect; so is a Scene whose indices or numbers a pass could not trust.
//
// Built and run by scripts/fuzz.sh (clang, -fsanitize=fuzzer,address,undefined).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "scene/scene.hpp"

namespace {

using clshade::Scene;

[[noreturn]] void broken(const char* promise) {
    std::fprintf(stderr, "scene_loader_fuzzer: the loaded scene breaks a promise: %s\n", promise);
    std::abort();  // libFuzzer saves the input as a crash
}

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// What the raster, BVH and passes rely on, checked on every scene the loader accepts.
void check_promises(const Scene& s) {
    if (s.triangle_material.size() != s.triangles.size()) broken("one material per triangle");
    if (s.normals.size() != s.positions.size()) broken("one normal per vertex");
    for (const auto& t : s.triangles)
        if (t.x >= s.positions.size() || t.y >= s.positions.size() || t.z >= s.positions.size())
            broken("triangle indices within the vertices");
    for (uint32_t m : s.triangle_material)
        if (m >= s.materials.size()) broken("material indices within the materials");
    for (const auto& p : s.positions)
        if (!finite(p)) broken("finite positions");
    for (const auto& n : s.normals)
        if (!finite(n)) broken("finite normals");
    for (const auto& m : s.materials)
        if (!finite(m.kd) || !finite(m.ka) || !finite(m.ks) || !finite(m.emission) || !std::isfinite(m.ns) ||
            m.ns < 0)
            broken("finite material coefficients");
    for (const auto& m : s.materials)
        for (int texture : {m.base_color_texture.index, m.emissive_texture.index, m.occlusion_texture.index, m.metallic_roughness_texture.index})
            if (texture >= 0 && size_t(texture) >= s.textures.size()) broken("texture indices within the textures");
    for (const auto& m : s.materials)
        if (!(m.occlusion_strength >= 0 && m.occlusion_strength <= 1)) broken("occlusion strength in [0, 1]");
    for (const auto& t : s.textures) {
        if (t.width == 0 || t.height == 0 || t.texels.size() != size_t(t.width) * t.height)
            broken("one texel per pixel of a non-empty texture");
        for (const auto& c : t.texels)
            if (!(c.r >= 0 && c.r <= 1 && c.g >= 0 && c.g <= 1 && c.b >= 0 && c.b <= 1 && c.a >= 0 && c.a <= 1))
                broken("texels in [0, 1]");
    }
    for (const auto& m : s.materials)
        for (const clshade::TextureRef* ref : {&m.base_color_texture, &m.emissive_texture, &m.occlusion_texture,
                                      &m.metallic_roughness_texture})
        {
            if (ref->index >= 0 && (ref->texcoord > 1 || s.texcoord_set(ref->texcoord).size() != s.positions.size()))
                broken("texture coordinates of its set for every vertex where a texture samples them");
            const clshade::TextureTransform& t = ref->transform;
            if (!std::isfinite(t.offset.x) || !std::isfinite(t.offset.y) || !std::isfinite(t.rotation) ||
                !std::isfinite(t.scale.x) || !std::isfinite(t.scale.y))
                broken("finite texture transforms");
        }
    for (const auto* set : {&s.texcoords, &s.texcoords1})
        if (!set->empty() && set->size() != s.positions.size()) broken("a coordinate set empty or for every vertex");
    for (const auto& l : s.lights)
        if (!finite(l.color) || !std::isfinite(l.intensity) || !finite(l.position) || !finite(l.direction))
            broken("finite lights");
    const clshade::Camera& c = s.camera;
    if (c.orthographic) {
        if (!(c.ymag > 0) || !std::isfinite(c.ymag) || !(c.znear >= 0) || !(c.zfar > c.znear) ||
            !std::isfinite(c.zfar))
            broken("a usable orthographic camera");
    } else if (!std::isfinite(c.yfov) || !(c.znear > 0)) {
        broken("a usable camera");
    }
}

std::filesystem::path empty_folder() {
    char pattern[] = "/tmp/clshade-fuzz-XXXXXX";
    const char* made = mkdtemp(pattern);
    if (!made) broken("a temporary folder for external files");
    return made;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // External URIs resolve inside an empty folder: the loader may look, and finds nothing.
    static const std::filesystem::path folder = empty_folder();
    const std::vector<unsigned char> bytes(data, data + size);
    const auto encoding = size >= 4 && std::memcmp(data, "glTF", 4) == 0 ? clshade::SceneEncoding::Binary
                                                                         : clshade::SceneEncoding::Text;
    try {
        check_promises(clshade::load_scene_from_memory(bytes, encoding, folder, "fuzz input"));
    } catch (const clshade::InputError&) {
        // the one way to refuse
    }
    return 0;
}
