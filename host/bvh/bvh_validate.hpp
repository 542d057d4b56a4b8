// Structural checks and statistics of a built BVH, for tests and for the benchmark's report.
#pragma once

#include <string>
#include <vector>

#include "bvh/bvh.hpp"

namespace clshade {

// Everything wrong with `bvh` as a BVH over `scene`, one line each; empty when valid:
// node indices in range and depth-first, every node reached once, every scene triangle in
// exactly one leaf, triangle copies equal to the scene's vertices, child bounds inside their
// parent's, leaf bounds containing their triangles, depth <= kBvhMaxDepth.
std::vector<std::string> bvh_problems(const Bvh& bvh, const Scene& scene);

struct BvhStats {
    size_t nodes = 0, leaves = 0;
    uint32_t depth = 0;          // deepest leaf (root: 0)
    uint32_t max_leaf_size = 0;
    double mean_leaf_size = 0;
    // Expected cost of a random ray by the surface area heuristic, in units of one triangle
    // test (traversal and intersection cost 1 each): sum over inner nodes of A(n)/A(root)
    // plus sum over leaves of count x A(n)/A(root).
    double sah_cost = 0;
};

BvhStats bvh_stats(const Bvh& bvh);

}  // namespace clshade
