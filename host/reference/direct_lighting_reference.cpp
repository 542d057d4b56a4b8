#include "reference/direct_lighting_reference.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

namespace clshade {

namespace {

using glm::dvec3;

constexpr double float_max = FLT_MAX;
constexpr double min_light_distance = 1e-10;  // CLS_MIN_LIGHT_DISTANCE

dvec3 clamp_finite(dvec3 v) { return {std::fmin(v.x, float_max), std::fmin(v.y, float_max), std::fmin(v.z, float_max)}; }

// Normalises by the largest component first (the kernel's rule); false for zero/inf/NaN.
bool normalize(dvec3 v, dvec3& unit, double& length) {
    double m = std::fmax(std::fmax(std::fabs(v.x), std::fabs(v.y)), std::fabs(v.z));
    if (!(m > 0.0) || !std::isfinite(m)) return false;
    dvec3 s = v / m;
    double l = std::sqrt(glm::dot(s, s));
    unit = s / l;
    length = m * l;
    return true;
}

double pow01(double x, double n) {
    if (n == 0.0) return 1.0;  // 0^0 := 1, a constant lobe
    if (x <= 0.0) return 0.0;
    return std::pow(x, n);
}

struct Incident {
    dvec3 L, E;
};

bool light_at(const Light& light, dvec3 P, Incident& in) {
    dvec3 colour = dvec3(light.color) * double(light.intensity);
    if (light.type == LightType::Directional) {
        in.L = -dvec3(light.direction);
        in.E = colour;
        return true;
    }
    double d;
    if (!normalize(dvec3(light.position) - P, in.L, d)) return false;
    d = std::max(d, min_light_distance);
    double attenuation = 1.0 / (d * d);
    if (light.range > 0) attenuation *= std::clamp(1.0 - std::pow(d / light.range, 4.0), 0.0, 1.0);
    if (light.type == LightType::Spot) {
        // KHR_lights_punctual: smooth step between the outer and inner cone, squared.
        double cos_outer = std::cos(double(light.outer_cone_angle));
        double scale = 1.0 / std::max(std::cos(double(light.inner_cone_angle)) - cos_outer, 1e-3);
        double a = std::clamp(-glm::dot(dvec3(light.direction), in.L) * scale - cos_outer * scale, 0.0, 1.0);
        attenuation *= a * a;
    }
    if (!(attenuation > 0)) return false;
    in.E = clamp_finite(colour * attenuation);
    return true;
}

ShadedPoint reflect_light(const LightingSettings& s, const Material& m, dvec3 N, dvec3 V, bool has_view,
                          const Incident& in) {
    const bool physical = s.normalization == Normalization::Physical;
    const double pi = std::numbers::pi;
    const dvec3 diffuse_scale = dvec3(m.kd) * (physical ? 1.0 / pi : 1.0) * in.E;
    ShadedPoint out;
    // Even an unlit side can be lit by the float kernel's cosine being a hair above 0.
    out.error_scale = diffuse_scale;
    double cos_theta = glm::dot(N, in.L);
    if (!(cos_theta > 0)) return out;
    cos_theta = std::min(cos_theta, 1.0);
    out.colour = clamp_finite(diffuse_scale * cos_theta);
    const dvec3 ks(m.ks);
    // No highlight for a viewer behind the shading surface (this also keeps L + V from 0).
    if (s.model == LightingModel::Lambert || !has_view || !(glm::dot(N, V) > 0) || ks == dvec3(0.0)) return out;

    const double n = m.ns;
    double x, norm, conditioning = 1.0;
    if (s.model == LightingModel::Phong) {
        dvec3 R = 2.0 * cos_theta * N - in.L;
        x = std::clamp(glm::dot(V, R), 0.0, 1.0);
        norm = (n + 2.0) / (2.0 * pi);
    } else {
        dvec3 H;
        double length = 0;
        x = normalize(in.L + V, H, length) ? std::clamp(glm::dot(N, H), 0.0, 1.0) : 0.0;
        conditioning = 2.0 / std::max(length, 1e-300);
        norm = (n + 8.0) / (8.0 * pi);
    }
    const dvec3 specular_scale = physical ? ks * norm * in.E : ks * in.E;  // before cosine and lobe
    const double specular_cos = physical ? cos_theta : 1.0;  // classic Phong has no cosine
    out.colour = clamp_finite(out.colour + clamp_finite(specular_scale * (pow01(x, n) * specular_cos)));
    out.error_scale += specular_scale * ((1.0 + 0.61 * std::sqrt(n)) * conditioning);
    return out;
}

}  // namespace

ShadedPoint reference_shade_point(const Scene& scene, const LightingSettings& s, dvec3 P, dvec3 N_in, dvec3 G_in,
                                  dvec3 eye, uint32_t material) {
    const Material& m = scene.materials[material];
    ShadedPoint out;
    out.colour = clamp_finite(dvec3(m.emission) + dvec3(m.ka) * dvec3(scene.ambient));
    out.error_scale = out.colour;
    dvec3 N(0.0), V(0.0);  // V stays unused when there is no view direction
    double length;
    if (!normalize(N_in, N, length) && !normalize(G_in, N, length)) return out;
    bool has_view = normalize(eye - P, V, length);
    // Lights in the kernel's order (directional, point, spot), so sums round alike.
    for (LightType type : {LightType::Directional, LightType::Point, LightType::Spot}) {
        for (const Light& light : scene.lights) {
            Incident in;
            if (light.type != type || !light_at(light, P, in)) continue;
            ShadedPoint term = reflect_light(s, m, N, V, has_view, in);
            out.colour = clamp_finite(out.colour + term.colour);
            out.error_scale += term.error_scale;
        }
    }
    return out;
}

ReferenceFrame reference_direct_lighting(const Scene& scene, const Camera& camera, const GBuffer& g,
                                         const LightingSettings& s, unsigned threads) {
    ReferenceFrame frame{Image(g.width, g.height), std::vector<float>(size_t(g.width) * g.height, 0.0f)};
    Image& image = frame.image;
    for (size_t p = 0; p < image.rgba.size(); ++p) image.rgba[p] = s.background[p % 4];
    const dvec3 eye(camera.position);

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
            front[v] = reference_shade_point(scene, s, P, N, dvec3(0.0), eye, vertex_material[v]);
            back[v] = reference_shade_point(scene, s, P, -N, dvec3(0.0), eye, vertex_material[v]);
        }
    }

    auto shade_range = [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            ShadedPoint c;
            if (s.shading == Shading::Fragment) {
                c = reference_shade_point(scene, s, {g.px[i], g.py[i], g.pz[i]}, {g.nx[i], g.ny[i], g.nz[i]},
                                          {g.gx[i], g.gy[i], g.gz[i]}, eye, g.material[i]);
            } else {
                const glm::uvec3 tri = scene.triangles[g.triangle[i]];
                const dvec3 p0(scene.positions[tri.x]);
                const dvec3 winding = glm::cross(dvec3(scene.positions[tri.y]) - p0, dvec3(scene.positions[tri.z]) - p0);
                const bool seen_from_behind = glm::dot(winding, dvec3(g.gx[i], g.gy[i], g.gz[i])) < 0;
                const auto& colours = seen_from_behind ? back : front;
                const double w1 = g.b1[i], w2 = g.b2[i], w0 = 1.0 - w1 - w2;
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
