// A bounding volume hierarchy over a Scene's triangles, in the flat layout the kernels walk
// (kernels/clshade_shared.h: ClsBvhNode, ClsTriangle; docs/BVH.md).
#pragma once

#include <cstdint>
#include <vector>

#include "clshade_shared.h"
#include "scene/scene.hpp"

namespace clshade {

// The deepest a leaf may sit (the root is depth 0). The builder guarantees it, whatever the
// input, and kernels/bvh_traverse.h sizes its private stack to it (CLS_BVH_STACK_SIZE; the
// two are compared by tests/bvh_test.cpp on every device): nearest-first traversal holds at
// most one deferred node per ancestor, so a stack of kBvhMaxDepth entries never overflows.
constexpr uint32_t kBvhMaxDepth = 64;

enum class BvhSplit {
    Sah,     // binned surface area heuristic (the default)
    Median,  // object median along the widest centroid axis (a baseline for tests)
};

struct BvhOptions {
    BvhSplit split = BvhSplit::Sah;
    uint32_t bins = 16;            // SAH bins per axis, over the centroid bounds
    uint32_t leaf_size = 4;        // a node with at most this many triangles is a leaf
    uint32_t max_leaf_size = 16;   // SAH may keep up to this many in a leaf when splitting costs more
    float traversal_cost = 1.0f;   // SAH cost of visiting a node, relative to one triangle test
    float intersection_cost = 1.0f;
    bool parallel = true;          // build the top subtrees on two threads (same result either way)
};

struct Bvh {
    // Depth-first: an inner node's left child follows it, its right child is at `first`;
    // a leaf holds triangles[first .. first + count). Never empty: a scene without triangles
    // gives one node with count = 0, first = 0 and inverted bounds, which every ray misses.
    std::vector<ClsBvhNode> nodes;
    // The scene's triangles in leaf order; ClsTriangle::id is the index into Scene::triangles.
    std::vector<ClsTriangle> triangles;
};

// Builds the BVH over scene.triangles and scene.positions. Deterministic: the same scene and
// options give the same nodes, byte for byte, with or without `parallel`. Throws InputError
// for a vertex index out of range or a non-finite position.
Bvh build_bvh(const Scene& scene, const BvhOptions& options = {});

// True for the empty BVH build_bvh() makes for a scene without triangles.
inline bool is_empty(const Bvh& bvh) {
    return bvh.triangles.empty();
}

}  // namespace clshade
