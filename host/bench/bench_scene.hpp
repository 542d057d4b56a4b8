// What `clshade bench lighting` renders: a procedural scene built in code (so every run
// measures the same frame without a file), and the lights the benchmark puts into any scene.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.hpp"

namespace clshade {

struct BenchScene {
    Scene scene;
    // Where the lights should point: the objects of interest, not the whole ground.
    glm::vec3 focus_min{0.0f}, focus_max{0.0f};
};

// A ground plane that fills every pixel of a 16:9 (or narrower) frame and a grid of UV
// spheres on it, every material specular (ns from 2 to 2048), seen from above and in front
// so that nearly every pixel faces the camera and most lights: the specular path runs
// almost everywhere. ~120k triangles.
BenchScene bench_scene();

// `count` lights above the focus box, cycling point, directional, spot (so 4 and 16 lights
// mix all three kinds; 1 light is a point light), on a golden-angle spiral with colours
// around the hue circle. Deterministic (no random generator, whose distributions differ
// between standard libraries). Intensities fall as 1/count, so every light count gives a
// frame of about the same brightness and the error figures stay comparable.
std::vector<Light> bench_lights(unsigned count, glm::vec3 focus_min, glm::vec3 focus_max);

// `count` ranged lamps for the light-culling measurement: a grid of columns x rows = count
// cells over the x-z extent of [bounds_min, bounds_max] (y up), one lamp in each cell's
// centre, alternately point lights and spot lights pointing down, hung above everything at a
// quarter of the grid spacing, each with a range that reaches the lowest point below it and
// 0.8 grid spacings around on that level, so that every point of the floor is within range
// of at least one lamp and of two to three on average. Deterministic.
std::vector<Light> bench_lamps(unsigned count, glm::vec3 bounds_min, glm::vec3 bounds_max);

}  // namespace clshade
