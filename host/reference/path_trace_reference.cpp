#include "reference/path_trace_reference.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numbers>
#include <thread>

#include "bvh/ray.hpp"
#include "bvh/ray_offset.hpp"
#include "raster/gbuffer.hpp"
#include "reference/normal_mapping.hpp"
#include "reference/ray_reference.hpp"
#include "reference/reference_shading.hpp"
#include "scene/alpha_mask.hpp"
#include "stochastic/sampler.hpp"

namespace clshade {

namespace {

using glm::dvec3;
constexpr double pi = std::numbers::pi;

double max3(dvec3 v) { return std::max({v.x, v.y, v.z}); }

// Duff et al. 2017: the kernel's basis, so that the same numbers give the same directions.
dvec3 to_world(dvec3 d, dvec3 n) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z), c = n.x * n.y * a;
    const dvec3 t(1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x), b(c, sign + n.y * n.y * a, -n.y);
    return d.x * t + d.y * b + d.z * n;
}

dvec3 sample_cosine(double u, double v) {  // concentric disk, lifted
    const double a = 2 * u - 1, b = 2 * v - 1;
    double r = 0, phi = 0;
    if (a != 0 || b != 0) {
        if (std::fabs(a) > std::fabs(b)) r = a, phi = pi / 4 * (b / a);
        else r = b, phi = pi / 2 - pi / 4 * (a / b);
    }
    const double x = r * std::cos(phi), y = r * std::sin(phi);
    return {x, y, std::sqrt(std::max(0.0, 1 - x * x - y * y))};
}

dvec3 sample_lobe(double u, double v, double n) {  // cos alpha = (1 - u)^(1/(n+1))
    const double cos_a = std::pow(1 - u, 1 / (n + 1));
    const double sin_a = std::sqrt(std::max(0.0, 1 - cos_a * cos_a));
    return {sin_a * std::cos(2 * pi * v), sin_a * std::sin(2 * pi * v), cos_a};
}

double lobe_pdf(double cos_a, double n) { return (n + 1) / (2 * pi) * ref::pow01(std::clamp(cos_a, 0.0, 1.0), n); }

struct Context {
    const Scene& scene;
    const TraceScene& trace;
    const PathTraceSettings& settings;
    LightingSettings lighting;
};

double specular_weight(const Context& c, const Material& m) {
    if (c.settings.model == LightingModel::Lambert) return 0;
    const double s = double(m.ks.r) + m.ks.g + m.ks.b, d = double(m.kd.r) + m.kd.g + m.kd.b;
    return s + d > 0 ? s / (s + d) : 0;
}

double bsdf_pdf(const Context& c, const Material& m, dvec3 N, dvec3 V, dvec3 wi, double p_spec) {
    const double cos_i = glm::dot(N, wi);
    if (!(cos_i > 0)) return 0;
    double pdf = (1 - p_spec) * cos_i / pi;
    if (p_spec > 0 && c.settings.model == LightingModel::Phong) {
        pdf += p_spec * lobe_pdf(glm::dot(wi, 2 * glm::dot(N, V) * N - V), m.ns);
    } else if (p_spec > 0) {
        dvec3 H;
        double length;
        if (ref::normalize(wi + V, H, length) && glm::dot(V, H) > 0)
            pdf += p_spec * lobe_pdf(glm::dot(N, H), m.ns) / (4 * glm::dot(V, H));
    }
    return pdf;
}

dvec3 f_cos(const Context& c, const Material& m, dvec3 N, dvec3 V, dvec3 wi) {
    return ref::reflect_light(c.lighting, m, N, V, true, {wi, dvec3(1.0)}).colour;
}

Ray ray_from(dvec3 origin, dvec3 direction, double tmax) {
    return {glm::vec3(origin), glm::vec3(direction), float(tmax)};
}

struct Vertex {
    dvec3 P, N, Ng;
    uint32_t material;
    uint32_t triangle;  // where on which triangle, for its texture
    double b1, b2;
};

// The surface a ray along `dir` hit: normals turned to the side it arrives from.
Vertex surface_at(const Scene& scene, const ReferenceHit& hit, dvec3 dir, bool& front, dvec3& Ng_front) {
    const glm::uvec3 tri = scene.triangles[hit.triangle];
    const dvec3 v0(scene.positions[tri.x]), v1(scene.positions[tri.y]), v2(scene.positions[tri.z]);
    dvec3 Ng = glm::normalize(glm::cross(v1 - v0, v2 - v0));
    Ng_front = Ng;
    front = glm::dot(Ng, dir) < 0;
    const double w0 = 1 - hit.b1 - hit.b2;
    dvec3 N = w0 * dvec3(scene.normals[tri.x]) + hit.b1 * dvec3(scene.normals[tri.y]) +
              hit.b2 * dvec3(scene.normals[tri.z]);
    if (!front) Ng = -Ng, N = -N;
    double length;
    if (!ref::normalize(N, N, length)) N = Ng;
    return {v0 + hit.b1 * (v1 - v0) + hit.b2 * (v2 - v0), N, Ng, scene.triangle_material[hit.triangle], hit.triangle,
            hit.b1, hit.b2};
}

// The radiance the surface at x emits (its material's emission, textured there).
dvec3 emission_at(const Scene& scene, const Vertex& x) {
    return dvec3(material_at(scene, x.material, x.triangle, x.b1, x.b2).emission);
}

// x's shading normal tilted by its material's normal texture at its finest level (the
// kernel's rule: kernels/path_common.h, cls_vertex_material), or as it is without one.
dvec3 normal_mapped_at(const Scene& scene, const Vertex& x) {
    const Material& m = scene.materials[x.material];
    if (m.normal_texture.index < 0) return x.N;
    const glm::dvec2 uv = reference_texcoord(scene, m.normal_texture, x.triangle, x.b1, x.b2);
    const dvec3 texel(sample_texture(scene.textures[size_t(m.normal_texture.index)], uv));
    return reference_normal_mapped(scene, m, x.triangle, x.b1, x.b2, x.N, x.Ng, texel, dvec3(0.0)).normal;
}

dvec3 path(const Context& c, uint32_t pixel, uint32_t sample, Vertex x, dvec3 V) {
    const Scene& scene = c.scene;
    const auto& emitters = c.trace.emitters.emitters;
    const uint32_t seed = c.settings.seed;
    dvec3 L(0.0), beta(1.0);
    for (uint32_t bounce = 0; bounce < c.settings.bounces; ++bounce) {
        const Material m = material_at(scene, x.material, x.triangle, x.b1, x.b2);
        x.N = normal_mapped_at(scene, x);
        const auto rb = sample4(c.settings.sampler, seed, pixel, sample, bounce, block_bsdf);
        const double p_spec = specular_weight(c, m);
        const dvec3 origin(offset_ray_origin(glm::vec3(x.P), glm::vec3(x.Ng)));

        for (LightType type : {LightType::Directional, LightType::Point, LightType::Spot})
            for (const Light& light : scene.lights) {
                ref::Incident in;
                if (light.type != type || !ref::light_at(light, x.P, in) || !(glm::dot(in.L, x.Ng) > 0)) continue;
                const dvec3 contribution = ref::reflect_light(c.lighting, m, x.N, V, true, in).colour;
                if (!(max3(contribution) > 0)) continue;
                const double distance = type == LightType::Directional
                                            ? INFINITY
                                            : glm::length(dvec3(light.position) - origin);
                if (!reference_any_hit(scene, c.trace.bvh, ray_from(origin, in.L, distance))) L += beta * contribution;
            }

        if (!emitters.empty()) {
            const auto rl = sample4(c.settings.sampler, seed, pixel, sample, bounce, block_light);
            size_t k = 0;
            while (k + 1 < emitters.size() && !(rl[0] < emitters[k].cdf)) ++k;  // linear, not binary: own code
            const ClsEmitter& e = emitters[k];
            const dvec3 e1(e.e1_x, e.e1_y, e.e1_z), e2(e.e2_x, e.e2_y, e.e2_z);
            const double s = std::sqrt(rl[1]);
            const dvec3 nl = glm::normalize(glm::cross(e1, e2));
            const dvec3 Q = dvec3(e.v0_x, e.v0_y, e.v0_z) + s * (1 - rl[2]) * e1 + s * rl[2] * e2;
            dvec3 wi;
            double t;
            // A point its material's alpha cuts out emits nothing (and no ray can hit it).
            const bool kept = alpha_keeps(scene, e.triangle, s * (1 - rl[2]), s * rl[2]);
            if (kept && ref::normalize(Q - x.P, wi, t) && glm::dot(wi, x.Ng) > 0) {
                double cos_l = -glm::dot(nl, wi);
                if (e.two_sided) cos_l = std::fabs(cos_l);
                const dvec3 fc = f_cos(c, m, x.N, V, wi);
                if (cos_l > 0 && max3(fc) > 0) {
                    const dvec3 target(offset_ray_origin(glm::vec3(Q), glm::vec3(glm::dot(nl, wi) < 0 ? nl : -nl)));
                    if (!reference_any_hit(scene, c.trace.bvh, ray_from(origin, target - origin, 1.0))) {
                        const double pdf_l = e.pick * t * t / (e.area * cos_l);
                        const double pdf_b = bsdf_pdf(c, m, x.N, V, wi, p_spec);
                        const dvec3 le = emission_at(
                            scene, {Q, nl, nl, e.material, e.triangle, s * (1 - rl[2]), s * rl[2]});
                        L += beta * fc * le * (pdf_l / (pdf_l * pdf_l + pdf_b * pdf_b));
                    }
                }
            }
        }

        dvec3 wi;
        if (rb[0] < p_spec && c.settings.model == LightingModel::Phong) {
            wi = to_world(sample_lobe(rb[1], rb[2], m.ns), 2 * glm::dot(x.N, V) * x.N - V);
        } else if (rb[0] < p_spec) {
            const dvec3 H = to_world(sample_lobe(rb[1], rb[2], m.ns), x.N);
            wi = 2 * glm::dot(V, H) * H - V;
        } else {
            wi = to_world(sample_cosine(rb[1], rb[2]), x.N);
        }
        wi = glm::normalize(wi);
        if (!(glm::dot(wi, x.Ng) > 0)) break;
        const double pdf_b = bsdf_pdf(c, m, x.N, V, wi, p_spec);
        if (!(pdf_b > 0)) break;
        beta *= f_cos(c, m, x.N, V, wi) / pdf_b;

        const ReferenceHit hit = reference_closest_hit(scene, c.trace.bvh, ray_from(origin, wi, INFINITY));
        if (!hit.hit) {
            L += beta * dvec3(c.settings.environment);
            break;
        }
        bool front;
        dvec3 Ng_front;
        x = surface_at(scene, hit, wi, front, Ng_front);
        const uint32_t emitter = c.trace.emitters.triangle_emitter[hit.triangle];
        if (emitter != CLS_NO_EMITTER && (front || emitters[emitter].two_sided)) {
            const ClsEmitter& e = emitters[emitter];
            const double pdf_l = e.pick * hit.t * hit.t / (e.area * std::fabs(glm::dot(Ng_front, wi)));
            L += beta * emission_at(scene, x) * (pdf_b * pdf_b / (pdf_b * pdf_b + pdf_l * pdf_l));
        }
        if (bounce + 1 >= c.settings.russian_roulette_depth) {
            const double q = std::min(max3(beta), 0.95);
            if (!(rb[3] < q)) break;
            beta /= q;
        }
        V = -wi;
    }
    return L;
}

Context context_for(const Scene& scene, const TraceScene& trace, const PathTraceSettings& settings) {
    Context c{scene, trace, settings, {}};
    c.lighting.model = settings.model;
    c.lighting.normalization = Normalization::Physical;
    return c;
}

struct Sample {
    dvec3 L{0.0};
    double coverage = 0;
};

Sample finite(Sample s) {
    if (!std::isfinite(s.L.x) || !std::isfinite(s.L.y) || !std::isfinite(s.L.z)) s.L = dvec3(0.0);
    return s;
}

// A sample from the G-buffer's pixel-centre first hit (which faces the camera).
Sample gbuffer_sample(const Context& c, const Viewer& viewer, const GBuffer& g, size_t i, uint32_t sample) {
    Vertex first{{g.px[i], g.py[i], g.pz[i]}, {}, {g.gx[i], g.gy[i], g.gz[i]}, g.material[i], g.triangle[i],
                 g.b1[i], g.b2[i]};
    double length;
    if (!ref::normalize({g.nx[i], g.ny[i], g.nz[i]}, first.N, length)) first.N = first.Ng;
    dvec3 V = viewer.to_viewer;
    if (!viewer.orthographic && !ref::normalize(viewer.eye - first.P, V, length)) V = first.N;
    return finite({emission_at(c.scene, first) + path(c, g.pixel[i], sample, first, V), 1.0});
}


// A sample through the pixel filter: the camera ray by unprojecting the sub-pixel point
// from the near plane (and to the far plane, if any) through the inverse view-projection.
Sample camera_sample(const Context& c, const Camera& camera, const std::vector<float>& filter, uint32_t width,
                     uint32_t height, uint32_t pixel, uint32_t sample) {
    const auto u = sample4(c.settings.sampler, c.settings.seed, pixel, sample, 0, block_camera);
    const double sx = double(pixel % width) + 0.5 + filter_table_offset(filter, u[0]);
    const double sy = double(pixel / width) + 0.5 + filter_table_offset(filter, u[1]);
    const glm::dmat4 unproject =
        glm::inverse(glm::dmat4(projection_matrix(camera, width, height)) * glm::dmat4(camera.view));
    const double ndc_x = 2 * sx / width - 1, ndc_y = 1 - 2 * sy / height;
    auto at_depth = [&](double ndc_z) {
        const glm::dvec4 p = unproject * glm::dvec4(ndc_x, ndc_y, ndc_z, 1.0);
        return dvec3(p) / p.w;
    };
    const dvec3 origin = at_depth(-1.0);
    // Orthographic: parallel rays from the near plane to the far one (it always has one).
    const dvec3 dir = camera.orthographic ? glm::normalize(at_depth(1.0) - origin)
                                          : glm::normalize(origin - dvec3(camera.position));
    const double tmax = camera.zfar > 0 ? glm::length(at_depth(1.0) - origin) : INFINITY;
    const ReferenceHit hit = reference_closest_hit(c.scene, c.trace.bvh, ray_from(origin, dir, tmax));
    if (!hit.hit) return {};
    bool front;
    dvec3 Ng_front;
    const Vertex first = surface_at(c.scene, hit, dir, front, Ng_front);
    const uint32_t emitter = c.trace.emitters.triangle_emitter[hit.triangle];
    dvec3 L(0.0);
    if (emitter != CLS_NO_EMITTER && (front || c.trace.emitters.emitters[emitter].two_sided))
        L = emission_at(c.scene, first);
    return finite({L + path(c, pixel, sample, first, -dir), 1.0});
}

}  // namespace

glm::dvec3 reference_path_sample(const Scene& scene, const TraceScene& trace, const Camera& camera,
                                 const GBuffer& gbuffer, const PathTraceSettings& settings, size_t i,
                                 uint32_t sample) {
    return gbuffer_sample(context_for(scene, trace, settings), viewer_of(camera), gbuffer, i, sample).L;
}

ReferencePathFrame reference_path_trace(const Scene& scene, const TraceScene& trace, const Camera& camera,
                                        const GBuffer& g, const PathTraceSettings& settings,
                                        uint32_t first_sample, uint32_t samples, unsigned threads) {
    const Context c = context_for(scene, trace, settings);
    const Viewer viewer = viewer_of(camera);  // once, not per sample
    const std::vector<float> filter = settings.filter ? filter_inverse_cdf(*settings.filter) : std::vector<float>{};
    // With a filter every pixel of the frame is sampled, else the G-buffer's covered ones.
    const size_t slots = settings.filter ? size_t(g.width) * g.height : g.covered();
    ReferencePathFrame frame{Image(g.width, g.height), Image(g.width, g.height)};
    auto shade_range = [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const uint32_t pixel = settings.filter ? uint32_t(i) : g.pixel[i];
            dvec3 sum(0.0), squares(0.0);
            double coverage = 0;
            for (uint32_t s = 0; s < samples; ++s) {
                const Sample x = settings.filter
                                     ? camera_sample(c, camera, filter, g.width, g.height, pixel, first_sample + s)
                                     : gbuffer_sample(c, viewer, g, i, first_sample + s);
                sum += x.L;
                squares += x.L * x.L;
                coverage += x.coverage;
            }
            const double n = samples;
            float* mean = frame.mean.at(pixel % g.width, pixel / g.width);
            float* variance = frame.variance.at(pixel % g.width, pixel / g.width);
            for (int k = 0; k < 3; ++k) {
                // Both saturate at FLT_MAX like the kernel's estimates (no Inf in a float image).
                mean[k] = float(std::min(sum[k] / n, double(FLT_MAX)));
                const double var = n > 1 ? std::max(0.0, (squares[k] / n - (sum[k] / n) * (sum[k] / n)) * n / (n - 1)) : 0;
                variance[k] = float(std::min(var, double(FLT_MAX)));
            }
            mean[3] = float(coverage / n);
        }
    };
    const unsigned n = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    const size_t chunk = (slots + n - 1) / n;
    for (unsigned t = 0; t < n; ++t) {
        const size_t begin = std::min(slots, t * chunk), end = std::min(slots, begin + chunk);
        pool.emplace_back(shade_range, begin, end);
    }
    for (auto& th : pool) th.join();
    return frame;
}

}  // namespace clshade
