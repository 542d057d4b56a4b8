// The 8-wide BVH the kernels traverse by default: the binary SAH BVH (bvh.hpp) collapsed so
// that each node holds up to 8 children, their boxes in structure-of-arrays order
// (kernels/clshade_shared.h: ClsWideNode) so one vector operation per slab plane tests all
// of them (kernels/bvh_traverse_wide.h). Leaves are the binary BVH's own, with their
// triangles copied into blocks of CLS_LEAF_LANES (ClsTriangleBlock) that the kernel tests in
// lanes, in the same order. docs/BVH.md gives the method and figures.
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
    // The leaves' triangles: each leaf's in its own blocks, in bvh.triangles order. Never empty
    // (one block of padding without triangles), so it can always be uploaded.
    std::vector<ClsTriangleBlock> blocks;
    // For each slot (block * CLS_LEAF_LANES + lane): its index into bvh.triangles, or
    // CLS_WIDE_EMPTY for padding. Host-side only (validation); the kernel needs ids alone.
    std::vector<uint32_t> slot_triangle;
    uint32_t depth = 0;  // levels of wide nodes (the root alone: 1)
};

// Collapses `bvh`, its leaves' triangles copied into blocks. Which binary nodes become wide
// nodes is chosen by dynamic programming (Ylitie, Karras and Laine 2017) to minimise the
// summed surface area of the wide nodes, the SAH cost of the inner levels, with at most 8
// children each; a node's children keep the binary tree's left-to-right order.
// Deterministic. The depth never exceeds the binary BVH's.
WideBvh collapse_bvh(const Bvh& bvh);

}  // namespace clshade
