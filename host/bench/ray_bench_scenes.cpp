#include "bench/ray_bench_scenes.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "bvh/ray_offset.hpp"
#include "scene/procedural.hpp"

namespace clshade {

namespace {

void quad(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    const auto i = static_cast<uint32_t>(s.positions.size());
    s.positions.insert(s.positions.end(), {a, b, c, d});
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    s.normals.insert(s.normals.end(), {n, n, n, n});
    s.triangles.emplace_back(i, i + 1, i + 2);
    s.triangles.emplace_back(i, i + 2, i + 3);
}

// An axis-aligned block's four sides and top.
void block(Scene& s, glm::vec3 lo, glm::vec3 hi) {
    const glm::vec3 p[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z},
                            {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    quad(s, p[4], p[7], p[6], p[5]);  // top
    quad(s, p[0], p[1], p[5], p[4]);
    quad(s, p[1], p[2], p[6], p[5]);
    quad(s, p[2], p[3], p[7], p[6]);
    quad(s, p[3], p[0], p[4], p[7]);
}

void finish(Scene& s, glm::vec3 eye, glm::vec3 target, float yfov) {
    s.triangle_material.assign(s.triangles.size(), 0);
    s.materials.resize(1);
    s.bounds_min = s.bounds_max = s.positions.at(0);
    for (auto p : s.positions) {
        s.bounds_min = glm::min(s.bounds_min, p);
        s.bounds_max = glm::max(s.bounds_max, p);
    }
    s.camera.position = eye;
    s.camera.view = glm::lookAt(eye, target, glm::vec3(0, 1, 0));
    s.camera.yfov = yfov;
    s.has_camera = true;
}

}  // namespace

Scene cornell_box_scene() {
    Scene s;
    quad(s, {0, 0, 0}, {1, 0, 0}, {1, 0, -1}, {0, 0, -1});   // floor
    quad(s, {0, 1, 0}, {0, 1, -1}, {1, 1, -1}, {1, 1, 0});   // ceiling
    quad(s, {0, 0, -1}, {1, 0, -1}, {1, 1, -1}, {0, 1, -1}); // back
    quad(s, {0, 0, 0}, {0, 0, -1}, {0, 1, -1}, {0, 1, 0});   // left
    quad(s, {1, 0, 0}, {1, 1, 0}, {1, 1, -1}, {1, 0, -1});   // right
    quad(s, {0.4f, 0.999f, -0.4f}, {0.4f, 0.999f, -0.6f}, {0.6f, 0.999f, -0.6f}, {0.6f, 0.999f, -0.4f});  // light
    block(s, {0.15f, 0.0f, -0.75f}, {0.45f, 0.6f, -0.45f});  // tall block
    block(s, {0.55f, 0.0f, -0.45f}, {0.85f, 0.3f, -0.15f});  // short block
    finish(s, {0.5f, 0.5f, 1.4f}, {0.5f, 0.5f, 0.0f}, 0.75f);
    return s;
}

Scene sphere_grid_scene(uint32_t side) {
    Scene s;
    for (uint32_t gy = 0; gy < side; ++gy)
        for (uint32_t gx = 0; gx < side; ++gx)
            append_uv_sphere(s, {2.5f * float(gx), 1.0f, -2.5f * float(gy)}, 1.0f, 100, 50, 0);
    // The floor: 100 x 100 cells.
    const float extent = 2.5f * float(side) + 2.0f;
    append_grid(s, {-2.0f, 0.0f, 2.0f}, {extent, 0.0f, 0.0f}, {0.0f, 0.0f, -extent}, 100, 0);
    const float mid = 1.25f * float(side - 1);
    finish(s, {mid, 0.45f * extent, 0.35f * extent}, {mid, 0.0f, -mid}, 0.9f);
    return s;
}

std::vector<Ray> camera_rays(const Scene& scene, uint32_t width, uint32_t height) {
    const glm::mat4 to_world = glm::inverse(scene.camera.view);
    const float h = std::tan(0.5f * scene.camera.yfov), aspect = float(width) / float(height);
    std::vector<Ray> rays;
    rays.reserve(size_t(width) * height);
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            const float fx = (2.0f * (float(x) + 0.5f) / float(width) - 1.0f) * h * aspect;
            const float fy = (1.0f - 2.0f * (float(y) + 0.5f) / float(height)) * h;
            rays.push_back({scene.camera.position, glm::normalize(glm::vec3(to_world * glm::vec4(fx, fy, -1.0f, 0.0f)))});
        }
    return rays;
}

std::vector<Ray> diffuse_bounce_rays(const Scene& scene, const std::vector<Ray>& rays, const std::vector<RayHit>& hits,
                                     uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Ray> out;
    for (size_t i = 0; i < rays.size(); ++i) {
        if (!hits[i].hit()) continue;
        const glm::uvec3 v = scene.triangles[hits[i].triangle];
        const glm::vec3 a = scene.positions[v.x], b = scene.positions[v.y], c = scene.positions[v.z];
        const glm::vec3 p = (1.0f - hits[i].b1 - hits[i].b2) * a + hits[i].b1 * b + hits[i].b2 * c;
        glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        if (glm::dot(n, rays[i].direction) > 0) n = -n;
        // Cosine-distributed about n (Malley's method) in a frame built from n.
        const glm::vec3 t = glm::normalize(std::fabs(n.x) > 0.5f ? glm::cross(n, glm::vec3(0, 1, 0))
                                                                  : glm::cross(n, glm::vec3(1, 0, 0)));
        const glm::vec3 bt = glm::cross(n, t);
        const float r = std::sqrt(unit(rng)), phi = 2.0f * std::numbers::pi_v<float> * unit(rng);
        const float x = r * std::cos(phi), y = r * std::sin(phi), z = std::sqrt(std::max(0.0f, 1.0f - x * x - y * y));
        out.push_back({offset_ray_origin(p, n), glm::normalize(x * t + y * bt + z * n)});
    }
    return out;
}

}  // namespace clshade
