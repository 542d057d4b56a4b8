#include "support/test_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>

#include "scene/tangents.hpp"

namespace clshade::test {

void add_triangle(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const auto first = static_cast<uint32_t>(s.positions.size());
    s.positions.insert(s.positions.end(), {a, b, c});
    s.triangles.emplace_back(first, first + 1, first + 2);
    s.triangle_material.push_back(0);
}

Scene lighting_test_scene() {
    Scene s;
    s.materials = {
        phong_material({0.8f, 0.3f, 0.2f}, {0.5f, 0.5f, 0.5f}, 0.0f),   // 0: n = 0, a constant lobe
        phong_material({0.2f, 0.6f, 0.3f}, {0.3f, 0.3f, 0.3f}, 1.0f),   // 1
        phong_material({0.3f, 0.3f, 0.9f}, {0.6f, 0.6f, 0.6f}, 20.0f),  // 2
        phong_material({0.9f, 0.8f, 0.2f}, {0.9f, 0.9f, 0.9f}, 1000.0f),  // 3
        phong_material({0.1f, 0.1f, 0.1f}, {1.0f, 1.0f, 1.0f}, 1e6f),   // 4: a mirror-like lobe
        phong_material({0.7f, 0.7f, 0.7f}, {0.0f, 0.0f, 0.0f}, 1.0f),   // 5: matte ground
        phong_material({0.5f, 0.2f, 0.6f}, {0.4f, 0.2f, 0.1f}, 50.0f, true),  // 6: double-sided panel
    };
    s.materials[3].emission = {0.05f, 0.02f, 0.0f};
    for (uint32_t i = 0; i < 5; ++i)
        append_uv_sphere(s, {-4.0f + 2.0f * float(i), 1.0f, 0.0f}, 0.9f, 48, 24, i);
    append_grid(s, {-8, 0, 6}, {16, 0, 0}, {0, 0, -16}, 8, 5);
    // Its front faces away from the camera: only double-sidedness makes it visible.
    append_grid(s, {-3, 0.2f, -3}, {0, 3, 0}, {6, 0, 0}, 4, 6);
    s.ambient = {0.03f, 0.04f, 0.05f};
    finish_scene(s, {0.5f, 4.0f, 9.0f}, {0.0f, 0.8f, 0.0f});
    return s;
}

namespace {

// Random texels in [0, 1], one in eight exactly 0 (black patches are where a wrong weight
// shows most), on a texture of an awkward size, with its mip levels.
Texture random_texture(std::mt19937& rng, uint32_t width, uint32_t height, TextureWrap s, TextureWrap t,
                       TextureFilter filter, TextureFilter min_filter, MipFilter mip_filter) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    Texture tex;
    tex.width = width;
    tex.height = height;
    for (uint32_t i = 0; i < width * height; ++i) {
        const bool black = unit(rng) < 0.125f;
        tex.texels.push_back(black ? glm::vec4(0, 0, 0, 1) : glm::vec4(unit(rng), unit(rng), unit(rng), 1));
    }
    tex.wrap_s = s;
    tex.wrap_t = t;
    tex.filter = filter;
    tex.min_filter = min_filter;
    tex.mip_filter = mip_filter;
    build_mip_levels(tex);
    return tex;
}

}  // namespace

void add_random_textures(Scene& s, uint32_t seed, float uv_scale) {
    s.texcoords.clear();
    s.texcoords1.clear();
    for (const glm::vec3& p : s.positions) {
        s.texcoords.push_back(
            uv_scale * glm::vec2(0.61f * p.x + 0.37f * p.z + 0.29f, -0.83f * p.y + 0.45f * p.z + 1.7f));
        s.texcoords1.push_back(uv_scale *
                               glm::vec2(0.5f * p.z - 0.7f * p.y + 0.1f, 0.9f * p.x + 0.2f * p.z - 0.4f));
    }
    std::mt19937 rng(seed);
    // Each minification rule once: trilinear; nearest texel of the nearest level; magnified
    // nearest but minified linear (a jump at lambda 0); bilinear on the nearest level.
    using F = TextureFilter;
    s.textures = {
        random_texture(rng, 7, 5, TextureWrap::Repeat, TextureWrap::Repeat, F::Linear, F::Linear,
                       MipFilter::Linear),
        random_texture(rng, 4, 9, TextureWrap::MirroredRepeat, TextureWrap::ClampToEdge, F::Linear,
                       F::Nearest, MipFilter::Nearest),
        random_texture(rng, 3, 3, TextureWrap::ClampToEdge, TextureWrap::MirroredRepeat, F::Nearest,
                       F::Linear, MipFilter::Linear),
        random_texture(rng, 16, 16, TextureWrap::Repeat, TextureWrap::MirroredRepeat, F::Linear, F::Linear,
                       MipFilter::Nearest),
    };
    s.materials[0].base_color_texture.index = 0;
    s.materials[2].base_color_texture.index = 1;
    s.materials[3].base_color_texture.index = 2;
    s.materials[5].base_color_texture.index = 3;
    s.materials[6].base_color_texture.index = 0;
    s.materials[2].ks_base = s.materials[2].ks * 0.5f;
    s.materials[3].emissive_texture.index = 3;  // the glowing sphere: emission times the texture
    s.materials[5].occlusion_texture.index = 1, s.materials[5].occlusion_strength = 0.75f;
    s.materials[1].occlusion_texture.index = 2;  // strength 1: ka times the red channel
    // Metallic-roughness: a glossy half-metal (with its base colour texture too) and a nearly
    // mirror-like metal whose roughness texels reach the exponent's 1e6 clamp.
    s.materials[2].metallic_roughness_texture.index = 3;
    s.materials[2].base_color = {0.6f, 0.6f, 0.95f};
    s.materials[2].metallic = 0.7f, s.materials[2].roughness = 0.35f;
    s.materials[4].metallic_roughness_texture.index = 2;
    s.materials[4].base_color = {0.9f, 0.7f, 0.3f};
    s.materials[4].metallic = 1.0f, s.materials[4].roughness = 0.08f;
    // The second coordinate set (occlusion through it, as lightmapped assets do) and
    // KHR_texture_transform: a rotation with a mirroring scale, one on the second set, one with
    // the offset alone.
    s.materials[5].occlusion_texture.texcoord = 1;
    s.materials[0].base_color_texture.transform = {{0.25f, -0.5f}, 2.0f, {-1.0f, 1.5f}};
    s.materials[2].metallic_roughness_texture.transform = {{0.3f, -0.2f}, 0.7f, {1.5f, 0.8f}};
    s.materials[3].emissive_texture.texcoord = 1;
    s.materials[3].emissive_texture.transform = {{-0.4f, 0.6f}, -1.1f, {0.7f, 1.2f}};
    s.materials[6].base_color_texture.transform.offset = {0.37f, 0.11f};
}

namespace {

Texture random_normal_texture(std::mt19937& rng, uint32_t width, uint32_t height, TextureWrap wrap,
                              TextureFilter filter, MipFilter mip_filter) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), upper(0.5f, 1.0f);
    Texture tex;
    tex.width = width;
    tex.height = height;
    for (uint32_t i = 0; i < width * height; ++i)
        tex.texels.push_back(i == width + 1 ? glm::vec4(0.5f, 0.5f, 0.5f, 1.0f)
                                            : glm::vec4(unit(rng), unit(rng), upper(rng), 1.0f));
    tex.wrap_s = tex.wrap_t = wrap;
    tex.filter = tex.min_filter = filter;
    tex.mip_filter = mip_filter;
    build_mip_levels(tex);
    return tex;
}

}  // namespace

void add_random_normal_textures(Scene& s, uint32_t seed) {
    std::mt19937 rng(seed);
    const auto first = int(s.textures.size());
    s.textures.push_back(
        random_normal_texture(rng, 9, 6, TextureWrap::Repeat, TextureFilter::Linear, MipFilter::Linear));
    s.textures.push_back(random_normal_texture(rng, 5, 5, TextureWrap::MirroredRepeat, TextureFilter::Nearest,
                                               MipFilter::Nearest));
    auto map = [&](uint32_t material, int texture, uint32_t set, float scale) {
        s.materials[material].normal_texture.index = first + texture;
        s.materials[material].normal_texture.texcoord = set;
        s.materials[material].normal_scale = scale;
    };
    map(1, 0, 0, 1.0f);
    map(2, 1, 1, 0.6f);
    map(3, 0, 0, 0.3f);
    map(5, 1, 0, 1.5f);
    map(6, 0, 0, 0.8f);
    s.materials[6].normal_texture.transform.rotation = 0.9f;
    std::normal_distribution<float> gauss;
    s.tangents.assign(s.positions.size(), glm::vec4(0.0f));
    for (size_t v = 0; v < s.tangents.size(); v += 7)
        s.tangents[v] = glm::vec4(glm::normalize(glm::vec3(gauss(rng), gauss(rng), gauss(rng))),
                                  rng() % 2 ? 1.0f : -1.0f);
    generate_tangents(s);
}

void add_random_specular_glossiness(Scene& s, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    Texture t;
    t.width = 6, t.height = 5;
    for (uint32_t i = 0; i < t.width * t.height; ++i) {
        const float pick = unit(rng);
        const float glossiness = pick < 0.125f ? 0.0f : pick < 0.25f ? 1.0f : unit(rng);
        const glm::vec3 rgb =
            unit(rng) < 0.125f ? glm::vec3(0.0f) : glm::vec3(unit(rng), unit(rng), unit(rng));
        t.texels.push_back(glm::vec4(rgb, glossiness));
    }
    t.wrap_s = TextureWrap::MirroredRepeat, t.wrap_t = TextureWrap::Repeat;
    t.filter = t.min_filter = TextureFilter::Linear;
    t.mip_filter = MipFilter::Linear;
    build_mip_levels(t);
    s.textures.push_back(t);
    const auto index = int(s.textures.size() - 1);
    auto convert = [&](uint32_t material, glm::vec3 diffuse, glm::vec3 specular, float glossiness) {
        Material& m = s.materials[material];
        m.base_color = diffuse;
        m.f0_dielectric = specular;
        m.metallic = 0.0f;
        m.roughness = 1.0f - glossiness;
        m.kd = m.ka = diffuse * (1.0f - std::max({specular.x, specular.y, specular.z}));
        m.ks = specular;
        m.ks_base = glm::vec3(0.0f);
        const double r = m.roughness;
        m.ns = float(std::clamp(2.0 / (r * r * r * r) - 2.0, 1.0, 1e6));
        m.metallic_roughness_texture.index = -1;
        m.specular_glossiness_texture.index = index;
    };
    convert(1, {0.2f, 0.6f, 0.3f}, {0.3f, 0.5f, 0.9f}, 0.8f);
    s.materials[1].specular_glossiness_texture.texcoord = 1;
    convert(6, {0.5f, 0.2f, 0.6f}, {0.9f, 0.8f, 0.7f}, 0.95f);
    s.materials[6].specular_glossiness_texture.transform = {{0.2f, 0.1f}, 0.5f, {1.3f, 0.9f}};
}

void add_random_specular_textures(Scene& s, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    Texture t;
    t.width = 5, t.height = 7;
    for (uint32_t i = 0; i < t.width * t.height; ++i)
        t.texels.push_back(unit(rng) < 0.125f ? glm::vec4(0.0f)
                                              : glm::vec4(unit(rng), unit(rng), unit(rng), unit(rng)));
    t.wrap_s = t.wrap_t = TextureWrap::Repeat;
    t.filter = t.min_filter = TextureFilter::Linear;
    t.mip_filter = MipFilter::Linear;
    build_mip_levels(t);
    s.textures.push_back(t);
    const auto index = int(s.textures.size() - 1);
    auto specular = [&](uint32_t material, glm::vec3 f0_colour, float factor) {
        Material& m = s.materials[material];
        m.f0_colour = f0_colour;
        m.specular_factor = factor;
        m.f0_dielectric = glm::min(f0_colour, glm::vec3(1.0f)) * factor;
    };
    specular(0, {1.6f, 0.9f, 0.3f}, 0.8f);
    s.materials[0].specular_texture.index = index;
    s.materials[0].specular_colour_texture.index = index;
    s.materials[0].specular_colour_texture.texcoord = 1;
    specular(2, {0.1f, 0.2f, 0.4f}, 1.0f);
    s.materials[2].specular_colour_texture.index = index;
}

void add_unlit_materials(Scene& s) {
    s.materials[3].base_color = {0.7f, 0.55f, 0.3f};
    s.materials[3].vertex_coloured = true;
    s.materials[4].base_color = {0.2f, 0.9f, 0.6f};
    for (uint32_t m : {3u, 4u}) s.materials[m] = make_unlit(s.materials[m]);
}

void add_random_vertex_colours(Scene& s, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    s.vertex_colours.clear();
    for (size_t v = 0; v < s.positions.size(); ++v) {
        const bool black = unit(rng) < 0.125f;
        const glm::vec3 rgb = black ? glm::vec3(0.0f) : glm::vec3(unit(rng), unit(rng), unit(rng));
        const float alpha = unit(rng) < 0.25f ? unit(rng) : 1.0f;
        s.vertex_colours.push_back(glm::vec4(rgb, alpha));
    }
    for (uint32_t m : {1u, 2u, 4u, 5u}) s.materials[m].vertex_coloured = true;
}

std::vector<Light> random_lights(std::mt19937& rng, unsigned count, unsigned kinds) {
    std::vector<LightType> allowed;
    if (kinds & Directional) allowed.push_back(LightType::Directional);
    if (kinds & Point) allowed.push_back(LightType::Point);
    if (kinds & Spot) allowed.push_back(LightType::Spot);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), centred(-1.0f, 1.0f);
    std::vector<Light> lights;
    for (unsigned i = 0; i < count; ++i) {
        Light l;
        l.type = allowed[i % allowed.size()];
        l.name = "light" + std::to_string(i);
        l.color = {0.3f + 0.7f * unit(rng), 0.3f + 0.7f * unit(rng), 0.3f + 0.7f * unit(rng)};
        // Below the ground (y < 0) one time in five: those light surfaces from behind.
        l.position = {6 * centred(rng), unit(rng) < 0.2f ? -2.0f * unit(rng) : 0.5f + 5 * unit(rng), 6 * centred(rng)};
        if (i % 7 == 3) l.position = {0.0f, 1.0f, 0.0f};  // inside the middle sphere
        glm::vec3 target(2 * centred(rng), 0.5f * unit(rng), 2 * centred(rng));
        l.direction = glm::normalize(target - l.position);
        if (l.type == LightType::Directional) {
            l.direction = glm::normalize(glm::vec3(centred(rng), -0.2f - unit(rng), centred(rng)));
            if (i % 5 == 4) l.direction.y = -l.direction.y;  // from below the ground
            l.intensity = 0.2f + 2.0f * unit(rng);
        } else {
            l.intensity = 2.0f + 40.0f * unit(rng);
            if (i % 3 == 1) l.range = 3.0f + 6.0f * unit(rng);
        }
        if (l.type == LightType::Spot) {
            l.outer_cone_angle = 0.2f + 1.2f * unit(rng);
            l.inner_cone_angle = l.outer_cone_angle * unit(rng) * 0.9f;
        }
        lights.push_back(l);
    }
    return lights;
}

Camera origin_camera(float yfov) {
    Camera c;
    c.view = glm::mat4(1.0f);
    c.position = glm::vec3(0.0f);
    c.yfov = yfov;
    c.znear = 0.01f;
    return c;
}

GBuffer analytic_sphere_gbuffer(uint32_t width, uint32_t height, float yfov, glm::vec3 centre, float radius) {
    GBuffer g;
    g.width = width;
    g.height = height;
    const double tan_half = std::tan(double(yfov) / 2), aspect = double(width) / height;
    const glm::dvec3 c(centre);
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            glm::dvec3 d((2 * (x + 0.5) / width - 1) * tan_half * aspect, (1 - 2 * (y + 0.5) / height) * tan_half, -1);
            d = glm::normalize(d);
            // |t d - c|^2 = r^2, nearest root
            const double b = glm::dot(d, c), disc = b * b - glm::dot(c, c) + double(radius) * radius;
            if (disc <= 0) continue;
            const double t = b - std::sqrt(disc);
            const glm::dvec3 P = t * d, N = (P - c) / double(radius);
            g.pixel.push_back(y * width + x);
            g.px.push_back(float(P.x)), g.py.push_back(float(P.y)), g.pz.push_back(float(P.z));
            g.nx.push_back(float(N.x)), g.ny.push_back(float(N.y)), g.nz.push_back(float(N.z));
            g.gx.push_back(float(N.x)), g.gy.push_back(float(N.y)), g.gz.push_back(float(N.z));
            g.material.push_back(0);
            g.triangle.push_back(0);
            g.b1.push_back(0.0f), g.b2.push_back(0.0f);
            g.depth.push_back(float(-P.z));
        }
    return g;
}

void add_random_alpha_masks(Scene& s, uint32_t seed, int lamp) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (size_t t = 0; t < 4; ++t) {
        for (glm::vec4& texel : s.textures[t].texels) texel.a = unit(rng);
        build_mip_levels(s.textures[t]);
    }
    auto mask = [&](int material, float cutoff, float base_alpha) {
        s.materials[size_t(material)].alpha_cutoff = cutoff;
        s.materials[size_t(material)].base_alpha = base_alpha;
    };
    mask(0, 0.5f, 1.0f);
    mask(3, 0.3f, 0.8f);
    mask(5, 0.25f, 1.0f);
    mask(6, 0.6f, 1.0f);
    if (lamp >= 0) {
        s.materials[size_t(lamp)].base_color_texture.index = 3;
        mask(lamp, 0.5f, 1.0f);
    }
}

Scene stochastic_test_scene(unsigned lights) {
    Scene s = test::lighting_test_scene();
    std::mt19937 rng(99);
    s.lights = test::random_lights(rng, lights, test::AllKinds);
    // An emissive panel above the spheres, facing down: an area light.
    Material lamp;
    lamp.kd = lamp.ka = glm::vec3(0.5f);
    lamp.emission = {6.0f, 5.0f, 4.0f};
    s.materials.push_back(lamp);
    test::append_grid(s, {-2, 4, 1}, {0, 0, -2}, {4, 0, 0}, 2, uint32_t(s.materials.size() - 1));
    test::finish_scene(s, {0.5f, 4.0f, 9.0f}, {0.0f, 0.8f, 0.0f});
    return s;
}

}  // namespace clshade::test
