#include "bvh/wide_bvh_validate.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <utility>

#include "bvh/bvh_box.hpp"
#include "bvh/bvh_validate.hpp"

namespace clshade {

namespace {

BvhBox slot_box(const ClsWideNode& n, int k) {
    BvhBox b;
    b.lo = {n.lo_x[k], n.lo_y[k], n.lo_z[k]};
    b.hi = {n.hi_x[k], n.hi_y[k], n.hi_z[k]};
    return b;
}

bool same_triangle(const ClsTriangleBlock& b, uint32_t k, const ClsTriangle& t) {
    return b.v0_x[k] == t.v0_x && b.v0_y[k] == t.v0_y && b.v0_z[k] == t.v0_z && b.v1_x[k] == t.v1_x &&
           b.v1_y[k] == t.v1_y && b.v1_z[k] == t.v1_z && b.v2_x[k] == t.v2_x && b.v2_y[k] == t.v2_y &&
           b.v2_z[k] == t.v2_z && b.id[k] == t.id;
}

// The bvh.triangles index where the leaf at slots [slot, slot + count) starts, if those slots
// start a block, hold consecutive triangles copied exactly, and are followed by padding up to
// the end of their last block.
template <class Report>
std::optional<uint32_t> leaf_range_start(const WideBvh& wide, const Bvh& bvh, uint32_t slot, uint32_t count,
                                         const std::string& where, Report& problem) {
    const uint64_t end = (uint64_t(slot) + count + CLS_LEAF_LANES - 1) / CLS_LEAF_LANES * CLS_LEAF_LANES;
    if (slot % CLS_LEAF_LANES != 0 || end > wide.slot_triangle.size()) {
        problem(where + ": leaf slots do not start a block or run past the blocks");
        return std::nullopt;
    }
    const uint32_t first = wide.slot_triangle[slot];
    for (uint32_t s = slot; s < end; ++s) {
        const uint32_t want = s < slot + count ? first + (s - slot) : CLS_WIDE_EMPTY;
        const ClsTriangleBlock& b = wide.blocks[s / CLS_LEAF_LANES];
        const uint32_t lane = s % CLS_LEAF_LANES;
        const bool ok = wide.slot_triangle[s] == want &&
                        (want == CLS_WIDE_EMPTY ? b.id[lane] == CLS_WIDE_EMPTY
                                                : want < bvh.triangles.size() && same_triangle(b, lane, bvh.triangles[want]));
        if (!ok) {
            problem(where + ": slot " + std::to_string(s) + " does not hold the leaf's triangle or padding");
            return std::nullopt;
        }
    }
    return first;
}

}  // namespace

std::vector<std::string> wide_bvh_problems(const WideBvh& wide, const Bvh& bvh) {
    std::vector<std::string> problems;
    auto problem = [&](std::string p) {
        if (problems.size() < 20) problems.push_back(std::move(p));
    };
    if (wide.nodes.empty()) return {"no nodes"};
    if (wide.blocks.empty() || wide.slot_triangle.size() != wide.blocks.size() * CLS_LEAF_LANES)
        return {"no blocks, or slot_triangle not one entry per slot"};
    // The binary BVH's leaves by range, with their boxes.
    std::map<std::pair<uint32_t, uint32_t>, BvhBox> leaves;
    for (const ClsBvhNode& n : bvh.nodes)
        if (n.count > 0) leaves[{n.first, n.count}] = box_of(n);
    std::vector<uint32_t> reached(wide.nodes.size(), 0), covered(bvh.triangles.size(), 0);
    uint32_t depth = 0;
    struct Visit {
        uint32_t node, level;
        BvhBox bound;  // the parent's slot box (the root: everything)
    };
    BvhBox everything;
    everything.lo = glm::vec3(-std::numeric_limits<float>::infinity());
    everything.hi = glm::vec3(std::numeric_limits<float>::infinity());
    std::vector<Visit> todo{{0, 1, everything}};
    while (!todo.empty()) {
        const Visit v = todo.back();
        todo.pop_back();
        if (reached[v.node]++ > 0) {
            problem("node " + std::to_string(v.node) + " is reached twice");
            continue;
        }
        depth = std::max(depth, v.level);
        const ClsWideNode& n = wide.nodes[v.node];
        for (int k = 0; k < CLS_WIDE_ARITY; ++k) {
            const std::string where = "node " + std::to_string(v.node) + " slot " + std::to_string(k);
            const BvhBox b = slot_box(n, k);
            if (n.first[k] == CLS_WIDE_EMPTY) {
                if (n.count[k] != 0 || !b.empty()) problem(where + ": empty slot with a count or a box");
                continue;
            }
            if (!v.bound.contains(b)) problem(where + ": box outside its parent's");
            if (n.count[k] > 0) {
                const std::optional<uint32_t> first = leaf_range_start(wide, bvh, n.first[k], n.count[k], where, problem);
                if (!first) continue;
                const auto leaf = leaves.find({*first, n.count[k]});
                if (leaf == leaves.end()) {
                    problem(where + ": leaf range is none of the binary BVH's leaves");
                    continue;
                }
                if (leaf->second.lo != b.lo || leaf->second.hi != b.hi) problem(where + ": leaf box differs");
                for (uint32_t i = *first; i < *first + n.count[k]; ++i) ++covered[i];
            } else if (n.first[k] >= wide.nodes.size()) {
                problem(where + ": child out of range");
            } else {
                todo.push_back({n.first[k], v.level + 1, b});
            }
        }
    }
    for (size_t i = 0; i < reached.size(); ++i)
        if (reached[i] == 0) problem("node " + std::to_string(i) + " is never reached");
    for (size_t i = 0; i < covered.size(); ++i)
        if (covered[i] != 1) problem("triangle " + std::to_string(i) + " is in " + std::to_string(covered[i]) + " leaves");
    if (depth != wide.depth) problem("depth is " + std::to_string(depth) + ", recorded " + std::to_string(wide.depth));
    if (wide.depth > bvh_stats(bvh).depth + 1) problem("deeper than the binary BVH");
    return problems;
}

}  // namespace clshade
