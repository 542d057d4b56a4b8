#include "reference/direct_lighting_reference.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <functional>
#include <numbers>
#include <thread>
#include <vector>

#include "bvh/ray_offset.hpp"
#include "common/error.hpp"
#include "reference/normal_mapping.hpp"
#include "reference/ray_reference.hpp"
#include "reference/reference_shading.hpp"
#include "reference/texture_footprint.hpp"
#include "scene/alpha_mask.hpp"

namespace clshade {

namespace {

using glm::dvec3;
using ref::clamp_finite;
using ref::Incident;
using ref::normalize;

constexpr double float_max = FLT_MAX;

constexpr double unit_roundoff = 0x1p-24;

// How far a float kernel may misplace the texture coordinates (u, v) of texture use `ref` on
// `triangle` before they are scaled to texels. The interpolation w0 u0 + w1 u1 + w2 u2 (w0 =
// 1 - b1 - b2 itself two roundings) makes about 8 roundings of 2^-24 relative to the largest
// |u_k| (at least 1, the weights' size). A KHR_texture_transform scales and rotates that
// error, and adds its own: the two scalings, two rotation products, two sums and the offset,
// each a rounding relative to at most |offset| + |s_u u| + |s_v v|, and cos and sin rounded
// to float (relative to |s_u u| + |s_v v|). Twice all that, for margin.
glm::dvec2 coordinate_error(const Scene& scene, const TextureRef& ref, uint32_t triangle) {
    const std::vector<glm::vec2>& set = scene.texcoord_set(ref.texcoord);
    const glm::uvec3 v = scene.triangles[triangle];
    double largest_u = 0, largest_v = 0;
    for (int k = 0; k < 3; ++k) {
        largest_u = std::max(largest_u, std::fabs(double(set[v[k]].x)));
        largest_v = std::max(largest_v, std::fabs(double(set[v[k]].y)));
    }
    const double eu = 2.0 * unit_roundoff * 8.0 * std::max(largest_u, 1.0),
                 ev = 2.0 * unit_roundoff * 8.0 * std::max(largest_v, 1.0);
    const TextureTransform& t = ref.transform;
    if (t.identity()) return {eu, ev};
    const double c = std::fabs(std::cos(double(t.rotation))), s = std::fabs(std::sin(double(t.rotation)));
    const double sx = std::fabs(double(t.scale.x)), sy = std::fabs(double(t.scale.y));
    const double scaled = sx * std::max(largest_u, 1.0) + sy * std::max(largest_v, 1.0);
    const double magnitude = std::max(std::fabs(double(t.offset.x)), std::fabs(double(t.offset.y))) + scaled;
    const double own = 2.0 * unit_roundoff * (7.0 * magnitude + 2.0 * scaled);
    return {c * sx * eu + s * sy * ev + own, c * sy * ev + s * sx * eu + own};
}

// The coordinate error in texels of a texture `size` texels wide: the error above times the
// size, and scaling by the size and taking half a texel off add two roundings of the result
// (< 2 size; twice that, for margin).
double coordinate_error_texels(double error, uint32_t size) {
    return (error + 8.0 * unit_roundoff) * size;
}

// The most any channel of the texture's value can change per texel of coordinate, around
// `uv` (texture use `ref`'s transformed coordinates): the largest difference between the
// (wrapped) texels next to the sample point in each direction, times the coordinate error in
// texels of that direction (for nearest filtering, the whole difference to the neighbour where
// the error can cross a texel edge).
glm::dvec4 texel_change_bound(const Scene& scene, const TextureRef& ref, uint32_t triangle, glm::dvec2 uv,
                              uint32_t level_index, TextureFilter filter) {
    const Texture& texture = scene.textures[size_t(ref.index)];
    const TextureLevelView t = texture.level(level_index);
    const TextureWrap wrap_s = texture.wrap_s, wrap_t = texture.wrap_t;
    const glm::dvec2 error = coordinate_error(scene, ref, triangle);
    const double ex = coordinate_error_texels(error.x, t.width),
                 ey = coordinate_error_texels(error.y, t.height);
    // The texels around the sample point: a 3 x 3 neighbourhood covers the 2 x 2 of a bilinear
    // sample and of the sample moved by up to a texel either way.
    const double ru = reduce_texture_coordinate(uv.x, wrap_s), rv = reduce_texture_coordinate(uv.y, wrap_t);
    const double x = ru * t.width - 0.5, y = rv * t.height - 0.5;
    const auto cx = int64_t(std::floor(x)), cy = int64_t(std::floor(y));
    glm::dvec4 along_x(0.0), along_y(0.0);
    for (int64_t j = cy - 1; j <= cy + 2; ++j)
        for (int64_t i = cx - 1; i <= cx + 2; ++i) {
            const glm::dvec4 here(
                t.texel(wrap_texel_index(i, t.width, wrap_s), wrap_texel_index(j, t.height, wrap_t)));
            const glm::dvec4 right(
                t.texel(wrap_texel_index(i + 1, t.width, wrap_s), wrap_texel_index(j, t.height, wrap_t)));
            const glm::dvec4 below(
                t.texel(wrap_texel_index(i, t.width, wrap_s), wrap_texel_index(j + 1, t.height, wrap_t)));
            along_x = glm::max(along_x, glm::abs(right - here));
            along_y = glm::max(along_y, glm::abs(below - here));
        }
    if (filter == TextureFilter::Nearest) {
        // A coordinate within the error of a texel edge may land on either side.
        const double px = ru * t.width, py = rv * t.height;
        const bool near_x = std::fabs(px - std::round(px)) <= ex,
                   near_y = std::fabs(py - std::round(py)) <= ey;
        return (near_x ? along_x : glm::dvec4(0.0)) + (near_y ? along_y : glm::dvec4(0.0));
    }
    return along_x * ex + along_y * ey;
}

// Lambda's breakpoints under t's filters (sample_texture_lod): 0, where magnification turns
// into minification; the nearest level's switches at k + 1/2, or the blend's kinks at the
// integers; the last level, from which on it is sampled alone.
std::vector<double> lod_breakpoints(const Texture& t) {
    std::vector<double> b{0.0};
    const uint32_t last = t.levels() - 1;
    if (t.mip_filter == MipFilter::None) return b;
    for (uint32_t k = 0; k < last; ++k)
        b.push_back(t.mip_filter == MipFilter::Nearest ? k + 0.5 : double(k + 1));
    b.push_back(double(last));
    return b;
}

// The most a texture use's value at `uv` can change between the reference and a float kernel
// sampling it over footprint fp (or, without one, at its finest level): the texel change
// bound of every level the kernel's level of detail may use (anywhere in lambda +- its error),
// plus the most the value moves over that window of lambda. The value is linear in lambda
// between breakpoints, or constant, so the window's ends and each breakpoint inside it from
// both sides (1e-9 of a level away, a change below the texels' float rounding) find that most.
glm::dvec4 texture_change_bound(const Scene& scene, const TextureRef& ref, uint32_t triangle, glm::dvec2 uv,
                                const TextureFootprint* fp) {
    const Texture& t = scene.textures[size_t(ref.index)];
    if (!fp) return texel_change_bound(scene, ref, triangle, uv, 0, t.filter);
    const TextureLod lod = reference_texture_lod(scene, ref, triangle, *fp);
    const bool anywhere = std::isinf(lod.error);
    const double lo = anywhere ? -INFINITY : lod.lambda - lod.error,
                 hi = anywhere ? INFINITY : lod.lambda + lod.error;
    const glm::dvec4 here = sample_texture_lod(t, uv, lod.lambda);
    glm::dvec4 moves(0.0);
    auto try_at = [&](double lambda) {
        moves = glm::max(moves, glm::abs(sample_texture_lod(t, uv, lambda) - here));
    };
    try_at(lo);
    try_at(hi);
    for (double b : lod_breakpoints(t))
        if (b >= lo && b <= hi)
            for (double x : {b - 1e-9, b, b + 1e-9}) try_at(x);
    glm::dvec4 coordinates(0.0);
    if (!(lo > 0)) coordinates = texel_change_bound(scene, ref, triangle, uv, 0, t.filter);
    if (hi > 0) {
        const uint32_t last = t.mip_filter == MipFilter::None ? 0 : t.levels() - 1;  // None minifies level 0
        const double first = std::min(std::max(std::floor(std::max(lo, 0.0)) - 1.0, 0.0), double(last));
        const double end = std::min(std::ceil(std::min(hi, double(last))) + 1.0, double(last));
        for (auto k = uint32_t(first); k <= uint32_t(end); ++k)
            coordinates =
                glm::max(coordinates, texel_change_bound(scene, ref, triangle, uv, k, t.min_filter));
    }
    return moves + coordinates;
}

}  // namespace

Viewer viewer_of(const Camera& camera) {
    Viewer v;
    v.eye = dvec3(camera.position);
    v.orthographic = camera.orthographic;
    v.to_viewer =
        glm::normalize(dvec3(glm::inverse(glm::dmat4(camera.view))[2]));  // camera +z in world space
    return v;
}

namespace {

bool has_texture(const Scene& scene, int texture) {
    return texture >= 0 && size_t(texture) < scene.textures.size();
}

// glTF roughness to the specular exponent (the loader's rule, docs/ARCHITECTURE.md
// "Materials"), in double: with a = r^2, max(2 / a^2 - 2, 1), and 1e6 for the smoothest.
double exponent_of_roughness(double r) {
    r = std::clamp(r, 0.0, 1.0);
    const double a2 = (r * r) * (r * r), largest = CLS_MAX_DERIVED_NS;
    if (a2 <= 2.0 / (largest + 2.0)) return largest;
    return std::clamp(2.0 / a2 - 2.0, double(CLS_MIN_DERIVED_NS), largest);
}

}  // namespace

MaterialTexels material_texels(const Scene& scene, const Material& m, uint32_t triangle, double b1, double b2,
                               const TextureFootprint* footprint) {
    auto sample = [&](const TextureRef& ref) {
        const Texture& t = scene.textures[size_t(ref.index)];
        const glm::dvec2 uv = reference_texcoord(scene, ref, triangle, b1, b2);
        if (!footprint) return sample_texture(t, uv);
        return sample_texture_lod(t, uv, reference_texture_lod(scene, ref, triangle, *footprint).lambda);
    };
    MaterialTexels t;
    if (has_texture(scene, m.base_color_texture.index)) t.base = dvec3(sample(m.base_color_texture));
    if (has_texture(scene, m.emissive_texture.index)) t.emissive = dvec3(sample(m.emissive_texture));
    if (has_texture(scene, m.occlusion_texture.index)) t.occlusion = sample(m.occlusion_texture).x;
    if (has_texture(scene, m.metallic_roughness_texture.index)) {
        const glm::dvec4 mr = sample(m.metallic_roughness_texture);
        t.metallic = mr.z;
        t.roughness = mr.y;
    }
    if (has_texture(scene, m.specular_glossiness_texture.index)) {
        const glm::dvec4 sg = sample(m.specular_glossiness_texture);
        t.specular = dvec3(sg);
        t.glossiness = sg.w;
    }
    if (has_texture(scene, m.specular_texture.index)) t.specular_strength = sample(m.specular_texture).w;
    if (has_texture(scene, m.specular_colour_texture.index))
        t.specular_colour = dvec3(sample(m.specular_colour_texture));
    if (has_texture(scene, m.normal_texture.index)) t.normal = dvec3(sample(m.normal_texture));
    if (m.vertex_coloured) t.vertex_colour = dvec3(vertex_colour(scene, triangle, b1, b2));
    return t;
}

Material textured_material(const Scene& scene, const Material& m, const MaterialTexels& t) {
    Material out = m;
    // What multiplies the base colour: its texel, then the vertex colour.
    const bool base_textured = has_texture(scene, m.base_color_texture.index);
    const dvec3 base_factor =
        (base_textured ? t.base : dvec3(1.0)) * (m.vertex_coloured ? t.vertex_colour : dvec3(1.0));
    // The point's dielectric F0: KHR_materials_specular's factors times its texels.
    const bool specular_textured =
        has_texture(scene, m.specular_texture.index) || has_texture(scene, m.specular_colour_texture.index);
    const dvec3 f0 = specular_textured ? glm::min(dvec3(m.f0_colour) * t.specular_colour, dvec3(1.0)) *
                                             (double(m.specular_factor) * t.specular_strength)
                                       : dvec3(m.f0_dielectric);
    if (has_texture(scene, m.metallic_roughness_texture.index)) {
        const dvec3 base = dvec3(m.base_color) * base_factor;
        const double metal = double(m.metallic) * t.metallic;
        out.kd = out.ka = glm::vec3(base * (1.0 - metal));
        out.ks = glm::vec3(f0 * (1.0 - metal) + base * metal);
        out.ns = float(exponent_of_roughness(double(m.roughness) * t.roughness));
    } else if (has_texture(scene, m.specular_glossiness_texture.index)) {
        // KHR_materials_pbrSpecularGlossiness's lobes from the point's specular colour and
        // glossiness, as the loader makes them from the factors.
        const dvec3 specular = dvec3(m.f0_dielectric) * t.specular;
        const double glossiness = (1.0 - double(m.roughness)) * t.glossiness;
        const dvec3 diffuse = dvec3(m.base_color) * base_factor;
        out.kd = out.ka = glm::vec3(diffuse * (1.0 - std::max({specular.x, specular.y, specular.z})));
        out.ks = glm::vec3(specular);
        out.ns = float(exponent_of_roughness(1.0 - glossiness));
    } else {
        // ks = f0 (1 - metallic) + base colour metallic, each part at the point.
        dvec3 ks = dvec3(m.ks) + (f0 - dvec3(m.f0_dielectric)) * (1.0 - double(m.metallic));
        if (base_textured || m.vertex_coloured) {
            out.kd = glm::vec3(dvec3(m.kd) * base_factor);
            out.ka = glm::vec3(dvec3(m.ka) * base_factor);
            ks += dvec3(m.ks_base) * (base_factor - 1.0);
        }
        out.ks = glm::vec3(ks);
    }
    if (has_texture(scene, m.emissive_texture.index))
        out.emission = glm::vec3(dvec3(m.emission) * t.emissive);
    if (m.unlit) out.emission = glm::vec3(dvec3(m.emission) * base_factor);  // the base colour, shown
    if (has_texture(scene, m.occlusion_texture.index))
        out.ka = glm::vec3(dvec3(out.ka) * (1.0 + double(m.occlusion_strength) * (t.occlusion - 1.0)));
    return out;
}

glm::dvec2 reference_texcoord(const Scene& scene, const TextureRef& ref, uint32_t triangle, double b1,
                              double b2) {
    return texture_coordinate(scene, ref, triangle, b1, b2);
}

// The most any channel of the colour `shade` makes of m's textured material (its texels t,
// giving `colour`) can move when each texel moves by its change bound (`change`). The colour
// grows with the base colour, emissive, occlusion and KHR_materials_specular channels, so
// those move up; metallic and
// roughness move it either way, so both signs of each are tried (the corners of the box of
// texel errors, where a change linear in them is largest), as are both signs of each channel
// of a specular-glossiness texel (its specular colour raises ks and lowers kd).
double texel_change_colour_bound(const Scene& scene, const Material& m, const MaterialTexels& t,
                                 const std::function<glm::dvec4(const TextureRef&)>& change,
                                 const std::function<dvec3(const Material&)>& shade, dvec3 colour) {
    MaterialTexels up = t;
    up.base += dvec3(change(m.base_color_texture));
    up.emissive += dvec3(change(m.emissive_texture));
    up.specular_strength += change(m.specular_texture).w;  // F0 grows with both: up
    up.specular_colour += dvec3(change(m.specular_colour_texture));
    up.occlusion += change(m.occlusion_texture).x;
    const glm::dvec4 mr_change = change(m.metallic_roughness_texture);
    const glm::dvec4 sg_change = change(m.specular_glossiness_texture);
    double bound = 0;
    const int corners = m.metallic_roughness_texture.index >= 0    ? 4
                        : m.specular_glossiness_texture.index >= 0 ? 16
                                                                   : 1;
    for (int k = 0; k < corners; ++k) {
        MaterialTexels corner = up;
        corner.metallic += (k & 1 ? -1.0 : 1.0) * mr_change.z;
        corner.roughness += (k & 2 ? -1.0 : 1.0) * mr_change.y;
        for (int c = 0; c < 3; ++c) corner.specular[c] += (k & (1 << c) ? -1.0 : 1.0) * sg_change[c];
        corner.glossiness += (k & 8 ? -1.0 : 1.0) * sg_change.w;
        const dvec3 d = glm::abs(shade(textured_material(scene, m, corner)) - colour);
        bound = std::max({bound, d.x, d.y, d.z});
    }
    return bound;
}

Material material_at(const Scene& scene, uint32_t material, uint32_t triangle, double b1, double b2) {
    const Material& m = scene.materials[material];
    if (!m.textured()) return m;
    return textured_material(scene, m, material_texels(scene, m, triangle, b1, b2));
}

ShadedPoint reference_shade_point(const Scene& scene, const LightingSettings& s, dvec3 P, dvec3 N_in,
                                  dvec3 G_in, const Viewer& viewer, const Material& m, const Bvh* bvh,
                                  double normal_error) {
    if (s.shadows && !bvh) throw RuntimeError("reference shadows need the scene's BVH");
    ShadedPoint out;
    out.colour = clamp_finite(dvec3(m.emission) + dvec3(m.ka) * dvec3(scene.ambient));
    out.error_scale = out.colour;
    dvec3 N(0.0), V(0.0);  // V stays unused when there is no view direction
    double length;
    if (!normalize(N_in, N, length) && !normalize(G_in, N, length)) return out;
    bool has_view = true;
    if (viewer.orthographic) V = viewer.to_viewer;
    else has_view = normalize(viewer.eye - P, V, length);
    dvec3 G;
    if (!normalize(G_in, G, length)) G = N;
    // A shadow ray from the same float origin as the kernel's, traced in double.
    auto unoccluded = [&](const Light& light, dvec3 L) {
        if (!s.shadows) return true;
        const glm::vec3 origin = offset_ray_origin(glm::vec3(P), glm::vec3(glm::dot(L, G) >= 0 ? G : -G));
        const float distance = light.type == LightType::Directional
                                   ? INFINITY
                                   : float(glm::length(dvec3(light.position) - dvec3(origin)));
        return !reference_any_hit(scene, *bvh, Ray{origin, glm::vec3(L), distance});
    };
    // Lights in the kernel's order (directional, point, spot), so sums round alike.
    for (LightType type : {LightType::Directional, LightType::Point, LightType::Spot}) {
        for (const Light& light : scene.lights) {
            Incident in;
            if (light.type != type || !ref::light_at(light, P, in, s.falloff == Falloff::InverseSquare) || !unoccluded(light, in.L)) continue;
            ShadedPoint term = ref::reflect_light(s, m, N, V, has_view, in);
            out.colour = clamp_finite(out.colour + term.colour);
            out.error_scale += term.error_scale;
            if (normal_error > 0)
                out.normal_change += ref::normal_change_bound(s, m, N, V, has_view, in, normal_error);
        }
    }
    return out;
}

ReferenceFrame reference_direct_lighting(const Scene& scene, const Camera& camera, const GBuffer& g,
                                         const LightingSettings& s, unsigned threads, const Bvh* bvh) {
    if (s.shadows && !bvh) throw RuntimeError("reference shadows need the scene's BVH");  // before any thread
    const size_t pixels = size_t(g.width) * g.height;
    ReferenceFrame frame{Image(g.width, g.height), std::vector<float>(pixels, 0.0f),
                         std::vector<float>(pixels, 0.0f), std::vector<float>(pixels, 0.0f)};
    Image& image = frame.image;
    for (size_t p = 0; p < image.rgba.size(); ++p) image.rgba[p] = s.background[p % 4];
    const Viewer viewer = viewer_of(camera);

    // Vertex shading: every vertex once per side, as the kernel does. In a textured scene (the
    // kernel's shade_vertices with split_light, and interpolate_vertex_light) the vertices carry
    // the light their material reflects with unit coefficients, diffuse (front, back) and
    // specular (front_specular, back_specular), and each pixel weights them by its textured
    // material; otherwise they carry the colour.
    const bool light_per_vertex = s.shading == Shading::Vertex && features_of(scene).textures;
    std::vector<ShadedPoint> front, back, front_specular, back_specular;
    std::vector<uint32_t> vertex_material(scene.positions.size(), 0);
    for (size_t t = 0; t < scene.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) vertex_material[scene.triangles[t][k]] = scene.triangle_material[t];
    if (s.shading == Shading::Vertex) {
        front.resize(scene.positions.size());
        back.resize(scene.positions.size());
        if (light_per_vertex)
            front_specular.resize(scene.positions.size()), back_specular.resize(scene.positions.size());
        for (size_t v = 0; v < scene.positions.size(); ++v) {
            dvec3 P(scene.positions[v]), N(scene.normals[v]);
            const Material& m = scene.materials[vertex_material[v]];
            if (!light_per_vertex) {
                front[v] = reference_shade_point(scene, s, P, N, dvec3(0.0), viewer, m, bvh);
                back[v] = reference_shade_point(scene, s, P, -N, dvec3(0.0), viewer, m, bvh);
                continue;
            }
            Material diffuse = m;
            diffuse.kd = glm::vec3(1.0f);
            diffuse.ks = diffuse.ka = diffuse.emission = glm::vec3(0.0f);
            Material specular = diffuse;
            specular.kd = glm::vec3(0.0f);
            specular.ks = glm::vec3(1.0f);
            front[v] = reference_shade_point(scene, s, P, N, dvec3(0.0), viewer, diffuse, bvh);
            back[v] = reference_shade_point(scene, s, P, -N, dvec3(0.0), viewer, diffuse, bvh);
            front_specular[v] = reference_shade_point(scene, s, P, N, dvec3(0.0), viewer, specular, bvh);
            back_specular[v] = reference_shade_point(scene, s, P, -N, dvec3(0.0), viewer, specular, bvh);
        }
    }

    auto shade_range = [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            ShadedPoint c;
            if (s.shading == Shading::Fragment) {
                const Material& m = scene.materials[g.material[i]];
                const dvec3 P{g.px[i], g.py[i], g.pz[i]}, N{g.nx[i], g.ny[i], g.nz[i]},
                    G{g.gx[i], g.gy[i], g.gz[i]};
                if (!m.textured()) {
                    c = reference_shade_point(scene, s, P, N, G, viewer, m, bvh);
                } else {
                    const TextureFootprint fp =
                        reference_footprint(scene, g.rays, viewer.eye, g.triangle[i], P, G);
                    const MaterialTexels t = material_texels(scene, m, g.triangle[i], g.b1[i], g.b2[i], &fp);
                    // What a float kernel's coordinate error can do: the colour's change with
                    // every texel moved by its change bound. The colour grows with the base
                    // colour, emissive and occlusion channels, so those move up; metallic and
                    // roughness move it either way, so both signs of each are tried (the
                    // corners of the box of texel errors, where a change linear in them is
                    // largest).
                    auto change = [&](const TextureRef& ref) {
                        if (ref.index < 0) return glm::dvec4(0.0);
                        return texture_change_bound(
                            scene, ref, g.triangle[i],
                            reference_texcoord(scene, ref, g.triangle[i], g.b1[i], g.b2[i]), &fp);
                    };
                    // A normal texture tilts the normal; how far the kernel's tilted normal
                    // may be from it bounds the colour's change through the normal
                    // (normal_change, added to the bound below: the normal's and the other
                    // texels' changes are each small, and their joint effect is second order).
                    dvec3 shading_normal = N;
                    double normal_error = 0;
                    if (m.normal_texture.index >= 0) {
                        const MappedNormal mapped =
                            reference_normal_mapped(scene, m, g.triangle[i], g.b1[i], g.b2[i], N, G, t.normal,
                                                    dvec3(change(m.normal_texture)));
                        shading_normal = mapped.normal;
                        normal_error = mapped.error;
                        frame.normal_error[g.pixel[i]] = float(mapped.error);
                    }
                    c = reference_shade_point(scene, s, P, shading_normal, G, viewer,
                                              textured_material(scene, m, t), bvh, normal_error);
                    double bound = texel_change_colour_bound(
                        scene, m, t, change,
                        [&](const Material& moved) {
                            return reference_shade_point(scene, s, P, shading_normal, G, viewer, moved, bvh)
                                .colour;
                        },
                        c.colour);
                    bound += std::max({c.normal_change.x, c.normal_change.y, c.normal_change.z});
                    frame.texture_error[g.pixel[i]] = float(std::fmin(bound, float_max));
                }
            } else {
                const glm::uvec3 tri = scene.triangles[g.triangle[i]];
                const dvec3 p0(scene.positions[tri.x]);
                const dvec3 winding =
                    glm::cross(dvec3(scene.positions[tri.y]) - p0, dvec3(scene.positions[tri.z]) - p0);
                const bool seen_from_behind = glm::dot(winding, dvec3(g.gx[i], g.gy[i], g.gz[i])) < 0;
                // Each weight clamped at 0, as the kernel does: no negative colour.
                const double b1 = g.b1[i], b2 = g.b2[i];
                const double w1 = std::max(0.0, b1), w2 = std::max(0.0, b2), w0 = std::max(0.0, 1.0 - b1 - b2);
                const auto interpolate = [&](const std::vector<ShadedPoint>& values) {
                    ShadedPoint p;
                    p.colour =
                        w0 * values[tri.x].colour + w1 * values[tri.y].colour + w2 * values[tri.z].colour;
                    p.error_scale = w0 * values[tri.x].error_scale + w1 * values[tri.y].error_scale +
                                    w2 * values[tri.z].error_scale;
                    return p;
                };
                if (!light_per_vertex) {
                    c = interpolate(seen_from_behind ? back : front);
                } else {
                    const ShadedPoint d = interpolate(seen_from_behind ? back : front);
                    const ShadedPoint sp = interpolate(seen_from_behind ? back_specular : front_specular);
                    const auto weigh = [&](const Material& m, bool error) {
                        const dvec3 unlit =
                            clamp_finite(dvec3(m.emission) + dvec3(m.ka) * dvec3(scene.ambient));
                        return error ? unlit + dvec3(m.kd) * d.error_scale + dvec3(m.ks) * sp.error_scale
                                     : clamp_finite(unlit + dvec3(m.kd) * d.colour + dvec3(m.ks) * sp.colour);
                    };
                    const Material& m = scene.materials[g.material[i]];
                    if (!m.textured()) {
                        c.colour = weigh(m, false);
                        c.error_scale = weigh(m, true);
                    } else {
                        const dvec3 P{g.px[i], g.py[i], g.pz[i]}, G{g.gx[i], g.gy[i], g.gz[i]};
                        const TextureFootprint fp =
                            reference_footprint(scene, g.rays, viewer.eye, g.triangle[i], P, G);
                        const MaterialTexels t = material_texels(scene, m, g.triangle[i], b1, b2, &fp);
                        const Material textured = textured_material(scene, m, t);
                        c.colour = weigh(textured, false);
                        c.error_scale = weigh(textured, true);
                        const auto change = [&](const TextureRef& ref) {
                            if (ref.index < 0) return glm::dvec4(0.0);
                            return texture_change_bound(scene, ref, g.triangle[i],
                                                        reference_texcoord(scene, ref, g.triangle[i], b1, b2),
                                                        &fp);
                        };
                        frame.texture_error[g.pixel[i]] = float(std::fmin(
                            texel_change_colour_bound(
                                scene, m, t, change,
                                [&](const Material& moved) { return weigh(moved, false); }, c.colour),
                            float_max));
                    }
                }
            }
            float* out = &image.rgba[size_t(g.pixel[i]) * 4];
            for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(std::fmin(c.colour[k], float_max));
            out[3] = 1.0f;
            double scale = std::max({c.error_scale.x, c.error_scale.y, c.error_scale.z});
            frame.error_scale[g.pixel[i]] = static_cast<float>(std::fmin(scale, float_max));
        }
    };
    unsigned n = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    const size_t chunk = (g.covered() + n - 1) / n;
    for (unsigned t = 0; t < n; ++t) {
        size_t begin = std::min(g.covered(), t * chunk), end = std::min(g.covered(), begin + chunk);
        pool.emplace_back(shade_range, begin, end);
    }
    for (auto& th : pool) th.join();
    return frame;
}

}  // namespace clshade
