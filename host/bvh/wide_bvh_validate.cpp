#include "bvh/wide_bvh_validate.hpp"

#include <algorithm>
#include <limits>
#include <map>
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

}  // namespace

std::vector<std::string> wide_bvh_problems(const WideBvh& wide, const Bvh& bvh) {
    std::vector<std::string> problems;
    auto problem = [&](std::string p) {
        if (problems.size() < 20) problems.push_back(std::move(p));
    };
    if (wide.nodes.empty()) return {"no nodes"};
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
                const auto leaf = leaves.find({n.first[k], n.count[k]});
                if (leaf == leaves.end()) {
                    problem(where + ": leaf range is none of the binary BVH's leaves");
                    continue;
                }
                if (leaf->second.lo != b.lo || leaf->second.hi != b.hi) problem(where + ": leaf box differs");
                for (uint32_t i = n.first[k]; i < n.first[k] + n.count[k]; ++i) ++covered[i];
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
