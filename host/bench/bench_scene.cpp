#include "bench/bench_scene.hpp"

#include "scene/procedural.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

namespace clshade {

namespace {

constexpr float pi = std::numbers::pi_v<float>;

}  // namespace

BenchScene bench_scene() {
    BenchScene bench;
    Scene& s = bench.scene;
    s.materials = {
        phong_material({0.45f, 0.42f, 0.38f}, {0.25f, 0.25f, 0.25f}, 16.0f),  // 0: glossy ground
        phong_material({0.80f, 0.20f, 0.15f}, {0.50f, 0.50f, 0.50f}, 2.0f),
        phong_material({0.20f, 0.65f, 0.30f}, {0.40f, 0.40f, 0.40f}, 8.0f),
        phong_material({0.25f, 0.30f, 0.85f}, {0.60f, 0.60f, 0.60f}, 32.0f),
        phong_material({0.85f, 0.75f, 0.20f}, {0.80f, 0.70f, 0.50f}, 128.0f),
        phong_material({0.60f, 0.25f, 0.70f}, {0.90f, 0.90f, 0.90f}, 512.0f),
        phong_material({0.10f, 0.10f, 0.10f}, {1.00f, 1.00f, 1.00f}, 2048.0f),  // near mirror: a tight lobe
    };
    // Seen from (0, 9, 9) towards (0, 0, -1) with a vertical field of view of 0.8 rad, the top
    // corners of a 16:9 frame meet the ground at x = +-19, z = -17 and the bottom ones at
    // x = +-7, z = 5: this ground covers them with a margin.
    append_grid(s, {-26.0f, 0.0f, 14.0f}, {52.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -38.0f}, 64, 0);  // the ground
    constexpr int columns = 9, rows = 6;
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < columns; ++i) {
            const glm::vec3 centre(2.6f * (float(i) - 0.5f * (columns - 1)), 1.0f, 1.5f - 3.0f * float(j));
            append_uv_sphere(s, centre, 1.0f, 48, 24, static_cast<uint32_t>(1 + (i + 2 * j) % 6));
        }
    bench.focus_min = {-11.4f, 0.0f, -16.5f};
    bench.focus_max = {11.4f, 2.0f, 2.5f};

    s.ambient = {0.02f, 0.02f, 0.025f};
    s.bounds_min = s.bounds_max = s.positions[0];
    for (const auto& p : s.positions) {
        s.bounds_min = glm::min(s.bounds_min, p);
        s.bounds_max = glm::max(s.bounds_max, p);
    }
    const glm::vec3 eye(0.0f, 9.0f, 9.0f);
    s.camera.position = eye;
    s.camera.view = glm::lookAt(eye, glm::vec3(0.0f, 0.0f, -1.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    s.camera.yfov = 0.8f;
    s.camera.znear = 0.05f;
    s.has_camera = true;
    return bench;
}

std::vector<Light> bench_lights(unsigned count, glm::vec3 focus_min, glm::vec3 focus_max) {
    const glm::vec3 centre = 0.5f * (focus_min + focus_max);
    const glm::vec3 extent = focus_max - focus_min;
    const float size = std::max({extent.x, extent.y, extent.z, 1e-3f});
    const float height = focus_max.y + 0.4f * size;  // above everything of interest
    const float golden_angle = pi * (3.0f - std::sqrt(5.0f));
    constexpr LightType kinds[] = {LightType::Point, LightType::Directional, LightType::Spot};

    std::vector<Light> lights;
    for (unsigned i = 0; i < count; ++i) {
        Light l;
        l.type = kinds[i % 3];
        l.name = "bench" + std::to_string(i);
        const float angle = golden_angle * float(i);
        const float radius = 0.35f * size * std::sqrt((float(i) + 0.5f) / float(count));
        l.position = {centre.x + radius * std::cos(angle), height, centre.z + radius * std::sin(angle)};
        const float hue = 2 * pi * float(i) / float(std::max(count, 1u)) + 0.5f;
        l.color = {0.65f + 0.35f * std::cos(hue), 0.65f + 0.35f * std::cos(hue - 2.094f),
                   0.65f + 0.35f * std::cos(hue - 4.189f)};
        const float distance = height - centre.y;
        if (l.type == LightType::Directional) {
            // Steeply down, so the whole ground faces it.
            l.direction = glm::normalize(glm::vec3(0.4f * std::cos(angle), -1.0f, 0.4f * std::sin(angle)));
            l.intensity = 1.2f / float(count);
        } else {
            // About 1.2 / count of irradiance at the focus centre.
            l.intensity = 1.2f * distance * distance / float(count);
            l.direction = glm::normalize(centre - l.position);
        }
        if (l.type == LightType::Spot) {
            l.outer_cone_angle = 0.9f;
            l.inner_cone_angle = 0.5f;
        }
        lights.push_back(l);
    }
    return lights;
}

std::vector<Light> bench_lamps(unsigned count, glm::vec3 bounds_min, glm::vec3 bounds_max) {
    std::vector<Light> lamps;
    if (count == 0) return lamps;
    const glm::vec3 extent = glm::max(bounds_max - bounds_min, glm::vec3(1e-3f));
    // columns x rows = count exactly (no empty cell to leave a patch of floor unlit), with the
    // divisor of count that comes closest to the extent's proportions.
    const float ideal = std::sqrt(float(count) * extent.x / extent.z);
    unsigned columns = 1;
    for (unsigned d = 1; d <= count; ++d)
        if (count % d == 0 && std::fabs(std::log(float(d) / ideal)) < std::fabs(std::log(float(columns) / ideal)))
            columns = d;
    const unsigned rows = count / columns;
    const float spacing = std::max(extent.x / float(columns), extent.z / float(rows));
    const float height = bounds_max.y + 0.25f * spacing;
    const float drop = height - bounds_min.y, reach = 0.8f * spacing;
    const float range = std::sqrt(drop * drop + reach * reach);
    for (unsigned i = 0; i < count; ++i) {
        const unsigned column = i % columns, row = i / columns;
        Light l;
        l.name = "lamp" + std::to_string(i);
        l.type = i % 2 ? LightType::Spot : LightType::Point;
        l.position = {bounds_min.x + extent.x * (float(column) + 0.5f) / float(columns), height,
                      bounds_min.z + extent.z * (float(row) + 0.5f) / float(rows)};
        l.direction = {0.0f, -1.0f, 0.0f};
        l.outer_cone_angle = 1.2f;  // wider than the range's footprint
        l.inner_cone_angle = 0.8f;
        l.range = range;
        const float hue = 2 * pi * float(i) / float(count) + 0.5f;
        l.color = {0.65f + 0.35f * std::cos(hue), 0.65f + 0.35f * std::cos(hue - 2.094f),
                   0.65f + 0.35f * std::cos(hue - 4.189f)};
        l.intensity = 0.6f * drop * drop;  // about 0.6 of irradiance right below, before the window
        lamps.push_back(l);
    }
    return lamps;
}

}  // namespace clshade
