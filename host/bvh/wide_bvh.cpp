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
        choose_cuts();
        // The root is a leaf only for a tiny scene: it becomes the one child of the root.
        fill(0, 0, 1);
        return std::move(out_);
    }

private:
    bool is_leaf(uint32_t n) const { return nodes_[n].count > 0; }

    // The cheapest way to hold binary subtree n in at most `slots` (1..8) children of the
    // wide node above it: as one child (a leaf, or a wide node of its own), or opened into
    // its two subtrees' children with `split` of the slots going to the left one.
    struct Cut {
        float area = 0;     // the summed surface areas of the wide nodes it makes (SAH cost)
        uint8_t split = 0;  // 0: one child; else the left subtree's slots
    };
    // Inner nodes only: a leaf is always one child and makes no wide node (area 0).
    Cut& cut(uint32_t n, uint32_t slots) { return cuts_[size_t(inner_[n]) * CLS_WIDE_ARITY + (slots - 1)]; }
    float area(uint32_t n, uint32_t slots) { return is_leaf(n) ? 0.0f : cut(n, slots).area; }

    // Chooses every cut bottom up (children follow their parent in the depth-first order, so
    // a reverse sweep meets them first). A wide node is visited by the rays that enter its
    // box, so the sum of the wide nodes' areas is the SAH cost of the inner nodes (the leaves
    // are the binary BVH's either way); the optimum over all cuts is the dynamic program of
    // Ylitie, Karras and Laine 2017 ("Efficient incoherent ray traversal on GPUs through
    // compressed wide BVHs") without its leaf merging. Ties keep the first choice found.
    void choose_cuts() {
        inner_.resize(nodes_.size());
        uint32_t inner = 0;
        for (uint32_t n = 0; n < nodes_.size(); ++n)
            if (!is_leaf(n)) inner_[n] = inner++;
        cuts_.resize(size_t(inner) * CLS_WIDE_ARITY);
        own_split_.resize(inner);
        for (uint32_t n = uint32_t(nodes_.size()); n-- > 0;) {
            if (is_leaf(n)) continue;
            const uint32_t left = n + 1, right = nodes_[n].first;
            // Opened into i slots: the best division between the two subtrees.
            Cut opened[CLS_WIDE_ARITY + 1];
            for (uint32_t i = 2; i <= CLS_WIDE_ARITY; ++i) {
                opened[i] = {std::numeric_limits<float>::infinity(), 0};
                for (uint32_t j = 1; j < i; ++j) {
                    const float a = area(left, j) + area(right, i - j);
                    if (a < opened[i].area) opened[i] = {a, uint8_t(j)};
                }
            }
            const float own = float(box_of(nodes_[n]).half_area()) + opened[CLS_WIDE_ARITY].area;
            own_split_[inner_[n]] = opened[CLS_WIDE_ARITY].split;
            cut(n, 1) = {own, 0};
            for (uint32_t i = 2; i <= CLS_WIDE_ARITY; ++i)
                cut(n, i) = opened[i].area < own ? opened[i] : Cut{own, 0};
        }
    }

    // The children subtree n gives in `slots`: binary nodes, each a leaf or a new wide node.
    void collect(uint32_t n, uint32_t slots, std::vector<uint32_t>& children) {
        const uint8_t split = is_leaf(n) ? 0 : cut(n, slots).split;
        if (split == 0) {
            children.push_back(n);
            return;
        }
        collect(n + 1, split, children);
        collect(nodes_[n].first, slots - split, children);
    }

    // Fills wide node `slot` with the binary subtree under binary node `root`, opened into
    // up to 8 children as its cut chose.
    void fill(uint32_t slot, uint32_t root, uint32_t level) {
        out_.depth = std::max(out_.depth, level);
        std::vector<uint32_t> children;
        if (is_leaf(root)) {
            children.push_back(root);
        } else {
            const uint32_t left_slots = own_split_[inner_[root]];
            collect(root + 1, left_slots, children);
            collect(nodes_[root].first, CLS_WIDE_ARITY - left_slots, children);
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
    std::vector<uint32_t> inner_;     // a binary node's index among the inner nodes
    std::vector<Cut> cuts_;           // cut(n, slots) of the inner nodes, made by choose_cuts()
    std::vector<uint8_t> own_split_;  // a wide node at inner node n: the slots of its left subtree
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
