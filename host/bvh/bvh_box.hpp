// Axis-aligned boxes for the BVH builder and its checks.
#pragma once

#include <limits>

#include <glm/glm.hpp>

#include "clshade_shared.h"

namespace clshade {

struct BvhBox {
    // Starts inverted (lo > hi), so that growing it by anything gives that thing's bounds.
    glm::vec3 lo{std::numeric_limits<float>::infinity()};
    glm::vec3 hi{-std::numeric_limits<float>::infinity()};

    void grow(glm::vec3 p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void grow(const BvhBox& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    bool contains(const BvhBox& b) const {
        return glm::all(glm::lessThanEqual(lo, b.lo)) && glm::all(glm::greaterThanEqual(hi, b.hi));
    }
    // Half the surface area, in double: the SAH compares sums of products of these, and a
    // zero-volume box (a flat or degenerate cluster) must still give a finite, exact 0.
    double half_area() const {
        if (empty()) return 0.0;
        const glm::dvec3 e = glm::dvec3(hi) - glm::dvec3(lo);
        return e.x * e.y + e.y * e.z + e.z * e.x;
    }
};

// The bounds a node stores.
inline BvhBox box_of(const ClsBvhNode& n) {
    BvhBox b;
    b.lo = {n.min_x, n.min_y, n.min_z};
    b.hi = {n.max_x, n.max_y, n.max_z};
    return b;
}

// The bounds of a triangle's three vertices.
inline BvhBox box_of(const ClsTriangle& t) {
    BvhBox b;
    b.grow({t.v0_x, t.v0_y, t.v0_z});
    b.grow({t.v1_x, t.v1_y, t.v1_z});
    b.grow({t.v2_x, t.v2_y, t.v2_z});
    return b;
}

}  // namespace clshade
