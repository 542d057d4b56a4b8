#include "bvh/bvh_validate.hpp"

#include <algorithm>

#include "bvh/bvh_box.hpp"

namespace clshade {

namespace {

struct Checker {
    const Bvh& bvh;
    const Scene& scene;
    std::vector<std::string> problems;
    std::vector<uint32_t> visits;      // per node
    std::vector<uint32_t> leaf_of;     // per BVH triangle slot: how many leaves hold it

    void fail(const std::string& what) {
        if (problems.size() < 20) problems.push_back(what);  // the first few say enough
    }

    // Iterative, with the depth checked, so that a corrupt BVH cannot overflow our stack.
    void walk() {
        struct Item {
            uint32_t node, depth;
        };
        std::vector<Item> stack{{0, 0}};
        while (!stack.empty()) {
            const Item it = stack.back();
            stack.pop_back();
            const std::string name = "node " + std::to_string(it.node);
            if (it.node >= bvh.nodes.size()) {
                fail(name + " is out of range");
                continue;
            }
            if (visits[it.node]++ > 0) {
                fail(name + " is reached twice");
                continue;
            }
            if (it.depth > kBvhMaxDepth) fail(name + " is deeper than kBvhMaxDepth");
            const ClsBvhNode& n = bvh.nodes[it.node];
            const BvhBox box = box_of(n);
            if (n.count > 0) {
                if (uint64_t(n.first) + n.count > bvh.triangles.size()) {
                    fail(name + " holds triangles past the end");
                    continue;
                }
                for (uint32_t i = n.first; i < n.first + n.count; ++i) {
                    ++leaf_of[i];
                    if (!box.contains(box_of(bvh.triangles[i])))
                        fail(name + " does not contain triangle slot " + std::to_string(i));
                }
                continue;
            }
            const uint32_t left = it.node + 1, right = n.first;
            if (right <= left || right >= bvh.nodes.size()) {
                fail(name + " has right child " + std::to_string(right) + ", not after its left child");
                continue;
            }
            for (uint32_t child : {left, right})
                if (!box.contains(box_of(bvh.nodes[child])))
                    fail("node " + std::to_string(child) + "'s bounds leave its parent's " + name);
            stack.push_back({right, it.depth + 1});
            stack.push_back({left, it.depth + 1});
        }
    }

    void check_triangles() {
        std::vector<uint32_t> seen(scene.triangles.size(), 0);
        for (size_t i = 0; i < bvh.triangles.size(); ++i) {
            const ClsTriangle& t = bvh.triangles[i];
            if (leaf_of[i] != 1) fail("triangle slot " + std::to_string(i) + " is in " + std::to_string(leaf_of[i]) + " leaves");
            if (t.id >= scene.triangles.size()) {
                fail("triangle slot " + std::to_string(i) + " has id out of range");
                continue;
            }
            ++seen[t.id];
            const glm::uvec3 v = scene.triangles[t.id];
            const glm::vec3 a = scene.positions[v.x], b = scene.positions[v.y], c = scene.positions[v.z];
            if (glm::vec3(t.v0_x, t.v0_y, t.v0_z) != a || glm::vec3(t.v1_x, t.v1_y, t.v1_z) != b ||
                glm::vec3(t.v2_x, t.v2_y, t.v2_z) != c)
                fail("triangle slot " + std::to_string(i) + " differs from scene triangle " + std::to_string(t.id));
        }
        for (size_t t = 0; t < seen.size(); ++t)
            if (seen[t] != 1) fail("scene triangle " + std::to_string(t) + " appears " + std::to_string(seen[t]) + " times");
    }
};

}  // namespace

std::vector<std::string> bvh_problems(const Bvh& bvh, const Scene& scene) {
    Checker c{bvh, scene, {}, std::vector<uint32_t>(bvh.nodes.size(), 0), std::vector<uint32_t>(bvh.triangles.size(), 0)};
    if (bvh.nodes.empty()) return {"no nodes (an empty BVH still has its root)"};
    if (bvh.triangles.empty()) {
        const ClsBvhNode& r = bvh.nodes[0];
        if (!scene.triangles.empty()) c.fail("no triangles for a scene that has some");
        if (bvh.nodes.size() != 1 || r.count != 0 || r.first != 0 || !box_of(r).empty())
            c.fail("an empty BVH must be one node with count 0, first 0 and inverted bounds");
        return c.problems;
    }
    c.walk();
    for (size_t i = 0; i < c.visits.size(); ++i)
        if (c.visits[i] == 0) c.fail("node " + std::to_string(i) + " is unreachable");
    c.check_triangles();
    return c.problems;
}

BvhStats bvh_stats(const Bvh& bvh) {
    BvhStats s;
    s.nodes = bvh.nodes.size();
    if (is_empty(bvh)) return s;
    const double root_area = box_of(bvh.nodes[0]).half_area();
    std::vector<std::pair<uint32_t, uint32_t>> stack{{0, 0}};
    size_t leaf_triangles = 0;
    while (!stack.empty()) {
        auto [index, depth] = stack.back();
        stack.pop_back();
        const ClsBvhNode& n = bvh.nodes[index];
        const double area = root_area > 0 ? box_of(n).half_area() / root_area : 1.0;
        if (n.count > 0) {
            ++s.leaves;
            leaf_triangles += n.count;
            s.depth = std::max(s.depth, depth);
            s.max_leaf_size = std::max(s.max_leaf_size, n.count);
            s.sah_cost += area * n.count;
        } else {
            s.sah_cost += area;
            stack.push_back({n.first, depth + 1});
            stack.push_back({index + 1, depth + 1});
        }
    }
    s.mean_leaf_size = double(leaf_triangles) / double(s.leaves);
    return s;
}

}  // namespace clshade
