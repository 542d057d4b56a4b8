// The 8-wide BVH the kernels traverse by default: the binary SAH BVH (bvh.hpp) collapsed so
// that each node holds up to 8 children, their boxes in structure-of-arrays order
// (kernels/clshade_shared.h: ClsWideNode) so one vector operation per slab plane tests all
// of them (kernels/bvh_traverse_wide.h). Leaves and triangles are the binary BVH's own, in
// the same order: only the inner levels change. docs/BVH.md gives the method and figures.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bvh/bvh.hpp"
#include "clshade_shared.h"

namespace clshade {

// Which hierarchy a traversal kernel walks.
enum class BvhLayout {
    Binary,  // ClsBvhNode, one box per test (the first kernels; kept for comparison)
    Wide,    // ClsWideNode, 8 boxes per test (the default)
};

std::string to_string(BvhLayout layout);     // "binary", "wide"
BvhLayout parse_bvh_layout(const std::string& name);  // throws InputError naming the choices

struct WideBvh {
    // Node 0 is the root. Never empty: a BVH without triangles gives one node of empty slots.
    std::vector<ClsWideNode> nodes;
    uint32_t depth = 0;  // levels of wide nodes (the root alone: 1)
};

// Collapses `bvh` (whose triangles stay where they are: index WideBvh leaves into
// bvh.triangles). Each node takes the binary subtree under it greedily: while it has fewer
// than 8 children, the inner child with the largest surface area is replaced by its two
// children. Deterministic. The depth never exceeds the binary BVH's.
WideBvh collapse_bvh(const Bvh& bvh);

}  // namespace clshade
