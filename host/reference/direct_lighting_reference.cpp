#include "reference/direct_lighting_reference.hpp"

#include "bvh/ray_offset.hpp"
#include "common/error.hpp"
#include "reference/ray_reference.hpp"
#include "reference/reference_shading.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

namespace clshade {

namespace {

using glm::dvec3;
using ref::clamp_finite;
using ref::Incident;
using ref::normalize;

constexpr double float_max = FLT_MAX;

}  // namespace

Viewer viewer_of(const Camera& camera) {
    Viewer v;
    v.eye = dvec3(camera.position);
    v.orthographic = camera.orthographic;
    v.to_viewer = glm::normalize(dvec3(glm::inverse(glm::dmat4(camera.view))[2]));  // camera +z in world space
    return v;
}

ShadedPoint reference_shade_point(const Scene& scene, const LightingSettings& s, dvec3 P, dvec3 N_in, dvec3 G_in,
                                  const Viewer& viewer, uint32_t material, const Bvh* bvh) {
    if (s.shadows && !bvh) throw RuntimeError("reference shadows need the scene's BVH");
    const Material& m = scene.materials[material];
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
        }
    }
    return out;
}

ReferenceFrame reference_direct_lighting(const Scene& scene, const Camera& camera, const GBuffer& g,
                                         const LightingSettings& s, unsigned threads, const Bvh* bvh) {
    if (s.shadows && !bvh) throw RuntimeError("reference shadows need the scene's BVH");  // before any thread
    ReferenceFrame frame{Image(g.width, g.height), std::vector<float>(size_t(g.width) * g.height, 0.0f)};
    Image& image = frame.image;
    for (size_t p = 0; p < image.rgba.size(); ++p) image.rgba[p] = s.background[p % 4];
    const Viewer viewer = viewer_of(camera);

    // Vertex shading: every vertex once per side, as the kernel does.
    std::vector<ShadedPoint> front, back;
    std::vector<uint32_t> vertex_material(scene.positions.size(), 0);
    for (size_t t = 0; t < scene.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) vertex_material[scene.triangles[t][k]] = scene.triangle_material[t];
    if (s.shading == Shading::Vertex) {
        front.resize(scene.positions.size());
        back.resize(scene.positions.size());
        for (size_t v = 0; v < scene.positions.size(); ++v) {
            dvec3 P(scene.positions[v]), N(scene.normals[v]);
            front[v] = reference_shade_point(scene, s, P, N, dvec3(0.0), viewer, vertex_material[v], bvh);
            back[v] = reference_shade_point(scene, s, P, -N, dvec3(0.0), viewer, vertex_material[v], bvh);
        }
    }

    auto shade_range = [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            ShadedPoint c;
            if (s.shading == Shading::Fragment) {
                c = reference_shade_point(scene, s, {g.px[i], g.py[i], g.pz[i]}, {g.nx[i], g.ny[i], g.nz[i]},
                                          {g.gx[i], g.gy[i], g.gz[i]}, viewer, g.material[i], bvh);
            } else {
                const glm::uvec3 tri = scene.triangles[g.triangle[i]];
                const dvec3 p0(scene.positions[tri.x]);
                const dvec3 winding = glm::cross(dvec3(scene.positions[tri.y]) - p0, dvec3(scene.positions[tri.z]) - p0);
                const bool seen_from_behind = glm::dot(winding, dvec3(g.gx[i], g.gy[i], g.gz[i])) < 0;
                const auto& colours = seen_from_behind ? back : front;
                // Each weight clamped at 0, as the kernel does: no negative colour.
                const double b1 = g.b1[i], b2 = g.b2[i];
                const double w1 = std::max(0.0, b1), w2 = std::max(0.0, b2), w0 = std::max(0.0, 1.0 - b1 - b2);
                c.colour = w0 * colours[tri.x].colour + w1 * colours[tri.y].colour + w2 * colours[tri.z].colour;
                c.error_scale = w0 * colours[tri.x].error_scale + w1 * colours[tri.y].error_scale +
                                w2 * colours[tri.z].error_scale;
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
