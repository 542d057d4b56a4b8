#include "bvh/wide_bvh.hpp"

#include <algorithm>
#include <limits>

#include "bvh/bvh_box.hpp"
#include "common/error.hpp"

namespace clshade {

namespace {

ClsWideNode empty_wide_node() {
    ClsWideNode w{};
    const float inf = std::numeric_limits<float>::infinity();
    for (int k = 0; k < CLS_WIDE_ARITY; ++k) {
        w.lo_x[k] = w.lo_y[k] = w.lo_z[k] = inf;
        w.hi_x[k] = w.hi_y[k] = w.hi_z[k] = -inf;
        w.first[k] = CLS_WIDE_EMPTY;
        w.count[k] = 0;
    }
    return w;
}

ClsTriangleBlock padding_block() {
    ClsTriangleBlock b{};
    for (uint32_t& id : b.id) id = CLS_WIDE_EMPTY;
    return b;
}

class Collapser {
public:
    explicit Collapser(const Bvh& bvh) : nodes_(bvh.nodes), triangles_(bvh.triangles) {}

    WideBvh run() {
        out_.nodes.push_back(empty_wide_node());
        if (nodes_.empty() || (nodes_[0].count == 0 && nodes_[0].first == 0)) {
            out_.depth = 1;
            out_.blocks.push_back(padding_block());
            out_.slot_triangle.assign(CLS_LEAF_LANES, CLS_WIDE_EMPTY);
            return std::move(out_);
        }
        // Each leaf pads its last block: at most one block per leaf more than triangles / 4.
        size_t leaves = 0;
        for (const ClsBvhNode& n : nodes_) leaves += n.count > 0;
        out_.blocks.reserve(triangles_.size() / CLS_LEAF_LANES + leaves);
        out_.slot_triangle.reserve(out_.blocks.capacity() * CLS_LEAF_LANES);
        // The root is a leaf only for a tiny scene: it becomes the one child of the root.
        fill(0, 0, 1);
        return std::move(out_);
    }

private:
    bool is_leaf(uint32_t n) const { return nodes_[n].count > 0; }

    // Fills wide node `slot` with the binary subtree under binary node `root`.
    void fill(uint32_t slot, uint32_t root, uint32_t level) {
        out_.depth = std::max(out_.depth, level);
        std::vector<uint32_t> children{root};
        if (!is_leaf(root)) children = {root + 1, nodes_[root].first};
        while (children.size() < CLS_WIDE_ARITY) {
            // The inner child of largest area opens up (the first such, for determinism).
            size_t best = children.size();
            double best_area = -1;
            for (size_t k = 0; k < children.size(); ++k) {
                if (is_leaf(children[k])) continue;
                const double area = box_of(nodes_[children[k]]).half_area();
                if (area > best_area) best = k, best_area = area;
            }
            if (best == children.size()) break;
            const uint32_t n = children[best];
            children[best] = n + 1;
            children.insert(children.begin() + std::ptrdiff_t(best) + 1, nodes_[n].first);
        }
        for (size_t k = 0; k < children.size(); ++k) {
            const ClsBvhNode& c = nodes_[children[k]];
            ClsWideNode& w = out_.nodes[slot];
            w.lo_x[k] = c.min_x, w.lo_y[k] = c.min_y, w.lo_z[k] = c.min_z;
            w.hi_x[k] = c.max_x, w.hi_y[k] = c.max_y, w.hi_z[k] = c.max_z;
            if (c.count > 0) {
                w.first[k] = add_leaf_blocks(c.first, c.count);
                w.count[k] = c.count;
                continue;
            }
            const auto child = uint32_t(out_.nodes.size());
            out_.nodes.push_back(empty_wide_node());
            out_.nodes[slot].first[k] = child;  // (out_.nodes may have moved: index again)
            out_.nodes[slot].count[k] = 0;
            fill(child, children[k], level + 1);
        }
    }

    // Copies triangles [first, first + count) into new blocks; returns the first slot.
    uint32_t add_leaf_blocks(uint32_t first, uint32_t count) {
        const auto slot = uint32_t(out_.blocks.size() * CLS_LEAF_LANES);
        for (uint32_t j = 0; j < count; j += CLS_LEAF_LANES) {
            ClsTriangleBlock b = padding_block();
            for (uint32_t k = 0; k < CLS_LEAF_LANES; ++k) {
                const bool used = j + k < count;
                out_.slot_triangle.push_back(used ? first + j + k : CLS_WIDE_EMPTY);
                if (!used) continue;
                const ClsTriangle& t = triangles_[first + j + k];
                b.v0_x[k] = t.v0_x, b.v0_y[k] = t.v0_y, b.v0_z[k] = t.v0_z;
                b.v1_x[k] = t.v1_x, b.v1_y[k] = t.v1_y, b.v1_z[k] = t.v1_z;
                b.v2_x[k] = t.v2_x, b.v2_y[k] = t.v2_y, b.v2_z[k] = t.v2_z;
                b.id[k] = t.id;
            }
            out_.blocks.push_back(b);
        }
        return slot;
    }

    const std::vector<ClsBvhNode>& nodes_;
    const std::vector<ClsTriangle>& triangles_;
    WideBvh out_;
};

}  // namespace

WideBvh collapse_bvh(const Bvh& bvh) { return Collapser(bvh).run(); }

std::string to_string(BvhLayout layout) { return layout == BvhLayout::Wide ? "wide" : "binary"; }

BvhLayout parse_bvh_layout(const std::string& name) {
    if (name == "wide") return BvhLayout::Wide;
    if (name == "binary") return BvhLayout::Binary;
    throw InputError("unknown BVH layout '" + name + "' (choose wide or binary)");
}

}  // namespace clshade
