// Structural checks of a collapsed 8-wide BVH against the binary BVH it came from, for tests.
#pragma once

#include <string>
#include <vector>

#include "bvh/bvh.hpp"
#include "bvh/wide_bvh.hpp"

namespace clshade {

// Everything wrong with `wide` as the collapse of `bvh`, one line each; empty when valid:
// child indices in range and every node reached exactly once from the root; every triangle
// of bvh.triangles in exactly one leaf slot, each leaf slot one of the binary BVH's leaves
// (same range, same box) whose triangles start a block, are copied exactly and are followed
// by padding to the block's end; a child node's slot boxes inside the slot box that points at it;
// empty slots with inverted boxes; `depth` right and no deeper than the binary BVH.
std::vector<std::string> wide_bvh_problems(const WideBvh& wide, const Bvh& bvh);

}  // namespace clshade
