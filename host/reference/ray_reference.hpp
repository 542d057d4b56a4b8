// Double-precision closest-hit and any-hit queries over a Bvh's nodes and the Scene's own
// triangles (through ClsTriangle::id, not the BVH's float copies), with its own slab test
// and its own triangle test: signed volumes (scalar triple products) in double rather than
// the kernel's shear transform in float, so that a bug in either cannot hide in shared code.
// A hit is a point the triangle's material keeps: where texture alpha cuts it out
// (alphaMode MASK, host/scene/alpha_mask.hpp) the ray passes, as the rasteriser cuts it out.
#pragma once

#include <cstdint>

#include "bvh/bvh.hpp"
#include "bvh/ray.hpp"
#include "scene/scene.hpp"

namespace clshade {

struct ReferenceHit {
    bool hit = false;
    double t = 0.0;
    uint32_t triangle = kNoHit;  // index into Scene::triangles
    double b1 = 0.0, b2 = 0.0;   // barycentric weights of vertices 1 and 2
};

// The nearest triangle with 0 < t < ray.tmax. Rays the kernel rejects (non-finite origin or
// direction, zero direction, NaN or non-positive tmax) miss here too.
ReferenceHit reference_closest_hit(const Scene& scene, const Bvh& bvh, const Ray& ray);

// Whether any triangle has a kept point with 0 < t < ray.tmax.
bool reference_any_hit(const Scene& scene, const Bvh& bvh, const Ray& ray);

// One triangle alone (no BVH): a hit with 0 < t < tmax, or none (alpha not tested).
ReferenceHit reference_intersect_triangle(const Scene& scene, uint32_t triangle, const Ray& ray, double tmax);

}  // namespace clshade
